//! Exact summary statistics of one scene × planner from repeated passes over its records,
//! in memory that does not grow with the number of runs.
//!
//! Up to [`COLLECT_UP_TO`] records the values are collected and summarised by
//! [`Stats::of`]. Above it, each median and the two order statistics that bound its
//! confidence interval are found by radix selection over the values' order-preserving
//! 64-bit keys: four passes, each fixing 16 more bits of the key of each wanted rank with
//! one 65,536-bucket histogram per metric and rank. The interval is therefore as exact as
//! the median, whatever the number of runs. Means and sums run
//! in record order in both cases, so a streamed summary has the same bits as
//! [`super::super::summary::summarize`] over the same records in memory.

use std::collections::BTreeMap;

use anyhow::Result;

use super::super::record::RunRecord;
use super::super::reference::Reference;
use super::super::summary::{Metric, Stats, Summary};
use crate::planner::PlannerId;
use crate::total_order;

/// Groups of at most this many records are summarised from collected values (at most
/// 13 × 65,536 values, 6.8 MB); larger ones by radix selection.
pub const COLLECT_UP_TO: u64 = 1 << 16;

/// Bits fixed per radix pass.
const DIGIT: u32 = 16;
const BUCKETS: usize = 1 << DIGIT;
const LEVELS: u32 = 64 / DIGIT;

/// One visit of every record of the group, in record order; the argument is the pass
/// number (0, 1, ...).
pub type Reader<'a> = dyn FnMut(usize, &mut dyn FnMut(&RunRecord) -> Result<()>) -> Result<()> + 'a;

/// The counters of a summary that need one look at each record.
#[derive(Default)]
struct Counts {
    runs: usize,
    successes: usize,
    invalid_smoothed: usize,
    smoothing_fallbacks: usize,
    min_clearance: Option<f64>,
}

impl Counts {
    fn add(&mut self, r: &RunRecord) {
        self.runs += 1;
        if r.success {
            self.successes += 1;
        }
        if let Some(p) = &r.path {
            self.invalid_smoothed += usize::from(p.smoothed_collision_free == Some(false));
            self.smoothing_fallbacks += usize::from(p.smoothing_fallback == Some(true));
            if let Some(c) = p.min_clearance {
                self.min_clearance = Some(self.min_clearance.map_or(c, |m| m.min(c)));
            }
        }
    }
}

/// Per metric, while selecting: the running sums and extremes, then the selection state
/// of each middle rank.
struct Selection {
    n: usize,
    sum: f64,
    min: f64,
    max: f64,
    sq: f64,
    /// Per wanted rank (the middle one or two, then the two bounds of the median's
    /// interval if it has one): the key bits fixed so far, the rank left within them, a
    /// histogram.
    ranks: Vec<(u64, usize, Vec<u32>)>,
    /// How many of `ranks` are middle ranks.
    middle: usize,
}

/// Summarises one scene × planner whose `records` records `read` visits, exactly.
pub fn summarize_passes(
    scene: &str,
    planner: PlannerId,
    straight_line: f64,
    reference: Option<&Reference>,
    records: u64,
    collect_up_to: u64,
    read: &mut Reader<'_>,
) -> Result<Summary> {
    let mut counts = Counts::default();
    let metrics: BTreeMap<Metric, Option<Stats>> = if records <= collect_up_to {
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); Metric::ALL.len()];
        read(0, &mut |r| {
            counts.add(r);
            for (m, v) in Metric::ALL.iter().zip(values.iter_mut()) {
                v.extend(m.of(r));
            }
            Ok(())
        })?;
        Metric::ALL
            .iter()
            .zip(&values)
            .map(|(&m, v)| (m, Stats::of(v)))
            .collect()
    } else {
        select(&mut counts, read)?
    };
    Ok(Summary {
        scene: scene.to_string(),
        planner,
        runs: counts.runs,
        successes: counts.successes,
        success_rate: if counts.runs == 0 {
            0.0
        } else {
            counts.successes as f64 / counts.runs as f64
        },
        success_ci: crate::stats::success_ci(counts.successes as u64, counts.runs as u64),
        invalid_smoothed: counts.invalid_smoothed,
        smoothing_fallbacks: counts.smoothing_fallbacks,
        straight_line,
        reference_length: reference.map(|r| r.length),
        reference_exact: reference.map(|r| r.exact),
        metrics,
        min_clearance: counts.min_clearance,
    })
}

