//! Parameter studies: grids of config values, their Cartesian product, and
//! the crossings of every case with the set-up shared per bridge.
//!
//! A grid is `KEY=start:stop:step` (exact decimal steps, stop included when
//! on the grid; see `sweep/decimal.rs`) or `KEY=v1,v2,...` (TOML values; bare words
//! are strings). A key may be swept by one grid only. Several grids form
//! the Cartesian product, the first grid outermost. Each case is made from its
//! index when it runs; cases run [`BLOCK`] at a time in parallel with rayon,
//! and reach the output in case order, so the output does not depend on the
//! number of threads and memory does not grow with the study. Modes and
//! static tables are built once per distinct bridge, model, lane, patch,
//! output points and mode set (remembering a bounded number). A case that
//! fails is reported as such and the study goes on.

use crate::Error;
use crate::config::{self, Scenario};
use crate::engine::{Crossing, Deck, setup};
use crate::summary::{Summary, summarise};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;

mod decimal;

/// The most values one grid may have (they are held as text).
pub const MAX_GRID_VALUES: usize = 1_000_000;
/// The largest number of cases a study may have: its grids are all it
/// holds, and a study this large runs in shards (`sweep --shard`).
pub const MAX_CASES: usize = 10_000_000_000;

/// One swept key and its values, as the TOML text given to `--set`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Dotted config key.
    pub key: String,
    /// Values, as TOML value text.
    pub values: Vec<String>,
    /// The grid as given, `KEY=SPEC`: a part's manifest keeps it, so that
    /// its rows can be checked against their cases' values.
    pub spec: String,
}

/// Splits `v1,v2,...` on the commas outside brackets and quotes, so that list
/// values such as `[0.0, 0.45]` stay whole.
fn split_top_level(text: &str) -> Vec<String> {
    let (mut out, mut current, mut depth, mut quoted) = (Vec::new(), String::new(), 0i32, false);
    for c in text.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                out.push(current.trim().to_string());
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    out.push(current.trim().to_string());
    out
}

/// Parses `KEY=start:stop:step` or `KEY=v1,v2,...`, given with `--grid`.
pub fn parse_grid(spec: &str) -> Result<Grid, Error> {
    parse_grid_from(spec, "--grid")
}

/// Parses the grids of one study, given with `source` (`--grid` or
/// `sweep.grid`), refusing a key swept twice.
pub fn parse_grids(specs: &[String], source: &str) -> Result<Vec<Grid>, Error> {
    let mut grids: Vec<Grid> = Vec::with_capacity(specs.len());
    for spec in specs {
        let grid = parse_grid_from(spec, source)?;
        if let Some(j) = grids.iter().position(|g| g.key == grid.key) {
            return Err(Error::Usage(format!(
                "{source} {spec}: {} is already swept by {source} {}; give each key one grid \
                 (several values go in one list, v1,v2,...)",
                grid.key, specs[j]
            )));
        }
        grids.push(grid);
    }
    Ok(grids)
}

/// [`parse_grid`], naming `source` in errors.
fn parse_grid_from(spec: &str, source: &str) -> Result<Grid, Error> {
    let fail = |why: String| Error::Usage(format!("{source} {spec}: {why}"));
    let (key, values) = spec
        .split_once('=')
        .ok_or_else(|| fail("expected KEY=start:stop:step or KEY=v1,v2,...".into()))?;
    if key.trim().is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(fail(format!("`{}` is not a dotted key path", key.trim())));
    }
    let key = key.split('.').map(str::trim).collect::<Vec<_>>().join(".");
    let values = values.trim();
    let list: Vec<String> =
        if values.split(':').count() == 3 && !values.starts_with('[') && !values.starts_with('"') {
            let parts: Vec<&str> = values.split(':').map(str::trim).collect();
            decimal::range(parts[0], parts[1], parts[2], MAX_GRID_VALUES)
                .map_err(|e| fail(e.to_string()))?
                .iter()
                .map(ToString::to_string)
                .collect()
        } else {
            split_top_level(values)
        };
    if list.iter().any(String::is_empty) {
        return Err(fail("empty value".into()));
    }
    Ok(Grid {
        key,
        values: list,
        spec: spec.trim().to_string(),
    })
}

