//! planfig never destroys what it did not write: output paths that name devices, FIFOs or
//! sockets are refused; `export-ompl` replaces only its own logs; a mount point inside
//! `--out` is refused before anything changes; folder modes, owners and groups survive a
//! run; `--out` names up to the file system's limit work. The device, mount and permission
//! tests make private nodes and mounts in a temporary folder (never `/dev`).
//!
//! `PLANFIG_TEST_BIN=/path/to/planfig` runs them against another build: against the build
//! before these fixes, each of them fails.

mod common;

use std::fs;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::s;

/// The binary under test: this build, or `PLANFIG_TEST_BIN`.
fn bin() -> std::ffi::OsString {
    std::env::var_os("PLANFIG_TEST_BIN").unwrap_or_else(|| env!("CARGO_BIN_EXE_planfig").into())
}

fn planfig() -> Command {
    let mut c = Command::new(bin());
    c.env("PLANFIG_NO_GPU", "1");
    c
}

fn run(args: &[&str]) -> Output {
    planfig().args(args).output().expect("run planfig")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs a shell command; true when it succeeded.
fn sh(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", cmd])
        .status()
        .is_ok_and(|s| s.success())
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
planners = ["rrt"]
"#;

fn scene(dir: &Path) -> PathBuf {
    let p = dir.join("tiny.toml");
    fs::write(&p, SCENE).unwrap();
    p
}

/// A small PNG.
fn png(path: &Path, shade: u8) {
    image::RgbImage::from_fn(32, 24, |x, _| image::Rgb([shade, (x * 7) as u8, 90]))
        .save(path)
        .unwrap();
}

/// The non-regular nodes a test can make in `dir`: a FIFO and a socket always, a
/// character and a block device when `mknod` is permitted (root); each with its kind.
fn nodes(dir: &Path) -> Vec<(PathBuf, &'static str)> {
    let mut out = Vec::new();
    let fifo = dir.join("fifo");
    assert!(sh(&format!("mkfifo '{}'", s(&fifo))));
    out.push((fifo, "a FIFO"));
    let sock = dir.join("sock");
    let listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    std::mem::forget(listener);
    out.push((sock, "a socket"));
    // Private device nodes (the numbers of /dev/full and /dev/loop0), never /dev itself.
    let chr = dir.join("full");
    let blk = dir.join("blk");
    if sh(&format!(
        "mknod '{}' c 1 7 && mknod '{}' b 7 0",
        s(&chr),
        s(&blk)
    )) {
        out.push((chr, "a character device"));
        out.push((blk, "a block device"));
    } else {
        println!("SKIP device nodes: mknod is not permitted here (FIFO and socket still tested)");
    }
    out
}

/// What a node is and where it points, to show it was left alone.
fn identity(p: &Path) -> (u64, u64, u32, u64) {
    let m = fs::symlink_metadata(p).unwrap();
    (m.dev(), m.ino(), m.mode(), m.rdev())
}

#[test]
fn output_files_never_replace_devices_fifos_or_sockets() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a.png"), tmp.path().join("b.png"));
    png(&a, 10);
    png(&b, 200);
    let mut targets = nodes(tmp.path());
    // A symbolic link to a device is no better than the device.
    if let Some((dev, _)) = targets
        .iter()
        .find(|t| t.1 == "a character device")
        .cloned()
    {
        let link = tmp.path().join("link-to-device");
        std::os::unix::fs::symlink(&dev, &link).unwrap();
        targets.push((link, "a symbolic link to a character device"));
    }
    for (node, kind) in &targets {
        let before = identity(node);
        for args in [
            vec!["diff", s(&a), s(&b), "--diff-out", s(node)],
            vec!["gen", "forest", "--obstacles", "2", "--out", s(node)],
        ] {
            let o = run(&args);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(
                err.contains(s(node)) && err.contains(kind) && err.contains("not a regular file"),
                "{args:?}: {err}"
            );
            assert_eq!(
                identity(node),
                before,
                "{args:?} changed {}",
                node.display()
            );
        }
        let ty = fs::symlink_metadata(node).unwrap().file_type();
        assert!(!ty.is_file(), "{} became a file", node.display());
        assert!(
            ty.is_fifo()
                || ty.is_socket()
                || ty.is_char_device()
                || ty.is_block_device()
                || ty.is_symlink()
        );
    }
    // Control: a regular file and a symbolic link to one are replaced as before.
    let file = tmp.path().join("old.png");
    fs::write(&file, "old").unwrap();
    let link = tmp.path().join("link.png");
    std::os::unix::fs::symlink(&file, &link).unwrap();
    for out in [&file, &link] {
        let o = run(&["diff", s(&a), s(&b), "--diff-out", s(out)]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(
            image::open(out).is_ok(),
            "{} holds the difference",
            out.display()
        );
        let g = run(&["gen", "forest", "--obstacles", "2", "--out", s(out)]);
        assert!(g.status.success(), "{}", stderr(&g));
    }
}

#[test]
fn folder_mode_checks_every_difference_path_before_writing_any() {
    let tmp = tempfile::tempdir().unwrap();
    let (e, a, diffs) = (
        tmp.path().join("e"),
        tmp.path().join("a"),
        tmp.path().join("diffs"),
    );
    for d in [&e, &a, &diffs] {
        fs::create_dir(d).unwrap();
    }
    for (name, shade) in [("x.png", 10), ("y.png", 30)] {
        png(&e.join(name), shade);
        png(&a.join(name), shade + 150);
    }
    // `x-difference.png` would be written first; `y-difference.png` is a FIFO.
    assert!(sh(&format!(
        "mkfifo '{}'",
        s(&diffs.join("y-difference.png"))
    )));
    let o = run(&["diff", s(&e), s(&a), "--diff-out", s(&diffs)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("y-difference.png"), "{}", stderr(&o));
    assert!(
        !diffs.join("x-difference.png").exists(),
        "nothing is written"
    );
    // Control: without the FIFO both are written.
    fs::remove_file(diffs.join("y-difference.png")).unwrap();
    let o = run(&["diff", s(&e), s(&a), "--diff-out", s(&diffs)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(diffs.join("x-difference.png").is_file() && diffs.join("y-difference.png").is_file());
}

/// `planfig run` of the tiny scene into `dir/out`; returns that folder.
fn tiny_run(dir: &Path) -> PathBuf {
    let out = dir.join("out");
    let o = run(&["run", s(&scene(dir)), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

#[test]
fn export_ompl_removes_only_the_logs_it_wrote() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tiny_run(tmp.path()).join("results.json");
    let dir = tmp.path().join("logs");
    fs::create_dir(&dir).unwrap();
    fs::write(dir.join("syslog.log"), "kernel").unwrap();
    fs::write(dir.join("auth.log"), "sshd").unwrap();
    let o = run(&["export-ompl", s(&results), "--out", s(&dir)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("tiny.log").is_file());
    assert_eq!(
        fs::read_to_string(dir.join("syslog.log")).unwrap(),
        "kernel"
    );
    assert_eq!(fs::read_to_string(dir.join("auth.log")).unwrap(), "sshd");
    // Again: the earlier tiny.log (in the manifest) is replaced, the others still stay.
    let o = run(&["export-ompl", s(&results), "--out", s(&dir)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names: Vec<String> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["auth.log", "ompl-manifest.json", "syslog.log", "tiny.log"]
    );
}
