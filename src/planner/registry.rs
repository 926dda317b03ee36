//! The planner registry: every planner planfig knows, with the name used in scenes, on the
//! command line and in file names, its label, its seed stream, its colours and how it
//! stops. Everything outside `planner/` asks this table (through [`PlannerId`]) instead of
//! matching on planners.
//!
//! The set is open: besides the five [built-in](Builtin) planners, external planners (and
//! the planners of imported results) are [interned](PlannerId::intern) at run time. A
//! [`PlannerId`] is a copyable handle to one interned [`PlannerInfo`]; two ids are equal
//! when they are the same entry. A name is resolved to an id by [`PlannerId::resolve`]:
//! first in the [`Planners`] sets in [scope](Planners::scope) (so that a results file whose
//! own `rrt` is not planfig's reads back as its own), then among the built-ins, then among
//! the planners interned so far.

use std::cell::RefCell;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::str::FromStr;
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

/// The planners built into planfig (the only list of them; see [`BUILTINS`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Builtin {
    /// Standard RRT with a fixed step (paper §2.1).
    Rrt,
    /// Improved RRT with the gravitational pull of eq. 3 (paper §2.2).
    Improved,
    /// Bidirectional RRT with the CONNECT heuristic (Kuffner & LaValle 2000).
    RrtConnect,
    /// RRT* (Karaman & Frazzoli 2011), anytime.
    RrtStar,
    /// Informed RRT* (Gammell et al. 2014/2018), anytime.
    InformedRrtStar,
}

impl Builtin {
    /// Every built-in planner, in registry order.
    pub const ALL: [Builtin; 5] = [
        Builtin::Rrt,
        Builtin::Improved,
        Builtin::RrtConnect,
        Builtin::RrtStar,
        Builtin::InformedRrtStar,
    ];

    /// Its registry entry's id.
    pub fn id(self) -> PlannerId {
        let i = Builtin::ALL
            .iter()
            .position(|b| *b == self)
            .unwrap_or_default();
        PlannerId(&BUILTINS[i])
    }
}

/// How a planner decides it is done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stopping {
    /// At the first solution (or a limit).
    FirstSolution,
    /// When its budget ends, improving the solution until then.
    Anytime,
}

impl Stopping {
    /// Its name in files: `first-solution` or `anytime`.
    pub fn name(self) -> &'static str {
        match self {
            Stopping::FirstSolution => "first-solution",
            Stopping::Anytime => "anytime",
        }
    }
}

/// Where a planner comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Source {
    /// Built into planfig.
    Builtin(Builtin),
    /// Declared at run time: an external planner, or a planner of imported results.
    External,
}

/// What the rest of planfig knows about a planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PlannerInfo {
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
    /// Built in or declared.
    pub source: Source,
}

/// Every built-in planner, in the order reports list them.
pub static BUILTINS: [PlannerInfo; 5] = [
    PlannerInfo {
        name: "rrt",
        label: "Standard RRT",
        ompl_name: "RRT",
        stream_id: 1,
        color: 0x404040,
        tree_color: (0x8c8c8c, 150),
        stopping: Stopping::FirstSolution,
        source: Source::Builtin(Builtin::Rrt),
    },
    PlannerInfo {
        name: "improved",
        label: "Improved RRT",
        ompl_name: "ImprovedRRT",
        stream_id: 2,
        color: 0xff7f0e,
        tree_color: (0x6baed6, 170),
        stopping: Stopping::FirstSolution,
        source: Source::Builtin(Builtin::Improved),
    },
    PlannerInfo {
        name: "rrt-connect",
        label: "RRT-Connect",
        ompl_name: "RRTConnect",
        stream_id: 3,
        color: 0x009e73,
        tree_color: (0x66c2a5, 160),
        stopping: Stopping::FirstSolution,
        source: Source::Builtin(Builtin::RrtConnect),
    },
    PlannerInfo {
        name: "rrt-star",
        label: "RRT*",
        ompl_name: "RRTstar",
        stream_id: 4,
        color: 0x0072b2,
        tree_color: (0x9ecae1, 150),
        stopping: Stopping::Anytime,
        source: Source::Builtin(Builtin::RrtStar),
    },
    PlannerInfo {
        name: "informed-rrt-star",
        label: "Informed RRT*",
        ompl_name: "InformedRRTstar",
        stream_id: 5,
        color: 0xcc79a7,
        tree_color: (0xd4b9da, 160),
        stopping: Stopping::Anytime,
        source: Source::Builtin(Builtin::InformedRrtStar),
    },
];

