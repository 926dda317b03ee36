//! OMPL benchmark logs, read as a stream (see [`super`] for the rules).
//!
//! A planner block lists all its runs before their progress samples. To hand each run to
//! the sink with its samples while holding one run at a time, the reader counts its way
//! over the run lines to the progress header, then reads the run lines again through a
//! second handle on the file, in step with the progress lines.

mod lines;

use std::path::Path;

use lines::{Lines, count_line};
pub use lines::{MAX_LINE_BYTES, MAX_LOG_BYTES};

use super::{EnumType, Experiment, Planner, Property, PropertyType, Run, Sink, Value};
use crate::import::{ImportError, Location};

/// Longest setup or CPU text kept, in bytes; the rest is cut (with a note saying so).
pub const MAX_TEXT_BYTES: usize = 1 << 20;

/// Reads the log at `path` into `sink`.
pub fn read(path: &Path, sink: &mut dyn Sink) -> Result<(), ImportError> {
    let mut lines = Lines::open(path)?;
    let experiment = preamble(&mut lines)?;
    let planners = planner_count(&mut lines)?;
    sink.experiment(&experiment).map_err(|e| lines.error(e))?;
    for i in 0..planners {
        planner_block(&mut lines, &experiment, i, planners, sink)?;
    }
    while let Some(line) = lines.next()? {
        if !line.trim().is_empty() {
            return Err(lines.error(format!(
                "unexpected text after the last of the {planners} planner blocks the log \
                 names: {}",
                shorten(&line)
            )));
        }
    }
    Ok(())
}

/// A line, cut for messages.
fn shorten(line: &str) -> String {
    let cut: String = line.chars().take(80).collect();
    if cut.len() < line.len() {
        format!("{cut:?}…")
    } else {
        format!("{cut:?}")
    }
}

/// The next line, which must be `N words…`; returns N.
fn counted<T: std::str::FromStr>(
    lines: &mut Lines,
    words: &[&str],
    alt: Option<&[&str]>,
) -> Result<T, ImportError> {
    let expected = format!("\"N {}\"", words.join(" "));
    let line = lines.expect(&expected)?;
    let n = count_line(&line, words).or_else(|| alt.and_then(|a| count_line(&line, a)));
    match n {
        Some(n) => n
            .parse()
            .map_err(|_| lines.error(format!("expected {expected}, found {}", shorten(&line)))),
        None => Err(lines.error(format!("expected {expected}, found {}", shorten(&line)))),
    }
}

/// A number line `X words…` (like `10 seconds per run`).
fn number(lines: &mut Lines, words: &[&str]) -> Result<f64, ImportError> {
    let expected = format!("\"X {}\"", words.join(" "));
    let line = lines.expect(&expected)?;
    let Some(x) = count_line(&line, words) else {
        return Err(lines.error(format!("expected {expected}, found {}", shorten(&line))));
    };
    x.parse::<f64>()
        .map_err(|_| lines.error(format!("{} is not a number in {expected}", shorten(x))))
}

/// Whether the next line is `N words…`.
fn next_counts(lines: &mut Lines, words: &[&str]) -> Result<bool, ImportError> {
    Ok(lines
        .peek()?
        .is_some_and(|l| count_line(l, words).is_some()))
}

/// A `<<<|` … `|>>>` block.
fn multiline(lines: &mut Lines, what: &str) -> Result<String, ImportError> {
    let open = lines.expect(&format!("\"<<<|\" opening the {what}"))?;
    if !open.starts_with("<<<|") {
        return Err(lines.error(format!(
            "expected \"<<<|\" opening the {what}, found {}",
            shorten(&open)
        )));
    }
    let start = lines.line_no();
    let mut text = String::new();
    let mut cut = 0usize;
    loop {
        let Some(line) = lines.next()? else {
            return Err(lines.ends_early(&format!(
                "\"|>>>\" closing the {what} that line {start} opens"
            )));
        };
        if line.starts_with("|>>>") {
            break;
        }
        if text.len() + line.len() < MAX_TEXT_BYTES {
            text.push_str(&line);
            text.push('\n');
        } else {
            cut += line.len() + 1;
        }
    }
    if cut > 0 {
        text.push_str(&format!("[{cut} more bytes not kept]\n"));
    }
    Ok(text)
}

