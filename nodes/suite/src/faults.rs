//! Fault injection on one topic, for the fault-injection tests of issue 7: the pure core of
//! the `fault_injector` relay node (no DDS, no wall clock).
//!
//! The relay sits between a publisher and its readers (`input_topic` -> `output_topic`,
//! any type, samples kept as raw CDR bytes). Outside the fault window `[start_s, end_s)`
//! (node clock) every sample is forwarded unchanged at once. Inside it, by `mode`:
//! - `drop`: each sample is dropped with probability `drop_probability` (a ChaCha8 stream
//!   seeded with `seed`, one draw per sample in the window: the same seed and input
//!   sequence give the same drop pattern);
//! - `freeze`: every sample is replaced by the last one seen before the window opened,
//!   byte for byte (a stuck sensor repeating its last output, stamp included); with none
//!   seen yet, the sample is dropped;
//! - `delay`: each sample is held and forwarded once the clock reaches its arrival time +
//!   `delay_s`, in arrival order. Samples held when the window closes are still released at
//!   their due time (a sample arriving after the window is forwarded at once, so it may
//!   overtake them). At most [`MAX_HELD`] samples are held; beyond that the oldest is
//!   discarded and counted;
//! - `pass`: no fault (a plain relay).
//!
//! The window is judged by the node clock, or, with `window_clock: input` (only for a relay
//! of `rosgraph_msgs/msg/Clock`), by the time each relayed `/clock` sample carries
//! ([`clock_ns_of`]): the relay then *is* the suite's `/clock` (sim_bridge's remapped to
//! `input_topic`), and `drop` with probability 1 stops the clock for the window.

use std::collections::VecDeque;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use riskmerge_params::{Checker, NodeConfig, Range};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Samples held at most in `delay` mode.
pub const MAX_HELD: usize = 10_000;

/// Shipped defaults of the `fault_injector` node (parameter-file text): node time is
/// `/clock`, as for the other suite nodes. The topics and the type have no default.
pub const DEFAULT_PARAM_FILE: &str =
    "fault_injector:\n  ros__parameters:\n    use_sim_time: true\n";
/// Name under which [`DEFAULT_PARAM_FILE`] is reported in errors.
pub const DEFAULT_PARAM_FILE_NAME: &str = "<fault_injector defaults>";

/// What happens to samples inside the fault window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum FaultMode {
    /// Forward everything.
    #[default]
    Pass,
    /// Drop each sample with `drop_probability`.
    Drop,
    /// Repeat the last sample seen before the window.
    Freeze,
    /// Forward each sample `delay_s` later.
    Delay,
}

impl FaultMode {
    /// The parameter value (`drop`).
    pub fn as_str(self) -> &'static str {
        match self {
            FaultMode::Pass => "pass",
            FaultMode::Drop => "drop",
            FaultMode::Freeze => "freeze",
            FaultMode::Delay => "delay",
        }
    }
}

/// Which clock the fault window is judged by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum WindowClock {
    /// The node clock (`use_sim_time`).
    #[default]
    Node,
    /// The time carried by the relayed `rosgraph_msgs/msg/Clock` samples.
    Input,
}

/// The type whose samples can carry the window's clock ([`WindowClock::Input`]).
pub const CLOCK_TYPE: &str = "rosgraph_msgs/msg/Clock";

/// The time (ns) of a raw `rosgraph_msgs/msg/Clock` sample (encapsulation header, then
/// `int32 sec`, `uint32 nanosec` in the header's byte order); `None` when the sample is too
/// short, of an unknown encapsulation, or its nanoseconds are not below 10⁹.
pub fn clock_ns_of(raw: &[u8]) -> Option<i64> {
    let (head, body) = (raw.get(..4)?, raw.get(4..12)?);
    let word = |b: &[u8]| -> [u8; 4] { [b[0], b[1], b[2], b[3]] };
    let (sec, nanosec) = match head[..2] {
        // CDR_LE / PL_CDR_LE
        [0, 1] | [0, 3] => (
            i32::from_le_bytes(word(&body[..4])),
            u32::from_le_bytes(word(&body[4..])),
        ),
        // CDR_BE / PL_CDR_BE
        [0, 0] | [0, 2] => (
            i32::from_be_bytes(word(&body[..4])),
            u32::from_be_bytes(word(&body[4..])),
        ),
        _ => return None,
    };
    (nanosec < 1_000_000_000).then(|| i64::from(sec) * 1_000_000_000 + i64::from(nanosec))
}

