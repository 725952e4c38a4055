//! Output files that are written all together or not at all.
//!
//! What a [`Transaction`] guarantees:
//!
//! - **All or none.** Each output is written to a temporary file and moved
//!   into place only by [`Transaction::commit`], once every output of the
//!   command is complete. A command that fails, panics, or is stopped by
//!   SIGINT, SIGTERM or SIGHUP leaves every existing target byte for byte as
//!   it was, and no temporary file (nor a folder it created) behind.
//! - **Checked first.** [`Transaction::add`] validates a target before the
//!   command computes anything: its folder exists, it is not a folder, it is
//!   not the same file as another target of the transaction nor as one of
//!   its inputs (compared by canonical path, symlinks resolved, and by inode
//!   for existing files, so hard links count). Its temporary file is created
//!   there and then, so an unwritable folder is found before the work too.
//! - **Links and special files.** A symlink given as a target keeps being a
//!   link: the file it resolves to is replaced (the temporary lives in that
//!   file's folder). A device or FIFO (`/dev/null`, `mkfifo`), and any
//!   existing path under `/dev` or `/proc`, is written into (appended to),
//!   not replaced;
//!   `/dev/stdout` and `/dev/stderr` are written through the process's own
//!   streams, in order with its report. The content goes to a temporary
//!   file in the system's temporary folder first (MCAP needs `Seek`, which a
//!   FIFO lacks) and is copied in at commit; opening a FIFO waits for its
//!   reader.
//!
//! Where it stops: SIGKILL or a power cut can leave a `.NAME.PID.N.partial`
//! file beside a target; the next command that writes that target removes
//! it ([`remove_stale_temporaries`]). Commit renames the regular targets one after
//! another (after checking them again); a rename that still fails, say
//! because a target became a folder in between, leaves the targets before it
//! replaced; the error names the one that failed. Content copied into a
//! special file cannot be taken back.
//!
//! Streaming: an [`Output`] is `Write + Seek` and owned by the caller, so
//! rows can be written to several outputs as they are computed (an MCAP
//! writer can own `&mut Output`):
//!
//! ```no_run
//! # fn main() -> Result<(), bridgedyn::output::OutputError> {
//! use bridgedyn::output::Transaction;
//! use std::io::Write;
//! use std::path::Path;
//! let mut tx = Transaction::new([Path::new("case.toml")]);
//! let mut csv = tx.add("-o", Path::new("study.csv"))?;
//! let mut json = tx.add("--json", Path::new("study.json"))?;
//! // ... compute, writing as results come ...
//! csv.write_with(|w| writeln!(w, "x,y"))?;
//! json.write_with(|w| writeln!(w, "{{}}"))?;
//! tx.commit([csv, json])?;
//! # Ok(())
//! # }
//! ```

mod cleanup;
mod target;

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use target::{Identity, Kind, Resolved, Stream};

pub mod csv;
pub mod mcap;
pub mod parquet;

/// Why an output cannot be written. Every variant names the option and the
/// path as given.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The target is refused before any work: no folder, a folder, ...
    #[error("{option} {path}: {reason}")]
    Refused {
        option: String,
        path: String,
        reason: String,
    },

    /// Two targets of one command are the same file.
    #[error(
        "{option} {path} and {first_option} {first_path} are the same file; give each output \
         its own path"
    )]
    SameFile {
        option: String,
        path: String,
        first_option: String,
        first_path: String,
    },

    /// A target is one of the command's inputs.
    #[error(
        "{option} {path}: that is the input {input}; writing it would destroy it, so name another file"
    )]
    IsInput {
        option: String,
        path: String,
        input: String,
    },

    /// Writing, flushing, renaming or copying failed.
    #[error("cannot write {option} {path}: {source}")]
    Write {
        option: String,
        path: String,
        source: std::io::Error,
    },
}

/// Numbers transactions (to match outputs with theirs) and temporaries.
static NEXT: AtomicU64 = AtomicU64::new(0);

