//! poppler-utils (`pdfinfo`, `pdffonts`, `pdfimages`, `pdftotext`) for the PDF tests:
//! skipped when missing, unless `PLANFIG_REQUIRE_LATEX=1` (CI installs poppler-utils with
//! TeX Live), which makes a missing tool fail the test.

use std::path::Path;
use std::process::Command;

/// Whether `tool` runs; prints a skip line (or panics under `PLANFIG_REQUIRE_LATEX=1`)
/// when it does not.
pub fn have(tool: &str) -> bool {
    let ok = Command::new(tool)
        .arg("-v")
        .output()
        .is_ok_and(|o| o.status.success() || !o.stderr.is_empty());
    if !ok {
        if std::env::var("PLANFIG_REQUIRE_LATEX").is_ok_and(|v| v == "1") {
            panic!("PLANFIG_REQUIRE_LATEX=1 but {tool} (poppler-utils) is not installed");
        }
        println!("SKIP: {tool} (poppler-utils) is not installed");
    }
    ok
}

fn run(tool: &str, args: &[&str], pdf: &Path) -> String {
    // pdftotext writes beside the PDF unless told to use stdout.
    let tail: &[&str] = if tool == "pdftotext" { &["-"] } else { &[] };
    run_to(tool, args, pdf, tail)
}

/// `tool ARGS PDF TAIL`'s standard output; panics (with its standard error) when it fails.
fn run_to(tool: &str, args: &[&str], pdf: &Path, tail: &[&str]) -> String {
    let out = Command::new(tool)
        .args(args)
        .arg(pdf)
        .args(tail)
        .output()
        .unwrap_or_else(|e| panic!("{tool}: {e}"));
    assert!(
        out.status.success(),
        "{tool} {}: {}",
        pdf.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The page size `pdfinfo` reports, in points.
pub fn page_size(pdf: &Path) -> (f64, f64) {
    let info = run("pdfinfo", &[], pdf);
    let line = info
        .lines()
        .find(|l| l.starts_with("Page size:"))
        .unwrap_or_else(|| panic!("no page size in pdfinfo of {}:\n{info}", pdf.display()));
    let mut nums = line
        .split_whitespace()
        .filter_map(|w| w.parse::<f64>().ok());
    let (w, h) = (nums.next().unwrap(), nums.next().unwrap());
    assert!(line.contains("pts"), "{line}");
    (w, h)
}

/// `pdffonts` output.
pub fn fonts_table(pdf: &Path) -> String {
    run("pdffonts", &[], pdf)
}

/// One row of `pdffonts`.
#[derive(Debug, Clone, PartialEq)]
pub struct FontRow {
    /// The font's name (with its subset tag).
    pub name: String,
    /// Its type, e.g. `CID TrueType`, `Type 3`.
    pub kind: String,
    /// The `emb` column.
    pub embedded: bool,
}

/// Parses `pdffonts` output by the columns of its dashed rule.
pub fn parse_fonts(table: &str) -> Vec<FontRow> {
    let mut lines = table.lines();
    let _header = lines.next();
    let Some(rule) = lines.next() else {
        return Vec::new();
    };
    // Column spans from the rule: runs of '-' separated by single spaces.
    let mut cols = Vec::new();
    let mut start = None;
    for (i, c) in rule.char_indices().chain([(rule.len(), ' ')]) {
        match (c, start) {
            ('-', None) => start = Some(i),
            (' ', Some(s)) => {
                cols.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    let cell =
        |l: &str, (a, b): (usize, usize)| l.get(a..b.min(l.len())).unwrap_or("").trim().to_string();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| FontRow {
            name: cell(l, cols[0]),
            kind: cell(l, cols[1]),
            embedded: cell(l, cols[3]) == "yes",
        })
        .collect()
}

/// Every font is embedded, none is Type 3, and each is DejaVu Sans as a CID TrueType
/// font; at least one font is present.
pub fn check_fonts(table: &str) -> Result<(), String> {
    let rows = parse_fonts(table);
    if rows.is_empty() {
        return Err(format!("no fonts:\n{table}"));
    }
    for r in &rows {
        if !r.embedded {
            return Err(format!("{} is not embedded:\n{table}", r.name));
        }
        if r.kind.contains("Type 3") {
            return Err(format!("{} is a Type 3 font:\n{table}", r.name));
        }
        if r.kind != "CID TrueType" {
            return Err(format!(
                "{} is {}, not CID TrueType:\n{table}",
                r.name, r.kind
            ));
        }
        if !r.name.contains("DejaVuSans") {
            return Err(format!("{} is not DejaVu Sans:\n{table}", r.name));
        }
    }
    Ok(())
}

/// How many images `pdfimages -list` finds.
pub fn image_count(pdf: &Path) -> usize {
    run("pdfimages", &["-list"], pdf)
        .lines()
        .skip(2)
        .filter(|l| !l.trim().is_empty())
        .count()
}

/// Word heights in points from `pdftotext -bbox`, with the words.
pub fn word_heights(pdf: &Path) -> Vec<(String, f64)> {
    let html = run("pdftotext", &["-bbox"], pdf);
    let mut out = Vec::new();
    for line in html.lines().filter(|l| l.trim_start().starts_with("<word")) {
        let attr = |k: &str| -> f64 {
            let at = line.find(&format!("{k}=\"")).unwrap() + k.len() + 2;
            let end = line[at..].find('"').unwrap() + at;
            line[at..end].parse().unwrap()
        };
        let word = line
            .split_once('>')
            .and_then(|(_, r)| r.split_once("</word>"))
            .map(|(w, _)| w.to_string())
            .unwrap_or_default();
        out.push((word, attr("yMax") - attr("yMin")));
    }
    out
}

/// Page 1 of `pdf` rasterised by `pdftoppm` at `dpi`, written as `PREFIX.png` and read back.
pub fn rasterise(pdf: &Path, dpi: u32, prefix: &Path) -> image::RgbImage {
    let dpi = dpi.to_string();
    let prefix_arg = prefix.to_str().expect("a UTF-8 path");
    run_to(
        "pdftoppm",
        &["-r", &dpi, "-png", "-singlefile"],
        pdf,
        &[prefix_arg],
    );
    image::open(prefix.with_extension("png"))
        .unwrap_or_else(|e| panic!("{}: {e}", prefix.display()))
        .to_rgb8()
}
