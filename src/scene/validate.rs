//! Validation of a parsed scene, item by item: every error names the file, the item and the
//! problem, and states the limit it broke (see [`super::limits`]).

use std::fmt;
use std::path::Path;

use super::limits::*;
use super::names::{check_file_names, validate_name};
use super::shapes::{check_endpoints, validate_obstacle};
use super::{RawScene, Scene, SceneError, default_units};
use crate::number::shortest;
use crate::planner::PlannerId;

/// `v` in scientific notation with at most six significant digits, for messages.
fn sci(v: f64) -> String {
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    format!("{rounded:e}")
}

/// Where errors are reported: the scene file.
pub(super) struct Ctx<'a> {
    path: &'a Path,
}

impl Ctx<'_> {
    pub(super) fn err(&self, item: impl fmt::Display, problem: impl fmt::Display) -> SceneError {
        SceneError::Invalid {
            path: self.path.to_path_buf(),
            item: item.to_string(),
            problem: problem.to_string(),
        }
    }

    pub(super) fn finite(&self, item: &str, v: f64) -> Result<(), SceneError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                item,
                format!("must be a finite number, got {}", shortest(v)),
            ))
        }
    }

    pub(super) fn positive(&self, item: &str, v: f64) -> Result<(), SceneError> {
        self.finite(item, v)?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.err(item, format!("must be positive, got {}", shortest(v))))
        }
    }

    /// Finite and at most [`MAX_COORD`] in magnitude.
    pub(super) fn coordinate(&self, item: &str, v: f64) -> Result<(), SceneError> {
        self.finite(item, v)?;
        if v.abs() <= MAX_COORD {
            Ok(())
        } else {
            Err(self.err(
                item,
                format!(
                    "{} is too large: coordinates, radii and clearances must be within \
                     ±{MAX_COORD:e} (so that squared distances cannot overflow)",
                    sci(v)
                ),
            ))
        }
    }

    pub(super) fn vector(&self, item: &str, v: &[f64], dim: usize) -> Result<(), SceneError> {
        if v.len() != dim {
            return Err(self.err(item, format!("has {} components but dim = {dim}", v.len())));
        }
        for (i, x) in v.iter().enumerate() {
            self.coordinate(&format!("{item}[{i}]"), *x)?;
        }
        Ok(())
    }

    /// A length relative to the bounds' diagonal, within [`MIN_STEP_RATIO`, `MAX_STEP_RATIO`].
    fn relative(&self, item: &str, v: f64, diag: f64) -> Result<(), SceneError> {
        self.positive(item, v)?;
        let (lo, hi) = (diag * MIN_STEP_RATIO, diag * MAX_STEP_RATIO);
        if v < lo || v > hi {
            return Err(self.err(
                item,
                format!(
                    "{} is out of range for a map whose diagonal is {}: it must be between \
                     {MIN_STEP_RATIO:e} and {MAX_STEP_RATIO:e} × the diagonal ({} to {})",
                    sci(v),
                    sci(diag),
                    sci(lo),
                    sci(hi)
                ),
            ));
        }
        Ok(())
    }

    /// Free text shown in figures, SVG and HTML: no control characters but (when
    /// `allow_layout`) tab and newline, and no characters XML forbids.
    fn text(&self, item: &str, s: &str, allow_layout: bool) -> Result<(), SceneError> {
        let bad = s.chars().enumerate().find(|&(_, c)| {
            let layout = allow_layout && (c == '\t' || c == '\n');
            (c.is_control() && !layout) || c == '\u{FFFE}' || c == '\u{FFFF}'
        });
        match bad {
            None => Ok(()),
            Some((i, c)) => {
                let allowed = if allow_layout {
                    "only tab and newline are allowed"
                } else {
                    "none are allowed"
                };
                Err(self.err(
                    item,
                    format!(
                        "contains the control character U+{:04X} at character {}; {allowed}",
                        u32::from(c),
                        i + 1
                    ),
                ))
            }
        }
    }
}

