//! Rough roads: generating a random profile (two coherent tracks on the
//! ±164 m grid, enveloped, splined) and crossing one: the
//! tractor-semitrailer on the beam-and-slab bridge, `m = 1..3`, `n = 5`,
//! 3 points, class B, 20 m/s, 0.24 m envelope, from 20 m before the bridge
//! (the run and its companion).

use bridgedyn::config;
use bridgedyn::engine::setup;
use criterion::{Criterion, criterion_group, criterion_main};
use road::{Class, Psd, RandomRoad, Tracks};
use std::hint::black_box;
use std::path::Path;

fn bench_road(c: &mut Criterion) {
    let random = RandomRoad {
        psd: Psd::new(Class::B.gd_n0(), 2.0).unwrap(),
        band: (0.01, 4.0),
        seed: 1,
        tracks: Tracks::Coherent {
            track_width: 1.8,
            class: Class::B,
        },
        envelope: 0.24,
    };
    c.bench_function("road/generate_two_tracks_200m_at_1cm", |b| {
        b.iter(|| black_box(&random).generate(100.0).unwrap())
    });
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/vehicles/tractor-semitrailer.toml");
    let overrides: Vec<String> = [
        "solver.m=[1, 2, 3]",
        "vehicle.start=-20",
        "road.class=\"B\"",
        "road.envelope=0.24",
    ]
    .map(String::from)
    .to_vec();
    let scenario = config::load(&path, &overrides).unwrap();
    let crossing = setup::crossing(&scenario).unwrap();
    c.bench_function("road/tractor_semitrailer_class_b_15_modes_run", |b| {
        b.iter(|| black_box(&crossing).run(None, 1.0).unwrap())
    });
    let mut exponential = overrides.clone();
    exponential.push("solver.integrator=\"exponential\"".to_string());
    let scenario_exp = config::load(&path, &exponential).unwrap();
    let crossing_exp = setup::crossing(&scenario_exp).unwrap();
    c.bench_function(
        "road/tractor_semitrailer_class_b_15_modes_run_exponential",
        |b| b.iter(|| black_box(&crossing_exp).run(None, 1e-3).unwrap()),
    );
    c.bench_function("road/tractor_semitrailer_class_b_15_modes_setup", |b| {
        b.iter(|| setup::crossing(black_box(&scenario)).unwrap())
    });
}

criterion_group!(benches, bench_road);
criterion_main!(benches);
