//! `planfig diff`: exit codes, messages, difference images and folder mode.

use std::path::Path;
use std::process::{Command, Output};

use image::{Rgb, RgbImage};

fn planfig(args: &[&Path]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .arg("diff")
        .args(args)
        .output()
        .unwrap()
}

/// A figure-like test image: white, a grid, a few filled shapes and a diagonal line.
fn picture(w: u32, h: u32) -> RgbImage {
    RgbImage::from_fn(w, h, |x, y| {
        let (xf, yf) = (x as f64 / w as f64, y as f64 / h as f64);
        if (xf - 0.3).powi(2) + (yf - 0.4).powi(2) < 0.02 {
            Rgb([214, 39, 40])
        } else if (0.6..0.8).contains(&xf) && (0.2..0.7).contains(&yf) {
            Rgb([31, 119, 180])
        } else if ((xf - yf).abs()) < 0.01 {
            Rgb([40, 40, 40])
        } else if x % 40 == 0 || y % 40 == 0 {
            Rgb([220, 220, 220])
        } else {
            Rgb([255, 255, 255])
        }
    })
}

fn save(img: &RgbImage, path: &Path) {
    img.save(path).unwrap();
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn identical_images_exit_0() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a.png"), d.path().join("b.png"));
    save(&picture(400, 300), &a);
    save(&picture(400, 300), &b);
    let o = planfig(&[&a, &b]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("score 0.000000"), "{}", text(&o));
}

