//! planfig's scenes, planners and run records from a stream of OMPL experiments (the
//! [`Sink`] behind `planfig import-ompl`).

use std::collections::BTreeMap;

use super::mapping::{self, Dialect, RunContext};
use super::{Experiment, Planner, Property, PropertyType, Run, Sink, Value, names};
use crate::experiment::RunRecord;
use crate::experiment::metadata::{Source, SourceExperiment, SourcePlanner};
use crate::planner::{PlannerId, PlannerParams, Stopping};
use crate::scene::limits::MAX_NAME_CHARS;
use crate::scene::{ExperimentParams, FigureParams, ImportedScene, Scene};

/// Collects scenes and the source description, and hands every run record to `out`.
pub struct Importer<'a> {
    /// The input being read (as given) and its format.
    file: String,
    format: &'static str,
    scenes: Vec<Scene>,
    source: Vec<SourceExperiment>,
    taken: Vec<u32>,
    /// The planners declared so far, by name (the same OMPL planner in two experiments is
    /// one planner).
    declared: BTreeMap<String, PlannerId>,
    current: Option<Current>,
    out: &'a mut dyn FnMut(RunRecord) -> anyhow::Result<()>,
}

struct Current {
    experiment: Experiment,
    dialect: Dialect,
    scene: String,
    seed: u64,
    planner: Option<(PlannerId, Vec<Property>, Vec<Property>)>,
}

fn json(p: &Property, v: &Option<Value>) -> serde_json::Value {
    match v {
        None => serde_json::Value::Null,
        Some(Value::Bool(b)) => (*b).into(),
        Some(Value::Int(i)) => (*i).into(),
        Some(Value::Real(x)) => (*x).into(),
        Some(Value::Text(t)) if p.ty == PropertyType::Text => t.clone().into(),
        Some(Value::Text(t)) => t.clone().into(),
    }
}

impl<'a> Importer<'a> {
    /// An importer handing its records to `out`.
    pub fn new(out: &'a mut dyn FnMut(RunRecord) -> anyhow::Result<()>) -> Importer<'a> {
        Importer {
            file: String::new(),
            format: "ompl-log",
            scenes: Vec::new(),
            source: Vec::new(),
            taken: Vec::new(),
            declared: BTreeMap::new(),
            current: None,
            out,
        }
    }

    /// The next input file (as given) and whether it is a database.
    pub fn set_file(&mut self, file: &str, database: bool) {
        self.file = file.to_string();
        self.format = if database {
            "planner-arena-db"
        } else {
            "ompl-log"
        };
    }

    /// The scenes and the source description of everything read.
    pub fn finish(self) -> (Vec<Scene>, Option<Source>) {
        let source = self.source.first().map(|first| Source {
            machine: first.machine.clone(),
            ompl_version: format!("{} {}", first.library, first.version),
            date: first.date.clone(),
            experiments: self.source.clone(),
        });
        (self.scenes, source)
    }
}

impl Sink for Importer<'_> {
    fn experiment(&mut self, e: &Experiment) -> Result<(), String> {
        let scene = names::scene_name(&e.name);
        if scene.is_empty() {
            return Err(format!(
                "experiment {:?} has no letter or digit to make a scene name of",
                e.name
            ));
        }
        if scene.chars().count() > MAX_NAME_CHARS {
            return Err(format!(
                "experiment {:?}: its scene name {scene:?} is longer than {MAX_NAME_CHARS} \
                 characters",
                e.name
            ));
        }
        if let Some(other) = self.source.iter().find(|s| s.scene == scene) {
            return Err(format!(
                "experiment {:?} maps to scene {scene:?}, like experiment {:?} of {}: \
                 give the experiments different names",
                e.name, other.experiment, other.file
            ));
        }
        let dialect = Dialect::of(e);
        let prop = |name: &str| {
            e.properties
                .iter()
                .find(|(p, _)| p.name == name)
                .and_then(|(_, v)| v.as_ref())
        };
        let planfig = dialect == Dialect::Planfig;
        let straight_line = prop("straight_line")
            .and_then(Value::as_f64)
            .filter(|_| planfig);
        let units = match prop("units") {
            Some(Value::Text(u)) if planfig => u.clone(),
            _ => String::new(),
        };
        self.scenes.push(Scene {
            name: scene.clone(),
            title: e.name.clone(),
            units,
            dim: 0,
            bounds_min: Vec::new(),
            bounds_max: Vec::new(),
            start: Vec::new(),
            goal: Vec::new(),
            obstacles: Vec::new(),
            planner: PlannerParams::default(),
            // The planners are named by the records and `planners` (a name here would be
            // taken for a built-in's).
            experiment: ExperimentParams {
                runs: e.run_count.and_then(|n| u32::try_from(n).ok()).unwrap_or(0),
                seed: e.seed.trim().parse().unwrap_or(0),
                planners: Vec::new(),
                runs_by_planner: BTreeMap::new(),
                baseline: None,
            },
            paper: None,
            figure: FigureParams::default(),
            map: None,
            robot: None,
            sweep: None,
            imported: Some(ImportedScene {
                format: self.format.to_string(),
                file: self.file.clone(),
                experiment: e.name.clone(),
                straight_line,
            }),
            external: Vec::new(),
            source: Default::default(),
        });
        self.source.push(SourceExperiment {
            file: self.file.clone(),
            format: self.format.to_string(),
            experiment: e.name.clone(),
            scene: scene.clone(),
            library: e.library.clone(),
            version: e.version.clone(),
            machine: e.host.clone(),
            cpuinfo: e.cpuinfo.clone(),
            date: e.date.clone(),
            seed: e.seed.clone(),
            time_limit_s: e.time_limit,
            memory_limit_mb: e.memory_limit,
            run_count: e.run_count,
            total_time_s: e.total_time,
            setup: e.setup.clone(),
            properties: e
                .properties
                .iter()
                .map(|(p, v)| (p.name.clone(), json(p, v)))
                .collect(),
            planners: Vec::new(),
        });
        self.current = Some(Current {
            experiment: e.clone(),
            dialect,
            seed: e.seed.trim().parse().unwrap_or(0),
            scene,
            planner: None,
        });
        Ok(())
    }

