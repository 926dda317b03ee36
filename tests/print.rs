//! Figures and charts for print (issue 19, section 2): vector PDF with embedded DejaVu
//! Sans as CID TrueType (never Type 3), exact page sizes (`pdfinfo`), PNGs of width × dpi
//! pixels, 8 pt text, `[figure] size` in a scene, and bad sizes refused before anything is
//! written. The PDF checks use poppler-utils and skip without it (see common::poppler).

mod common;
// The LaTeX tables (section 3) share this binary: CI's link time is tight.
#[path = "print/direct.rs"]
mod direct;
#[path = "print/latex.rs"]
mod latex;

use std::path::Path;

use common::poppler::{self, check_fonts, have};
use common::{ok, planfig, s, tiny_scene};

fn scene_file(dir: &Path, body: &str) -> std::path::PathBuf {
    let p = dir.join("tiny.toml");
    std::fs::write(&p, body).unwrap();
    p
}

fn files(dir: &Path, ext: &str) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

fn png_dims(p: &Path) -> (u32, u32) {
    let img = image::open(p).unwrap();
    (img.width(), img.height())
}

fn render(scene: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "render",
        s(scene),
        "--out",
        s(out),
        "--renderer",
        "plotters",
    ];
    args.extend_from_slice(extra);
    planfig(&args)
}

#[test]
fn column_pdfs_have_the_page_and_embedded_dejavu() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), &tiny_scene(1));
    let out = dir.path().join("out");
    ok(&render(
        &scene,
        &out,
        &["--format", "pdf", "--size", "ieee-column"],
    ));
    let pdfs = files(&out.join("figures"), "pdf");
    assert!(!pdfs.is_empty());
    // Same bytes on a second run.
    let again = dir.path().join("again");
    ok(&render(
        &scene,
        &again,
        &["--format", "pdf", "--size", "ieee-column"],
    ));
    for p in &pdfs {
        let q = again.join("figures").join(p.file_name().unwrap());
        assert_eq!(
            std::fs::read(p).unwrap(),
            std::fs::read(q).unwrap(),
            "{p:?}"
        );
    }
    if !(have("pdfinfo") && have("pdffonts")) {
        return;
    }
    for p in &pdfs {
        assert_eq!(poppler::page_size(p), (252.0, 189.0), "{p:?}");
        check_fonts(&poppler::fonts_table(p)).unwrap();
    }
}

#[test]
fn the_font_check_catches_type3_unembedded_and_other_fonts() {
    let good = "name                                 type              encoding         emb sub uni object ID
------------------------------------ ----------------- ---------------- --- --- --- ---------
ABCDEF+DejaVuSans                    CID TrueType      Identity-H       yes yes yes      4  0
";
    assert!(check_fonts(good).is_ok());
    let type3 = good.replace("CID TrueType     ", "Type 3           ");
    assert!(check_fonts(&type3).unwrap_err().contains("Type 3"));
    let unembedded = good.replace("yes yes yes", "no  yes yes");
    assert!(
        check_fonts(&unembedded)
            .unwrap_err()
            .contains("not embedded")
    );
    let other = good.replace("ABCDEF+DejaVuSans   ", "ABCDEF+LiberationSan");
    assert!(check_fonts(&other).unwrap_err().contains("DejaVu"));
    assert!(
        check_fonts(&good[..good.find('\n').unwrap()]).is_err(),
        "no fonts"
    );
}

#[test]
fn every_size_gives_its_page_and_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), &tiny_scene(1));
    type Case<'a> = (&'a [&'a str], (u32, u32), (f64, f64));
    let cases: [Case; 5] = [
        (&[], (1600, 1200), (1200.0, 900.0)),
        (
            &["--size", "ieee-column", "--dpi", "200"],
            (700, 525),
            (252.0, 189.0),
        ),
        (&["--size", "ieee-page"], (2148, 1074), (515.52, 257.76)),
        (&["--size", "90x60mm"], (1063, 709), (255.12, 170.08)),
        (
            &["--size", "800x600px", "--dpi", "72"],
            (800, 600),
            (800.0, 600.0),
        ),
    ];
    let poppler = have("pdfinfo");
    for (i, (args, px, page)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("png{i}"));
        let mut a = vec!["--format", "png"];
        a.extend_from_slice(args);
        ok(&render(&scene, &out, &a));
        for p in files(&out.join("figures"), "png") {
            assert_eq!(png_dims(&p), *px, "{args:?} {p:?}");
        }
        if !poppler {
            continue;
        }
        let out = dir.path().join(format!("pdf{i}"));
        let mut a = vec!["--format", "pdf"];
        a.extend_from_slice(args);
        ok(&render(&scene, &out, &a));
        for p in files(&out.join("figures"), "pdf") {
            let (w, h) = poppler::page_size(&p);
            assert!(
                (w - page.0).abs() < 0.006 && (h - page.1).abs() < 0.006,
                "{args:?} {p:?}: {w} x {h}"
            );
        }
    }
}