#[test]
fn visibly_altered_image_exits_1_and_writes_the_difference() {
    let d = tempfile::tempdir().unwrap();
    let (a, b, diff) = (
        d.path().join("a.png"),
        d.path().join("b.png"),
        d.path().join("out/diff.png"),
    );
    let base = picture(400, 300);
    let mut altered = base.clone();
    // Move the blue box: a change anyone would see.
    for y in 60..210 {
        for x in 240..320 {
            altered.put_pixel(x, y, Rgb([255, 255, 255]));
            altered.put_pixel(x - 200, y + 40, Rgb([31, 119, 180]));
        }
    }
    save(&base, &a);
    save(&altered, &b);
    let o = Command::new(env!("CARGO_BIN_EXE_planfig"))
        .arg("diff")
        .args([&a, &b])
        .arg("--diff-out")
        .arg(&diff)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("DIFFERENT"), "{}", text(&o));
    let img = image::open(&diff).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (400, 300));
    // The changed region is brighter in the difference image than an unchanged corner.
    let lum = |p: &Rgb<u8>| p.0.iter().map(|&c| u32::from(c)).sum::<u32>();
    assert!(lum(img.get_pixel(280, 130)) > lum(img.get_pixel(390, 290)) + 100);
    // A loose tolerance accepts the same pair.
    let o = Command::new(env!("CARGO_BIN_EXE_planfig"))
        .arg("diff")
        .args([&a, &b])
        .args(["--tolerance", "0.9"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

#[test]
fn small_change_is_within_default_tolerance() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a.png"), d.path().join("b.png"));
    let base = picture(400, 300);
    let mut nudged = base.clone();
    // Anti-aliasing-like noise: a few pixels off by a little.
    for i in 0..50 {
        let p = nudged.get_pixel_mut(i * 7 % 400, i * 13 % 300);
        p.0 = p.0.map(|c| c.saturating_sub(6));
    }
    save(&base, &a);
    save(&nudged, &b);
    let o = planfig(&[&a, &b]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

#[test]
fn size_mismatch_exits_2() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a.png"), d.path().join("b.png"));
    save(&picture(400, 300), &a);
    save(&picture(200, 150), &b);
    let o = planfig(&[&a, &b]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    // Both files are named, each with its size.
    let want = format!(
        "sizes differ: {} is 400x300 but {} is 200x150",
        a.display(),
        b.display()
    );
    assert!(text(&o).contains(&want), "{}", text(&o));
    // Folder mode names both files too.
    let (e, f) = (d.path().join("e"), d.path().join("f"));
    for (dir, w, h) in [(&e, 400, 300), (&f, 200, 150)] {
        std::fs::create_dir_all(dir).unwrap();
        save(&picture(w, h), &dir.join("one.png"));
    }
    let o = planfig(&[&e, &f]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let want = format!(
        "{} is 400x300 but {} is 200x150",
        e.join("one.png").display(),
        f.join("one.png").display()
    );
    assert!(text(&o).contains(&want), "{}", text(&o));
}

fn diff_out(args: &[&Path], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .arg("diff")
        .args(args)
        .arg("--diff-out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn diff_out_onto_an_input_file_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a.png"), d.path().join("b.png"));
    save(&picture(120, 90), &a);
    let mut changed = picture(120, 90);
    changed.put_pixel(5, 5, Rgb([0, 0, 0]));
    save(&changed, &b);
    let (before_a, before_b) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    // The same file by another spelling (`sub/../b.png`) and through a symbolic link.
    std::fs::create_dir(d.path().join("sub")).unwrap();
    let link = d.path().join("link.png");
    std::os::unix::fs::symlink(&a, &link).unwrap();
    for (out, role) in [
        (a.clone(), "expected"),
        (d.path().join("sub/../b.png"), "actual"),
        (link, "expected"),
    ] {
        let o = diff_out(&[&a, &b], &out);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(
            text(&o).contains("--diff-out") && text(&o).contains(&format!("is the {role} image")),
            "{}",
            text(&o)
        );
    }
    assert_eq!(
        std::fs::read(&a).unwrap(),
        before_a,
        "expected image changed"
    );
    assert_eq!(std::fs::read(&b).unwrap(), before_b, "actual image changed");
    // Negative control: a difference image elsewhere is written as before.
    let elsewhere = d.path().join("sub/difference.png");
    let o = diff_out(&[&a, &b], &elsewhere);
    assert_ne!(o.status.code(), Some(2), "{}", text(&o));
    assert!(elsewhere.is_file());
}

#[test]
fn diff_out_folder_equal_to_an_input_folder_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let (e, a) = (d.path().join("expected"), d.path().join("actual"));
    for dir in [&e, &a] {
        std::fs::create_dir_all(dir).unwrap();
        save(&picture(100, 80), &dir.join("one.png"));
    }
    for (out, role) in [
        (e.clone(), "expected"),
        (d.path().join("./actual"), "actual"),
    ] {
        let o = diff_out(&[&e, &a], &out);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(
            text(&o).contains(&format!("is the {role} folder")),
            "{}",
            text(&o)
        );
        assert!(
            !out.join("one-difference.png").exists(),
            "nothing may be written into an input folder"
        );
    }
    // Negative control: another folder receives the difference images.
    let diffs = d.path().join("diffs");
    let o = diff_out(&[&e, &a], &diffs);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(diffs.join("one-difference.png").is_file());
}

#[test]
fn unreadable_input_exits_2() {
    let d = tempfile::tempdir().unwrap();
    let (a, bad, none) = (
        d.path().join("a.png"),
        d.path().join("bad.png"),
        d.path().join("none.png"),
    );
    save(&picture(40, 30), &a);
    std::fs::write(&bad, b"this is not a PNG").unwrap();
    for other in [&bad, &none] {
        let o = planfig(&[&a, other]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains("cannot read"), "{}", text(&o));
        assert!(!text(&o).contains("panicked"), "{}", text(&o));
    }
}

#[test]
fn folder_mode_reports_missing_and_extra() {
    let d = tempfile::tempdir().unwrap();
    let (e, a) = (d.path().join("expected"), d.path().join("actual"));
    std::fs::create_dir_all(&e).unwrap();
    std::fs::create_dir_all(&a).unwrap();
    save(&picture(100, 80), &e.join("one.png"));
    save(&picture(100, 80), &a.join("one.png"));
    save(&picture(100, 80), &e.join("two.png"));
    save(&picture(100, 80), &a.join("three.png"));
    std::fs::write(a.join("notes.txt"), "ignored").unwrap();
    let o = planfig(&[&e, &a]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(
        out.lines()
            .any(|l| l.starts_with("two.png") && l.contains("missing")),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l.starts_with("three.png") && l.contains("extra")),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l.starts_with("one.png") && l.contains("identical")),
        "{out}"
    );
    assert!(!out.contains("notes.txt"), "{out}");
}

#[test]
fn folder_mode_identical_exits_0() {
    let d = tempfile::tempdir().unwrap();
    let (e, a) = (d.path().join("expected"), d.path().join("actual"));
    for dir in [&e, &a] {
        std::fs::create_dir_all(dir).unwrap();
        save(&picture(100, 80), &dir.join("one.png"));
        save(&picture(120, 90), &dir.join("two.png"));
    }
    let o = planfig(&[&e, &a]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

#[test]
fn folder_against_file_exits_2() {
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("a.png");
    save(&picture(40, 30), &f);
    let o = planfig(&[d.path(), &f]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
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
        std::fs::create_dir(d).unwrap();
    }
    save(&picture(80, 60), &e.join("x.png"));
    save(&picture(80, 60), &e.join("y.png"));
    let mut other = picture(80, 60);
    for p in other.pixels_mut() {
        p.0[0] = 255 - p.0[0];
    }
    save(&other, &a.join("x.png"));
    save(&other, &a.join("y.png"));
    // `x-difference.png` would be written first; `y-difference.png` is a FIFO.
    let fifo = diffs.join("y-difference.png");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let o = diff_out(&[&e, &a], &diffs);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("y-difference.png") && text(&o).contains("a FIFO"),
        "{}",
        text(&o)
    );
    assert!(
        !diffs.join("x-difference.png").exists(),
        "nothing is written"
    );
    // Control: without the FIFO both are written.
    std::fs::remove_file(&fifo).unwrap();
    let o = diff_out(&[&e, &a], &diffs);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(diffs.join("x-difference.png").is_file() && fifo.is_file());
}
