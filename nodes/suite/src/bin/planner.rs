//! `planner`: `/perception/surroundings` + `/risk/merge` -> `/planner/state` and
//! `/planner/events` (`ManeuverEvent`) and, in the lane-change scenario, `/risk/lane_change`
//! (`LaneChangeRisk`, the stage-1a/1b/2 numbers of the cycles that evaluate a stage), with
//! `riskmerge_planner::stage::PlannerStage` (the in-process runner's code, which also holds
//! the plausibility check of its input and the silence rule).
//!
//! The scenario, strategy and mission lanes come from the shared `suite.*` parameters
//! (`riskmerge_experiment::run::planner_config`, as in the runner). The `gap50` / `gap85`
//! merge strategies get their critical gaps from the calibration pass of
//! `riskmerge experiment` (`riskmerge_suite::gaps`), run at start-up before the node's
//! writers appear.
//!
//! Lockstep: the cycle of stamp t_k runs once both inputs stamped t_k are there (if the
//! risk of t_k does not come within half of `suite.step_timeout_s`, e.g. the risk node
//! rejected that input, the cycle runs without it, as the runner does). Real time: every new `Surroundings` runs a cycle with the newest
//! risk; the stage's own freshness bounds make it fail safe on stale inputs. Within a cycle
//! the events (and the lane-change risk) are written before the state (sim_bridge relies on
//! it).

use std::time::{Duration, Instant};

use riskmerge_msgs::riskmerge_msgs::msg::{
    LaneChangeRisk, ManeuverEvent, MergeRisk, PlannerState, Surroundings,
};
use riskmerge_planner::PlannerConfig;
use riskmerge_planner::config::{DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME};
use riskmerge_planner::stage::{PlannerStage, StageOutput};
use riskmerge_ros::{RosPublisher, setup_node};
use riskmerge_suite::gaps::calibration_for;
use riskmerge_suite::lockstep::{Join, Progress, Seen, stamp_ns};
use riskmerge_suite::planning::{planner_setup, scenario};
use riskmerge_suite::runtime::{Fail, Runtime, exit_with};
use riskmerge_suite::suite_params::{ClockMode, load};
use riskmerge_suite::topics;
use riskmerge_suite::wait::{Ticker, Woke, wait_two};

struct Outputs {
    state: RosPublisher<PlannerState>,
    events: RosPublisher<ManeuverEvent>,
    lane_change_risk: RosPublisher<LaneChangeRisk>,
}

impl Outputs {
    fn publish(&self, o: &StageOutput, with_events: bool) -> Result<(), Fail> {
        if with_events {
            for e in &o.events {
                self.events.publish(e.clone())?;
            }
        }
        if let Some(l) = &o.lane_change_risk {
            self.lane_change_risk.publish(l.clone())?;
        }
        self.state.publish(o.state.clone())?;
        Ok(())
    }
}

/// The fail-safe reason of the last cycle, if it ran fail-safe.
fn last_fail_safe(p: &Progress<StageOutput>) -> Option<String> {
    match p.last_stamp().map(|k| p.seen(k)) {
        Some(Seen::Repeat(o)) => o.output.fail_safe.as_ref().map(ToString::to_string),
        _ => None,
    }
}

