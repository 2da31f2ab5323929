//! The whole experiment: calibration passes, then every run, on `jobs` worker threads.
//!
//! Work items are taken from a shared counter in a fixed order; each run depends only on
//! its own specification (and its condition's critical gaps), so the results, once sorted,
//! do not depend on the number of threads or their timing. Each worker opens its runs'
//! backend itself (a SUMO child process belongs to the thread that started it).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::thread;

use riskmerge_planner::config::CriticalGaps;
use riskmerge_sim_bridge::{Condition, ScenarioKind};

use crate::calibration::{Calibration, calibrate};
use crate::error::ExperimentError;
use crate::result::{RunResult, Summary, summarise};
use crate::run::run_one;
use crate::spec::{ExperimentConfig, RunSpec, Strategy};

/// The outcome of [`run_experiment`].
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Runs and aggregates.
    pub summary: Summary,
    /// The calibration passes (merge gap strategies only).
    pub calibrations: Vec<Calibration>,
}

/// Runs `f` over `items` on `jobs` threads; `done` is called after each item.
pub(crate) fn pool<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    f: &(dyn Fn(&T) -> Result<R, ExperimentError> + Sync),
    done: &(dyn Fn(&R) + Sync),
) -> Result<Vec<R>, ExperimentError> {
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<(usize, Result<R, ExperimentError>)>> = Mutex::new(Vec::new());
    thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, items.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = items.get(i) else { break };
                    let r = f(item);
                    if let Ok(v) = &r {
                        done(v);
                    }
                    if let Ok(mut o) = out.lock() {
                        o.push((i, r));
                    }
                }
            });
        }
    });
    let mut out = out
        .into_inner()
        .map_err(|_| ExperimentError::Worker("the result list".to_string()))?;
    if out.len() != items.len() {
        return Err(ExperimentError::Worker(format!(
            "{} of {} items",
            items.len() - out.len(),
            items.len()
        )));
    }
    out.sort_by_key(|(i, _)| *i);
    out.into_iter().map(|(_, r)| r).collect()
}

/// Every run of `specs`, with critical gaps calibrated for the merge conditions that run a
/// gap strategy. `on_run` is called after each run (progress).
pub fn run_experiment(
    specs: &[RunSpec],
    cfg: &ExperimentConfig,
    jobs: usize,
    on_run: &(dyn Fn(&RunResult) + Sync),
) -> Result<Experiment, ExperimentError> {
    let mut conditions: Vec<Condition> = Vec::new();
    for s in specs {
        let gap = matches!(s.strategy, Strategy::Gap50 | Strategy::Gap85);
        if s.kind == ScenarioKind::Merge && gap && !conditions.contains(&s.condition) {
            conditions.push(s.condition);
        }
    }
    conditions.sort_by_key(|c| crate::spec::condition_rank(*c));
    let calibrations = pool(
        &conditions,
        jobs,
        &|c| calibrate(*c, cfg).map_err(Into::into),
        &|_| {},
    )?;
    let gaps: Vec<(Condition, CriticalGaps)> =
        calibrations.iter().map(|c| (c.condition, c.gaps)).collect();
    let gaps_of = |c: Condition| gaps.iter().find(|(k, _)| *k == c).map(|(_, g)| *g);
    let runs = pool(
        specs,
        jobs,
        &|s: &RunSpec| {
            let g = (s.kind == ScenarioKind::Merge)
                .then(|| gaps_of(s.condition))
                .flatten();
            run_one(s, cfg, g).map_err(Into::into)
        },
        on_run,
    )?;
    let mut summary = summarise(runs, &gaps);
    summary.backend = cfg.backend;
    summary.calibrations = calibrations.clone();
    Ok(Experiment {
        summary,
        calibrations,
    })
}

/// The run specifications of a scenario: every condition × strategy × seed given.
pub fn specs(
    kind: ScenarioKind,
    conditions: &[Condition],
    strategies: &[Strategy],
    seeds: std::ops::Range<u64>,
) -> Vec<RunSpec> {
    let mut out = Vec::new();
    for &condition in conditions {
        for &strategy in strategies {
            for seed in seeds.clone() {
                out.push(RunSpec {
                    kind,
                    condition,
                    strategy,
                    seed,
                });
            }
        }
    }
    out
}