/// Everything before the planner count.
fn preamble(lines: &mut Lines) -> Result<Experiment, ImportError> {
    let mut e = Experiment {
        library: "OMPL".into(),
        version: "0.0.0".into(),
        ..Experiment::default()
    };
    if let Some(first) = lines.peek()? {
        let tokens: Vec<&str> = first.split_whitespace().collect();
        if tokens.len() >= 3 && tokens[1] == "version" {
            e.library = tokens[0].to_string();
            e.version = tokens[tokens.len() - 1].to_string();
            lines.next()?;
        }
    }
    let line = lines.expect("\"Experiment NAME\"")?;
    e.name = match line.strip_prefix("Experiment ") {
        Some(n) if !n.trim().is_empty() => n.trim().to_string(),
        _ => {
            return Err(lines.error(format!(
                "expected \"Experiment NAME\", found {}",
                shorten(&line)
            )));
        }
    };
    if next_counts(lines, &["experiment", "properties"])? {
        let n: u64 = counted(lines, &["experiment", "properties"], None)?;
        for _ in 0..n {
            let line = lines.expect("an experiment property \"NAME TYPE = VALUE\"")?;
            let Some((decl, value)) = line.split_once(" = ") else {
                return Err(lines.error(format!(
                    "expected an experiment property \"NAME TYPE = VALUE\", found {}",
                    shorten(&line)
                )));
            };
            let p = Property::parse(decl).map_err(|m| lines.error(m))?;
            let v =
                p.ty.value(value)
                    .map_err(|m| lines.error(format!("experiment property {}: {m}", p.name)))?;
            e.properties.push((p, v));
        }
    }
    let line = lines.expect("\"Running on HOST\"")?;
    e.host = match line.strip_prefix("Running on") {
        Some(h) => h.trim().to_string(),
        None => {
            return Err(lines.error(format!(
                "expected \"Running on HOST\", found {}",
                shorten(&line)
            )));
        }
    };
    let line = lines.expect("\"Starting at DATE\"")?;
    e.date = match line.strip_prefix("Starting at") {
        Some(d) => d.trim().to_string(),
        None => {
            return Err(lines.error(format!(
                "expected \"Starting at DATE\", found {}",
                shorten(&line)
            )));
        }
    };
    let goal = lines
        .peek()?
        .and_then(|l| l.strip_prefix("Goal name"))
        .map(|g| g.trim().to_string());
    if let Some(goal) = goal {
        // The older MoveIt format: a goal name instead of the setup, no CPU text, seed or
        // memory limit.
        lines.next()?;
        e.setup = goal;
        e.seed = "0".into();
        e.time_limit = Some(number(lines, &["seconds", "per", "run"])?);
    } else {
        e.setup = multiline(lines, "setup text")?;
        if lines.peek()?.is_some_and(|l| l.starts_with("<<<|")) {
            e.cpuinfo = Some(multiline(lines, "CPU information")?);
        }
        let line = lines.expect("\"SEED is the random seed\"")?;
        e.seed = match count_line(&line, &["is", "the", "random", "seed"]) {
            Some(s) => s.to_string(),
            None => {
                return Err(lines.error(format!(
                    "expected \"SEED is the random seed\", found {}",
                    shorten(&line)
                )));
            }
        };
        e.time_limit = Some(number(lines, &["seconds", "per", "run"])?);
        e.memory_limit = Some(number(lines, &["MB", "per", "run"])?);
    }
    if next_counts(lines, &["runs", "per", "planner"])? {
        e.run_count = Some(counted(lines, &["runs", "per", "planner"], None)?);
    }
    e.total_time = Some(number(
        lines,
        &["seconds", "spent", "to", "collect", "the", "data"],
    )?);
    let enum_words: [&[&str]; 2] = [&["enum", "type"], &["enum", "types"]];
    if next_counts(lines, enum_words[0])? || next_counts(lines, enum_words[1])? {
        let n: u64 = counted(lines, enum_words[0], Some(enum_words[1]))?;
        for _ in 0..n {
            let line = lines.expect("an enumeration \"NAME|VALUE|VALUE…\"")?;
            let mut parts = line.split('|');
            let name = parts.next().unwrap_or_default().trim().to_string();
            if name.is_empty() || !line.contains('|') {
                return Err(lines.error(format!(
                    "expected an enumeration \"NAME|VALUE|VALUE…\", found {}",
                    shorten(&line)
                )));
            }
            e.enums.push(EnumType {
                name,
                values: parts.map(str::to_string).collect(),
            });
        }
    }
    Ok(e)
}

