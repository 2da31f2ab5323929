//! DDS demo for the interoperability test (tests/python/test_dds_interop.py).
//!
//! `riskmerge_ros_demo talk [--count N] [--period-ms MS] [--depth D] [--ros-args ...]` runs
//! node `demo_talker`, which every cycle `k` publishes `/clock` (1000 s + k * 0.1 s),
//! `/risk/merge` ([`merge_risk`]`(k)`), `/diagnostics` (check `heartbeat`) and logs
//! `demo_talker cycle k` to stderr and `/rosout`. `--count 0` (default) runs until
//! SIGINT/SIGTERM. `--depth D` gives `/clock` and `/risk/merge` reliable writers of history
//! depth D (default: the suite's `/clock` and state QoS), for a load test whose publisher must
//! not overwrite what a stalled reader has not yet acknowledged.
//!
//! `riskmerge_ros_demo listen [--count N] [--timeout-s S] [--ros-args ...]` runs node
//! `demo_listener`, which prints every `/risk/merge` sample as one JSON line on stdout
//! (`{"topic":"/risk/merge","sim_time_ns":T,"msg":{...}}`, `T` = its `/clock` time) and exits
//! 0 after N samples, 1 on timeout.
//!
//! `riskmerge_ros_demo pong` and `riskmerge_ros_demo ping [--count N] [--timeout-s S]`
//! measure round-trip latency (see [`ping`]).
//!
//! Exit status: 0 success, 1 run-time failure or timeout, 2 bad arguments or environment.

mod ping;

use std::io::Write;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use riskmerge_msgs::riskmerge_msgs::msg::{MergeRisk, SideRisk};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_params::RosArgs;
use riskmerge_ros::clock::to_msg_time;
use riskmerge_ros::{
    Check, ClockPublisher, Diagnostics, NodeHandle, RosError, RosTime, Shutdown, SimClock, qos,
    setup_node,
};

/// Sim time of cycle `k`: 1000 s + k * 0.1 s.
fn cycle_time(k: u32) -> RosTime {
    RosTime::from_nanos(1_000_000_000_000 + i64::from(k) * 100_000_000)
}

/// The `/risk/merge` sample of cycle `k` (binary fractions only, so text round trips exact).
fn merge_risk(k: u32) -> MergeRisk {
    let kf = f64::from(k);
    let lead = SideRisk {
        side: SideRisk::SIDE_LEAD,
        vehicle_seen: true,
        track_id: 10 + k,
        gap_m: 20.0 + 0.5 * kf,
        av_speed_mps: 25.0,
        av_accel_mps2: 0.25,
        other_speed_mps: 24.5,
        other_accel_mps2: -0.125,
        remaining_distance_m: 300.0 - kf,
        speed_dif_mps: -0.5,
        prior: 0.5,
        lik_risky: 0.25,
        lik_safe: 0.75,
        posterior: 0.25,
        posterior_rule: SideRisk::POSTERIOR_BAYES,
        ttc_s: 40.0 + kf,
        ttc_finite: true,
        ttc_threshold_s: 3.0,
        conflict: false,
    };
    let lag = SideRisk {
        side: SideRisk::SIDE_LAG,
        vehicle_seen: k.is_multiple_of(2),
        track_id: 100 + k,
        gap_m: -1.5 - 0.25 * kf,
        av_speed_mps: 25.0,
        av_accel_mps2: 0.25,
        other_speed_mps: 27.0,
        other_accel_mps2: 0.5,
        remaining_distance_m: 300.0 - kf,
        speed_dif_mps: 2.0,
        prior: 0.5,
        lik_risky: 0.0,
        lik_safe: 0.0,
        posterior: 1.0,
        posterior_rule: SideRisk::POSTERIOR_BOTH_ZERO_OVERLAP,
        ttc_s: f64::INFINITY,
        ttc_finite: false,
        ttc_threshold_s: 3.0,
        conflict: true,
    };
    MergeRisk {
        header: Header {
            stamp: to_msg_time(cycle_time(k)),
            frame_id: "av".to_owned(),
        },
        lead,
        lag,
        threshold: 0.8,
        safe_to_merge: k.is_multiple_of(3),
        risk_status: !k.is_multiple_of(3),
        cycle: k,
    }
}

struct Opts {
    count: u64,
    period: Duration,
    timeout: Duration,
    depth: Option<usize>,
}

