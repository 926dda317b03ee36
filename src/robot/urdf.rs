//! Arms from URDF files (parsed with `urdf-rs`): the serial chain from `base_link` to
//! `tip_link` becomes an [`Arm`], each link's collision geometry capsules in its body's frame.
//!
//! - Joints on the chain: `revolute` and `prismatic` with their `<limit>`, `continuous` with
//!   [−π, π]; `fixed` joints join the links on both sides into one body. A revolute or
//!   prismatic joint without `<limit>` is refused, as are `floating` and `planar` ones.
//! - Links off the chain (a gripper's fingers, frames like `tool0`) ride on the body of their
//!   nearest chain ancestor, their own joints held at 0 (or the limit nearest to 0).
//! - Collision geometry ([`fit`]): a sphere and a capsule are exact; a cylinder, a box and an
//!   STL mesh (binary or ASCII) become the least-volume capsule found that encloses them
//!   (conservative); other meshes (DAE, OBJ) are refused. Every capsule is grown by the
//!   padding. Each approximation is listed with its volumes ([`Approximation`]).
//! - Self-collision: bodies at least two joints apart, less the link pairs of an SRDF's
//!   `<disable_collisions>` ([`srdf`]).
//! - File names: relative to the URDF's folder; `package://NAME/PATH` is `PATH` under the
//!   nearest enclosing folder named `NAME`; `file://PATH` is `PATH`. Files are read as the
//!   scenes read theirs: regular files only, at most [`MAX_ROBOT_FILE_BYTES`].

pub mod fit;
mod load;
pub mod sane;
pub mod srdf;

use std::path::PathBuf;

pub use load::load;

use super::Arm;
use crate::fsutil::InputError;

/// Largest URDF, SRDF or mesh file read, in bytes (64 MiB, as for scene and map files).
pub const MAX_ROBOT_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Why a robot description cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum UrdfError {
    /// A file that cannot be read (not a regular file, too large, missing).
    #[error("{0}")]
    File(InputError),
    /// A file whose content is wrong: the element and what is wrong with it.
    #[error("{}: {element}: {problem}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The element, e.g. `joint "elbow"` or `link "hand" collision[1] mesh`.
        element: String,
        /// What is wrong.
        problem: String,
    },
}

/// A link shape replaced by an enclosing capsule.
#[derive(Debug, Clone, PartialEq)]
pub struct Approximation {
    /// The link.
    pub link: String,
    /// Its collision element, e.g. `collision[0] box`.
    pub shape: String,
    /// The shape's volume (a mesh's enclosed volume; 0 for an open mesh), in cubic URDF
    /// units.
    pub shape_volume: f64,
    /// The capsule's volume (padding included).
    pub capsule_volume: f64,
}

/// A robot read from a URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfRobot {
    /// The chain, with `B_0` at the world origin (the scene moves it).
    pub arm: Arm,
    /// The shapes replaced by enclosing capsules.
    pub approximations: Vec<Approximation>,
}

/// What to read: the URDF, the chain's end links, an optional SRDF and the padding.
#[derive(Debug, Clone)]
pub struct UrdfRequest {
    /// The URDF file.
    pub urdf: PathBuf,
    /// The chain's first link.
    pub base_link: String,
    /// The chain's last link: the end effector is its frame's origin.
    pub tip_link: String,
    /// An SRDF whose `<disable_collisions>` pairs are not checked.
    pub srdf: Option<PathBuf>,
    /// Added to every capsule's radius (URDF units, metres).
    pub link_padding: f64,
}
