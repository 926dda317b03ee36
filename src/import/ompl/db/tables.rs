//! The tables of a Planner Arena database read one by one: the enums, an experiment's
//! row and properties, its planners and their runs with their progress rows.

use super::*;

pub(super) fn read_enums(db: &Db<'_>) -> Result<Vec<EnumType>, ImportError> {
    let at = db.sql(Location::Table("enums"));
    let mut st = db
        .conn
        .prepare("SELECT name, value, description FROM enums ORDER BY name, value")
        .map_err(&at)?;
    let rows = st
        .query_map([], |r| {
            Ok((
                r.get::<_, String>(0)?,
                r.get::<_, i64>(1)?,
                r.get::<_, Option<String>>(2)?,
            ))
        })
        .map_err(&at)?;
    let mut out: Vec<EnumType> = Vec::new();
    for row in rows {
        let (name, v, d) = row.map_err(&at)?;
        if out.last().is_none_or(|e| e.name != name) {
            out.push(EnumType {
                name: name.clone(),
                values: Vec::new(),
            });
        }
        let e = out.last_mut().expect("pushed above");
        let Ok(v) = usize::try_from(v) else { continue };
        if v < 1 << 16 {
            e.values.resize(e.values.len().max(v + 1), String::new());
            e.values[v] = d.unwrap_or_default();
        }
    }
    Ok(out)
}

pub(super) fn read_experiment(
    db: &Db<'_>,
    id: i64,
    columns: &[(String, String)],
) -> Result<Experiment, ImportError> {
    let at = Location::Row {
        table: "experiments",
        id,
    };
    let list: Vec<String> = columns.iter().map(|(n, _)| quote(n)).collect();
    let sql = format!("SELECT {} FROM experiments WHERE id = ?1", list.join(", "));
    let mut st = db.conn.prepare(&sql).map_err(db.sql(at.clone()))?;
    let mut rows = st.query([id]).map_err(db.sql(at.clone()))?;
    let row = rows
        .next()
        .map_err(db.sql(at.clone()))?
        .ok_or_else(|| db.error(at.clone(), "the row went away while it was read"))?;
    let mut e = Experiment::default();
    for (i, (name, ty)) in columns.iter().enumerate() {
        let v = row.get_ref(i).map_err(db.sql(at.clone()))?;
        let text = || match v {
            ValueRef::Text(t) => String::from_utf8_lossy(t).into_owned(),
            ValueRef::Integer(i) => i.to_string(),
            ValueRef::Real(x) => x.to_string(),
            _ => String::new(),
        };
        let real = || match v {
            ValueRef::Integer(i) => Some(i as f64),
            ValueRef::Real(x) => Some(x),
            ValueRef::Text(t) => String::from_utf8_lossy(t).trim().parse().ok(),
            _ => None,
        };
        match name.as_str() {
            "id" => {}
            "name" => e.name = text(),
            "version" => {
                let t = text();
                let (lib, ver) = t.trim().rsplit_once(' ').unwrap_or(("OMPL", t.trim()));
                e.library = lib.trim().to_string();
                e.version = ver.to_string();
            }
            "hostname" => e.host = text(),
            "date" => e.date = text(),
            "setup" => e.setup = text(),
            "cpuinfo" => e.cpuinfo = (!matches!(v, ValueRef::Null)).then(text),
            "seed" => e.seed = text(),
            "timelimit" => e.time_limit = real(),
            "memorylimit" => e.memory_limit = real(),
            "totaltime" => e.total_time = real(),
            "runcount" => e.run_count = real().map(|x| x as i64).filter(|n| *n >= 0),
            _ if EXPERIMENT_COLUMNS.contains(&name.as_str()) => {}
            _ => {
                let p = Property {
                    name: name.clone(),
                    ty: PropertyType::parse(ty).unwrap_or(PropertyType::Text),
                };
                let val = value(v, &p).map_err(|m| db.error(at.clone(), m))?;
                e.properties.push((p, val));
            }
        }
    }
    if e.name.trim().is_empty() {
        return Err(db.error(at, "an experiment without a name"));
    }
    Ok(e)
}

/// The planner ids of an experiment's runs, in the order of their first run.
pub(super) fn planners_of(db: &Db<'_>, experiment: i64) -> Result<Vec<i64>, ImportError> {
    let at = db.sql(Location::Table("runs"));
    let mut st = db
        .conn
        .prepare(
            "SELECT plannerid, MIN(id) AS first FROM runs WHERE experimentid = ?1 \
             GROUP BY plannerid ORDER BY first",
        )
        .map_err(&at)?;
    st.query_map([experiment], |r| r.get::<_, Option<i64>>(0))
        .map_err(&at)?
        .map(|r| {
            r.map_err(&at)?.ok_or_else(|| {
                db.error(
                    Location::Table("runs"),
                    format!("a run of experiment {experiment} without a plannerid"),
                )
            })
        })
        .collect()
}

