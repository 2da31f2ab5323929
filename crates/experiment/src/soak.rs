//! The soak run (issue 7, item 5): the in-process merge experiment over many seeds, each
//! with its own randomised conditions, counting collisions, off-road runs, timeouts and
//! the planner's fail-safe activations, and keeping the worst metrics per strategy.
//!
//! Seed `s` gets the traffic condition `Condition::ALL[s % 3]` and, from a ChaCha8 RNG
//! seeded with `s` on stream [`DRAW_STREAM`] (so it shares no numbers with the traffic or
//! the sensor noise of that seed), in this order:
//! - a demand factor `U[0.9, 1.1)` ([`DEMAND_FACTOR`], issue 7's ±10 %) multiplying the
//!   condition's freeway demand per lane and the on-ramp demand;
//! - a yielding share `U[0.25, 0.75)` ([`YIELDING_SHARE`]) **\[choice\]**: centred on the
//!   shipped 0.5, wide enough that a quarter to three quarters of the freeway drivers
//!   cooperate, without the degenerate all-or-none cases;
//! - a sensor-noise scale `U[0.5, 2.0)` ([`NOISE_SCALE`]) **\[choice\]** multiplying every
//!   noise standard deviation of the shipped sensors (cameras, radars, GPS, odometry;
//!   not dropout, miss or detection probabilities): half to twice the shipped noise.
//!
//! Every strategy of a seed runs with the same draws and the same traffic seed (a paired
//! comparison). The gap strategies' critical gaps come from the experiment's calibration
//! pass of each condition at its nominal demand ([`crate::calibration`]). Runs are
//! reported sorted by seed, then strategy, so the output does not depend on the number of
//! worker threads. [`crate::soak_report`] aggregates and writes the results.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use riskmerge_planner::config::CriticalGaps;
use riskmerge_sim_bridge::{Condition, ScenarioKind, StepOutcome};
use serde::Serialize;

use crate::calibration::{Calibration, calibrate};
use crate::error::ExperimentError;
use crate::parallel::pool;
use crate::perturb::Perturbation;
use crate::result::RunResult;
use crate::run::run_perturbed;
use crate::spec::{ExperimentConfig, PerceptionKind, RunSpec, Strategy, condition_rank};

/// RNG stream of the soak's draws **\[choice\]** (any constant other than the default 0).
pub const DRAW_STREAM: u64 = 0x50a4;

/// A uniform range `[min, max)` of one randomised setting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Uniform {
    /// Lower bound (inclusive).
    pub min: f64,
    /// Upper bound (exclusive).
    pub max: f64,
}

/// Freeway and ramp demand factor.
pub const DEMAND_FACTOR: Uniform = Uniform { min: 0.9, max: 1.1 };
/// Yielding share of the freeway drivers.
pub const YIELDING_SHARE: Uniform = Uniform {
    min: 0.25,
    max: 0.75,
};
/// Sensor-noise scale.
pub const NOISE_SCALE: Uniform = Uniform { min: 0.5, max: 2.0 };

/// The randomised conditions of one seed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SoakDraw {
    /// Traffic seed.
    pub seed: u64,
    /// Traffic condition (`Condition::ALL[seed % 3]`).
    pub condition: Condition,
    /// Demand factor, yielding share and noise scale.
    pub perturbation: Perturbation,
}

/// The draws of seed `seed` (see the module documentation).
pub fn draw(seed: u64) -> SoakDraw {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(DRAW_STREAM);
    let mut u = |r: Uniform| rng.random_range(r.min..r.max);
    let demand_factor = u(DEMAND_FACTOR);
    let yielding_share = u(YIELDING_SHARE);
    let noise_scale = u(NOISE_SCALE);
    SoakDraw {
        seed,
        condition: Condition::ALL[(seed % 3) as usize],
        perturbation: Perturbation {
            demand_factor,
            yielding_share,
            noise_scale,
        },
    }
}

