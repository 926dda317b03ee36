//! The statistics against values computed by scipy and statsmodels
//! (`tests/fixtures/stats/make_fixtures.py`), to 1e-9 relative.

use serde_json::Value;

use super::*;

const TOLERANCE: f64 = 1e-9;

fn fixture(text: &str) -> Value {
    serde_json::from_str(text).expect("fixture is JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("fixture number")
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("fixture array")
        .iter()
        .map(num)
        .collect()
}

/// Whether `got` is within [`TOLERANCE`] of `want`, relative (exact for zeros).
fn close(got: f64, want: f64) -> bool {
    got == want || (got - want).abs() <= TOLERANCE * want.abs().max(got.abs())
}

#[test]
fn binomial_quantile_matches_scipy() {
    let f = fixture(include_str!("../../tests/fixtures/stats/binom_ppf.json"));
    let rows = f["rows"].as_array().unwrap();
    assert!(rows.len() > 2000);
    for row in rows {
        let (n, l) = (row[0].as_u64().unwrap(), row[1].as_u64().unwrap());
        assert_eq!(binomial_ppf(0.025, n, 0.5), l, "n = {n}");
        let ranks = median_ci_ranks(n as usize);
        assert_eq!(
            ranks,
            (l >= 1).then(|| (l as usize, n as usize + 1 - l as usize))
        );
    }
}

#[test]
fn incomplete_beta_matches_scipy() {
    let f = fixture(include_str!("../../tests/fixtures/stats/beta.json"));
    for row in f["inc"].as_array().unwrap() {
        let v = nums(row);
        let got = beta_inc(v[0], v[1], v[2]);
        assert!(
            close(got, v[3]),
            "I_{}({}, {}) = {got}, scipy {}",
            v[2],
            v[0],
            v[1],
            v[3]
        );
    }
    for row in f["inv"].as_array().unwrap() {
        let v = nums(row);
        let got = beta_inc_inv(v[0], v[1], v[2]);
        assert!(
            close(got, v[3]),
            "inv({}, {}, {}) = {got}, scipy {}",
            v[0],
            v[1],
            v[2],
            v[3]
        );
    }
}

#[test]
fn clopper_pearson_matches_scipy() {
    let f = fixture(include_str!(
        "../../tests/fixtures/stats/clopper_pearson.json"
    ));
    let rows = f["rows"].as_array().unwrap();
    // k = 0 and k = n for every n = 1..60.
    let edges = rows.iter().filter(|r| r[0] == 0 || r[0] == r[1]).count();
    assert!(edges >= 120);
    for row in rows {
        let (k, n) = (row[0].as_u64().unwrap(), row[1].as_u64().unwrap());
        let [lo, hi] = success_ci(k, n);
        assert!(
            close(lo, num(&row[2])),
            "{k}/{n}: low {lo}, scipy {}",
            row[2]
        );
        assert!(
            close(hi, num(&row[3])),
            "{k}/{n}: high {hi}, scipy {}",
            row[3]
        );
    }
}

#[test]
fn mann_whitney_matches_scipy() {
    let f = fixture(include_str!("../../tests/fixtures/stats/mannwhitney.json"));
    let cases = f["cases"].as_array().unwrap();
    assert!(cases.len() > 150);
    for c in cases {
        let (x, y) = (nums(&c["x"]), nums(&c["y"]));
        let r = mann_whitney(&x, &y).unwrap();
        let note = c["note"].as_str().unwrap();
        assert!(close(r.u, num(&c["u"])), "{note}: u {} vs {}", r.u, c["u"]);
        assert!(close(r.p, num(&c["p"])), "{note}: p {} vs {}", r.p, c["p"]);
    }
}

#[test]
fn holm_matches_statsmodels() {
    let f = fixture(include_str!("../../tests/fixtures/stats/holm.json"));
    for c in f["cases"].as_array().unwrap() {
        let p: Vec<Option<f64>> = nums(&c["p"]).into_iter().map(Some).collect();
        let want = nums(&c["holm"]);
        let got = holm(&p);
        for (g, w) in got.iter().zip(&want) {
            assert!(close(g.unwrap(), *w), "{p:?}: {got:?} vs {want:?}");
        }
    }
}

/// Negative controls: the comparisons above catch an off-by-one rank, a dropped
/// continuity or tie correction, and a Bonferroni in place of Holm.
#[test]
fn negative_controls_fail_the_fixtures() {
    let f = fixture(include_str!("../../tests/fixtures/stats/binom_ppf.json"));
    let off_by_one = f["rows"].as_array().unwrap().iter().any(|r| {
        let n = r[0].as_u64().unwrap();
        binomial_ppf(0.025, n, 0.5) + 1 != r[1].as_u64().unwrap()
    });
    assert!(off_by_one);
    let f = fixture(include_str!("../../tests/fixtures/stats/mannwhitney.json"));
    let mut without_continuity = 0;
    let mut without_ties = 0;
    for c in f["cases"].as_array().unwrap() {
        let (x, y) = (nums(&c["x"]), nums(&c["y"]));
        let (n1, n2) = (x.len() as f64, y.len() as f64);
        let r = mann_whitney(&x, &y).unwrap();
        let sigma = (n1 * n2 * (n1 + n2 + 1.0) / 12.0).sqrt();
        let dev = (r.u - n1 * n2 / 2.0).abs();
        let p_nc = libm::erfc(dev / sigma_ties(&x, &y) / std::f64::consts::SQRT_2).min(1.0);
        let p_nt = libm::erfc((dev - 0.5).max(0.0) / sigma / std::f64::consts::SQRT_2).min(1.0);
        without_continuity += usize::from(!close(p_nc, num(&c["p"])));
        without_ties += usize::from(!close(p_nt, num(&c["p"])));
    }
    assert!(without_continuity > 100, "{without_continuity}");
    assert!(without_ties >= 4, "{without_ties}");
    let f = fixture(include_str!("../../tests/fixtures/stats/holm.json"));
    let bonferroni_differs = f["cases"].as_array().unwrap().iter().any(|c| {
        let p = nums(&c["p"]);
        let m = p.len() as f64;
        p.iter()
            .zip(nums(&c["holm"]))
            .any(|(p, h)| !close((p * m).min(1.0), h))
    });
    assert!(bonferroni_differs);
}

/// σ of U with the tie correction, for the negative control.
fn sigma_ties(x: &[f64], y: &[f64]) -> f64 {
    let mut v: Vec<f64> = x.iter().chain(y).copied().collect();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    let mut tie = 0.0;
    let mut i = 0;
    while i < v.len() {
        let j = i + v[i..].iter().take_while(|w| **w == v[i]).count();
        let t = (j - i) as f64;
        tie += t * t * t - t;
        i = j;
    }
    let (n1, n2) = (x.len() as f64, y.len() as f64);
    (n1 * n2 / 12.0 * ((n + 1.0) - tie / (n * (n - 1.0)))).sqrt()
}
