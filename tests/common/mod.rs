//! Helpers shared by the integration tests that run the `planfig` binary.
#![allow(dead_code)] // each test crate uses its own subset

use std::path::Path;
use std::process::{Command, Output};

pub mod figures;
pub mod hand_built;
pub mod poppler;

use planfig::experiment::Results;

/// The binary under test: this build, or the one `PLANFIG_TEST_BIN` names (another build,
/// e.g. the one before a fix, to see a test fail).
pub fn bin() -> std::ffi::OsString {
    std::env::var_os("PLANFIG_TEST_BIN").unwrap_or_else(|| env!("CARGO_BIN_EXE_planfig").into())
}

/// A small 2D scene named `tiny`: one circle, standard RRT only, `runs` runs.
pub fn tiny_scene(runs: u32) -> String {
    format!(
        r#"
name = "tiny"
dim = 2
bounds = {{ min = [0.0, 0.0], max = [100.0, 100.0] }}
start = [10.0, 15.0]
goal = [80.0, 80.0]

[[obstacle]]
shape = "circle"
center = [30.0, 30.0]
radius = 10.0

[experiment]
runs = {runs}
planners = ["rrt"]
"#
    )
}

/// Runs the binary under test ([`bin`]) with `args`.
pub fn planfig(args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .output()
        .expect("planfig runs")
}

/// Asserts that a run succeeded, showing its stderr otherwise.
pub fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "planfig failed: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A temporary path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

/// Writes the four result files of `r` into `dir` (as `planfig run` would).
pub fn write_results(dir: &Path, r: &Results) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    for (file, bytes) in planfig::experiment::output::result_files(r)? {
        std::fs::write(dir.join(file.file_name()), bytes)?;
    }
    Ok(())
}

/// The wgpu renderer, or `None` with a skip line when no adapter opens; with
/// `PLANFIG_REQUIRE_WGPU=1` a missing adapter fails the test instead.
pub fn wgpu_or_skip() -> Option<planfig::render::wgpu::WgpuRenderer> {
    match planfig::render::wgpu::WgpuRenderer::new() {
        Ok(r) => Some(r),
        Err(e) => {
            if std::env::var("PLANFIG_REQUIRE_WGPU").is_ok_and(|v| v == "1") {
                panic!("PLANFIG_REQUIRE_WGPU=1 but the wgpu renderer is unavailable: {e}");
            }
            println!("SKIP wgpu tests: no adapter ({e})");
            None
        }
    }
}