/// What a soak runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoakSettings {
    /// First traffic seed.
    pub first_seed: u64,
    /// Number of seeds (`first_seed .. first_seed + seeds`).
    pub seeds: u64,
    /// Merge strategies run on every seed, in report order.
    pub strategies: Vec<Strategy>,
    /// Where the Surroundings come from.
    pub perception: PerceptionKind,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunEnd {
    /// The maneuver ended and its after-window elapsed.
    Finished,
    /// Two footprints overlapped.
    Collision,
    /// The AV left the road.
    OffRoad,
    /// The run-length limit.
    TimeLimit,
    /// The AV reached the road's end.
    RoadEnd,
    /// The controller's command was rejected.
    InvalidCommand,
}

impl RunEnd {
    /// The end of a run whose loop stopped on `terminal` (`None`: the end rule).
    pub fn of(terminal: Option<StepOutcome>) -> RunEnd {
        match terminal {
            None => RunEnd::Finished,
            Some(StepOutcome::Collision(_)) => RunEnd::Collision,
            Some(StepOutcome::EgoOffRoad { .. }) => RunEnd::OffRoad,
            Some(StepOutcome::TimeLimit { .. }) => RunEnd::TimeLimit,
            Some(StepOutcome::EgoFinished { .. }) => RunEnd::RoadEnd,
            // The runner stops on terminal outcomes and on an invalid command only.
            Some(StepOutcome::InvalidCommand | StepOutcome::Running) => RunEnd::InvalidCommand,
        }
    }

    /// The name in `runs.csv`.
    pub fn name(self) -> &'static str {
        match self {
            RunEnd::Finished => "finished",
            RunEnd::Collision => "collision",
            RunEnd::OffRoad => "off_road",
            RunEnd::TimeLimit => "time_limit",
            RunEnd::RoadEnd => "road_end",
            RunEnd::InvalidCommand => "invalid_command",
        }
    }
}

/// One soak run: its draws, strategy and what was measured (a row of `runs.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoakRecord {
    /// The seed's draws.
    pub draw: SoakDraw,
    /// Strategy.
    pub strategy: Strategy,
    /// How the run ended.
    pub end: RunEnd,
    /// The AV was one of the colliding vehicles.
    pub av_collision: bool,
    /// Any collision ended the run (the AV's or two human drivers').
    pub collision: bool,
    /// The AV left the road.
    pub off_road: bool,
    /// The maneuver ended (settled in the target lane).
    pub completed: bool,
    /// Planner cycles with `fail_safe` set.
    pub fail_safe_cycles: u64,
    /// Of those, cycles after the first cycle without fail-safe (past the start-up).
    pub fail_safe_after_start_cycles: u64,
    /// Time of the last of them after the AV appeared (s).
    pub last_fail_safe_s: Option<f64>,
    /// TET (s).
    pub tet_s: f64,
    /// TIT.
    pub tit: f64,
    /// Minimum Gipps margin to the lead during the maneuver (m).
    pub min_lead_gap_margin_m: Option<f64>,
    /// Prepare start to maneuver end (s).
    pub duration_s: Option<f64>,
    /// Share of maneuver samples with the lag braking harder than 4.2 m/s².
    pub lag_hard_brake_share: Option<f64>,
}

impl SoakRecord {
    /// The record of run result `r` made with `draw`.
    pub fn new(draw: SoakDraw, strategy: Strategy, r: &RunResult) -> SoakRecord {
        SoakRecord {
            draw,
            strategy,
            end: RunEnd::of(r.detail.terminal),
            av_collision: r.detail.av_collision(),
            collision: r.detail.collision.is_some(),
            off_road: r.detail.off_road,
            completed: r.completed,
            fail_safe_cycles: r.detail.fail_safe_cycles,
            fail_safe_after_start_cycles: r.detail.fail_safe_after_start_cycles,
            last_fail_safe_s: r.detail.last_fail_safe_s,
            tet_s: r.tet_s,
            tit: r.tit,
            min_lead_gap_margin_m: r.min_lead_gap_margin_m,
            duration_s: r.duration_s,
            lag_hard_brake_share: r.lag_hard_brake_share,
        }
    }
}