/// The `P planners` line.
fn planner_count(lines: &mut Lines) -> Result<u64, ImportError> {
    counted(lines, &["planners"], None)
}

/// The values of one run line: `v; v; …; ` with one value per property.
fn run_values(line: &str, properties: &[Property]) -> Result<Vec<Option<Value>>, String> {
    let t = line.trim_end();
    if properties.is_empty() {
        return if t.is_empty() {
            Ok(Vec::new())
        } else {
            Err(format!(
                "a run line with values, but the block declares no properties: {}",
                shorten(line)
            ))
        };
    }
    let Some(body) = t.strip_suffix(';') else {
        return Err(format!(
            "a run line must end with \"; \" after its last value (truncated?): {}",
            shorten(line)
        ));
    };
    typed_values(
        body.split(';'),
        properties,
        |n| {
            format!(
                "a run line with {n} values, but the block declares {} properties",
                properties.len()
            )
        },
        "",
    )
}

/// Types each of `fields` by its property: the count must match (else `count_error` of the
/// count found), and a value that does not parse names its property after `context`.
fn typed_values<'a>(
    fields: impl Iterator<Item = &'a str>,
    properties: &[Property],
    count_error: impl FnOnce(usize) -> String,
    context: &str,
) -> Result<Vec<Option<Value>>, String> {
    let fields: Vec<&str> = fields.collect();
    if fields.len() != properties.len() {
        return Err(count_error(fields.len()));
    }
    fields
        .iter()
        .zip(properties)
        .map(|(f, p)| {
            p.ty.value(f)
                .map_err(|m| format!("{context}property {}: {m}", p.name))
        })
        .collect()
}

/// The samples of one progress line: `v,v,…,;` per sample.
fn progress_samples(
    line: &str,
    properties: &[Property],
) -> Result<Vec<Vec<Option<Value>>>, String> {
    let t = line.trim_end();
    if t.is_empty() {
        return Ok(Vec::new());
    }
    let Some(body) = t.strip_suffix(';') else {
        return Err(format!(
            "a progress line must end with \";\" after its last sample (truncated?): {}",
            shorten(line)
        ));
    };
    body.split(';')
        .enumerate()
        .map(|(k, sample)| {
            let Some(values) = sample.strip_suffix(',') else {
                return Err(format!(
                    "progress sample {k} must end with \",\": {}",
                    shorten(sample)
                ));
            };
            typed_values(
                values.split(','),
                properties,
                |n| {
                    format!(
                        "progress sample {k} has {n} values, but the block declares {} progress \
                         properties",
                        properties.len()
                    )
                },
                &format!("progress sample {k}, "),
            )
        })
        .collect()
}

/// Checks an `ENUM` value against the experiment's declaration of `status`, the one enum
/// OMPL declares (a property named like another declared enumeration uses that one).
fn check_enums(
    experiment: &Experiment,
    properties: &[Property],
    values: &[Option<Value>],
) -> Result<(), String> {
    for (p, v) in properties.iter().zip(values) {
        if let (PropertyType::Enum, Some(Value::Int(i))) = (p.ty, v)
            && experiment.enums.iter().any(|e| e.name == p.name)
            && experiment.enum_value(&p.name, *i).is_none()
        {
            return Err(format!(
                "property {}: {i} is not a value of the enumeration {} the log declares",
                p.name, p.name
            ));
        }
    }
    Ok(())
}

