//! Opens a generated report in headless Chromium: every image must decode (natural size
//! above zero), the page must fetch nothing and must not overflow a phone-sized viewport,
//! and a screenshot is taken (kept under `target/browser-shots/` for a human to look at).
//!
//! A second test drives Chromium over DevTools (`browser/cdp.rs`) to screenshot the report's
//! animation at two real times and see it change.
//!
//! Skipped (with a message) when Chromium is not on PATH, unless `PLANFIG_REQUIRE_BROWSER=1`.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "browser/cdp.rs"]
mod cdp;

/// Appended to a test-only copy of the report (the report itself has no JavaScript):
/// after load, writes every image's natural size, every fetched non-data resource, and the
/// page's scroll width against the viewport width into the DOM.
const PROBE: &str = r#"<script>
window.addEventListener('load', function () {
  var sizes = [];
  for (var i = 0; i < document.images.length; i++) {
    var im = document.images[i];
    sizes.push(im.naturalWidth + 'x' + im.naturalHeight);
  }
  var fetched = performance.getEntriesByType('resource')
    .map(function (e) { return e.name; })
    .filter(function (n) { return n.indexOf('data:') !== 0; });
  var p = document.createElement('pre');
  p.textContent = 'PROBE-IMAGES ' + sizes.join(',') + ' PROBE-FETCHED ' + fetched.length + ' ' +
    fetched.join(',') + ' PROBE-WIDTH ' + document.documentElement.scrollWidth + ' ' +
    window.innerWidth + ' PROBE-END';
  document.body.appendChild(p);
});
</script>"#;

fn find_chromium() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

fn planfig(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(args)
        .output()
        .expect("planfig runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs Chromium headless with the isolation flags, killing it after 90 s.
fn chromium(bin: &Path, profile: &Path, extra: &[String], url: &str) -> String {
    let mut child = Command::new(bin)
        .args(cdp::ISOLATED)
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts");
    // Drain stdout concurrently: a DOM dump is far larger than a pipe buffer.
    let mut stdout = child.stdout.take().expect("piped stdout");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).map(|_| s)
    });
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait on chromium").is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(90) {
            child.kill().ok();
            panic!("chromium did not finish within 90 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    reader
        .join()
        .expect("reader thread")
        .expect("chromium stdout is UTF-8")
}

struct Probe {
    sizes: Vec<(u32, u32)>,
    fetched: usize,
    scroll_width: u32,
    viewport_width: u32,
}

fn probe(bin: &Path, tmp: &Path, html: &str, name: &str, window: &str) -> Probe {
    let page = tmp.join(format!("{name}.html"));
    std::fs::write(&page, html.replace("</body>", &format!("{PROBE}</body>"))).unwrap();
    let dom = chromium(
        bin,
        &tmp.join(format!("profile-{name}")),
        &[
            "--dump-dom".into(),
            "--virtual-time-budget=10000".into(),
            format!("--window-size={window}"),
        ],
        &format!("file://{}", page.display()),
    );
    let start = dom
        .rfind("PROBE-IMAGES ")
        .expect("probe output in the DOM dump");
    let rest = &dom[start
        ..dom[start..]
            .find(" PROBE-END")
            .map(|e| start + e)
            .expect("probe end")];
    let field = |tag: &str| -> &str {
        let a = rest.find(tag).unwrap() + tag.len();
        let b = rest[a..].find(" PROBE-").map_or(rest.len(), |b| a + b);
        &rest[a..b]
    };
    let sizes = field("PROBE-IMAGES ")
        .split(',')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let (w, h) = s.split_once('x').unwrap();
            (w.parse().unwrap(), h.parse().unwrap())
        })
        .collect();
    let fetched = field("PROBE-FETCHED ")
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let mut width = field("PROBE-WIDTH ")
        .split(' ')
        .map(|s| s.parse::<u32>().unwrap());
    Probe {
        sizes,
        fetched,
        scroll_width: width.next().unwrap(),
        viewport_width: width.next().unwrap(),
    }
}

