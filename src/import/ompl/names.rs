//! planfig names for OMPL's experiments and planners.

/// Lower-cases `s` and turns every run of characters outside `[a-z0-9]` into one `-`, then
/// drops a `-` at either end (a name starts and ends with a letter or digit).
pub fn slug(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_lowercase() || c.is_ascii_digit() {
            out.push(c);
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}

/// The scene name of an experiment: [`slug`] of its name (`Circles2D.open` is
/// `circles2d-open`).
pub fn scene_name(experiment: &str) -> String {
    slug(experiment)
}

/// OMPL's name of a planner: the log's name without `geometric_` or `control_`
/// (`geometric_RRTConnect` is `RRTConnect`).
pub fn ompl_name(planner: &str) -> &str {
    planner
        .strip_prefix("geometric_")
        .or_else(|| planner.strip_prefix("control_"))
        .unwrap_or(planner)
}

/// The planfig name of a planner: [`slug`] of [`ompl_name`] (`geometric_RRTConnect` is
/// `rrtconnect`, MoveIt's `RRTConnect (ompl)` is `rrtconnect-ompl`).
pub fn planner_name(planner: &str) -> String {
    slug(ompl_name(planner))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_character_rule() {
        assert_eq!(scene_name("Circles2D.open"), "circles2d-open");
        assert_eq!(scene_name("Circles2D_walled-in"), "circles2d-walled-in");
        assert_eq!(scene_name("Tiny 2D: circle (test)"), "tiny-2d-circle-test");
        assert_eq!(
            scene_name("paper-2d"),
            "paper-2d",
            "planfig's own names stay"
        );
        assert_eq!(scene_name("a  --  b"), "a-b", "one - per run");
        assert_eq!(scene_name("Ünïcode ok"), "n-code-ok");
        assert_eq!(scene_name("???"), "");
        assert_eq!(planner_name("geometric_RRTConnect"), "rrtconnect");
        assert_eq!(planner_name("geometric_RRT"), "rrt");
        assert_eq!(planner_name("control_KPIECE1"), "kpiece1");
        assert_eq!(planner_name("RRTConnect (ompl)"), "rrtconnect-ompl");
        assert_eq!(planner_name("geometric_RRTstar"), "rrtstar");
        assert_eq!(ompl_name("geometric_PRM"), "PRM");
        assert_eq!(ompl_name("my_planner"), "my_planner");
    }
}
