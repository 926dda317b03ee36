//! Numeric and textual limits of a scene, chosen so that the planner's and the figures'
//! arithmetic cannot overflow, underflow or lose the map, and so that output file names stay
//! within what file systems allow. Every message that rejects a value states its limit.

/// Largest magnitude of any coordinate, radius, clearance or paper value. Squared distances
/// stay below 1e25 (far from overflow, and exact enough), and every coordinate stays well
/// within the 32-bit floats the GPU renderer draws with.
pub const MAX_COORD: f64 = 1e12;

/// Largest magnitude of an obstacle's `rpy` angle, in radians: a little more than a full
/// turn (2π ≈ 6.283) either way, so that any orientation can be written (with a rounded 2π
/// too), while angles in degrees (such as 90) are refused.
pub const MAX_ANGLE: f64 = 7.0;

/// Smallest width of the bounds on any axis, in absolute terms: squared steps and distances of
/// a map this small are still normal floating-point numbers.
pub const MIN_WIDTH: f64 = 1e-9;

/// Smallest width of the bounds on an axis relative to the largest magnitude of its two
/// limits: the GPU renderer draws with 32-bit floats (about 7 significant digits), so a map
/// narrower than this would be drawn with visible rounding, and ticks would lose their
/// labels' digits.
pub const MIN_RELATIVE_WIDTH: f64 = 1e-3;

/// `planner.step` and `planner.goal_tolerance` must be at least this × the bounds' diagonal
/// (smaller steps never cross the map within any iteration budget) ...
pub const MIN_STEP_RATIO: f64 = 1e-9;

/// ... and at most this × the bounds' diagonal (larger ones only leave the map).
pub const MAX_STEP_RATIO: f64 = 1e3;

/// Largest gravitational coefficient `planner.k`: the improved planner's stride is up to
/// `(1 + k) × step`, and beyond this every pulled stride leaves the map.
pub const MAX_K: f64 = 1e3;

/// Largest `planner.max_iterations`: the tree is held in memory (and indexed with 32 bits).
pub const MAX_ITERATIONS: u64 = 100_000_000;

/// Largest `planner.max_time_s` in seconds (about 31 years): larger values cannot be held as
/// a time span.
pub const MAX_TIME_S: f64 = 1e9;

/// Most cell visits inflating a grid map by `planner.clearance` may take.
pub const MAX_INFLATION_WORK: f64 = 4e8;

/// `figure.distance` (× the bounds' diagonal) must be above this, so the camera is outside
/// the map ...
pub const MIN_FIGURE_DISTANCE: f64 = 1.0;

/// ... and at most this, so the map still covers the figure.
pub const MAX_FIGURE_DISTANCE: f64 = 100.0;

/// Longest `name`, in characters: it is part of every output file name
/// (`<name>-compare.png`, ...), and file systems allow 255 bytes per name.
pub const MAX_NAME_CHARS: usize = 200;

/// Longest `units`, in characters (it is shown in axis titles and tables).
pub const MAX_UNITS_CHARS: usize = 16;

/// Longest file name, in bytes, that file systems allow (`NAME_MAX`).
pub const MAX_FILE_NAME_BYTES: usize = 255;

/// The longest output file name derived from a scene's file stem, given the names of the
/// planners that may run on it: a 2-joint arm's configuration-space figure
/// `<stem>-<planner>-cspace.png` with the longest planner name, or the longest chart name
/// `<stem>-convergence.svg`, whichever is longer. The figure and report layers test that
/// none of their file names is longer.
pub fn longest_file_name<'a>(stem: &str, planners: impl IntoIterator<Item = &'a str>) -> String {
    let chart = format!("{stem}-convergence.svg");
    match planners.into_iter().max_by_key(|p| p.len()) {
        Some(p) if p.len() + 12 > "-convergence.svg".len() => format!("{stem}-{p}-cspace.png"),
        _ => chart,
    }
}
