//! The coupled multi-axle equations (`bridgedyn::coupled`) against physical
//! identities: the energy balance of an undamped crossing, and the symmetry
//! of a beam, which cannot roll a vehicle, against a plate, which does.

use bridgedyn::config::{self, Scenario};
use bridgedyn::engine::{Crossing, MultiAxleSystem, integrate_crossing, setup};
use rkn::{Flow, Step, StepControl, tableau::DEP_RKN64, tableau::RKN4};

const FULL_CAR: &str = "configs/vehicles/full-car.toml";

fn scenario(overrides: &[&str]) -> Scenario {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    config::load(std::path::Path::new(FULL_CAR), &overrides).unwrap()
}

fn crossing(scenario: &Scenario) -> Crossing {
    setup::crossing(scenario).unwrap()
}

/// The 7-point Gauss-Legendre rule on [0, 1].
fn gauss_7() -> [(f64, f64); 7] {
    let nodes = [
        (0.0, 0.417_959_183_673_469_4),
        (0.405_845_151_377_397_2, 0.381_830_050_505_118_9),
        (0.741_531_185_599_394_4, 0.279_705_391_489_276_7),
        (0.949_107_912_342_758_5, 0.129_484_966_168_869_7),
    ];
    let mut rule = [(0.0, 0.0); 7];
    for (k, (x, w)) in nodes.iter().enumerate() {
        rule[k] = (0.5 * (1.0 + x), 0.5 * w);
        if k > 0 {
            rule[k + 3] = (0.5 * (1.0 - x), 0.5 * w);
        }
    }
    rule
}

/// `Σ_w F_w v ∂w/∂x (x_w)`: the power of the horizontal force that holds
/// the speed against the deck's slope under the wheels.
fn horizontal_power(system: &MultiAxleSystem, t: f64, q: &[f64], v: &[f64]) -> f64 {
    let mut forces = vec![0.0; system.wheels.len()];
    system.contact_forces(t, q, v, &mut forces);
    let mut power = 0.0;
    for (wheel, force) in system.wheels.iter().zip(&forces) {
        let x = system.wheel_position(wheel, t);
        if !(x > 0.0 && x < system.span) {
            continue;
        }
        let slope: f64 = (0..system.modes())
            .map(|j| {
                wheel.shape[j] * system.wavenumber[j] * (system.wavenumber[j] * x).cos() * q[j]
            })
            .sum();
        power += force * system.speed * slope;
    }
    power
}

/// Undamped, with the full car (bounce, pitch, roll, four wheels, an
/// anti-roll bar) entering from the approach road on an eccentric lane:
/// from rest, `E_bridge + E_vehicle = Σ_w F_w,static r_w − ∫ Σ_w F_w v w_x dt`
/// (gravity's work on the static loads as the deck sinks under them, less
/// the horizontal force's). The patch is tiny, so that the wheel reads the
/// deck where it loads it.
#[test]
fn an_undamped_crossing_balances_its_energy() {
    let undamped = [
        "vehicle.lane=0.3",
        "vehicle.start=-5.0",
        "vehicle.patch=1e-6",
        "solver.m=[1, 2]",
        "vehicle.axle.0.suspension_damping=0",
        "vehicle.axle.0.tyre_damping=0",
        "vehicle.axle.1.suspension_damping=0",
        "vehicle.axle.1.tyre_damping=0",
    ];
    let scenario = scenario(&undamped);
    let crossing = crossing(&scenario);
    let system = &crossing.system;
    let config = scenario.vehicle.as_ref().unwrap();
    let modal_mass = crossing.deck.modes.modal_mass.clone();
    let vehicle = vehicle::Vehicle::new(&config.description, config.g).unwrap();
    let n = system.modes();
    let energy = |t: f64, q: &[f64], v: &[f64]| {
        let bridge: f64 = (0..n)
            .map(|j| 0.5 * modal_mass[j] * (v[j] * v[j] + system.p2[j] * q[j] * q[j]))
            .sum();
        let (qv, vv) = (
            nalgebra::DVector::from_column_slice(&q[n..]),
            nalgebra::DVector::from_column_slice(&v[n..]),
        );
        let mut springs = 0.5 * qv.dot(&(&vehicle.stiffness * &qv));
        let mut gravity = 0.0;
        for wheel in &system.wheels {
            let contact = nalgebra::DVector::from_column_slice(&wheel.contact);
            let (r, _) = system.deck_under(wheel, t, q, v);
            let bearing = contact.dot(&qv);
            springs += 0.5 * wheel.stiffness * ((bearing - r).powi(2) - bearing * bearing);
            gravity += wheel.static_load * r;
        }
        let kinetic = 0.5 * vv.dot(&(&vehicle.mass * &vv));
        (bridge + springs + kinetic, gravity)
    };
    let rule = gauss_7();
    let (mut work, mut largest, mut worst, mut largest_work) = (0.0, 0.0f64, 0.0f64, 0.0f64);
    let (mut q, mut v) = (
        vec![0.0; n + system.vehicle_dofs],
        vec![0.0; n + system.vehicle_dofs],
    );
    let mut observer = |step: &Step<'_>| {
        let h = step.t1 - step.t0;
        for (x, w) in rule {
            let t = step.t0 + x * h;
            step.interpolate(t, &mut q, &mut v);
            work += w * h * horizontal_power(system, t, &q, &v);
        }
        let (stored, gravity) = energy(step.t1, step.q1, step.v1);
        largest = largest.max(stored.abs()).max(gravity.abs());
        largest_work = largest_work.max(work.abs());
        worst = worst.max((stored - (gravity - work)).abs());
        Flow::Continue
    };
    let control = StepControl::tolerance(1e-11);
    integrate_crossing(system, &DEP_RKN64, control, &mut observer).unwrap();
    assert!(
        largest > 0.0 && largest_work > 1e-4 * largest,
        "{largest}, {largest_work}"
    );
    eprintln!("imbalance {worst:e} of {largest:e}; horizontal work up to {largest_work:e}");
    assert!(
        worst <= 1e-7 * largest,
        "imbalance {worst:e} of {largest:e}"
    );
}