pub(super) fn read_planner(
    db: &Db<'_>,
    experiment: i64,
    id: i64,
    props: &[Property],
    progress_props: &[Property],
    sink: &mut dyn Sink,
) -> Result<(), ImportError> {
    let cfg = Location::Row {
        table: "plannerConfigs",
        id,
    };
    let (name, settings): (String, Option<String>) = db
        .conn
        .query_row(
            "SELECT name, settings FROM plannerConfigs WHERE id = ?1",
            [id],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )
        .map_err(|e| match e {
            rusqlite::Error::QueryReturnedNoRows => db.error(
                Location::Table("runs"),
                format!(
                    "runs of experiment {experiment} name planner {id}, which plannerConfigs \
                     does not hold"
                ),
            ),
            e => db.sql(cfg.clone())(e),
        })?;
    let runs_at = db.sql(Location::Table("runs"));
    let count: i64 = db
        .conn
        .query_row(
            "SELECT COUNT(*) FROM runs WHERE experimentid = ?1 AND plannerid = ?2",
            [experiment, id],
            |r| r.get(0),
        )
        .map_err(&runs_at)?;
    let join = "FROM progress p JOIN runs r ON p.runid = r.id \
                WHERE r.experimentid = ?1 AND r.plannerid = ?2";
    let has_progress = !progress_props.is_empty()
        && db
            .conn
            .query_row(
                &format!("SELECT EXISTS (SELECT 1 {join})"),
                [experiment, id],
                |r| r.get::<_, bool>(0),
            )
            .map_err(db.sql(Location::Table("progress")))?;
    let planner = Planner {
        name,
        // The script joins the lines (each with its line break) with ";".
        settings: settings
            .unwrap_or_default()
            .split('\n')
            .map(|l| l.trim_start_matches(';'))
            .filter(|l| !l.trim().is_empty())
            .map(str::to_string)
            .collect(),
        properties: props.to_vec(),
        progress: if has_progress {
            progress_props.to_vec()
        } else {
            Vec::new()
        },
        runs: u64::try_from(count).unwrap_or(0),
    };
    sink.planner(&planner).map_err(|m| db.error(cfg, m))?;
    let cols: Vec<String> = props
        .iter()
        .map(|p| format!("r.{}", quote(&p.name)))
        .collect();
    let sql = format!(
        "SELECT r.id{}{} FROM runs r WHERE r.experimentid = ?1 AND r.plannerid = ?2 ORDER BY r.id",
        if cols.is_empty() { "" } else { ", " },
        cols.join(", ")
    );
    let mut st = db.conn.prepare(&sql).map_err(&runs_at)?;
    let mut rows = st.query([experiment, id]).map_err(&runs_at)?;
    let pcols: Vec<String> = planner
        .progress
        .iter()
        .map(|p| format!("p.{}", quote(&p.name)))
        .collect();
    let prog_at = db.sql(Location::Table("progress"));
    let psql = format!(
        "SELECT p.runid, {} {join} ORDER BY p.runid, p.time",
        if pcols.is_empty() {
            "NULL".to_string()
        } else {
            pcols.join(", ")
        }
    );
    // Without progress (or without the optional table) no progress query is made.
    let mut pst = has_progress
        .then(|| db.conn.prepare(&psql))
        .transpose()
        .map_err(&prog_at)?;
    let mut prows = pst
        .as_mut()
        .map(|st| st.query([experiment, id]))
        .transpose()
        .map_err(&prog_at)?;
    // The next progress row not yet handed out: its run id and values.
    let read_progress =
        |prows: &mut Option<rusqlite::Rows<'_>>| -> Result<Option<ProgressRow>, ImportError> {
            let Some(row) = prows
                .as_mut()
                .map(|p| p.next())
                .transpose()
                .map_err(&prog_at)?
                .flatten()
            else {
                return Ok(None);
            };
            let runid: i64 = row.get(0).map_err(&prog_at)?;
            let at = Location::Row {
                table: "progress",
                id: runid,
            };
            let vals = row_values(db, row, &planner.progress, &at)?;
            Ok(Some((runid, vals)))
        };
    let mut pending: Option<ProgressRow> = read_progress(&mut prows)?;
    let mut index = 0u64;
    let mut samples: Vec<Vec<Option<Value>>> = Vec::new();
    while let Some(row) = rows.next().map_err(&runs_at)? {
        let run_id: i64 = row.get(0).map_err(&runs_at)?;
        let at = Location::Row {
            table: "runs",
            id: run_id,
        };
        let values = row_values(db, row, props, &at)?;
        samples.clear();
        while let Some((rid, vals)) = pending.take() {
            if rid != run_id {
                pending = Some((rid, vals));
                break;
            }
            samples.push(vals);
            pending = read_progress(&mut prows)?;
        }
        sink.run(Run {
            index,
            values: &values,
            progress: &samples,
        })
        .map_err(|m| db.error(at, m))?;
        index += 1;
    }
    Ok(())
}

/// The values of columns 1.. of `row` (column 0 is its id), as the properties `props`.
fn row_values(
    db: &Db<'_>,
    row: &rusqlite::Row<'_>,
    props: &[Property],
    at: &Location,
) -> Result<Vec<Option<Value>>, ImportError> {
    props
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let v = row.get_ref(k + 1).map_err(db.sql(at.clone()))?;
            value(v, p).map_err(|m| db.error(at.clone(), m))
        })
        .collect()
}