fn next_number() -> u64 {
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// The outputs of one command: added (and checked) before the work,
/// committed together after it. Dropping it uncommitted removes the folders
/// it created, if still empty; each [`Output`] removes its own temporary.
#[derive(Debug)]
pub struct Transaction {
    id: u64,
    inputs: Vec<(PathBuf, Identity)>,
    targets: Vec<(String, PathBuf, Identity)>,
    created_folders: Vec<PathBuf>,
    committed: bool,
}

/// One output being written: a temporary file, `Write + Seek`, buffered.
#[derive(Debug)]
pub struct Output {
    option: String,
    given: PathBuf,
    resolved: Resolved,
    temporary: PathBuf,
    writer: BufWriter<File>,
    transaction: u64,
    index: usize,
    done: bool,
}

impl Transaction {
    /// A transaction whose targets must not be any of `inputs` (the config,
    /// a baseline's configs, plot inputs). Installs the signal handler that
    /// removes temporaries.
    pub fn new<P: AsRef<Path>>(inputs: impl IntoIterator<Item = P>) -> Self {
        cleanup::install_signal_handler();
        let inputs = inputs
            .into_iter()
            .map(|p| {
                let p = p.as_ref();
                (p.to_path_buf(), Identity::of_input(p))
            })
            .collect();
        Self {
            id: next_number(),
            inputs,
            targets: Vec::new(),
            created_folders: Vec::new(),
            committed: false,
        }
    }

    /// Checks the target `path` of the command-line `option` (named in
    /// errors) and creates its temporary file.
    pub fn add(&mut self, option: &str, path: &Path) -> Result<Output, OutputError> {
        let resolved = target::resolve(option, path)?;
        self.refuse_inputs(option, path, &resolved.identity)?;
        self.refuse_repeats(option, path, &resolved.identity)?;
        remove_stale(&resolved);
        let temporary = temporary_path(&resolved, path);
        let file = cleanup::lock()
            .create(&temporary, |t| {
                File::options()
                    .write(true)
                    .read(true)
                    .create_new(true)
                    .open(t)
            })
            .map_err(|e| target::write_error(option, path, e))?;
        self.targets.push((
            option.to_string(),
            path.to_path_buf(),
            resolved.identity.clone(),
        ));
        Ok(Output {
            option: option.to_string(),
            given: path.to_path_buf(),
            resolved,
            temporary,
            writer: BufWriter::new(file),
            transaction: self.id,
            index: self.targets.len() - 1,
            done: false,
        })
    }

    /// Creates `folder` (and its missing parents) for outputs to go in; they
    /// are removed again, if empty, unless the transaction commits.
    pub fn create_folder(&mut self, option: &str, folder: &Path) -> Result<(), OutputError> {
        let missing: Vec<PathBuf> = folder
            .ancestors()
            .filter(|a| !a.as_os_str().is_empty() && !a.exists())
            .map(Path::to_path_buf)
            .collect();
        for dir in missing.iter().rev() {
            let mut live = cleanup::lock();
            std::fs::create_dir(dir).map_err(|e| target::write_error(option, folder, e))?;
            live.created_folder(dir);
            self.created_folders.push(dir.clone());
        }
        Ok(())
    }

    /// Moves every output into place. `outputs` must be exactly those this
    /// transaction added. Each is flushed and synced first; any failure
    /// before the renames leaves every target as it was.
    ///
    /// # Panics
    ///
    /// If `outputs` are not exactly the outputs added to this transaction
    /// (a bug in the command, not a user error).
    pub fn commit(mut self, outputs: impl IntoIterator<Item = Output>) -> Result<(), OutputError> {
        let mut outputs: Vec<Output> = outputs.into_iter().collect();
        outputs.sort_by_key(|o| o.index);
        let complete = outputs.len() == self.targets.len()
            && outputs
                .iter()
                .enumerate()
                .all(|(k, o)| o.transaction == self.id && o.index == k);
        assert!(complete, "commit needs every output of its transaction");
        for output in &mut outputs {
            output.finish()?;
        }
        for output in &outputs {
            output.check_target_again()?;
        }
        rename_regular(&mut outputs)?;
        for output in &mut outputs {
            if output.resolved.kind != Kind::Regular {
                output.copy_into_special()?;
            }
        }
        cleanup::lock().forget_folders(&self.created_folders);
        self.committed = true;
        Ok(())
    }

    fn refuse_inputs(&self, option: &str, path: &Path, id: &Identity) -> Result<(), OutputError> {
        match self.inputs.iter().find(|(_, input)| input.same_as(id)) {
            Some((input, _)) => Err(OutputError::IsInput {
                option: option.to_string(),
                path: path.display().to_string(),
                input: input.display().to_string(),
            }),
            None => Ok(()),
        }
    }

    fn refuse_repeats(&self, option: &str, path: &Path, id: &Identity) -> Result<(), OutputError> {
        match self.targets.iter().find(|(_, _, other)| other.same_as(id)) {
            Some((first_option, first_path, _)) => Err(OutputError::SameFile {
                option: option.to_string(),
                path: path.display().to_string(),
                first_option: first_option.clone(),
                first_path: first_path.display().to_string(),
            }),
            None => Ok(()),
        }
    }
}

impl Drop for Transaction {
    fn drop(&mut self) {
        if !self.committed {
            cleanup::lock().remove_folders(&self.created_folders);
        }
    }
}

/// Renames the regular outputs over their targets, under the registry's
/// lock so that a signal waits for the last rename.
fn rename_regular(outputs: &mut [Output]) -> Result<(), OutputError> {
    let mut live = cleanup::lock();
    for output in outputs.iter_mut() {
        if output.resolved.kind != Kind::Regular {
            continue;
        }
        keep_permissions(&output.temporary, &output.resolved.path);
        std::fs::rename(&output.temporary, &output.resolved.path).map_err(|e| output.error(e))?;
        live.forget(&output.temporary);
        output.done = true;
    }
    Ok(())
}

/// Gives the temporary the permissions of the file it replaces.
fn keep_permissions(temporary: &Path, target: &Path) {
    if let Ok(meta) = std::fs::metadata(target) {
        let _ = std::fs::set_permissions(temporary, meta.permissions());
    }
}

/// Removes what an earlier process under SIGKILL or a power cut left beside
/// the file `path` names (symlinks followed): its `.NAME.PID.N.partial`
/// temporaries whose process is gone. A command calls it for a target it
/// may not add ([`Transaction::add`] does it for every target).
pub fn remove_stale_temporaries(path: &Path) {
    if let Ok(resolved) = target::resolve("", path) {
        remove_stale(&resolved);
    }
}

/// [`remove_stale_temporaries`] of a resolved target. A process is gone when
/// `/proc` has no entry for its PID; without `/proc` nothing is removed. Two
/// machines writing one target on a shared folder would see each other's
/// temporaries as stale, which is why a study gives each shard its own
/// output.
fn remove_stale(resolved: &Resolved) {
    if resolved.kind != Kind::Regular || !Path::new("/proc/self").exists() {
        return;
    }
    let (Some(folder), Some(name)) = (resolved.path.parent(), resolved.path.file_name()) else {
        return;
    };
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    let prefix = format!(".{}.", name.to_string_lossy());
    let this = std::process::id();
    for entry in entries.flatten() {
        let file = entry.file_name();
        let file = file.to_string_lossy();
        let Some((pid, number)) = file
            .strip_prefix(&prefix)
            .and_then(|rest| rest.strip_suffix(".partial"))
            .and_then(|middle| middle.split_once('.'))
        else {
            continue;
        };
        let numeric = !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit());
        if let (Ok(pid), true) = (pid.parse::<u32>(), numeric)
            && pid != this
            && !Path::new("/proc").join(pid.to_string()).exists()
        {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// `.NAME.PID.N.partial` in the resolved target's folder, or in the system's
/// temporary folder for a special file.
fn temporary_path(resolved: &Resolved, given: &Path) -> PathBuf {
    let name = resolved
        .path
        .file_name()
        .or_else(|| given.file_name())
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let folder = match resolved.kind {
        Kind::Special | Kind::Stream(_) => std::env::temp_dir(),
        Kind::Regular => resolved
            .path
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf),
    };
    folder.join(format!(
        ".{name}.{}.{}.partial",
        std::process::id(),
        next_number()
    ))
}

impl Output {
    /// The error of a failed write to this output, naming its option and path.
    pub fn error(&self, source: std::io::Error) -> OutputError {
        target::write_error(&self.option, &self.given, source)
    }

    /// Runs `fill` on this output, naming the output in its error. Can be
    /// called as often as needed, e.g. once per streamed row.
    pub fn write_with(
        &mut self,
        fill: impl FnOnce(&mut Self) -> std::io::Result<()>,
    ) -> Result<(), OutputError> {
        fill(self).map_err(|e| self.error(e))
    }

    /// The option this output was given with, e.g. `-o`.
    pub fn option(&self) -> &str {
        &self.option
    }

    /// The path as given on the command line.
    pub fn path(&self) -> &Path {
        &self.given
    }

    fn finish(&mut self) -> Result<(), OutputError> {
        let synced = self.writer.flush().and_then(|()| {
            if self.resolved.kind == Kind::Regular {
                self.writer.get_ref().sync_all()
            } else {
                Ok(())
            }
        });
        synced.map_err(|e| self.error(e))
    }

    /// A regular target that became a folder since it was added is refused
    /// before any rename.
    fn check_target_again(&self) -> Result<(), OutputError> {
        if self.resolved.kind == Kind::Regular && self.resolved.path.is_dir() {
            return Err(OutputError::Refused {
                option: self.option.clone(),
                path: self.given.display().to_string(),
                reason: "it has become a folder; nothing was written".into(),
            });
        }
        Ok(())
    }

    fn copy_into_special(&mut self) -> Result<(), OutputError> {
        let copied = (|| {
            let mut source = self.writer.get_ref();
            source.seek(SeekFrom::Start(0))?;
            match self.resolved.kind {
                Kind::Stream(Stream::Stdout) => copy_into(&mut source, &mut std::io::stdout()),
                Kind::Stream(Stream::Stderr) => copy_into(&mut source, &mut std::io::stderr()),
                _ => {
                    // Appending, for a /dev/fd/N that is a regular file.
                    let target = File::options().append(true).open(&self.resolved.path)?;
                    copy_into(&mut source, &mut &target)
                }
            }
        })();
        copied.map_err(|e| self.error(e))?;
        cleanup::lock().remove(&self.temporary);
        self.done = true;
        Ok(())
    }
}

fn copy_into(source: &mut impl std::io::Read, target: &mut impl Write) -> std::io::Result<()> {
    std::io::copy(source, target)?;
    target.flush()
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.writer.write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }
}

impl Seek for Output {
    fn seek(&mut self, position: SeekFrom) -> std::io::Result<u64> {
        self.writer.seek(position)
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if !self.done {
            cleanup::lock().remove(&self.temporary);
        }
    }
}

/// Writes every `(option, path, bytes)`, or none of them: the convenience
/// for contents already in memory. The targets are checked against each
/// other and against `inputs`.
pub fn write_all_or_none<P: AsRef<Path>>(
    inputs: impl IntoIterator<Item = P>,
    files: &[(&str, &Path, &[u8])],
) -> Result<(), OutputError> {
    let mut tx = Transaction::new(inputs);
    let mut outputs = Vec::with_capacity(files.len());
    for (option, path, _) in files {
        outputs.push(tx.add(option, path)?);
    }
    for (output, (_, _, bytes)) in outputs.iter_mut().zip(files) {
        output.write_with(|w| w.write_all(bytes))?;
    }
    tx.commit(outputs)
}
