//! Cost of the static influence series: building the lines of the paper's
//! eccentric case (three midspan points), tabulating them, and reading them
//! back along the path of the load, tabulated and directly.

use criterion::{Criterion, criterion_group, criterion_main};
use plate_modes::Plate;
use quasistatic::{InfluenceTable, Patch, Point, SeriesParams, influence_lines};
use std::hint::black_box;

fn bench_statics(c: &mut Criterion) {
    let plate = Plate::new(20.0, 10.0, 6.25e8, 6.25e6, 2.5e7, 0.0, 90.0).unwrap();
    let patch = Patch {
        lane: 0.45,
        half_side: 0.025,
    };
    let points = [-0.45, 0.0, 0.45].map(|y| Point { x: 0.5, y });
    let params = SeriesParams::default();
    c.bench_function("statics/lines_beam_and_slab_eccentric_3_points", |b| {
        b.iter(|| influence_lines(black_box(&plate), &patch, &points, &params).unwrap())
    });
    let lines = influence_lines(&plate, &patch, &points, &params).unwrap();
    let all: Vec<_> = lines
        .iter()
        .flat_map(|l| [&l.deflection, &l.moment_x])
        .collect();
    c.bench_function("statics/tables_6_lines", |b| {
        b.iter(|| {
            all.iter()
                .map(|line| InfluenceTable::new(line, 1e-10))
                .collect::<Vec<_>>()
        })
    });
    let tables: Vec<_> = all
        .iter()
        .map(|line| InfluenceTable::new(line, 1e-10))
        .collect();
    let positions: Vec<f64> = (0..1000).map(|i| f64::from(i) / 999.0).collect();
    c.bench_function("statics/table_eval_1000_positions", |b| {
        b.iter(|| {
            positions
                .iter()
                .map(|&x| tables[5].eval(black_box(x)))
                .sum::<f64>()
        })
    });
    c.bench_function("statics/series_eval_1000_positions", |b| {
        b.iter(|| {
            positions
                .iter()
                .map(|&x| all[5].eval(black_box(x)))
                .sum::<f64>()
        })
    });
}

criterion_group!(benches, bench_statics);
criterion_main!(benches);
