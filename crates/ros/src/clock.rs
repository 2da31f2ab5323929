//! `/clock` (`rosgraph_msgs/msg/Clock`) and the node clock.
//!
//! `use_sim_time` semantics as in ROS 2: with `use_sim_time: true` a node's time is the last
//! `/clock` value received, and zero until the first one arrives; with `false` it is the
//! system (wall) clock. The value may jump backwards (a bag replay that loops); those jumps are
//! counted, not hidden. The sim bridge publishes with [`ClockPublisher`]; every other node
//! asks a [`Clock`].

use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::rosgraph_msgs::msg::Clock as ClockMsg;
use riskmerge_params::{ParamSet, ParamValue};
use ros2_client::QosProfile;

use crate::error::RosError;
use crate::node::NodeHandle;
use crate::pubsub::{RosPublisher, RosSubscription};
use crate::qos;
use crate::shutdown::Shutdown;
use crate::time::RosTime;

/// The `/clock` topic name (remappable like any other).
pub const CLOCK_TOPIC: &str = "/clock";

/// Name of the ROS parameter that selects simulated time.
pub const USE_SIM_TIME: &str = "use_sim_time";

/// The `use_sim_time` parameter of a node's parameters: `false` when absent, an error when
/// it is not a bool.
pub fn use_sim_time(params: &ParamSet) -> Result<bool, RosError> {
    match params.get(USE_SIM_TIME) {
        None => Ok(false),
        Some(p) => match &p.value {
            ParamValue::Bool(b) => Ok(*b),
            other => Err(RosError::Parameter {
                name: USE_SIM_TIME.to_owned(),
                origin: p.origin.to_string(),
                reason: format!("expected true or false, got {other:?}"),
            }),
        },
    }
}

/// `builtin_interfaces/msg/Time` from a [`RosTime`].
pub fn to_msg_time(t: RosTime) -> Time {
    let (sec, nanosec) = t.to_sec_nanosec();
    Time { sec, nanosec }
}

/// [`RosTime`] from `builtin_interfaces/msg/Time`.
pub fn from_msg_time(t: &Time) -> RosTime {
    RosTime::from_sec_nanosec(t.sec, t.nanosec)
}

/// Writes `/clock`.
pub struct ClockPublisher {
    publisher: RosPublisher<ClockMsg>,
}

impl ClockPublisher {
    /// A `/clock` writer with [`qos::clock_publisher`].
    pub fn new(node: &mut NodeHandle) -> Result<Self, RosError> {
        Ok(Self {
            publisher: node.publisher(CLOCK_TOPIC, qos::clock_publisher())?,
        })
    }

    /// A `/clock` writer with another QoS (e.g. a deeper history for a load test).
    pub fn with_qos(node: &mut NodeHandle, qos: QosProfile) -> Result<Self, RosError> {
        Ok(Self {
            publisher: node.publisher(CLOCK_TOPIC, qos)?,
        })
    }

    /// Publishes the simulation time `t`.
    pub fn publish(&self, t: RosTime) -> Result<(), RosError> {
        self.publisher.publish(ClockMsg {
            clock: to_msg_time(t),
        })
    }

    /// The underlying publisher.
    pub fn publisher(&self) -> &RosPublisher<ClockMsg> {
        &self.publisher
    }
}

/// Guards the node clock against a single far-future `/clock` sample: a sample more than
/// `max_jump_ns` ahead of the current time is held back as a candidate and taken only when
/// the next sample confirms the new timeline (is at or after it); a sample back near the
/// current time discards the candidate. So one bad sample never moves the node's time (and
/// with it every freshness judgement) far ahead, while a real jump (a bag replay seeking
/// forward) is taken one sample late. Backward jumps are taken at once (and counted).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JumpGuard {
    max_jump_ns: Option<i64>,
    pending: Option<RosTime>,
    spikes: u64,
}

impl JumpGuard {
    /// A guard holding back forward jumps beyond `max_jump_ns` (`None`: none held back).
    pub fn new(max_jump_ns: Option<i64>) -> Self {
        JumpGuard {
            max_jump_ns,
            ..JumpGuard::default()
        }
    }

