//! The shipped URDF robots: forward kinematics against the `k` crate, the UR5 URDF against
//! the shipped DH UR5 scene, and the capsules against the meshes they replace.

use std::path::{Path, PathBuf};

use planfig::robot::urdf::{UrdfRequest, UrdfRobot, load};
use planfig::robot::{Arm, Iso, V3};
use planfig::scene::Scene;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// (URDF, SRDF, base link, tip link) of each shipped robot.
const ROBOTS: [(&str, &str, &str, &str); 2] = [
    (
        "scenes/robots/ur5/ur5.urdf",
        "scenes/robots/ur5/ur5.srdf",
        "base_link",
        "tool0",
    ),
    (
        "scenes/robots/panda/panda.urdf",
        "scenes/robots/panda/panda.srdf",
        "panda_link0",
        "panda_hand_tcp",
    ),
];

fn robot(i: usize) -> UrdfRobot {
    let (urdf, srdf, base, tip) = ROBOTS[i];
    load(&UrdfRequest {
        urdf: root().join(urdf),
        base_link: base.into(),
        tip_link: tip.into(),
        srdf: Some(root().join(srdf)),
        link_padding: 0.0,
    })
    .unwrap_or_else(|e| panic!("{urdf}: {e}"))
}

fn random_q(arm: &Arm, rng: &mut ChaCha8Rng) -> Vec<f64> {
    arm.joints
        .iter()
        .map(|j| rng.random_range(j.min..=j.max))
        .collect()
}

/// `k`'s frame of `link` at `q` (the movable joints from the root to it, in order).
fn k_frame(urdf: &Path, link: &str, q: &[f64]) -> ([f64; 3], [[f64; 3]; 3]) {
    let chain = k::Chain::<f64>::from_urdf_file(urdf).unwrap();
    let node = chain.find_link(link).unwrap();
    let serial = k::SerialChain::from_end(node);
    serial.set_joint_positions_unchecked(q);
    let t = serial.end_transform();
    let r = t.rotation.to_rotation_matrix();
    (
        [t.translation.x, t.translation.y, t.translation.z],
        std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
    )
}

fn ours(t: &Iso) -> ([f64; 3], [[f64; 3]; 3]) {
    let r = t.rotation.matrix();
    (
        t.translation.vector.into(),
        std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
    )
}

fn gap(a: &([f64; 3], [[f64; 3]; 3]), b: &([f64; 3], [[f64; 3]; 3])) -> f64 {
    let p = (0..3).map(|i| (a.0[i] - b.0[i]).abs()).fold(0.0, f64::max);
    let r = (0..9)
        .map(|i| (a.1[i / 3][i % 3] - b.1[i / 3][i % 3]).abs())
        .fold(0.0, f64::max);
    p.max(r)
}

#[test]
fn forward_kinematics_matches_the_k_crate_on_1000_configurations_of_each_robot() {
    for (i, (urdf, _, _, tip)) in ROBOTS.iter().enumerate() {
        let arm = robot(i).arm;
        let path = root().join(urdf);
        let chain = k::Chain::<f64>::from_urdf_file(&path).unwrap();
        let serial = k::SerialChain::from_end(chain.find_link(tip).unwrap());
        assert_eq!(serial.dof(), arm.dof(), "{urdf}");
        let mut rng = ChaCha8Rng::seed_from_u64(20);
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            let q = random_q(&arm, &mut rng);
            serial.set_joint_positions_unchecked(&q);
            let t = serial.end_transform();
            let r = t.rotation.to_rotation_matrix();
            let theirs = (
                [t.translation.x, t.translation.y, t.translation.z],
                std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
            );
            worst = worst.max(gap(&ours(&arm.pose(&q).tool), &theirs));
        }
        assert!(worst < 1e-9, "{urdf}: tool frames differ by {worst:e}");
        // Control: a configuration off by 1e-6 rad in the last joint is told apart.
        let q = random_q(&arm, &mut rng);
        let mut off = q.clone();
        *off.last_mut().unwrap() += 1e-6;
        let theirs = k_frame(&path, tip, &off);
        assert!(gap(&ours(&arm.pose(&q).tool), &theirs) > 1e-8, "{urdf}");
    }
}

#[test]
fn the_ur5_urdf_and_the_dh_ur5_scene_give_the_same_tool_frame() {
    // Frames compared: the DH arm's T_6 (its base frame is the world's, millimetres) and the
    // URDF's tool0 expressed in its "base" frame (base_link turned by π about z, the UR
    // controller's base frame), metres × 1000. Same joint angles: ur_description's frames
    // are the DH frames (its default_kinematics.yaml rounds π/2 to 1.570796327, hence
    // 1e-6 mm).
    let scene = Scene::load(&root().join("scenes/arm-ur5-table.toml")).unwrap();
    let dh = scene.robot.as_ref().unwrap().arm();
    let urdf = robot(0).arm;
    let base = Iso::rotation(V3::new(0.0, 0.0, std::f64::consts::PI));
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let q = random_q(&dh, &mut rng);
        let a = dh.pose(&q).tool;
        let mut b = base.inverse() * urdf.pose(&q).tool;
        b.translation.vector *= 1000.0;
        let (pa, ra) = ours(&a);
        let (pb, rb) = ours(&b);
        let p = (0..3).map(|i| (pa[i] - pb[i]).abs()).fold(0.0, f64::max);
        let r = (0..9)
            .map(|i| (ra[i / 3][i % 3] - rb[i / 3][i % 3]).abs())
            .fold(0.0, f64::max);
        worst = worst.max(p).max(r * 1000.0);
    }
    assert!(
        worst < 1e-5,
        "tool frames differ by {worst:e} (mm, or mrad·m)"
    );
    // Control: without the base frame's turn they differ by the arm's reach.
    let q = random_q(&dh, &mut rng);
    let raw = urdf.end_effector(&q) * 1000.0;
    assert!((raw - dh.end_effector(&q)).norm() > 100.0);
}

#[test]
fn every_collision_element_is_approximated_by_a_capsule_at_least_its_volume() {
    for (i, spec) in ROBOTS.iter().enumerate() {
        let r = robot(i);
        let meshes = r
            .approximations
            .iter()
            .filter(|a| a.shape.ends_with("mesh"));
        assert!(
            meshes.clone().count() >= 7,
            "{}: {:?}",
            spec.0,
            r.approximations
        );
        for a in &r.approximations {
            // A capsule encloses its shape: never smaller, and not absurdly larger.
            assert!(a.capsule_volume >= a.shape_volume * (1.0 - 1e-9), "{a:?}");
            assert!(a.capsule_volume < a.shape_volume * 20.0 + 1e-4, "{a:?}");
        }
    }
}
