//! The crossing against closed forms, limits, a second integrator and the
//! paper's observations (PHYSICS.md).

use bridgedyn::config::{self, Scenario};
use bridgedyn::engine::{Crossing, VehicleSample, setup};
use bridgedyn::summary::{Summary, summarise};
use std::f64::consts::PI;
use std::path::Path;

fn scenario(config_file: &str, overrides: &[&str]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(config_file);
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    config::load(&path, &o).unwrap()
}

/// The crossing of `s` through the one engine, its summary and (when
/// `record`) its samples.
fn run(s: &Scenario, record: bool) -> (Crossing, Summary, Vec<VehicleSample>) {
    let crossing = setup::crossing(s).unwrap();
    let (summary, samples) =
        summarise(&crossing, s, record.then_some(s.output.max_samples)).unwrap();
    (crossing, summary, samples)
}

/// Fryba (1972), ch. 1: a constant force P moving at speed v over a simply
/// supported beam from rest. With the patch's `sinc(k_j e)`, modal
/// coordinate `j` is
/// `Φ_j = G_j / (p_j² - Ω_j²) (sin Ω_j t - (Ω_j/p_j) sin p_j t)`,
/// `G_j = 2 P sinc(k_j e) / (ρ b a)`, `Ω_j = jπv/a`, `p_j = (jπ/a)² sqrt(Dx/ρ)`.
fn fryba_modal(j: u32, t: f64, s: &Scenario, weight: f64, speed: f64) -> f64 {
    let plate = &s.plate;
    let a = plate.span();
    let k = f64::from(j) * PI / a;
    let e = s.load.patch * a;
    let sinc = if e == 0.0 {
        1.0
    } else {
        (k * e).sin() / (k * e)
    };
    let g = 2.0 * weight * sinc / (plate.rho() * plate.width() * a);
    let p = k * k * (plate.dx() / plate.rho()).sqrt();
    let big_omega = k * speed;
    g / (p * p - big_omega * big_omega) * ((big_omega * t).sin() - big_omega / p * (p * t).sin())
}

/// The beam under a moving constant force (`frequency_ratio = 0`): modal
/// coordinates and the mode-displacement deflection equal Fryba's N-mode sum;
/// the mode-acceleration deflection and moment at midspan equal Fryba's
/// converged many-mode values.
#[test]
fn beam_moving_force_matches_fryba() {
    let s = scenario(
        "configs/beam-and-slab.toml",
        &[
            "bridge.model=beam",
            "load.speed_parameter=0.15",
            "load.frequency_ratio=0",
            "load.mass_ratio=0.5",
            "solver.tolerance=1e-12",
        ],
    );
    let (crossing, _, samples) = run(&s, true);
    let vehicle = &crossing.vehicle;
    let weight = vehicle.model.weight;
    let n = crossing.system.modes() as u32;
    assert_eq!(n, 5);
    let (mut worst_modal, mut worst_md, mut worst_w, mut worst_m) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let (mut scale_phi, mut scale_w, mut scale_m) = (0.0_f64, 0.0_f64, 0.0_f64);
    let dx_per_width = s.plate.dx();
    for sample in samples.iter().step_by(7) {
        let t = sample.t;
        for j in 1..=n {
            let exact = fryba_modal(j, t, &s, weight, vehicle.speed);
            worst_modal = worst_modal.max((sample.phi[j as usize - 1] - exact).abs());
            scale_phi = scale_phi.max(exact.abs());
        }
        let midspan = |j: u32| (f64::from(j) * PI / 2.0).sin();
        let md: f64 = (1..=n)
            .map(|j| fryba_modal(j, t, &s, weight, vehicle.speed) * midspan(j))
            .sum();
        worst_md = worst_md.max((sample.points[0].deflection_modal - md).abs());
        // Converged: 20 000 modes (the moment's terms fall like 1/j³).
        let (mut w, mut m) = (0.0, 0.0);
        for j in 1..=20_000u32 {
            let phi = fryba_modal(j, t, &s, weight, vehicle.speed) * midspan(j);
            let k = f64::from(j) * PI / s.plate.span();
            w += phi;
            m += dx_per_width * k * k * phi;
        }
        worst_w = worst_w.max((sample.points[0].deflection - w).abs());
        worst_m = worst_m.max((sample.points[0].moment - m).abs());
        scale_w = scale_w.max(w.abs());
        scale_m = scale_m.max(m.abs());
    }
    println!(
        "Fryba: modal {:.1e}, mode-displacement {:.1e}, mode-acceleration W {:.1e}, M {:.1e} (relative to peaks)",
        worst_modal / scale_phi,
        worst_md / scale_w,
        worst_w / scale_w,
        worst_m / scale_m
    );
    assert!(worst_modal <= 1e-6 * scale_phi && worst_md <= 1e-6 * scale_w);
    assert!(worst_w <= 1e-3 * scale_w && worst_m <= 1e-3 * scale_m);
}

