//! The planning space of a scene, whatever its kind: a point robot's world in 2D or 3D, or
//! the joint space of an arm of 2 to 7 joints. Built once per scene and shared by the runs.

use crate::geometry::World;
use crate::robot::ArmSpace;
use crate::scene::Scene;

/// A scene's [`crate::geometry::Space`], with its state dimension in the type.
pub enum AnySpace {
    /// A 2D point robot.
    D2(World<2>),
    /// A 3D point robot.
    D3(World<3>),
    /// An arm of 2 joints.
    A2(ArmSpace<2>),
    /// 3 joints.
    A3(ArmSpace<3>),
    /// 4 joints.
    A4(ArmSpace<4>),
    /// 5 joints.
    A5(ArmSpace<5>),
    /// 6 joints.
    A6(ArmSpace<6>),
    /// 7 joints.
    A7(ArmSpace<7>),
}

impl AnySpace {
    /// The space of a validated scene.
    pub fn of(scene: &Scene) -> AnySpace {
        match (scene.robot.as_ref().map(|r| r.dof()), scene.dim) {
            (None, 2) => AnySpace::D2(scene.world::<2>()),
            (None, _) => AnySpace::D3(scene.world::<3>()),
            (Some(2), _) => AnySpace::A2(scene.arm_space::<2>()),
            (Some(3), _) => AnySpace::A3(scene.arm_space::<3>()),
            (Some(4), _) => AnySpace::A4(scene.arm_space::<4>()),
            (Some(5), _) => AnySpace::A5(scene.arm_space::<5>()),
            (Some(6), _) => AnySpace::A6(scene.arm_space::<6>()),
            (Some(n), _) => {
                assert_eq!(n, 7, "joint count validated");
                AnySpace::A7(scene.arm_space::<7>())
            }
        }
    }
}

/// Evaluates `$body` with `$s` bound to the concrete space inside an [`AnySpace`].
#[macro_export]
macro_rules! with_space {
    ($any:expr, $s:ident => $body:expr) => {
        match $any {
            $crate::experiment::spaces::AnySpace::D2($s) => $body,
            $crate::experiment::spaces::AnySpace::D3($s) => $body,
            $crate::experiment::spaces::AnySpace::A2($s) => $body,
            $crate::experiment::spaces::AnySpace::A3($s) => $body,
            $crate::experiment::spaces::AnySpace::A4($s) => $body,
            $crate::experiment::spaces::AnySpace::A5($s) => $body,
            $crate::experiment::spaces::AnySpace::A6($s) => $body,
            $crate::experiment::spaces::AnySpace::A7($s) => $body,
        }
    };
}
