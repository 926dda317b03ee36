//! The planner registry: every planner planfig knows, with the name used in scenes, on the
//! command line and in file names, its label, its seed stream, its colours and how it
//! stops. Everything outside `planner/` asks this table instead of matching on planners.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Which planner to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
pub enum PlannerKind {
    /// Standard RRT with a fixed step (paper §2.1).
    #[serde(rename = "rrt")]
    Rrt,
    /// Improved RRT with the gravitational pull of eq. 3 (paper §2.2).
    #[serde(rename = "improved")]
    Improved,
    /// Bidirectional RRT with the CONNECT heuristic (Kuffner & LaValle 2000).
    #[serde(rename = "rrt-connect")]
    RrtConnect,
    /// RRT* (Karaman & Frazzoli 2011), anytime.
    #[serde(rename = "rrt-star")]
    RrtStar,
    /// Informed RRT* (Gammell et al. 2014/2018), anytime.
    #[serde(rename = "informed-rrt-star")]
    InformedRrtStar,
}

/// How a planner decides it is done.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stopping {
    /// At the first solution (or a limit).
    FirstSolution,
    /// When its budget ends, improving the solution until then.
    Anytime,
}

/// What the rest of planfig knows about a planner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerInfo {
    /// The planner.
    pub kind: PlannerKind,
    /// Name in scenes, on the command line, in results and file names.
    pub name: &'static str,
    /// Name in figures and tables.
    pub label: &'static str,
    /// OMPL's name for the planner (`getName()`), without the `geometric_` prefix of its
    /// benchmark logs; planfig's own planner gets an OMPL-style name of its own.
    pub ompl_name: &'static str,
    /// A stable number mixed into each run's seed (never reuse one).
    pub stream_id: u64,
    /// Colour of its paths, `0xRRGGBB`, the same in figures, charts and tables.
    pub color: u32,
    /// Colour and opacity of its search tree in figures.
    pub tree_color: (u32, u8),
    /// How it stops.
    pub stopping: Stopping,
}

/// Every planner, in the order reports list them.
pub const REGISTRY: [PlannerInfo; 5] = [
    PlannerInfo {
        kind: PlannerKind::Rrt,
        name: "rrt",
        label: "Standard RRT",
        ompl_name: "RRT",
        stream_id: 1,
        color: 0x404040,
        tree_color: (0x8c8c8c, 150),
        stopping: Stopping::FirstSolution,
    },
    PlannerInfo {
        kind: PlannerKind::Improved,
        name: "improved",
        label: "Improved RRT",
        ompl_name: "ImprovedRRT",
        stream_id: 2,
        color: 0xff7f0e,
        tree_color: (0x6baed6, 170),
        stopping: Stopping::FirstSolution,
    },
    PlannerInfo {
        kind: PlannerKind::RrtConnect,
        name: "rrt-connect",
        label: "RRT-Connect",
        ompl_name: "RRTConnect",
        stream_id: 3,
        color: 0x009e73,
        tree_color: (0x66c2a5, 160),
        stopping: Stopping::FirstSolution,
    },
    PlannerInfo {
        kind: PlannerKind::RrtStar,
        name: "rrt-star",
        label: "RRT*",
        ompl_name: "RRTstar",
        stream_id: 4,
        color: 0x0072b2,
        tree_color: (0x9ecae1, 150),
        stopping: Stopping::Anytime,
    },
    PlannerInfo {
        kind: PlannerKind::InformedRrtStar,
        name: "informed-rrt-star",
        label: "Informed RRT*",
        ompl_name: "InformedRRTstar",
        stream_id: 5,
        color: 0xcc79a7,
        tree_color: (0xd4b9da, 160),
        stopping: Stopping::Anytime,
    },
];

impl PlannerKind {
    /// Every planner, in registry order.
    pub const ALL: [PlannerKind; REGISTRY.len()] = {
        let mut all = [PlannerKind::Rrt; REGISTRY.len()];
        let mut i = 0;
        while i < REGISTRY.len() {
            all[i] = REGISTRY[i].kind;
            i += 1;
        }
        all
    };

    /// The planner's registry entry.
    pub fn info(self) -> &'static PlannerInfo {
        REGISTRY
            .iter()
            .find(|p| p.kind == self)
            .expect("every planner is registered")
    }

    /// The name used in scenes, on the command line and in output files.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The name used in figures and tables.
    pub fn label(self) -> &'static str {
        self.info().label
    }

    /// A stable number mixed into each run's seed.
    pub fn stream_id(self) -> u64 {
        self.info().stream_id
    }

    /// Every planner name, comma-separated (for messages).
    pub fn known() -> String {
        REGISTRY
            .iter()
            .map(|p| p.name)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PlannerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        REGISTRY
            .iter()
            .find(|p| p.name == s)
            .map(|p| p.kind)
            .ok_or_else(|| format!("unknown planner {s:?}; known: {}", PlannerKind::known()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registry_is_consistent() {
        for (i, p) in REGISTRY.iter().enumerate() {
            assert_eq!(PlannerKind::ALL[i], p.kind);
            assert_eq!(p.name.parse::<PlannerKind>(), Ok(p.kind));
            // serde and the registry agree on the name.
            assert_eq!(
                serde_json::to_string(&p.kind).unwrap(),
                format!("\"{}\"", p.name)
            );
            for q in &REGISTRY[i + 1..] {
                assert_ne!(p.stream_id, q.stream_id, "streams must differ");
                assert_ne!(p.name, q.name);
                assert_ne!(p.color, q.color);
            }
        }
        assert!(
            "nope"
                .parse::<PlannerKind>()
                .unwrap_err()
                .contains("rrt, improved")
        );
    }
}
