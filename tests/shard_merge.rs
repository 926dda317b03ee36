//! The Slurm case on one machine: four shards from SLURM_ARRAY_TASK_ID = 0..3 merge into
//! what one unsharded run writes (apart from timings and metadata); bad shard sets are
//! refused with the reason.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{bin, ok, planfig, s};
use planfig::experiment::output::read_results;

const RUN: [&str; 6] = ["--runs", "5", "--budget-iterations", "300", "--seed", "9"];

/// The paper's scenes (links to them; the arm scenes have their own tests).
fn scenes() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/paper-scenes")
        .display()
        .to_string()
}

/// `planfig run --shard auto` as Slurm array task `id` of `count`.
fn slurm_shard(id: u32, count: u32, out: &Path, budget: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(["run", &scenes(), "--shard", "auto", "--out", s(out)])
        .args(&RUN[..2])
        .args(["--budget-iterations", budget])
        .args(&RUN[4..])
        .env("SLURM_ARRAY_TASK_ID", id.to_string())
        .env("SLURM_ARRAY_TASK_COUNT", count.to_string())
        .env_remove("JOB_COMPLETION_INDEX")
        .output()
        .expect("planfig runs")
}

fn fails_with(out: &Output, says: &str) {
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(says), "expected {says:?} in: {err}");
}

