//! Comparisons with each scene's baseline planner: `comparisons.csv` and
//! `comparisons.json`, one row per scene × compared metric × planner other than the
//! baseline, with the Mann–Whitney U test, the Vargha–Delaney A₁₂ and Holm–Bonferroni over
//! every row of the file ([`crate::stats`]).

use serde::{Deserialize, Serialize};

use super::record::RunRecord;
use super::summary::{Metric, median_of_sorted};
use crate::planner::PlannerId;
use crate::scene::Scene;
use crate::stats::{holm, mann_whitney};

/// The metrics compared: time over all runs (as the summaries count it), smoothed length
/// over successful runs.
pub const COMPARED: [Metric; 2] = [Metric::TimeS, Metric::LengthSmoothed];

/// Fewest values on each side for a test; below, `p_value`, `p_holm` and `a12` are null.
pub const MIN_VALUES: usize = 5;

/// Significance level of `significant` (on `p_holm`).
pub const ALPHA: f64 = 0.05;

/// One planner against its scene's baseline on one metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComparisonRow {
    /// Scene name.
    pub scene: String,
    /// The metric (`time_s`, `length_smoothed`).
    pub metric: Metric,
    /// The planner compared.
    pub planner: PlannerId,
    /// The scene's baseline planner.
    pub baseline: PlannerId,
    /// The planner's values.
    pub n: usize,
    /// The baseline's values.
    pub n_baseline: usize,
    /// The planner's median (`null` without values).
    pub median: Option<f64>,
    /// The baseline's median.
    pub median_baseline: Option<f64>,
    /// The planner's Mann–Whitney U (`null` when a side has no values).
    pub u: Option<f64>,
    /// Two-sided p-value (`null` below [`MIN_VALUES`] on a side).
    pub p_value: Option<f64>,
    /// Holm–Bonferroni adjusted p-value over every row with a p-value.
    pub p_holm: Option<f64>,
    /// Vargha–Delaney A₁₂ of the planner over the baseline.
    pub a12: Option<f64>,
    /// `p_holm < 0.05`.
    pub significant: bool,
}

/// The values of the compared metrics of one scene × planner, in [`COMPARED`] order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Compared {
    /// Per metric of [`COMPARED`], its values (records without the metric are skipped).
    pub values: [Vec<f64>; 2],
}

impl Compared {
    /// Adds one record's values.
    pub fn add(&mut self, r: &RunRecord) {
        for (m, v) in COMPARED.iter().zip(self.values.iter_mut()) {
            v.extend(m.of(r));
        }
    }

    /// The values of these records.
    pub fn of<'a>(runs: impl IntoIterator<Item = &'a RunRecord>) -> Compared {
        let mut c = Compared::default();
        for r in runs {
            c.add(r);
        }
        c
    }
}

/// The baseline of a scene among the planners that ran on it (in registry order): its
/// `[experiment] baseline` when that ran, else the first that ran.
pub fn baseline_of(scene: &Scene, ran: &[PlannerId]) -> Option<PlannerId> {
    scene
        .experiment
        .baseline
        .filter(|b| ran.contains(b))
        .or_else(|| ran.first().copied())
}

