//! `recorder`: records every topic of the suite (or those its parameters list) into an MCAP
//! bag, as raw CDR, until SIGINT/SIGTERM; then finishes the bag and logs per-topic counts.
//!
//! Usage: `recorder [--ros-args --params-file config/recorder.param.yaml -p name:=value ...]`
//!
//! Topics are found by polling the DDS graph (`discovery_period_s`); each is subscribed with
//! the QoS that matches all its publishers. Log time is the receive wall time (with
//! `use_sim_time`, the last `/clock` time received; samples that arrive before the first
//! `/clock` are held and written with its time); publish time is the sample's DDS source
//! timestamp (the log time when absent). The recorder's own `/rosout`
//! writer is not in the graph it sees, so its own log is not recorded.
//!
//! At shutdown it logs, per topic, the messages written and what the DDS writers' sequence
//! numbers say about loss (`riskmerge_recorder::sequence`): samples a writer sent that never
//! arrived (`gaps`) and samples it wrote before the recorder matched it (`before_first`).
//!
//! Stdout: the bag path on start (`bag: PATH`), and at the end one JSON line
//! `{"bag": PATH, "counts": {"/topic": n, ...}, "writers": {"/topic": [{"gid", "first",
//! "last", "received", "gaps"}, ...]}, "gaps": total}`. Exit status: 0 after a clean stop, 1
//! on a run-time failure, 2 on bad parameters or environment, [`EXIT_NO_SPACE`] (3) when the
//! file system filled up (ENOSPC/EDQUOT): recording stops, what was received is written and
//! the bag finished if the space allows (else it is left for `riskmerge bag recover`), and
//! the final JSON line carries `"no_space": true`. `launch-scripts/run_suite.sh --respawn`
//! does not restart a recorder that exits with 3 more than a few times, with back-off.
//!
//! The recorder's own `/diagnostics` are written into the bag directly when published
//! (RustDDS does not deliver a participant's own samples to its readers).

mod session;

use std::io::Write;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use riskmerge_node::help::{self, NodeHelp};
use riskmerge_recorder::config::Scope;
use riskmerge_recorder::metadata::metadata_yaml;
use riskmerge_recorder::naming::{bag_name, output_paths};
use riskmerge_recorder::{BagWriter, OutputForm, RecorderConfig};
use riskmerge_ros::{Check, Diagnostics, RosTime, setup_node};
use session::{Session, SessionError, wall_ns};

/// Exit status when the file system is full (see the module documentation).
const EXIT_NO_SPACE: u8 = 3;

/// Why `run` failed.
enum Failure {
    /// Anything else: exit 1.
    Other(String),
    /// No space left: exit [`EXIT_NO_SPACE`].
    NoSpace(String),
}

impl From<String> for Failure {
    fn from(s: String) -> Self {
        Failure::Other(s)
    }
}

impl From<SessionError> for Failure {
    fn from(e: SessionError) -> Self {
        if e.is_no_space() {
            Failure::NoSpace(e.to_string())
        } else {
            Failure::Other(e.to_string())
        }
    }
}

fn help() -> Result<NodeHelp, String> {
    Ok(NodeHelp {
        name: "recorder",
        summary: "records every topic of the graph (or those its parameters select) into an \
                  MCAP bag (ROS 2 profile, rosbag2 directory or one file), as raw CDR",
        topics: help::standard_topics(true),
        params: vec![help::params_of::<RecorderConfig>()?],
        notes: vec![
            "Topics: every topic any writer publishes, found in the DDS graph, each read with \
             the QoS its writers offer. Stdout: `bag: PATH` at start, one JSON line of counts \
             and per-writer losses at the end. Exit 3: the disk filled up (the bag is \
             finished if the space allows). Shipped file: config/recorder.param.yaml.",
        ],
    })
}

