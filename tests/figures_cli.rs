//! `planfig figures` end to end: results, figures, charts, report and manifest agree on
//! what was written and by which renderer.

use std::process::Command;

fn planfig(args: &[&str], no_gpu: bool) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_planfig"));
    c.args(args);
    if no_gpu {
        c.env("PLANFIG_NO_GPU", "1");
    } else {
        c.env_remove("PLANFIG_NO_GPU");
    }
    c.output().expect("run planfig")
}

fn manifest(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn figures_records_renderer_and_embeds_every_figure() {
    for no_gpu in [true, false] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let o = planfig(
            &[
                "figures",
                "scenes/paper-2d.toml",
                "--runs",
                "2",
                "--out",
                out.to_str().unwrap(),
            ],
            no_gpu,
        );
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{stderr}");
        let m = manifest(&out);
        let figs: Vec<_> = m["artifacts"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|a| a["kind"] == "figure")
            .collect();
        let names: Vec<_> = figs
            .iter()
            .map(|a| a["path"].as_str().unwrap().to_string())
            .collect();
        assert_eq!(
            names,
            [
                "figures/paper-2d-rrt.png",
                "figures/paper-2d-improved.png",
                "figures/paper-2d-rrt-connect.png",
                "figures/paper-2d-rrt-star.png",
                "figures/paper-2d-informed-rrt-star.png",
                "figures/paper-2d-compare.png"
            ]
        );
        for a in &figs {
            assert_eq!(a["scene"], "paper-2d");
            let renderer = a["renderer"].as_str().unwrap();
            if no_gpu {
                assert_eq!(renderer, "plotters");
                assert!(
                    stderr.contains("plotters (auto: wgpu unavailable"),
                    "{stderr}"
                );
            } else if renderer == "wgpu" {
                // Adapter names carry their own parentheses: keep them balanced.
                let adapter = a["adapter"].as_str().unwrap();
                assert_eq!(
                    adapter.matches('(').count(),
                    adapter.matches(')').count(),
                    "{adapter}"
                );
            } else {
                assert_eq!(renderer, "plotters");
                assert!(
                    std::env::var("PLANFIG_REQUIRE_WGPU").map_or(true, |v| v != "1"),
                    "no adapter in CI"
                );
            }
        }
        assert_eq!(figs[0]["planner"], "rrt");
        assert!(
            figs[5]["planner"].is_null(),
            "the comparison figure belongs to no single planner"
        );
        let html = std::fs::read_to_string(out.join("report.html")).unwrap();
        use base64::Engine;
        for name in &names {
            let b64 = base64::engine::general_purpose::STANDARD
                .encode(std::fs::read(out.join(name)).unwrap());
            assert!(html.contains(&b64), "{name} is not embedded in report.html");
        }
    }
}

#[test]
fn wgpu_without_adapter_fails_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = planfig(
        &[
            "figures",
            "scenes/paper-2d.toml",
            "--renderer",
            "wgpu",
            "--out",
            out.to_str().unwrap(),
        ],
        true,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--renderer wgpu needs a GPU adapter"));
    assert!(!out.exists(), "nothing may be written");
}

/// `--no-animations` writes the stills, charts and report without `animations/`, and a
/// folder that had animations loses them (the generation is the command's). Control: the
/// same command without the flag writes one animation per planner.
#[test]
fn no_animations_writes_no_animations_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "figures",
            "scenes/paper-2d.toml",
            "--runs",
            "1",
            "--planners",
            "rrt,improved",
            "--renderer",
            "plotters",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = planfig(&args, true);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let kinds: Vec<String> = manifest(&out)["artifacts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a["kind"].as_str().unwrap().to_string())
            .collect();
        kinds
    };
    let with = run(&[]);
    assert_eq!(with.iter().filter(|k| *k == "animation").count(), 2);
    assert!(out.join("animations/paper-2d-rrt.png").is_file());
    let without = run(&["--no-animations"]);
    assert!(!without.iter().any(|k| k == "animation"), "{without:?}");
    assert!(
        !out.join("animations").exists(),
        "the old animations are gone"
    );
    assert!(out.join("figures/paper-2d-rrt.png").is_file());
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        !html.contains(": animation\""),
        "the report embeds no animation"
    );
}