fn median(v: &[f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    Some(median_of_sorted(&s))
}

/// Every comparison row of these scenes: `groups` holds each scene × planner that ran (in
/// registry order within a scene) with its values. Rows go scene by scene, then metric by
/// metric, then planner by planner; Holm's adjustment runs over all of them.
pub fn comparisons(
    scenes: &[Scene],
    groups: &[(String, PlannerId, Compared)],
) -> Vec<ComparisonRow> {
    let mut rows = Vec::new();
    for scene in scenes {
        let ran: Vec<&(String, PlannerId, Compared)> =
            groups.iter().filter(|g| g.0 == scene.name).collect();
        let kinds: Vec<PlannerId> = ran.iter().map(|g| g.1).collect();
        let Some(base) = baseline_of(scene, &kinds) else {
            continue;
        };
        let base_values = &ran.iter().find(|g| g.1 == base).expect("baseline ran").2;
        for (i, &metric) in COMPARED.iter().enumerate() {
            let y = &base_values.values[i];
            for (_, planner, c) in ran.iter().filter(|g| g.1 != base) {
                let x = &c.values[i];
                let test = mann_whitney(x, y);
                let enough = x.len() >= MIN_VALUES && y.len() >= MIN_VALUES;
                rows.push(ComparisonRow {
                    scene: scene.name.clone(),
                    metric,
                    planner: *planner,
                    baseline: base,
                    n: x.len(),
                    n_baseline: y.len(),
                    median: median(x),
                    median_baseline: median(y),
                    u: test.map(|t| t.u),
                    p_value: test.filter(|_| enough).map(|t| t.p),
                    p_holm: None,
                    a12: test.filter(|_| enough).map(|t| t.a12),
                    significant: false,
                });
            }
        }
    }
    let adjusted = holm(&rows.iter().map(|r| r.p_value).collect::<Vec<_>>());
    for (r, h) in rows.iter_mut().zip(adjusted) {
        r.p_holm = h;
        r.significant = h.is_some_and(|h| h < ALPHA);
    }
    rows
}

/// `comparisons.csv` contents: the columns of [`ComparisonRow`] in order, empty cells for
/// nulls.
pub fn comparisons_csv(rows: &[ComparisonRow]) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "scene",
        "metric",
        "planner",
        "baseline",
        "n",
        "n_baseline",
        "median",
        "median_baseline",
        "u",
        "p_value",
        "p_holm",
        "a12",
        "significant",
    ])?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for r in rows {
        w.write_record([
            r.scene.clone(),
            r.metric.name().to_string(),
            r.planner.name().to_string(),
            r.baseline.name().to_string(),
            r.n.to_string(),
            r.n_baseline.to_string(),
            opt(r.median),
            opt(r.median_baseline),
            opt(r.u),
            opt(r.p_value),
            opt(r.p_holm),
            opt(r.a12),
            r.significant.to_string(),
        ])?;
    }
    Ok(w.into_inner()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(name: &str, baseline: Option<PlannerId>) -> Scene {
        let text = "name = \"x\"\ndim = 2\nbounds = { min = [0.0, 0.0], max = [10.0, 10.0] }\n\
                    start = [1.0, 1.0]\ngoal = [9.0, 9.0]\n";
        let mut s = Scene::parse(text, std::path::Path::new("x.toml")).expect("scene");
        s.name = name.into();
        s.experiment.baseline = baseline;
        s
    }

    fn values(time: &[f64], length: &[f64]) -> Compared {
        Compared {
            values: [time.to_vec(), length.to_vec()],
        }
    }

    #[test]
    fn rows_tests_and_holm_over_the_file() {
        let a: Vec<f64> = (0..8).map(|i| 1.0 + f64::from(i)).collect();
        let b: Vec<f64> = (0..8).map(|i| 20.0 + f64::from(i)).collect();
        let groups = vec![
            ("s".to_string(), PlannerId::RRT, values(&a, &a)),
            ("s".to_string(), PlannerId::IMPROVED, values(&b, &a[..4])),
            ("t".to_string(), PlannerId::RRT, values(&b, &b)),
            ("t".to_string(), PlannerId::RRT_CONNECT, values(&a, &b)),
        ];
        let scenes = [scene("s", None), scene("t", Some(PlannerId::RRT_CONNECT))];
        let rows = comparisons(&scenes, &groups);
        assert_eq!(rows.len(), 4);
        // Scene s: rrt is the first that ran; scene t: its declared baseline.
        assert_eq!(
            (rows[0].planner, rows[0].baseline),
            (PlannerId::IMPROVED, PlannerId::RRT)
        );
        assert_eq!(rows[2].baseline, PlannerId::RRT_CONNECT);
        assert_eq!(rows[2].planner, PlannerId::RRT);
        // Time on s: 8 vs 8 disjoint values.
        let t = mann_whitney(&b, &a).unwrap();
        assert_eq!(
            (rows[0].u, rows[0].p_value, rows[0].a12),
            (Some(64.0), Some(t.p), Some(1.0))
        );
        // Length on s: 4 values against 8, no test, u kept.
        assert_eq!(rows[1].n, 4);
        assert_eq!(
            (rows[1].p_value, rows[1].p_holm, rows[1].a12),
            (None, None, None)
        );
        assert!(rows[1].u.is_some() && !rows[1].significant);
        // Holm over the three tested rows of the file: the two equal smallest p get 3 p,
        // the length on t (identical samples, p = 1) stays at 1.
        for r in [&rows[0], &rows[2]] {
            assert_eq!(r.p_holm, Some(3.0 * t.p));
            assert!(r.significant);
        }
        assert_eq!((rows[3].p_value, rows[3].p_holm), (Some(1.0), Some(1.0)));
        assert!(!rows[3].significant);
        assert!(rows[0].significant);
        // Negative control: with Bonferroni over one row the adjusted value would differ.
        assert_ne!(rows[0].p_holm, rows[0].p_value);
        let csv = String::from_utf8(comparisons_csv(&rows).unwrap()).unwrap();
        let mut lines = csv.lines();
        assert_eq!(
            lines.next().unwrap(),
            "scene,metric,planner,baseline,n,n_baseline,median,median_baseline,u,p_value,\
             p_holm,a12,significant"
        );
        assert!(
            lines
                .nth(1)
                .unwrap()
                .starts_with("s,length_smoothed,improved,rrt,4,8,")
        );
        assert!(csv.contains(",,,,false") || csv.contains(",,,false"));
    }

    #[test]
    fn a_scene_with_one_planner_has_no_rows() {
        let groups = vec![("s".to_string(), PlannerId::RRT, values(&[1.0], &[1.0]))];
        assert!(comparisons(&[scene("s", None)], &groups).is_empty());
    }
}