#[test]
fn report_renders_in_chromium() {
    let Some(bin) = find_chromium() else {
        if std::env::var("PLANFIG_REQUIRE_BROWSER").as_deref() == Ok("1") {
            panic!("chromium not found and PLANFIG_REQUIRE_BROWSER=1");
        }
        println!("SKIP browser test: chromium not found");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    // The paper's scenes (links to them; the arm scenes have their own tests).
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/paper-scenes");
    planfig(&[
        "run",
        scenes.to_str().unwrap(),
        "--runs",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    // `report` redraws every figure from the recorded figure runs and embeds it.
    planfig(&[
        "report",
        "--results",
        dir.join("results.json").to_str().unwrap(),
        "--renderer",
        "plotters",
    ]);
    let report = dir.join("report.html");
    let html = std::fs::read_to_string(&report).unwrap();
    let img_tags = html.matches("<img ").count();
    // Four scenes × (five planners' trees + one comparison) figures, and five charts each.
    let trees = html.matches(": tree and path\"").count();
    let compares = html.matches("every planner&#39;s smoothed path\"").count();
    let animations = html.matches(": animation\"").count();
    assert_eq!(
        (trees, compares, animations),
        (4 * 5, 4, 4 * 5),
        "figures embedded"
    );
    assert_eq!(
        img_tags,
        4 * 6 + 4 * 5 + 4 * 5,
        "24 figures, 20 charts, 20 animations"
    );

    // Every image decodes and nothing is fetched, at desktop width.
    let desk = probe(&bin, tmp.path(), &html, "desktop", "1280,2000");
    assert_eq!(desk.sizes.len(), img_tags);
    assert!(
        desk.sizes.iter().all(|&(w, h)| w > 0 && h > 0),
        "{:?}",
        desk.sizes
    );
    assert_eq!(
        desk.sizes.iter().filter(|&&s| s == (1600, 1200)).count(),
        4 * 6,
        "every figure decodes at its size: {:?}",
        desk.sizes
    );
    assert_eq!(
        desk.sizes.iter().filter(|&&s| s == (400, 300)).count(),
        4 * 5,
        "every animation decodes at its size: {:?}",
        desk.sizes
    );
    assert_eq!(desk.fetched, 0, "the report fetched a resource");

    // On a phone the page must not scroll sideways (wide tables scroll inside their box).
    let phone = probe(&bin, tmp.path(), &html, "phone", "390,844");
    assert!(
        phone.scroll_width <= phone.viewport_width,
        "page is {} px wide in a {} px viewport",
        phone.scroll_width,
        phone.viewport_width
    );

    // Control: the probe does catch an external fetch and a broken image.
    let bad = html.replacen(
        "<main>",
        "<main><img src=\"http://planfig-test.invalid/x.png\" alt=\"x\">",
        1,
    );
    let control = probe(&bin, tmp.path(), &bad, "control", "1280,2000");
    assert!(control.fetched >= 1, "probe misses external fetches");
    assert!(
        control.sizes.contains(&(0, 0)),
        "probe misses broken images"
    );

    // Screenshot of the report itself (no probe), kept for inspection.
    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/browser-shots");
    std::fs::create_dir_all(&shots).unwrap();
    let shot = shots.join("report-1280.png");
    let _ = std::fs::remove_file(&shot);
    chromium(
        &bin,
        &tmp.path().join("profile-shot"),
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1280,2000".into(),
        ],
        &format!("file://{}", report.display()),
    );
    let img = image::open(&shot).expect("screenshot decodes").to_rgb8();
    assert_eq!(img.dimensions(), (1280, 2000));
    let mut colours: Vec<[u8; 3]> = img.pixels().step_by(97).map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 20,
        "screenshot looks blank ({} colours)",
        colours.len()
    );
}

/// The animation's rectangle on the page (document coordinates), scrolled into view.
const ANIMATION_RECT: &str = "(function () {
  var im = [].slice.call(document.images).filter(function (i) { return /: animation$/.test(i.alt); })[0];
  im.scrollIntoView();
  var r = im.getBoundingClientRect();
  return [r.left + scrollX, r.top + scrollY, r.width, r.height];
})()";