fn validate_units(cx: &Ctx, units: &str) -> Result<(), SceneError> {
    cx.text("units", units, false)?;
    let n = units.chars().count();
    if n == 0 || n > MAX_UNITS_CHARS {
        return Err(cx.err(
            "units",
            format!("must be 1 to {MAX_UNITS_CHARS} characters long, got {n}"),
        ));
    }
    if units.trim().is_empty() {
        return Err(cx.err("units", "must not be only whitespace"));
    }
    Ok(())
}

/// Checks the bounds and returns their diagonal.
fn validate_bounds(cx: &Ctx, min: &[f64], max: &[f64], dim: usize) -> Result<f64, SceneError> {
    cx.vector("bounds.min", min, dim)?;
    cx.vector("bounds.max", max, dim)?;
    let mut diag_sq = 0.0;
    for i in 0..dim {
        let (lo, hi) = (min[i], max[i]);
        if lo >= hi {
            return Err(cx.err(
                "bounds",
                format!(
                    "min must be below max on every axis, but axis {i} has min {} >= max {}",
                    shortest(lo),
                    shortest(hi)
                ),
            ));
        }
        let width = hi - lo;
        let needed = MIN_WIDTH.max(MIN_RELATIVE_WIDTH * lo.abs().max(hi.abs()));
        if width < needed {
            return Err(cx.err(
                "bounds",
                format!(
                    "axis {i} is only {} wide (from {} to {}), too narrow to plan and draw: \
                     it must be at least {MIN_WIDTH:e} and at least {MIN_RELATIVE_WIDTH:e} × \
                     its largest coordinate magnitude, here {}",
                    sci(width),
                    shortest(lo),
                    shortest(hi),
                    sci(needed)
                ),
            ));
        }
        diag_sq += width * width;
    }
    Ok(diag_sq.sqrt())
}

fn validate_planner(cx: &Ctx, raw: &RawScene, diag: f64) -> Result<(), SceneError> {
    let p = &raw.planner;
    cx.relative("planner.step", p.step, diag)?;
    cx.finite("planner.k", p.k)?;
    if p.k < 0.0 || p.k > MAX_K {
        return Err(cx.err(
            "planner.k",
            format!("must be between 0 and {MAX_K}, got {}", shortest(p.k)),
        ));
    }
    if let Some(t) = p.goal_tolerance {
        cx.relative("planner.goal_tolerance", t, diag)?;
    }
    if let Some(b) = p.goal_bias
        && !(0.0..1.0).contains(&b)
    {
        return Err(cx.err(
            "planner.goal_bias",
            format!("must be at least 0 and below 1, got {}", sci(b)),
        ));
    }
    if let Some(r) = p.k_radius {
        cx.positive("planner.k_radius", r)?;
    }
    if p.max_iterations == 0 || p.max_iterations > MAX_ITERATIONS {
        return Err(cx.err(
            "planner.max_iterations",
            format!(
                "must be between 1 and {MAX_ITERATIONS} (the tree is held in memory), got {}",
                p.max_iterations
            ),
        ));
    }
    if p.budget_iterations == 0 || p.budget_iterations > MAX_ITERATIONS {
        return Err(cx.err(
            "planner.budget_iterations",
            format!(
                "must be between 1 and {MAX_ITERATIONS} (the tree is held in memory), got {}",
                p.budget_iterations
            ),
        ));
    }
    for (item, v) in [
        ("planner.max_time_s", p.max_time_s),
        ("planner.budget_time_s", p.budget_time_s),
    ] {
        if let Some(t) = v {
            cx.positive(item, t)?;
            if t > MAX_TIME_S {
                return Err(cx.err(
                    item,
                    format!("must be at most {MAX_TIME_S:e} seconds, got {}", sci(t)),
                ));
            }
        }
    }
    cx.coordinate("planner.clearance", p.clearance)?;
    if p.clearance < 0.0 {
        return Err(cx.err(
            "planner.clearance",
            format!("must not be negative, got {}", shortest(p.clearance)),
        ));
    }
    Ok(())
}

