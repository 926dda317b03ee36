//! The output-folder guarantee, checked on the binary: a killed, failed or concurrent
//! command leaves `--out` either as it was or complete, with a manifest that verifies.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use sha2::{Digest, Sha256};

fn planfig() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_planfig"));
    c.env("PLANFIG_NO_GPU", "1");
    c
}

fn run(args: &[&str]) -> Output {
    planfig().args(args).output().expect("run planfig")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Every file under `dir` (relative path → contents).
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.insert(
                    p.strip_prefix(root).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Checks that every artifact of the manifest exists with its size and hash, that every
/// planfig file in the folder is listed, and returns the hash of `results.json`.
fn verify(dir: &Path) -> String {
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap();
    let listed: Vec<String> = m["artifacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| {
            let path = a["path"].as_str().unwrap();
            let bytes = std::fs::read(dir.join(path))
                .unwrap_or_else(|e| panic!("{path} listed but unreadable: {e}"));
            assert_eq!(a["bytes"].as_u64().unwrap(), bytes.len() as u64, "{path}");
            assert_eq!(a["sha256"].as_str().unwrap(), hex(&bytes), "{path}");
            assert!(!path.contains("staging"), "{path}");
            path.to_string()
        })
        .collect();
    for f in tree(dir).keys() {
        let f = f.to_str().unwrap().to_string();
        if f != "manifest.json" && f != "keep.txt" {
            assert!(listed.contains(&f), "{f} is in the folder but not listed");
        }
    }
    hex(&std::fs::read(dir.join("results.json")).unwrap())
}

fn figures_args<'a>(out: &'a str, seed: &'a str, runs: &'a str) -> Vec<&'a str> {
    vec![
        "figures",
        "scenes/paper-2d.toml",
        "scenes/paper-3d-env1.toml",
        "--out",
        out,
        "--renderer",
        "plotters",
        "--seed",
        seed,
        "--runs",
        runs,
        "--planners",
        "rrt,improved,rrt-connect",
    ]
}

