//! Studies split across processes and machines: the K-th of N contiguous
//! blocks of a study's cases (`sweep --shard K/N`, or `--shard auto` from a
//! Slurm job array), the manifest each part carries, and what `merge`
//! checks before it joins the parts.
//!
//! Shard `K` of `N` over a study of `C` cases runs the cases
//! `⌊(K − 1) C / N⌋ ≤ i < ⌊K C / N⌋`: the blocks are disjoint, contiguous,
//! cover the study in order, and differ in size by at most one case.
//!
//! A part's manifest names its study by a SHA-256 hash of everything that
//! decides its rows: bridgedyn's version, the config's text, the `--set`
//! overrides and the grids (keys and values, in order). Two parts merge only
//! if their hashes agree. The manifest also knows its part's rows: how many,
//! and a SHA-256 of their content ([`check`]), so that `merge` and
//! `--resume` refuse a part that was cut, edited or paired with another
//! part's manifest.

pub mod check;
pub mod content;
pub mod records;

use crate::Error;
use crate::sweep::Grid;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Slurm's job-array variables that `--shard auto` reads: the first three
/// always, the last two when Slurm sets them (`sbatch --array=MIN-MAX:STEP`;
/// Slurm's job-array documentation, slurm.schedmd.com/job_array.html).
pub const SLURM_VARIABLES: [&str; 5] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_MAX",
    "SLURM_ARRAY_TASK_STEP",
];

/// One shard: the `k`-th of `n`, from 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// `K`, from 1 to `n`.
    pub k: usize,
    /// `N`.
    pub n: usize,
}

impl Shard {
    /// `K/N`, or `auto` from Slurm's job-array variables, read by `variable`.
    pub fn parse(spec: &str, variable: &dyn Fn(&str) -> Option<String>) -> Result<Self, Error> {
        if spec == "auto" {
            return Self::from_slurm(variable);
        }
        let usage = || {
            Error::Usage(format!(
                "--shard {spec}: give K/N, the K-th of N blocks of the study's cases (1 <= K <= \
                 N, e.g. --shard 3/8), or auto under a Slurm job array"
            ))
        };
        let (k, n) = spec.split_once('/').ok_or_else(usage)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| usage())?,
            n.trim().parse().map_err(|_| usage())?,
        );
        if n == 0 || k == 0 || k > n {
            return Err(usage());
        }
        Ok(Self { k, n })
    }

    /// From Slurm's job-array variables: task `ID = MIN + (K − 1)·STEP` of
    /// `N = COUNT` tasks, with `COUNT = (MAX − MIN)/STEP + 1` checked when
    /// `MAX` is set (`STEP` is 1 when unset). A set of variables that does
    /// not describe such an array is refused, naming them, rather than
    /// guessed: a list (`--array=1,4,6`) has no step to read.
    fn from_slurm(variable: &dyn Fn(&str) -> Option<String>) -> Result<Self, Error> {
        let read = |name: &str| -> Result<Option<usize>, Error> {
            let Some(text) = variable(name) else {
                return Ok(None);
            };
            text.trim().parse().map(Some).map_err(|_| {
                Error::Usage(format!(
                    "--shard auto: {name} = {text:?} is not a non-negative integer"
                ))
            })
        };
        let required = |name: &str| -> Result<usize, Error> {
            read(name)?.ok_or_else(|| {
                Error::Usage(format!(
                    "--shard auto: {name} is not set; auto reads Slurm's job-array variables \
                     ({}), so run it as a task of `sbatch --array=1-N`, or give --shard K/N",
                    SLURM_VARIABLES.join(", ")
                ))
            })
        };
        let [id_name, min_name, count_name, max_name, step_name] = SLURM_VARIABLES;
        let (id, min, count) = (
            required(id_name)?,
            required(min_name)?,
            required(count_name)?,
        );
        let step = read(step_name)?.unwrap_or(1);
        let refuse = |why: String| {
            Err(Error::Usage(format!(
                "--shard auto: {why}; auto needs an array MIN-MAX or MIN-MAX:STEP (no list): \
                 give --shard K/N otherwise"
            )))
        };
        if step == 0 || count == 0 {
            return refuse(format!(
                "{step_name} = {step} and {count_name} = {count} make no array"
            ));
        }
        if let Some(max) = read(max_name)? {
            let consistent =
                max >= min && (max - min) % step == 0 && (max - min) / step + 1 == count;
            if !consistent {
                return refuse(format!(
                    "{min_name} = {min}, {max_name} = {max}, {step_name} = {step} and \
                     {count_name} = {count} disagree (COUNT must be (MAX - MIN)/STEP + 1)"
                ));
            }
        }
        if id < min || (id - min) % step != 0 || (id - min) / step >= count {
            return refuse(format!(
                "{id_name} = {id} is not one of the {count_name} = {count} tasks \
                 {min_name} + k {step_name} ({min} + k {step})"
            ));
        }
        Ok(Self {
            k: (id - min) / step + 1,
            n: count,
        })
    }

    /// Its cases in a study of `total`.
    pub fn range(&self, total: usize) -> Range<usize> {
        let at = |k: usize| ((k as u128 * total as u128) / self.n as u128) as usize;
        at(self.k - 1)..at(self.k)
    }
}