fn main() -> ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    let mut setup = match setup_node("recorder", "/", std::env::args().skip(1)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("recorder: {e}");
            return ExitCode::from(e.exit_code());
        }
    };
    if let Some(extra) = setup.args.first() {
        eprintln!("recorder: unexpected argument `{extra}` (parameters go after --ros-args)");
        return ExitCode::from(2);
    }
    let fqn = setup.node.fully_qualified_name();
    // Its readers follow the writers' offers; `qos_overrides.<topic>.subscription.*` sets
    // a topic's reader outright.
    let config = match setup
        .ros_args
        .params_for(&fqn, "recorder", "family")
        .and_then(|mut set| {
            let overrides = riskmerge_ros::QosOverrides::take_from(&mut set, &fqn)?;
            setup.node.set_qos_overrides(overrides);
            RecorderConfig::from_sets(set)
        }) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("recorder: {e}");
            return ExitCode::from(2);
        }
    };
    // `ros2 param list|get|describe /recorder`: the loaded config, read-only.
    let served = riskmerge_node::params::served(&fqn, &config)
        .map_err(|e| e.to_string())
        .and_then(|t| setup.node.serve_parameters(t).map_err(|e| e.to_string()));
    if let Err(e) = served {
        eprintln!("recorder: parameter services: {e}");
        return ExitCode::from(1);
    }
    match run(&mut setup, config) {
        Ok(None) => ExitCode::SUCCESS,
        Ok(Some(e)) | Err(Failure::NoSpace(e)) => {
            log::error!("disk full: {e}");
            eprintln!("recorder: disk full: {e}");
            ExitCode::from(EXIT_NO_SPACE)
        }
        Err(Failure::Other(e)) => {
            log::error!("{e}");
            eprintln!("recorder: {e}");
            ExitCode::from(1)
        }
    }
}

