//! Figures: a backend-neutral description ([`model`]) built from scenes and runs
//! ([`build`]; arms in [`arm`]), with the 2D optimum as a dashed line ([`mod@reference`]).

pub mod animation;
pub mod arm;
pub mod build;
pub mod id;
mod layout;
pub mod model;
mod obstacles;
pub mod raster;
pub mod reference;
pub mod solid;

pub use build::{FigureOptions, scene_figure_set, scene_figures};
pub use id::{BuiltFigure, FigureId, FigureKind};
pub use model::{Figure, Item, View};