/// The radix-selection passes.
fn select(counts: &mut Counts, read: &mut Reader<'_>) -> Result<BTreeMap<Metric, Option<Stats>>> {
    let mut sel: Vec<Selection> = Metric::ALL
        .iter()
        .map(|_| Selection {
            n: 0,
            sum: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            sq: 0.0,
            ranks: Vec::new(),
            middle: 0,
        })
        .collect();
    // Pass 0: counts, sums, extremes and the histogram of the top digit (shared by both
    // middle ranks, which have no prefix yet).
    let mut top: Vec<Vec<u32>> = vec![vec![0; BUCKETS]; Metric::ALL.len()];
    read(0, &mut |r| {
        counts.add(r);
        for ((m, s), h) in Metric::ALL.iter().zip(sel.iter_mut()).zip(top.iter_mut()) {
            if let Some(x) = m.of(r) {
                s.n += 1;
                s.sum += x;
                if x.total_cmp(&s.min).is_lt() {
                    s.min = x;
                }
                if x.total_cmp(&s.max).is_gt() {
                    s.max = x;
                }
                h[(total_order::key(x) >> (64 - DIGIT)) as usize] += 1;
            }
        }
        Ok(())
    })?;
    for (s, h) in sel.iter_mut().zip(top) {
        let mut wanted: Vec<usize> = match s.n {
            0 => vec![],
            n if n % 2 == 1 => vec![n / 2],
            n => vec![n / 2 - 1, n / 2],
        };
        s.middle = wanted.len();
        if let Some((l, u)) = crate::stats::median_ci_ranks(s.n) {
            wanted.extend([l - 1, u - 1]);
        }
        s.ranks = wanted
            .iter()
            .map(|&rank| {
                let (digit, left) = locate(&h, rank);
                (digit, left, Vec::new())
            })
            .collect();
    }
    // Passes 1..LEVELS: the squared deviations (pass 1), and one more digit per pass.
    for level in 1..LEVELS {
        for s in &mut sel {
            for (_, _, h) in &mut s.ranks {
                h.clear();
                h.resize(BUCKETS, 0);
            }
        }
        let shift = 64 - DIGIT * (level + 1);
        let means: Vec<f64> = sel.iter().map(|s| s.sum / s.n.max(1) as f64).collect();
        read(level as usize, &mut |r| {
            for ((m, s), mean) in Metric::ALL.iter().zip(sel.iter_mut()).zip(&means) {
                let Some(x) = m.of(r) else { continue };
                if level == 1 {
                    s.sq += (x - mean) * (x - mean);
                }
                let k = total_order::key(x);
                for (prefix, _, h) in &mut s.ranks {
                    if k >> (shift + DIGIT) == *prefix {
                        h[((k >> shift) as usize) & (BUCKETS - 1)] += 1;
                    }
                }
            }
            Ok(())
        })?;
        for s in &mut sel {
            for (prefix, left, h) in &mut s.ranks {
                let (digit, rest) = locate(h, *left);
                *prefix = (*prefix << DIGIT) | digit;
                *left = rest;
            }
        }
    }
    Ok(Metric::ALL
        .iter()
        .zip(sel)
        .map(|(&m, s)| {
            let stats = (s.n > 0).then(|| {
                let picked: Vec<f64> = s.ranks.iter().map(|r| total_order::value(r.0)).collect();
                let (mid, ci) = picked.split_at(s.middle);
                let mean = s.sum / s.n as f64;
                let var = if s.n > 1 {
                    s.sq / (s.n - 1) as f64
                } else {
                    0.0
                };
                Stats {
                    n: s.n,
                    mean,
                    median: super::super::summary::median_of_sorted(mid),
                    median_ci: (ci.len() == 2).then(|| [ci[0], ci[1]]),
                    min: s.min,
                    max: s.max,
                    std: var.sqrt(),
                }
            });
            (m, stats)
        })
        .collect())
}

/// The bucket holding the value of 0-based `rank` and the rank left within it.
fn locate(hist: &[u32], rank: usize) -> (u64, usize) {
    let mut below = 0usize;
    for (b, &c) in hist.iter().enumerate() {
        let c = c as usize;
        if rank < below + c {
            return (b as u64, rank - below);
        }
        below += c;
    }
    unreachable!("rank {rank} is below the {below} values counted")
}

#[cfg(test)]
mod tests {
    use super::super::super::summary::summarize;
    use super::*;
    use crate::planner::PlanStatus;
    use proptest::prelude::*;

