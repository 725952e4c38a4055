//! A study's parts cannot be corrupted unseen: each fault a cluster or a
//! person can do to a part of a 3-part study, in CSV and in Parquet, is
//! refused by `merge` (exit 2, naming the part, writing nothing) and rerun
//! by `--resume` (which says so), after which the merge is byte for byte
//! the unsharded sweep. Shards SIGKILLed at random moments are finished by
//! `--resume`, leaving no `.partial` file behind.

mod common;

use bridgedyn::output::parquet::{ParquetPart, ParquetSink};
use bridgedyn::shard::{Manifest, manifest_path};
use common::{bridgedyn, scratch_dir};
use std::path::{Path, PathBuf};
use std::process::Output;

/// Nine cases over three lanes and three speed parameters, one of which
/// (20) is out of range, so that failed rows are in the study too.
const CONFIG: &str = "configs/paper/fig02.toml";
const GRIDS: [&str; 4] = [
    "--grid",
    "load.lane=0,0.25,0.45",
    "--grid",
    "load.speed_parameter=0.1,0.2,20",
];
const SHARDS: usize = 3;

/// A small, fixed pseudo-random sequence (xorshift64*), so that every run
/// of the test injects the same faults.
struct Random(u64);

impl Random {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as usize % n
    }
}

fn sweep(output: &Path, extra: &[&str]) -> Output {
    bridgedyn()
        .args(["sweep", CONFIG])
        .args(GRIDS)
        .args(extra)
        .args(["-o", output.to_str().unwrap()])
        .output()
        .unwrap()
}

fn shard(output: &Path, k: usize, n: usize, resume: bool) -> Output {
    let spec = format!("{k}/{n}");
    let mut extra = vec!["--shard", spec.as_str()];
    if resume {
        extra.push("--resume");
    }
    sweep(output, &extra)
}

fn merge(parts: &[PathBuf], output: &Path) -> Output {
    bridgedyn()
        .arg("merge")
        .args(parts)
        .args(["-o", output.to_str().unwrap()])
        .output()
        .unwrap()
}

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// A 3-part study in `format`, the unsharded sweep beside it, and an older
/// run of the same study in 2 parts.
struct Study {
    dir: PathBuf,
    format: &'static str,
    parts: Vec<PathBuf>,
    whole: Vec<u8>,
    older: Vec<PathBuf>,
}

impl Study {
    fn new(format: &'static str) -> Self {
        let dir = scratch_dir(&format!("cli_part_faults_{format}"));
        let part = |name: String| dir.join(format!("{name}.{format}"));
        let parts: Vec<PathBuf> = (1..=SHARDS).map(|k| part(format!("part-{k}"))).collect();
        for (k, path) in parts.iter().enumerate() {
            shard(path, k + 1, SHARDS, false);
            assert!(path.is_file());
        }
        let older: Vec<PathBuf> = (1..=2).map(|k| part(format!("older-{k}"))).collect();
        for (k, path) in older.iter().enumerate() {
            shard(path, k + 1, 2, false);
        }
        let whole_path = part("whole".into());
        sweep(&whole_path, &[]);
        let whole = std::fs::read(&whole_path).unwrap();
        let study = Self {
            dir,
            format,
            parts,
            whole,
            older,
        };
        study.assert_merges();
        study
    }

    fn merged(&self) -> PathBuf {
        self.dir.join(format!("merged.{}", self.format))
    }

    /// The parts merge into the unsharded sweep, byte for byte.
    fn assert_merges(&self) {
        let _ = std::fs::remove_file(self.merged());
        let out = merge(&self.parts, &self.merged());
        assert!(out.status.success(), "{}", text(&out));
        assert!(
            std::fs::read(self.merged()).unwrap() == self.whole,
            "the merge differs from the unsharded sweep"
        );
    }