#[test]
fn four_slurm_shards_merge_into_the_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs: Vec<_> = (0..4)
        .map(|i| tmp.path().join(format!("shard-{i}")))
        .collect();
    for (i, d) in dirs.iter().enumerate() {
        ok(&slurm_shard(i as u32, 4, d, RUN[3]));
    }
    let merged = tmp.path().join("merged");
    let mut args = vec!["merge"];
    // Any order of the shard folders gives the same merge.
    args.extend([s(&dirs[2]), s(&dirs[0]), s(&dirs[3]), s(&dirs[1])]);
    args.extend(["--out", s(&merged)]);
    ok(&planfig(&args));
    let whole = tmp.path().join("whole");
    let mut args = vec!["run", "--out", s(&whole)];
    let sc = scenes();
    args.push(&sc);
    args.extend(RUN);
    ok(&planfig(&args));

    let (m, w) = (
        read_results(&merged.join("results.json")).unwrap(),
        read_results(&whole.join("results.json")).unwrap(),
    );
    assert!(m.metadata.shard.is_none(), "a merge is not a shard");
    assert_eq!(m.scenes, w.scenes);
    assert_eq!(m.runs.len(), w.runs.len());
    for (a, b) in m.runs.iter().zip(&w.runs) {
        assert_eq!(
            a.without_timings(),
            b.without_timings(),
            "{} {} {}",
            a.scene,
            a.planner,
            a.run
        );
    }
    assert_eq!(m.figure_runs, w.figure_runs, "the figure runs' trees");
    assert_eq!(m.reference, w.reference);
    // The merge writes the summaries' intervals and the comparisons of the merged records.
    let compared: Vec<planfig::experiment::comparison::ComparisonRow> =
        serde_json::from_slice(&std::fs::read(merged.join("comparisons.json")).unwrap()).unwrap();
    assert_eq!(compared, m.comparisons());
    assert!(!compared.is_empty());
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(merged.join("summary.json")).unwrap()).unwrap();
    assert!(summary[0]["success_ci"].is_array(), "{}", summary[0]);
    assert!(summary[0]["metrics"]["time_s"].get("median_ci").is_some());
    // Each shard held about a quarter of the runs, none twice.
    let sizes: Vec<usize> = dirs
        .iter()
        .map(|d| read_results(&d.join("results.json")).unwrap().runs.len())
        .collect();
    assert_eq!(sizes.iter().sum::<usize>(), w.runs.len());
    assert!(
        sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1,
        "{sizes:?}"
    );
    // The merged folder is a normal one: report works on it.
    ok(&planfig(&[
        "report",
        "--results",
        s(&merged.join("results.json")),
        "--renderer",
        "plotters",
    ]));
    assert!(merged.join("report.html").is_file());

    // Refusals, each naming the problem, and the output folder left alone.
    let before = std::fs::read(merged.join("results.json")).unwrap();
    let merge = |dirs: &[&Path]| {
        let mut a = vec!["merge".to_string()];
        a.extend(dirs.iter().map(|d| s(d).to_string()));
        a.extend(["--out".into(), s(&merged).into()]);
        planfig(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    fails_with(
        &merge(&[&dirs[0], &dirs[1], &dirs[3]]),
        "missing shard(s) 2 of 4",
    );
    fails_with(
        &merge(&[&dirs[0], &dirs[1], &dirs[1], &dirs[2], &dirs[3]]),
        "given twice",
    );
    fails_with(&merge(&[&dirs[0], &whole]), "is not a shard");
    let other = tmp.path().join("other");
    ok(&slurm_shard(1, 4, &other, "200"));
    fails_with(
        &merge(&[&dirs[0], &other, &dirs[2], &dirs[3]]),
        "different scenes or options",
    );
    let three = tmp.path().join("three");
    ok(&slurm_shard(1, 3, &three, RUN[3]));
    fails_with(&merge(&[&dirs[0], &three, &dirs[2], &dirs[3]]), "different");
    assert_eq!(std::fs::read(merged.join("results.json")).unwrap(), before);
}

#[test]
fn shard_arguments_are_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let run = |shard: &[&str], env: &[(&str, &str)]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_planfig"));
        c.args(["run", &scenes(), "--runs", "2", "--out", s(&out)])
            .args(shard);
        for k in [
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_COUNT",
            "SLURM_ARRAY_TASK_MIN",
            "SLURM_ARRAY_TASK_MAX",
            "JOB_COMPLETION_INDEX",
        ] {
            c.env_remove(k);
        }
        for (k, v) in env {
            c.env(k, v);
        }
        c.output().unwrap()
    };
    fails_with(&run(&["--shard", "4/4"], &[]), "--shard must be I/N");
    fails_with(&run(&["--shard", "auto"], &[]), "none is set");
    fails_with(
        &run(&["--shard", "auto"], &[("JOB_COMPLETION_INDEX", "1")]),
        "--shard-count",
    );
    fails_with(
        &run(&["--shard", "1/2", "--shard-count", "2"], &[]),
        "--shard-count goes with",
    );
    assert!(!out.exists(), "nothing written on a bad shard");
    // A Kubernetes Indexed Job's index with the completions as --shard-count.
    ok(&run(
        &["--shard", "auto", "--shard-count", "3"],
        &[("JOB_COMPLETION_INDEX", "2")],
    ));
    let r = read_results(&out.join("results.json")).unwrap();
    let info = r.metadata.shard.expect("marked as a shard");
    assert_eq!((info.shard.index, info.shard.count), (2, 3));
    assert_eq!(info.fingerprint.len(), 64);
}

/// `examples/cluster/slurm.sh` itself, with a stand-in `sbatch` that runs each array task
/// (with the Slurm array variables) and then the dependent merge job on this machine.
#[test]
fn the_slurm_example_runs_with_a_stand_in_sbatch() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = tmp.path().join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let fake = bin.join("sbatch");
    std::fs::write(
        &fake,
        r#"#!/usr/bin/env bash
# Stand-in sbatch: --array=A-B runs the --wrap command once per index, then prints an id.
set -euo pipefail
array=""; wrap=""
for a in "$@"; do
  case "$a" in
    --array=*) array="${a#--array=}" ;;
    --wrap=*) wrap="${a#--wrap=}" ;;
  esac
