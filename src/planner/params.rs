//! `[planner]` parameters shared by every planner: step, goal tolerance, budgets, the
//! gravitational coefficient of eq. 3 and its schedule.

use serde::{Deserialize, Serialize};

use super::{Builtin, PlannerId};
use crate::path::{PostStage, default_post};

/// The default goal bias of `rrt-star` and `informed-rrt-star` (OMPL's RRT* default).
pub const GOAL_BIAS: f64 = 0.05;

/// The default `budget_iterations` of anytime planners.
pub const DEFAULT_BUDGET_ITERATIONS: u64 = 2000;

/// Where an anytime planner's budget (`budget_iterations`, `budget_time_s`) counts from
/// (`[planner] budget_from`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum BudgetFrom {
    /// `"start"`: from the start of the query (a run may end its budget without a solution).
    Start,
    /// `"first-solution"`: from the first solution; before it the planner runs on, bounded
    /// only by `max_iterations` and `max_time_s`, like a first-solution planner.
    FirstSolution,
}

/// `[planner]` parameters. Every field is optional in the file; defaults are documented here.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerParams {
    /// S, the extension step in scene units (paper: 20 mm in 2D), radians for an arm.
    /// Default 20; in an arm scene, 0.2 × the diagonal of the joint limits (OMPL's default
    /// range; `scene::robot::ARM_STEP_FRACTION`).
    pub step: f64,
    /// k, the gravitational coefficient of eq. 3 (paper: 1.5). Default 1.5.
    pub k: f64,
    /// Connect to the goal when a new node is within this distance and the segment is free.
    /// Default: equal to `step`.
    pub goal_tolerance: Option<f64>,
    /// Give up after this many iterations (samples). Default 100000.
    pub max_iterations: u64,
    /// Give up after this much wall-clock time, in seconds (a run that reaches it fails,
    /// like one that reaches `max_iterations`). Default: no time limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_time_s: Option<f64>,
    /// Iterations an anytime planner (`rrt-star`, `informed-rrt-star`) runs: deterministic.
    /// Default 2000.
    pub budget_iterations: u64,
    /// Wall-clock seconds an anytime planner runs at most (then not bit-reproducible).
    /// Default: none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub budget_time_s: Option<f64>,
    /// Where the anytime budget counts from ([`BudgetFrom`]). Default: `"first-solution"`
    /// in an arm scene (an anytime planner never ends its budget before it has a path at
    /// all), `"start"` elsewhere (the paper scenes' settings).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub budget_from: Option<BudgetFrom>,
    /// Probability of sampling the goal itself instead of a uniform sample. Default: in an
    /// arm scene [`GOAL_BIAS`] for every planner (OMPL's default, where the paper says
    /// nothing); elsewhere 0 for the paper's `rrt` and `improved` (the paper has none) and
    /// [`GOAL_BIAS`] for `rrt-star` and `informed-rrt-star` (before a solution; OMPL's
    /// default). `rrt-connect` grows a tree from the goal and ignores it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_bias: Option<f64>,
    /// Post-processing stages, in order (default `["prune", "bspline"]`, the paper's).
    pub post: Vec<PostStage>,
    /// Safety margin: obstacles are inflated by this for every collision test. Default 0.
    pub clearance: f64,
    /// How k is adjusted from the distance to the goal: `"linear"` (default) scales k by
    /// `min(1, ‖q_goal − q_near‖ / k_radius)`; `"constant"` keeps k fixed.
    pub k_schedule: KSchedule,
    /// Distance below which the linear schedule starts to reduce k. Default: `2 × step`.
    pub k_radius: Option<f64>,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            step: 20.0,
            k: 1.5,
            goal_tolerance: None,
            max_iterations: 100_000,
            max_time_s: None,
            budget_iterations: DEFAULT_BUDGET_ITERATIONS,
            budget_time_s: None,
            budget_from: None,
            goal_bias: None,
            post: default_post(),
            clearance: 0.0,
            k_schedule: KSchedule::Linear,
            k_radius: None,
        }
    }
}

impl PlannerParams {
    /// The goal tolerance in effect (defaults to the step).
    pub fn goal_tolerance(&self) -> f64 {
        self.goal_tolerance.unwrap_or(self.step)
    }

    /// The k-schedule radius in effect (defaults to twice the step).
    pub fn k_radius(&self) -> f64 {
        self.k_radius.unwrap_or(2.0 * self.step)
    }

    /// Where the anytime budget counts from (see [`PlannerParams::budget_from`]; `"start"`
    /// when unset).
    pub fn budget_from(&self) -> BudgetFrom {
        self.budget_from.unwrap_or(BudgetFrom::Start)
    }

    /// The goal bias in effect for `kind` (see [`PlannerParams::goal_bias`]).
    pub fn goal_bias_for(&self, kind: PlannerId) -> f64 {
        match kind.builtin() {
            Some(Builtin::Rrt | Builtin::Improved) | None => self.goal_bias.unwrap_or(0.0),
            Some(Builtin::RrtStar | Builtin::InformedRrtStar) => {
                self.goal_bias.unwrap_or(GOAL_BIAS)
            }
            Some(Builtin::RrtConnect) => 0.0,
        }
    }

    /// The gravitational coefficient used at distance `dist` from the goal.
    pub fn k_at(&self, dist: f64) -> f64 {
        match self.k_schedule {
            KSchedule::Constant => self.k,
            KSchedule::Linear => self.k * (dist / self.k_radius()).min(1.0),
        }
    }
}

/// Schedule of the gravitational coefficient (see [`PlannerParams::k_schedule`]).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum KSchedule {
    /// k scaled linearly down to 0 inside `k_radius` of the goal.
    Linear,
    /// k fixed everywhere.
    Constant,
}
