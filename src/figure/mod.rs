//! Figures: a backend-neutral description ([`model`]) built from scenes and runs
//! ([`build`]).

pub mod build;
pub mod id;
pub mod model;

pub use build::{FigureOptions, scene_figure_set, scene_figures};
pub use id::{BuiltFigure, FigureId, FigureKind};
pub use model::{Figure, Item, View};