fn forever() -> f64 {
    f64::INFINITY
}

/// Parameters of the `fault_injector` node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FaultConfig {
    /// Topic read.
    pub input_topic: String,
    /// Topic written.
    pub output_topic: String,
    /// ROS type of both topics (`pkg/msg/Type`, a type of `riskmerge_msgs`' registry).
    #[serde(rename = "type")]
    pub msg_type: String,
    /// `pass`, `drop`, `freeze` or `delay`.
    #[serde(default)]
    pub mode: FaultMode,
    /// Window start (s, node clock).
    #[serde(default)]
    pub start_s: f64,
    /// Window end (s, node clock, exclusive; default: never).
    #[serde(default = "forever")]
    pub end_s: f64,
    /// `drop`: probability of dropping a sample.
    #[serde(default)]
    pub drop_probability: f64,
    /// `delay`: how long each sample is held (s, node clock).
    #[serde(default)]
    pub delay_s: f64,
    /// `drop`: seed of the drop draws.
    #[serde(default)]
    pub seed: u64,
    /// `node` or `input`: the clock the window is judged by ([`WindowClock`]).
    #[serde(default)]
    pub window_clock: WindowClock,
}

impl FaultConfig {
    /// A relay of `msg_type` from `input` to `output` in `mode` over `[start_s, end_s)`,
    /// with no drops and no delay.
    pub fn new(input: &str, output: &str, msg_type: &str, mode: FaultMode) -> Self {
        FaultConfig {
            input_topic: input.to_owned(),
            output_topic: output.to_owned(),
            msg_type: msg_type.to_owned(),
            mode,
            start_s: 0.0,
            end_s: forever(),
            drop_probability: 0.0,
            delay_s: 0.0,
            seed: 0,
            window_clock: WindowClock::Node,
        }
    }

    /// A one-line description of the fault (`delay 0.5 s on /risk/merge`).
    pub fn describe(&self) -> String {
        let what = match self.mode {
            FaultMode::Pass => "pass".to_owned(),
            FaultMode::Drop => format!("drop {:.1} %", self.drop_probability * 100.0),
            FaultMode::Freeze => "freeze".to_owned(),
            FaultMode::Delay => format!("delay {} s", self.delay_s),
        };
        format!("{what} on {}", self.input_topic)
    }
}

impl NodeConfig for FaultConfig {
    const NODE_NAME: &'static str = "fault_injector";

    fn validate(&self, c: &mut Checker) {
        for (key, topic) in [
            ("input_topic", &self.input_topic),
            ("output_topic", &self.output_topic),
        ] {
            c.rule(key, format!("{topic:?}"), !topic.is_empty(), "a topic name");
        }
        c.rule(
            "output_topic",
            &self.output_topic,
            self.output_topic != self.input_topic,
            "a topic other than input_topic",
        );
        c.rule(
            "type",
            &self.msg_type,
            riskmerge_msgs::find_type(&self.msg_type).is_some(),
            "a message type `pkg/msg/Type` of riskmerge_msgs",
        );
        c.rule(
            "window_clock",
            "input",
            self.window_clock == WindowClock::Node || self.msg_type == CLOCK_TYPE,
            &format!("`node` unless type is {CLOCK_TYPE}"),
        );
        c.range("start_s", self.start_s, Range::non_negative());
        c.rule(
            "end_s",
            self.end_s,
            self.end_s > self.start_s,
            &format!("> start_s ({})", self.start_s),
        );
        c.range("drop_probability", self.drop_probability, Range::unit());
        c.range("delay_s", self.delay_s, Range::closed(0.0, 3600.0));
    }
}

