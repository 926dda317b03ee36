//! [`Planners`]: the set of planners an experiment or a result set knows, stored in
//! `results.json` under `planners` so that a saved result set reads back with its own
//! planners' names, labels, colours and stopping rules, whatever their source.

use serde::{Deserialize, Serialize};

use super::{BUILTINS, Declared, PlannerId, SCOPE, Source, Stopping};

/// A set of planners, in [`PlannerId`] order (built-ins first, in registry order).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Planners(Vec<PlannerId>);

impl Planners {
    /// The built-in planners.
    pub fn builtins() -> Planners {
        Planners(PlannerId::builtins().to_vec())
    }

    /// The set of these planners (sorted, each once).
    pub fn of(ids: impl IntoIterator<Item = PlannerId>) -> Planners {
        let mut v: Vec<PlannerId> = ids.into_iter().collect();
        v.sort();
        v.dedup();
        Planners(v)
    }

    /// Adds a planner (kept in order, once).
    pub fn insert(&mut self, id: PlannerId) {
        if let Err(i) = self.0.binary_search(&id) {
            self.0.insert(i, id);
        }
    }

    /// The planners, in order.
    pub fn iter(&self) -> impl Iterator<Item = PlannerId> + '_ {
        self.0.iter().copied()
    }

    /// How many planners the set holds.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Whether the set holds `id`.
    pub fn contains(&self, id: PlannerId) -> bool {
        self.0.contains(&id)
    }

    /// The planner of that name in the set.
    pub fn get(&self, name: &str) -> Option<PlannerId> {
        self.0.iter().copied().find(|p| p.name() == name)
    }

    /// The path colours the set's planners use (for [`PlannerId::declared`]).
    pub fn colors(&self) -> Vec<u32> {
        self.0.iter().map(|p| p.info().color).collect()
    }

    /// Runs `f` with this set's names resolving to its planners first (see
    /// [`PlannerId::resolve`]): how a saved result set's records are read back.
    pub fn scope<R>(&self, f: impl FnOnce() -> R) -> R {
        struct Pop(usize);
        impl Drop for Pop {
            fn drop(&mut self) {
                SCOPE.with(|s| s.borrow_mut().truncate(self.0));
            }
        }
        let depth = SCOPE.with(|s| {
            let mut s = s.borrow_mut();
            let depth = s.len();
            s.extend(self.0.iter().copied());
            depth
        });
        let _pop = Pop(depth);
        f()
    }
}

/// One planner as `results.json` stores it under `planners`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredPlanner {
    name: String,
    label: String,
    ompl_name: String,
    stream_id: u64,
    color: String,
    tree_color: String,
    tree_alpha: u8,
    stopping: Stopping,
    source: StoredSource,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
enum StoredSource {
    Builtin,
    External,
}

fn hex(c: u32) -> String {
    format!("#{c:06x}")
}

/// `#rrggbb` as `0xRRGGBB`.
pub fn parse_color(s: &str) -> Option<u32> {
    let h = s.strip_prefix('#')?;
    if h.len() != 6 || !h.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    u32::from_str_radix(h, 16).ok()
}

impl Serialize for Planners {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let stored: Vec<StoredPlanner> = self
            .0
            .iter()
            .map(|p| {
                let i = p.info();
                StoredPlanner {
                    name: i.name.into(),
                    label: i.label.into(),
                    ompl_name: i.ompl_name.into(),
                    stream_id: i.stream_id,
                    color: hex(i.color),
                    tree_color: hex(i.tree_color.0),
                    tree_alpha: i.tree_color.1,
                    stopping: i.stopping,
                    source: match i.source {
                        Source::Builtin(_) => StoredSource::Builtin,
                        Source::External => StoredSource::External,
                    },
                }
            })
            .collect();
        stored.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Planners {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let stored = Vec::<StoredPlanner>::deserialize(d)?;
        let mut ids = Vec::with_capacity(stored.len());
        for (i, p) in stored.iter().enumerate() {
            if !crate::scene::valid_name(&p.name) {
                return Err(D::Error::custom(format!(
                    "planners[{i}].name: {:?} must match [a-z0-9][a-z0-9-]*",
                    p.name
                )));
            }
            let color = |field: &str, v: &str| {
                parse_color(v).ok_or_else(|| {
                    D::Error::custom(format!("planners[{i}].{field}: {v:?} is not \"#rrggbb\""))
                })
            };
            let id = match p.source {
                StoredSource::Builtin => {
                    let Some(b) = BUILTINS.iter().position(|b| b.name == p.name) else {
                        return Err(D::Error::custom(format!(
                            "planners[{i}]: {:?} is not a built-in planner",
                            p.name
                        )));
                    };
                    PlannerId::builtins()[b]
                }
                StoredSource::External => PlannerId::intern(&Declared {
                    name: &p.name,
                    label: &p.label,
                    ompl_name: &p.ompl_name,
                    stream_id: p.stream_id,
                    color: color("color", &p.color)?,
                    tree_color: (color("tree_color", &p.tree_color)?, p.tree_alpha),
                    stopping: p.stopping,
                }),
            };
            if ids.iter().any(|q: &PlannerId| q.name() == id.name()) {
                return Err(D::Error::custom(format!(
                    "planners[{i}]: {:?} is listed twice",
                    p.name
                )));
            }
            ids.push(id);
        }
        Ok(Planners::of(ids))
    }
}
