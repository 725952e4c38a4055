//! At defaults the engine gets a right answer by itself. Over 300 random
//! valid configs with neither `solver.step` nor `solver.tolerance` (the
//! paper's load and the five presets, on plates and beams, damped or not,
//! on level and rough roads, with linear or unilateral contact):
//!
//! - at least 98% exit 0, and every other names the cost limit that
//!   stopped its refinement;
//! - every exit-0 run agrees with a rerun at an eighth of its final step
//!   within its estimate (and the rerun's), and within `solver.max_error`
//!   of each peak's scale (`docs/model.md` §8);
//! - 50 of them agree with a run on the richer mode set that
//!   `truncation_estimate` measures the change to (§8.3: about twice the
//!   harmonics and the modes per harmonic), run as a model of its own,
//!   within `truncation_estimate` of each peak's scale and both
//!   integration estimates.
//!
//! The configs come from a seeded generator: the same sample on every
//! machine. `BRIDGEDYN_DEFAULTS_CASES` sets their number.

mod common;

use bridgedyn::Error;
use bridgedyn::config::{self, Scenario};
use bridgedyn::engine::{Crossing, select, setup};
use bridgedyn::summary::{Context, Summary};
use common::random::Random;

const BEAM_AND_SLAB: &str = "[bridge]\nspan = 20.0\nwidth = 10.0\ndx = 6.13125e9\ndy = 6.13125e7\n\
h = 2.4525e8\nrho = 882.9\n";

/// One random valid config at defaults.
fn random_case(r: &mut Random) -> Vec<String> {
    let mut sets = Vec::new();
    let model = if r.next().is_multiple_of(4) {
        "beam"
    } else {
        "plate"
    };
    sets.push(format!("bridge.model=\"{model}\""));
    if r.next().is_multiple_of(3) {
        let span = r.uniform(8.0, 40.0);
        sets.push(format!("bridge.span={span}"));
        sets.push(format!("bridge.width={}", r.uniform(0.4, 0.8) * span));
    }
    let damping = *r.pick(&[0.0, 0.0, 0.01, 0.03]);
    sets.push(format!("bridge.damping={damping}"));
    if damping > 0.0 && r.next().is_multiple_of(2) {
        sets.push("bridge.damping_model=\"rayleigh\"".into());
    }
    let harmonics = *r.pick(&["[1]", "[1, 2]", "[1, 3]", "[1, 2, 3]"]);
    let n = 1 + r.next() % 5;
    // A few leave the modes to the engine: the paper's load on the beam,
    // where that is cheap (RKN4's step follows the top mode the engine
    // takes; a jump in the road can take 27 harmonics and 16 s).
    let chooses = model == "beam" && r.next().is_multiple_of(3);
    if !chooses {
        sets.push(format!("solver.m={harmonics}"));
        sets.push(format!("solver.n={n}"));
    }
    sets.push(format!(
        "output.points=[{}, {}]",
        r.uniform(-0.45, 0.45),
        r.uniform(-0.45, 0.45)
    ));
    if chooses || r.next().is_multiple_of(3) {
        common::random::load_case(r, &mut sets);
    } else {
        common::random::vehicle_case(r, &mut sets);
    }
    sets
}

fn scenario(sets: &[String]) -> Scenario {
    config::parse(BEAM_AND_SLAB, "random.toml", sets).unwrap_or_else(|e| panic!("{sets:?}: {e}"))
}

/// The crossing of `s` at defaults: the crossing it settled on (its modes
/// chosen, when `s` leaves them to the engine) and its summary.
fn run(s: &Scenario) -> Result<(Crossing, Summary), Error> {
    let (crossing, run) = select::run(setup::crossing(s)?, s, None)?;
    let summary = Summary::new(&crossing, &run, context(s, run.truncation));
    Ok((crossing, summary))
}

fn context(s: &Scenario, truncation: f64) -> Context {
    Context {
        title: None,
        max_error: s.solver.max_error,
        truncation,
    }
}

/// `crossing` (the same modes) rerun at an eighth of `step`, a fraction of
/// the shortest period: one pass, whose own error is some 4000 times
/// smaller than the run's (RKN4 is of order 4).
fn at_an_eighth(crossing: &Crossing, s: &Scenario, step: f64) -> Summary {
    let run = crossing
        .single_pass(step / 8.0)
        .unwrap_or_else(|e| panic!("finer: {e}"));
    Summary::new(crossing, &run, context(s, 0.0))
}

