//! `planfig import-ompl` through the binary: the results folder from OMPL's own logs and
//! database matches OMPL's numbers, `report` rebuilds it, bad input exits 2 leaving `--out`
//! as it was, and `export-ompl` followed by `import-ompl` gives back the same summaries.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

use super::common::{ok, planfig, s};
use super::{fixture_logs, fixtures, from_sql, median};

fn summaries(dir: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    serde_json::from_str::<Value>(&text)
        .unwrap()
        .as_array()
        .unwrap()
        .clone()
}

/// The summaries by (scene, planner).
fn by_key(v: &[Value]) -> BTreeMap<(String, String), Value> {
    v.iter()
        .map(|x| {
            let k = (
                x["scene"].as_str().unwrap().to_string(),
                x["planner"].as_str().unwrap().to_string(),
            );
            (k, x.clone())
        })
        .collect()
}

#[test]
fn imported_logs_and_database_match_what_ompls_script_stored() {
    let tmp = tempfile::tempdir().unwrap();
    let logs = fixture_logs(&fixtures());
    let a = tmp.path().join("from-logs");
    ok(&planfig(&[
        "import-ompl",
        s(&logs[0]),
        s(&logs[1]),
        "--out",
        s(&a),
    ]));
    let b = tmp.path().join("from-db");
    let db = fixtures().join("fixtures.db");
    ok(&planfig(&["import-ompl", s(&db), "--out", s(&b)]));
    for f in [
        "results.json",
        "runs.jsonl",
        "runs.csv",
        "summary.csv",
        "summary.json",
        "report.html",
        "manifest.json",
    ] {
        assert!(a.join(f).is_file(), "{f}");
    }
    let html = std::fs::read_to_string(a.join("report.html")).unwrap();
    assert!(
        html.contains("No figures:"),
        "the report says why there are no figures"
    );
    let from_logs = by_key(&summaries(&a));
    let sql = from_sql(&db);
    assert_eq!(from_logs.len(), sql.len());
    for c in &sql {
        let scene = planfig::import::ompl::names::scene_name(&c.experiment);
        let planner = planfig::import::ompl::names::planner_name(&c.planner);
        let s = &from_logs[&(scene.clone(), planner.clone())];
        assert_eq!(s["runs"].as_u64(), Some(c.runs), "{scene} {planner}");
        assert_eq!(
            s["successes"].as_u64(),
            Some(c.successes),
            "{scene} {planner}"
        );
        assert_eq!(
            s["metrics"]["plan_time_s"]["median"].as_f64(),
            Some(median(&c.times)),
            "{scene} {planner}: the median of time"
        );
    }
    // The database's experiment names are the logs' (no blanks): the same summaries.
    assert_eq!(by_key(&summaries(&b)), from_logs);
    // `report` rebuilds the folder from results.json.
    let o = planfig(&[
        "report",
        "--results",
        s(&a.join("results.json")),
        "--renderer",
        "plotters",
    ]);
    ok(&o);
    let results: Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("results.json")).unwrap()).unwrap();
    let src = &results["metadata"]["source"];
    assert_eq!(src["ompl_version"], "OMPL 2.0.1");
    assert!(
        src["machine"].is_string() && src["date"].is_string(),
        "{src}"
    );
    // OMPL's RRT is not planfig's.
    let rrt: Vec<&Value> = results["planners"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["name"] == "rrt")
        .collect();
    assert_eq!(rrt.len(), 1, "{rrt:?}");
    assert_eq!(rrt[0]["label"], "RRT");
    assert_eq!(rrt[0]["source"], "external");
}

#[test]
fn bad_input_exits_2_and_leaves_the_output_folder_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "earlier").unwrap();
    let text = std::fs::read_to_string(fixtures().join("circles2d.open.log")).unwrap();
    let bad = tmp.path().join("bad.log");
    // The first planner block says 9 runs before its ten run lines.
    std::fs::write(&bad, text.replacen("\n10 runs\n", "\n9 runs\n", 1)).unwrap();
    let good = fixtures().join("circles2d.walled-in.log");
    let o = planfig(&["import-ompl", s(&good), s(&bad), "--out", s(&out)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&format!("{}: line ", bad.display())), "{err}");
    let names: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["keep.txt"], "the folder is as it was");
    let o = planfig(&["import-ompl", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "a FILE is required");
}

/// A negative or huge time or length is refused by property and line. On 38e5b7f a negative
/// time or length was imported as data, and a time and simplification time of 1e308 (summing
/// to infinity) ended in an error about an unreadable run record in the staging folder.
#[test]
fn times_and_lengths_outside_their_range_are_refused_by_property() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixtures().join("circles2d.open.log")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // The first run line of the first planner block (23 properties: time is the 22nd,
    // simplification time the 8th, solution length the 17th).
    let at = lines.iter().position(|l| *l == "10 runs").unwrap() + 1;
    let edit = |edits: &[(usize, &str)]| {
        let mut fields: Vec<&str> = lines[at].split("; ").collect();
        for &(i, v) in edits {
            fields[i] = v;
        }
        let mut l = lines.clone();
        let run = fields.join("; ");
        l[at] = &run;
        l.join("\n") + "\n"
    };
    let bad = tmp.path().join("bad.log");
    for (edits, says) in [
        (vec![(21, "-5")], "property time: -5 is outside [0, 1e9]"),
        (
            vec![(21, "1e308"), (7, "1e308")],
            "property time: 1e308 is outside [0, 1e9]",
        ),
        (
            vec![(7, "-0.5")],
            "property simplification_time: -0.5 is outside [0, 1e9]",
        ),
        (
            vec![(16, "-12")],
            "property solution_length: -12 is outside [0, 1e12]",
        ),
        (
            vec![(11, "1e300")],
            "property simplified_solution_length: 1e300 is outside [0, 1e12]",
        ),
    ] {
        std::fs::write(&bad, edit(&edits)).unwrap();
        let o = planfig(&["import-ompl", s(&bad), "--out", s(&tmp.path().join("out"))]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{says}: {err}");
        let head = format!("{}: line {}: {says}", bad.display(), at + 1);
        assert!(err.contains(&head), "expected {head:?} in {err}");
    }
    // The ends of the ranges are read.
    std::fs::write(&bad, edit(&[(21, "1e9"), (7, "0"), (16, "1e12")])).unwrap();
    ok(&planfig(&[
        "import-ompl",
        s(&bad),
        "--out",
        s(&tmp.path().join("out")),
    ]));
}