done
if [ -n "$array" ]; then
  lo=${array%-*}; hi=${array#*-}
  for i in $(seq "$lo" "$hi"); do
    SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=$((hi - lo + 1)) bash -c "$wrap"
  done
  echo 1001
else
  bash -c "$wrap"
  echo 1002
fi
"#,
    )
    .unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let work = tmp.path().join("work");
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/cluster/slurm.sh");
    let out = Command::new("bash")
        .arg(&script)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("PATH", path)
        .env("SHARDS", "3")
        .env("RUNS", "4")
        .env("WORK", &work)
        .env("PLANFIG", env!("CARGO_BIN_EXE_planfig"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let merged = read_results(&work.join("out/results.json")).unwrap();
    assert!(merged.metadata.shard.is_none());
    let shards: usize = (0..3)
        .map(|i| {
            read_results(&work.join(format!("shards/{i}/results.json")))
                .unwrap()
                .runs
                .len()
        })
        .sum();
    assert_eq!(merged.runs.len(), shards);
    assert!(work.join("out/report.html").is_file());
}

/// `--keep-paths figure` keeps the point lists of the figure runs only, the lengths of all;
/// shards that dropped their lists still merge into the unsharded references.
#[test]
fn keep_paths_figure_drops_lists_but_not_lengths_or_references() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenes();
    let run = |out: &Path, extra: &[&str]| {
        let mut a = vec![
            "run",
            sc.as_str(),
            "--keep-paths",
            "figure",
            "--out",
            s(out),
        ];
        a.extend(RUN);
        a.extend(extra);
        ok(&planfig(&a));
        read_results(&out.join("results.json")).unwrap()
    };
    let whole = run(&tmp.path().join("whole"), &[]);
    let all = {
        let out = tmp.path().join("all");
        let mut a = vec!["run", sc.as_str(), "--out", s(&out)];
        a.extend(RUN);
        ok(&planfig(&a));
        read_results(&out.join("results.json")).unwrap()
    };
    for (f, a) in whole.runs.iter().zip(&all.runs) {
        let (pf, pa) = (f.path.as_ref(), a.path.as_ref());
        assert_eq!(pf.map(|p| p.length_smoothed), pa.map(|p| p.length_smoothed));
        let lists = pf.map_or(0, |p| {
            p.path_raw.len() + p.path_pruned.len() + p.path_smoothed.len()
        });
        if f.run == 0 {
            assert_eq!(pf, pa, "the figure run keeps its lists");
        } else {
            assert_eq!(
                lists, 0,
                "run {} of {} kept its point lists",
                f.run, f.planner
            );
        }
    }
    assert_eq!(
        whole.reference, all.reference,
        "references come from every run's path"
    );
    let dirs: Vec<_> = (0..3).map(|i| tmp.path().join(format!("k{i}"))).collect();
    for (i, d) in dirs.iter().enumerate() {
        run(d, &["--shard", &format!("{i}/3")]);
    }
    let merged = tmp.path().join("merged");
    ok(&planfig(&[
        "merge",
        s(&dirs[0]),
        s(&dirs[1]),
        s(&dirs[2]),
        "--out",
        s(&merged),
    ]));
    let m = read_results(&merged.join("results.json")).unwrap();
    assert_eq!(m.reference, whole.reference);
}

/// `planfig args…` of the test binary with exactly the Slurm variables `env`.
fn planfig_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(bin());
    c.args(args);
    for k in ["ID", "COUNT", "MIN", "MAX"] {
        c.env_remove(format!("SLURM_ARRAY_TASK_{k}"));
    }
    c.env_remove("JOB_COMPLETION_INDEX");
    c.envs(env.iter().copied()).output().unwrap()
}