/// The grid values of case `index` of the product of `grids`, in grid
/// order (the last grid varies fastest).
pub fn case_values(grids: &[Grid], index: usize) -> Vec<String> {
    let mut rest = index;
    let mut values: Vec<String> = grids
        .iter()
        .rev()
        .map(|g| {
            let v = g.values[rest % g.values.len()].clone();
            rest /= g.values.len();
            v
        })
        .collect();
    values.reverse();
    values
}

/// A study: the Cartesian product of its grids over one config, first grid
/// outermost. Cases are made from their index when they run, so a study of
/// any size holds only its grids.
#[derive(Debug, Clone)]
pub struct Study {
    parsed: config::ParsedConfig,
    /// The config's folder, against which a `road.profile` is read.
    folder: Option<std::path::PathBuf>,
    overrides: Vec<String>,
    grids: Vec<Grid>,
    total: usize,
}

impl Study {
    /// The study of `grids` over the config `text` (read from the path
    /// `origin`, whose folder a `road.profile` is relative to) after
    /// `overrides`. Its first case's keys and types are checked here, so
    /// that a key no case could take is a usage error before any work; a
    /// value out of range fails its own case only.
    pub fn new(
        text: &str,
        origin: &str,
        overrides: &[String],
        grids: Vec<Grid>,
    ) -> Result<Self, Error> {
        if grids.is_empty() {
            return Err(Error::Usage(
                "no grid: give at least one --grid KEY=SPEC (or sweep.grid in the config)".into(),
            ));
        }
        if let Some(empty) = grids.iter().find(|g| g.values.is_empty()) {
            return Err(Error::Usage(format!(
                "the grid of {} has no values, so the study has no cases: give it at least one",
                empty.key
            )));
        }
        let total = grids
            .iter()
            .try_fold(1usize, |n, g| n.checked_mul(g.values.len()))
            .unwrap_or(usize::MAX);
        if total > MAX_CASES {
            return Err(Error::Usage(format!(
                "the grids make {total} cases, more than the {MAX_CASES} a study may have: use \
                 fewer values"
            )));
        }
        let study = Self {
            parsed: config::ParsedConfig::new(text, origin)?,
            folder: std::path::Path::new(origin)
                .parent()
                .map(std::path::Path::to_path_buf),
            overrides: overrides.to_vec(),
            grids,
            total,
        };
        match study.configured(0) {
            Err(
                e @ (config::ConfigError::Parse { .. }
                | config::ConfigError::Override { .. }
                | config::ConfigError::Read { .. }),
            ) => Err(study.case_error(0, e)),
            _ => Ok(study),
        }
    }

    /// The number of cases.
    pub fn len(&self) -> usize {
        self.total
    }

    /// Whether the study has no case (never, once made).
    pub fn is_empty(&self) -> bool {
        self.total == 0
    }

    /// The grids, outermost first.
    pub fn grids(&self) -> &[Grid] {
        &self.grids
    }

    /// The swept keys, outermost first.
    pub fn keys(&self) -> Vec<String> {
        self.grids.iter().map(|g| g.key.clone()).collect()
    }

    /// The grid values of case `index`, in grid order (the last grid
    /// varies fastest).
    pub fn values(&self, index: usize) -> Vec<String> {
        case_values(&self.grids, index)
    }

    /// The validated scenario of case `index`.
    pub fn scenario(&self, index: usize) -> Result<Scenario, Error> {
        self.configured(index)
            .map_err(|e| self.case_error(index, e))
    }

    /// The `KEY=VALUE` assignments of case `index`.
    fn assignments(&self, index: usize) -> Vec<String> {
        self.grids
            .iter()
            .zip(self.values(index))
            .map(|(g, v)| format!("{}={v}", g.key))
            .collect()
    }

    fn configured(&self, index: usize) -> Result<Scenario, config::ConfigError> {
        let mut all = self.overrides.clone();
        all.extend(self.assignments(index));
        let mut scenario = self.parsed.scenario(&all)?;
        scenario.folder = self.folder.clone();
        Ok(scenario)
    }