/// The largest `|F₊ − F₋|` over the crossing, relative to the static wheel
/// load, and the largest `|θ|` of the body's roll.
fn track_difference(scenario: &Scenario) -> (f64, f64) {
    let crossing = crossing(scenario);
    let system = &crossing.system;
    let n = system.modes();
    let config = scenario.vehicle.as_ref().unwrap();
    let vehicle = vehicle::Vehicle::new(&config.description, config.g).unwrap();
    let roll = vehicle
        .dofs
        .iter()
        .position(|d| *d == vehicle::Dof::Roll { body: 0 })
        .unwrap();
    let mut forces = vec![0.0; system.wheels.len()];
    let (mut difference, mut largest_roll) = (0.0f64, 0.0f64);
    let mut observer = |step: &Step<'_>| {
        system.contact_forces(step.t1, step.q1, step.v1, &mut forces);
        for (pair, wheels) in forces.chunks(2).zip(system.wheels.chunks(2)) {
            difference = difference.max((pair[0] - pair[1]).abs() / wheels[0].static_load);
        }
        largest_roll = largest_roll.max(step.q1[n + roll].abs());
        Flow::Continue
    };
    // Damped: the fixed-step RKN4 with its velocity stages.
    let control = StepControl::Fixed { step: 2e-4 };
    integrate_crossing(system, &RKN4, control, &mut observer).unwrap();
    (difference, largest_roll)
}

/// Beam theory has no transverse variation: the two tracks carry equal
/// forces to round-off and the body does not roll, on any lane. The plate
/// on an eccentric lane loads one track more than the other.
#[test]
fn the_beam_cannot_roll_the_vehicle_and_the_plate_does() {
    let (beam_difference, beam_roll) =
        track_difference(&scenario(&["bridge.model=\"beam\"", "vehicle.lane=0.3"]));
    assert!(
        beam_difference <= 1e-12,
        "beam: |F+ - F-| = {beam_difference:e} of the static load"
    );
    assert!(beam_roll <= 1e-15, "beam: roll {beam_roll:e} rad");
    let (plate_difference, plate_roll) = track_difference(&scenario(&["vehicle.lane=0.3"]));
    eprintln!(
        "beam {beam_difference:e}, {beam_roll:e} rad; plate {plate_difference:e}, {plate_roll:e} rad"
    );
    assert!(
        plate_difference > 1e-6,
        "plate: |F+ - F-| = {plate_difference:e} of the static load"
    );
    assert!(plate_roll > 1e-9, "plate: roll {plate_roll:e} rad");
}

/// After the last axle leaves, each mode of a damped bridge rings down as a
/// damped oscillator, `Φ(τ) = e^{−ζpτ} (Φ₀ cos ω_d τ + (Φ₀' + ζpΦ₀)/ω_d sin ω_d τ)`
/// with `ω_d = p sqrt(1 − ζ²)`; under Rayleigh damping each mode with its own
/// `ζ_j = (α/p_j + β p_j)/2`, which equals the given ratio at the two lowest.
#[test]
fn a_damped_bridge_rings_down_as_its_modes_say() {
    let scenario = config::load(
        std::path::Path::new("configs/vehicles/quarter-car.toml"),
        &[
            "bridge.damping=0.02",
            "bridge.damping_model=\"rayleigh\"",
            "solver.n=3",
            "vehicle.lane=0.2",
        ]
        .map(String::from),
    )
    .unwrap();
    let crossing = crossing(&scenario);
    let system = &crossing.system;
    let n = system.modes();
    let p: Vec<f64> = system.p2.iter().map(|x| x.sqrt()).collect();
    let ratios = scenario.damping.ratios(&p);
    assert!((ratios[0] - 0.02).abs() < 1e-15 && (ratios[1] - 0.02).abs() < 1e-15);
    assert!(ratios[2] > 0.02, "{ratios:?}");
    let control = StepControl::Fixed { step: 1e-4 };
    let end = integrate_crossing(system, &RKN4, control, &mut rkn::Ignore).unwrap();
    let off = vec![false; system.wheels.len()];
    let free = bridgedyn::engine::Segment {
        system,
        span: bridgedyn::engine::Span::grounded(&off, system.end_time() + 1.0),
    };
    let tau = 0.5;
    let mut workspace = rkn::Workspace::new(end.q.len(), 4);
    let t0 = system.end_time();
    rkn::integrate(
        &free,
        &RKN4,
        control,
        t0,
        t0 + tau,
        &end.q,
        &end.v,
        &mut workspace,
        &mut rkn::Ignore,
    )
    .unwrap();
    for j in 0..n {
        let (z, pj) = (system.two_zeta_p[j] / (2.0 * p[j]), p[j]);
        assert!((z - ratios[j]).abs() < 1e-15);
        let wd = pj * (1.0 - z * z).sqrt();
        let (q0, v0) = (end.q[j], end.v[j]);
        let expected = (-z * pj * tau).exp()
            * (q0 * (wd * tau).cos() + (v0 + z * pj * q0) / wd * (wd * tau).sin());
        let scale = q0.abs().max(v0.abs() / pj);
        assert!(scale > 0.0, "mode {j} was not excited");
        let got = workspace.q()[j];
        assert!(
            (got - expected).abs() <= 1e-9 * scale,
            "mode {j}: {got:e} against {expected:e} (scale {scale:e})"
        );
    }
}
