//! Drawing figures: the crowded Fig. 8 spectrum (36 lines of 19 points in six
//! panels) and the Fig. 11 history (7 lines of 169 points), from data
//! in memory to SVG text, and the SVG rasterised to a 1920 px PNG.

use bridgedyn::commands::{run as run_command, sweep as sweep_command};
use bridgedyn::plot::history::{self, History};
use bridgedyn::plot::spectrum::{self, SweepTable};
use bridgedyn::plot::{png, svg};
use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;

fn config(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs/paper")
        .join(name);
    std::fs::read_to_string(path).unwrap()
}

fn bench_plot(c: &mut Criterion) {
    let text = config("fig08.toml");
    let outcome = sweep_command::compute(&text, "fig08.toml", &[], &[], Some(1)).unwrap();
    let mut csv = Vec::new();
    sweep_command::write_csv(&outcome, &mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();

    let scenario = bridgedyn::config::parse(&config("fig11.toml"), "fig11.toml", &[]).unwrap();
    let run = run_command::compute(&scenario, true).unwrap();
    let mut mcap = std::io::Cursor::new(Vec::new());
    run_command::write_run_mcap(&mut mcap, &scenario, &run).unwrap();
    let mcap = mcap.into_inner();

    let mut group = c.benchmark_group("plot");
    group.sample_size(20);
    group.bench_function("fig08_csv_to_svg", |b| {
        b.iter(|| {
            let table = SweepTable::parse(&csv, "fig08.csv").unwrap();
            let figure = spectrum::figure(&table, None, "Fig. 8").unwrap();
            svg::render(&figure).unwrap()
        })
    });
    group.bench_function("fig11_mcap_to_svg", |b| {
        b.iter(|| {
            let history = History::parse(&mcap, "fig11.mcap").unwrap();
            svg::render(&history::figure(&history, "Fig. 11")).unwrap()
        })
    });
    let table = SweepTable::parse(&csv, "fig08.csv").unwrap();
    let drawn = svg::render(&spectrum::figure(&table, None, "Fig. 8").unwrap()).unwrap();
    group.bench_function("fig08_svg_to_png", |b| {
        b.iter(|| png::render(&drawn).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench_plot);
criterion_main!(benches);
