//! The anytime charts of a scene: how the best path length falls with time (median and a
//! 95 % nonparametric confidence band from order statistics, unsolved runs counting as +∞)
//! and, for every scene, how the fraction of solved runs grows (with Clopper–Pearson
//! intervals). Planners that
//! stop at their first solution appear as one point at their median first-solution time.

use plotters::style::RGBColor;

use super::charts::{PlannerRuns, color, planner_runs};
use super::plot::{Axis, Curve, CurveSpec, PointMark, Quantity, RefLine};
use crate::experiment::{Results, RunRecord};
use crate::planner::Stopping;
use crate::scene::Scene;
use crate::stats::{clopper_pearson, median_ci_ranks};

/// Confidence level of the bands.
pub const LEVEL: f64 = 0.95;
/// Points of the time grid.
pub const GRID_POINTS: usize = 80;

const REFERENCE_COLOR: RGBColor = RGBColor(0x2c, 0xa0, 0x2c);

/// Whether the scene has an anytime planner (the charts of this module are drawn then).
pub fn has_anytime(results: &Results, scene: &str) -> bool {
    planner_runs(results, scene)
        .iter()
        .any(|g| g.planner.info().stopping == Stopping::Anytime)
}

/// The best length of a run at time `t` (`+∞` before its first solution).
pub fn best_at(r: &RunRecord, t: f64) -> f64 {
    r.cost_trace
        .iter()
        .take_while(|p| p.time_s() <= t)
        .filter_map(|p| p.best_length())
        .last()
        .unwrap_or(f64::INFINITY)
}

/// The median of sorted values (`+∞` values included).
pub fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// `(median, band)` of values, the band the 95 % interval of [`median_ci_ranks`] (as in
/// `summary.json`) where both ends are finite.
pub fn median_band(values: &mut [f64]) -> (Option<f64>, Option<(f64, f64)>) {
    values.sort_by(f64::total_cmp);
    let m = median(values);
    let band = median_ci_ranks(values.len())
        .map(|(l, u)| (values[l - 1], values[u - 1]))
        .filter(|(l, u)| l.is_finite() && u.is_finite());
    (m.is_finite().then_some(m), band)
}

/// A log-spaced time grid over every run's trace.
fn grid(groups: &[PlannerRuns]) -> Option<Vec<f64>> {
    let runs = groups.iter().flat_map(|g| g.runs.iter());
    let lo = runs
        .clone()
        .filter_map(|r| r.first_solution_time_s)
        .filter(|t| *t > 0.0)
        .fold(f64::INFINITY, f64::min);
    let hi = runs
        .flat_map(|r| r.cost_trace.last().map(|p| p.time_s()))
        .fold(0.0_f64, f64::max);
    grid_between(lo, hi)
}

/// A log-spaced time grid over every run's first-solution time and running time (the
/// solved chart: planners that stop at their first solution have no trace).
fn solved_grid(groups: &[PlannerRuns]) -> Option<Vec<f64>> {
    let times: Vec<f64> = groups
        .iter()
        .flat_map(|g| g.runs.iter())
        .flat_map(|r| [r.first_solution_time_s, Some(r.time_s)])
        .flatten()
        .filter(|t| *t > 0.0 && t.is_finite())
        .collect();
    let lo = times.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = times.iter().copied().fold(0.0_f64, f64::max);
    grid_between(lo, hi)
}

/// [`GRID_POINTS`] log-spaced times from just below `lo` to `hi`.
fn grid_between(lo: f64, hi: f64) -> Option<Vec<f64>> {
    if !lo.is_finite() || hi <= 0.0 {
        return None;
    }
    let (lo, hi) = (lo * 0.9, hi.max(lo * 1.1));
    let (a, b) = (lo.log10(), hi.log10());
    Some(
        (0..GRID_POINTS)
            .map(|i| 10f64.powf(a + (b - a) * i as f64 / (GRID_POINTS - 1) as f64))
            .collect(),
    )
}

fn time_axis(grid: &[f64]) -> Axis {
    Axis::fit("time", "", Quantity::Time, grid, true)
}

