//! `bridgedyn merge`: the shards of one sweep, checked by their manifests
//! ([`crate::shard`]) and every row against its manifest
//! ([`crate::shard::check`]), joined under one header in shard order. The
//! rows of a case do not depend on the shard that ran it, so the result is
//! byte for byte the unsharded sweep's. Each part is streamed through its
//! check into the output, which is committed only when every part passed,
//! so memory does not grow with the study and a refused merge writes
//! nothing.

use crate::Error;
use crate::cli::MergeArgs;
use crate::commands::sweep::is_parquet;
use crate::output::Transaction;
use crate::output::parquet::{ParquetPart, ParquetSink};
use crate::shard::check;
use crate::shard::content::ContentHash;
use crate::shard::{Manifest, check_parts, manifest_path};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Runs `bridgedyn merge`.
pub fn run(args: &MergeArgs, out: &mut impl Write) -> Result<(), Error> {
    let parquet = is_parquet(&args.output);
    if let Some(other) = args.parts.iter().find(|p| is_parquet(p) != parquet) {
        return Err(Error::Usage(format!(
            "{}: merge joins parts of the output's own format ({} here): give the parts as {}",
            other.display(),
            if parquet { "Parquet" } else { "CSV" },
            if parquet { ".parquet" } else { ".csv" }
        )));
    }
    if parquet {
        return merge_parquet(args, out);
    }
    let parts = args
        .parts
        .iter()
        .map(|p| Ok((p.clone(), Manifest::read(&manifest_path(p), p)?)))
        .collect::<Result<Vec<(PathBuf, Manifest)>, Error>>()?;
    let parts = check_parts(parts)?;
    let first = parts[0].1.clone();
    let mut outputs = Transaction::new(args.parts.iter());
    let mut csv = outputs.add("-o", &args.output)?;
    let mut sidecar = outputs.add("-o (its manifest)", &manifest_path(&args.output))?;
    let mut content = ContentHash::default();
    let mut rows = 0usize;
    for (k, (path, manifest)) in parts.iter().enumerate() {
        rows += check::csv_part(path, manifest, &mut |block| {
            // The first part's header heads the merge; the others' are dropped.
            let from = if k == 0 { 0 } else { block.header };
            content.shared(block, from);
            Ok(csv.write_with(|w| w.write_all(&block.bytes[from..]))?)
        })?;
        content.add_case_runs(&manifest.case_rows);
    }
    let merged = content.finish().into_manifest(&whole(&parts));
    sidecar.write_with(|w| w.write_all(merged.to_json().as_bytes()))?;
    outputs.commit([csv, sidecar])?;
    writeln!(
        out,
        "{} parts, {} cases, {rows} rows merged into {}",
        parts.len(),
        first.total,
        args.output.display()
    )
    .map_err(|source| Error::Output {
        what: "standard output".into(),
        source,
    })
}

/// The whole study's manifest from its parts': shard 1 of 1, their
/// failures added up, the first exit code that is not 0.
fn whole(parts: &[(PathBuf, Manifest)]) -> Manifest {
    let first = &parts[0].1;
    Manifest {
        shard: 1,
        shards: 1,
        cases: [0, first.total],
        failed: parts.iter().map(|(_, m)| m.failed).sum(),
        exit_code: parts
            .iter()
            .map(|(_, m)| m.exit_code)
            .find(|&c| c != 0)
            .unwrap_or(0),
        ..first.clone()
    }
}

/// Merges Parquet parts: each checked by the manifest in its metadata and
/// by its columns, their rows rewritten in shard order.
fn merge_parquet(args: &MergeArgs, out: &mut impl Write) -> Result<(), Error> {
    let refuse = |path: &Path, why: String| Error::Usage(format!("{}: {why}", path.display()));
    let mut opened = Vec::new();
    for path in &args.parts {
        opened.push((
            path.clone(),
            ParquetPart::open(path).map_err(|why| refuse(path, why))?,
        ));
    }
    let manifests = opened
        .iter()
        .map(|(p, part)| (p.clone(), part.manifest.clone()))
        .collect();
    let order = check_parts(manifests)?;
    let (first_path, first) = (&opened[0].0, &opened[0].1);
    if let Some((path, _)) = opened
        .iter()
        .find(|(_, p)| p.names != first.names || p.kinds != first.kinds)
    {
        return Err(refuse(
            path,
            format!(
                "its columns differ from {}'s: not a part of the same sweep",
                first_path.display()
            ),
        ));
    }
    let mut outputs = Transaction::new(args.parts.iter());
    let mut file = outputs.add("-o", &args.output)?;
    let manifest = whole(&order);
    let mut rows = 0usize;
    {
        let failed = |source: std::io::Error| Error::Output {
            what: format!("-o {}", args.output.display()),
            source,
        };
        let mut sink = ParquetSink::new(&mut file, first.names.clone(), first.kinds.clone())
            .map_err(failed)?;
        for (path, _) in &order {
            let part = &opened.iter().find(|(p, _)| p == path).expect("checked").1;
            rows += check::parquet_part(path, part, &mut |row| sink.push(row).map_err(failed))?;
            sink.add_case_runs(&part.manifest.case_rows);
        }
        sink.finish(&manifest).map_err(failed)?;
    }
    outputs.commit([file])?;
    writeln!(
        out,
        "{} parts, {} cases, {rows} rows merged into {}",
        order.len(),
        manifest.total,
        args.output.display()
    )
    .map_err(|source| Error::Output {
        what: "standard output".into(),
        source,
    })
}