/// A database run whose experiment is not in `experiments` is refused by row (38e5b7f left it
/// out without a word); a database without the optional `progress` table is read (38e5b7f
/// refused it: "no such table: progress").
#[test]
fn database_runs_of_no_experiment_are_refused_and_progress_is_optional() {
    let tmp = tempfile::tempdir().unwrap();
    let changed = |name: &str, sql: &str| {
        let path = tmp.path().join(name);
        std::fs::copy(fixtures().join("fixtures.db"), &path).unwrap();
        let c = rusqlite::Connection::open(&path).unwrap();
        c.execute_batch(sql).unwrap();
        path
    };
    let out = tmp.path().join("out");
    let orphan = changed(
        "orphan.db",
        "PRAGMA foreign_keys = OFF; UPDATE runs SET experimentid = 999 WHERE id = 4;",
    );
    let o = planfig(&["import-ompl", s(&orphan), "--out", s(&out)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let says = format!(
        "{}: table runs, id 4: experimentid 999, which experiments does not hold",
        orphan.display()
    );
    assert!(err.contains(&says), "expected {says:?} in {err}");
    let bare = changed(
        "bare.db",
        "DROP VIEW IF EXISTS bestPlannerConfigsPerExperiment; \
         DROP VIEW IF EXISTS bestPlannerConfigs; DROP TABLE progress;",
    );
    ok(&planfig(&["import-ompl", s(&bare), "--out", s(&out)]));
    let full = tmp.path().join("full");
    ok(&planfig(&[
        "import-ompl",
        s(&fixtures().join("fixtures.db")),
        "--out",
        s(&full),
    ]));
    // The same runs and times; only the cost traces (progress) are gone.
    let strip = |d: &Path| -> Vec<(String, String, f64)> {
        summaries(d)
            .iter()
            .map(|v| {
                let t = &v["metrics"]["time_s"]["median"];
                (
                    v["scene"].to_string(),
                    v["planner"].to_string(),
                    t.as_f64().unwrap(),
                )
            })
            .collect()
    };
    assert_eq!(strip(&out), strip(&full));
}

const SCENE: &str = r#"
name = "trip"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 15.0]
goal = [80.0, 80.0]

[[obstacle]]
shape = "circle"
center = [45.0, 45.0]
radius = 15.0

[planner]
budget_iterations = 300
max_iterations = 400

[experiment]
runs = 6
planners = ["rrt", "rrt-connect", "rrt-star"]
"#;

/// Every number of every summary, by path, except the reference (which comes from the
/// scene's geometry: a log does not carry it).
fn numbers(v: &Value, path: String, out: &mut BTreeMap<String, Value>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if !["planner", "reference_length", "reference_exact"].contains(&k.as_str()) {
                    numbers(x, format!("{path}.{k}"), out);
                }
            }
        }
        other => {
            out.insert(path, other.clone());
        }
    }
}

#[test]
fn export_then_import_gives_back_the_same_summaries() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("trip.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let run = tmp.path().join("run");
    ok(&planfig(&["run", s(&scene), "--out", s(&run)]));
    let ompl = tmp.path().join("ompl");
    ok(&planfig(&[
        "export-ompl",
        s(&run.join("results.json")),
        "--out",
        s(&ompl),
    ]));
    let imp = tmp.path().join("imp");
    ok(&planfig(&[
        "import-ompl",
        s(&ompl.join("trip.log")),
        "--out",
        s(&imp),
    ]));
    let original = by_key(&summaries(&run));
    let back = by_key(&summaries(&imp));
    let renamed = [
        ("rrt", "rrt"),
        ("rrt-connect", "rrtconnect"),
        ("rrt-star", "rrtstar"),
    ];
    assert_eq!(back.len(), renamed.len());
    for (from, to) in renamed {
        let a = &original[&("trip".to_string(), from.to_string())];
        let b = &back[&("trip".to_string(), to.to_string())];
        let (mut na, mut nb) = (BTreeMap::new(), BTreeMap::new());
        numbers(a, String::new(), &mut na);
        numbers(b, String::new(), &mut nb);
        assert!(na.len() > 60, "every metric's statistics: {}", na.len());
        assert_eq!(na, nb, "{from} → {to}");
    }
    // A control: the comparison sees a changed number.
    let mut a = BTreeMap::new();
    let mut changed = original[&("trip".to_string(), "rrt".to_string())].clone();
    changed["metrics"]["time_s"]["median"] = Value::from(1.5);
    numbers(&changed, String::new(), &mut a);
    let mut b = BTreeMap::new();
    numbers(
        &back[&("trip".to_string(), "rrt".to_string())],
        String::new(),
        &mut b,
    );
    assert_ne!(a, b);
}
