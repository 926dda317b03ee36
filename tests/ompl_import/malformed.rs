//! Malformed logs and databases: each is refused with a message naming the file and the line
//! (or table and row), never read in part.

use std::path::{Path, PathBuf};

use planfig::import::ompl::{self, Experiment, Planner, Run, Sink};

use super::fixtures;

/// Accepts everything.
struct Accept;

impl Sink for Accept {
    fn experiment(&mut self, _: &Experiment) -> Result<(), String> {
        Ok(())
    }
    fn planner(&mut self, _: &Planner) -> Result<(), String> {
        Ok(())
    }
    fn run(&mut self, _: Run<'_>) -> Result<(), String> {
        Ok(())
    }
}

fn open_log() -> String {
    std::fs::read_to_string(fixtures().join("circles2d.open.log")).unwrap()
}

/// The 1-based number of the first line that is `line` (or, for `line` ending in `=`, that
/// starts with it).
fn line_of(text: &str, line: &str) -> usize {
    1 + text
        .lines()
        .position(|l| match line.strip_suffix('=') {
            Some(prefix) => l.starts_with(prefix),
            None => l == line,
        })
        .unwrap_or_else(|| panic!("no line {line:?}"))
}

/// Replaces the first line that is `old` (see [`line_of`]) by `new`.
fn replace_line(text: &str, old: &str, new: &str) -> String {
    let n = line_of(text, old) - 1;
    let mut lines: Vec<&str> = text.lines().collect();
    lines[n] = new;
    lines.join("\n") + "\n"
}

/// Writes `text` as a log and returns the error reading it gives.
fn error_of(dir: &Path, name: &str, text: &str) -> (PathBuf, String) {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let e = ompl::read(&path, &mut Accept).expect_err(name).to_string();
    (path, e)
}

/// The error names the file and the line, and says `what`.
fn assert_error(dir: &Path, name: &str, text: &str, line: usize, what: &str) {
    let (path, e) = error_of(dir, name, text);
    let head = format!("{}: line {line}: ", path.display());
    assert!(
        e.starts_with(&head),
        "{name}: {e:?} should start with {head:?}"
    );
    assert!(e.contains(what), "{name}: {e:?} should say {what:?}");
}

#[test]
fn the_unchanged_fixture_is_read() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("ok.log");
    std::fs::write(&path, open_log()).unwrap();
    ompl::read(&path, &mut Accept).unwrap();
}

#[test]
fn truncated_logs_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = open_log();
    let total = text.lines().count();
    // In the middle of the third run line of the first planner.
    let third = line_of(&text, "10 runs") + 3;
    let lines: Vec<&str> = text.lines().collect();
    let cut = lines[..third - 1].join("\n") + "\n" + &lines[third - 1][..10];
    assert_error(
        tmp.path(),
        "mid-run.log",
        &cut,
        third + 1,
        "ends early (truncated?)",
    );
    // After the first planner block: the second is missing.
    let end = 1 + lines.iter().position(|l| *l == ".").unwrap();
    let cut = lines[..end].join("\n") + "\n";
    assert_error(
        tmp.path(),
        "block.log",
        &cut,
        end + 1,
        "planner block 2 of the 3",
    );
    // Within the preamble.
    let cut = lines[..3].join("\n") + "\n";
    assert_error(tmp.path(), "preamble.log", &cut, 4, "ends early");
    // Without the final ".".
    let cut = lines[..total - 1].join("\n") + "\n";
    assert_error(tmp.path(), "end.log", &cut, total, "ends early");
    // The last run line cut before its final "; " is no run line.
    let last_run = line_of(&text, "10 runs") + 10;
    let mut l = lines.clone();
    let short = l[last_run - 1].trim_end().trim_end_matches(';').to_string();
    l[last_run - 1] = &short;
    assert_error(
        tmp.path(),
        "semicolon.log",
        &(l.join("\n") + "\n"),
        last_run,
        "must end with",
    );
}

#[test]
fn wrong_count_lines_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = open_log();
    let runs = line_of(&text, "10 runs");
    // One run too many: the block's "." is taken for a run, and the next planner's name
    // for the end of the block.
    let t = replace_line(&text, "10 runs", "11 runs");
    assert_error(
        tmp.path(),
        "eleven.log",
        &t,
        runs + 12,
        "is its run count right?",
    );
    // One too few: the tenth run line is found where the block should end.
    let t = replace_line(&text, "10 runs", "9 runs");
    assert_error(tmp.path(), "nine.log", &t, runs + 10, "expected \".\"");
    let t = replace_line(&text, "10 runs", "ten runs");
    assert_error(
        tmp.path(),
        "ten.log",
        &t,
        runs,
        "expected \"N runs\", found \"ten runs\"",
    );
    // One property too few: the last property is read where the run count should be.
    let props = line_of(&text, "23 properties for each run");
    let t = replace_line(
        &text,
        "23 properties for each run",
        "22 properties for each run",
    );
    assert_error(
        tmp.path(),
        "props.log",
        &t,
        props + 23,
        "expected \"N runs\"",
    );
    // One property too many: the run count is read as a property.
    let t = replace_line(
        &text,
        "23 properties for each run",
        "24 properties for each run",
    );
    assert_error(
        tmp.path(),
        "props2.log",
        &t,
        props + 24,
        "is the property count right?",
    );
    let t = replace_line(&text, "3 planners", "three planners");
    assert_error(
        tmp.path(),
        "planners.log",
        &t,
        line_of(&text, "3 planners"),
        "N planners",
    );
}