    /// Whether sample `t` becomes the node's time, given the current time `current`.
    pub fn admit(&mut self, current: Option<RosTime>, t: RosTime) -> bool {
        let (Some(cur), Some(max)) = (current, self.max_jump_ns) else {
            return true;
        };
        if t.nanos().saturating_sub(cur.nanos()) <= max {
            self.pending = None;
            return true;
        }
        match self.pending {
            Some(p) if t >= p => {
                self.pending = None;
                true
            }
            _ => {
                self.pending = Some(t);
                self.spikes += 1;
                false
            }
        }
    }

    /// Samples held back so far.
    pub fn held_back(&self) -> u64 {
        self.spikes
    }
}

#[derive(Debug, Default)]
struct SimState {
    latest: Option<RosTime>,
    guard: JumpGuard,
}

/// Simulated time from `/clock`.
pub struct SimClock {
    subscription: RosSubscription<ClockMsg>,
    state: Mutex<SimState>,
    backward_jumps: AtomicU64,
    received: AtomicU64,
}

impl SimClock {
    /// Subscribes `/clock` as ROS 2 does ([`qos::clock_subscription`]: best effort, depth 1).
    pub fn new(node: &mut NodeHandle) -> Result<Self, RosError> {
        Self::with_qos(node, qos::clock_subscription())
    }

    /// Subscribes `/clock` with another QoS (e.g. [`qos::reliable`] in lockstep runs).
    pub fn with_qos(node: &mut NodeHandle, qos: QosProfile) -> Result<Self, RosError> {
        Ok(Self {
            subscription: node.subscription(CLOCK_TOPIC, qos)?,
            state: Mutex::new(SimState::default()),
            backward_jumps: AtomicU64::new(0),
            received: AtomicU64::new(0),
        })
    }

    /// Holds back forward jumps beyond `max_jump_ns` until a second sample confirms them
    /// ([`JumpGuard`]).
    pub fn guard_jumps(&self, max_jump_ns: i64) {
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        state.guard = JumpGuard::new(Some(max_jump_ns));
    }

    fn record(&self, state: &mut SimState, t: RosTime) {
        self.received.fetch_add(1, Ordering::Relaxed);
        if !state.guard.admit(state.latest, t) {
            return;
        }
        if state.latest.is_some_and(|prev| t < prev) {
            self.backward_jumps.fetch_add(1, Ordering::Relaxed);
        }
        state.latest = Some(t);
    }

    /// Reads every pending `/clock` sample; returns the newest time if one arrived.
    pub fn poll(&self) -> Option<RosTime> {
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        let mut newest = None;
        loop {
            match self.subscription.take() {
                Ok(Some((msg, _))) => {
                    let t = from_msg_time(&msg.clock);
                    self.record(&mut state, t);
                    newest = state.latest;
                }
                Ok(None) => return newest,
                Err(e) => log::debug!("{e}"),
            }
        }
    }

    /// Current simulated time: the newest `/clock` value, zero before the first.
    pub fn now(&self) -> RosTime {
        self.poll();
        self.latest().unwrap_or(RosTime::ZERO)
    }

    /// The newest value received so far, without reading new samples.
    pub fn latest(&self) -> Option<RosTime> {
        self.state.lock().unwrap_or_else(|p| p.into_inner()).latest
    }

    /// Waits for the next `/clock` sample and returns its time.
    pub async fn next(&self) -> Result<RosTime, RosError> {
        let (msg, _) = self.subscription.recv().await?;
        let t = from_msg_time(&msg.clock);
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        self.record(&mut state, t);
        Ok(t)
    }

    /// Blocks until a first `/clock` value arrives, the timeout passes or shutdown is
    /// requested.
    pub fn wait_for_first(&self, timeout: Duration, shutdown: &Shutdown) -> Option<RosTime> {
        let deadline = Instant::now() + timeout;
        loop {
            self.poll();
            if let Some(t) = self.latest() {
                return Some(t);
            }
            if Instant::now() >= deadline || shutdown.wait_timeout(Duration::from_millis(5)) {
                return None;
            }
        }
    }

