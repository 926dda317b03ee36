//! Planner Arena databases (SQLite, as `ompl_benchmark_statistics.py` writes them), read as
//! a stream (see [`super`]).
//!
//! Experiments come in `id` order; an experiment's planners in the order of their first
//! run (the order of the log the script read); runs in `id` order, each with its rows of
//! the `progress` table (by `time`), which one query joined to the runs and ordered by run
//! streams beside them.

use std::collections::BTreeSet;
use std::path::Path;

use rusqlite::types::ValueRef;
use rusqlite::{Connection, OpenFlags, OptionalExtension};

use super::{EnumType, Experiment, Planner, Property, PropertyType, Run, Sink, Value};
use crate::import::{ImportError, Location};

mod tables;
use tables::{planners_of, read_enums, read_experiment, read_planner};

/// The tables every Planner Arena database has.
pub const TABLES: [&str; 3] = ["experiments", "plannerConfigs", "runs"];

/// Columns of `experiments` that are not experiment properties.
const EXPERIMENT_COLUMNS: [&str; 12] = [
    "id",
    "name",
    "totaltime",
    "timelimit",
    "memorylimit",
    "runcount",
    "version",
    "hostname",
    "cpuinfo",
    "date",
    "seed",
    "setup",
];

/// An SQL identifier, quoted.
fn quote(name: &str) -> String {
    format!("\"{}\"", name.replace('"', "\"\""))
}

struct Db<'p> {
    path: &'p Path,
    conn: Connection,
}

impl Db<'_> {
    fn error(&self, location: Location, problem: impl Into<String>) -> ImportError {
        ImportError::at(self.path, location, problem)
    }

    fn sql(&self, location: Location) -> impl Fn(rusqlite::Error) -> ImportError + '_ {
        move |e| self.error(location.clone(), format!("cannot read the database: {e}"))
    }

    /// The tables of the database.
    fn tables(&self) -> Result<BTreeSet<String>, ImportError> {
        let at = self.sql(Location::File);
        let mut st = self
            .conn
            .prepare("SELECT name FROM sqlite_master WHERE type = 'table'")
            .map_err(&at)?;
        let names = st
            .query_map([], |r| r.get::<_, String>(0))
            .map_err(&at)?
            .collect::<Result<BTreeSet<_>, _>>()
            .map_err(&at)?;
        Ok(names)
    }

    /// The columns of a table with their declared types.
    fn columns(&self, table: &'static str) -> Result<Vec<(String, String)>, ImportError> {
        let at = self.sql(Location::Table(table));
        let mut st = self
            .conn
            .prepare(&format!("PRAGMA table_info({})", quote(table)))
            .map_err(&at)?;
        let cols = st
            .query_map([], |r| Ok((r.get::<_, String>(1)?, r.get::<_, String>(2)?)))
            .map_err(&at)?
            .collect::<Result<Vec<_>, _>>()
            .map_err(&at)?;
        Ok(cols)
    }

    /// The columns of a table, except `skip`, as properties.
    fn properties(&self, table: &'static str, skip: &[&str]) -> Result<Vec<Property>, ImportError> {
        self.columns(table)?
            .into_iter()
            .filter(|(name, _)| !skip.contains(&name.as_str()))
            .map(|(name, ty)| {
                let t = PropertyType::parse(&ty).ok_or_else(|| {
                    self.error(
                        Location::Table(table),
                        format!(
                            "column {name} has the unknown type {ty:?} (known: BOOLEAN, \
                             INTEGER, REAL, ENUM, TEXT)"
                        ),
                    )
                })?;
                Ok(Property { name, ty: t })
            })
            .collect()
    }
}

/// A progress row: its run id and values.
type ProgressRow = (i64, Vec<Option<Value>>);