#[test]
fn a_run_line_with_a_missing_value_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = open_log();
    let first = line_of(&text, "10 runs") + 1;
    let lines: Vec<&str> = text.lines().collect();
    let short = lines[first - 1].split_once("; ").unwrap().1.to_string();
    let mut l = lines.clone();
    l[first - 1] = &short;
    assert_error(
        tmp.path(),
        "values.log",
        &(l.join("\n") + "\n"),
        first,
        "a run line with 22 values, but the block declares 23 properties",
    );
}

#[test]
fn non_numeric_values_and_unknown_types_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = open_log();
    let first = line_of(&text, "10 runs") + 1;
    let lines: Vec<&str> = text.lines().collect();
    let mut fields: Vec<&str> = lines[first - 1].split("; ").collect();
    let n = fields.len();
    fields[n - 3] = "fast";
    let bad = fields.join("; ");
    let mut l = lines.clone();
    l[first - 1] = &bad;
    assert_error(
        tmp.path(),
        "time.log",
        &(l.join("\n") + "\n"),
        first,
        "property time: \"fast\" is not a number",
    );
    let t = replace_line(&text, "time REAL", "time SECONDS");
    assert_error(
        tmp.path(),
        "type.log",
        &t,
        line_of(&text, "time REAL"),
        "unknown type \"SECONDS\"",
    );
    let t = replace_line(&text, "obstacles INTEGER =", "obstacles INTEGER = two");
    assert_error(
        tmp.path(),
        "exp.log",
        &t,
        line_of(&text, "obstacles INTEGER ="),
        "\"two\" is not an integer",
    );
    // A progress sample with a value too few.
    let prog = line_of(&text, "3 progress properties for each run") + 5;
    let sample = lines[prog - 1].replacen(",", "", 1);
    let mut l = lines.clone();
    l[prog - 1] = &sample;
    assert_error(
        tmp.path(),
        "progress.log",
        &(l.join("\n") + "\n"),
        prog,
        "progress sample 0 has 2 values",
    );
}

#[test]
fn a_missing_planner_block_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = open_log();
    let total = text.lines().count();
    let t = replace_line(&text, "3 planners", "4 planners");
    assert_error(
        tmp.path(),
        "four.log",
        &t,
        total + 1,
        "planner block 4 of the 4",
    );
    let t = replace_line(&text, "3 planners", "2 planners");
    let third = line_of(&text, "geometric_RRTstar");
    assert_error(
        tmp.path(),
        "two.log",
        &t,
        third,
        "after the last of the 2 planner blocks",
    );
}

#[test]
fn files_that_are_no_log_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    assert_error(
        tmp.path(),
        "scene.log",
        "name = \"x\"\ndim = 2\n",
        1,
        "expected \"Experiment NAME\"",
    );
    let (_, e) = error_of(tmp.path(), "empty.log", "");
    assert!(e.contains("line 1: the file ends early"), "{e}");
    let e = ompl::read(&tmp.path().join("missing.log"), &mut Accept)
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.log: cannot read"), "{e}");
    let e = ompl::read(tmp.path(), &mut Accept).unwrap_err().to_string();
    assert!(e.contains("a directory, not a regular file"), "{e}");
}

/// A copy of the fixture database changed by `sql`.
fn changed_db(dir: &Path, name: &str, sql: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::copy(fixtures().join("fixtures.db"), &path).unwrap();
    let c = rusqlite::Connection::open(&path).unwrap();
    c.execute_batch(sql).unwrap();
    path
}

fn db_error(path: &Path) -> String {
    ompl::read(path, &mut Accept).unwrap_err().to_string()
}

#[test]
fn malformed_databases_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path();
    let text = p.join("text.db");
    std::fs::write(&text, open_log()).unwrap();
    let e = db_error(&text);
    assert!(
        e.starts_with(&format!("{}: not an SQLite database", text.display())),
        "{e}"
    );

    let other = p.join("other.db");
    rusqlite::Connection::open(&other)
        .unwrap()
        .execute_batch("CREATE TABLE foo (x INTEGER); INSERT INTO foo VALUES (1);")
        .unwrap();
    let e = db_error(&other);
    assert!(e.contains("none of Planner Arena's tables"), "{e}");
    assert!(e.starts_with(&other.display().to_string()), "{e}");

    let e = db_error(&changed_db(
        p,
        "noruns.db",
        "DROP TABLE progress; DROP TABLE runs;",
    ));
    assert!(e.contains("no table runs"), "{e}");

    let e = db_error(&changed_db(
        p,
        "time.db",
        "UPDATE runs SET time = 'fast' WHERE id = 3;",
    ));
    assert!(
        e.contains("table runs, id 3: column time: \"fast\" is not a number"),
        "{e}"
    );
    let e = db_error(&changed_db(p, "empty.db", "DELETE FROM experiments;"));
    assert!(e.contains("table experiments: no experiments"), "{e}");

    // A broken database: the SQLite header, then garbage.
    let broken = p.join("broken.db");
    let mut bytes = b"SQLite format 3\0".to_vec();
    bytes.extend(std::iter::repeat_n(0xA5u8, 4096));
    std::fs::write(&broken, bytes).unwrap();
    let e = db_error(&broken);
    assert!(e.starts_with(&broken.display().to_string()), "{e}");
}