/// What a part of a study says of itself, beside its rows.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// The version that wrote it.
    pub bridgedyn: String,
    /// The study's hash, hexadecimal.
    pub study: String,
    /// `K`.
    pub shard: usize,
    /// `N`.
    pub shards: usize,
    /// Its cases, `[first, end)`.
    pub cases: [usize; 2],
    /// The study's cases.
    pub total: usize,
    /// The swept keys.
    pub keys: Vec<String>,
    /// Its cases that failed (rows with `status = error`), once run.
    #[serde(default)]
    pub failed: usize,
    /// The exit code its sweep ended with (0, or the first failed case's).
    #[serde(default)]
    pub exit_code: u8,
    /// The grids as given, `KEY=SPEC`, outermost first: each row's case is
    /// checked against the values they give.
    #[serde(default)]
    pub grids: Vec<String>,
    /// Its rows (a CSV's header not counted), once written.
    #[serde(default)]
    pub rows: Option<usize>,
    /// SHA-256 of its content, hexadecimal, once written: a CSV's bytes, or
    /// a Parquet file's rows as rendered cells ([`content::ContentHash`]).
    #[serde(default)]
    pub sha256: Option<String>,
    /// The rows of each of its cases in order, run-length coded: `[rows,
    /// cases]` pairs (a study of three points is one pair).
    #[serde(default)]
    pub case_rows: Vec<[usize; 2]>,
    /// The CRC-32 (IEEE) of each block of [`content::BLOCK_ROWS`] rows,
    /// hexadecimal, so that an edit the SHA-256 finds is found to its block.
    #[serde(default)]
    pub blocks: Vec<String>,
}

impl Manifest {
    /// The manifest of `shard` of the study of `grids` over the config
    /// `text` after `overrides`, with `total` cases.
    pub fn new(
        text: &str,
        overrides: &[String],
        grids: &[Grid],
        shard: Shard,
        total: usize,
    ) -> Self {
        let range = shard.range(total);
        Self {
            bridgedyn: env!("CARGO_PKG_VERSION").to_string(),
            study: study_hash(text, overrides, grids),
            shard: shard.k,
            shards: shard.n,
            cases: [range.start, range.end],
            total,
            keys: grids.iter().map(|g| g.key.clone()).collect(),
            failed: 0,
            exit_code: 0,
            grids: grids.iter().map(|g| g.spec.clone()).collect(),
            rows: None,
            sha256: None,
            case_rows: Vec::new(),
            blocks: Vec::new(),
        }
    }

    /// Whether `other` describes the same part of the same study (what it
    /// found when it ran aside).
    pub fn same_part(&self, other: &Self) -> bool {
        (
            &self.bridgedyn,
            &self.study,
            self.shard,
            self.shards,
            self.cases,
            self.total,
        ) == (
            &other.bridgedyn,
            &other.study,
            other.shard,
            other.shards,
            other.cases,
            other.total,
        )
    }