    fn planner(&mut self, p: &Planner) -> Result<(), String> {
        let cur = self
            .current
            .as_mut()
            .ok_or("a planner block outside an experiment")?;
        let name = names::planner_name(&p.name);
        if name.is_empty() || !crate::scene::valid_name(&name) {
            return Err(format!(
                "planner {:?} has no letter or digit to make a planner name of",
                p.name
            ));
        }
        let src = self.source.last_mut().ok_or("no experiment")?;
        if let Some(other) = src.planners.iter().find(|q| q.name == name) {
            return Err(format!(
                "planners {:?} and {:?} of experiment {:?} both map to planner name {name:?}",
                other.ompl_name, p.name, src.experiment
            ));
        }
        let anytime = p.progress.iter().any(|q| q.name == "best_cost");
        let stopping = if anytime {
            Stopping::Anytime
        } else {
            Stopping::FirstSolution
        };
        let label = names::ompl_name(&p.name);
        let id = match self.declared.get(&name) {
            Some(id) => *id,
            None => {
                let id = PlannerId::declared(&name, Some(label), None, stopping, &self.taken);
                self.taken.push(id.info().color);
                self.declared.insert(name.clone(), id);
                id
            }
        };
        src.planners.push(SourcePlanner {
            ompl_name: p.name.clone(),
            name: name.clone(),
            settings: p.settings.clone(),
            runs: p.runs,
        });
        cur.planner = Some((id, p.properties.clone(), p.progress.clone()));
        Ok(())
    }

    fn run(&mut self, run: Run<'_>) -> Result<(), String> {
        let cur = self.current.as_ref().ok_or("a run outside an experiment")?;
        let (planner, props, progress) = cur.planner.as_ref().ok_or("a run outside a planner")?;
        let cx = RunContext {
            experiment: &cur.experiment,
            dialect: cur.dialect,
            scene: &cur.scene,
            planner: *planner,
            properties: props,
            progress,
            seed: cur.seed,
        };
        let record = mapping::record(&cx, &run)?;
        (self.out)(record).map_err(|e| format!("{e:#}"))
    }
}
