//! Unilateral contact's cost: the tractor-semitrailer on the beam-and-slab
//! bridge (`m = 1..3`, `n = 5`, 3 points, 0.24 m envelope, from 20 m before
//! the bridge), run and companion, under linear and unilateral contact. On
//! class B at 20 m/s no wheel flies, so the difference is what looking for
//! switches costs; on class D at 30 m/s wheels fly, and each flight costs
//! its restarts.

use bridgedyn::config;
use bridgedyn::engine::{Crossing, setup};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

fn crossing(extra: &[&str]) -> Crossing {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/vehicles/tractor-semitrailer.toml");
    let mut overrides: Vec<String> = [
        "solver.m=[1, 2, 3]",
        "vehicle.start=-20",
        "road.envelope=0.24",
    ]
    .map(String::from)
    .to_vec();
    overrides.extend(extra.iter().map(|s| s.to_string()));
    let scenario = config::load(&path, &overrides).unwrap();
    setup::crossing(&scenario).unwrap()
}

fn bench_contact(c: &mut Criterion) {
    let cases = [
        ("class_b_20ms_linear", vec!["road.class=\"B\""]),
        (
            "class_b_20ms_unilateral",
            vec!["road.class=\"B\"", "solver.contact=\"unilateral\""],
        ),
        (
            "class_d_30ms_linear",
            vec!["road.class=\"D\"", "vehicle.speed=30", "solver.step=0.05"],
        ),
        (
            "class_d_30ms_unilateral",
            vec![
                "road.class=\"D\"",
                "vehicle.speed=30",
                "solver.step=0.05",
                "solver.contact=\"unilateral\"",
            ],
        ),
    ];
    for (name, extra) in cases {
        let crossing = crossing(&extra);
        let run = crossing.run(None, 1.0).unwrap();
        eprintln!(
            "{name}: {} flights, {} + {} steps",
            run.estimate.flights.len(),
            run.steps.0,
            run.steps.1
        );
        c.bench_function(&format!("contact/tractor_semitrailer_{name}"), |b| {
            b.iter(|| black_box(&crossing).run(None, 1.0).unwrap())
        });
    }
}

criterion_group!(benches, bench_contact);
criterion_main!(benches);