/// Every peak with its estimate and its scale (`docs/model.md` §8): a force
/// on `max(|value|, 1)`, a point's deflection or moment on
/// `max(|value|, |static extreme|, 0.1 × the largest static extreme of its
/// kind over the points)`.
fn peaks(s: &Summary) -> Vec<(String, f64, f64, f64)> {
    let force = |v: f64| v.abs().max(1.0);
    let f = &s.interaction_force;
    let mut all = vec![
        ("R max".to_string(), f.max, f.max_error, force(f.max)),
        ("R min".to_string(), f.min, f.min_error, force(f.min)),
    ];
    for (j, a) in s.axles.iter().enumerate() {
        if a.force_max.is_finite() {
            all.push((
                format!("axle {j} max"),
                a.force_max,
                a.force_max_error,
                force(a.force_max),
            ));
            all.push((
                format!("axle {j} min"),
                a.force_min,
                a.force_min_error,
                force(a.force_min),
            ));
        }
    }
    let largest = |pick: fn(&bridgedyn::summary::PointSummary) -> f64| {
        s.points.iter().map(|p| pick(p).abs()).fold(0.0, f64::max)
    };
    let (largest_d, largest_m) = (
        largest(|p| p.static_deflection),
        largest(|p| p.static_moment),
    );
    for p in &s.points {
        let scale =
            |v: f64, statics: f64, largest: f64| v.abs().max(statics.abs()).max(0.1 * largest);
        for (name, v, e, statics, largest) in [
            (
                "W max",
                p.deflection_max,
                p.deflection_max_error,
                p.static_deflection,
                largest_d,
            ),
            (
                "W min",
                p.deflection_min,
                p.deflection_min_error,
                p.static_deflection,
                largest_d,
            ),
            (
                "M max",
                p.moment_max,
                p.moment_max_error,
                p.static_moment,
                largest_m,
            ),
            (
                "M min",
                p.moment_min,
                p.moment_min_error,
                p.static_moment,
                largest_m,
            ),
        ] {
            all.push((
                format!("{name} at y/b = {}", p.y),
                v,
                e,
                scale(v, statics, largest),
            ));
        }
    }
    all
}

/// `got` against `reference`: each peak within `allowed(got, reference)`
/// (in units of its scale); the largest share of that used.
fn compare(
    got: &Summary,
    reference: &Summary,
    what: &str,
    allowed: &dyn Fn(f64, f64, f64) -> f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    for ((name, v, e, scale), (_, r, er, _)) in peaks(got).into_iter().zip(peaks(reference)) {
        let difference = (v - r).abs();
        let bound = allowed(e, er, scale);
        assert!(
            difference <= bound,
            "{what}: {name}: {v} ± {e} against {r} ± {er}: off by {difference:e}, allowed {bound:e}"
        );
        if bound > 0.0 {
            worst = worst.max(difference / bound);
        }
    }
    worst
}

/// The richer model of the truncation estimate (`docs/model.md` §8.3): the
/// harmonics `1..=max(2m, m + 3)` and `max(2n, n + 3)` modes per harmonic
/// (a beam's `m + max(m, 3)`), run as a model of its own; `None` when its
/// top mode would make it too costly for a test (RKN4's step follows the
/// top mode).
fn many_modes(s: &Scenario, result: &Summary) -> Option<Scenario> {
    let mut rich = s.clone();
    let top = result.harmonics.iter().copied().max().unwrap_or(1);
    let n = result.modes_per_harmonic;
    let beam = s.model == config::BridgeModel::Beam;
    let harmonics = if beam {
        top + top.max(3)
    } else {
        (2 * top).max(top + 3)
    };
    rich.solver.harmonics = (1..=harmonics).collect();
    rich.solver.modes_per_harmonic = if beam { 1 } else { (2 * n).max(n + 3) };
    rich.solver.modes_given = true;
    rich.solver.max_error = 1.0;
    let modes = rich.solver.harmonics.len() * rich.solver.modes_per_harmonic as usize;
    (modes <= 120).then_some(rich)
}