fn run(mut ns: riskmerge_ros::NodeSetup) -> Result<(), Fail> {
    let loaded = load::<PlannerConfig>(
        &ns.node,
        &ns.ros_args,
        (DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME),
    )?;
    let suite = loaded.suite.clone();
    let (cfg, stage_cfg) = planner_setup(&ns.ros_args, &suite, &loaded.config)?;
    let mut stage = PlannerStage::new(cfg, stage_cfg)
        .map_err(|e| Fail(2, format!("planner configuration: {e}")))?;
    // The gap strategies' critical gaps, from the calibration pass `riskmerge experiment`
    // runs (before any writer exists, so sim_bridge starts once they are set).
    let sim = scenario(&ns.ros_args, &suite)?;
    let started = Instant::now();
    if let Some(c) =
        calibration_for(&suite, &sim).map_err(|e| Fail(1, format!("critical gaps: {e}")))?
    {
        log::info!(
            "critical gaps of {} from {} human merges (seed {}, {:.0} s, {:.1} s wall): gap50 lead {:.2} m lag {:.2} m, gap85 lead {:.2} m lag {:.2} m",
            c.condition.name(),
            c.merges,
            c.seed,
            c.recorded_s,
            started.elapsed().as_secs_f64(),
            c.gaps.gap50.lead_m,
            c.gaps.gap50.lag_m,
            c.gaps.gap85.lead_m,
            c.gaps.gap85.lag_m
        );
        stage.set_critical_gaps(c.gaps);
    }
    let node = &mut ns.node;
    let surroundings =
        node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let risk = node.subscription::<MergeRisk>(topics::MERGE_RISK, topics::pipeline())?;
    let out = Outputs {
        events: node.publisher(topics::PLANNER_EVENTS, topics::events())?,
        lane_change_risk: node.publisher(topics::LANE_CHANGE_RISK, topics::pipeline())?,
        state: node.publisher(topics::PLANNER_STATE, topics::pipeline())?,
    };
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    let mut ticker = Ticker::new(Duration::from_millis(20));
    let mut join: Join<Surroundings, MergeRisk> = Join::default();
    let mut progress: Progress<StageOutput> = Progress::default();
    let mut waiting_since: Option<(i64, Instant)> = None;
    log::info!(
        "{} ready: {} {} strategy {} ({:?})",
        node.fully_qualified_name(),
        riskmerge_experiment::spec::scenario_name(suite.scenario),
        suite.condition.name(),
        suite.strategy.name(),
        suite.clock_mode
    );
    loop {
        match wait_two(&surroundings, &risk, &mut ticker, &ns.shutdown) {
            Woke::Shutdown => break,
            Woke::Tick => {}
            Woke::First(Err(e)) | Woke::Second(Err(e)) => rt.read_error(&e),
            Woke::First(Ok((s, _))) => {
                let k = stamp_ns(&s.header.stamp);
                // An implausible message is replaced by "nothing known" in the stage (the
                // cycle of its stamp still runs, fail-safe, so lockstep goes on).
                match progress.seen(k) {
                    Seen::Old => rt.old_input(surroundings.topic()),
                    Seen::Repeat(o) => {
                        rt.counters.repeats += 1;
                        out.publish(o, false)?;
                    }
                    Seen::Fresh => {
                        join.push_primary(k, s);
                        if waiting_since.is_none_or(|(w, _)| w != k) {
                            waiting_since = Some((k, Instant::now()));
                        }
                    }
                }
            }
            Woke::Second(Ok((r, _))) => join.push_secondary(stamp_ns(&r.header.stamp), r),
        }
        // Cycles ready to run.
        loop {
            let ready = match suite.clock_mode {
                ClockMode::Lockstep => match join.next_matched() {
                    Some((k, s, r)) => Some((k, s, Some(r))),
                    None => {
                        // The risk of t_k is not coming (rejected input): run without it.
                        let overdue = waiting_since.is_some_and(|(_, t)| {
                            t.elapsed().as_secs_f64() > 0.5 * suite.step_timeout_s
                        });
                        if overdue {
                            join.next_latest().map(|(k, s, _)| (k, s, None))
                        } else {
                            None
                        }
                    }
                },
                ClockMode::Realtime => join
                    .next_latest()
                    .map(|(k, s, r)| (k, s, r.map(|(_, r)| r))),
            };
            let Some((k, s, r)) = ready else { break };
            if !matches!(progress.seen(k), Seen::Fresh) {
                continue;
            }
            let o = stage.step(Some(&s), r.as_ref(), &s.header.stamp);
            rt.counters.processed += 1;
            if let Some(e) = &o.rejected {
                rt.counters.rejected += 1;
                rt.warn("input", &format!("{}: rejected: {e}", surroundings.topic()));
            }
            if let Some(why) = &o.output.fail_safe {
                rt.counters.fail_safe += 1;
                rt.warn("fail_safe", &format!("no maneuver: {why}"));
            }
            out.publish(&o, true)?;
            progress.done(k, o);
            waiting_since = None;
        }
        // Real time: no surroundings at all (perception or sim_bridge gone) is stale input
        // too, though no cycle runs to say so.
        let silent = match suite.clock_mode {
            ClockMode::Realtime => stage
                .silence(&riskmerge_ros::clock::to_msg_time(rt.clock.now()))
                .map(|f| f.to_string()),
            ClockMode::Lockstep => None,
        };
        let fail_safe = silent.or_else(|| last_fail_safe(&progress));
        rt.report(fail_safe.as_deref())?;
    }
    rt.flush()?;
    log::info!("stopping after {} cycles", rt.counters.processed);
    Ok(())
}

fn main() -> std::process::ExitCode {
    match setup_node("planner", "/", std::env::args().skip(1)) {
        Ok(ns) => exit_with("planner", run(ns)),
        Err(e) => {
            eprintln!("planner: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
