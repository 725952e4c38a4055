//! Sharded sweeps (`sweep --shard`, `merge`): sharding is invisible (the
//! merged parts are byte for byte the unsharded sweep, for any N and
//! `--jobs`), Slurm's job-array variables and the shipped sbatch script give
//! the same, GNU parallel too, and merge refuses what is not one whole
//! study. A killed shard leaves nothing under its name, and `--resume`
//! finishes the study.

mod common;

use common::{bridgedyn, scratch_dir};
use std::path::{Path, PathBuf};
use std::process::Output;

/// A paper study with a case that fails (a speed parameter out of range)
/// and a multi-axle study over road seeds (which shares set-ups between
/// cases).
fn studies() -> [(&'static str, Vec<&'static str>); 2] {
    [
        (
            "configs/paper/fig02.toml",
            vec![
                "--grid",
                "load.lane=0,0.45",
                "--grid",
                "load.speed_parameter=0.1,0.2,20",
            ],
        ),
        (
            "configs/vehicles/full-car.toml",
            full_car_over("road.seed=1:9:1"),
        ),
    ]
}

/// The full car on class C roads from 5 m before the bridge, over `seeds`.
fn full_car_over(seeds: &'static str) -> Vec<&'static str> {
    vec![
        "--set",
        "road.class=\"C\"",
        "--set",
        "vehicle.start=-5",
        "--set",
        "solver.step=0.05",
        "--grid",
        seeds,
    ]
}

fn sweep(config: &str, args: &[&str], extra: &[&str], output: &Path) -> Output {
    bridgedyn()
        .args(["sweep", config])
        .args(args)
        .args(extra)
        .args(["-o", output.to_str().unwrap()])
        .output()
        .unwrap()
}

fn merge(parts: &[PathBuf], output: &Path) -> Output {
    bridgedyn()
        .arg("merge")
        .args(parts)
        .args(["-o", output.to_str().unwrap()])
        .output()
        .unwrap()
}

/// Merges `parts` into `merged` and asserts that it is `whole`, byte for
/// byte.
fn assert_merge_is(parts: &[PathBuf], merged: &Path, whole: &Path) {
    let out = merge(parts, merged);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        std::fs::read(merged).unwrap() == std::fs::read(whole).unwrap(),
        "{} differs from {}",
        merged.display(),
        whole.display()
    );
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn merged_shards_are_the_unsharded_sweep_byte_for_byte() {
    for format in ["csv", "parquet"] {
        merged_shards_are_the_sweep(format);
    }
}

/// For `format` (the output's extension): N = 1, 2, 3 and 7 shards at
/// `--jobs` 1 and 2, merged, against the unsharded sweep.
fn merged_shards_are_the_sweep(format: &str) {
    let dir = scratch_dir("cli_shards_invisible");
    for (s, (config, args)) in studies().iter().enumerate() {
        let whole = dir.join(format!("whole-{s}.{format}"));
        // The paper study has a failing case: exit 2, rows written.
        sweep(config, args, &["--jobs", "2"], &whole);
        let expected = std::fs::read(&whole).unwrap();
        assert!(expected.len() > 100);
        for n in [1, 2, 3, 7] {
            for jobs in ["1", "2"] {
                let parts: Vec<PathBuf> = (1..=n)
                    .map(|k| {
                        let part = dir.join(format!("study{s}-{n}-{jobs}-{k}.{format}"));
                        let shard = format!("{k}/{n}");
                        sweep(config, args, &["--shard", &shard, "--jobs", jobs], &part);
                        assert!(part.is_file(), "shard {shard} wrote nothing");
                        part
                    })
                    .rev()
                    .collect();
                let merged = dir.join(format!("merged{s}-{n}-{jobs}.{format}"));
                let out = merge(&parts, &merged);
                assert!(out.status.success(), "{}", stderr(&out));
                assert!(
                    std::fs::read(&merged).unwrap() == expected,
                    "study {s} ({format}): N = {n}, --jobs {jobs}: the merge differs from the sweep"
                );
            }
        }
    }
}

/// The shards as a Slurm job array runs them: `--shard auto` with the
/// `SLURM_ARRAY_TASK_*` variables Slurm sets, for `--array=0-3` (ID, MIN and
/// COUNT only, as older Slurm sets), `--array=1-9:4` (tasks 1, 5, 9) and
/// `--array=0-5` (with MAX and STEP); each array's parts merge into the
/// unsharded sweep, and a set of variables that disagree is refused.
#[test]
fn slurm_array_tasks_make_the_study() {
    let dir = scratch_dir("cli_shards_slurm");
    let (config, args) = &studies()[0];
    let whole = dir.join("whole.csv");
    sweep(config, args, &[], &whole);
    let task = |name: &str, vars: &[(&str, String)]| {
        let part = dir.join(name);
        let mut command = bridgedyn();
        command.args(["sweep", config]).args(args).args([
            "--shard",
            "auto",
            "-o",
            part.to_str().unwrap(),
        ]);
        for (k, v) in vars {
            command.env(k, v);
        }
        (part, command.output().unwrap())
    };
    let arrays: [(usize, usize, usize, bool); 3] =
        [(0, 3, 1, false), (1, 9, 4, true), (0, 5, 1, true)];
    for (min, max, step, with_max_and_step) in arrays {
        let count = (max - min) / step + 1;
        let parts: Vec<PathBuf> = (min..=max)
            .step_by(step)
            .map(|id| {
                let mut vars = vec![
                    ("SLURM_ARRAY_TASK_ID", id.to_string()),
                    ("SLURM_ARRAY_TASK_MIN", min.to_string()),
                    ("SLURM_ARRAY_TASK_COUNT", count.to_string()),
                ];
                if with_max_and_step {
                    vars.push(("SLURM_ARRAY_TASK_MAX", max.to_string()));
                    vars.push(("SLURM_ARRAY_TASK_STEP", step.to_string()));
                }
                let (part, out) = task(&format!("task-{min}-{max}-{step}-{id}.csv"), &vars);
                assert!(
                    part.is_file(),
                    "{min}-{max}:{step} task {id}: {}",
                    stderr(&out)
                );
                part
            })
            .collect();
        let merged = dir.join(format!("merged-{min}-{max}-{step}.csv"));
        assert_merge_is(&parts, &merged, &whole);
    }
    let (_, out) = task(
        "inconsistent.csv",
        &[
            ("SLURM_ARRAY_TASK_ID", "5".into()),
            ("SLURM_ARRAY_TASK_MIN", "1".into()),
            ("SLURM_ARRAY_TASK_COUNT", "4".into()),
            ("SLURM_ARRAY_TASK_MAX", "9".into()),
            ("SLURM_ARRAY_TASK_STEP", "4".into()),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("SLURM_ARRAY_TASK_COUNT = 4")
            && stderr(&out).contains("SLURM_ARRAY_TASK_STEP"),
        "{}",
        stderr(&out)
    );
    // Without the array's variables, auto is an error that names them.
    let out = bridgedyn()
        .args(["sweep", config])
        .args(args)
        .args(["--shard", "auto", "-o", dir.join("x.csv").to_str().unwrap()])
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("SLURM_ARRAY_TASK_ID"),
        "{}",
        stderr(&out)
    );
}

/// `examples/slurm/study.sbatch` run as Slurm would run its tasks, with a
/// stand-in `sbatch` that records the merge the first task queues; that
/// merge, run after every task, gives the unsharded sweep.
#[test]
fn the_shipped_sbatch_script_runs_and_merges_the_study() {
    let dir = scratch_dir("cli_shards_sbatch");
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let recorded = dir.join("queued.txt");
    let _ = std::fs::remove_file(&recorded);
    let _ = std::fs::remove_dir_all(dir.join("parts"));
    let fake = bin.join("sbatch");
    std::fs::write(
        &fake,
        format!(
            "#!/usr/bin/env bash\nfor a in \"$@\"; do case \"$a\" in --wrap=*) echo \"${{a#--wrap=}}\" >> {};; esac; done\n",
            recorded.display()
        ),
    )
    .unwrap();
    make_executable(&fake);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/slurm/study.sbatch");
    let parts = dir.join("parts");
    let out_csv = dir.join("study.csv");
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let study = |command: &mut std::process::Command| {
        command
            .env("PATH", &path)
            .env("BRIDGEDYN", env!("CARGO_BIN_EXE_bridgedyn"))
            .env("STUDY_CONFIG", "configs/paper/fig02.toml")
            .env(
                "STUDY_GRIDS",
                "load.lane=0,0.45 load.speed_parameter=0.05:0.2:0.05",
            )
            .env("STUDY_SETS", "solver.step=0.1")
            .env("STUDY_PARTS", &parts)
            .env("STUDY_OUT", &out_csv)
            .current_dir(env!("CARGO_MANIFEST_DIR"));
    };
    for id in 1..=3 {
        let mut command = std::process::Command::new("bash");
        command.arg(&script);
        study(&mut command);
        let out = command
            .env("SLURM_ARRAY_TASK_ID", id.to_string())
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env("SLURM_ARRAY_JOB_ID", "42")
            .env("SLURM_CPUS_PER_TASK", "1")
            .output()
            .unwrap();
        assert!(out.status.success(), "task {id}: {}", stderr(&out));
    }
    let queued = std::fs::read_to_string(&recorded).unwrap();
    assert_eq!(queued.lines().count(), 1, "one merge is queued: {queued}");
    let out = std::process::Command::new("bash")
        .args(["-c", queued.trim()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let whole = dir.join("whole.csv");
    let args = [
        "--set",
        "solver.step=0.1",
        "--grid",
        "load.lane=0,0.45",
        "--grid",
        "load.speed_parameter=0.05:0.2:0.05",
    ];
    let done = sweep("configs/paper/fig02.toml", &args, &[], &whole);
    assert!(done.status.success(), "{}", stderr(&done));
    assert_eq!(
        std::fs::read(&out_csv).unwrap(),
        std::fs::read(&whole).unwrap()
    );
}

#[cfg(unix)]
fn make_executable(path: &Path) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// The README's GNU parallel line. `.ci/run` installs GNU parallel and sets
/// `BRIDGEDYN_REQUIRE_PARALLEL`, so in CI the test cannot pass without it.
#[test]
fn gnu_parallel_runs_the_shards() {
    let found = std::process::Command::new("parallel")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var_os("BRIDGEDYN_REQUIRE_PARALLEL").is_none(),
            "GNU parallel is required here but not installed"
        );
        eprintln!(
            "GNU parallel is not installed: the test of the README's parallel line is skipped"
        );
        return;
    }
    let dir = scratch_dir("cli_shards_parallel");
    let (config, args) = &studies()[0];
    let whole = dir.join("whole.csv");
    sweep(config, args, &[], &whole);
    let part = dir.join("part-{}.csv");
    let out = std::process::Command::new("parallel")
        .args([
            "--will-cite",
            "-j",
            "2",
            env!("CARGO_BIN_EXE_bridgedyn"),
            "sweep",
            config,
        ])
        .args(args)
        .args([
            "--shard",
            "{}/3",
            "--resume",
            "-o",
            part.to_str().unwrap(),
            ":::",
            "1",
            "2",
            "3",
        ])
        .output()
        .unwrap();
    // A case of the study fails by design, so each shard that holds it exits 2.
    assert!(out.status.code().is_some(), "{}", stderr(&out));
    let parts: Vec<PathBuf> = (1..=3).map(|k| dir.join(format!("part-{k}.csv"))).collect();
    let merged = dir.join("merged.csv");
    assert_merge_is(&parts, &merged, &whole);
}

#[test]
fn merge_refuses_what_is_not_one_whole_study_and_writes_nothing() {
    let dir = scratch_dir("cli_shards_refusals");
    let (config, args) = &studies()[0];
    let part = |name: &str, shard: &str, grid: &[&str]| {
        let path = dir.join(name);
        sweep(config, grid, &["--shard", shard], &path);
        path
    };
    let a = part("a.csv", "1/3", args);
    let b = part("b.csv", "2/3", args);
    let c = part("c.csv", "3/3", args);
    let other = part(
        "other.csv",
        "3/3",
        &[
            "--grid",
            "load.lane=0,0.45",
            "--grid",
            "load.speed_parameter=0.1,0.3",
        ],
    );
    let target = dir.join("merged.csv");
    let cases: [(Vec<PathBuf>, &str); 4] = [
        (vec![a.clone(), c.clone()], "shard(s) 2 of 3 missing"),
        (
            vec![a.clone(), b.clone(), b.clone(), c.clone()],
            "given twice",
        ),
        (
            vec![a.clone(), b.clone(), other.clone()],
            "from another study",
        ),
        (
            vec![a.clone(), b.clone(), dir.join("nowhere.csv")],
            "nowhere.csv",
        ),
    ];
    for (parts, expected) in cases {
        let out = merge(&parts, &target);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains(expected), "{}", stderr(&out));
        assert!(
            !target.exists(),
            "a refused merge wrote {}",
            target.display()
        );
    }
    let out = sweep(
        config,
        args,
        &["--shard", "2/3", "--json", "x.json"],
        &dir.join("j.csv"),
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--json"), "{}", stderr(&out));
    for bad in ["0/3", "4/3", "three"] {
        let out = sweep(config, args, &["--shard", bad], &dir.join("bad.csv"));
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(stderr(&out).contains("--shard"), "{}", stderr(&out));
    }
}

/// A shard killed while it runs leaves nothing under its name (nor a
/// manifest); `--resume` then runs it, skips the shards already done, and
/// the merge is the unsharded sweep.
#[cfg(unix)]
#[test]
fn a_killed_shard_leaves_nothing_and_resume_completes_the_study() {
    let dir = scratch_dir("cli_shards_killed");
    // Nothing from an earlier run of the test.
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::create_dir_all(&dir).unwrap();
    let config = "configs/vehicles/full-car.toml";
    let args = full_car_over("road.seed=1:100:1");
    let part = |k: usize| dir.join(format!("part-{k}.csv"));
    // Some of its cases fail at this step (rows with status = error): the
    // shard is complete all the same.
    let done = sweep(config, &args, &["--shard", "1/2"], &part(1));
    assert!(part(1).is_file(), "{}", stderr(&done));
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_bridgedyn"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["sweep", config])
        .args(&args)
        .args([
            "--shard",
            "2/2",
            "--jobs",
            "1",
            "-o",
            part(2).to_str().unwrap(),
        ])
        .spawn()
        .unwrap();
    // Killed once its temporary output exists: it is at work.
    let started = std::time::Instant::now();
    let writing = || {
        std::fs::read_dir(&dir).unwrap().any(|e| {
            let name = e.unwrap().file_name();
            name.to_string_lossy().starts_with(".part-2.csv")
        })
    };
    while !writing() && started.elapsed().as_secs() < 20 {
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!part(2).exists(), "a killed shard left its output");
    assert!(!PathBuf::from(format!("{}.manifest.json", part(2).display())).exists());
    let before = std::fs::metadata(part(1)).unwrap().modified().unwrap();
    for k in [1, 2] {
        let out = sweep(
            config,
            &args,
            &["--shard", &format!("{k}/2"), "--resume"],
            &part(k),
        );
        assert!(part(k).is_file(), "{}", stderr(&out));
        if k == 1 {
            // Done already, and ending as its run did.
            assert!(String::from_utf8_lossy(&out.stdout).contains("nothing to do"));
            assert_eq!(out.status.code(), done.status.code());
        }
    }
    assert_eq!(
        std::fs::metadata(part(1)).unwrap().modified().unwrap(),
        before
    );
    let whole = dir.join("whole.csv");
    sweep(config, &args, &[], &whole);
    let merged = dir.join("merged.csv");
    assert_merge_is(&[part(1), part(2)], &merged, &whole);
}

/// The Parquet output read by pyarrow and pandas (`tests/read_parquet.py`):
/// typed columns holding exactly the CSV's values, nulls where it is
/// empty, and the whole study's manifest in the metadata.
#[test]
fn parquet_holds_the_csv_typed_for_pyarrow_and_pandas() {
    let dir = scratch_dir("cli_shards_parquet");
    for (s, (config, args)) in studies().iter().enumerate() {
        let (table, rows) = (
            dir.join(format!("study{s}.parquet")),
            dir.join(format!("study{s}.csv")),
        );
        sweep(config, args, &[], &table);
        sweep(config, args, &[], &rows);
        common::python_check("read_parquet.py", &[table.as_os_str(), rows.as_os_str()]);
    }
    // A Parquet part done already is left alone by --resume.
    let (config, args) = &studies()[0];
    let part = dir.join("part.parquet");
    sweep(config, args, &["--shard", "2/2"], &part);
    let out = sweep(config, args, &["--shard", "2/2", "--resume"], &part);
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("nothing to do"),
        "{}",
        stderr(&out)
    );
    // Parts of another format are refused by name.
    let csv_part = dir.join("part.csv");
    sweep(config, args, &["--shard", "1/2"], &csv_part);
    let out = merge(&[csv_part, part], &dir.join("mixed.parquet"));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("part.csv"), "{}", stderr(&out));
}