/// Records until shutdown; `Ok(Some(why))` when it stopped early because the disk is full
/// (the bag was finished nevertheless).
fn run(
    setup: &mut riskmerge_ros::NodeSetup,
    config: RecorderConfig,
) -> Result<Option<String>, Failure> {
    let name = if config.bag_name.is_empty() {
        bag_name(wall_ns() / 1_000_000_000)
    } else {
        config.bag_name.clone()
    };
    let (root, file) = output_paths(&config.output_dir(), &name, config.form);
    if let Some(parent) = file.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    // Never overwrite a bag: an existing file, or a directory holding anything else.
    let occupied = match config.form {
        OutputForm::File => file.exists(),
        OutputForm::Directory => std::fs::read_dir(&root).is_ok_and(|mut it| it.next().is_some()),
    };
    if occupied {
        return Err(format!("{}: a bag of that name exists", root.display()).into());
    }
    let writer = BagWriter::create(&file, config.writer_options()).map_err(|e| {
        if e.is_no_space() {
            Failure::NoSpace(e.to_string())
        } else {
            Failure::Other(e.to_string())
        }
    })?;
    println!("bag: {}", root.display());
    let _ = std::io::stdout().flush();
    log::info!("recording into {}", file.display());

    let discovery = Duration::from_secs_f64(config.discovery_period_s);
    let idle = Duration::from_millis(u64::try_from(config.poll_period_ms).unwrap_or(2));
    let form = config.form;
    let scope = Scope {
        namespace: setup.node.namespace().to_owned(),
        clock_topic: setup
            .node
            .resolve_topic(riskmerge_ros::clock::CLOCK_TOPIC)
            .map_err(|e| e.to_string())?,
    };
    let mut session = Session::new(config, scope, writer);
    let shutdown = setup.shutdown.clone();
    let mut next_discovery = Instant::now();
    // `recording` on /diagnostics: sim_bridge's watchdog notices a recorder that went silent.
    let mut diagnostics = Diagnostics::new(&mut setup.node).map_err(|e| e.to_string())?;
    let bag_path = root.display().to_string();
    let diagnostics_qos = riskmerge_ros::qos::diagnostics();
    let mut no_space: Option<String> = None;
    while !shutdown.is_requested() {
        let (messages, topics) = session.totals();
        diagnostics.update(
            Check::ok("recording", format!("recording into {bag_path}"))
                .with("messages", messages)
                .with("topics", topics),
        );
        let now = RosTime::from_nanos(i64::try_from(session.now_ns()).unwrap_or(i64::MAX));
        let step = (|| -> Result<u64, SessionError> {
            if diagnostics.state().is_due(now) {
                let own = riskmerge_msgs::to_cdr(&diagnostics.state().to_message(now));
                match diagnostics.publish_now(now) {
                    Ok(()) => session.write_own(
                        riskmerge_ros::diagnostics::DIAGNOSTICS_TOPIC,
                        "diagnostic_msgs/msg/DiagnosticArray",
                        &diagnostics_qos,
                        own,
                    )?,
                    Err(e) => log::warn!("{e}"),
                }
            }
            if Instant::now() >= next_discovery {
                session.discover(&mut setup.node)?;
                next_discovery = Instant::now() + discovery;
            }
            session.drain()
        })();
        match step {
            Ok(0) => {
                shutdown.wait_timeout(idle);
            }
            Ok(_) => {}
            Err(e) if e.is_no_space() => {
                // Stop taking samples; finish below with what was written.
                log::error!("disk full: {e}; stopping and finishing the bag");
                no_space = Some(e.to_string());
                break;
            }
            Err(e) => return Err(Failure::Other(e.to_string())),
        }
    }
    if no_space.is_none() {
        // Samples that arrived while stopping.
        std::thread::sleep(Duration::from_millis(50));
        if let Err(e) = session.drain() {
            if !e.is_no_space() {
                return Err(e.into());
            }
            no_space = Some(e.to_string());
        }
    }
    let counts = session.counts();
    let summary = match session.finish() {
        Ok(s) => s,
        // After a full disk the writer refuses further writes: any error is that one.
        Err(e) if e.is_no_space() || no_space.is_some() => {
            let why = no_space.unwrap_or_else(|| e.to_string());
            return Err(Failure::NoSpace(format!(
                "{why}; the bag {} is unfinished (`riskmerge bag recover` rewrites it \
                 elsewhere)",
                root.display()
            )));
        }
        Err(e) => return Err(e.into()),
    };
    if form == OutputForm::Directory {
        let file_name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let yaml = root.join(riskmerge_recorder::bag::METADATA_FILE);
        if let Err(e) = std::fs::write(&yaml, metadata_yaml(&summary, &file_name)) {
            let text = format!("{}: {e}", yaml.display());
            if no_space.is_some() || e.raw_os_error() == Some(28) {
                return Err(Failure::NoSpace(text));
            }
            return Err(Failure::Other(text));
        }
    }
    let mut json = serde_json::Map::new();
    let mut writers = serde_json::Map::new();
    let mut total_gaps = 0u64;
    for c in &counts {
        let (gaps, before) = (c.sequences.gaps(), c.sequences.before_first());
        total_gaps += gaps;
        let line = format!(
            "recorded {} message(s) on {} ({} writer(s); {gaps} lost in sequence gaps, {before} written before the first received)",
            c.count,
            c.topic,
            c.sequences.writers().count()
        );
        if gaps > 0 {
            log::warn!("{line}");
        } else {
            log::info!("{line}");
        }
        json.insert(c.topic.clone(), serde_json::Value::from(c.count));
        let spans: Vec<serde_json::Value> = c
            .sequences
            .writers()
            .map(|(gid, w)| {
                serde_json::json!({"gid": format!("{gid:?}"), "first": w.first, "last": w.last,
                    "received": w.received, "gaps": w.gaps()})
            })
            .collect();
        writers.insert(c.topic.clone(), serde_json::Value::from(spans));
    }
    log::info!(
        "bag {} finished: {} message(s) on {} topic(s)",
        root.display(),
        summary.message_count(),
        counts.len()
    );
    let line = serde_json::json!({"bag": root.display().to_string(), "counts": json,
        "writers": writers, "gaps": total_gaps, "no_space": no_space.is_some()});
    println!("{line}");
    let _ = std::io::stdout().flush();
    Ok(no_space)
}
