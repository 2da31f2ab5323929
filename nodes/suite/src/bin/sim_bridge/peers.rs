//! Start-up: sim_bridge publishes step 0 only once the other nodes are there (the writers of
//! the command, the planner state and events, the readers of its output) and, with a
//! recorder, once the recorder reads every topic — so no node misses the first step and
//! the bag holds the whole run. A lockstep run then refuses to start while foreign writers
//! publish its topics on its domain ([`refuse_foreign_writers`]): an orphaned suite of an
//! earlier run would answer its steps.

use std::time::Duration;

use riskmerge_node::NodeError;
use riskmerge_node::topics;
use riskmerge_ros::{NodeHandle, Shutdown};
use riskmerge_run::PerceptionKind;

/// Waits until the other nodes are discovered (within `start_timeout_s` of wall time);
/// with `record`, also until the recorder subscribed to every topic; with `live`, until the
/// live view did too (one reader more on each: discovery counts readers, not whose they
/// are, so an unawaited live view would let a step go out before a node or the recorder
/// reads it).
pub fn wait_for_peers(
    node: &NodeHandle,
    perception: PerceptionKind,
    record: bool,
    live: bool,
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
    let readers = readers + usize::from(live);
    let mut ok = node.wait_until(|n| n.publisher_count(&command), 1, timeout, shutdown)
        && node.wait_until(|n| n.publisher_count(&state), 1, timeout, shutdown)
        && node.wait_until(|n| n.publisher_count(&events), 1, timeout, shutdown)
        && node.wait_until(
            |n| n.subscription_count(&input_topic),
            readers,
            timeout,
            shutdown,
        );
    if ok && (record || live) {
        // Readers besides the suite's own: the recorder's and the live view's (each
        // subscribes as it discovers). The counts below are the suite's own readers plus
        // the recorder's one.
        let extra = usize::from(live);
        let mut wanted = vec![
            (resolve(topics::GROUND_TRUTH)?, 1),
            (resolve(topics::SIM_EVENTS)?, 1),
            (command.clone(), 1),
            (events.clone(), 1),
            (resolve(topics::MERGE_RISK)?, 2),
            (state.clone(), 2),
            (resolve(riskmerge_ros::clock::CLOCK_TOPIC)?, 1),
            (resolve(topics::TF)?, 1),
            (resolve(topics::TF_STATIC)?, 1),
            (resolve(topics::SCENE_ROAD)?, 1),
            (resolve(topics::SCENE_MARKERS)?, 1),
        ];
        match perception {
            PerceptionKind::GroundTruth => {
                // `readers` already counts the live view's.
                wanted.push((input_topic.clone(), readers + 1 - extra));
                wanted.push((resolve(topics::ODOMETRY)?, 1));
            }
            // Perception reads /odom too.
            PerceptionKind::Sensors => wanted.push((resolve(topics::ODOMETRY)?, 2)),
        }
        for (topic, n) in &wanted {
            let n = n - usize::from(!record) + extra;
            ok = ok && node.wait_until(|h| h.subscription_count(topic), n, timeout, shutdown);
        }
        if !ok {
            let who = match (record, live) {
                (true, true) => "the recorder and the live view did",
                (true, false) => "the recorder did",
                _ => "the live view did",
            };
            return Err(NodeError::Run(format!(
                "record is {record}, live is {live}, but {who} not subscribe to every topic within {start_timeout_s} s"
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

/// How long discovery is given, once the suite's own nodes are there, to show writers of
/// another suite on the same domain (SPDP announces every participant at once on start).
const FOREIGN_SETTLE: Duration = Duration::from_millis(500);

/// Lockstep: an error naming every topic with more writers than the suite's own — `/clock`,
/// `/sim/ground_truth` (and, with ground-truth perception, `/perception/surroundings`) are
/// sim_bridge's alone; `/control/command`, `/planner/state` and `/planner/events` have one
/// writer each. Another writer answers or feeds the steps of this run (an orphaned node of
/// an earlier run on the same domain, another suite): the run would not be the one asked for.
pub fn refuse_foreign_writers(
    node: &NodeHandle,
    perception: PerceptionKind,
    shutdown: &Shutdown,
) -> Result<(), NodeError> {
    if shutdown.wait_timeout(FOREIGN_SETTLE) {
        return Ok(());
    }
    let mut expected = vec![
        (node.resolve_topic(riskmerge_ros::clock::CLOCK_TOPIC)?, 0),
        (node.resolve_topic(topics::GROUND_TRUTH)?, 0),
        (node.resolve_topic(topics::COMMAND)?, 1),
        (node.resolve_topic(topics::PLANNER_STATE)?, 1),
        (node.resolve_topic(topics::PLANNER_EVENTS)?, 1),
    ];
    if perception == PerceptionKind::GroundTruth {
        expected.push((node.resolve_topic(topics::SURROUNDINGS)?, 0));
    }
    let extra: Vec<String> = expected
        .iter()
        .filter_map(|(t, n)| {
            let have = node.publisher_count(t);
            (have > *n).then(|| format!("{t} ({have} writer(s), expected {n})"))
        })
        .collect();
    if extra.is_empty() {
        Ok(())
    } else {
        Err(NodeError::Run(format!(
            "foreign writers on this domain: {}; refusing to start a lockstep run (stop the other suite, e.g. an orphaned node of an earlier run, or use another --domain)",
            extra.join(", ")
        )))
    }
}
