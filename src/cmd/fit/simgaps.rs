//! `fit gaps --simulate`: record lead and lag gaps of human merging vehicles in our traffic
//! simulator (riskmerge_sim_bridge), labelled with the TTC-based risk status of METHOD.md §1.
//!
//! Traffic-only merge runs (no AV) for each condition; every `sample_s` seconds, every human
//! vehicle whose centre is in the merge lane (lane 0) inside the merge zone contributes its
//! lead and lag in the target lane (lane 1). Risk status = 1 when TTC to the lead (the
//! merging vehicle following it) or from the lag (following the merging vehicle) is ≤ τ
//! (`merge.tau`, 2 s); a side with no vehicle has no conflict and records no gap. A side's
//! gap is recorded only if that vehicle exists. This mirrors the dissertation's SUMO data
//! (gaps at each time step, labelled by the risk status of that step); see the report for
//! what differs. Runs are split into segments of at most one hour, each a fresh simulator
//! with its own seed and warm-up; a segment that ends early (e.g. a collision between
//! humans) contributes the time it ran.

use anyhow::{Result, anyhow};
use riskmerge_calib::gaps::{GapRecord, Side};
use riskmerge_risk_assessment::{RiskConfig, conflict, ttc};
use riskmerge_sim_bridge::road::MERGE_TARGET_LANE;
use riskmerge_sim_bridge::{
    Condition, EgoCommand, Origin, ScenarioConfig, ScenarioKind, Sim, StepOutcome,
};

use super::usage;

/// What a simulation produced.
pub struct SimGaps {
    /// Recorded gaps (with the condition of each).
    pub records: Vec<(Condition, GapRecord)>,
    /// Simulated hours actually run, per condition.
    pub hours: Vec<(Condition, f64)>,
    /// Segments that ended before their time limit, and why.
    pub early_ends: Vec<String>,
}

/// Runs `hours` simulated hours per condition, sampling every `sample_s` seconds.
pub fn simulate(conditions: &[Condition], hours: f64, sample_s: f64, seed: u64) -> Result<SimGaps> {
    if !(hours > 0.0 && hours.is_finite() && sample_s > 0.0 && sample_s.is_finite()) {
        return Err(usage("--hours and --sample-interval must be positive"));
    }
    let tau = RiskConfig::default().merge.tau;
    let mut out = SimGaps {
        records: Vec::new(),
        hours: Vec::new(),
        early_ends: Vec::new(),
    };
    for (ci, &condition) in conditions.iter().enumerate() {
        let mut left = hours * 3600.0;
        let mut done = 0.0;
        let mut segment = 0u64;
        while left > 1e-9 {
            let len = left.min(3600.0);
            let mut cfg = ScenarioConfig::new(ScenarioKind::Merge, condition);
            cfg.insert_ego = false;
            cfg.max_run_s = len;
            let seg_seed = seed
                .wrapping_mul(1000)
                .wrapping_add(100 * ci as u64 + segment);
            let mut sim = Sim::new(&cfg, &cfg.kind.map(), seg_seed)
                .map_err(|e| anyhow!("simulator config: {e}"))?;
            let start = sim.time();
            let every = (sample_s / cfg.dt).round().max(1.0) as u64;
            let mut k = 0u64;
            let outcome = loop {
                let o = sim.step(&EgoCommand::default());
                if o.is_terminal() {
                    break o;
                }
                k += 1;
                if k.is_multiple_of(every) {
                    sample(&sim, tau, condition, &mut out.records);
                }
            };
            let ran = sim.time() - start;
            if !matches!(outcome, StepOutcome::TimeLimit { .. }) {
                out.early_ends.push(format!(
                    "{} segment {segment} (seed {seg_seed}) ended after {ran:.0} s: {outcome:?}",
                    condition.name()
                ));
            }
            done += ran;
            left -= len;
            segment += 1;
        }
        out.hours.push((condition, done / 3600.0));
    }
    Ok(out)
}

fn sample(sim: &Sim, tau: f64, condition: Condition, out: &mut Vec<(Condition, GapRecord)>) {
    let road = sim.road();
    for v in sim.vehicles() {
        if v.is_av || v.lane != Some(0) || v.origin != Origin::Ramp || !road.in_merge_zone(v.x) {
            continue;
        }
        let lead = sim.leader(v.id, MERGE_TARGET_LANE);
        let lag = sim.follower(v.id, MERGE_TARGET_LANE);
        // Lead: the merging vehicle follows it. Lag: it follows the merging vehicle.
        let lead_conflict =
            lead.is_some_and(|l| conflict(ttc(l.gap, v.speed - l.speed, v.accel - l.accel), tau));
        let lag_conflict =
            lag.is_some_and(|l| conflict(ttc(l.gap, l.speed - v.speed, l.accel - v.accel), tau));
        let risk_status = u8::from(lead_conflict || lag_conflict);
        if let Some(l) = lead {
            out.push((
                condition,
                GapRecord {
                    side: Side::Lead,
                    gap: l.gap,
                    risk_status,
                },
            ));
        }
        if let Some(l) = lag {
            out.push((
                condition,
                GapRecord {
                    side: Side::Lag,
                    gap: l.gap,
                    risk_status,
                },
            ));
        }
    }
}
