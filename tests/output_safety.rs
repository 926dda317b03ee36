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

use common::{bin, s, tiny_scene};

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

fn scene(dir: &Path) -> PathBuf {
    let p = dir.join("tiny.toml");
    fs::write(&p, tiny_scene(1)).unwrap();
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

/// Whether this process is root (CI runs as root: the mount tests must run there).
fn root() -> bool {
    // SAFETY: geteuid only reads the process's credentials.
    unsafe { libc::geteuid() == 0 }
}

/// Runs `script` in a private mount namespace (`unshare -m`) with `$BIN` set to the binary
/// and returns its standard output; `None` (with a printed reason) where unshare is not
/// permitted and this is not root.
fn in_mount_namespace(script: &str) -> Option<String> {
    if !sh("unshare -m true 2>/dev/null") {
        assert!(
            !root(),
            "unshare -m fails as root: the mount tests cannot run"
        );
        println!("SKIP mount tests: unshare -m is not permitted for this user");
        return None;
    }
    let o = Command::new("unshare")
        .args(["-m", "sh", "-c", script])
        .env("BIN", bin())
        .env("PLANFIG_NO_GPU", "1")
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    Some(out)
}

/// Every path below `dir` with its contents (folders as `/`), to compare trees.
fn listing(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                out.push((rel + "/", Vec::new()));
                todo.push(p);
            } else {
                out.push((rel, fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn a_mount_point_inside_out_is_refused_before_anything_changes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tiny_run(tmp.path());
    let sc = tmp.path().join("tiny.toml");
    fs::create_dir(out.join("mnt")).unwrap();
    fs::create_dir(out.join("bound")).unwrap();
    let other = tmp.path().join("other");
    fs::create_dir(&other).unwrap();
    // In the namespace: a tmpfs (another st_dev) and a bind mount of the same file system,
    // each holding a file; planfig must refuse and leave both and --out as they were.
    let script = format!(
        r#"set -e
O='{out}'; S='{sc}'
mount -t tmpfs none "$O/mnt"; echo keep > "$O/mnt/keep.txt"
before=$(ls -laR "$O" | md5sum)
set +e
"$BIN" run "$S" --out "$O" 2>&1; echo "rc-tmpfs=$?"
echo "kept-tmpfs=$(cat "$O/mnt/keep.txt")"
umount "$O/mnt"
mount --bind '{other}' "$O/bound"; echo keep > "$O/bound/keep.txt"
"$BIN" run "$S" --out "$O" 2>&1; echo "rc-bind=$?"
echo "kept-bind=$(cat "$O/bound/keep.txt")"
umount "$O/bound"
mount -t tmpfs none "$O"
"$BIN" run "$S" --out "$O" 2>&1; echo "rc-self=$?"
umount "$O"
mount -t tmpfs none "$O/mnt"; echo keep > "$O/mnt/keep.txt"
after=$(ls -laR "$O" | md5sum)
[ "$before" = "$after" ] && echo same-tree
"#,
        out = s(&out),
        sc = s(&sc),
        other = s(&other),
    );
    let before = listing(&out);
    let Some(text) = in_mount_namespace(&script) else {
        return;
    };
    for want in [
        "rc-tmpfs=2",
        "kept-tmpfs=keep",
        "rc-bind=2",
        "kept-bind=keep",
        "rc-self=2",
        "same-tree",
    ] {
        assert!(text.contains(want), "{want} missing from:\n{text}");
    }
    assert!(
        text.contains(&format!(
            "{}/mnt is a mount point inside the output folder",
            s(&out)
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("{} is a mount point:", s(&out))),
        "{text}"
    );
    // Outside the namespace: --out, the bind mount's source and the parent are as they were.
    let mut expected = before;
    expected.retain(|(p, _)| !p.starts_with("bound/keep"));
    assert_eq!(listing(&out), expected);
    assert_eq!(
        fs::read_to_string(other.join("keep.txt")).unwrap(),
        "keep\n"
    );
    let names: Vec<String> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!names.iter().any(|n| n.contains("staging")), "{names:?}");
    // Control: without the mounts the same run succeeds.
    let o = run(&["run", s(&sc), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Mode (with setgid), owner and group of a path.
fn meta(p: &Path) -> (u32, u32, u32) {
    let m = fs::metadata(p).unwrap();
    (m.mode() & 0o7777, m.uid(), m.gid())
}

#[test]
fn folder_modes_owners_and_groups_survive_a_run() {
    if !root() {
        println!("SKIP folder owners: this test sets owners with chown, which needs root");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    fs::set_permissions(tmp.path(), fs::Permissions::from_mode(0o755)).unwrap();
    let out = tiny_run(tmp.path());
    let (private, shared) = (out.join("private"), out.join("private/shared"));
    fs::create_dir_all(&shared).unwrap();
    std::os::unix::fs::chown(&private, Some(65534), Some(65534)).unwrap();
    for (p, mode) in [(&out, 0o2770), (&private, 0o700), (&shared, 0o2750)] {
        fs::set_permissions(p, fs::Permissions::from_mode(mode)).unwrap();
    }
    std::os::unix::fs::chown(&out, Some(65534), Some(65534)).unwrap();
    let before: Vec<_> = [&out, &private, &shared].iter().map(|p| meta(p)).collect();
    let o = run(&["run", s(&tmp.path().join("tiny.toml")), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let after: Vec<_> = [&out, &private, &shared].iter().map(|p| meta(p)).collect();
    assert_eq!(
        after, before,
        "mode, owner and group of --out and its folders"
    );
    assert_eq!(before[0], (0o2770, 65534, 65534), "control: the setup took");
}

#[test]
fn folder_modes_survive_a_run_by_a_user_who_is_not_root() {
    if !root() || !sh("command -v setpriv >/dev/null") {
        println!("SKIP non-root run: needs root (to make the user's folder) and setpriv");
        return;
    }
    // Everything the user 65534 needs, in a folder it can reach: a copy of the binary, the
    // scene, and a work folder it owns.
    let tmp = tempfile::tempdir().unwrap();
    fs::set_permissions(tmp.path(), fs::Permissions::from_mode(0o755)).unwrap();
    let exe = tmp.path().join("planfig");
    fs::copy(bin(), &exe).unwrap();
    let sc = scene(tmp.path());
    let work = tmp.path().join("work");
    let (out, sub) = (work.join("out"), work.join("out/sub"));
    fs::create_dir_all(&sub).unwrap();
    for (p, mode) in [(&work, 0o755), (&out, 0o2770), (&sub, 0o700)] {
        std::os::unix::fs::chown(p, Some(65534), Some(65534)).unwrap();
        fs::set_permissions(p, fs::Permissions::from_mode(mode)).unwrap();
    }
    let before = (meta(&out), meta(&sub));
    let as_user = |args: &[&str]| {
        Command::new("setpriv")
            .args(["--reuid=65534", "--regid=65534", "--clear-groups", s(&exe)])
            .args(args)
            .env("PLANFIG_NO_GPU", "1")
            .output()
            .unwrap()
    };
    for _ in 0..2 {
        let o = as_user(&["run", s(&sc), "--out", s(&out)]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(
            (meta(&out), meta(&sub)),
            before,
            "a private 2770 / 700 pair stays so"
        );
    }
    assert_eq!(
        meta(&out.join("results.json")).1,
        65534,
        "the user really ran it"
    );
    // A folder of another owner inside: this user cannot give the new generation that
    // owner, so the run is refused and nothing changes.
    let foreign = out.join("roots");
    fs::create_dir(&foreign).unwrap();
    fs::set_permissions(&foreign, fs::Permissions::from_mode(0o777)).unwrap();
    let listed = listing(&out);
    let o = as_user(&["run", s(&sc), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("{} belongs to uid 0", s(&foreign))),
        "{}",
        stderr(&o)
    );
    assert_eq!(listing(&out), listed);
}

#[test]
fn out_names_up_to_the_file_system_limit_work() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scene(tmp.path());
    for len in [235, 250, 255] {
        let out = tmp.path().join("o".repeat(len));
        for _ in 0..2 {
            let o = run(&["run", s(&sc), "--out", s(&out)]);
            assert!(o.status.success(), "{len}: {}", stderr(&o));
        }
        assert!(out.join("results.json").is_file(), "{len}");
    }
    for e in fs::read_dir(tmp.path()).unwrap() {
        let n = e.unwrap().file_name();
        assert!(n.len() <= 255, "{n:?}");
    }
}
