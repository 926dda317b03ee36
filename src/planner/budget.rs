//! When a planner stops: iteration limits, wall-clock deadlines (looked at every
//! [`CLOCK_EVERY`] iterations), and the record of the best solution over time.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::params::BudgetFrom;
use super::{FirstSolution, PlanStatus, PlannerParams, Stopping};

/// How many iterations pass between two looks at the clock under a time limit (a look
/// costs about as much as a short iteration).
pub const CLOCK_EVERY: u64 = 16;

/// The limits of one query.
#[derive(Debug, Clone, Copy)]
pub struct Budget {
    start: Instant,
    /// Iterations allowed.
    pub iterations: u64,
    deadline: Option<Instant>,
    /// An anytime budget that starts at the first solution: its iterations and seconds.
    pending: Option<(u64, Option<f64>)>,
}

fn deadline(start: Instant, seconds: Option<f64>) -> Option<Instant> {
    start.checked_add(Duration::try_from_secs_f64(seconds?).ok()?)
}

impl Budget {
    /// The limits for a planner that stops as `stopping` says, starting now.
    ///
    /// First-solution planners stop at `max_iterations` or `max_time_s`. Anytime planners
    /// run `budget_iterations` (capped by `max_iterations`) or until the earlier of
    /// `budget_time_s` and `max_time_s`, counted from the start of the query, or with
    /// `budget_from = "first-solution"` from their first solution
    /// ([`Budget::first_solution`]; before it only `max_iterations` and `max_time_s` bound
    /// them).
    pub fn start(params: &PlannerParams, stopping: Stopping) -> Budget {
        let start = Instant::now();
        let first_solution = Budget {
            start,
            iterations: params.max_iterations,
            deadline: deadline(start, params.max_time_s),
            pending: None,
        };
        match stopping {
            Stopping::FirstSolution => first_solution,
            Stopping::Anytime if params.budget_from() == BudgetFrom::FirstSolution => Budget {
                pending: Some((params.budget_iterations, params.budget_time_s)),
                ..first_solution
            },
            Stopping::Anytime => {
                let t = match (params.budget_time_s, params.max_time_s) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                };
                Budget {
                    start,
                    iterations: params.budget_iterations.min(params.max_iterations),
                    deadline: deadline(start, t),
                    pending: None,
                }
            }
        }
    }

    /// Tells the budget that the first solution was found at `iteration` (0: before the
    /// first). A budget counted from the first solution starts now: the query then ends at
    /// the earlier of `iteration + budget_iterations` and `max_iterations`, and of
    /// `budget_time_s` from now and `max_time_s` from the start. Otherwise nothing changes.
    pub fn first_solution(&mut self, iteration: u64) {
        if let Some((n, seconds)) = self.pending.take() {
            self.iterations = self.iterations.min(iteration.saturating_add(n));
            if let Some(d) = deadline(Instant::now(), seconds) {
                self.deadline = Some(self.deadline.map_or(d, |m| m.min(d)));
            }
        }
    }

    /// Seconds since the query started.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Whether the time limit has passed, looked at now (for loops inside an iteration,
    /// which call it every [`CLOCK_EVERY`]-th step).
    pub fn past_deadline(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether the time limit has passed, looked at on every [`CLOCK_EVERY`]-th iteration.
    pub fn out_of_time(&self, iteration: u64) -> bool {
        self.deadline
            .is_some_and(|d| iteration.is_multiple_of(CLOCK_EVERY) && Instant::now() >= d)
    }

    /// The status of a query that ended without a solution, or with one for anytime
    /// planners (`solved`).
    pub fn end_status(&self, solved: bool, out_of_time: bool) -> PlanStatus {
        match (solved, out_of_time) {
            (true, _) => PlanStatus::Solved,
            (false, true) => PlanStatus::MaxTime,
            (false, false) => PlanStatus::MaxIterations,
        }
    }
}

/// The best solution length at a moment of a query: `[time_s, iteration, best_length]` in
/// `results.json` (`best_length` is `null` before the first solution).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TracePoint(pub f64, pub u64, pub Option<f64>);

impl TracePoint {
    /// Seconds since the query started.
    pub fn time_s(&self) -> f64 {
        self.0
    }

    /// Iterations done.
    pub fn iteration(&self) -> u64 {
        self.1
    }

    /// The best solution length so far.
    pub fn best_length(&self) -> Option<f64> {
        self.2
    }
}

/// Records every improvement of the best solution, plus one final entry.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    points: Vec<TracePoint>,
    best: Option<f64>,
}

impl Trace {
    /// Records `length` found at `iteration` if it improves on the best so far.
    pub fn improve(&mut self, budget: &Budget, iteration: u64, length: f64) -> bool {
        if self.best.is_some_and(|b| length >= b) {
            return false;
        }
        self.best = Some(length);
        self.points
            .push(TracePoint(budget.elapsed(), iteration, Some(length)));
        true
    }

    /// The best length so far.
    pub fn best(&self) -> Option<f64> {
        self.best
    }

    /// The first solution recorded.
    pub fn first_solution(&self) -> Option<FirstSolution> {
        let t = self.points.first()?;
        Some(FirstSolution {
            time_s: t.time_s(),
            iteration: t.iteration(),
            length: t.best_length()?,
        })
    }

    /// The trace, closed with a final entry at `iteration`.
    pub fn finish(mut self, budget: &Budget, iteration: u64) -> Vec<TracePoint> {
        self.points
            .push(TracePoint(budget.elapsed(), iteration, self.best));
        self.points
    }
}
