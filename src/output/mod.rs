//! Writing output files safely.
//!
//! Every file is written to a temporary file in the target folder and renamed
//! over the final name only when it is complete, so a run that fails or is
//! killed half-way never leaves a truncated file under the final name, and an
//! existing file is replaced only by a complete one.

use crate::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `path` through `fill`, atomically.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let temporary = temporary_path(path)?;
    if let Err(source) =
        write_temporary(&temporary, fill).and_then(|()| std::fs::rename(&temporary, path))
    {
        let _ = std::fs::remove_file(&temporary);
        return Err(output_error(path, source));
    }
    Ok(())
}

/// Writes every `(path, bytes)`, or none of them when any cannot be written:
/// all go to temporary files first and are renamed only when all are
/// complete.
pub fn write_all_or_none(files: &[(PathBuf, &[u8])]) -> Result<(), Error> {
    if let Some((path, _)) = files.iter().find(|(p, _)| p.is_dir()) {
        return Err(output_error(
            path,
            std::io::Error::new(std::io::ErrorKind::IsADirectory, "it is a folder"),
        ));
    }
    let mut written: Vec<PathBuf> = Vec::with_capacity(files.len());
    let clean = |temporaries: &[PathBuf]| {
        for t in temporaries {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, bytes) in files {
        let temporary = match temporary_path(path) {
            Ok(t) => t,
            Err(e) => {
                clean(&written);
                return Err(e);
            }
        };
        if let Err(source) = write_temporary(&temporary, |w| w.write_all(bytes)) {
            let _ = std::fs::remove_file(&temporary);
            clean(&written);
            return Err(output_error(path, source));
        }
        written.push(temporary);
    }
    for (k, ((path, _), temporary)) in files.iter().zip(&written).enumerate() {
        if let Err(source) = std::fs::rename(temporary, path) {
            clean(&written[k..]);
            return Err(output_error(path, source));
        }
    }
    Ok(())
}

fn output_error(path: &Path, source: std::io::Error) -> Error {
    Error::Output {
        what: path.display().to_string(),
        source,
    }
}

/// `.NAME.PID.partial` beside `path`.
fn temporary_path(path: &Path) -> Result<PathBuf, Error> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| {
        output_error(
            path,
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
        )
    })?;
    Ok(folder.join(format!(
        ".{}.{}.partial",
        name.to_string_lossy(),
        std::process::id()
    )))
}

fn write_temporary(
    temporary: &Path,
    fill: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let file = std::fs::File::create(temporary)?;
    let mut writer = std::io::BufWriter::new(file);
    fill(&mut writer)?;
    writer.flush()?;
    writer.get_ref().sync_all()
}

pub mod mcap;