    /// Read from `path` (for `part`, in messages).
    pub fn read(path: &Path, part: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            Error::Usage(format!(
                "{}: its manifest {} cannot be read ({e}): a part is the CSV of `sweep --shard` \
                 with the manifest written beside it",
                part.display(),
                path.display()
            ))
        })?;
        serde_json::from_str(&text).map_err(|e| {
            Error::Usage(format!(
                "{}: its manifest {} is not a bridgedyn manifest ({e})",
                part.display(),
                path.display()
            ))
        })
    }

    /// As JSON, one line and a newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("manifests serialise") + "\n"
    }
}

/// The sidecar manifest of a part written to `output`: `OUT.manifest.json`.
pub fn manifest_path(output: &Path) -> PathBuf {
    let mut name = output.as_os_str().to_os_string();
    name.push(".manifest.json");
    PathBuf::from(name)
}

/// SHA-256 over the version, the config's text, the overrides and the
/// grids, each field length-prefixed so that no two studies share an input.
pub fn study_hash(text: &str, overrides: &[String], grids: &[Grid]) -> String {
    use sha2::{Digest, Sha256};
    let mut hash = Sha256::new();
    let mut field = |bytes: &[u8]| {
        hash.update((bytes.len() as u64).to_le_bytes());
        hash.update(bytes);
    };
    field(env!("CARGO_PKG_VERSION").as_bytes());
    field(text.as_bytes());
    field(&(overrides.len() as u64).to_le_bytes());
    for o in overrides {
        field(o.as_bytes());
    }
    field(&(grids.len() as u64).to_le_bytes());
    for g in grids {
        field(g.key.as_bytes());
        field(&(g.values.len() as u64).to_le_bytes());
        for v in &g.values {
            field(v.as_bytes());
        }
    }
    hash.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// The parts of one study, checked: every shard of one study present once,
/// in shard order. `parts` are the outputs with their manifests.
pub fn check_parts(parts: Vec<(PathBuf, Manifest)>) -> Result<Vec<(PathBuf, Manifest)>, Error> {
    let Some((first_path, first)) = parts.first().cloned() else {
        return Err(Error::Usage("merge: give the parts to merge".into()));
    };
    let mut slots: Vec<Option<PathBuf>> = vec![None; first.shards];
    for (path, m) in &parts {
        if m.study == first.study && m.shards != first.shards {
            return Err(Error::Usage(format!(
                "{}: its manifest is shard {} of {}, {}'s of {}: parts of two splits of one \
                 study (a manifest from an older run?); rerun it with --shard {}/{} --resume",
                path.display(),
                m.shard,
                m.shards,
                first_path.display(),
                first.shards,
                m.shard.min(first.shards),
                first.shards
            )));
        }
        if m.study != first.study || m.shards != first.shards || m.total != first.total {
            return Err(Error::Usage(format!(
                "{} is from another study than {} (study {} of {} shards, against {} of {}): \
                 merge the parts of one sweep only",
                path.display(),
                first_path.display(),
                short(&m.study),
                m.shards,
                short(&first.study),
                first.shards
            )));
        }
        let expected = Shard {
            k: m.shard,
            n: m.shards,
        };
        if m.shard == 0 || m.shard > m.shards || {
            let r = expected.range(m.total);
            m.cases != [r.start, r.end]
        } {
            return Err(Error::Usage(format!(
                "{}: its manifest's shard {} of {} with cases {:?} is not a shard of this study",
                path.display(),
                m.shard,
                m.shards,
                m.cases
            )));
        }
        if let Some(other) = &slots[m.shard - 1] {
            return Err(Error::Usage(format!(
                "shard {} of {} is given twice: {} and {}",
                m.shard,
                m.shards,
                other.display(),
                path.display()
            )));
        }
        slots[m.shard - 1] = Some(path.clone());
    }
    let missing: Vec<String> = slots
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(k, _)| (k + 1).to_string())
        .collect();
    if !missing.is_empty() {
        return Err(Error::Usage(format!(
            "shard(s) {} of {} missing: merge needs every part of the study {}",
            missing.join(", "),
            first.shards,
            short(&first.study)
        )));
    }
    let mut ordered = parts;
    ordered.sort_by_key(|(_, m)| m.shard);
    Ok(ordered)
}

