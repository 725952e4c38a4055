//! Cost of computing plate modes: the paper's case (m = 1, five modes), a
//! harmonic sweep on the hyperbolic branch, and the Rayleigh-Ritz check for
//! comparison.

use criterion::{Criterion, criterion_group, criterion_main};
use plate_modes::{Plate, modes, ritz};
use std::hint::black_box;

fn beam_and_slab() -> Plate {
    Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap()
}

fn bench_modes(c: &mut Criterion) {
    let paper = beam_and_slab();
    c.bench_function("modes/beam_and_slab_m1_n5", |b| {
        b.iter(|| modes(black_box(&paper), 1, 5).unwrap())
    });
    let isotropic = Plate::new(5.0, 5.0, 1.0, 1.0, 1.0, 0.3, 1.0).unwrap();
    c.bench_function("modes/isotropic_nu03_m1to20_n10", |b| {
        b.iter(|| {
            (1..=20)
                .map(|m| modes(black_box(&isotropic), m, 10).unwrap().len())
                .sum::<usize>()
        })
    });
    let degree = ritz::default_degree(&paper, 1, 5);
    c.bench_function("ritz/beam_and_slab_m1_n5", |b| {
        b.iter(|| ritz::ritz_modes(black_box(&paper), 1, 5, degree).unwrap())
    });
}

criterion_group!(benches, bench_modes);
criterion_main!(benches);