#[test]
fn print_text_is_8_pt() {
    if !have("pdftotext") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), &tiny_scene(1));
    // The same text height at both widths: the font does not follow the page.
    for size in ["ieee-column", "a4-half"] {
        let out = dir.path().join(size);
        ok(&render(&scene, &out, &["--format", "pdf", "--size", size]));
        let pdf = &files(&out.join("figures"), "pdf")[0];
        let words = poppler::word_heights(pdf);
        // Tick labels are numbers; pdftotext's box is one em high.
        let ticks: Vec<f64> = words
            .iter()
            .filter(|(w, _)| w.parse::<f64>().is_ok())
            .map(|(_, h)| *h)
            .collect();
        assert!(ticks.len() >= 6, "{size}: {words:?}");
        for h in &ticks {
            assert!((h - 8.0).abs() < 0.15, "{size}: tick label {h} pt high");
        }
    }
    // Control: the screen figure's text is not 8 pt.
    let out = dir.path().join("screen");
    ok(&render(&scene, &out, &["--format", "pdf"]));
    let pdf = &files(&out.join("figures"), "pdf")[0];
    let h = poppler::word_heights(pdf)
        .into_iter()
        .find(|(w, _)| w.parse::<f64>().is_ok())
        .unwrap()
        .1;
    assert!((h - 8.0).abs() > 1.0, "screen text is {h} pt high");
}

#[test]
fn a_3d_figure_is_vector() {
    if !(have("pdfimages") && have("pdfinfo")) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/shapes-3d.toml");
    let out = dir.path().join("out");
    ok(&render(
        &scene,
        &out,
        &["--format", "pdf", "--size", "ieee-page"],
    ));
    let pdfs = files(&out.join("figures"), "pdf");
    assert!(!pdfs.is_empty());
    for p in &pdfs {
        assert_eq!(poppler::image_count(p), 0, "{p:?} holds a raster image");
        // The depth-sorted solids are many filled paths: far more bytes than text alone.
        assert!(std::fs::metadata(p).unwrap().len() > 20_000, "{p:?}");
    }
    // Control: a PDF that does hold a raster image is seen by the same check.
    let png = planfig::render::encode_png(2, 2, &[255; 12]).unwrap();
    let b64 = base64::Engine::encode(&base64::engine::general_purpose::STANDARD, &png);
    let svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="20" height="20"><image width="20" height="20" xlink:href="data:image/png;base64,{b64}"/></svg>"#
    );
    let raster = planfig::render::pdf::svg_to_pdf(&svg, (20.0, 20.0)).unwrap();
    let rp = dir.path().join("raster.pdf");
    std::fs::write(&rp, raster).unwrap();
    assert_eq!(poppler::image_count(&rp), 1);
}

#[test]
fn a_scene_names_its_size_and_the_flag_overrides_it() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!("{}\n[figure]\nsize = \"ieee-column\"\n", tiny_scene(1));
    let scene = scene_file(dir.path(), &body);
    let out = dir.path().join("scene");
    ok(&render(&scene, &out, &["--format", "png"]));
    for p in files(&out.join("figures"), "png") {
        assert_eq!(png_dims(&p), (1050, 788));
    }
    let out = dir.path().join("flag");
    ok(&render(
        &scene,
        &out,
        &["--format", "png", "--size", "800x600px"],
    ));
    for p in files(&out.join("figures"), "png") {
        assert_eq!(png_dims(&p), (800, 600));
    }
}

#[test]
fn bad_sizes_exit_2_and_leave_the_folder() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), &tiny_scene(1));
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "before").unwrap();
    for (args, want) in [
        (vec!["--size", "3x2furlong"], "unknown unit"),
        (vec!["--size", "ieee"], "ieee-column"),
        (vec!["--size", "a4-half", "--dpi", "2400"], "megapixels"),
        (vec!["--dpi", "10"], "50..=2400"),
        (
            vec!["--size", "ieee-column", "--width", "800"],
            "cannot be used with",
        ),
    ] {
        let o = render(&scene, &out, &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 1, "{args:?}");
    }
    let bad = format!("{}\n[figure]\nsize = \"3.5x2.5ft\"\n", tiny_scene(1));
    let bad_scene = scene_file(dir.path(), &bad);
    let o = render(&bad_scene, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("figure.size") && err.contains("tiny.toml") && err.contains("unknown unit"),
        "{err}"
    );
    assert_eq!(std::fs::read(out.join("keep.txt")).unwrap(), b"before");
}

#[test]
fn figures_writes_every_format_of_figures_and_charts() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), &tiny_scene(3));
    let out = dir.path().join("out");
    ok(&planfig(&[
        "figures",
        s(&scene),
        "--out",
        s(&out),
        "--renderer",
        "plotters",
        "--formats",
        "png,svg,pdf",
        "--size",
        "ieee-column",
    ]));
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    let listed: Vec<String> = manifest["artifacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["path"].as_str().unwrap().to_string())
        .collect();
    for sub in ["figures", "charts"] {
        let pngs = files(&out.join(sub), "png");
        assert!(!pngs.is_empty(), "{sub}");
        for png in pngs {
            for ext in ["png", "svg", "pdf"] {
                let f = png.with_extension(ext);
                assert!(f.is_file(), "{f:?}");
                let rel = format!("{sub}/{}", f.file_name().unwrap().to_str().unwrap());
                assert!(listed.contains(&rel), "{rel} not in the manifest");
            }
            assert_eq!(png_dims(&png).0, 1050, "{png:?}");
            if have("pdfinfo") {
                let (w, h) = poppler::page_size(&png.with_extension("pdf"));
                assert_eq!(w, 252.0, "{png:?}");
                assert!(h >= 189.0, "{png:?}");
                check_fonts(&poppler::fonts_table(&png.with_extension("pdf"))).unwrap();
            }
        }
    }
}