/// A stored value as a property of type `ty`.
fn value(v: ValueRef<'_>, p: &Property) -> Result<Option<Value>, String> {
    let bad = |what: &str| {
        format!(
            "column {}: {what} where {} {} is expected",
            p.name,
            if p.ty == PropertyType::Integer {
                "an"
            } else {
                "a"
            },
            p.ty.name()
        )
    };
    let v = match (v, p.ty) {
        (ValueRef::Null, _) => None,
        (ValueRef::Text(t), ty) => {
            let t = String::from_utf8_lossy(t);
            ty.value(&t)
                .map_err(|m| format!("column {}: {m}", p.name))?
        }
        (ValueRef::Blob(_), _) => return Err(bad("binary data")),
        (ValueRef::Integer(i), PropertyType::Boolean) => match i {
            0 | 1 => Some(Value::Bool(i == 1)),
            _ => return Err(bad(&format!("{i}"))),
        },
        (ValueRef::Integer(i), PropertyType::Integer | PropertyType::Enum) => Some(Value::Int(i)),
        (ValueRef::Integer(i), PropertyType::Real) => Some(Value::Real(i as f64)),
        (ValueRef::Integer(i), PropertyType::Text) => Some(Value::Text(i.to_string())),
        (ValueRef::Real(x), PropertyType::Real) => x.is_finite().then_some(Value::Real(x)),
        (ValueRef::Real(x), PropertyType::Text) => Some(Value::Text(x.to_string())),
        (ValueRef::Real(x), ty) => match Value::Real(x).as_i64() {
            Some(i) if ty != PropertyType::Boolean => Some(Value::Int(i)),
            Some(i @ (0 | 1)) => Some(Value::Bool(i == 1)),
            _ => return Err(bad(&format!("{x}"))),
        },
    };
    Ok(v)
}

/// Reads the database at `path` into `sink`.
pub fn read(path: &Path, sink: &mut dyn Sink) -> Result<(), ImportError> {
    // A regular file only (opening a FIFO would block).
    crate::fsutil::open_regular(path, u64::MAX - 1)?;
    let conn = Connection::open_with_flags(
        path,
        OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(|e| ImportError::at(path, Location::File, format!("cannot open: {e}")))?;
    let db = Db { path, conn };
    let tables = db.tables()?;
    let missing: Vec<&str> = TABLES
        .iter()
        .copied()
        .filter(|t| !tables.contains(*t))
        .collect();
    if missing.len() == TABLES.len() {
        return Err(db.error(
            Location::File,
            "an SQLite database with none of Planner Arena's tables (experiments, \
             plannerConfigs, runs): not a Planner Arena database",
        ));
    }
    if let Some(t) = missing.first() {
        return Err(db.error(
            Location::File,
            format!(
                "no table {t}: a Planner Arena database has the tables experiments, \
                 plannerConfigs and runs"
            ),
        ));
    }
    let enums = if tables.contains("enums") {
        read_enums(&db)?
    } else {
        Vec::new()
    };
    let exp_columns = db.columns("experiments")?;
    for c in ["id", "name"] {
        if !exp_columns.iter().any(|(n, _)| n == c) {
            return Err(db.error(Location::Table("experiments"), format!("no column {c}")));
        }
    }
    let props = db.properties("runs", &["id", "experimentid", "plannerid"])?;
    let progress = if tables.contains("progress") {
        db.properties("progress", &["runid"])?
    } else {
        Vec::new()
    };
    let ids: Vec<i64> = {
        let at = db.sql(Location::Table("experiments"));
        let mut st = db
            .conn
            .prepare("SELECT id FROM experiments ORDER BY id")
            .map_err(&at)?;
        st.query_map([], |r| r.get(0))
            .map_err(&at)?
            .collect::<Result<_, _>>()
            .map_err(&at)?
    };
    if ids.is_empty() {
        return Err(db.error(Location::Table("experiments"), "no experiments"));
    }
    // A run of no experiment would be left out without a word.
    let orphan: Option<(i64, Option<i64>)> = db
        .conn
        .query_row(
            "SELECT id, experimentid FROM runs WHERE experimentid IS NULL OR experimentid \
             NOT IN (SELECT id FROM experiments) ORDER BY id LIMIT 1",
            [],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )
        .optional()
        .map_err(db.sql(Location::Table("runs")))?;
    if let Some((id, e)) = orphan {
        let problem = match e {
            Some(e) => format!("experimentid {e}, which experiments does not hold"),
            None => "a run without an experimentid".to_string(),
        };
        return Err(db.error(Location::Row { table: "runs", id }, problem));
    }
    for id in ids {
        let mut e = read_experiment(&db, id, &exp_columns)?;
        e.enums = enums.clone();
        sink.experiment(&e).map_err(|m| {
            db.error(
                Location::Row {
                    table: "experiments",
                    id,
                },
                m,
            )
        })?;
        for planner in planners_of(&db, id)? {
            read_planner(&db, id, planner, &props, &progress, sink)?;
        }
    }
    Ok(())
}