    /// A config error of case `index`, naming the case.
    fn case_error(&self, index: usize, e: config::ConfigError) -> Error {
        Error::Usage(format!("case {}: {e}", self.assignments(index).join(", ")))
    }
}

/// Why a case failed: its message and exit code.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseFailure {
    /// What went wrong, as the single run would say it.
    pub message: String,
    /// The exit code a single run would give.
    pub exit_code: u8,
}

impl From<Error> for CaseFailure {
    fn from(e: Error) -> Self {
        Self {
            message: e.to_string(),
            exit_code: e.exit_code(),
        }
    }
}

/// One finished case.
#[derive(Debug, Clone)]
pub struct CaseOutcome {
    /// Its index in the study.
    pub index: usize,
    /// Its grid values, as given.
    pub values: Vec<String>,
    /// Its output points `y/b` (empty when its config is invalid).
    pub points: Vec<f64>,
    /// Its peaks, or why it failed.
    pub result: Result<Summary, CaseFailure>,
    /// The largest axle force over its axle's static load (for the paper's
    /// sprung mass, its one axle: `R/(Mg)` on the deck).
    pub axle_force_max: Option<f64>,
}

/// The set-ups built so far, shared by the cases that need them; forgotten
/// wholesale past [`SETUP_CACHE`] entries, so memory stays bounded.
#[derive(Default)]
struct Setups {
    /// Decks, by [`setup::deck_key`].
    decks: HashMap<String, Arc<Result<Arc<Deck>, CaseFailure>>>,
    /// Crossings on a level road, by everything but the road, for the
    /// cases on a rough road: each lays its own road over the shared one.
    level: HashMap<String, Arc<Result<Crossing, CaseFailure>>>,
}

/// A case's deck key, or the error that fails it.
fn deck_key(s: &Scenario) -> String {
    setup::deck_key(s).unwrap_or_else(|e| format!("unbuildable: {e}"))
}

/// A rough-road case's set-up key: the whole scenario but its `[road]`
/// (and the resolved TOML, which holds the road too). Numbers print in
/// their shortest round-trip form, so equal keys mean equal scenarios.
fn level_key(s: &Scenario) -> String {
    let mut level = s.clone();
    level.road = None;
    level.resolved.clear();
    format!("{level:?}")
}

/// Whether a case lays its own road over a shared level crossing.
fn rough(s: &Scenario) -> bool {
    s.road
        .as_ref()
        .is_some_and(crate::config::RoadConfig::is_rough)
}

/// Set-ups remembered at most.
const SETUP_CACHE: usize = 64;

/// Adds to `cache` the set-up `build` makes of each of `scenarios` whose
/// `key` it lacks, each key once and in parallel; a cache that would grow
/// past [`SETUP_CACHE`] starts afresh.
fn build_missing<T: Send + Sync>(
    cache: &mut HashMap<String, Arc<T>>,
    scenarios: &[&Scenario],
    key: fn(&Scenario) -> String,
    build: &(dyn Fn(&Scenario) -> T + Sync),
) {
    let mut missing: Vec<(String, &Scenario)> = Vec::new();
    for &s in scenarios {
        let k = key(s);
        if !cache.contains_key(&k) && !missing.iter().any(|(m, _)| *m == k) {
            missing.push((k, s));
        }
    }
    if cache.len() + missing.len() > SETUP_CACHE {
        cache.clear();
    }
    let made: Vec<(String, Arc<T>)> = missing
        .into_par_iter()
        .map(|(k, s)| (k, Arc::new(build(s))))
        .collect();
    cache.extend(made);
}

impl Setups {
    /// Builds (in parallel) the decks of `scenarios` not yet known, then the
    /// level crossings of those on a rough road.
    fn prepare(&mut self, scenarios: &[&Scenario]) {
        build_missing(&mut self.decks, scenarios, deck_key, &|s| {
            setup::deck(s).map(Arc::new).map_err(CaseFailure::from)
        });
        let rough: Vec<&Scenario> = scenarios.iter().copied().filter(|s| rough(s)).collect();
        let decks = &self.decks;
        build_missing(&mut self.level, &rough, level_key, &|s| {
            let mut level = s.clone();
            level.road = None;
            let deck = decks[&deck_key(s)].as_ref().clone()?;
            setup::crossing_on(deck, &level).map_err(CaseFailure::from)
        });
    }

