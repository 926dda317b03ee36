//! The tables for a paper: `tables/<scene>.tex` and `tables/summary.tex` (booktabs
//! `tabular`s, nothing else needed) and the same tables as Markdown (`tables/*.md`).
//!
//! Each planner's row gives its runs, the median running time and the median smoothed
//! length each with its distribution-free 95 % interval, the success rate with its
//! Clopper–Pearson interval, and a `*` where `comparisons.json` finds the planner
//! significantly different from the scene's baseline (Holm-adjusted p < 0.05). A scene with
//! `[paper]` values gets the paper's time, length and nodes beside ours. All of it comes
//! from the summaries and comparisons; every string is escaped ([`super::latex`]).

use anyhow::{Result, bail};

use super::format::{TimeUnit, sig3};
use super::latex::{Align, Block, Grid, MARK};
use crate::experiment::comparison::{ComparisonRow, baseline_of};
use crate::experiment::{Metric, Results, Stats, Summary};
use crate::scene::Scene;

/// The folder of the tables.
pub const DIR: &str = "tables";
/// The file stem of the summary table (a scene may not take it).
pub const SUMMARY: &str = "summary";

/// A table file, not yet written: its path under the output folder, its scene (none for
/// the summary) and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct TableFile {
    /// `tables/<stem>.tex` or `.md`.
    pub rel_path: String,
    /// The scene, for a scene's table.
    pub scene: Option<String>,
    /// The contents.
    pub text: String,
}

/// Refuses a scene whose table would be the summary's file.
pub fn check_names<'a>(scenes: impl IntoIterator<Item = &'a Scene>) -> Result<()> {
    for s in scenes {
        if crate::scene::sweep::file_stem(&s.name) == SUMMARY {
            bail!(
                "scene {:?}: its table would overwrite {DIR}/{SUMMARY}.tex; rename the scene",
                s.name
            );
        }
    }
    Ok(())
}

/// Every table of `results`, LaTeX and Markdown.
pub fn table_files(
    results: &Results,
    summaries: &[Summary],
    comparisons: &[ComparisonRow],
) -> Result<Vec<TableFile>> {
    check_names(&results.scenes)?;
    let paper_any = results.scenes.iter().any(has_paper);
    let mut out = Vec::new();
    let mut blocks = Vec::new();
    for scene in &results.scenes {
        let rows: Vec<&Summary> = summaries.iter().filter(|s| s.scene == scene.name).collect();
        if rows.is_empty() {
            continue;
        }
        let unit = time_unit(&rows);
        let paper = has_paper(scene);
        let block = scene_block(scene, &rows, comparisons, unit, paper);
        let grid = Grid {
            columns: columns(scene.path_units(), unit, paper),
            blocks: vec![Block {
                heading: Some(heading(scene)),
                rows: block.clone(),
            }],
            notes: notes(paper),
        };
        let stem = crate::scene::sweep::file_stem(&scene.name);
        out.extend(both(&stem, Some(&scene.name), &grid));
        blocks.push((scene, block, unit));
    }
    // The summary: one unit for all times, so rows of different scenes compare.
    let all: Vec<&Summary> = summaries.iter().collect();
    let unit = time_unit(&all);
    let units: Vec<&str> = results.scenes.iter().map(|s| s.path_units()).collect();
    let shared = units.first().filter(|u| units.iter().all(|v| v == *u));
    let grid = Grid {
        columns: columns(shared.copied().unwrap_or(""), unit, paper_any),
        blocks: blocks
            .into_iter()
            .map(|(scene, _, _)| {
                let rows: Vec<&Summary> =
                    summaries.iter().filter(|s| s.scene == scene.name).collect();
                Block {
                    heading: Some(heading(scene)),
                    rows: scene_block(scene, &rows, comparisons, unit, paper_any),
                }
            })
            .collect(),
        notes: notes(paper_any),
    };
    out.extend(both(SUMMARY, None, &grid));
    Ok(out)
}

fn both(stem: &str, scene: Option<&str>, grid: &Grid) -> [TableFile; 2] {
    let head = "% Written by planfig (make figures); needs \\usepackage{booktabs}.\n";
    [
        TableFile {
            rel_path: format!("{DIR}/{stem}.tex"),
            scene: scene.map(str::to_string),
            text: format!("{head}{}", grid.to_latex()),
        },
        TableFile {
            rel_path: format!("{DIR}/{stem}.md"),
            scene: scene.map(str::to_string),
            text: grid.to_markdown(),
        },
    ]
}

