//! A hostile user's inputs and surroundings, through the binary: closed pipes, full devices,
//! FIFOs and devices as scenes, broken symbolic links, over-long names, duplicate names and
//! planners. Each ends in a clear message with exit 2 or a correct run, never a panic (101)
//! or a hang. Every refusal has a neighbour that still passes.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

fn planfig() -> Command {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
}

fn run(args: &[&str]) -> Output {
    planfig().args(args).output().expect("run planfig")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const SCENE: &str = r#"
name = "tiny"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 15.0]
goal = [80.0, 80.0]

[[obstacle]]
shape = "circle"
center = [30.0, 30.0]
radius = 10.0

[experiment]
runs = 1
"#;

fn write(dir: &Path, file: &str, text: &str) -> PathBuf {
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Waits for the child at most `limit`, killing it (and failing) when it runs longer.
fn wait_bounded(mut child: Child, limit: Duration, what: &str) -> (ExitStatus, String) {
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                e.read_to_string(&mut err).unwrap();
            }
            return (status, err);
        }
        if t0.elapsed() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("{what} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs planfig with standard output connected to a pipe whose reading end is already closed.
fn into_closed_pipe(args: &[&str]) -> (ExitStatus, String) {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let child = planfig()
        .args(args)
        .stdout(writer)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_bounded(child, Duration::from_secs(60), "planfig into a closed pipe")
}

#[test]
fn a_closed_stdout_pipe_ends_quietly_with_the_commands_own_status() {
    // Control: with a reader there are lines to write.
    let o = run(&["check", "scenes"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 8);

    let (status, err) = into_closed_pipe(&["check", "scenes"]);
    assert_eq!(status.code(), Some(0), "stderr: {err}");
    assert_eq!(err, "", "a closed pipe needs no message");

    // The status is the verdict, not the pipe: a bad scene still exits 2 and is reported.
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "a.toml", SCENE);
    write(
        d.path(),
        "b.toml",
        &SCENE.replace("radius = 10.0", "radius = -1.0"),
    );
    let (status, err) = into_closed_pipe(&["check", s(d.path())]);
    assert_eq!(status.code(), Some(2), "stderr: {err}");
    assert!(err.contains("b.toml") && err.contains("radius"), "{err}");
    assert!(!err.contains("panicked"), "{err}");

    // diff too (identical images: exit 0, quietly).
    let png = d.path().join("x.png");
    image::RgbImage::from_pixel(40, 30, image::Rgb([9, 99, 199]))
        .save(&png)
        .unwrap();
    let (status, err) = into_closed_pipe(&["diff", s(&png), s(&png)]);
    assert_eq!(status.code(), Some(0), "stderr: {err}");
    assert_eq!(err, "");
}

#[test]
fn a_full_stdout_device_is_an_error_with_exit_2() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        println!("SKIP: no /dev/full");
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let png = d.path().join("x.png");
    image::RgbImage::from_pixel(40, 30, image::Rgb([9, 99, 199]))
        .save(&png)
        .unwrap();
    for args in [vec!["check", "scenes"], vec!["diff", s(&png), s(&png)]] {
        let o = planfig()
            .args(&args)
            .stdout(std::fs::File::create(full).unwrap())
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("planfig: error: cannot write to standard output: "),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn a_closed_stderr_cannot_turn_an_error_into_a_panic() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let child = planfig()
        .args(["check", "/nonexistent/scene.toml"])
        .stdout(Stdio::null())
        .stderr(writer)
        .spawn()
        .unwrap();
    let (status, _) = wait_bounded(child, Duration::from_secs(30), "planfig");
    assert_eq!(status.code(), Some(2));
}

#[test]
fn devices_fifos_and_huge_files_are_refused_by_name() {
    let o = run(&["check", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("/dev/zero: cannot read: a character device, not a regular file"));

    let d = tempfile::tempdir().unwrap();
    let fifo = d.path().join("pipe.toml");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        // Opening a FIFO for reading blocks until a writer comes: it must not even be opened.
        for args in [vec!["check", s(&fifo)], vec!["check", s(d.path())]] {
            let child = planfig()
                .args(&args)
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            let (status, err) = wait_bounded(child, Duration::from_secs(30), "check of a FIFO");
            assert_eq!(status.code(), Some(2), "{err}");
            assert!(err.contains("pipe.toml: cannot read: a FIFO"), "{err}");
        }
    } else {
        println!("SKIP: mkfifo unavailable");
    }

    // One byte over the limit (sparse, so the test writes nothing); the size is named.
    let big = d.path().join("big.toml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(64 * 1024 * 1024 + 1)
        .unwrap();
    let o = run(&["check", s(&big)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "big.toml: cannot read: 67108865 bytes is larger than the limit of 67108864 bytes"
        ),
        "{}",
        stderr(&o)
    );
    // Control: a regular scene padded to 1 MB with a comment is read.
    let padded = format!("{SCENE}\n# {}\n", "x".repeat(1 << 20));
    let o = run(&["check", s(&write(d.path(), "padded.toml", &padded))]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn dangling_and_looping_symlinks_in_a_directory_are_reported() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "good.toml", SCENE);
    // Control: the directory alone is fine.
    assert_eq!(run(&["check", s(d.path())]).status.code(), Some(0));

    std::os::unix::fs::symlink("nowhere.toml", d.path().join("dangling.toml")).unwrap();
    std::os::unix::fs::symlink("loop.toml", d.path().join("loop.toml")).unwrap();
    let o = run(&["check", s(d.path())]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(
            "dangling.toml: cannot read: dangling or looping symbolic link (to nowhere.toml)"
        ),
        "{err}"
    );
    assert!(
        err.contains("loop.toml: cannot read: dangling or looping symbolic link"),
        "{err}"
    );
    // Every bad file is reported, and the good one still gets its `ok` line.
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("good.toml: tiny"), "{out}");

    let out_dir = d.path().join("out");
    let o = run(&["run", s(d.path()), "--out", s(&out_dir)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("dangling.toml"), "{}", stderr(&o));
    assert!(!out_dir.exists());
}

#[test]
fn names_are_capped_at_200_characters() {
    let d = tempfile::tempdir().unwrap();
    let long = "n".repeat(201);
    let p = write(
        d.path(),
        "long.toml",
        &SCENE.replace("\"tiny\"", &format!("\"{long}\"")),
    );
    let o = run(&["check", s(&p)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("long.toml: name: is 201 characters long; at most 200 are allowed"),
        "{}",
        stderr(&o)
    );
    let out_dir = d.path().join("out");
    assert_eq!(
        run(&["run", s(&p), "--out", s(&out_dir)]).status.code(),
        Some(2)
    );
    assert!(
        !out_dir.exists(),
        "nothing may be written for a rejected name"
    );

    // Control: 200 characters are accepted, and every output file name is writable.
    let ok = "n".repeat(200);
    let p = write(
        d.path(),
        "ok.toml",
        &SCENE.replace("\"tiny\"", &format!("\"{ok}\"")),
    );
    let o = run(&[
        "figures",
        s(&p),
        "--out",
        s(&out_dir),
        "--renderer",
        "plotters",
        "--threads",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out_dir.join(format!("figures/{ok}-compare.png")).is_file());
}

#[test]
fn check_applies_runs_rule_of_unique_names_across_inputs() {
    let (d1, d2) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let a = write(d1.path(), "a.toml", SCENE);
    let b = write(d2.path(), "b.toml", SCENE);
    let o = run(&["check", s(d1.path()), s(d2.path())]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let want = format!(
        "{}: name: \"tiny\" is already used by {}",
        b.display(),
        a.display()
    );
    assert!(err.contains(&want), "{err}");
    // The first is still reported ok; run rejects the pair with the same message.
    assert!(String::from_utf8_lossy(&o.stdout).contains("a.toml: tiny"));
    let out_dir = d1.path().join("out");
    let o = run(&["run", s(d1.path()), s(d2.path()), "--out", s(&out_dir)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains(&want), "{}", stderr(&o));
    // Control: different names pass both.
    write(d2.path(), "b.toml", &SCENE.replace("\"tiny\"", "\"other\""));
    assert_eq!(
        run(&["check", s(d1.path()), s(d2.path())]).status.code(),
        Some(0)
    );
}

#[test]
fn duplicate_planners_are_rejected() {
    let d = tempfile::tempdir().unwrap();
    let p = write(d.path(), "s.toml", SCENE);
    let out_dir = d.path().join("out");
    for planners in [
        vec!["--planners", "rrt,rrt"],
        vec!["--planners", "rrt,improved,rrt"],
        vec!["--planners", "improved", "--planners", "improved"],
    ] {
        for cmd in ["run", "figures"] {
            let mut args = vec![cmd, s(&p), "--out", s(&out_dir)];
            args.extend(&planners);
            let o = run(&args);
            assert_eq!(o.status.code(), Some(2), "{args:?}");
            assert!(stderr(&o).contains("is listed twice"), "{}", stderr(&o));
            assert!(!out_dir.exists());
        }
    }
    let twice = SCENE.replace(
        "runs = 1",
        "runs = 1\nplanners = [\"improved\", \"improved\"]",
    );
    let o = run(&["check", s(&write(d.path(), "s.toml", &twice))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "experiment.planners[1]: \"improved\" is already listed as experiment.planners[0]"
        ),
        "{}",
        stderr(&o)
    );
    // Control: distinct planners run once each.
    let p = write(d.path(), "s.toml", SCENE);
    let o = run(&[
        "run",
        s(&p),
        "--out",
        s(&out_dir),
        "--planners",
        "improved,rrt",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out_dir.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "one run per planner: {csv}");
}