/// The colour-blind-safe palette (Okabe & Ito 2008) that declared planners without a
/// `color` take their colours from, in order, skipping colours already in use.
pub const PALETTE: [u32; 8] = [
    0xe69f00, 0x56b4e9, 0x009e73, 0xf0e442, 0x0072b2, 0xd55e00, 0xcc79a7, 0x000000,
];

/// A planner that is not built in, as it is declared (see [`PlannerId::intern`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Declared<'a> {
    /// Name (the pattern of scene names).
    pub name: &'a str,
    /// Name in figures and tables.
    pub label: &'a str,
    /// Name in exported OMPL logs (without `geometric_`).
    pub ompl_name: &'a str,
    /// Seed stream.
    pub stream_id: u64,
    /// Path colour, `0xRRGGBB`.
    pub color: u32,
    /// Tree colour and opacity.
    pub tree_color: (u32, u8),
    /// How it stops.
    pub stopping: Stopping,
}

/// A planner: a copyable handle to its interned [`PlannerInfo`].
#[derive(Clone, Copy)]
pub struct PlannerId(&'static PlannerInfo);

static INTERNED: Mutex<Vec<&'static PlannerInfo>> = Mutex::new(Vec::new());

thread_local! {
    static SCOPE: RefCell<Vec<PlannerId>> = const { RefCell::new(Vec::new()) };
}

impl PlannerId {
    /// Standard RRT.
    pub const RRT: PlannerId = PlannerId(&BUILTINS[0]);
    /// Improved RRT.
    pub const IMPROVED: PlannerId = PlannerId(&BUILTINS[1]);
    /// RRT-Connect.
    pub const RRT_CONNECT: PlannerId = PlannerId(&BUILTINS[2]);
    /// RRT*.
    pub const RRT_STAR: PlannerId = PlannerId(&BUILTINS[3]);
    /// Informed RRT*.
    pub const INFORMED_RRT_STAR: PlannerId = PlannerId(&BUILTINS[4]);

    /// Every built-in planner, in registry order.
    pub fn builtins() -> [PlannerId; 5] {
        std::array::from_fn(|i| PlannerId(&BUILTINS[i]))
    }

    /// The planner's registry entry.
    pub fn info(self) -> &'static PlannerInfo {
        self.0
    }

    /// The name used in scenes, on the command line and in output files.
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// The name used in figures and tables.
    pub fn label(self) -> &'static str {
        self.0.label
    }

    /// A stable number mixed into each run's seed.
    pub fn stream_id(self) -> u64 {
        self.0.stream_id
    }

    /// How the planner stops.
    pub fn stopping(self) -> Stopping {
        self.0.stopping
    }

    /// The built-in planner this is, if it is one.
    pub fn builtin(self) -> Option<Builtin> {
        match self.0.source {
            Source::Builtin(b) => Some(b),
            Source::External => None,
        }
    }

    fn builtin_index(self) -> usize {
        BUILTINS
            .iter()
            .position(|b| std::ptr::eq(b, self.0))
            .unwrap_or(BUILTINS.len())
    }

    /// The id of a declared planner: the entry interned for an equal one, else a new entry
    /// (kept for the life of the process). Never a built-in's.
    pub fn intern(d: &Declared<'_>) -> PlannerId {
        let same = |p: &PlannerInfo| {
            p.name == d.name
                && p.label == d.label
                && p.ompl_name == d.ompl_name
                && p.stream_id == d.stream_id
                && p.color == d.color
                && p.tree_color == d.tree_color
                && p.stopping == d.stopping
        };
        let mut table = INTERNED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = table.iter().find(|p| same(p)) {
            return PlannerId(p);
        }
        let leak = |s: &str| -> &'static str { Box::leak(s.to_owned().into_boxed_str()) };
        let entry: &'static PlannerInfo = Box::leak(Box::new(PlannerInfo {
            name: leak(d.name),
            label: leak(d.label),
            ompl_name: leak(d.ompl_name),
            stream_id: d.stream_id,
            color: d.color,
            tree_color: d.tree_color,
            stopping: d.stopping,
            source: Source::External,
        }));
        table.push(entry);
        PlannerId(entry)
    }

    /// A declared (not built-in) planner named `name`: its label defaults to the name, its
    /// OMPL name is the name, its seed stream is derived from the name, and without a
    /// colour it takes the first [`PALETTE`] colour none of `taken` uses.
    pub fn declared(
        name: &str,
        label: Option<&str>,
        color: Option<u32>,
        stopping: Stopping,
        taken: &[u32],
    ) -> PlannerId {
        let color = color.unwrap_or_else(|| {
            PALETTE
                .iter()
                .copied()
                .find(|c| !taken.contains(c))
                .unwrap_or(PALETTE[taken.len() % PALETTE.len()])
        });
        PlannerId::intern(&Declared {
            name,
            label: label.unwrap_or(name),
            ompl_name: name,
            stream_id: name_stream(name),
            color,
            tree_color: (lighter(color), 150),
            stopping,
        })
    }

    /// The planner named `name`: in the sets in scope, else a built-in, else the planner
    /// of that name interned last.
    pub fn resolve(name: &str) -> Result<PlannerId, String> {
        let scoped = SCOPE.with(|s| s.borrow().iter().rev().find(|p| p.name() == name).copied());
        if let Some(p) = scoped {
            return Ok(p);
        }
        if let Some(b) = BUILTINS.iter().find(|b| b.name == name) {
            return Ok(PlannerId(b));
        }
        let table = INTERNED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = table.iter().rev().find(|p| p.name == name) {
            return Ok(PlannerId(p));
        }
        drop(table);
        Err(format!(
            "unknown planner {name:?}; known: {}",
            PlannerId::known()
        ))
    }

    /// Every planner name [`resolve`](Self::resolve) knows now, comma-separated (for
    /// messages): the built-ins, then those in scope and the interned ones.
    pub fn known() -> String {
        let mut names: Vec<&str> = BUILTINS.iter().map(|b| b.name).collect();
        SCOPE.with(|s| names.extend(s.borrow().iter().map(|p| p.name())));
        let table = INTERNED.lock().unwrap_or_else(|e| e.into_inner());
        names.extend(table.iter().map(|p| p.name));
        let mut seen = Vec::new();
        names.retain(|n| {
            let new = !seen.contains(n);
            seen.push(n);
            new
        });
        names.join(", ")
    }
}