fn validate_experiment(cx: &Ctx, raw: &RawScene) -> Result<(), SceneError> {
    let e = &raw.experiment;
    if e.runs == 0 {
        return Err(cx.err("experiment.runs", "must be at least 1"));
    }
    if e.planners.is_empty() {
        return Err(cx.err("experiment.planners", "must name at least one planner"));
    }
    if let Some(b) = e.baseline
        && !e.planners.iter().any(|p| p == b.name())
    {
        return Err(cx.err(
            "experiment.baseline",
            format!("{b} is not one of experiment.planners"),
        ));
    }
    for (p, n) in &e.runs_by_planner {
        if *n == 0 {
            return Err(cx.err(
                format!("experiment.runs_by_planner.{p}"),
                "must be at least 1",
            ));
        }
    }
    for (i, name) in e.planners.iter().enumerate() {
        let item = format!("experiment.planners[{i}]");
        if let Err(e) = name.parse::<PlannerId>() {
            return Err(cx.err(item, e));
        }
        if let Some(j) = e.planners[..i].iter().position(|n| n == name) {
            return Err(cx.err(
                item,
                format!(
                    "{name:?} is already listed as experiment.planners[{j}]; each planner may \
                     appear once"
                ),
            ));
        }
    }
    Ok(())
}

fn validate_paper_and_figure(cx: &Ctx, raw: &RawScene) -> Result<(), SceneError> {
    if let Some(paper) = &raw.paper {
        for (who, v) in paper {
            for (field, x) in [
                ("time_s", v.time_s),
                ("length", v.length),
                ("nodes", v.nodes),
            ] {
                let Some(x) = x else { continue };
                let item = format!("paper.{who}.{field}");
                cx.positive(&item, x)?;
                if x > MAX_COORD {
                    return Err(cx.err(
                        item,
                        format!(
                            "must be at most {MAX_COORD:e} (it is drawn on a chart), got {}",
                            sci(x)
                        ),
                    ));
                }
            }
        }
    }
    let f = &raw.figure;
    cx.finite("figure.azimuth", f.azimuth)?;
    cx.finite("figure.elevation", f.elevation)?;
    if f.elevation.abs() >= 90.0 {
        return Err(cx.err(
            "figure.elevation",
            format!("must be between -90 and 90, got {}", shortest(f.elevation)),
        ));
    }
    if let Some(size) = &f.size {
        let spec: crate::size::SizeSpec = size
            .parse()
            .map_err(|e: crate::size::SizeError| cx.err("figure.size", e.0))?;
        crate::size::OutputSize::new(spec, None)
            .check(crate::size::SCREEN_FIGURE, crate::size::MAX_PIXELS)
            .map_err(|e| cx.err("figure.size", e.0))?;
    }
    cx.positive("figure.distance", f.distance)?;
    if f.distance <= MIN_FIGURE_DISTANCE || f.distance > MAX_FIGURE_DISTANCE {
        return Err(cx.err(
            "figure.distance",
            format!(
                "must be greater than {MIN_FIGURE_DISTANCE} and at most {MAX_FIGURE_DISTANCE} \
                 (× the bounds' diagonal) for the map to be drawn, got {}",
                shortest(f.distance)
            ),
        ));
    }
    Ok(())
}

/// Validates a parsed scene; `path` is used in error messages.
pub(super) fn validate(raw: RawScene, path: &Path) -> Result<Scene, SceneError> {
    validate_with(raw, None, path)
}