/// The result of [`run_soak`].
#[derive(Debug, Clone)]
pub struct Soak {
    /// What was run.
    pub settings: SoakSettings,
    /// Calibration passes of the conditions that ran a gap strategy.
    pub calibrations: Vec<Calibration>,
    /// Every run, sorted by seed, then strategy.
    pub runs: Vec<SoakRecord>,
}

/// Every (seed, strategy) of `settings`, in report order.
pub fn soak_items(settings: &SoakSettings) -> Vec<(SoakDraw, Strategy)> {
    let end = settings.first_seed.saturating_add(settings.seeds);
    (settings.first_seed..end)
        .flat_map(|s| {
            let d = draw(s);
            settings.strategies.iter().map(move |&st| (d, st))
        })
        .collect()
}

/// Runs the soak of `settings` with the experiment settings `cfg` (its `perception` is
/// replaced by the soak's) on `jobs` threads; `on_run` is called after each run.
pub fn run_soak(
    settings: &SoakSettings,
    cfg: &ExperimentConfig,
    jobs: usize,
    on_run: &(dyn Fn(&SoakRecord) + Sync),
) -> Result<Soak, ExperimentError> {
    let cfg = ExperimentConfig {
        perception: settings.perception,
        ..cfg.clone()
    };
    if let Some(s) = settings
        .strategies
        .iter()
        .find(|s| !s.fits(ScenarioKind::Merge))
    {
        return Err(riskmerge_run::RunError::StrategyMismatch {
            strategy: s.name(),
            scenario: "merge",
        }
        .into());
    }
    let items = soak_items(settings);
    let gap = settings
        .strategies
        .iter()
        .any(|s| matches!(s, Strategy::Gap50 | Strategy::Gap85));
    let mut conditions: Vec<Condition> = Vec::new();
    for (d, _) in &items {
        if gap && !conditions.contains(&d.condition) {
            conditions.push(d.condition);
        }
    }
    conditions.sort_by_key(|c| condition_rank(*c));
    let calibrations = pool(
        &conditions,
        jobs,
        &|c| calibrate(*c, &cfg).map_err(Into::into),
        &|_| {},
    )?;
    let gaps: Vec<(Condition, CriticalGaps)> =
        calibrations.iter().map(|c| (c.condition, c.gaps)).collect();
    let gaps_of = |c: Condition| gaps.iter().find(|(k, _)| *k == c).map(|(_, g)| *g);
    let runs = pool(
        &items,
        jobs,
        &|(d, st): &(SoakDraw, Strategy)| {
            let spec = RunSpec {
                kind: ScenarioKind::Merge,
                condition: d.condition,
                strategy: *st,
                seed: d.seed,
            };
            let r = run_perturbed(&spec, &cfg, gaps_of(d.condition), Some(&d.perturbation))?;
            Ok(SoakRecord::new(*d, *st, &r))
        },
        on_run,
    )?;
    Ok(Soak {
        settings: settings.clone(),
        calibrations,
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn within(x: f64, r: Uniform) -> bool {
        x >= r.min && x < r.max
    }

    #[test]
    fn draws_lie_in_their_ranges_and_spread_over_them() {
        let n = 3000;
        let ds: Vec<SoakDraw> = (0..n).map(draw).collect();
        let mut sums = [0.0; 3];
        for d in &ds {
            let p = d.perturbation;
            assert!(within(p.demand_factor, DEMAND_FACTOR), "{d:?}");
            assert!(within(p.yielding_share, YIELDING_SHARE), "{d:?}");
            assert!(within(p.noise_scale, NOISE_SCALE), "{d:?}");
            assert_eq!(d.condition, Condition::ALL[(d.seed % 3) as usize]);
            sums[0] += p.demand_factor;
            sums[1] += p.yielding_share;
            sums[2] += p.noise_scale;
        }
        // Means of U[a, b): (a + b) / 2; the standard error is (b − a)/√12/√n, so 6 of
        // them is ≈ 0.0063 (demand), 0.016 (yielding), 0.047 (noise) at n = 3000.
        let nf = n as f64;
        assert!((sums[0] / nf - 1.0).abs() < 0.0063);
        assert!((sums[1] / nf - 0.5).abs() < 0.016);
        assert!((sums[2] / nf - 1.25).abs() < 0.047);
        // Near both ends of each range.
        let lo = ds
            .iter()
            .map(|d| d.perturbation.noise_scale)
            .fold(9.0, f64::min);
        let hi = ds
            .iter()
            .map(|d| d.perturbation.noise_scale)
            .fold(0.0, f64::max);
        assert!(lo < 0.51 && hi > 1.99, "{lo} {hi}");
    }

    #[test]
    fn draws_are_deterministic_and_differ_between_seeds() {
        assert_eq!(draw(42), draw(42));
        assert_ne!(draw(42).perturbation, draw(43).perturbation);
        // The three draws of a seed are not one number reused.
        let p = draw(7).perturbation;
        let u = |x: f64, r: Uniform| (x - r.min) / (r.max - r.min);
        assert_ne!(
            u(p.demand_factor, DEMAND_FACTOR),
            u(p.yielding_share, YIELDING_SHARE)
        );
        assert_ne!(
            u(p.yielding_share, YIELDING_SHARE),
            u(p.noise_scale, NOISE_SCALE)
        );
    }

    #[test]
    fn items_pair_every_strategy_with_the_same_draw() {
        let s = SoakSettings {
            first_seed: 10,
            seeds: 4,
            strategies: vec![Strategy::Risk, Strategy::Gap85],
            perception: PerceptionKind::Sensors,
        };
        let items = soak_items(&s);
        assert_eq!(items.len(), 8);
        assert_eq!(items[0].0, items[1].0);
        assert_eq!((items[0].1, items[1].1), (Strategy::Risk, Strategy::Gap85));
        assert_eq!(items[7].0.seed, 13);
        assert_eq!(items[2].0, draw(11));
        // Seed 10 → ALL[1], 11 → ALL[2], 12 → ALL[0].
        assert_eq!(items[0].0.condition, Condition::NearCongested);
        assert_eq!(items[4].0.condition, Condition::Uncongested);
    }

    #[test]
    fn ends_map_from_the_simulator_outcome() {
        assert_eq!(RunEnd::of(None), RunEnd::Finished);
        assert_eq!(
            RunEnd::of(Some(StepOutcome::TimeLimit { time: 1.0 })),
            RunEnd::TimeLimit
        );
        assert_eq!(
            RunEnd::of(Some(StepOutcome::EgoFinished { time: 1.0 })),
            RunEnd::RoadEnd
        );
        assert_eq!(RunEnd::OffRoad.name(), "off_road");
    }

    #[test]
    fn a_lane_change_strategy_is_refused() {
        let s = SoakSettings {
            first_seed: 0,
            seeds: 1,
            strategies: vec![Strategy::Ttc],
            perception: PerceptionKind::GroundTruth,
        };
        let e = run_soak(&s, &ExperimentConfig::default(), 1, &|_| {});
        assert!(matches!(
            e,
            Err(ExperimentError::Run(
                riskmerge_run::RunError::StrategyMismatch { .. }
            ))
        ));
    }

    #[test]
    fn results_do_not_depend_on_the_number_of_threads() {
        let s = SoakSettings {
            first_seed: 3,
            seeds: 2,
            strategies: vec![Strategy::Risk],
            perception: PerceptionKind::Sensors,
        };
        let cfg = ExperimentConfig::default();
        let one = run_soak(&s, &cfg, 1, &|_| {}).unwrap();
        let two = run_soak(&s, &cfg, 2, &|_| {}).unwrap();
        assert_eq!(one.runs, two.runs);
        assert_eq!(one.runs.len(), 2);
        assert_eq!(one.runs[1].draw, draw(4));
        assert!(one.calibrations.is_empty());
    }
}