#[test]
fn a_killed_figures_run_leaves_a_verifying_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = run(&figures_args(s(&out), "1", "5"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(out.join("keep.txt"), "a user's file").unwrap();
    let first = verify(&out);
    let first_tree = tree(&out);

    // How long a complete run takes, to spread the kills over it.
    let t = Instant::now();
    let o = run(&figures_args(s(&out), "2", "5"));
    assert!(o.status.success());
    let full = t.elapsed();
    let second = verify(&out);
    assert_ne!(first, second, "another seed gives other results");
    let second_tree = tree(&out);

    let complete: Vec<PathBuf> = second_tree.keys().cloned().collect();
    let mut seen_old = 0;
    let mut seen_new = 0;
    for (i, frac) in [0.05, 0.3, 0.6, 0.8, 0.9, 1.0, 1.2, 2.0].iter().enumerate() {
        let before = tree(&out);
        // Alternate the seeds so that every kill interrupts a change of contents.
        let seed = if i % 2 == 0 { "1" } else { "2" };
        let mut child = planfig()
            .args(figures_args(s(&out), seed, "5"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(full.mul_f64(*frac));
        let _ = child.kill(); // SIGKILL
        let status = child.wait().unwrap();
        let now = tree(&out);
        verify(&out);
        if now == before {
            seen_old += 1;
        } else {
            // The new generation, complete: the same files as any complete run.
            assert_eq!(
                now.keys().cloned().collect::<Vec<_>>(),
                complete,
                "kill {i} ({status}): a mixed folder"
            );
            assert_ne!(hex(&now[Path::new("results.json")]), "");
            seen_new += 1;
        }
    }
    let _ = first_tree;
    // The next run removes what the killed ones left beside the folder.
    let o = run(&figures_args(s(&out), "1", "5"));
    assert!(o.status.success());
    eprintln!("kills: {seen_old} left the previous folder, {seen_new} the new one");
    assert!(
        seen_old > 0,
        "no kill landed before the commit: the test proves nothing"
    );
    // Nothing a killed run left is visible, and the next run removed its staging folder.
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("staging"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn a_failing_render_step_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = run(&figures_args(s(&out), "1", "2"));
    assert!(o.status.success());
    // Make the render step fail: `figures` becomes a file.
    std::fs::remove_dir_all(out.join("figures")).unwrap();
    std::fs::write(out.join("figures"), "in the way").unwrap();
    let before = tree(&out);
    for cmd in [
        figures_args(s(&out), "3", "2"),
        vec![
            "render",
            "scenes/paper-2d.toml",
            "--out",
            s(&out),
            "--renderer",
            "plotters",
        ],
        vec!["report", "--results", "RESULTS", "--renderer", "plotters"],
    ] {
        let results = out.join("results.json");
        let cmd: Vec<&str> = cmd
            .iter()
            .map(|a| if *a == "RESULTS" { s(&results) } else { a })
            .collect();
        let o = run(&cmd);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}");
        assert_eq!(tree(&out), before, "{cmd:?} changed the folder");
    }
    // Negative control: with the obstacle gone the same command succeeds and changes it.
    std::fs::remove_file(out.join("figures")).unwrap();
    let o = run(&figures_args(s(&out), "3", "2"));
    assert!(o.status.success());
    verify(&out);
}

#[test]
fn a_second_writer_is_refused_while_the_first_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let mut first = planfig()
        .args([
            "run",
            "scenes/paper-3d-env3.toml",
            "--out",
            s(&out),
            "--runs",
            "4000",
            "--planners",
            "rrt,improved",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the first holds the lock (its staging folder exists).
    let deadline = Instant::now() + Duration::from_secs(30);
    while !std::fs::read_dir(tmp.path())
        .unwrap()
        .any(|e| e.unwrap().file_name().to_string_lossy().contains("staging"))
    {
        assert!(Instant::now() < deadline, "the first run never started");
        std::thread::sleep(Duration::from_millis(5));
    }
    let second = run(&[
        "run",
        "scenes/paper-2d.toml",
        "--out",
        s(&out),
        "--runs",
        "2",
    ]);
    let first_status = first.wait().unwrap();
    assert_eq!(second.status.code(), Some(2));
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(err.contains("another planfig is writing to"), "{err}");
    assert!(first_status.success());
    verify(&out);
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(
        r["runs"].as_array().unwrap().len(),
        2 * 4000,
        "the first run's results"
    );
    // Negative control: once the first is done, the second may write.
    let again = run(&[
        "run",
        "scenes/paper-2d.toml",
        "--out",
        s(&out),
        "--runs",
        "2",
    ]);
    assert!(again.status.success());
}

#[test]
fn leftover_staging_folders_are_removed_and_never_listed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let prefix = planfig::fsutil::outdir::sidecar_prefix(std::ffi::OsStr::new("out"));
    let left = tmp.path().join(format!("{prefix}staging-12345-0"));
    std::fs::create_dir_all(left.join("figures")).unwrap();
    std::fs::write(left.join("results.json"), "half written").unwrap();
    let o = run(&[
        "run",
        "scenes/paper-2d.toml",
        "--out",
        s(&out),
        "--runs",
        "2",
    ]);
    assert!(o.status.success());
    assert!(!left.exists(), "the leftover was removed");
    verify(&out);
}

#[test]
fn report_redraws_the_figures_of_the_run_that_wrote_the_results() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    // A seed other than the scenes' own: figures must follow the results, not the scene.
    let o = run(&figures_args(s(&out), "99", "3"));
    assert!(o.status.success());
    let figures: BTreeMap<_, _> = tree(&out)
        .into_iter()
        .filter(|(p, _)| p.starts_with("figures"))
        .collect();
    assert_eq!(figures.len(), 8, "two scenes × (three planners + compare)");
    let copy = tmp.path().join("copy");
    std::fs::create_dir(&copy).unwrap();
    std::fs::copy(out.join("results.json"), copy.join("results.json")).unwrap();
    let o = run(&[
        "report",
        "--results",
        s(&copy.join("results.json")),
        "--renderer",
        "plotters",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let redrawn: BTreeMap<_, _> = tree(&copy)
        .into_iter()
        .filter(|(p, _)| p.starts_with("figures"))
        .collect();
    assert_eq!(
        redrawn, figures,
        "report draws exactly the recorded figures"
    );
    // Negative control: the scenes' own seed gives other figures.
    let other = tmp.path().join("other");
    let o = run(&figures_args(s(&other), "1", "3"));
    assert!(o.status.success());
    let theirs: BTreeMap<_, _> = tree(&other)
        .into_iter()
        .filter(|(p, _)| p.starts_with("figures"))
        .collect();
    assert_ne!(theirs, figures);
}