/// One planner block, from its name to its closing `.`.
fn planner_block(
    lines: &mut Lines,
    experiment: &Experiment,
    index: u64,
    count: u64,
    sink: &mut dyn Sink,
) -> Result<(), ImportError> {
    let missing = format!(
        "planner block {} of the {count} that the log names (a planner name)",
        index + 1
    );
    let name = lines.expect(&missing)?;
    if name.trim().is_empty() || name.trim() == "." {
        return Err(lines.error(format!("expected {missing}, found {}", shorten(&name))));
    }
    let name_line = lines.line_no();
    let mut planner = Planner {
        name: name.trim().to_string(),
        ..Planner::default()
    };
    let k: u64 = counted(lines, &["common", "properties"], None)?;
    for _ in 0..k {
        let line = lines.expect("a common property \"NAME = VALUE\"")?;
        planner.settings.push(line);
    }
    let q: u64 = counted(lines, &["properties", "for", "each", "run"], None)?;
    for k in 0..q {
        let line = lines.expect("a run property \"NAME TYPE\"")?;
        if count_line(&line, &["runs"]).is_some() {
            return Err(lines.error(format!(
                "found {} where run property {} of the {q} should be: is the property count \
                 right?",
                shorten(&line),
                k + 1
            )));
        }
        planner
            .properties
            .push(Property::parse(&line).map_err(|m| lines.error(m))?);
    }
    planner.runs = counted(lines, &["runs"], None)?;
    let runs_at = (lines.offset(), lines.line_no());
    for j in 0..planner.runs {
        if lines.next()?.is_none() {
            return Err(lines.ends_early(&format!(
                "run {} of the {} runs of planner {}",
                j + 1,
                planner.runs,
                planner.name
            )));
        }
    }
    let after = lines.expect("\".\" closing the planner block, or its progress properties")?;
    let has_progress = if after.trim() == "." {
        false
    } else if count_line(&after, &["progress", "properties", "for", "each", "run"]).is_some() {
        let g: u64 = count_line(&after, &["progress", "properties", "for", "each", "run"])
            .unwrap_or_default()
            .parse()
            .map_err(|_| lines.error(format!("not a count: {}", shorten(&after))))?;
        for _ in 0..g {
            let line = lines.expect("a progress property \"NAME TYPE\"")?;
            planner
                .progress
                .push(Property::parse(&line).map_err(|m| lines.error(m))?);
        }
        let r: u64 = counted(lines, &["runs"], None)?;
        if r != planner.runs {
            return Err(lines.error(format!(
                "the progress data names {r} runs, but planner {} has {}",
                planner.name, planner.runs
            )));
        }
        true
    } else {
        return Err(lines.error(format!(
            "expected \".\" closing the block of planner {} (or \"N progress properties for \
             each run\"), found {}: is its run count right?",
            planner.name,
            shorten(&after)
        )));
    };
    sink.planner(&planner)
        .map_err(|m| ImportError::at(lines.path(), Location::Line(name_line), m))?;
    let mut runs = Lines::open_at(lines.path(), runs_at.0, runs_at.1)?;
    for j in 0..planner.runs {
        let line = runs.expect("a run line")?;
        let values = run_values(&line, &planner.properties).map_err(|m| runs.error(m))?;
        check_enums(experiment, &planner.properties, &values).map_err(|m| runs.error(m))?;
        let progress = if has_progress {
            let line = lines.expect(&format!(
                "the progress line of run {} of planner {}",
                j + 1,
                planner.name
            ))?;
            progress_samples(&line, &planner.progress).map_err(|m| lines.error(m))?
        } else {
            Vec::new()
        };
        sink.run(Run {
            index: j,
            values: &values,
            progress: &progress,
        })
        .map_err(|m| runs.error(m))?;
    }
    if has_progress {
        let end = lines.expect("\".\" closing the planner block")?;
        if end.trim() != "." {
            return Err(lines.error(format!(
                "expected \".\" closing the block of planner {}, found {}",
                planner.name,
                shorten(&end)
            )));
        }
    }
    Ok(())
}
