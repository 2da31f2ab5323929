//! A soak's figures ([`crate::soak`]): per strategy the counts of collisions, off-road
//! runs, timeouts and fail-safe activations and the worst metrics with the seed they
//! happened on; written as `soak.json`, `runs.csv` (one row per run) and `report.md`.
//!
//! "Worst" is the largest TET, TIT, merge duration and lag hard-brake share and the
//! smallest lead-gap margin over the strategy's runs that have the metric; a tie keeps
//! the lowest seed. Floats are written by serde_json's (JSON) or Rust's (CSV) shortest
//! round-trip formatting, so the same runs give the same bytes.

use std::fmt::Write as _;
use std::path::Path;

use riskmerge_sim_bridge::Condition;
use serde::Serialize;

use crate::calibration::Calibration;
use crate::error::ExperimentError;
use crate::soak::{
    DEMAND_FACTOR, DRAW_STREAM, NOISE_SCALE, RunEnd, Soak, SoakRecord, SoakSettings, Uniform,
    YIELDING_SHARE,
};
use crate::spec::{PerceptionKind, Strategy};

/// A worst value and where it happened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Worst {
    /// The value.
    pub value: f64,
    /// Its seed.
    pub seed: u64,
    /// Its condition.
    pub condition: Condition,
}

/// Counts over a set of runs.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Counts {
    /// Runs.
    pub runs: usize,
    /// Runs whose maneuver ended.
    pub completed: usize,
    /// Runs ended by a collision involving the AV.
    pub av_collisions: usize,
    /// Runs ended by any collision (the AV's or two human drivers').
    pub collisions: usize,
    /// Runs in which the AV left the road.
    pub off_road: usize,
    /// Runs that hit the run-length limit.
    pub timeouts: usize,
    /// Runs in which the AV reached the road end.
    pub road_end: usize,
    /// Runs stopped by an invalid command.
    pub invalid_commands: usize,
    /// Runs with at least one fail-safe planner cycle.
    pub fail_safe_runs: usize,
    /// Fail-safe planner cycles over all runs.
    pub fail_safe_cycles: u64,
    /// Runs with a fail-safe cycle after the start-up (after the first cycle without one).
    pub fail_safe_runs_after_start: usize,
    /// Fail-safe cycles after the start-up, over all runs.
    pub fail_safe_cycles_after_start: u64,
}

impl Counts {
    fn of<'a>(runs: impl Iterator<Item = &'a SoakRecord>) -> Counts {
        let mut c = Counts::default();
        for r in runs {
            c.runs += 1;
            c.completed += usize::from(r.completed);
            c.av_collisions += usize::from(r.av_collision);
            c.collisions += usize::from(r.collision);
            c.off_road += usize::from(r.off_road);
            c.timeouts += usize::from(r.end == RunEnd::TimeLimit);
            c.road_end += usize::from(r.end == RunEnd::RoadEnd);
            c.invalid_commands += usize::from(r.end == RunEnd::InvalidCommand);
            c.fail_safe_runs += usize::from(r.fail_safe_cycles > 0);
            c.fail_safe_cycles += r.fail_safe_cycles;
            c.fail_safe_runs_after_start += usize::from(r.fail_safe_after_start_cycles > 0);
            c.fail_safe_cycles_after_start += r.fail_safe_after_start_cycles;
        }
        c
    }
}

/// The counts of one condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionCounts {
    /// Condition.
    pub condition: Condition,
    /// Its counts.
    #[serde(flatten)]
    pub counts: Counts,
}

/// The figures of one strategy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrategySoak {
    /// Strategy.
    pub strategy: Strategy,
    /// Counts over all its runs.
    #[serde(flatten)]
    pub all: Counts,
    /// Counts per condition, in report order (conditions without runs left out).
    pub by_condition: Vec<ConditionCounts>,
    /// Largest TET (s).
    pub max_tet_s: Option<Worst>,
    /// Largest TIT.
    pub max_tit: Option<Worst>,
    /// Smallest minimum lead-gap margin (m).
    pub min_lead_gap_margin_m: Option<Worst>,
    /// Longest merge (prepare start to maneuver end) (s).
    pub max_duration_s: Option<Worst>,
    /// Largest share of lag samples braking harder than 4.2 m/s².
    pub max_lag_hard_brake_share: Option<Worst>,
}