    /// Applies `fault` to part `k` (from 1), then checks that merge refuses
    /// it naming the part and writes nothing, that `--resume` reruns it and
    /// says so, and that the study then merges into the unsharded sweep.
    fn assert_refused_and_rerun(&self, k: usize, what: &str, fault: impl FnOnce(&Path)) {
        let part = &self.parts[k - 1];
        let before = std::fs::read(part).unwrap();
        fault(part);
        let _ = std::fs::remove_file(self.merged());
        let out = merge(&self.parts, &self.merged());
        let name = part.file_name().unwrap().to_string_lossy().into_owned();
        assert_eq!(out.status.code(), Some(2), "{what}: {}", text(&out));
        assert!(text(&out).contains(&name), "{what}: {}", text(&out));
        assert!(!self.merged().exists(), "{what}: a refused merge wrote");
        let out = shard(part, k, SHARDS, true);
        let again = format!("running shard {k} of {SHARDS} again");
        assert!(text(&out).contains(&again), "{what}: {}", text(&out));
        assert!(
            std::fs::read(part).unwrap() == before,
            "{what}: the rerun part differs from the first run's"
        );
        self.assert_merges();
    }

    /// The rows of part `k`, as rendered cells.
    fn parquet_rows(&self, k: usize) -> Vec<Vec<String>> {
        let part = ParquetPart::open(&self.parts[k - 1]).unwrap();
        let mut rows = Vec::new();
        part.rows(
            &mut |row| {
                rows.push(row.to_vec());
                Ok::<(), String>(())
            },
            &|why| why,
        )
        .unwrap();
        rows
    }
}

/// Writes `rows` as the Parquet part `path` with `manifest` as it is (not
/// recomputed from the rows), as a damaged study would hold them.
fn write_parquet(path: &Path, like: &ParquetPart, rows: &[Vec<String>], manifest: &Manifest) {
    let mut bytes = Vec::new();
    let mut sink = ParquetSink::new(&mut bytes, like.names.clone(), like.kinds.clone()).unwrap();
    for row in rows {
        sink.push(row).unwrap();
    }
    sink.finish_claiming(manifest).unwrap();
    std::fs::write(path, bytes).unwrap();
}

fn data_lines(bytes: &[u8]) -> (Vec<u8>, Vec<Vec<u8>>) {
    let mut lines: Vec<Vec<u8>> = bytes
        .split_inclusive(|&b| b == b'\n')
        .map(<[u8]>::to_vec)
        .collect();
    let header = lines.remove(0);
    (header, lines)
}

fn write_lines(path: &Path, header: &[u8], lines: &[Vec<u8>]) {
    let mut bytes = header.to_vec();
    for line in lines {
        bytes.extend_from_slice(line);
    }
    std::fs::write(path, bytes).unwrap();
}

/// Changes one digit of a data row, chosen by `random`, to another digit.
fn edit_a_digit(bytes: &mut [u8], from: usize, random: &mut Random) {
    let digits: Vec<usize> = (from..bytes.len())
        .filter(|&i| bytes[i].is_ascii_digit())
        .collect();
    let at = digits[random.below(digits.len())];
    bytes[at] = b'0' + (bytes[at] - b'0' + 1 + random.below(9) as u8) % 10;
}

/// Faults on the bytes of a part, either format.
fn byte_faults(study: &Study, random: &mut Random) {
    for cut in 0..50 {
        let k = 1 + cut % SHARDS;
        study.assert_refused_and_rerun(k, &format!("cut {cut}"), |part| {
            let bytes = std::fs::read(part).unwrap();
            let at = random.below(bytes.len());
            std::fs::write(part, &bytes[..at]).unwrap();
        });
    }
    study.assert_refused_and_rerun(2, "garbage appended", |part| {
        let mut bytes = std::fs::read(part).unwrap();
        bytes.extend_from_slice(b"0.45,0.1,garbage\n\x00\x01");
        std::fs::write(part, bytes).unwrap();
    });
    study.assert_refused_and_rerun(3, "an empty file", |part| {
        std::fs::write(part, b"").unwrap();
    });
}