/// The first 12 hexadecimal digits of a hash, for messages.
fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_disjoint_contiguous_and_cover_the_study() {
        for total in [0, 1, 2, 7, 10, 1000, 1001] {
            for n in [1, 2, 3, 7, 8, 1500] {
                let mut next = 0;
                for k in 1..=n {
                    let r = Shard { k, n }.range(total);
                    assert_eq!(r.start, next);
                    assert!(r.len() <= total / n + 1 && r.len() + 1 >= total / n);
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
    }

    fn env(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let vars: Vec<(String, String)> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |name: &str| vars.iter().find(|(k, _)| k == name).map(|(_, v)| v.clone())
    }

    /// What Slurm sets for task `id` of `--array=MIN-MAX:STEP` (its
    /// documented `SLURM_ARRAY_TASK_*` variables).
    fn task(id: usize, min: usize, max: usize, step: usize) -> Result<Shard, Error> {
        let count = (max - min) / step + 1;
        let values = [id, min, count, max, step].map(|v| v.to_string());
        let pairs: Vec<(&str, &str)> = SLURM_VARIABLES
            .iter()
            .zip(&values)
            .map(|(k, v)| (*k, v.as_str()))
            .collect();
        Shard::parse("auto", &env(&pairs))
    }

    #[test]
    fn auto_reads_an_array_with_a_step() {
        // --array=1-9:4 runs tasks 1, 5 and 9: shards 1, 2 and 3 of 3.
        for (id, k) in [(1, 1), (5, 2), (9, 3)] {
            assert_eq!(task(id, 1, 9, 4).unwrap(), Shard { k, n: 3 }, "task {id}");
        }
        // --array=0-5: six shards.
        for id in 0..=5 {
            assert_eq!(task(id, 0, 5, 1).unwrap(), Shard { k: id + 1, n: 6 });
        }
        // A task between the steps is not one of the array's.
        let message = task(3, 1, 9, 4).unwrap_err().to_string();
        assert!(message.contains("SLURM_ARRAY_TASK_ID = 3"), "{message}");
    }

    #[test]
    fn auto_refuses_variables_that_disagree_and_names_them() {
        // COUNT = 4 for --array=1-9:4, which has 3 tasks.
        let disagree = env(&[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MAX", "9"),
            ("SLURM_ARRAY_TASK_STEP", "4"),
        ]);
        let message = Shard::parse("auto", &disagree).unwrap_err().to_string();
        for name in SLURM_VARIABLES[1..].iter() {
            assert!(message.contains(name), "{name}: {message}");
        }
        let zero_step = env(&[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
            ("SLURM_ARRAY_TASK_STEP", "0"),
        ]);
        assert!(Shard::parse("auto", &zero_step).is_err());
    }

    #[test]
    fn auto_reads_slurm_without_max_and_step_and_refuses_anything_else() {
        let array = env(&[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(Shard::parse("auto", &array).unwrap(), Shard { k: 3, n: 4 });
        let outside = env(&[
            ("SLURM_ARRAY_TASK_ID", "9"),
            ("SLURM_ARRAY_TASK_MIN", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert!(Shard::parse("auto", &outside).is_err());
        let none = env(&[]);
        let message = Shard::parse("auto", &none).unwrap_err().to_string();
        assert!(message.contains("SLURM_ARRAY_TASK_ID"), "{message}");
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", "-1/2"] {
            assert!(Shard::parse(bad, &none).is_err(), "{bad}");
        }
        assert_eq!(Shard::parse("2/7", &none).unwrap(), Shard { k: 2, n: 7 });
    }

    /// SHA-256 of "abc" (FIPS 180-2, appendix B.1), through the crate the
    /// hash uses, so that a study's hash is the standard one.
    #[test]
    fn the_hash_is_sha256() {
        use sha2::{Digest, Sha256};
        let digest: String = Sha256::digest(b"abc")
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!(
            digest,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