    /// The crossing of `scenario`.
    fn crossing(&self, scenario: &Scenario) -> Result<Crossing, CaseFailure> {
        if rough(scenario) {
            let level = self.level[&level_key(scenario)].as_ref().as_ref();
            let surface = crate::surface::build(scenario).map_err(CaseFailure::from)?;
            return level.map(|c| c.on_road(surface)).map_err(Clone::clone);
        }
        let deck = self.decks[&deck_key(scenario)].as_ref().clone()?;
        setup::crossing_on(deck, scenario).map_err(CaseFailure::from)
    }
}

/// Cases run together: enough to keep every thread busy, few enough that
/// memory does not grow with the study.
pub const BLOCK: usize = 1024;

/// Runs the `cases` of `study` (all of them, or a shard's), block by block
/// in parallel on the current rayon pool, calling `tick` after each and
/// handing the outcomes to `sink` in case order: the output does not depend
/// on the thread count.
pub fn run_study(
    study: &Study,
    cases: std::ops::Range<usize>,
    tick: &(dyn Fn() + Sync),
    sink: &mut dyn FnMut(CaseOutcome) -> Result<(), Error>,
) -> Result<(), Error> {
    run_study_rendered(study, cases, tick, &|_| (), &mut |case, ()| sink(case))
}

/// [`run_study`], with each outcome also `render`ed on the worker that ran
/// it (its output rows, say), so that the `sink`, which runs on one thread
/// in case order, only writes.
pub fn run_study_rendered<T: Send>(
    study: &Study,
    cases: std::ops::Range<usize>,
    tick: &(dyn Fn() + Sync),
    render: &(dyn Fn(&CaseOutcome) -> T + Sync),
    sink: &mut dyn FnMut(CaseOutcome, T) -> Result<(), Error>,
) -> Result<(), Error> {
    let mut setups = Setups::default();
    let last = cases.end.min(study.len());
    for start in (cases.start..last).step_by(BLOCK) {
        let end = (start + BLOCK).min(last);
        let scenarios: Vec<Result<Scenario, CaseFailure>> = (start..end)
            .into_par_iter()
            .map(|i| {
                study
                    .configured(i)
                    .map_err(|e| CaseFailure::from(Error::Config(e)))
            })
            .collect();
        let valid: Vec<&Scenario> = scenarios.iter().filter_map(|s| s.as_ref().ok()).collect();
        setups.prepare(&valid);
        let outcomes: Vec<(CaseOutcome, T)> = scenarios
            .into_par_iter()
            .enumerate()
            .map(|(offset, scenario)| {
                let index = start + offset;
                let outcome = run_case(study, index, scenario, &setups);
                let rendered = render(&outcome);
                tick();
                (outcome, rendered)
            })
            .collect();
        for (outcome, rendered) in outcomes {
            sink(outcome, rendered)?;
        }
    }
    Ok(())
}

/// One case: its crossing, held to its `solver.max_error`.
fn run_case(
    study: &Study,
    index: usize,
    scenario: Result<Scenario, CaseFailure>,
    setups: &Setups,
) -> CaseOutcome {
    let values = study.values(index);
    let scenario = match scenario {
        Ok(s) => s,
        Err(failure) => {
            return CaseOutcome {
                index,
                values,
                points: Vec::new(),
                result: Err(failure),
                axle_force_max: None,
            };
        }
    };
    let result = setups.crossing(&scenario).and_then(|crossing| {
        summarise(&crossing, &scenario, None)
            .map(|(summary, _)| summary)
            .map_err(CaseFailure::from)
    });
    let axle_force_max = result.as_ref().ok().map(Summary::axle_force_max);
    CaseOutcome {
        index,
        values,
        points: scenario.output.points.clone(),
        result,
        axle_force_max,
    }
}
