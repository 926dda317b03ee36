//! `[robot] urdf = ...` scenes through the binary: a small URDF of each kind of joint and
//! shape loads and checks; each bad URDF is exit 2 with a message naming the file and the
//! element (a missing link, a loop, a tip not below the base, an unreadable mesh, a DAE
//! mesh, a joint without limits), and the SRDF's pairs and the padding take effect.

mod common;

use std::path::{Path, PathBuf};

use common::{planfig, s};
use planfig::scene::Scene;

/// Two revolute joints and a slider; a sphere, a box, a cylinder and an ASCII STL mesh.
const URDF: &str = r#"<?xml version="1.0"?>
<robot name="probe">
  <link name="base"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.03" length="0.3"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.04 0.04"/></geometry></collision></link>
  <link name="slide"><collision><geometry><mesh filename="meshes/tip.stl"/></geometry></collision></link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="extend" type="prismatic">
    <parent link="fore"/><child link="slide"/><origin xyz="0.2 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="slide"/><child link="tool"/><origin xyz="0.05 0 0"/>
  </joint>
</robot>
"#;

const STL: &str = "solid tip
facet normal 0 0 1
outer loop
vertex 0 -0.02 -0.02
vertex 0.05 0.02 -0.02
vertex 0.05 -0.02 0.02
endloop
endfacet
facet normal 0 0 1
outer loop
vertex 0 0.02 0.02
vertex 0.05 0.02 -0.02
vertex 0 -0.02 -0.02
endloop
endfacet
endsolid tip
";

const SCENE: &str = r#"
name = "probe"
units = "m"
dim = 3
bounds = { min = [-1.0, -1.0, -0.5], max = [1.0, 1.0, 1.0] }
start = [0.0, 0.5, 0.0]
goal = [1.0, -0.5, 0.1]
[[obstacle]]
shape = "sphere"
center = [0.6, 0.0, 0.6]
radius = 0.1
[robot]
base = [0.0, 0.0, 0.0]
urdf = "robot/probe.urdf"
base_link = "base"
tip_link = "tool"
[experiment]
runs = 2
planners = ["rrt-connect"]
"#;

fn setup(urdf: &str, scene: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("robot");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("probe.urdf"), urdf).unwrap();
    std::fs::write(dir.join("meshes/tip.stl"), STL).unwrap();
    let p = tmp.path().join("probe.toml");
    std::fs::write(&p, scene).unwrap();
    (tmp, p)
}