fn worst<'a>(
    runs: &[&'a SoakRecord],
    metric: fn(&SoakRecord) -> Option<f64>,
    larger_is_worse: bool,
) -> Option<Worst> {
    let mut best: Option<(&'a SoakRecord, f64)> = None;
    for &r in runs {
        let Some(v) = metric(r) else { continue };
        let worse = match best {
            None => true,
            Some((b, bv)) => {
                let w = if larger_is_worse { v > bv } else { v < bv };
                w || (v == bv && r.draw.seed < b.draw.seed)
            }
        };
        if worse {
            best = Some((r, v));
        }
    }
    best.map(|(r, value)| Worst {
        value,
        seed: r.draw.seed,
        condition: r.draw.condition,
    })
}

/// The figures of `strategy` over `runs`.
pub fn strategy_soak(strategy: Strategy, runs: &[SoakRecord]) -> StrategySoak {
    let mine: Vec<&SoakRecord> = runs.iter().filter(|r| r.strategy == strategy).collect();
    let by_condition = Condition::ALL
        .iter()
        .map(|&c| {
            let of_c = mine.iter().copied().filter(|r| r.draw.condition == c);
            ConditionCounts {
                condition: c,
                counts: Counts::of(of_c),
            }
        })
        .filter(|n| n.counts.runs > 0)
        .collect();
    StrategySoak {
        strategy,
        all: Counts::of(mine.iter().copied()),
        by_condition,
        max_tet_s: worst(&mine, |r| Some(r.tet_s), true),
        max_tit: worst(&mine, |r| Some(r.tit), true),
        min_lead_gap_margin_m: worst(&mine, |r| r.min_lead_gap_margin_m, false),
        max_duration_s: worst(&mine, |r| r.duration_s, true),
        max_lag_hard_brake_share: worst(&mine, |r| r.lag_hard_brake_share, true),
    }
}

/// The randomisation, as `soak.json` states it.
#[derive(Debug, Clone, Serialize)]
pub struct Randomisation {
    /// How the condition is chosen.
    pub condition: &'static str,
    /// Freeway and ramp demand factor.
    pub demand_factor: Uniform,
    /// Yielding share.
    pub yielding_share: Uniform,
    /// Sensor-noise scale.
    pub noise_scale: Uniform,
    /// ChaCha8 stream of the draws (seeded with the traffic seed).
    pub draw_stream: u64,
}

/// `soak.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SoakSummary {
    /// Scenario (always `merge`).
    pub scenario: &'static str,
    /// What was run.
    pub settings: SoakSettings,
    /// The randomisation.
    pub randomisation: Randomisation,
    /// Critical-gap calibration passes (nominal demand).
    pub calibrations: Vec<Calibration>,
    /// Figures per strategy, in the order of `settings.strategies`.
    pub strategies: Vec<StrategySoak>,
}

impl SoakSummary {
    /// The figures of `soak`.
    pub fn new(soak: &Soak) -> SoakSummary {
        SoakSummary {
            scenario: "merge",
            settings: soak.settings.clone(),
            randomisation: Randomisation {
                condition: "Condition::ALL[seed % 3] (uncongested, near-congested, congested)",
                demand_factor: DEMAND_FACTOR,
                yielding_share: YIELDING_SHARE,
                noise_scale: NOISE_SCALE,
                draw_stream: DRAW_STREAM,
            },
            calibrations: soak.calibrations.clone(),
            strategies: soak
                .settings
                .strategies
                .iter()
                .map(|&s| strategy_soak(s, &soak.runs))
                .collect(),
        }
    }