#[test]
fn defaults_give_a_right_answer_by_themselves() {
    let cases = common::random::case_count("BRIDGEDYN_DEFAULTS_CASES", 300);
    let mut r = Random(0xdef0_2026);
    let (mut ok, mut limited, mut truncations) = (0, 0, 0);
    let (mut worst_estimate, mut worst_bound, mut worst_truncation) = (0.0f64, 0.0f64, 0.0f64);
    for case in 0..cases {
        let started = std::time::Instant::now();
        let sets = random_case(&mut r);
        let s = scenario(&sets);
        let (crossing, result) = match run(&s) {
            Ok(outcome) => outcome,
            Err(e @ (Error::RefinementStopped { .. } | Error::ModesStopped { .. })) => {
                eprintln!("case {case}: stopped at a cost limit: {e}");
                limited += 1;
                continue;
            }
            Err(e) => panic!("case {case} {sets:?}: not a cost limit: {e}"),
        };
        ok += 1;
        let step = result.step.expect("defaults take fixed steps");
        let reference = at_an_eighth(&crossing, &s, step);
        let what = format!("case {case} {sets:?}");
        worst_estimate =
            worst_estimate.max(compare(&result, &reference, &what, &|e, er, _| e + er));
        let bound = s.solver.max_error;
        worst_bound = worst_bound.max(compare(&result, &reference, &what, &|_, _, scale| {
            bound * scale
        }));
        if truncations < 50
            && let Some(rich) = many_modes(&s, &result)
        {
            match run(&rich) {
                Ok((_, many)) => {
                    let t = result.truncation_estimate;
                    let share = compare(
                        &result,
                        &many,
                        &format!("{what} many modes"),
                        &|e, er, scale| t * scale + e + er,
                    );
                    worst_truncation = worst_truncation.max(share);
                    truncations += 1;
                }
                // A mode of the richer set straddles a nodal line under a
                // sprung wheel: the paper's coupling cannot run it.
                Err(Error::NonReciprocal { .. }) => {}
                Err(e) => panic!("{what} many modes: {e}"),
            }
        }
        if std::env::var("BRIDGEDYN_DEFAULTS_VERBOSE").is_ok() {
            eprintln!(
                "case {case}: {:.2} s, {} modes, {sets:?}",
                started.elapsed().as_secs_f64(),
                result.modes
            );
        }
    }
    eprintln!(
        "{ok} of {cases} exit 0 at defaults, {limited} stop at a cost limit; against an eighth of \
         the step the largest difference is {worst_estimate:.2} of the estimates and \
         {worst_bound:.2} of max_error; {truncations} against the richer modes, the \
         largest {worst_truncation:.2} of truncation_estimate and the estimates"
    );
    assert!(ok * 100 >= 98 * cases, "{ok} of {cases} exit 0");
    assert!(
        truncations >= 50.min(cases / 6),
        "{truncations} compared with many modes"
    );
}

/// With the modes left to the engine, the run it settles on holds its
/// truncation estimate within half the bound and its two estimates together
/// within the bound (`docs/model.md` §8.3), and a finer step on a richer
/// set of modes, run as a model of its own, agrees with it within them. The
/// shipped tractor-semitrailer on the beam from 20 m before it, on class B
/// roads under a 0.24 m envelope, at `max_error = 1e-4`: the engine grows
/// the modes on most of these seeds, and on some refines the step into
/// what the modes leave (on the same modes, the step that holds
/// `max_error` alone does not hold both). The reference's top mode sets its
/// step: a tenth of its shortest period, finer than the run's.
#[test]
fn grown_modes_hold_both_estimates_within_the_bound() {
    let max_error = 1e-4;
    let (mut grown, mut refined_into_the_rest) = (0, 0);
    for seed in SEEDS_GROWN {
        let s = scenario(&beam_tractor(seed, max_error));
        let mut rounds = Vec::new();
        let first = setup::crossing(&s).unwrap();
        let (crossing, settled) =
            select::run_reporting(first, &s, None, &mut |round| rounds.push(*round))
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let result = Summary::new(&crossing, &settled, context(&s, settled.truncation));
        let (e, t) = (result.error_estimate, result.truncation_estimate);
        assert!(
            t <= 0.5 * max_error && e + t <= max_error,
            "seed {seed}: estimates {e:e} + {t:e} against {max_error:e}"
        );
        // One report per run whose modes grew, each above its bound, on
        // fewer modes than the next.
        let mut modes_before = 0;
        for (k, round) in rounds.iter().enumerate() {
            assert_eq!(round.run, k + 1);
            assert!(round.modes > modes_before);
            assert!(
                round.truncation > round.target || round.truncation + round.integration > max_error
            );
            modes_before = round.modes;
        }
        assert!(result.modes > modes_before);
        assert_eq!(
            rounds.is_empty(),
            result.modes == 5,
            "seed {seed}: {rounds:?}"
        );
        grown += usize::from(result.modes > 5);
        let plain = crossing
            .run(None, max_error)
            .expect("the same modes at max_error");
        if plain.estimate.relative + plain.truncation > max_error {
            assert!(result.refinements > plain.discretisation.refinements);
            refined_into_the_rest += 1;
        }
        let rich = many_modes(&s, &result).expect("a beam's richer set is cheap");
        let (_, many) = run(&rich).unwrap_or_else(|e| panic!("seed {seed} richer: {e}"));
        let what = format!("seed {seed}, {} modes", result.modes);
        compare(&result, &many, &what, &|e, er, scale| t * scale + e + er);
        compare(&result, &many, &what, &|_, er, scale| {
            max_error * scale + er
        });
    }
    let count = SEEDS_GROWN.len();
    assert!(2 * grown >= count, "{grown} of {count} runs grew the modes");
    assert!(refined_into_the_rest >= 1, "no run refined into the rest");
}