fn check(p: &Path) -> (Option<i32>, String) {
    let out = planfig(&["check", s(p)]);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_urdf_of_every_joint_and_shape_loads_and_plans() {
    let (tmp, p) = setup(URDF, SCENE);
    let (code, err) = check(&p);
    assert_eq!(code, Some(0), "{err}");
    let scene = Scene::load(&p).unwrap();
    let robot = scene.robot.as_ref().unwrap();
    assert_eq!(robot.dof(), 3);
    // The continuous elbow gets [−π, π]; the slider its limits.
    let lim = robot.limits();
    assert_eq!(lim[1], (-std::f64::consts::PI, std::f64::consts::PI));
    assert_eq!(lim[2], (0.0, 0.1));
    let model = robot.model.as_ref().unwrap();
    let mut shapes: Vec<String> = model
        .approximations
        .iter()
        .map(|a| format!("{} {}", a.link, a.shape))
        .collect();
    shapes.sort();
    assert_eq!(
        shapes,
        [
            "fore collision[0] box",
            "slide collision[0] mesh",
            "upper collision[0] cylinder"
        ]
    );
    // The end effector: the tool frame 0.05 past the slider, at q = 0 straight up then out.
    let e = robot.arm().end_effector(&[0.0, 0.0, 0.0]);
    assert!(
        (e - planfig::robot::V3::new(0.25, 0.0, 0.4)).norm() < 1e-12,
        "{e:?}"
    );
    // It plans (and the run writes results).
    let out = tmp.path().join("out");
    let run = planfig(&["run", s(&p), "--out", s(&out)]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // The report lists the approximated links with their volumes: the upper arm's cylinder
    // (r 0.03, 0.3 long: 0.848 L) in an enclosing capsule, at most the 0.961 L of the one of
    // the same radius over the same length.
    let results = out.join("results.json");
    let report = planfig(&["report", "--results", s(&results), "--formats", "svg"]);
    assert!(
        report.status.success(),
        "{}",
        String::from_utf8_lossy(&report.stderr)
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("3 collision shape(s)"),
        "no robot model table"
    );
    let row = "<tr><td><code>upper</code></td><td>collision[0] cylinder</td><td>0.85</td><td>";
    let at = html.find(row).expect("no upper-arm row") + row.len();
    let capsule: f64 = html[at..].split('<').next().unwrap().parse().unwrap();
    assert!((0.848..=0.962).contains(&capsule), "capsule {capsule} L");
}

#[test]
fn bad_urdfs_are_exit_2_naming_the_file_and_the_element() {
    let cases: Vec<(String, String, &str)> = vec![
        (
            URDF.replace(r#"<child link="fore"/>"#, r#"<child link="forearm"/>"#),
            SCENE.into(),
            r#"joint "elbow": its child link "forearm" is not defined"#,
        ),
        (
            URDF.into(),
            SCENE.replace(r#"tip_link = "tool""#, r#"tip_link = "gripper""#),
            r#"link "gripper": is not defined (robot.tip_link)"#,
        ),
        (
            URDF.replace(
                "</robot>",
                r#"<joint name="back" type="fixed"><parent link="slide"/><child link="upper"/></joint></robot>"#,
            ),
            SCENE.into(),
            r#"joint "back": link "upper" already has the parent joint "shoulder": a loop"#,
        ),
        (
            URDF.into(),
            SCENE
                .replace(r#"base_link = "base""#, r#"base_link = "fore""#)
                .replace(r#"tip_link = "tool""#, r#"tip_link = "upper""#),
            r#"link "upper": tip_link is not below base_link "fore""#,
        ),
        (
            URDF.replace("meshes/tip.stl", "meshes/gone.stl"),
            SCENE.into(),
            r#"link "slide" collision[0] mesh: cannot read"#,
        ),
        (
            URDF.replace("meshes/tip.stl", "meshes/tip.dae"),
            SCENE.into(),
            r#"link "slide" collision[0] mesh: "meshes/tip.dae": COLLADA (.dae) meshes are not read"#,
        ),
        (
            URDF.replace(
                r#"<limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>"#,
                "",
            ),
            SCENE.into(),
            r#"joint "shoulder": has no <limit lower=... upper=...>"#,
        ),
        (
            URDF.replace("<robot", "<rabbit"),
            SCENE.into(),
            "robot: not a readable URDF",
        ),
        (
            URDF.into(),
            SCENE.replace(r#"units = "m""#, r#"units = "mm""#),
            r#"units: a URDF robot is in metres"#,
        ),
        (
            URDF.into(),
            SCENE.replace("goal = [1.0, -0.5, 0.1]", "goal = [1.0, -0.5, 0.5]"),
            "goal[2]: 0.5 is outside joint 2 (extend)'s limits [0, 0.1]",
        ),
    ];
    for (urdf, scene, says) in cases {
        let (_tmp, p) = setup(&urdf, &scene);
        let (code, err) = check(&p);
        assert_eq!(code, Some(2), "{says}: {err}");
        let file = if says.starts_with("units") || says.starts_with("goal") {
            "probe.toml"
        } else {
            "probe.urdf"
        };
        assert!(
            err.contains(file) && err.contains(says),
            "expected {file} and {says:?} in {err}"
        );
    }
    // A mesh file that is not STL inside: named with the file.
    let (_tmp, p) = setup(URDF, SCENE);
    std::fs::write(
        p.parent().unwrap().join("robot/meshes/tip.stl"),
        "solid x\nfacet oops",
    )
    .unwrap();
    let (code, err) = check(&p);
    assert_eq!(code, Some(2));
    assert!(err.contains("tip.stl is not a readable STL file"), "{err}");
}

#[test]
fn srdf_pairs_are_skipped_and_padding_grows_the_capsules() {
    // At q = (0, π/2, 0) the forearm hangs down along the upper arm, and the slider's mesh
    // (two joints from the upper arm) overlaps it: a self-collision, unless an SRDF
    // disables that pair.
    let folded = SCENE.replace("start = [0.0, 0.5, 0.0]", "start = [0.0, 1.5707963, 0.0]");
    let (_t, p) = setup(URDF, &folded);
    let (code, err) = check(&p);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("link upper touches link slide (self-collision)"),
        "{err}"
    );
    let srdf = r#"<robot name="probe"><disable_collisions link1="slide" link2="upper" reason="Never"/></robot>"#;
    let with = folded.replace(
        "tip_link = \"tool\"",
        "tip_link = \"tool\"\nsrdf = \"robot/probe.srdf\"",
    );
    let (_t2, p2) = setup(URDF, &with);
    std::fs::write(p2.parent().unwrap().join("robot/probe.srdf"), srdf).unwrap();
    let (code, err) = check(&p2);
    assert_eq!(code, Some(0), "{err}\n{with}");
    // A padding that reaches the obstacle from the start pose is a collision.
    let padded = SCENE.replace(
        "tip_link = \"tool\"",
        "tip_link = \"tool\"\nlink_padding = 0.5",
    );
    let (_t3, p3) = setup(URDF, &padded);
    let (code, err) = check(&p3);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("collides"), "{err}");
}

/// Hostile URDFs: each is exit 2 naming the file, the element and the problem, never a panic
/// (101) or a stack-overflow abort (134). On 38e5b7f the deep file aborted, the huge box and
/// mesh scale panicked, the NaN origin was blamed on the start pose, the second joint of the
/// same name and a NaN off-chain axis passed, and ±200 rad limits passed `check` but made the
/// results file unreadable for `report`.
#[test]
fn hostile_urdfs_are_exit_2_never_a_panic() {
    let lim = r#"<limit lower="-1.5" upper="1.5""#;
    let deep = |n: usize| {
        let body = format!("{}{}", "<a>".repeat(n), "</a>".repeat(n));
        URDF.replace(
            r#"<link name="tool"/>"#,
            &format!(r#"<link name="tool">{body}</link>"#),
        )
    };
    let off = r#"<link name="tool"/><link name="f"/><joint name="fj" type="prismatic"><parent link="slide"/><child link="f"/><axis xyz="nan 0 1"/><limit lower="1" upper="2" effort="1" velocity="1"/></joint>"#;
    let cases = [
        (deep(30_000), r#"<a>: at line 7, column 315: elements nest 101 deep, at most 100"#),
        (
            URDF.replace(r#"size="0.2 0.04 0.04""#, r#"size="1e300 1e300 1e300""#),
            r#"link "fore" collision[0] box: sizes must be finite, within ±1e12 m, got [1e300, 1e300, 1e300]"#,
        ),
        (
            URDF.replace(r#"filename="meshes/tip.stl""#, r#"filename="meshes/tip.stl" scale="1e200 1 1""#),
            r#"link "slide" collision[0] mesh: scale must be finite, within ±1e12 m, got [1e200, 1, 1]"#,
        ),
        (
            URDF.replace(r#"<origin xyz="0 0 0.1"/>"#, r#"<origin xyz="nan 0 0.1"/>"#),
            r#"joint "shoulder": <origin xyz>: must be finite, within ±1e12 m, got [NaN, 0, 0.1]"#,
        ),
        (
            URDF.replace(r#"<origin xyz="0 0 0.15"/>"#, r#"<origin xyz="0 0 0.15" rpy="inf 0 0"/>"#),
            r#"link "upper" collision[0] origin: <origin rpy>: must be finite, got [inf, 0, 0]"#,
        ),
        (
            URDF.replace("</robot>", r#"<link name="x"/><joint name="shoulder" type="fixed"><parent link="tool"/><child link="x"/></joint></robot>"#),
            r#"joint "shoulder": is defined twice"#,
        ),
        (URDF.replace(r#"<link name="tool"/>"#, off), r#"joint "fj": <axis xyz>: must be finite, got [NaN, 0, 1]"#),
        (
            URDF.replace(lim, r#"<limit lower="nan" upper="1.5""#),
            r#"joint "shoulder": <limit>: lower and upper must be finite, got NaN and 1.5"#,
        ),
        (
            URDF.replace(lim, r#"<limit lower="-200" upper="200""#),
            r#"joint "shoulder": <limit> [-200, 200] reaches beyond ±100.5310"#,
        ),
    ];
    for (urdf, says) in cases {
        let (_tmp, p) = setup(&urdf, SCENE);
        let (code, err) = check(&p);
        assert_eq!(code, Some(2), "{says}: {err}");
        assert!(
            err.contains("probe.urdf") && err.contains(says),
            "expected {says:?} in {err}"
        );
    }
    // Neighbours that load: 90 levels of an element planfig ignores, limits of ±100 rad, and
    // an axis of huge (or tiny) components, which is the unit y axis, not a zero vector.
    for urdf in [
        deep(90),
        URDF.replace(lim, r#"<limit lower="-100" upper="100""#),
        URDF.replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 1e300 0"/>"#),
        URDF.replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 1e-200 0"/>"#),
    ] {
        let (_tmp, p) = setup(&urdf, SCENE);
        let (code, err) = check(&p);
        assert_eq!(code, Some(0), "{err}");
        let scene = Scene::load(&p).unwrap();
        let arm = scene.robot.as_ref().unwrap().arm();
        assert_eq!(arm.joints[0].axis, planfig::robot::V3::y(), "{urdf}");
    }
}
