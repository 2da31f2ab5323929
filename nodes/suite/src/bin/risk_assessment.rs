//! `risk_assessment`: `/perception/surroundings` -> `/risk/merge` (`MergeRisk`, both sides'
//! inputs, prior, likelihoods, posterior, threshold, vehicle-seen flags) every cycle, with
//! `riskmerge_risk_assessment::stage::RiskStage` (the in-process runner's code).
//!
//! Every `Surroundings` is processed once, in stamp order; a resent stamp is answered with
//! the cached message; an older one is ignored. A sample with a non-finite value is
//! rejected (WARN, counted on `/diagnostics`) and nothing is published for it, as in the
//! in-process runner (the planner then sees no risk for that cycle).
//!
//! In the lane-change scenario it also publishes the lane-change risk on
//! `/risk/lane_change` (`LaneChangeRisk`: stage 1a/1b/2 optima, t1/t2 risk, TTCs,
//! decision) for every cycle that evaluates a lane-change stage, computed from the same
//! `Surroundings` with the planner library's lane-change stage
//! (`riskmerge_suite::lane_change_risk`; the planner configuration comes from the
//! `/planner` entries of the parameter files, as the planner node reads it). The lane-change
//! stage sees every input the planner sees, rejected ones included (the planner's own input
//! checks decide on them), so its stage transitions stay the planner's.

use std::time::Duration;

use riskmerge_msgs::riskmerge_msgs::msg::{LaneChangeRisk, MergeRisk, Surroundings};
use riskmerge_planner::PlannerConfig;
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_risk_assessment::config::{DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME};
use riskmerge_risk_assessment::stage::RiskStage;
use riskmerge_ros::setup_node;
use riskmerge_suite::boundary::check_surroundings;
use riskmerge_suite::lane_change_risk::LaneChangeRiskStage;
use riskmerge_suite::lockstep::{Progress, Seen, stamp_ns};
use riskmerge_suite::planning::planner_setup;
use riskmerge_suite::runtime::{Fail, Runtime, exit_with};
use riskmerge_suite::suite_params::{load, load_embedded};
use riskmerge_suite::topics;
use riskmerge_suite::wait::{Ticker, Woke, wait_one};

fn run(mut ns: riskmerge_ros::NodeSetup) -> Result<(), Fail> {
    let loaded = load::<RiskConfig>(
        &ns.node,
        &ns.ros_args,
        (DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME),
    )?;
    let mut stage =
        RiskStage::new(loaded.config).map_err(|e| Fail(2, format!("risk configuration: {e}")))?;
    let planner_base = load_embedded::<PlannerConfig>(
        &ns.ros_args,
        (
            riskmerge_planner::config::DEFAULT_PARAM_FILE,
            riskmerge_planner::config::DEFAULT_PARAM_FILE_NAME,
        ),
    )?;
    let (planner_cfg, stage_cfg) = planner_setup(&ns.ros_args, &loaded.suite, &planner_base)?;
    let mut lane_change = LaneChangeRiskStage::new(planner_cfg, stage_cfg)
        .map_err(|e| Fail(2, format!("planner configuration (lane-change risk): {e}")))?;
    let node = &mut ns.node;
    let input = node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let output = node.publisher::<MergeRisk>(topics::MERGE_RISK, topics::pipeline())?;
    let lc_output =
        node.publisher::<LaneChangeRisk>(topics::LANE_CHANGE_RISK, topics::pipeline())?;
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    let mut ticker = Ticker::new(Duration::from_millis(100));
    let mut progress: Progress<(Option<MergeRisk>, Option<LaneChangeRisk>)> = Progress::default();
    log::info!(
        "{} ready: {} -> {}",
        node.fully_qualified_name(),
        input.topic(),
        output.topic()
    );
    loop {
        match wait_one(&input, &mut ticker, &ns.shutdown) {
            Woke::Shutdown => break,
            Woke::Tick | Woke::Second(_) => {}
            Woke::First(Err(e)) => rt.read_error(&e),
            Woke::First(Ok((s, _))) => {
                let ns_stamp = stamp_ns(&s.header.stamp);
                match progress.seen(ns_stamp) {
                    Seen::Old => rt.old_input(input.topic()),
                    Seen::Repeat(cached) => {
                        rt.counters.repeats += 1;
                        let (m, l) = cached;
                        if let Some(m) = m {
                            output.publish(m.clone())?;
                        }
                        if let Some(l) = l {
                            lc_output.publish(l.clone())?;
                        }
                    }
                    Seen::Fresh => {
                        rt.counters.processed += 1;
                        if let Err(e) = check_surroundings(&s) {
                            rt.counters.rejected += 1;
                            rt.warn("input", &format!("{}: rejected: {e}", input.topic()));
                            progress.done(ns_stamp, (None, None));
                            rt.report(None)?;
                            continue;
                        }
                        let merge = match stage.step(&s) {
                            Ok(m) => {
                                output.publish(m.clone())?;
                                Some(m)
                            }
                            Err(e) => {
                                rt.counters.rejected += 1;
                                rt.warn("input", &format!("{}: rejected: {e}", input.topic()));
                                None
                            }
                        };
                        let l = lane_change.as_mut().and_then(|lc| lc.step(&s));
                        if let Some(l) = &l {
                            lc_output.publish(l.clone())?;
                        }
                        progress.done(ns_stamp, (merge, l));
                    }
                }
            }
        }
        rt.report(None)?;
    }
    rt.flush()?;
    log::info!("stopping after {} cycles", rt.counters.processed);
    Ok(())
}

fn main() -> std::process::ExitCode {
    match setup_node("risk_assessment", "/", std::env::args().skip(1)) {
        Ok(ns) => exit_with("risk_assessment", run(ns)),
        Err(e) => {
            eprintln!("risk_assessment: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