/// A stable seed stream for a declared planner: FNV-1a of its name with the top bit set,
/// so it never equals a built-in's small one.
fn name_stream(name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h | (1 << 63)
}

/// `color` mixed half-way with white (a tree colour for a declared planner).
fn lighter(color: u32) -> u32 {
    let ch = |shift: u32| {
        let c = (color >> shift) & 0xff;
        (c + 0xff).div_ceil(2) << shift
    };
    ch(16) | ch(8) | ch(0)
}

impl PartialEq for PlannerId {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.0, other.0)
    }
}

impl Eq for PlannerId {}

impl Hash for PlannerId {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.0.name.hash(state);
    }
}

impl Ord for PlannerId {
    /// Built-ins first in registry order, then declared planners by name (then by their
    /// other fields, so the order is total and the same in every process).
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        if self == other {
            return std::cmp::Ordering::Equal;
        }
        let key = |p: &PlannerId| {
            let i = p.0;
            (
                p.builtin_index(),
                i.name,
                i.label,
                i.ompl_name,
                i.stream_id,
                i.color,
                i.tree_color,
                i.stopping == Stopping::Anytime,
            )
        };
        key(self).cmp(&key(other))
    }
}

impl PartialOrd for PlannerId {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Debug for PlannerId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "PlannerId({:?})", self.0.name)
    }
}

impl fmt::Display for PlannerId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PlannerId {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        PlannerId::resolve(s)
    }
}

impl Serialize for PlannerId {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for PlannerId {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        PlannerId::resolve(&name).map_err(serde::de::Error::custom)
    }
}

mod set;
pub use set::{Planners, parse_color};

#[cfg(test)]
mod tests;
