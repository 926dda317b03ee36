//! Figure identities: which scene, which planner or comparison. They travel with the
//! rendered bytes to the report and the manifest, so no layer recovers them from file
//! names.

use super::model::Figure;
use crate::planner::PlannerId;
use crate::scene::sweep::file_stem;

/// What a figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FigureKind {
    /// One planner's figure run: tree, raw path, pruned nodes, smoothed path.
    Planner(PlannerId),
    /// Every planner's smoothed path of its figure run.
    Compare,
    /// A 2-joint arm's configuration space: C-obstacles, tree and paths over (q1, q2).
    CSpace(PlannerId),
    /// The animation of one planner's figure run (`animations/<scene>-<planner>.png`).
    Animation(PlannerId),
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
    pub fn planner(&self) -> Option<PlannerId> {
        match self.kind {
            FigureKind::Planner(p) | FigureKind::CSpace(p) | FigureKind::Animation(p) => Some(p),
            FigureKind::Compare => None,
        }
    }

    /// The file stem: `<scene>-<planner>` (a still or an animation),
    /// `<scene>-<planner>-cspace` or `<scene>-compare` (a sweep variant's name as a safe
    /// file stem).
    pub fn stem(&self) -> String {
        match self.kind {
            FigureKind::Planner(p) | FigureKind::Animation(p) => {
                format!("{}-{}", file_stem(&self.scene), p.name())
            }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::limits::longest_file_name;

    /// No figure file name is longer than the longest one `check` counts.
    #[test]
    fn figure_names_fit_the_longest_name_check_counts() {
        let scene = "s@k=1e-250,step=12.5".to_string();
        let longest = longest_file_name(
            &file_stem(&scene),
            PlannerId::builtins().iter().map(|p| p.name()),
        );
        for p in PlannerId::builtins() {
            for kind in [
                FigureKind::Planner(p),
                FigureKind::Compare,
                FigureKind::CSpace(p),
                FigureKind::Animation(p),
            ] {
                let stem = FigureId {
                    scene: scene.clone(),
                    kind,
                }
                .stem();
                for ext in ["png", "svg", "pdf"] {
                    let name = format!("{stem}.{ext}");
                    assert!(
                        name.len() <= longest.len(),
                        "{name} is longer than {longest}"
                    );
                }
            }
        }
        // The cspace figure of the longest planner name is the longest: the check is exact.
        assert!(longest.ends_with("-cspace.png"), "{longest}");
    }
}