/// Validates a scene whose map (if any) is `loaded` instead of named by `raw.map`: the same
/// rules, for a scene read back from a results file.
pub(super) fn validate_with(
    mut raw: RawScene,
    loaded: Option<super::map::MapSpec>,
    path: &Path,
) -> Result<Scene, SceneError> {
    let cx = Ctx { path };
    validate_name(&cx, &raw.name)?;
    if let Some(t) = &raw.title {
        cx.text("title", t, true)?;
    }
    if let Some(u) = &raw.units {
        validate_units(&cx, u)?;
    }
    let dim = raw.dim;
    if dim != 2 && dim != 3 {
        return Err(cx.err("dim", format!("must be 2 or 3, got {dim}")));
    }
    let has_map = raw.map.is_some() || loaded.is_some();
    if raw.robot.is_some() && has_map {
        return Err(cx.err(
            "map",
            "an arm ([robot]) among occupancy-grid cells is not supported; give the obstacles \
             as [[obstacle]]",
        ));
    }
    if has_map && dim != 2 {
        return Err(cx.err("map", "occupancy-grid maps are 2D: use dim = 2"));
    }
    let map = match (&raw.map, loaded) {
        (_, Some(m)) => Some(super::map::check_loaded(&cx, m)?),
        (Some(m), None) => Some(super::map::load(m, path)?),
        (None, None) => None,
    };
    let (bmin, bmax) = match (&raw.bounds, &map) {
        (Some(b), _) => (b.min.clone(), b.max.clone()),
        // With a map, the bounds default to its extent.
        (None, Some(m)) => {
            let (lo, hi) = m.extent();
            (lo.to_vec(), hi.to_vec())
        }
        (None, None) => return Err(cx.err("bounds", "missing (required without a [map])")),
    };
    let ws_diag = validate_bounds(&cx, &bmin, &bmax, dim)?;
    // Steps and tolerances are relative to the state box: the map, or the joint limits.
    let diag = match &mut raw.robot {
        Some(r) => {
            if r.urdf.is_some() && raw.units.as_deref() != Some("m") {
                return Err(cx.err(
                    "units",
                    "a URDF robot is in metres: set units = \"m\" (and give the scene in metres)",
                ));
            }
            super::robot::validate_robot(&cx, r, dim, &raw.start, &raw.goal, path)?;
            let diag = r
                .limits()
                .iter()
                .map(|(min, max)| (max - min) * (max - min))
                .sum::<f64>()
                .sqrt();
            if !raw.step_given {
                raw.planner.step = super::robot::ARM_STEP_FRACTION * diag;
            }
            if !raw.max_iterations_given {
                raw.planner.max_iterations = super::robot::ARM_MAX_ITERATIONS;
            }
            // OMPL's defaults where the paper says nothing (`scene::robot` docs).
            raw.planner
                .goal_bias
                .get_or_insert(crate::planner::params::GOAL_BIAS);
            raw.planner
                .budget_from
                .get_or_insert(crate::planner::BudgetFrom::FirstSolution);
            diag
        }
        None => ws_diag,
    };
    if let Some(m) = &map {
        let cost = m.grid().inflation_cost(raw.planner.clearance);
        if cost > MAX_INFLATION_WORK {
            return Err(cx.err(
                "planner.clearance",
                format!(
                    "{} inflates this map's {}-unit cells too far ({cost:.1e} cell visits, at most \
                     {MAX_INFLATION_WORK:e}); lower the clearance or coarsen the map",
                    raw.planner.clearance, m.resolution
                ),
            ));
        }
    }
    if raw.robot.is_none() {
        cx.vector("start", &raw.start, dim)?;
        cx.vector("goal", &raw.goal, dim)?;
    }
    let mut obstacles = Vec::with_capacity(raw.obstacle.len());
    for (n, o) in std::mem::take(&mut raw.obstacle).into_iter().enumerate() {
        obstacles.push(validate_obstacle(&cx, n, o, dim)?);
    }
    validate_planner(&cx, &raw, diag)?;
    let external = super::external::select(&mut raw);
    validate_experiment(&cx, &raw)?;
    validate_paper_and_figure(&cx, &raw)?;
    let scene = Scene {
        title: raw.title.unwrap_or_else(|| raw.name.clone()),
        units: raw.units.unwrap_or_else(default_units),
        name: raw.name,
        dim,
        bounds_min: bmin,
        bounds_max: bmax,
        start: raw.start,
        goal: raw.goal,
        obstacles,
        planner: raw.planner,
        experiment: raw.experiment,
        paper: raw.paper,
        figure: raw.figure,
        map,
        robot: raw.robot,
        sweep: None,
        imported: None,
        external,
        source: path.to_path_buf(),
    };
    if scene.robot.is_some() {
        super::robot::check_poses(&cx, &scene)?;
    } else {
        check_endpoints(&cx, &scene)?;
    }
    check_file_names(path, &scene.name, &scene.experiment.planners)?;
    Ok(scene)
}