fn largest_deviation_from_one(r: &Summary) -> f64 {
    r.points
        .iter()
        .flat_map(|p| [p.afd_max.unwrap(), p.afm_max.unwrap()])
        .map(|v| (v - 1.0).abs())
        .fold(0.0, f64::max)
}

/// As α → 0 with δ3 = 0 every amplification factor tends to 1.
#[test]
fn slow_crossing_is_static() {
    let deviation = |alpha: f64| {
        let s = scenario(
            "configs/beam-and-slab.toml",
            &[
                "load.lane=0.45",
                &format!("load.speed_parameter={alpha}"),
                "load.frequency_ratio=0.2",
                "load.mass_ratio=0.5",
            ],
        );
        largest_deviation_from_one(&run(&s, false).1)
    };
    let (fast, medium, slow) = (deviation(0.02), deviation(0.005), deviation(0.0015));
    println!("largest |AF - 1|: α = 0.02: {fast:.4}, 0.005: {medium:.4}, 0.0015: {slow:.4}");
    assert!(
        slow < medium && medium < fast && slow <= 0.05,
        "{fast} {medium} {slow}"
    );
}

/// Mode-acceleration and mode-displacement deflections converge to each
/// other as the number of modes grows, in both directions (harmonics `m`
/// along the span, odd ones since even ones vanish at midspan, and modes `n`
/// per harmonic).
#[test]
fn deflection_methods_converge_with_mode_count() {
    let mut gaps = Vec::new();
    for (m, n) in [
        ("[1]", 2),
        ("[1, 3]", 5),
        ("[1, 3, 5, 7]", 10),
        ("[1, 3, 5, 7, 9, 11, 13, 15]", 20),
    ] {
        let s = scenario(
            "configs/beam-and-slab.toml",
            &[
                "load.lane=0.0",
                "load.speed_parameter=0.1",
                "load.frequency_ratio=0.6",
                "load.mass_ratio=0.5",
                &format!("solver.m={m}"),
                &format!("solver.n={n}"),
                "solver.tolerance=1e-10",
            ],
        );
        let (_, _, samples) = run(&s, true);
        let scale = samples
            .iter()
            .map(|x| x.points[1].deflection.abs())
            .fold(0.0, f64::max);
        let gap = samples
            .iter()
            .map(|x| (x.points[1].deflection - x.points[1].deflection_modal).abs())
            .fold(0.0, f64::max)
            / scale;
        gaps.push(gap);
    }
    println!("max |W_ma - W_md| / max |W| at y = 0 as the modes grow: {gaps:?}");
    assert!(
        gaps.windows(2).all(|w| w[1] < w[0]) && gaps[3] < 0.02 * gaps[0],
        "{gaps:?}"
    );
}