/// What the relay did so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FaultCounters {
    /// Samples received.
    pub received: u64,
    /// Samples sent (frozen copies and released delayed samples included).
    pub forwarded: u64,
    /// Samples received and not sent (`drop`, or `freeze` with nothing to repeat).
    pub dropped: u64,
    /// Frozen copies sent in place of a received sample.
    pub frozen: u64,
    /// Samples that were held (`delay`).
    pub delayed: u64,
    /// Held samples discarded because [`MAX_HELD`] were held.
    pub overflow: u64,
    /// Samples held now.
    pub held: u64,
}

/// Where the node clock is relative to the fault window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Before `start_s`.
    Before,
    /// In `[start_s, end_s)`.
    Active,
    /// At or after `end_s`.
    After,
}

/// The relay: feed it the samples and the clock, send what it returns.
#[derive(Debug)]
pub struct FaultRelay {
    mode: FaultMode,
    start_ns: i64,
    end_ns: Option<i64>,
    delay_ns: i64,
    drop_probability: f64,
    rng: ChaCha8Rng,
    last_before: Option<Vec<u8>>,
    held: VecDeque<(i64, Vec<u8>)>,
    capacity: usize,
    counters: FaultCounters,
}

fn to_ns(s: f64) -> i64 {
    // `as` saturates; the config is validated finite (end_s may be infinite).
    (s * 1e9).round() as i64
}

impl FaultRelay {
    /// The relay of `cfg` (holding at most [`MAX_HELD`] samples).
    pub fn new(cfg: &FaultConfig) -> Self {
        Self::with_capacity(cfg, MAX_HELD)
    }

    /// The relay of `cfg` holding at most `capacity` samples (at least 1).
    pub fn with_capacity(cfg: &FaultConfig, capacity: usize) -> Self {
        FaultRelay {
            mode: cfg.mode,
            start_ns: to_ns(cfg.start_s),
            end_ns: cfg.end_s.is_finite().then(|| to_ns(cfg.end_s)),
            delay_ns: to_ns(cfg.delay_s),
            drop_probability: cfg.drop_probability,
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            last_before: None,
            held: VecDeque::new(),
            capacity: capacity.max(1),
            counters: FaultCounters::default(),
        }
    }

    /// The phase at node time `now_ns`.
    pub fn phase(&self, now_ns: i64) -> Phase {
        if now_ns < self.start_ns {
            Phase::Before
        } else if self.end_ns.is_none_or(|end| now_ns < end) {
            Phase::Active
        } else {
            Phase::After
        }
    }

    /// Whether a fault is being applied at `now_ns` (never in `pass` mode).
    pub fn fault_active(&self, now_ns: i64) -> bool {
        self.mode != FaultMode::Pass && self.phase(now_ns) == Phase::Active
    }

    /// The counters.
    pub fn counters(&self) -> FaultCounters {
        FaultCounters {
            held: self.held.len() as u64,
            ..self.counters
        }
    }

    /// A sample `bytes` arrived at `now_ns`: the samples to send now, in order (held
    /// samples due by `now_ns` first).
    pub fn on_input(&mut self, now_ns: i64, bytes: Vec<u8>) -> Vec<Vec<u8>> {
        self.counters.received += 1;
        let mut out = self.release(now_ns);
        if !self.fault_active(now_ns) {
            if self.phase(now_ns) == Phase::Before {
                self.last_before = Some(bytes.clone());
            }
            out.push(bytes);
        } else {
            match self.mode {
                FaultMode::Pass => out.push(bytes),
                FaultMode::Drop => {
                    if self.rng.random::<f64>() < self.drop_probability {
                        self.counters.dropped += 1;
                    } else {
                        out.push(bytes);
                    }
                }
                FaultMode::Freeze => match &self.last_before {
                    Some(last) => {
                        self.counters.frozen += 1;
                        out.push(last.clone());
                    }
                    None => self.counters.dropped += 1,
                },
                FaultMode::Delay => {
                    if self.held.len() >= self.capacity {
                        self.held.pop_front();
                        self.counters.overflow += 1;
                    }
                    self.counters.delayed += 1;
                    self.held
                        .push_back((now_ns.saturating_add(self.delay_ns), bytes));
                    // A zero delay is due at once.
                    out.extend(self.release(now_ns));
                }
            }
        }
        self.counters.forwarded += out.len() as u64;
        out
    }

