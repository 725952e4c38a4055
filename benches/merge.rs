//! What `merge`'s checks cost: a 10,100-case study of Fig. 2's load (101
//! speeds times 100 mass ratios, three points: 30,300 rows) in three parts,
//! CSV and Parquet, merged by `bridgedyn merge` (every row checked against
//! its manifest, then written) against the same parts copied unchecked into
//! the same kind of output: line by line as `merge` did before the checks,
//! and (CSV) in the merge's own 1 MiB blocks; and the checks alone (read,
//! check, hash; nothing written).

use bridgedyn::output::Transaction;
use bridgedyn::output::parquet::{ParquetPart, ParquetSink};
use bridgedyn::shard::check;
use bridgedyn::shard::{Manifest, manifest_path};
use clap::Parser;
use criterion::{Criterion, criterion_group, criterion_main};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

const SHARDS: usize = 3;

fn bridgedyn(args: &[&str]) {
    let cli =
        bridgedyn::cli::Cli::parse_from(std::iter::once("bridgedyn").chain(args.iter().copied()));
    bridgedyn::run(&cli, &mut std::io::sink()).unwrap();
}

/// The study's parts in `format`, swept once into the bench's folder.
fn parts(format: &str) -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench_merge");
    std::fs::create_dir_all(&dir).unwrap();
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/fig02.toml");
    (1..=SHARDS)
        .map(|k| {
            let part = dir.join(format!("part-{k}.{format}"));
            let shard = format!("{k}/{SHARDS}");
            bridgedyn(&[
                "sweep",
                config.to_str().unwrap(),
                "--grid",
                "load.speed_parameter=0.05:0.5:0.0045",
                "--grid",
                "load.mass_ratio=0.01:1:0.01",
                "--shard",
                &shard,
                "--resume",
                "-o",
                part.to_str().unwrap(),
            ]);
            part
        })
        .collect()
}

/// The parts' rows copied under one header, unchecked, as `merge` did
/// before its checks.
fn copy_csv_unchecked(parts: &[PathBuf], output: &Path) {
    let mut outputs = Transaction::new(parts.iter());
    let mut csv = outputs.add("-o", output).unwrap();
    for (k, path) in parts.iter().enumerate() {
        let mut reader = BufReader::new(std::fs::File::open(path).unwrap());
        let mut line = Vec::new();
        reader.read_until(b'\n', &mut line).unwrap();
        if k == 0 {
            csv.write_with(|w| w.write_all(&line)).unwrap();
        }
        loop {
            line.clear();
            if reader.read_until(b'\n', &mut line).unwrap() == 0 {
                break;
            }
            csv.write_with(|w| w.write_all(&line)).unwrap();
        }
    }
    outputs.commit([csv]).unwrap();
}

/// The parts' bytes copied in blocks of 1 MiB under the first part's
/// header, unchecked and unhashed: the merge's own copy without its checks.
fn copy_csv_blocks_unchecked(parts: &[PathBuf], output: &Path) {
    use std::io::Read;
    let mut outputs = Transaction::new(parts.iter());
    let mut csv = outputs.add("-o", output).unwrap();
    let mut block = vec![0u8; 1 << 20];
    for (k, path) in parts.iter().enumerate() {
        let mut file = std::fs::File::open(path).unwrap();
        let mut first = true;
        loop {
            let read = file.read(&mut block).unwrap();
            if read == 0 {
                break;
            }
            let from = match (first, k) {
                (true, k) if k > 0 => block.iter().position(|&b| b == b'\n').unwrap() + 1,
                _ => 0,
            };
            first = false;
            csv.write_with(|w| w.write_all(&block[from..read])).unwrap();
        }
    }
    outputs.commit([csv]).unwrap();
}

fn copy_parquet_unchecked(parts: &[PathBuf], output: &Path) {
    let opened: Vec<ParquetPart> = parts
        .iter()
        .map(|p| ParquetPart::open(p).unwrap())
        .collect();
    let mut outputs = Transaction::new(parts.iter());
    let mut file = outputs.add("-o", output).unwrap();
    {
        let first = &opened[0];
        let mut sink =
            ParquetSink::new(&mut file, first.names.clone(), first.kinds.clone()).unwrap();
        for part in &opened {
            part.rows(
                &mut |row| sink.push(row).map_err(|e| e.to_string()),
                &|why| why,
            )
            .unwrap();
        }
        sink.finish(&first.manifest).unwrap();
    }
    outputs.commit([file]).unwrap();
}

fn bench_merge(c: &mut Criterion) {
    let mut group = c.benchmark_group("merge_10100_cases");
    group.sample_size(20);
    let csv = parts("csv");
    let merged = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench_merge/merged.csv");
    let names: Vec<&str> = csv.iter().map(|p| p.to_str().unwrap()).collect();
    let merge_args = |output: &Path| {
        let mut args = vec!["merge"];
        args.extend(names.iter().copied());
        args.extend(["-o", output.to_str().unwrap()]);
        args.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let args = merge_args(&merged);
    group.bench_function("csv/merge_checked", |b| {
        b.iter(|| bridgedyn(&args.iter().map(String::as_str).collect::<Vec<_>>()))
    });
    group.bench_function("csv/copy_unchecked", |b| {
        b.iter(|| copy_csv_unchecked(&csv, &merged))
    });
    group.bench_function("csv/block_copy_unchecked", |b| {
        b.iter(|| copy_csv_blocks_unchecked(&csv, &merged))
    });
    let manifests: Vec<Manifest> = csv
        .iter()
        .map(|p| Manifest::read(&manifest_path(p), p).unwrap())
        .collect();
    group.bench_function("csv/checks_alone", |b| {
        b.iter(|| {
            for (path, manifest) in csv.iter().zip(&manifests) {
                check::csv_part(path, manifest, &mut |_| Ok(())).unwrap();
            }
        })
    });
    let parquet = parts("parquet");
    let merged = merged.with_extension("parquet");
    let names: Vec<String> = parquet.iter().map(|p| p.display().to_string()).collect();
    let mut args = vec!["merge".to_string()];
    args.extend(names);
    args.extend(["-o".to_string(), merged.display().to_string()]);
    group.bench_function("parquet/merge_checked", |b| {
        b.iter(|| bridgedyn(&args.iter().map(String::as_str).collect::<Vec<_>>()))
    });
    group.bench_function("parquet/copy_unchecked", |b| {
        b.iter(|| copy_parquet_unchecked(&parquet, &merged))
    });
    group.finish();
}

criterion_group!(benches, bench_merge);
criterion_main!(benches);