/// Opens `url` in a fresh Chromium and screenshots its animation's rectangle every 200 ms
/// of real time, for `window` or until a screenshot differs from the first in more than
/// `enough` pixels. Returns the most pixels any screenshot differed from the first in and
/// the real time between the first screenshot and that one.
fn watch(
    bin: &Path,
    profile: &Path,
    url: &str,
    window: Duration,
    enough: usize,
) -> (usize, Duration) {
    let mut browser = cdp::Browser::start(bin, profile, "1280,1100");
    browser.open(url);
    let rect: Vec<f64> = serde_json::from_value(browser.eval(ANIMATION_RECT)).unwrap();
    let rect: [f64; 4] = rect.try_into().unwrap();
    assert!(rect[2] > 100.0 && rect[3] > 75.0, "animation box {rect:?}");
    let first = browser.screenshot(rect);
    let start = Instant::now();
    let mut most = (0, Duration::ZERO);
    while start.elapsed() < window && most.0 <= enough {
        std::thread::sleep(Duration::from_millis(200));
        let shot = browser.screenshot(rect);
        let at = start.elapsed();
        assert_eq!(shot.dimensions(), first.dimensions());
        let changed = first
            .pixels()
            .zip(shot.pixels())
            .filter(|(a, b)| a != b)
            .count();
        if changed > most.0 {
            most = (changed, at);
        }
    }
    most
}

/// The report's animations play: screenshots of the animation's box, taken over DevTools
/// at different real times, differ in a large part of it. Control: the same report with
/// the animation replaced by a still PNG of its own first frame never changes.
#[test]
fn report_animations_play_in_chromium() {
    let Some(bin) = find_chromium() else {
        if std::env::var("PLANFIG_REQUIRE_BROWSER").as_deref() == Ok("1") {
            panic!("chromium not found and PLANFIG_REQUIRE_BROWSER=1");
        }
        println!("SKIP browser test: chromium not found");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/paper-scenes/paper-2d.toml");
    planfig(&[
        "figures",
        scene.to_str().unwrap(),
        "--runs",
        "1",
        "--planners",
        "improved",
        "--renderer",
        "plotters",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let report = dir.join("report.html");
    let html = std::fs::read_to_string(&report).unwrap();
    assert_eq!(html.matches(": animation\"").count(), 1);

    // The box is drawn at about 350 × 260 px; between its first frame and the final figure
    // about 2,000 pixels differ (the tree, raw path and B-spline are thin lines), so
    // wherever in the loop the first screenshot falls, some later one differs from it in at
    // least about 1,000 (triangle inequality); 500 leaves a margin.
    let enough = 500;
    let url = format!("file://{}", report.display());
    let (changed, after) = watch(
        &bin,
        &tmp.path().join("profile-play"),
        &url,
        Duration::from_secs(30),
        enough,
    );
    println!("animation: {changed} pixels changed after {after:?}");
    assert!(
        changed > enough,
        "the animation did not change within 30 s ({changed} pixels differ)"
    );
    assert!(after > Duration::ZERO);

    // Control: the animation's bytes replaced by a still PNG of its first frame.
    let anim = std::fs::read(dir.join("animations/paper-2d-improved.png")).unwrap();
    let decoder = image::codecs::png::PngDecoder::new(std::io::Cursor::new(&anim)).unwrap();
    let frames = image::AnimationDecoder::into_frames(decoder.apng().unwrap());
    let first = frames.take(1).next().unwrap().unwrap().into_buffer();
    let mut png = Vec::new();
    first
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    use base64::Engine;
    let b64 = |b: &[u8]| base64::engine::general_purpose::STANDARD.encode(b);
    let anim_b64 = format!("data:image/png;base64,{}\"", b64(&anim));
    assert_eq!(
        html.matches(&anim_b64).count(),
        1,
        "the report embeds the file"
    );
    let frozen = html.replace(&anim_b64, &format!("data:image/png;base64,{}\"", b64(&png)));
    let page = tmp.path().join("frozen.html");
    std::fs::write(&page, frozen).unwrap();
    let window = (after + Duration::from_secs(1)).max(Duration::from_secs(4));
    let (still, _) = watch(
        &bin,
        &tmp.path().join("profile-still"),
        &format!("file://{}", page.display()),
        window,
        0,
    );
    assert_eq!(
        still, 0,
        "control: a still image changed between screenshots"
    );
}