    /// The clock reads `now_ns`: the held samples now due, in arrival order.
    pub fn on_tick(&mut self, now_ns: i64) -> Vec<Vec<u8>> {
        let out = self.release(now_ns);
        self.counters.forwarded += out.len() as u64;
        out
    }

    fn release(&mut self, now_ns: i64) -> Vec<Vec<u8>> {
        let mut out = Vec::new();
        while self.held.front().is_some_and(|(due, _)| *due <= now_ns) {
            if let Some((_, b)) = self.held.pop_front() {
                out.push(b);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: i64 = 1_000_000_000;
    const MS: i64 = 1_000_000;

    fn cfg(mode: FaultMode, start_s: f64, end_s: f64) -> FaultConfig {
        FaultConfig {
            start_s,
            end_s,
            ..FaultConfig::new("/in", "/out", "sensor_msgs/msg/NavSatFix", mode)
        }
    }

    fn sample(i: u32) -> Vec<u8> {
        let mut v = vec![0, 1, 0, 0];
        v.extend_from_slice(&i.to_le_bytes());
        v
    }

    #[test]
    fn a_clock_sample_reads_as_its_time_in_either_byte_order() {
        // 12.5 s: sec 12 = 0x0000000c, nanosec 500000000 = 0x1dcd6500.
        let le = [0, 1, 0, 0, 0x0c, 0, 0, 0, 0x00, 0x65, 0xcd, 0x1d];
        let be = [0, 0, 0, 0, 0, 0, 0, 0x0c, 0x1d, 0xcd, 0x65, 0x00];
        assert_eq!(clock_ns_of(&le), Some(12_500_000_000));
        assert_eq!(clock_ns_of(&be), Some(12_500_000_000));
        // Negative seconds are times before the epoch, not huge ones.
        let neg = [0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0];
        assert_eq!(clock_ns_of(&neg), Some(-1_000_000_000));
        assert_eq!(clock_ns_of(&le[..11]), None, "short");
        let mut bad = le;
        bad[1] = 9;
        assert_eq!(clock_ns_of(&bad), None, "unknown encapsulation");
        let over = [0, 1, 0, 0, 0, 0, 0, 0, 0x00, 0xca, 0x9a, 0x3b]; // 10^9 ns
        assert_eq!(clock_ns_of(&over), None, "nanosec out of range");
    }

    #[test]
    fn the_input_clock_is_only_for_a_clock_relay() {
        let mut c = cfg(FaultMode::Drop, 1.0, 2.0);
        c.window_clock = WindowClock::Input;
        let mut k = Checker::new();
        c.validate(&mut k);
        let keys: Vec<_> = k.violations().iter().map(|v| v.key.as_str()).collect();
        assert_eq!(keys, ["window_clock"], "a NavSatFix carries no clock");
        c.msg_type = CLOCK_TYPE.to_owned();
        let mut k = Checker::new();
        c.validate(&mut k);
        assert!(k.violations().is_empty(), "{:?}", k.violations());
    }

    #[test]
    fn window_is_closed_at_start_and_open_at_end() {
        let r = FaultRelay::new(&cfg(FaultMode::Drop, 2.0, 5.0));
        assert_eq!(r.phase(2 * S - 1), Phase::Before);
        assert_eq!(r.phase(2 * S), Phase::Active);
        assert_eq!(r.phase(5 * S - 1), Phase::Active);
        assert_eq!(r.phase(5 * S), Phase::After);
        let forever = FaultRelay::new(&cfg(FaultMode::Drop, 0.0, f64::INFINITY));
        assert_eq!(forever.phase(0), Phase::Active);
        assert_eq!(forever.phase(i64::MAX), Phase::Active);
        let pass = FaultRelay::new(&cfg(FaultMode::Pass, 0.0, 10.0));
        assert!(!pass.fault_active(S));
    }

    #[test]
    fn drop_applies_only_inside_the_window() {
        let mut c = cfg(FaultMode::Drop, 1.0, 2.0);
        c.drop_probability = 1.0;
        let mut r = FaultRelay::new(&c);
        assert_eq!(r.on_input(S - 1, sample(1)), vec![sample(1)]);
        assert!(r.on_input(S, sample(2)).is_empty());
        assert!(r.on_input(2 * S - 1, sample(3)).is_empty());
        assert_eq!(r.on_input(2 * S, sample(4)), vec![sample(4)]);
        let k = r.counters();
        assert_eq!((k.received, k.forwarded, k.dropped), (4, 2, 2));
    }

    #[test]
    fn drop_rate_matches_the_probability_and_the_seed_fixes_the_pattern() {
        let n = 10_000u32;
        let p = 0.3;
        let pattern = |seed: u64| -> Vec<bool> {
            let mut c = cfg(FaultMode::Drop, 0.0, f64::INFINITY);
            c.drop_probability = p;
            c.seed = seed;
            let mut r = FaultRelay::new(&c);
            (0..n)
                .map(|i| r.on_input(i64::from(i) * 20 * MS, sample(i)).is_empty())
                .collect()
        };
        let a = pattern(7);
        let dropped = a.iter().filter(|d| **d).count() as f64;
        // Binomial(10000, 0.3): mean 3000, sd sqrt(10000 * 0.3 * 0.7) = 45.8; allow 4.4 sd.
        assert!((dropped - 3000.0).abs() < 200.0, "{dropped} dropped");
        assert_eq!(a, pattern(7));
        assert_ne!(a, pattern(8));
    }

    #[test]
    fn freeze_repeats_the_last_sample_before_the_window() {
        let mut r = FaultRelay::new(&cfg(FaultMode::Freeze, 1.0, 2.0));
        r.on_input(100 * MS, sample(1));
        r.on_input(900 * MS, sample(2));
        for (t, i) in [(S, 3), (1500 * MS, 4)] {
            assert_eq!(r.on_input(t, sample(i)), vec![sample(2)]);
        }
        assert_eq!(r.on_input(2 * S, sample(5)), vec![sample(5)]);
        let k = r.counters();
        assert_eq!((k.received, k.forwarded, k.frozen, k.dropped), (5, 5, 2, 0));
        // Nothing seen before the window: nothing to repeat.
        let mut empty = FaultRelay::new(&cfg(FaultMode::Freeze, 0.0, 1.0));
        assert!(empty.on_input(0, sample(1)).is_empty());
        assert_eq!(empty.counters().dropped, 1);
    }

    #[test]
    fn delay_releases_in_order_at_the_due_time() {
        let mut c = cfg(FaultMode::Delay, 1.0, 2.0);
        c.delay_s = 0.5;
        let mut r = FaultRelay::new(&c);
        assert_eq!(r.on_input(900 * MS, sample(0)), vec![sample(0)]);
        assert!(r.on_input(S, sample(1)).is_empty());
        assert!(r.on_input(1200 * MS, sample(2)).is_empty());
        assert_eq!(r.counters().held, 2);
        assert!(r.on_tick(1500 * MS - 1).is_empty());
        assert_eq!(r.on_tick(1500 * MS), vec![sample(1)]);
        assert!(r.on_tick(1699 * MS).is_empty());
        // Sample 2 (due at 1.7 s) goes before sample 3 is held (due at 2.4 s).
        assert_eq!(r.on_input(1900 * MS, sample(3)), vec![sample(2)]);
        let k = r.counters();
        assert_eq!((k.delayed, k.held, k.forwarded), (3, 1, 3));
        // After the window: a new sample goes at once; sample 3 is still held to its time.
        assert_eq!(r.on_input(2 * S, sample(4)), vec![sample(4)]);
        assert!(r.on_tick(2399 * MS).is_empty());
        assert_eq!(r.on_tick(2400 * MS), vec![sample(3)]);
        let k = r.counters();
        assert_eq!((k.received, k.forwarded, k.delayed, k.held), (5, 5, 3, 0));
    }

    #[test]
    fn zero_delay_forwards_at_once() {
        let mut r = FaultRelay::new(&cfg(FaultMode::Delay, 0.0, 1.0));
        assert_eq!(r.on_input(10, sample(1)), vec![sample(1)]);
        assert_eq!(r.counters().held, 0);
    }

    #[test]
    fn held_samples_are_bounded_and_the_oldest_is_discarded() {
        let mut c = cfg(FaultMode::Delay, 0.0, f64::INFINITY);
        c.delay_s = 10.0;
        let mut r = FaultRelay::with_capacity(&c, 3);
        for i in 0..5u32 {
            assert!(r.on_input(i64::from(i) * MS, sample(i)).is_empty());
        }
        let k = r.counters();
        assert_eq!((k.delayed, k.held, k.overflow), (5, 3, 2));
        assert_eq!(r.on_tick(20 * S), vec![sample(2), sample(3), sample(4)]);
        assert_eq!(FaultRelay::new(&c).capacity, MAX_HELD);
    }

    #[test]
    fn config_checks_name_the_key() {
        let check = |c: &FaultConfig| {
            let mut k = Checker::new();
            c.validate(&mut k);
            k.into_violations()
                .into_iter()
                .map(|v| v.key)
                .collect::<Vec<_>>()
        };
        let ok = cfg(FaultMode::Delay, 1.0, 2.0);
        assert!(check(&ok).is_empty());
        let mut bad = ok.clone();
        bad.drop_probability = 1.5;
        assert_eq!(check(&bad), ["drop_probability"]);
        let mut bad = ok.clone();
        bad.end_s = 1.0;
        assert_eq!(check(&bad), ["end_s"]);
        let mut bad = ok.clone();
        bad.msg_type = "sensor_msgs/msg/NoSuchType".to_owned();
        assert_eq!(check(&bad), ["type"]);
        let mut bad = ok.clone();
        bad.output_topic = "/in".to_owned();
        bad.delay_s = -0.1;
        bad.start_s = f64::NAN;
        assert_eq!(check(&bad), ["output_topic", "start_s", "end_s", "delay_s"]);
    }

    #[test]
    fn parameters_load_from_the_command_line_with_sim_time_by_default() {
        use riskmerge_node::params::load_for;
        use riskmerge_params::RosArgs;
        let defaults = (DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME);
        let load = |extra: &[&str]| {
            let mut a = vec!["--ros-args"];
            for p in extra {
                a.extend(["-p", p]);
            }
            let args = RosArgs::parse(a).unwrap().0;
            load_for::<FaultConfig>("/fault_gps", "fault_gps", &args, defaults)
        };
        let l = load(&[
            "input_topic:=/sensors/gps/fix",
            "output_topic:=/faulty/gps",
            "type:=sensor_msgs/msg/NavSatFix",
            "mode:=delay",
            "delay_s:=0.5",
            "start_s:=3.0",
            "fault_gps:seed:=9",
            "suite.rate_hz:=20.0",
        ])
        .unwrap();
        assert!(l.use_sim_time);
        let c = l.config;
        assert_eq!(
            (c.mode, c.delay_s, c.start_s, c.seed),
            (FaultMode::Delay, 0.5, 3.0, 9)
        );
        assert_eq!(c.end_s, f64::INFINITY);
        assert_eq!(c.describe(), "delay 0.5 s on /sensors/gps/fix");
        let e = load(&["output_topic:=/o", "type:=sensor_msgs/msg/NavSatFix"]).unwrap_err();
        assert!(e.to_string().contains("`input_topic`"), "{e}");
        let e = load(&[
            "input_topic:=/i",
            "output_topic:=/o",
            "type:=sensor_msgs/msg/NavSatFix",
            "mode:=stutter",
        ])
        .unwrap_err();
        assert!(e.to_string().contains("`mode`"), "{e}");
        let e = load(&[
            "input_topic:=/i",
            "output_topic:=/o",
            "type:=sensor_msgs/msg/NavSatFix",
            "drop_probability:=1.5",
        ])
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`-p drop_probability:=1.5`") && e.contains("allowed [0, 1]"),
            "{e}"
        );
    }
}