/// The shipped tractor-semitrailer on the beam at 20 m/s from 20 m before
/// it, on class B road `seed` under a 0.24 m envelope, at `max_error`, the
/// modes left to the engine.
fn beam_tractor(seed: u64, max_error: f64) -> Vec<String> {
    [
        "bridge.model=\"beam\"".to_string(),
        "vehicle.preset=\"tractor-semitrailer\"".into(),
        "vehicle.speed=20".into(),
        "vehicle.start=-20".into(),
        "road.class=\"B\"".into(),
        "road.envelope=0.24".into(),
        format!("road.seed={seed}"),
        format!("solver.max_error={max_error}"),
    ]
    .into()
}

/// Road seeds of `grown_modes_hold_both_estimates_within_the_bound`.
const SEEDS_GROWN: [u64; 3] = [3, 7, 20];

/// A run whose growth stops above the bound names an exact
/// `--set solver.max_error=…` that its last modes meet, and that setting
/// gets the run through: Fig. 11's eccentric load with the modes left to
/// the engine, whose moments under the patch want more than the 400 modes
/// the engine retains by itself.
#[test]
fn stopped_growth_names_the_bound_that_holds() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/fig11.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let chosen = text.replace("m = [1]\n", "").replace("n = 5\n", "");
    assert_ne!(chosen, text, "Fig. 11 names its modes");
    let at = |sets: &[String]| config::parse(&chosen, "fig11.toml", sets).unwrap();
    let message = match run(&at(&[])) {
        Err(e @ Error::ModesStopped { .. }) => e.to_string(),
        Err(e) => panic!("stopped otherwise: {e}"),
        Ok((_, r)) => panic!(
            "ran through: estimates {:e} + {:e}",
            r.error_estimate, r.truncation_estimate
        ),
    };
    assert!(message.contains("400"), "{message}");
    let advised = message
        .split("--set solver.max_error=")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .unwrap_or_else(|| panic!("no exact --set: {message}"));
    let bound: f64 = advised
        .parse()
        .unwrap_or_else(|_| panic!("{advised}: {message}"));
    let s = at(&[format!("solver.max_error={advised}")]);
    let (_, result) = run(&s).unwrap_or_else(|e| panic!("at {advised}: {e}"));
    let (e, t) = (result.error_estimate, result.truncation_estimate);
    assert!(
        t <= 0.5 * bound && e + t <= bound,
        "{e:e} + {t:e} at {bound:e}"
    );
}

/// A user's `solver.step` is honoured while the engine chooses the modes:
/// its estimate is judged against `max_error` alone, and the step is not
/// refined into what the modes leave (`docs/model.md` §8.3). Road seed 20
/// of `grown_modes_hold_both_estimates_within_the_bound`, at its first
/// step, where the engine's own run refines.
#[test]
fn a_given_step_is_honoured_while_the_engine_chooses_the_modes() {
    let max_error = 1e-4;
    let sets = beam_tractor(20, max_error);
    let (_, chosen) = run(&scenario(&sets)).unwrap();
    assert!(chosen.refinements > 0, "the engine's own run refines");
    let mut given = sets.clone();
    given.push("solver.step=0.1".into());
    let (_, result) = run(&scenario(&given)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((result.step, result.refinements), (Some(0.1), 0));
    assert!(result.error_estimate <= max_error);
    assert!(result.truncation_estimate <= 0.5 * max_error);
}