    /// How often time went backwards.
    pub fn backward_jumps(&self) -> u64 {
        self.backward_jumps.load(Ordering::Relaxed)
    }

    /// How many `/clock` samples were read.
    pub fn received(&self) -> u64 {
        self.received.load(Ordering::Relaxed)
    }
}

/// The clock a node uses: the system clock or `/clock`.
pub enum Clock {
    /// Wall-clock time.
    System,
    /// Simulated time from `/clock`.
    Sim(Box<SimClock>),
}

impl Clock {
    /// The clock the `use_sim_time` parameter asks for.
    pub fn from_use_sim_time(node: &mut NodeHandle, use_sim_time: bool) -> Result<Self, RosError> {
        if use_sim_time {
            Ok(Self::Sim(Box::new(SimClock::new(node)?)))
        } else {
            Ok(Self::System)
        }
    }

    /// The clock the node's parameters ask for (see [`use_sim_time`]).
    pub fn from_params(node: &mut NodeHandle, params: &ParamSet) -> Result<Self, RosError> {
        Self::from_use_sim_time(node, use_sim_time(params)?)
    }

    /// Current time.
    pub fn now(&self) -> RosTime {
        match self {
            Self::System => RosTime::system_now(),
            Self::Sim(s) => s.now(),
        }
    }

    /// True for simulated time.
    pub fn is_sim(&self) -> bool {
        matches!(self, Self::Sim(_))
    }

    /// The simulated clock, when that is what this is.
    pub fn sim(&self) -> Option<&SimClock> {
        match self {
            Self::Sim(s) => Some(s),
            Self::System => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn use_sim_time_parameter() {
        use riskmerge_params::Origin;
        let mut set = ParamSet::new();
        assert!(!use_sim_time(&set).unwrap());
        set.insert(
            USE_SIM_TIME,
            ParamValue::Bool(true),
            Origin::CommandLine("use_sim_time:=x".to_owned()),
        );
        assert!(use_sim_time(&set).unwrap());
        set.insert(
            USE_SIM_TIME,
            ParamValue::Integer(1),
            Origin::CommandLine("use_sim_time:=x".to_owned()),
        );
        let err = use_sim_time(&set).unwrap_err();
        assert!(err.is_config_error());
        assert!(err.to_string().contains("use_sim_time"), "{err}");
    }

    #[test]
    fn one_far_future_sample_is_held_back_and_a_confirmed_jump_taken() {
        let s = |x: f64| RosTime::from_nanos((x * 1e9) as i64);
        let mut g = JumpGuard::new(Some(500_000_000));
        assert!(g.admit(None, s(20.0)), "the first sample is the time");
        assert!(g.admit(Some(s(20.0)), s(20.5)), "within the bound");
        assert!(!g.admit(Some(s(20.5)), s(1e6)), "a spike is held back");
        assert!(
            g.admit(Some(s(20.5)), s(20.52)),
            "back to normal: the spike is gone"
        );
        assert!(
            !g.admit(Some(s(20.52)), s(25.0)),
            "a jump is held back once"
        );
        assert!(
            g.admit(Some(s(20.52)), s(25.02)),
            "and taken when the next sample confirms it"
        );
        assert!(
            g.admit(Some(s(25.02)), s(3.0)),
            "backward jumps are taken (and counted)"
        );
        assert_eq!(g.held_back(), 2);
        let mut off = JumpGuard::new(None);
        assert!(off.admit(Some(s(1.0)), s(1e6)));
    }

    #[test]
    fn msg_time_round_trip() {
        let t = RosTime::from_nanos(-1_250_000_000);
        let m = to_msg_time(t);
        assert_eq!((m.sec, m.nanosec), (-2, 750_000_000));
        assert_eq!(from_msg_time(&m), t);
    }
}
