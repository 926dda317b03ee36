//! Robot arms: serial kinematic chains whose links carry capsules, their forward kinematics,
//! and the joint space planners search ([`ArmSpace`]: valid configurations, motions
//! certified by conservative advancement).
//!
//! An [`Arm`] is a chain of bodies `B_0 … B_n` joined by `n` actuated joints (revolute or
//! prismatic; a URDF's fixed joints are folded into the bodies they join when the chain is
//! built, [`urdf`]). Joint `k` sits at the fixed transform `origin_k` in body `B_k`'s frame
//! and moves body `B_(k+1)`: a revolute joint turns it by `q_k` about the unit `axis_k`, a
//! prismatic one slides it by `q_k` along it. So the frame of `B_(k+1)` is
//! `F_(k+1) = F_k · origin_k · motion_k(q_k)` with `F_0 = base`. Each body carries capsules
//! (segments grown by a radius) in its own frame; the tool frame is the fixed transform
//! `tool` in `B_n`'s frame and the end effector is its origin.
//!
//! A DH arm ([`dh`]) is one such chain: joint `k`'s axis is the z axis of its frame,
//! `origin_k = Tz(d_(k−1)) · Tx(a_(k−1)) · Rx(α_(k−1)) · Rz(offset_k)` and the tool is
//! `Tz(d_n) · Tx(a_n) · Rx(α_n)`, which is the standard (distal) product
//! `T_i = T_(i−1) · Rz(q_i + offset_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)`.

pub mod capsule;
pub mod dh;
mod kinematics;
pub mod space;
pub mod urdf;

use nalgebra::{IsometryMatrix3, Vector3};
use smallvec::SmallVec;

pub use dh::DhJoint;
pub use space::{ArmSpace, Collision};

/// A vector in the (3D) workspace.
pub type V3 = Vector3<f64>;
/// A rigid transform (rotation matrix and translation).
pub type Iso = IsometryMatrix3<f64>;

/// Most actuated joints an arm may have.
pub const MAX_JOINTS: usize = 7;
/// Fewest actuated joints an arm may have.
pub const MIN_JOINTS: usize = 2;
/// Most capsules an arm may have, all bodies together.
pub const MAX_CAPSULES: usize = 32;

/// How a joint moves the body after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Turns it by `q` radians about the axis (URDF `revolute` and `continuous`).
    Revolute,
    /// Slides it by `q` (workspace units) along the axis.
    Prismatic,
}

/// One actuated joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name (a URDF joint's name; `joint k` for a DH arm).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The joint frame in the frame of the body before it, at `q = 0`.
    pub origin: Iso,
    /// Unit axis in the joint frame.
    pub axis: V3,
    /// Lower limit (radians or workspace units).
    pub min: f64,
    /// Upper limit.
    pub max: f64,
}

/// A segment `a`–`b` grown by `radius`, in the frame of the body that carries it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    /// Segment start.
    pub a: V3,
    /// Segment end.
    pub b: V3,
    /// Radius.
    pub radius: f64,
}

/// A rigid body of the chain and its capsules.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Its name in messages (a URDF link's name; the link index for a DH arm).
    pub name: String,
    /// Its capsules, in its frame.
    pub capsules: Vec<Capsule>,
}

/// A serial chain of capsule bodies (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    /// The world frame of body `B_0` (only a translation for the scenes' arms).
    pub base: Iso,
    /// The actuated joints, base to tip.
    pub joints: Vec<Joint>,
    /// The bodies `B_0 … B_n` (one more than the joints).
    pub bodies: Vec<Body>,
    /// The tool frame in the frame of `B_n`; the end effector is its origin.
    pub tool: Iso,
    /// Pairs of capsules (indices in [`Arm::capsules`] order, lower first) never checked
    /// against each other (an SRDF's `<disable_collisions>`).
    pub disabled: Vec<(usize, usize)>,
}

/// One capsule of a configuration, in the workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Segment start.
    pub a: V3,
    /// Segment end.
    pub b: V3,
    /// Capsule radius.
    pub radius: f64,
    /// Index of the body that carries it: joints `0 … body − 1` move it.
    pub body: usize,
}

/// The capsule pieces of a configuration.
pub type Pieces = SmallVec<[Piece; 2 * MAX_JOINTS]>;

/// A configuration's joint frames and capsule pieces, filled in place by
/// [`Arm::pose_into`] so that the collision checks' hot loops move no vectors.
#[derive(Debug, Clone)]
pub struct Pose {
    /// The origin of each joint frame, in the workspace: joint `k`'s axis passes through
    /// `origins[k]`.
    pub origins: SmallVec<[V3; MAX_JOINTS]>,
    /// Each joint's unit axis in the workspace.
    pub axes: SmallVec<[V3; MAX_JOINTS]>,
    /// The capsule pieces, body by body.
    pub pieces: Pieces,
    /// The tool frame in the workspace.
    pub tool: Iso,
}

impl Default for Pose {
    fn default() -> Self {
        Pose {
            origins: SmallVec::new(),
            axes: SmallVec::new(),
            pieces: Pieces::new(),
            tool: Iso::identity(),
        }
    }
}