    /// The JSON text of `soak.json` (pretty, trailing newline).
    pub fn to_json(&self) -> String {
        // Plain structs of numbers, strings and options: serialising cannot fail.
        let mut s = serde_json::to_string_pretty(self)
            .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        s.push('\n');
        s
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// The header of `runs.csv`.
pub const CSV_HEADER: &str = "seed,condition,demand_factor,yielding_share,noise_scale,strategy,outcome,av_collision,collision,off_road,completed,fail_safe_cycles,fail_safe_after_start_cycles,last_fail_safe_s,tet_s,tit,min_lead_gap_margin_m,duration_s,lag_hard_brake_share";

/// `runs.csv`: one row per run (empty cell: the metric has no sample).
pub fn runs_csv(runs: &[SoakRecord]) -> String {
    let mut s = String::with_capacity(160 * (runs.len() + 1));
    s.push_str(CSV_HEADER);
    s.push('\n');
    for r in runs {
        let p = r.draw.perturbation;
        // Writing into a String cannot fail.
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.draw.seed,
            r.draw.condition.name(),
            p.demand_factor,
            p.yielding_share,
            p.noise_scale,
            r.strategy.name(),
            r.end.name(),
            r.av_collision,
            r.collision,
            r.off_road,
            r.completed,
            r.fail_safe_cycles,
            r.fail_safe_after_start_cycles,
            opt(r.last_fail_safe_s),
            r.tet_s,
            r.tit,
            opt(r.min_lead_gap_margin_m),
            opt(r.duration_s),
            opt(r.lag_hard_brake_share),
        );
    }
    s
}

fn w(x: &Option<Worst>, digits: usize) -> String {
    x.map_or("—".to_string(), |w| {
        format!(
            "{:.digits$} (seed {}, {})",
            w.value,
            w.seed,
            w.condition.name()
        )
    })
}

fn counts_row(s: &mut String, label: &str, c: &Counts) {
    let _ = writeln!(
        s,
        "| {label} | {} | {} | {} | {} | {} | {} | {} / {} | {} / {} |",
        c.runs,
        c.completed,
        c.av_collisions,
        c.collisions,
        c.off_road,
        c.timeouts,
        c.fail_safe_runs,
        c.fail_safe_runs_after_start,
        c.fail_safe_cycles,
        c.fail_safe_cycles_after_start
    );
}

/// `report.md`: the settings and a table per strategy.
pub fn render(sum: &SoakSummary) -> String {
    let st = &sum.settings;
    let mut s = String::new();
    let perception = match st.perception {
        PerceptionKind::GroundTruth => "ground truth",
        PerceptionKind::Sensors => "simulated sensors + perception",
    };
    let _ = writeln!(s, "# Soak: merge over {} randomised seeds\n", st.seeds);
    let _ = writeln!(
        s,
        "Seeds {}..{} (condition = seed mod 3), perception: {perception}; per seed a demand \
         factor U[{}, {}) (freeway and ramp), yielding share U[{}, {}), sensor-noise scale \
         U[{}, {}); every strategy runs the same draws.\n",
        st.first_seed,
        st.first_seed.saturating_add(st.seeds),
        DEMAND_FACTOR.min,
        DEMAND_FACTOR.max,
        YIELDING_SHARE.min,
        YIELDING_SHARE.max,
        NOISE_SCALE.min,
        NOISE_SCALE.max
    );
    for g in &sum.strategies {
        let _ = writeln!(s, "## {}\n", g.strategy.name());
        s.push_str(
            "| condition | runs | completed | AV collisions | all collisions | off-road | \
             timeouts | fail-safe runs (all / after start-up) | fail-safe cycles (all / after start-up) |\n|---|---|---|---|---|---|---|---|---|\n",
        );
        for n in &g.by_condition {
            counts_row(&mut s, n.condition.name(), &n.counts);
        }
        counts_row(&mut s, "**all**", &g.all);
        s.push_str("\n| worst | value |\n|---|---|\n");
        let _ = writeln!(s, "| max TET (s) | {} |", w(&g.max_tet_s, 2));
        let _ = writeln!(s, "| max TIT | {} |", w(&g.max_tit, 3));
        let _ = writeln!(
            s,
            "| min lead-gap margin (m) | {} |",
            w(&g.min_lead_gap_margin_m, 2)
        );
        let _ = writeln!(
            s,
            "| max merge duration (s) | {} |",
            w(&g.max_duration_s, 2)
        );
        let _ = writeln!(
            s,
            "| max lag hard-brake share | {} |\n",
            w(&g.max_lag_hard_brake_share, 3)
        );
    }
    s
}

fn write(path: &Path, text: &str) -> Result<(), ExperimentError> {
    std::fs::write(path, text).map_err(|source| ExperimentError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `soak.json`, `runs.csv` and `report.md` into `dir`; returns the figures.
pub fn write_soak(dir: &Path, soak: &Soak) -> Result<SoakSummary, ExperimentError> {
    std::fs::create_dir_all(dir).map_err(|source| ExperimentError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let sum = SoakSummary::new(soak);
    write(&dir.join("soak.json"), &sum.to_json())?;
    write(&dir.join("runs.csv"), &runs_csv(&soak.runs))?;
    write(&dir.join("report.md"), &render(&sum))?;
    Ok(sum)
}

#[cfg(test)]
#[path = "soak_report_tests.rs"]
mod tests;
