//! `[[external]]` tables: external planners declared in a scene file or in a file given
//! with `--external` (which holds only such tables). Paths are relative to the declaring
//! file, whose folder is also the planner's working directory.
//!
//! A scene's own tables are read first, and the rest of the scene is parsed with their
//! planners in [scope](Planners::scope), so that `[experiment] planners`, `baseline`,
//! `runs_by_planner` and `[paper]` name them like built-ins. The planners of `--external`
//! files are offered to every scene of the command: they join each scene's
//! `[experiment] planners`.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::limits::MAX_NAME_CHARS;
use super::{RawScene, Scene, SceneError, valid_name};
use crate::planner::registry::parse_color;
use crate::planner::{PlannerId, Planners, Stopping};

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
pub struct RawExternal {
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

/// Validates the `[[external]]` tables of `path` and registers their planners; `known`
/// holds the planners already known to the command (their colours are skipped by the
/// palette, their names may not be declared again differently).
fn declare(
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

/// What a scene file says before it is parsed in full: its `[[external]]` tables, and
/// whether it lists `[experiment] planners` (without a list, its own external planners
/// join the built-ins).
#[derive(Deserialize)]
struct Declarations {
    #[serde(default)]
    external: Vec<RawExternal>,
    #[serde(default)]
    experiment: Option<toml::Value>,
}

/// An `--external` file: only `[[external]]` tables.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExternalFile {
    #[serde(default)]
    external: Vec<RawExternal>,
}

/// A scene's own declarations (see [`ExternalSet::declare_scene`]).
#[derive(Debug, Clone, Default)]
pub(super) struct SceneDeclarations {
    /// The scene's own external planners.
    pub own: Vec<ExternalSpec>,
    /// Those of the command's `--external` files.
    pub offered: Vec<ExternalSpec>,
    /// Whether the scene lists `[experiment] planners`.
    pub planners_given: bool,
}

/// The external planners of one command: those of its `--external` files (offered to
/// every scene) and every planner the scenes read so far declared (so that one name means
/// one planner in the whole command).
#[derive(Debug, Clone, Default)]
pub struct ExternalSet {
    offered: Vec<ExternalSpec>,
    known: Planners,
}

fn parse_error(path: &Path, e: &toml::de::Error) -> SceneError {
    SceneError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().replace('\n', "\n  "),
    }
}

impl ExternalSet {
    /// The planners of the `--external` files given (each a regular file of at most
    /// [`super::MAX_SCENE_BYTES`] holding only `[[external]]` tables, at least one).
    pub fn load_files(files: &[PathBuf]) -> Result<ExternalSet, SceneError> {
        let mut set = ExternalSet::default();
        for path in files {
            let text = super::files::read_scene_text(path)?;
            let file: ExternalFile = toml::from_str(&text).map_err(|e| parse_error(path, &e))?;
            if file.external.is_empty() {
                return Err(invalid(
                    path,
                    "external".into(),
                    "declares no planners: an --external file holds [[external]] tables".into(),
                ));
            }
            for spec in declare(path, &file.external, &set.known)? {
                if let Some(prev) = set
                    .offered
                    .iter()
                    .find(|s| s.planner.name() == spec.planner.name())
                {
                    return Err(invalid(
                        path,
                        "external.name".into(),
                        format!(
                            "{:?} is already declared by {}",
                            spec.planner.name(),
                            prev.declared_in.display()
                        ),
                    ));
                }
                set.known.insert(spec.planner);
                set.offered.push(spec);
            }
        }
        Ok(set)
    }

    /// The planners of the `--external` files.
    pub fn offered(&self) -> &[ExternalSpec] {
        &self.offered
    }

    /// Every planner declared so far.
    pub fn known(&self) -> &Planners {
        &self.known
    }

    /// Reads the `[[external]]` tables of the scene text of `path` and registers them.
    pub(super) fn declare_scene(
        &mut self,
        text: &str,
        path: &Path,
    ) -> Result<SceneDeclarations, SceneError> {
        let d: Declarations = toml::from_str(text).map_err(|e| parse_error(path, &e))?;
        let own = declare(path, &d.external, &self.known)?;
        if let Some(s) = own.iter().find(|s| {
            self.offered
                .iter()
                .any(|o| o.planner.name() == s.planner.name())
        }) {
            return Err(invalid(
                path,
                "external.name".into(),
                format!(
                    "{:?} is also declared by --external; declare it in one place",
                    s.planner.name()
                ),
            ));
        }
        for s in &own {
            self.known.insert(s.planner);
        }
        Ok(SceneDeclarations {
            own,
            offered: self.offered.clone(),
            planners_given: d
                .experiment
                .as_ref()
                .and_then(toml::Value::as_table)
                .is_some_and(|t| t.contains_key("planners")),
        })
    }

    /// Runs `f` with every planner declared so far in scope.
    pub fn scope<R>(&self, f: impl FnOnce() -> R) -> R {
        self.known.scope(f)
    }
}

impl Scene {
    /// [`Scene::load_variants`] within a command whose external planners are `set` (the
    /// scene's own are added to it).
    pub fn load_variants_in(path: &Path, set: &mut ExternalSet) -> Result<Vec<Scene>, SceneError> {
        let text = super::files::read_scene_text(path)?;
        Scene::parse_variants_in(&text, path, set)
    }

    /// [`Scene::parse_variants`] within a command whose external planners are `set` (the
    /// scene's own `[[external]]` planners are added to it).
    pub fn parse_variants_in(
        text: &str,
        path: &Path,
        set: &mut ExternalSet,
    ) -> Result<Vec<Scene>, SceneError> {
        let raw = Self::raw(text, path, set)?;
        set.scope(|| {
            if raw.sweep.is_empty() {
                return Ok(vec![super::validate::validate(raw, path)?]);
            }
            super::sweep::expand(raw, path)
        })
    }

    /// The raw scene: its `[[external]]` tables first (registered in `set`), then the rest
    /// with their planners in scope.
    pub(super) fn raw(
        text: &str,
        path: &Path,
        set: &mut ExternalSet,
    ) -> Result<RawScene, SceneError> {
        let declared = set.declare_scene(text, path)?;
        let mut raw = set.scope(|| Self::raw_in_scope(text, path))?;
        raw.declared = declared;
        Ok(raw)
    }
}

/// The external planners the scene can run, with `[experiment] planners` completed: without
/// a list, the built-ins and the scene's own; the command's (`--external`) always join it.
pub(super) fn select(raw: &mut RawScene) -> Vec<ExternalSpec> {
    let d = std::mem::take(&mut raw.declared);
    let planners = &mut raw.experiment.planners;
    if !d.planners_given {
        planners.extend(d.own.iter().map(|s| s.planner.name().to_string()));
    }
    for s in &d.offered {
        if !planners.iter().any(|p| p == s.planner.name()) {
            planners.push(s.planner.name().to_string());
        }
    }
    d.own.into_iter().chain(d.offered).collect()
}