/// The convergence chart: median best length against time, one line per anytime planner.
pub fn convergence(results: &Results, scene: &Scene) -> Option<CurveSpec> {
    let groups = planner_runs(results, &scene.name);
    let grid = grid(&groups)?;
    let mut curves = Vec::new();
    let mut points = Vec::new();
    let mut ys: Vec<f64> = Vec::new();
    for PlannerRuns { planner: p, runs } in &groups {
        let n = runs.len();
        if p.info().stopping == Stopping::Anytime {
            let mut line = Vec::new();
            let mut band = Vec::new();
            for &t in &grid {
                let mut v: Vec<f64> = runs.iter().map(|r| best_at(r, t)).collect();
                let (m, b) = median_band(&mut v);
                ys.extend(m);
                if let Some((l, u)) = b {
                    ys.extend([l, u]);
                }
                line.push((t, m));
                band.push((t, b));
            }
            curves.push(Curve {
                label: format!(
                    "{} (median, {:.0} % band, {n} runs)",
                    p.label(),
                    LEVEL * 100.0
                ),
                color: color(*p),
                line,
                band,
            });
        } else {
            let mut times: Vec<f64> = runs
                .iter()
                .map(|r| r.first_solution_time_s.unwrap_or(f64::INFINITY))
                .collect();
            let (t, _) = median_band(&mut times);
            let mut lens: Vec<f64> = runs
                .iter()
                .filter_map(|r| r.first_solution_length)
                .collect();
            let (l, b) = median_band(&mut lens);
            if let (Some(t), Some(l)) = (t, l) {
                ys.push(l);
                if let Some((a, b)) = b {
                    ys.extend([a, b]);
                }
                points.push(PointMark {
                    label: format!("{} (first solution, {n} runs)", p.label()),
                    color: color(*p),
                    at: (t, l),
                    interval: b,
                });
            }
        }
    }
    let mut refs = Vec::new();
    if let Some(r) = results.reference_of(&scene.name) {
        ys.push(r.length);
        refs.push(RefLine {
            label: if r.exact {
                format!("optimum {:.2} {}", r.length, scene.path_units())
            } else {
                format!("best found {:.2} {}", r.length, scene.path_units())
            },
            color: REFERENCE_COLOR,
            value: r.length,
        });
    }
    Some(CurveSpec {
        caption: format!("{}: best path length against time", scene.name),
        x: time_axis(&grid),
        y: Axis::fit(
            "best path length",
            scene.path_units(),
            Quantity::Plain,
            &ys,
            false,
        ),
        curves,
        points,
        refs,
        notes: vec!["unsolved runs count as +∞".into()],
    })
}

/// The solved chart (`<scene>-solved`): for every planner, the fraction of runs solved by
/// each time (first solution at or before it), with its Clopper–Pearson 95 % band.
pub fn solved(results: &Results, scene: &Scene) -> Option<CurveSpec> {
    let groups = planner_runs(results, &scene.name);
    let grid = solved_grid(&groups)?;
    let curves = groups
        .iter()
        .map(|PlannerRuns { planner: p, runs }| {
            let n = runs.len() as u64;
            let mut line = Vec::new();
            let mut band = Vec::new();
            for &t in &grid {
                let k = runs
                    .iter()
                    .filter(|r| r.first_solution_time_s.is_some_and(|f| f <= t))
                    .count() as u64;
                line.push((t, Some(k as f64 / n as f64)));
                let [lo, hi] = clopper_pearson(k, n, LEVEL);
                band.push((t, Some((lo, hi))));
            }
            Curve {
                label: format!("{} ({n} runs)", p.label()),
                color: color(*p),
                line,
                band,
            }
        })
        .collect();
    Some(CurveSpec {
        caption: format!(
            "{}: fraction of runs solved by time t ({:.0} % Clopper–Pearson bands)",
            scene.name,
            LEVEL * 100.0
        ),
        x: time_axis(&grid),
        y: Axis::fit(
            "fraction of runs solved",
            "",
            Quantity::Plain,
            &[0.0, 1.0],
            false,
        ),
        curves,
        points: Vec::new(),
        refs: Vec::new(),
        notes: Vec::new(),
    })
}