fn heading(scene: &Scene) -> String {
    if scene.title.is_empty() || scene.title == scene.name {
        scene.name.clone()
    } else {
        format!("{} ({})", scene.title, scene.name)
    }
}

/// The time unit in which the smallest median reads as 1 or more.
fn time_unit(rows: &[&Summary]) -> TimeUnit {
    let least = rows
        .iter()
        .filter_map(|s| s.stat(Metric::TimeS).map(|st| st.median))
        .filter(|m| *m > 0.0)
        .fold(f64::INFINITY, f64::min);
    TimeUnit::for_seconds(if least.is_finite() { least } else { 1.0 })
}

fn columns(units: &str, unit: TimeUnit, paper: bool) -> Vec<(String, Align)> {
    let len = if units.is_empty() {
        "Length".to_string()
    } else {
        format!("Length ({units})")
    };
    let mut c = vec![
        ("Planner".to_string(), Align::Left),
        ("Runs".to_string(), Align::Right),
        (
            format!("Time ({}) median [95 % CI]", unit.symbol()),
            Align::Right,
        ),
        (format!("{len} median [95 % CI]"), Align::Right),
        ("Success [95 % CI]".to_string(), Align::Right),
    ];
    if paper {
        c.push(("Paper time (s)".into(), Align::Right));
        c.push(("Paper length".into(), Align::Right));
        c.push(("Paper nodes".into(), Align::Right));
    }
    c
}

fn notes(paper: bool) -> Vec<String> {
    let mut n = vec![
        "Medians with distribution-free 95 % intervals from order statistics (none below 6 \
         values); success with Clopper–Pearson 95 % intervals."
            .to_string(),
        "* differs from the scene's baseline: two-sided Mann–Whitney U, Holm-adjusted p < 0.05 \
         (comparisons.json)."
            .to_string(),
    ];
    if paper {
        n.push("Paper: the values the paper reports (means; MATLAB times).".into());
    }
    n
}

/// The rows of one scene.
fn scene_block(
    scene: &Scene,
    rows: &[&Summary],
    comparisons: &[ComparisonRow],
    unit: TimeUnit,
    paper: bool,
) -> Vec<Vec<String>> {
    let ran: Vec<_> = rows.iter().map(|s| s.planner).collect();
    let base = baseline_of(scene, &ran);
    rows.iter()
        .map(|s| {
            let significant = |m: Metric| {
                comparisons.iter().any(|c| {
                    c.scene == s.scene && c.planner == s.planner && c.metric == m && c.significant
                })
            };
            let mark = |cell: String, m: Metric| {
                if significant(m) {
                    format!("{cell}{MARK}")
                } else {
                    cell
                }
            };
            let label = if Some(s.planner) == base {
                format!("{} (baseline)", s.planner.label())
            } else {
                s.planner.label().to_string()
            };
            let k = unit.per_second();
            let mut row = vec![
                label,
                s.runs.to_string(),
                mark(median_cell(s.stat(Metric::TimeS), k), Metric::TimeS),
                mark(
                    median_cell(s.stat(Metric::LengthSmoothed), 1.0),
                    Metric::LengthSmoothed,
                ),
                success_cell(s),
            ];
            if paper {
                let v = scene.paper_value(s.planner);
                let num = |x: Option<f64>| x.map(sig3).unwrap_or_else(|| "–".into());
                row.push(num(v.and_then(|v| v.time_s)));
                row.push(num(v.and_then(|v| v.length)));
                row.push(num(v.and_then(|v| v.nodes)));
            }
            row
        })
        .collect()
}

/// `median [low, high]` scaled by `k`; `–` without values, no interval below 6.
fn median_cell(st: Option<Stats>, k: f64) -> String {
    match st {
        None => "–".into(),
        Some(st) => match st.median_ci {
            Some([lo, hi]) => format!(
                "{} [{}, {}]",
                sig3(st.median * k),
                sig3(lo * k),
                sig3(hi * k)
            ),
            None => sig3(st.median * k),
        },
    }
}

/// `k/n` as a percentage with its interval, e.g. `98 % [93.0, 99.8]`.
fn success_cell(s: &Summary) -> String {
    let pct = |p: f64| {
        let v = p * 100.0;
        if (v - v.round()).abs() < 1e-9 {
            format!("{v:.0}")
        } else {
            format!("{v:.1}")
        }
    };
    format!(
        "{} % [{}, {}]",
        pct(s.success_rate),
        pct(s.success_ci[0]),
        pct(s.success_ci[1])
    )
}

fn has_paper(scene: &Scene) -> bool {
    scene.paper.as_ref().is_some_and(|p| !p.is_empty())
}