#[test]
fn every_fault_of_a_csv_part_is_refused_and_rerun() {
    let study = Study::new("csv");
    let mut random = Random(0x9e37_79b9_7f4a_7c15);
    byte_faults(&study, &mut random);
    let with_lines = |f: fn(&mut Vec<Vec<u8>>, &mut Random)| {
        let mut random = Random(7);
        move |part: &Path| {
            let (header, mut lines) = data_lines(&std::fs::read(part).unwrap());
            f(&mut lines, &mut random);
            write_lines(part, &header, &lines);
        }
    };
    study.assert_refused_and_rerun(
        1,
        "a deleted row",
        with_lines(|lines, r| {
            lines.remove(r.below(lines.len()));
        }),
    );
    study.assert_refused_and_rerun(
        2,
        "a duplicated row",
        with_lines(|lines, r| {
            let at = r.below(lines.len());
            lines.insert(at, lines[at].clone());
        }),
    );
    // Rows of one case (its points) and rows of two cases.
    study.assert_refused_and_rerun(
        3,
        "two rows of a case swapped",
        with_lines(|lines, _| lines.swap(0, 1)),
    );
    study.assert_refused_and_rerun(
        1,
        "two rows of two cases swapped",
        with_lines(|lines, _| {
            let last = lines.len() - 1;
            lines.swap(0, last)
        }),
    );
    for k in 1..=SHARDS {
        study.assert_refused_and_rerun(k, "an edited digit", |part| {
            let mut bytes = std::fs::read(part).unwrap();
            let header = bytes.iter().position(|&b| b == b'\n').unwrap() + 1;
            edit_a_digit(&mut bytes, header, &mut random);
            std::fs::write(part, bytes).unwrap();
        });
    }
    let manifest = |p: &Path| manifest_path(p);
    study.assert_refused_and_rerun(2, "another part's manifest", |part| {
        std::fs::copy(manifest(&study.parts[0]), manifest(part)).unwrap();
    });
    study.assert_refused_and_rerun(2, "an older run's manifest", |part| {
        std::fs::copy(manifest(&study.older[1]), manifest(part)).unwrap();
    });
    study.assert_refused_and_rerun(3, "no manifest", |part| {
        std::fs::remove_file(manifest(part)).unwrap();
    });
}

#[test]
fn every_fault_of_a_parquet_part_is_refused_and_rerun() {
    let study = Study::new("parquet");
    let mut random = Random(0x2545_f491_4f6c_dd1d);
    byte_faults(&study, &mut random);
    let rewrite = |k: usize, what: &str, change: &dyn Fn(&mut Vec<Vec<String>>)| {
        let mut rows = study.parquet_rows(k);
        let like = ParquetPart::open(&study.parts[k - 1]).unwrap();
        change(&mut rows);
        study.assert_refused_and_rerun(k, what, |part| {
            write_parquet(part, &like, &rows, &like.manifest)
        });
    };
    rewrite(1, "a deleted row", &|rows| {
        rows.remove(1);
    });
    rewrite(2, "a duplicated row", &|rows| {
        let row = rows[0].clone();
        rows.insert(0, row);
    });
    rewrite(3, "two rows of a case swapped", &|rows| rows.swap(0, 1));
    rewrite(1, "two rows of two cases swapped", &|rows| {
        let last = rows.len() - 1;
        rows.swap(0, last)
    });
    for k in 1..=SHARDS {
        let mut rows = study.parquet_rows(k);
        let like = ParquetPart::open(&study.parts[k - 1]).unwrap();
        // A digit of a number of the first row that holds results.
        let row = rows
            .iter()
            .position(|r| r.iter().any(|c| c == "ok"))
            .unwrap();
        let column = like.names.iter().position(|n| n == "afd_max").unwrap();
        let mut cell = rows[row][column].clone().into_bytes();
        edit_a_digit(&mut cell, 0, &mut random);
        rows[row][column] = String::from_utf8(cell).unwrap();
        study.assert_refused_and_rerun(k, "an edited digit", |part| {
            write_parquet(part, &like, &rows, &like.manifest)
        });
    }
    let claiming = |k: usize, what: &str, manifest: Manifest| {
        let rows = study.parquet_rows(k);
        let like = ParquetPart::open(&study.parts[k - 1]).unwrap();
        study
            .assert_refused_and_rerun(k, what, |part| write_parquet(part, &like, &rows, &manifest));
    };
    let manifest_of = |path: &Path| ParquetPart::open(path).unwrap().manifest;
    claiming(2, "another part's manifest", manifest_of(&study.parts[0]));
    claiming(2, "an older run's manifest", manifest_of(&study.older[1]));
}

