//! One paper case: the beam-and-slab bridge under the Fig. 11 load (eccentric
//! lane, α = 0.174, δ1 = 0.6, δ2 = 1), five modes, three output points, at
//! defaults (the engine's own step) and at the paper's step. `crossing` is
//! the compute of one case once the deck (modes and static tables) exists,
//! shared across a sweep; `setup` builds those.

use bridgedyn::config;
use bridgedyn::engine::setup;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

fn bench_run(c: &mut Criterion) {
    let overrides: Vec<String> = [
        "load.lane=0.45",
        "load.speed_parameter=0.174",
        "load.frequency_ratio=0.6",
        "load.mass_ratio=1.0",
    ]
    .map(String::from)
    .to_vec();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/beam-and-slab.toml");
    let scenario = config::load(&path, &overrides).unwrap();
    c.bench_function("run/setup_modes_and_tables", |b| {
        b.iter(|| setup::deck(black_box(&scenario)).unwrap())
    });
    let deck = Arc::new(setup::deck(&scenario).unwrap());
    c.bench_function("run/setup_crossing_on_a_shared_deck", |b| {
        b.iter(|| setup::crossing_on(deck.clone(), black_box(&scenario)).unwrap())
    });
    let max_error = scenario.solver.max_error;
    let crossing = setup::crossing_on(deck.clone(), &scenario).unwrap();
    c.bench_function("run/crossing_fig11_at_defaults", |b| {
        b.iter(|| black_box(&crossing).run(None, max_error).unwrap())
    });
    let mut fixed = scenario.clone();
    fixed.solver.integration = config::Integration::Fixed { step: 0.1 };
    let crossing = setup::crossing_on(deck, &fixed).unwrap();
    c.bench_function("run/crossing_fig11_at_step_0.1", |b| {
        b.iter(|| black_box(&crossing).run(None, max_error).unwrap())
    });
}

criterion_group!(benches, bench_run);
criterion_main!(benches);