/// Options after the mode word.
fn parse_opts(args: &[String]) -> Result<Opts, String> {
    let mut it = args.iter();
    let mut opts = Opts {
        count: 0,
        period: Duration::from_millis(100),
        timeout: Duration::from_secs(30),
        depth: None,
    };
    while let Some(flag) = it.next() {
        let mut value = |name: &str| -> Result<u64, String> {
            let v = it.next().ok_or(format!("{name} needs a value"))?;
            v.parse()
                .map_err(|_| format!("{name}: {v:?} is not a non-negative integer"))
        };
        match flag.as_str() {
            "--count" => opts.count = value("--count")?,
            "--period-ms" => opts.period = Duration::from_millis(value("--period-ms")?.max(1)),
            "--timeout-s" => opts.timeout = Duration::from_secs(value("--timeout-s")?),
            "--depth" => {
                let d = value("--depth")?;
                if !(1..=100_000).contains(&d) {
                    return Err(format!("--depth: {d} is not in 1..=100000"));
                }
                opts.depth = usize::try_from(d).ok();
            }
            other => return Err(format!("unknown option {other}")),
        }
    }
    Ok(opts)
}

fn talk(node: &mut NodeHandle, opts: &Opts, shutdown: &Shutdown) -> Result<(), RosError> {
    let (clock, risk) = match opts.depth {
        Some(d) => (
            ClockPublisher::with_qos(node, qos::reliable(d))?,
            node.publisher::<MergeRisk>("/risk/merge", qos::reliable(d))?,
        ),
        None => (
            ClockPublisher::new(node)?,
            node.publisher::<MergeRisk>("/risk/merge", qos::state())?,
        ),
    };
    let mut diag =
        Diagnostics::new(node)?.with_rates(Duration::from_millis(500), Duration::from_millis(100));
    log::info!(
        "{} ready on domain {}",
        node.fully_qualified_name(),
        node.context().env().domain_id
    );
    let mut k: u32 = 0;
    while (opts.count == 0 || u64::from(k) < opts.count) && !shutdown.is_requested() {
        let now = cycle_time(k);
        clock.publish(now)?;
        risk.publish(merge_risk(k))?;
        diag.update(
            Check::ok("heartbeat", format!("cycle {k}"))
                .with("cycle", k)
                .with("period_ms", opts.period.as_millis()),
        );
        diag.publish_if_due(now)?;
        log::info!("demo_talker cycle {k}");
        k = k.saturating_add(1);
        shutdown.wait_timeout(opts.period);
    }
    log::info!("demo_talker stopping after {k} cycles");
    Ok(())
}

fn listen(node: &mut NodeHandle, opts: &Opts, shutdown: &Shutdown) -> Result<bool, RosError> {
    let sim = SimClock::new(node)?;
    let risk = node.subscription::<MergeRisk>("/risk/merge", qos::state())?;
    log::info!(
        "{} listening on {}",
        node.fully_qualified_name(),
        risk.topic()
    );
    let deadline = Instant::now() + opts.timeout;
    let mut seen: u64 = 0;
    let stdout = std::io::stdout();
    while !shutdown.is_requested() && Instant::now() < deadline {
        let now = sim.now();
        match risk.take() {
            Ok(Some((msg, _info))) => {
                let line = serde_json::json!({
                    "topic": risk.topic(),
                    "sim_time_ns": now.nanos(),
                    "msg": msg,
                });
                let mut out = stdout.lock();
                if let Err(e) = writeln!(out, "{line}").and_then(|()| out.flush()) {
                    log::error!("cannot write to stdout: {e}");
                    return Ok(false);
                }
                seen += 1;
                if opts.count > 0 && seen >= opts.count {
                    return Ok(true);
                }
            }
            Ok(None) => {
                shutdown.wait_timeout(Duration::from_millis(5));
            }
            Err(e) => log::warn!("{e}"),
        }
    }
    Ok(opts.count == 0 || seen >= opts.count)
}

const USAGE: &str = "usage: riskmerge_ros_demo talk|listen|ping|pong [options] [--ros-args ...]";

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    // The mode is the first argument outside --ros-args; it picks the default node name.
    let mode = match RosArgs::parse(argv.iter().cloned()) {
        Ok((_, rest)) => rest.first().cloned().unwrap_or_default(),
        Err(e) => {
            eprintln!("riskmerge_ros_demo: {e}");
            return ExitCode::from(2);
        }
    };
    let name = match mode.as_str() {
        "talk" => "demo_talker",
        "listen" => "demo_listener",
        "ping" => "demo_ping",
        "pong" => "demo_pong",
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let mut setup = match setup_node(name, "/", argv) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("riskmerge_ros_demo: {e}");
            return ExitCode::from(e.exit_code());
        }
    };
    let opts = match parse_opts(&setup.args[1..]) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("riskmerge_ros_demo: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let node = &mut setup.node;
    let shutdown = &setup.shutdown;
    let result = match mode.as_str() {
        "talk" => talk(node, &opts, shutdown).map(|()| true),
        "listen" => listen(node, &opts, shutdown),
        "pong" => ping::pong(node, shutdown),
        _ => {
            let count = if opts.count == 0 { 1000 } else { opts.count };
            ping::ping(node, count, opts.timeout, shutdown)
        }
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!("riskmerge_ros_demo: timed out");
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("riskmerge_ros_demo: {e}");
            ExitCode::from(if e.is_config_error() { 2 } else { 1 })
        }
    }
}
