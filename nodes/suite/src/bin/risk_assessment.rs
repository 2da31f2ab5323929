//! `risk_assessment`: `/perception/surroundings` -> `/risk/merge` (`MergeRisk`, both sides'
//! inputs, prior, likelihoods, posterior, threshold, vehicle-seen flags) every cycle, with
//! `riskmerge_risk_assessment::stage::RiskStage` (the in-process runner's code).
//!
//! Every `Surroundings` is processed once, in stamp order; a resent stamp is answered with
//! the cached message; an older one is ignored. A sample failing the stage's plausibility
//! check (`riskmerge_msgs::checks`) or with a non-finite value is rejected (WARN, counted on
//! `/diagnostics`) and nothing is published for it, as in the in-process runner (the planner
//! then sees no risk for that cycle). The lane-change risk (`/risk/lane_change`) is
//! published by the planner, which computes it.

use std::time::Duration;

use riskmerge_msgs::riskmerge_msgs::msg::{MergeRisk, Surroundings};
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_risk_assessment::config::{DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME};
use riskmerge_risk_assessment::stage::RiskStage;
use riskmerge_ros::setup_node;
use riskmerge_suite::lockstep::{Progress, Seen, stamp_ns};
use riskmerge_suite::runtime::{Fail, Runtime, exit_with};
use riskmerge_suite::suite_params::load;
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
    let node = &mut ns.node;
    let input = node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let output = node.publisher::<MergeRisk>(topics::MERGE_RISK, topics::pipeline())?;
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    let mut ticker = Ticker::new(Duration::from_millis(100));
    let mut progress: Progress<Option<MergeRisk>> = Progress::default();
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
                        if let Some(m) = cached {
                            output.publish(m.clone())?;
                        }
                    }
                    Seen::Fresh => {
                        rt.counters.processed += 1;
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
                        progress.done(ns_stamp, merge);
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
