//! `[[external]]` tables: external planners declared in a scene file or in a file given
//! with `--external` (which holds only such tables). Paths are relative to the declaring
//! file, whose folder is also the planner's working directory.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::limits::MAX_NAME_CHARS;
use super::{SceneError, valid_name};
use crate::planner::{PlannerId, Planners, Stopping, registry::parse_color};

/// Most `[[external]]` tables one file may declare.
pub const MAX_EXTERNALS: usize = 64;

/// Longest label accepted, in characters.
pub const MAX_LABEL_CHARS: usize = 64;

/// Most command words, and the longest word in bytes.
const MAX_WORDS: usize = 256;
const MAX_WORD_BYTES: usize = 4096;

/// An `[[external]]` table as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawExternal {
    name: String,
    command: Vec<String>,
    #[serde(default)]
    label: Option<String>,
    stopping: Stopping,
    #[serde(default)]
    color: Option<String>,
}

/// How an external planner is started.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Launch {
    /// The program and its arguments (no shell).
    pub command: Vec<String>,
    /// Its working directory: the folder of the file that declared it.
    pub dir: PathBuf,
}

impl Launch {
    /// The program to execute: a relative path with a `/` is taken relative to
    /// [`Launch::dir`]; a bare name is looked up on `PATH`.
    pub fn program(&self) -> PathBuf {
        let p = Path::new(&self.command[0]);
        if p.is_relative() && self.command[0].contains('/') {
            self.dir.join(p)
        } else {
            p.to_path_buf()
        }
    }

    /// The command as shown in messages.
    pub fn shown(&self) -> String {
        self.command
            .iter()
            .map(|a| {
                if a.is_empty() || a.contains(|c: char| c.is_whitespace() || c == '"') {
                    format!("{a:?}")
                } else {
                    a.clone()
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// A declared external planner.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalSpec {
    /// The planner (registered, not built in).
    pub planner: PlannerId,
    /// How to start it: the command, with the declaring file's folder as its directory.
    pub launch: Launch,
    /// The file that declared it.
    pub declared_in: PathBuf,
}

fn invalid(path: &Path, item: String, problem: String) -> SceneError {
    SceneError::Invalid {
        path: path.to_path_buf(),
        item,
        problem,
    }
}

/// Validates the `[[external]]` tables of `path` and registers their planners; `taken`
/// holds the planners already known to the command (their colours are skipped by the
/// palette, their names may not be declared again differently).
pub(super) fn declare(
    path: &Path,
    raw: &[RawExternal],
    known: &Planners,
) -> Result<Vec<ExternalSpec>, SceneError> {
    if raw.len() > MAX_EXTERNALS {
        return Err(invalid(
            path,
            "external".into(),
            format!(
                "declares {} planners; at most {MAX_EXTERNALS} are allowed",
                raw.len()
            ),
        ));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut colors: Vec<u32> = PlannerId::builtins()
        .iter()
        .map(|p| p.info().color)
        .chain(known.colors())
        .collect();
    let mut out: Vec<ExternalSpec> = Vec::new();
    for (i, e) in raw.iter().enumerate() {
        let item = |f: &str| format!("external[{i}].{f}");
        let n = e.name.chars().count();
        if n > MAX_NAME_CHARS || !valid_name(&e.name) {
            return Err(invalid(
                path,
                item("name"),
                format!(
                    "{:?} must match [a-z0-9][a-z0-9-]* and have at most {MAX_NAME_CHARS} \
                     characters (it is part of output file names)",
                    e.name
                ),
            ));
        }
        if PlannerId::builtins().iter().any(|b| b.name() == e.name) {
            return Err(invalid(
                path,
                item("name"),
                format!("{:?} is a built-in planner; choose another name", e.name),
            ));
        }
        if let Some(j) = raw[..i].iter().position(|o| o.name == e.name) {
            return Err(invalid(
                path,
                item("name"),
                format!("{:?} is already declared by external[{j}]", e.name),
            ));
        }
        if e.command.is_empty() {
            return Err(invalid(
                path,
                item("command"),
                "must name a program: an array such as [\"python3\", \"rrt.py\"]".into(),
            ));
        }
        if e.command[0].is_empty() {
            return Err(invalid(path, item("command[0]"), "is empty".into()));
        }
        if e.command.len() > MAX_WORDS {
            return Err(invalid(
                path,
                item("command"),
                format!("has {} words; at most {MAX_WORDS}", e.command.len()),
            ));
        }
        if let Some(k) = e
            .command
            .iter()
            .position(|w| w.len() > MAX_WORD_BYTES || w.contains('\0'))
        {
            return Err(invalid(
                path,
                item(&format!("command[{k}]")),
                format!("must be at most {MAX_WORD_BYTES} bytes without NUL"),
            ));
        }
        if let Some(l) = &e.label
            && (l.trim().is_empty()
                || l.chars().count() > MAX_LABEL_CHARS
                || l.chars().any(char::is_control))
        {
            return Err(invalid(
                path,
                item("label"),
                format!(
                    "{l:?} must be 1 to {MAX_LABEL_CHARS} characters without control \
                     characters"
                ),
            ));
        }
        let color = match &e.color {
            // The same planner declared again (another scene of the command) keeps its
            // colour.
            None => known.get(&e.name).map(|k| k.info().color),
            Some(c) => Some(parse_color(c).ok_or_else(|| {
                invalid(path, item("color"), format!("{c:?} is not \"#rrggbb\""))
            })?),
        };
        let planner = PlannerId::declared(&e.name, e.label.as_deref(), color, e.stopping, &colors);
        if let Some(k) = known.get(&e.name)
            && k != planner
        {
            return Err(invalid(
                path,
                item("name"),
                format!(
                    "{:?} is declared differently elsewhere in this command (label, colour \
                     or stopping); declare it once, or the same everywhere",
                    e.name
                ),
            ));
        }
        colors.push(planner.info().color);
        out.push(ExternalSpec {
            planner,
            launch: Launch {
                command: e.command.clone(),
                dir: dir.clone(),
            },
            declared_in: path.to_path_buf(),
        });
    }
    Ok(out)
}