    /// A record whose metrics come from `v` (a failed run when `v` is negative).
    fn record(run: u32, v: f64) -> RunRecord {
        let success = v >= 0.0;
        RunRecord {
            scene: "s".into(),
            planner: PlannerId::RRT,
            run,
            seed: 1,
            success,
            status: if success {
                PlanStatus::Solved
            } else {
                PlanStatus::MaxIterations
            },
            iterations: Some((v.abs() * 7.0) as u64),
            tree_nodes: Some((v.abs() * 3.0) as usize),
            collision_checks: Some(0),
            plan_time_s: v.abs() * 1e-6,
            post_time_s: 0.0,
            time_s: v.abs() * 1e-6,
            first_solution_time_s: success.then_some(v * 1e-6),
            first_solution_length: success.then_some(v),
            cost_trace: Vec::new(),
            path: success.then(|| crate::experiment::PathMetrics {
                path_nodes_raw: Some(3),
                path_nodes_pruned: Some(2),
                length_raw: v + 1.0,
                length_pruned: Some(v + 0.5),
                length_shortcut: None,
                length_smoothed: v,
                smoothed_collision_free: Some(true),
                smoothing_repairs: Some(0),
                smoothing_fallback: Some(false),
                min_clearance: Some(v / 10.0),
                path_raw: Vec::new(),
                path_pruned: Vec::new(),
                path_smoothed: Vec::new(),
                ee_path_smoothed: None,
                ee_length_smoothed: None,
            }),
            status_reason: None,
            reported_plan_time_s: None,
            robot_dof: None,
            extra: Default::default(),
        }
    }

    fn streamed(records: &[RunRecord], collect_up_to: u64) -> Summary {
        let mut passes = 0;
        let mut read = |_pass: usize, visit: &mut dyn FnMut(&RunRecord) -> Result<()>| {
            passes += 1;
            records.iter().try_for_each(visit)
        };
        let s = summarize_passes(
            "s",
            PlannerId::RRT,
            1.0,
            None,
            records.len() as u64,
            collect_up_to,
            &mut read,
        )
        .unwrap();
        let radix = records.len() as u64 > collect_up_to;
        assert_eq!(passes, if radix { LEVELS as usize } else { 1 });
        s
    }

    proptest! {
        /// Radix selection (collect nothing) and collection both give, bit for bit, the
        /// summary of the records in memory: odd and even counts, repeats, failures.
        #[test]
        fn streamed_summaries_are_exact(
            vals in prop::collection::vec(
                prop_oneof![
                    (-50i32..200).prop_map(|x| f64::from(x) / 4.0),
                    -1e6f64..1e6,
                    Just(3.0),
                ],
                0..300,
            )
        ) {
            let records: Vec<RunRecord> =
                vals.iter().enumerate().map(|(i, &v)| record(i as u32, v)).collect();
            let refs: Vec<&RunRecord> = records.iter().collect();
            let memory = summarize("s", PlannerId::RRT, 1.0, None, &refs);
            prop_assert_eq!(&streamed(&records, 0), &memory);
            prop_assert_eq!(&streamed(&records, COLLECT_UP_TO), &memory);
        }
    }

    /// Negative control: the comparison above sees a one-ulp change of one middle value.
    #[test]
    fn a_changed_middle_value_changes_the_summary() {
        let records: Vec<RunRecord> = (0..101)
            .map(|i| record(i, f64::from(i * 37 % 101)))
            .collect();
        let mut nudged = records.clone();
        let mid = nudged
            .iter_mut()
            .find(|r| r.first_solution_length == Some(50.0))
            .unwrap();
        mid.first_solution_length = Some(50f64.next_up());
        assert_ne!(streamed(&records, 0), streamed(&nudged, 0));
        let median = |s: &Summary| s.stat(Metric::FirstSolutionLength).unwrap().median;
        assert_eq!(median(&streamed(&records, 0)), 50.0);
        assert_eq!(median(&streamed(&nudged, 0)), 50f64.next_up());
    }

    /// The interval's bounds come from radix selection too: values 0..=100 put them at
    /// `l − 1` and `101 − l`, and a one-ulp change of the lower one shows in the summary.
    #[test]
    fn streamed_median_interval_is_exact() {
        let records: Vec<RunRecord> = (0..101)
            .map(|i| record(i, f64::from(i * 37 % 101)))
            .collect();
        let (l, u) = crate::stats::median_ci_ranks(101).unwrap();
        let ci = |s: &Summary| s.stat(Metric::FirstSolutionLength).unwrap().median_ci;
        let low = (l - 1) as f64;
        assert_eq!(ci(&streamed(&records, 0)), Some([low, (u - 1) as f64]));
        let mut nudged = records.clone();
        let r = nudged
            .iter_mut()
            .find(|r| r.first_solution_length == Some(low))
            .unwrap();
        r.first_solution_length = Some(low.next_up());
        assert_eq!(ci(&streamed(&nudged, 0)).unwrap()[0], low.next_up());
        assert_eq!(
            streamed(&records, 0).success_ci,
            crate::stats::success_ci(101, 101)
        );
    }
}
