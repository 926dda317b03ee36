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
        if let Some(git_dir) = git(dir, &["rev-parse", "--absolute-git-dir"]) {
            println!("cargo:rerun-if-changed={git_dir}/HEAD");
            println!("cargo:rerun-if-changed={git_dir}/index");
            if let Some(r) = git(dir, &["symbolic-ref", "-q", "HEAD"]) {
                println!("cargo:rerun-if-changed={git_dir}/{r}");
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
