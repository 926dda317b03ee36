//! Checks an external planner's answer against the scene: the path with planfig's own
//! exact checker (points, grids) or certified motion checker (arms), and every other field
//! for what figures and summaries need (finite, in bounds, consistent).

use super::protocol::{Coord, ResultMessage, TreeMessage};
use super::{Answer, classify};
use crate::experiment::RecordedTree;
use crate::geometry::{Point, Space};
use crate::number::shortest;
use crate::planner::{PlanStatus, TracePoint};
use crate::scene::{Scene, to_point};

/// Relative tolerance on the path's first and last states (times the scene's scale, the
/// diagonal of its state box).
pub const END_TOLERANCE: f64 = 1e-9;

/// The scene's scale: the diagonal of its state box.
pub fn scale<const D: usize>(world: &impl Space<D>) -> f64 {
    (world.upper() - world.lower()).norm()
}

fn state<const D: usize>(what: &str, v: &[Coord]) -> Result<Point<D>, String> {
    if v.len() != D {
        return Err(format!(
            "{what} has {} coordinates; the scene's states have {D}",
            v.len()
        ));
    }
    if let Some(x) = v.iter().find(|c| !c.0.is_finite()) {
        return Err(format!("{what} has a non-finite coordinate ({})", x.0));
    }
    Ok(Point::<D>::from_iterator(v.iter().map(|c| c.0)))
}

/// The path, checked and with its ends set to the exact start and goal; or why it is
/// refused (for `status: "invalid_path"`).
pub fn check_path<const D: usize>(
    scene: &Scene,
    world: &impl Space<D>,
    path: &[Vec<Coord>],
) -> Result<Vec<Point<D>>, String> {
    if path.len() < 2 {
        return Err(format!(
            "has {} point{}; a path needs at least 2 (start and goal)",
            path.len(),
            if path.len() == 1 { "" } else { "s" }
        ));
    }
    let mut points = path
        .iter()
        .enumerate()
        .map(|(i, p)| state::<D>(&format!("point {i}"), p))
        .collect::<Result<Vec<_>, _>>()?;
    let (start, goal) = (to_point::<D>(&scene.start), to_point::<D>(&scene.goal));
    let tol = END_TOLERANCE * scale(world);
    let last = points.len() - 1;
    for (i, end, what) in [(0, start, "start"), (last, goal, "goal")] {
        let d = (points[i] - end).norm();
        if d > tol {
            return Err(format!(
                "{} at the {what}: point {i} is {} from it (tolerance {})",
                if i == 0 {
                    "does not start"
                } else {
                    "does not end"
                },
                shortest(d),
                shortest(tol)
            ));
        }
        points[i] = end;
    }
    if let Some(i) = points.iter().position(|p| !world.in_bounds(p)) {
        return Err(format!("point {i} is out of bounds"));
    }
    for i in 0..last {
        if !world.segment_free(&points[i], &points[i + 1]) {
            return Err(format!(
                "segment {i} (point {i} to point {}) is in collision",
                i + 1
            ));
        }
    }
    Ok(points)
}

fn tree<const D: usize>(
    world: &impl Space<D>,
    k: usize,
    t: &TreeMessage,
) -> Result<RecordedTree, String> {
    let what = format!("trees[{k}]");
    if t.nodes.len() != t.parents.len() {
        return Err(format!(
            "{what} has {} nodes but {} parents",
            t.nodes.len(),
            t.parents.len()
        ));
    }
    let mut nodes = Vec::with_capacity(t.nodes.len());
    for (i, n) in t.nodes.iter().enumerate() {
        let p = state::<D>(&format!("{what}.nodes[{i}]"), n)?;
        if !world.in_bounds(&p) {
            return Err(format!("{what}.nodes[{i}] is out of bounds"));
        }
        nodes.push(p.as_slice().to_vec());
    }
    let n = t.nodes.len() as u64;
    let parents = t
        .parents
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            if p < n {
                Ok(p as u32)
            } else {
                Err(format!("{what}.parents[{i}] is {p}, not a node (0..{n})"))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(RecordedTree { nodes, parents })
}

fn trace(msg: &ResultMessage) -> Result<Vec<TracePoint>, String> {
    let Some(t) = &msg.cost_trace else {
        return Ok(Vec::new());
    };
    let mut out = Vec::with_capacity(t.len());
    for (i, (time, it, len)) in t.iter().enumerate() {
        if !(time.0.is_finite() && time.0 >= 0.0) {
            return Err(format!(
                "cost_trace[{i}]: time {} is not finite and ≥ 0",
                time.0
            ));
        }
        if let Some(l) = len
            && !(l.0.is_finite() && l.0 >= 0.0)
        {
            return Err(format!(
                "cost_trace[{i}]: length {} is not finite and ≥ 0",
                l.0
            ));
        }
        if let Some(prev) = out.last().map(|p: &TracePoint| p.time_s())
            && time.0 < prev
        {
            return Err(format!("cost_trace[{i}]: times must not decrease"));
        }
        out.push(TracePoint(time.0, *it, len.map(|l| l.0)));
    }
    Ok(out)
}

/// The answer of an external planner's line, checked against the scene; `took` is
/// planfig's time from sending to reading, `limit` the problem's time limit.
pub fn answer<const D: usize>(
    scene: &Scene,
    world: &impl Space<D>,
    line: &[u8],
    took: f64,
    limit: f64,
) -> Answer<D> {
    let msg = match classify(line) {
        Ok(m) => m,
        Err((status, why)) => return Answer::failed(status, why, took),
    };
    let bad = |why: String| Answer::failed(PlanStatus::BadAnswer, why, took);
    let trees: Vec<&TreeMessage> = msg.tree.iter().chain(msg.trees.iter().flatten()).collect();
    let trees = match trees
        .iter()
        .enumerate()
        .map(|(k, t)| tree::<D>(world, k, t))
        .collect::<Result<Vec<_>, _>>()
    {
        Ok(t) => t,
        Err(why) => return bad(why),
    };
    let cost_trace = match trace(&msg) {
        Ok(t) => t,
        Err(why) => return bad(why),
    };
    let mut a = Answer {
        path: None,
        status: PlanStatus::Unsolved,
        reason: None,
        plan_time_s: took,
        reported_plan_time_s: msg.plan_time_s,
        iterations: msg.iterations,
        collision_checks: msg.collision_checks,
        trees,
        cost_trace,
    };
    if took > limit {
        a.status = PlanStatus::Timeout;
        a.reason = Some(format!(
            "answered after {} s, over max_time_s {}",
            shortest(took),
            shortest(limit)
        ));
        return a;
    }
    match (msg.success, &msg.path) {
        (false, _) => {
            a.reason = Some("the planner found no path".into());
        }
        (true, None) => {
            a.status = PlanStatus::InvalidPath;
            a.reason = Some("success without a path".into());
        }
        (true, Some(p)) => match check_path::<D>(scene, world, p) {
            Ok(points) => {
                a.status = PlanStatus::Solved;
                a.path = Some(points);
            }
            Err(why) => {
                a.status = PlanStatus::InvalidPath;
                a.reason = Some(format!("path refused: {why}"));
            }
        },
    }
    a
}