/// Each shard killed (SIGKILL) at 10 moments spread over its run, then
/// `--resume` until it is done: the merge is the unsharded sweep and no
/// temporary file is left.
#[cfg(unix)]
#[test]
fn shards_killed_at_random_moments_are_finished_by_resume() {
    let dir = scratch_dir("cli_part_faults_killed");
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::create_dir_all(&dir).unwrap();
    // The full car over 60 seeds of a class C road: a shard runs for a
    // good part of a second, so that kills land while it computes.
    let config = "configs/vehicles/full-car.toml";
    let args = [
        "--set",
        "road.class=\"C\"",
        "--set",
        "vehicle.start=-5",
        "--grid",
        "road.seed=1:60:1",
        "--jobs",
        "1",
    ];
    let run = |k: usize, output: &Path, extra: &[&str]| {
        let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_bridgedyn"));
        command
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["sweep", config])
            .args(args)
            .args(extra)
            .args(["-o", output.to_str().unwrap()]);
        if k > 0 {
            command.args(["--shard", &format!("{k}/{SHARDS}"), "--resume"]);
        }
        command
    };
    let whole = dir.join("whole.csv");
    let started = std::time::Instant::now();
    let out = run(0, &whole, &[]).output().unwrap();
    assert!(whole.is_file(), "{}", text(&out));
    // One shard's share of the whole run, in microseconds.
    let span = (started.elapsed().as_micros() as usize / SHARDS).max(1000);
    let mut random = Random(0x5851_f42d_4c95_7f2d);
    let parts: Vec<PathBuf> = (1..=SHARDS)
        .map(|k| dir.join(format!("part-{k}.csv")))
        .collect();
    let temporaries = || -> Vec<String> {
        std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|name| name.ends_with(".partial"))
            .collect()
    };
    // Kills that caught a shard at work leave a temporary (SIGKILL cannot
    // be caught); the shard's next run removes it. Every other kill waits
    // for the temporary to appear first, so that some land mid-work
    // however the machine's load stretches or shrinks the shards against
    // the whole run's timing (in the full suite all 30 once missed).
    let mut caught = 0;
    for (k, part) in parts.iter().enumerate() {
        for attempt in 0..10 {
            let mut child = run(k + 1, part, &[])
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap();
            let wait = if attempt % 2 == 1 {
                let began = std::time::Instant::now();
                while temporaries().is_empty()
                    && child.try_wait().unwrap().is_none()
                    && began.elapsed().as_micros() < 4 * span as u128
                {
                    std::thread::sleep(std::time::Duration::from_micros(200));
                }
                random.below(span / 8 + 1) as u64
            } else {
                random.below(span + span / 4) as u64
            };
            std::thread::sleep(std::time::Duration::from_micros(wait));
            child.kill().unwrap();
            child.wait().unwrap();
            caught += usize::from(!temporaries().is_empty());
        }
    }
    assert!(caught > 0, "no kill of 30 landed while a shard ran");
    for (k, part) in parts.iter().enumerate() {
        let mut rounds = 0;
        loop {
            let out = run(k + 1, part, &[]).output().unwrap();
            if text(&out).contains("nothing to do") {
                break;
            }
            rounds += 1;
            assert!(rounds < 3, "shard {}: {}", k + 1, text(&out));
        }
    }
    let merged = dir.join("merged.csv");
    let out = merge(&parts, &merged);
    assert!(out.status.success(), "{}", text(&out));
    assert!(std::fs::read(&merged).unwrap() == std::fs::read(&whole).unwrap());
    let left = temporaries();
    assert!(left.is_empty(), "temporaries left: {left:?}");
}