/// The paper's fixed RKN4 step and a tight adaptive run agree to the accuracy
/// the fixed step predicts: its error, estimated by halving the step
/// (Richardson, order 4), bounds the difference.
#[test]
fn paper_scheme_agrees_with_adaptive() {
    let base = [
        "load.lane=0.45",
        "load.speed_parameter=0.174",
        "load.frequency_ratio=0.6",
        "load.mass_ratio=1.0",
    ];
    let with = |extra: &str| {
        let mut o = base.to_vec();
        o.push(extra);
        run(&scenario("configs/beam-and-slab.toml", &o), false).1
    };
    let (paper, half, exact) = (
        with("solver.step=0.1"),
        with("solver.step=0.05"),
        with("solver.tolerance=1e-11"),
    );
    let values = |r: &Summary| -> Vec<f64> {
        let mut v = vec![r.interaction_force.max, r.interaction_force.min];
        v.extend(
            r.points
                .iter()
                .flat_map(|p| [p.afd_max.unwrap(), p.afm_max.unwrap()]),
        );
        v
    };
    for ((p, h), e) in values(&paper).iter().zip(values(&half)).zip(values(&exact)) {
        let predicted = (p - h).abs() * 16.0 / 15.0;
        assert!(
            (p - e).abs() <= 2.0 * predicted + 1e-9,
            "paper {p}, half step {h}, adaptive {e}"
        );
    }
}

/// PHYSICS.md's observations for the Fig. 11 case, as sanity checks.
#[test]
fn paper_observations_hold_for_fig11() {
    let s = scenario(
        "configs/beam-and-slab.toml",
        &[
            "load.lane=0.45",
            "load.speed_parameter=0.174",
            "load.frequency_ratio=0.6",
            "load.mass_ratio=1.0",
        ],
    );
    let (_, r, _) = run(&s, false);
    let force = &r.interaction_force;
    // R peaks near 2.3 Mg near the third-quarter point.
    assert!(
        (2.1..=2.6).contains(&force.max) && (0.65..=0.85).contains(&force.x_at_max),
        "{force:?}"
    );
    let loaded = &r.points[2];
    assert_eq!(loaded.y, 0.45);
    // On the loaded line the peak moment comes with the load at or near
    // midspan, the peak deflection after it has passed.
    assert!(
        (loaded.x_at_afm_max.unwrap() - 0.5).abs() <= 0.05 && loaded.x_at_afd_max.unwrap() > 0.55,
        "{loaded:?}"
    );
    // At the critically stressed point AFM stays below 1.3 for α < 0.2.
    assert!(loaded.afm_max.unwrap() <= 1.3);
    // Off the loaded line AFD and AFM are practically equal.
    for p in &r.points[..2] {
        let (afd, afm) = (p.afd_max.unwrap(), p.afm_max.unwrap());
        assert!((afd - afm).abs() <= 0.02 * afd, "{p:?}");
    }
}

/// With the same bridge, beam theory and the plate give the same crossing
/// when the plate is a beam: a narrow isotropic strip with D1 = 0 loaded on
/// its centre line, whose retained modes are the beam's.
#[test]
fn beam_model_matches_a_plate_of_beam_modes() {
    let common = [
        "load.speed_parameter=0.12",
        "load.frequency_ratio=0.5",
        "load.mass_ratio=0.5",
        "solver.n=1",
        "solver.m=[1,2,3]",
        "solver.tolerance=1e-10",
    ];
    let plate = run(&scenario("configs/slab.toml", &common), false).1;
    let mut beam_overrides = common.to_vec();
    beam_overrides.push("bridge.model=beam");
    let beam = run(&scenario("configs/slab.toml", &beam_overrides), false).1;
    // n = 1 of each harmonic is the rigid-in-y beam mode when D1 = 0.
    let (p, b) = (&plate.interaction_force, &beam.interaction_force);
    assert!((p.max - b.max).abs() <= 1e-9 && (p.min - b.min).abs() <= 1e-9);
}