#[test]
fn inconsistent_arrays_shards_and_outputs_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let sc = scenes();
    let shard = |count: Option<&str>, env: &[(&str, &str)]| {
        let mut a = vec![
            "run",
            sc.as_str(),
            "--runs",
            "2",
            "--out",
            s(&out),
            "--shard",
            "auto",
        ];
        a.extend(count.map(|c| ["--shard-count", c]).iter().flatten());
        planfig_env(&a, env)
    };
    let (id, min, max, n) = (
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_COUNT",
    );
    for (count, env, says) in [
        (
            None,
            vec![(id, "3"), (min, "5"), (max, "2")],
            "MIN 5 is greater than SLURM_ARRAY_TASK_MAX 2",
        ),
        (
            None,
            vec![(id, "9"), (min, "1"), (max, "4")],
            "ID 9 is outside the array's range 1 to 4",
        ),
        (
            None,
            vec![(id, "0"), (min, "1"), (n, "4")],
            "ID 0 is below SLURM_ARRAY_TASK_MIN 1",
        ),
        (
            Some("3"),
            vec![(id, "1"), (n, "2")],
            "--shard-count gives 3 shards but SLURM_ARRAY_TASK_COUNT gives 2",
        ),
        (
            None,
            vec![(id, "4"), (min, "0"), (max, "12"), (n, "4")],
            "one contiguous array",
        ),
        (
            None,
            vec![(id, "18446744073709551615"), (n, "2")],
            "is out of range: at most 4294967295",
        ),
    ] {
        let o = shard(count, &env);
        fails_with(&o, says);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(id) && err.contains(env[0].1),
            "shows the values: {err}"
        );
    }
    assert!(!out.exists(), "nothing written");
    // Control: array 1-4, task 2 is shard 1 of 4.
    ok(&shard(None, &[(id, "2"), (min, "1"), (max, "4"), (n, "4")]));
    let info = read_results(&out.join("results.json"))
        .unwrap()
        .metadata
        .shard
        .unwrap();
    assert_eq!((info.shard.index, info.shard.count), (1, 4));

    // Shards of different --keep-paths do not merge; nor does a merge into a shard's folder.
    let dirs: Vec<_> = (0..2).map(|i| tmp.path().join(format!("s{i}"))).collect();
    for (i, keep) in [(0, "figure"), (1, "all")] {
        let spec = format!("{i}/2");
        let a = [
            "run",
            sc.as_str(),
            "--runs",
            "2",
            "--keep-paths",
            keep,
            "--shard",
            &spec,
        ];
        ok(&planfig_env(
            &[&a[..], &["--out", s(&dirs[i])]].concat(),
            &[],
        ));
    }
    let merged = tmp.path().join("merged");
    let merge = |dirs: &[&Path], out: &Path| {
        let mut a = vec!["merge"];
        a.extend(dirs.iter().map(|d| s(d)));
        a.extend(["--out", s(out)]);
        planfig_env(&a, &[])
    };
    fails_with(
        &merge(&[&dirs[0], &dirs[1]], &merged),
        "different --keep-paths (figure and all)",
    );
    let again = [
        "run",
        sc.as_str(),
        "--runs",
        "2",
        "--keep-paths",
        "figure",
        "--shard",
        "1/2",
    ];
    ok(&planfig_env(
        &[&again[..], &["--out", s(&dirs[1])]].concat(),
        &[],
    ));
    let before = std::fs::read(dirs[0].join("results.json")).unwrap();
    let alias = tmp.path().join("alias");
    std::os::unix::fs::symlink(&dirs[0], &alias).unwrap();
    for out in [&dirs[0], &alias, &dirs[0].join(".")] {
        fails_with(
            &merge(&[&dirs[0], &dirs[1]], out),
            "is the folder of the shard",
        );
    }
    assert_eq!(std::fs::read(dirs[0].join("results.json")).unwrap(), before);
    ok(&merge(&[&dirs[0], &dirs[1]], &merged));

    // A run held twice (the count still right) is named as such.
    let file = dirs[1].join("results.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
    let other: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dirs[0].join("results.json")).unwrap()).unwrap();
    v["runs"][0] = other["runs"][0].clone();
    std::fs::write(&file, serde_json::to_vec(&v).unwrap()).unwrap();
    fails_with(
        &merge(&[&dirs[0], &dirs[1]], &merged),
        "is held more than once by the shards",
    );
}
