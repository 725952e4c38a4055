//! The coupled multi-axle equations (`bridgedyn::coupled`): the 40 t
//! tractor-semitrailer (8 DOF, 5 wheels) crossing the beam-and-slab bridge at
//! 20 m/s on the centre lane, integrated by RKN4 span by span. `crossing` at
//! a tenth of the shortest period among the bridge's and the vehicle's
//! modes; `modes_N` over 5, 15 and 45 modes (off the centre line, so that
//! all are integrated) at one step for all three (a
//! tenth of the 45-mode system's shortest period), to show the cost per step
//! growing with modes × wheels; `exponential_modes_N` the same by the
//! exponential step of a tenth of the vehicle's shortest period in
//! sub-steps of that RKN4 step.

use bridgedyn::config;
use bridgedyn::engine::{MultiAxleSystem, exponential, integrate_crossing, setup};
use criterion::{Criterion, criterion_group, criterion_main};
use rkn::{Ignore, StepControl, tableau::RKN4};
use std::hint::black_box;
use std::path::Path;

fn system(harmonics: &str) -> MultiAxleSystem {
    tracked_system(harmonics, false)
}

/// The tractor-semitrailer on `harmonics`, a tenth of the width off the
/// centre line, where its wheels excite every mode (on the centre line the
/// antisymmetric ones are not integrated).
fn off_centre_system(harmonics: &str) -> MultiAxleSystem {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/vehicles/tractor-semitrailer.toml");
    let overrides = [format!("solver.m={harmonics}"), "vehicle.lane=0.1".into()];
    let scenario = config::load(&path, &overrides).unwrap();
    let system = setup::crossing(&scenario).unwrap().system;
    assert_eq!(system.modes(), 5 * harmonics.split(',').count());
    system
}

/// The tractor-semitrailer on `harmonics`; with `tracked`, each of its five
/// axles on two wheels 1.8 m apart (ten wheels) and its bodies rolling.
fn tracked_system(harmonics: &str, tracked: bool) -> MultiAxleSystem {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/vehicles/tractor-semitrailer.toml");
    let mut overrides = vec![format!("solver.m={harmonics}")];
    if tracked {
        overrides.extend((0..5).map(|j| format!("vehicle.axle.{j}.track=1.8")));
        overrides.extend((0..2).map(|b| format!("vehicle.body.{b}.roll_inertia=3.0e4")));
    }
    let scenario = config::load(&path, &overrides).unwrap();
    setup::crossing(&scenario).unwrap().system
}

/// The whole multi-axle run (the run and its companion at half the step,
/// the peaks) and its set-up (modes, lane lines, quasi-static extremes).
fn bench_run(c: &mut Criterion) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/vehicles/tractor-semitrailer.toml");
    for harmonics in ["[1]", "[1, 2, 3]"] {
        let overrides = [format!("solver.m={harmonics}"), "solver.step=0.1".into()];
        let scenario = config::load(&path, &overrides).unwrap();
        let modes = if harmonics == "[1]" { 5 } else { 15 };
        c.bench_function(
            &format!("coupled/setup_tractor_semitrailer_{modes}_modes"),
            |b| b.iter(|| setup::crossing(black_box(&scenario)).unwrap()),
        );
        let crossing = setup::crossing(&scenario).unwrap();
        c.bench_function(
            &format!("coupled/run_tractor_semitrailer_{modes}_modes"),
            |b| b.iter(|| black_box(&crossing).run(None, 1.0).unwrap()),
        );
    }
}

fn bench_coupled(c: &mut Criterion) {
    let tractor = system("[1, 2, 3]");
    let highest_bridge = tractor.p2.iter().fold(0.0f64, |m, p2| m.max(p2.sqrt()));
    let highest_vehicle = 2.0 * std::f64::consts::PI * 12.127_094; // `bridgedyn vehicle`
    let step = 0.1 * 2.0 * std::f64::consts::PI / highest_bridge.max(highest_vehicle);
    let control = StepControl::Fixed { step };
    c.bench_function("coupled/tractor_semitrailer_m1to3_n5_step_0.1", |b| {
        b.iter(|| integrate_crossing(black_box(&tractor), &RKN4, control, &mut Ignore).unwrap())
    });
    let all = [
        (5, "[1]"),
        (15, "[1, 2, 3]"),
        (45, "[1, 2, 3, 4, 5, 6, 7, 8, 9]"),
    ];
    let widest = off_centre_system(all[2].1);
    let highest = widest.p2.iter().fold(0.0f64, |m, p2| m.max(p2.sqrt()));
    let control = StepControl::Fixed {
        step: 0.1 * 2.0 * std::f64::consts::PI / highest,
    };
    // The exponential step of a tenth of the vehicle's shortest period,
    // shown to no observer in sub-steps of that same RKN4 step.
    let exponential_step = 0.1 / 12.127_094;
    let StepControl::Fixed { step: substep } = control else {
        unreachable!("a fixed step")
    };
    for (modes, harmonics) in all {
        let system = off_centre_system(harmonics);
        c.bench_function(&format!("coupled/modes_{modes}_same_step"), |b| {
            b.iter(|| integrate_crossing(black_box(&system), &RKN4, control, &mut Ignore).unwrap())
        });
        c.bench_function(
            &format!("coupled/exponential_modes_{modes}_same_substep"),
            |b| {
                b.iter(|| {
                    exponential::integrate(
                        black_box(&system),
                        exponential_step,
                        substep,
                        &mut Ignore,
                    )
                    .unwrap()
                })
            },
        );
    }
    // Twice the wheels at 15 modes, at the same step.
    let ten_wheels = tracked_system(all[1].1, true);
    assert_eq!(ten_wheels.wheels.len(), 10);
    c.bench_function("coupled/modes_15_ten_wheels_same_step", |b| {
        b.iter(|| integrate_crossing(black_box(&ten_wheels), &RKN4, control, &mut Ignore).unwrap())
    });
}

criterion_group!(benches, bench_coupled, bench_run);
criterion_main!(benches);
