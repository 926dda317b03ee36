//! Figures: a backend-neutral description ([`model`]) built from scenes and runs
//! ([`build`]).

pub mod build;
pub mod model;

pub use build::{FigureOptions, scene_figures};
pub use model::{Figure, Item, View};
