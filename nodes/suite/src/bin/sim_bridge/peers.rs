//! Start-up: sim_bridge publishes step 0 only once the other nodes are there (the writers of
//! the command, the planner state and events, the readers of its output) and, with a
//! recorder, once the recorder reads every topic — so no node misses the first step and
//! the bag holds the whole run.

use std::time::Duration;

use riskmerge_node::NodeError;
use riskmerge_node::topics;
use riskmerge_ros::{NodeHandle, Shutdown};
use riskmerge_run::PerceptionKind;

/// Waits until the other nodes are discovered (within `start_timeout_s` of wall time);
/// with `record`, also until the recorder subscribed to every topic.
pub fn wait_for_peers(
    node: &NodeHandle,
    perception: PerceptionKind,
    record: bool,
    start_timeout_s: f64,
    shutdown: &Shutdown,
) -> Result<(), NodeError> {
    let timeout = Duration::from_secs_f64(start_timeout_s);
    let resolve = |t: &str| node.resolve_topic(t);
    let command = resolve(topics::COMMAND)?;
    let state = resolve(topics::PLANNER_STATE)?;
    let events = resolve(topics::PLANNER_EVENTS)?;
    let (input_topic, readers) = match perception {
        // risk_assessment, planner and controller read the surroundings.
        PerceptionKind::GroundTruth => (resolve(topics::SURROUNDINGS)?, 3),
        PerceptionKind::Sensors => (resolve(topics::GPS)?, 1),
    };
    let mut ok = node.wait_until(|n| n.publisher_count(&command), 1, timeout, shutdown)
        && node.wait_until(|n| n.publisher_count(&state), 1, timeout, shutdown)
        && node.wait_until(|n| n.publisher_count(&events), 1, timeout, shutdown)
        && node.wait_until(
            |n| n.subscription_count(&input_topic),
            readers,
            timeout,
            shutdown,
        );
    if ok && record {
        // Readers besides the suite's own: the recorder's (it subscribes as it discovers).
        let mut wanted = vec![
            (resolve(topics::GROUND_TRUTH)?, 1),
            (resolve(topics::SIM_EVENTS)?, 1),
            (command.clone(), 1),
            (events.clone(), 1),
            (resolve(topics::MERGE_RISK)?, 2),
            (state.clone(), 2),
            (resolve(riskmerge_ros::clock::CLOCK_TOPIC)?, 1),
        ];
        if perception == PerceptionKind::GroundTruth {
            wanted.push((input_topic.clone(), readers + 1));
        }
        for (topic, n) in &wanted {
            ok = ok && node.wait_until(|h| h.subscription_count(topic), *n, timeout, shutdown);
        }
        if !ok {
            return Err(NodeError::Run(format!(
                "record is true but the recorder did not subscribe to every topic within {start_timeout_s} s"
            )));
        }
    }
    if ok || shutdown.is_requested() {
        Ok(())
    } else {
        Err(NodeError::Run(format!(
            "the other nodes were not discovered within {start_timeout_s} s (need writers of {command}, {state}, {events} and {readers} reader(s) of {input_topic})"
        )))
    }
}
