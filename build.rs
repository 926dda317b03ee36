//! Records planfig's own build commit (not the user's working directory) as
//! `PLANFIG_GIT_COMMIT`, when planfig is built from a git checkout of itself.

use std::path::Path;
use std::process::Command;

fn git(dir: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(args)
        .output()
        .ok()?;
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (out.status.success() && !s.is_empty()).then_some(s)
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    // Only a checkout whose top level is this crate: a planfig vendored inside another
    // repository must not record that repository's commit.
    let top = git(dir, &["rev-parse", "--show-toplevel"]);
    let ours = top.is_some_and(|t| Path::new(&t).canonicalize().ok() == dir.canonicalize().ok());
    if ours {
        if let Some(commit) = git(dir, &["rev-parse", "--short=12", "HEAD"]) {
            let dirty = git(dir, &["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            let suffix = if dirty { "-dirty" } else { "" };
            println!("cargo:rustc-env=PLANFIG_GIT_COMMIT={commit}{suffix}");
        }
        // `--git-path`: in a linked worktree HEAD and the index are the worktree's own, but
        // branch refs (and packed-refs) live in the common git directory.
        let watch = |name: &str| {
            if let Some(p) = git(dir, &["rev-parse", "--git-path", name]) {
                println!("cargo:rerun-if-changed={}", dir.join(p).display());
            }
        };
        watch("HEAD");
        watch("index");
        if let Some(r) = git(dir, &["symbolic-ref", "-q", "HEAD"]) {
            let loose = git(dir, &["rev-parse", "--git-path", &r]);
            if loose.is_some_and(|p| dir.join(p).exists()) {
                watch(&r);
            } else {
                watch("packed-refs");
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
