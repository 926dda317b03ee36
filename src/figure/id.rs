//! Figure identities: which scene, which planner or comparison. They travel with the
//! rendered bytes to the report and the manifest, so no layer recovers them from file
//! names.

use super::model::Figure;
use crate::planner::PlannerKind;
use crate::scene::sweep::file_stem;

/// What a figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FigureKind {
    /// One planner's figure run: tree, raw path, pruned nodes, smoothed path.
    Planner(PlannerKind),
    /// Every planner's smoothed path of its figure run.
    Compare,
    /// A 2-joint arm's configuration space: C-obstacles, tree and paths over (q1, q2).
    CSpace(PlannerKind),
}

/// Which figure of which scene.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FigureId {
    /// Scene name.
    pub scene: String,
    /// What it shows.
    pub kind: FigureKind,
}

impl FigureId {
    /// The planner shown, for single-planner figures.
    pub fn planner(&self) -> Option<PlannerKind> {
        match self.kind {
            FigureKind::Planner(p) | FigureKind::CSpace(p) => Some(p),
            FigureKind::Compare => None,
        }
    }

    /// The file stem: `<scene>-<planner>`, `<scene>-<planner>-cspace` or `<scene>-compare`
    /// (a sweep variant's name as a safe file stem).
    pub fn stem(&self) -> String {
        match self.kind {
            FigureKind::Planner(p) => format!("{}-{}", file_stem(&self.scene), p.name()),
            FigureKind::Compare => format!("{}-compare", file_stem(&self.scene)),
            FigureKind::CSpace(p) => format!("{}-{}-cspace", file_stem(&self.scene), p.name()),
        }
    }
}

/// A built figure with its identity.
#[derive(Debug, Clone)]
pub struct BuiltFigure {
    /// Which figure it is.
    pub id: FigureId,
    /// The display list.
    pub figure: Figure,
}
