//! The LaTeX tables compile (issue 19, section 3; part of the `print` test binary): `planfig figures` on a scene whose title
//! holds every LaTeX special writes tables/<scene>.tex and tables/summary.tex that pdflatex
//! sets, with the title's characters printed as typed; the same file with the title left
//! unescaped does not compile (the control). Skipped without pdflatex unless
//! `PLANFIG_REQUIRE_LATEX=1` (set by .ci/run).

use std::path::Path;
use std::process::Command;

use crate::common::{ok, planfig, s, tiny_scene};

const TITLE: &str = r"50% of A&B: $x_1$ #2 {set} ~tilde ^hat \back — café";

fn pdflatex(dir: &Path, doc: &str) -> std::process::Output {
    std::fs::write(dir.join("doc.tex"), doc).unwrap();
    Command::new("pdflatex")
        .args(["-interaction=nonstopmode", "-halt-on-error", "doc.tex"])
        .current_dir(dir)
        .output()
        .expect("pdflatex runs")
}

fn have_pdflatex() -> bool {
    let ok = Command::new("pdflatex")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        if std::env::var("PLANFIG_REQUIRE_LATEX").is_ok_and(|v| v == "1") {
            panic!("PLANFIG_REQUIRE_LATEX=1 but pdflatex is not installed");
        }
        println!("SKIP: pdflatex is not installed");
    }
    ok
}

const DOC: &str = "\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n\
                   \\input{tables/tiny.tex}\n\n\\input{tables/summary.tex}\n\\end{document}\n";

#[test]
fn tables_with_latex_specials_compile_and_unescaped_ones_do_not() {
    let dir = tempfile::tempdir().unwrap();
    let scene = tiny_scene(6).replace(
        "name = \"tiny\"",
        &format!("name = \"tiny\"\ntitle = '{TITLE}'"),
    );
    let path = dir.path().join("tiny.toml");
    std::fs::write(&path, scene).unwrap();
    let out = dir.path().join("out");
    ok(&planfig(&[
        "figures",
        s(&path),
        "--out",
        s(&out),
        "--renderer",
        "plotters",
    ]));
    let tex = std::fs::read_to_string(out.join("tables/tiny.tex")).unwrap();
    assert!(
        tex.contains("\\toprule") && tex.contains("\\bottomrule"),
        "{tex}"
    );
    assert!(
        tex.contains("50\\% of A\\&B: \\$x\\_1\\$ \\#2 \\{set\\}"),
        "{tex}"
    );
    let md = std::fs::read_to_string(out.join("tables/tiny.md")).unwrap();
    assert!(md.contains("\\$x\\_1\\$"), "{md}");
    // Only booktabs: no other package is needed.
    assert!(
        tex.lines()
            .all(|l| l.starts_with('%') || !l.contains("\\usepackage"))
    );
    if !have_pdflatex() {
        return;
    }
    let o = pdflatex(&out, DOC);
    assert!(
        o.status.success(),
        "pdflatex failed:\n{}",
        String::from_utf8_lossy(&o.stdout)
    );
    // The title reads as typed in the PDF.
    if let Ok(t) = Command::new("pdftotext")
        .arg(out.join("doc.pdf"))
        .arg("-")
        .output()
    {
        let text = String::from_utf8_lossy(&t.stdout);
        for piece in ["50%", "A&B:", "$x", "#2"] {
            assert!(text.contains(piece), "{piece} in {text}");
        }
    }
    // Control: the same table with the title as typed breaks LaTeX.
    let escaped = planfig::report::latex::escape(TITLE);
    assert!(tex.contains(&escaped));
    std::fs::write(out.join("tables/tiny.tex"), tex.replace(&escaped, TITLE)).unwrap();
    let o = pdflatex(&out, DOC);
    assert!(!o.status.success(), "an unescaped title compiled");
}
