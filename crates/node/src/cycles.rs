//! The one receive loop of the event-driven node binaries (perception, risk_assessment,
//! planner, controller): a primary input stream (whose stamps define the cycles), an
//! optional secondary stream, and a node-specific cycle.
//!
//! [`Cycles`] is the bookkeeping, pure (no DDS, the caller passes the wall-clock time):
//!
//! - every primary stamp runs the cycle **once**: a stamp newer than the last processed
//!   one is fresh; the stamp just processed (a lockstep resend) re-publishes the cached
//!   outputs instead ([`Primary::Repeat`]); an older one is ignored (counted);
//! - [`Pairing`] says which secondary sample goes with a primary one: none
//!   ([`Pairing::Single`]), the one of the same stamp ([`Pairing::Lockstep`], optionally
//!   running without it after a wall-clock wait), or the newest one
//!   ([`Pairing::Latest`], optionally only when it is recent enough).
//!
//! [`spin`] is the loop over DDS: it waits on the subscriptions (and a tick, and shutdown),
//! feeds [`Cycles`], runs the node's [`Node::cycle`] for every ready stamp, re-publishes on
//! a repeat, counts malformed samples, and publishes `/diagnostics` after every wake with
//! the node's fail-safe reason. A sample stamped beyond the node's clock +
//! `suite.max_future_s` is rejected before any bookkeeping ([`too_far_ahead`]); a node whose
//! clock went back behind its last processed stamp forgets its progress
//! ([`latched_ahead`]); real-time silence is judged by the monotonic clock too
//! ([`Runtime::quiet_s`]).

use std::time::{Duration, Instant};

use riskmerge_msgs::autoware_perception_msgs::msg::PredictedObjects;
use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::riskmerge_msgs::msg::{MergeRisk, PlannerState, Surroundings};
use riskmerge_msgs::rosgraph_msgs::msg::Clock as ClockMsg;
use riskmerge_ros::{RosSubscription, Shutdown};
use serde::de::DeserializeOwned;

use crate::error::NodeError;
use crate::lockstep::{Join, Progress, Seen, stamp_ns};
use crate::params::ClockMode;
use crate::runtime::Runtime;
use crate::wait::{Ticker, Woke, wait_one, wait_two};

/// A message with the stamp that names its cycle.
pub trait Stamped {
    /// The stamp.
    fn stamp(&self) -> &Time;
}

impl Stamped for ClockMsg {
    fn stamp(&self) -> &Time {
        &self.clock
    }
}

impl Stamped for Surroundings {
    fn stamp(&self) -> &Time {
        &self.header.stamp
    }
}

impl Stamped for MergeRisk {
    fn stamp(&self) -> &Time {
        &self.header.stamp
    }
}

impl Stamped for PlannerState {
    fn stamp(&self) -> &Time {
        &self.header.stamp
    }
}

/// The ego state a stack publishes (`autoware_adapter`'s secondary input).
impl Stamped for Odometry {
    fn stamp(&self) -> &Time {
        &self.header.stamp
    }
}

/// A stack's object list (`autoware_adapter`'s cycles).
impl Stamped for PredictedObjects {
    fn stamp(&self) -> &Time {
        &self.header.stamp
    }
}

/// The secondary input of a node that has none (no value exists).
#[derive(Debug, Clone, serde::Deserialize)]
pub enum NoSecondary {}

impl Stamped for NoSecondary {
    fn stamp(&self) -> &Time {
        match *self {}
    }
}

/// Which secondary sample a cycle gets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pairing {
    /// No secondary input: every fresh primary sample is a cycle.
    Single,
    /// The secondary sample of the same stamp; the oldest primary stamp that has one runs
    /// (older unmatched ones are dropped). With `wait: Some(d)`, a primary sample whose
    /// secondary has not come `d` (wall clock) after it arrived runs without one.
    Lockstep {
        /// How long to wait for the matching secondary sample (`None`: for ever).
        wait: Option<Duration>,
    },
    /// The newest primary sample (older buffered ones dropped) with the newest secondary
    /// one; with `max_age_ns: Some(a)`, only a secondary at most `a` older than the
    /// primary (else none).
    Latest {
        /// The oldest secondary sample still paired, relative to the primary stamp (ns).
        max_age_ns: Option<i64>,
    },
}

impl Pairing {
    /// The pairing of a two-input node in `mode`: lockstep by stamp (waiting `wait`), real
    /// time the newest (at most `max_age_ns` old).
    pub fn for_mode(mode: ClockMode, wait: Option<Duration>, max_age_ns: Option<i64>) -> Self {
        match mode {
            ClockMode::Lockstep => Pairing::Lockstep { wait },
            ClockMode::Realtime => Pairing::Latest { max_age_ns },
        }
    }
}

/// What a primary sample is to the node.
#[derive(Debug, PartialEq)]
pub enum Primary<'a, O> {
    /// Newer than anything processed: buffered for its cycle.
    Fresh,
    /// The stamp just processed (a resend): re-publish these outputs.
    Repeat(&'a O),
    /// Older than the last processed stamp: ignored.
    Old,
}

/// One cycle ready to run: its stamp (ns), the primary sample and the paired secondary.
pub type Ready<P, S> = (i64, P, Option<S>);

/// The stamp bookkeeping of one node (see the module docs).
#[derive(Debug)]
pub struct Cycles<P, S, O> {
    pairing: Pairing,
    progress: Progress<O>,
    join: Join<P, S>,
    waiting_since: Option<(i64, Instant)>,
}

impl<P, S: Clone, O> Cycles<P, S, O> {
    /// Bookkeeping with `pairing`, nothing processed yet.
    pub fn new(pairing: Pairing) -> Self {
        Cycles {
            pairing,
            progress: Progress::default(),
            join: Join::default(),
            waiting_since: None,
        }
    }

    /// A primary sample of stamp `ns` arrived at `now`.
    pub fn primary(&mut self, ns: i64, p: P, now: Instant) -> Primary<'_, O> {
        match self.progress.seen(ns) {
            Seen::Old => Primary::Old,
            Seen::Repeat(o) => Primary::Repeat(o),
            Seen::Fresh => {
                self.join.push_primary(ns, p);
                if self.waiting_since.is_none_or(|(w, _)| w != ns) {
                    self.waiting_since = Some((ns, now));
                }
                Primary::Fresh
            }
        }
    }

    /// A secondary sample of stamp `ns` arrived.
    pub fn secondary(&mut self, ns: i64, s: S) {
        if self.pairing != Pairing::Single {
            self.join.push_secondary(ns, s);
        }
    }

    /// The next cycle to run at `now`, if any (call until `None`; then [`Cycles::done`]
    /// after each).
    pub fn next(&mut self, now: Instant) -> Option<Ready<P, S>> {
        loop {
            let ready = match self.pairing {
                Pairing::Single => self.join.next_latest().map(|(k, p, _)| (k, p, None)),
                Pairing::Lockstep { wait } => match self.join.next_matched() {
                    Some((k, p, s)) => Some((k, p, Some(s))),
                    None => {
                        let overdue = wait.is_some_and(|d| {
                            self.waiting_since
                                .is_some_and(|(_, t)| now.saturating_duration_since(t) > d)
                        });
                        if overdue {
                            self.join.next_latest().map(|(k, p, _)| (k, p, None))
                        } else {
                            None
                        }
                    }
                },
                Pairing::Latest { max_age_ns } => self.join.next_latest().map(|(k, p, s)| {
                    let s = s
                        .filter(|(sk, _)| max_age_ns.is_none_or(|a| k - sk <= a))
                        .map(|(_, s)| s);
                    (k, p, s)
                }),
            };
            let (k, p, s) = ready?;
            // A stamp processed meanwhile (cannot be newer than a fresh one; skip it).
            if matches!(self.progress.seen(k), Seen::Fresh) {
                return Some((k, p, s));
            }
        }
    }

    /// Records the outputs of the cycle of stamp `ns`.
    pub fn done(&mut self, ns: i64, outputs: O) {
        self.progress.done(ns, outputs);
        self.waiting_since = None;
    }

    /// Forgets everything processed and buffered (the clock jumped back behind the last
    /// processed stamp: see [`latched_ahead`]).
    pub fn reset(&mut self) {
        self.progress = Progress::default();
        self.join = Join::default();
        self.waiting_since = None;
    }

    /// The last processed stamp and its outputs.
    pub fn last(&self) -> Option<(i64, &O)> {
        let k = self.progress.last_stamp()?;
        match self.progress.seen(k) {
            Seen::Repeat(o) => Some((k, o)),
            _ => None,
        }
    }
}

/// A node's part of the loop: what a cycle does, what a resend re-publishes.
pub trait Node {
    /// The stream whose stamps define the cycles.
    type Primary: Stamped + DeserializeOwned + 'static;
    /// The stream paired with it ([`NoSecondary`] for none).
    type Secondary: Stamped + DeserializeOwned + Clone + 'static;
    /// What a cycle produced (cached for resends).
    type Output;

    /// Runs the cycle of stamp `ns` (the stage, then publishing).
    fn cycle(
        &mut self,
        rt: &mut Runtime,
        ns: i64,
        primary: Self::Primary,
        secondary: Option<Self::Secondary>,
    ) -> Result<Self::Output, NodeError>;

    /// Re-publishes the outputs of a resent stamp.
    fn republish(&mut self, output: &Self::Output) -> Result<(), NodeError>;

    /// A secondary sample arrived: `None` rejects it (the node counts and reports why).
    fn admit_secondary(
        &mut self,
        _rt: &mut Runtime,
        s: Self::Secondary,
    ) -> Option<Self::Secondary> {
        Some(s)
    }

    /// The periodic tick (no input came): e.g. a fail-safe output on silence. `last` is
    /// the last processed stamp.
    fn tick(&mut self, _rt: &mut Runtime, _last: Option<i64>) -> Result<(), NodeError> {
        Ok(())
    }

    /// Why the node is fail-safe now (reported as an ERROR `inputs` check), given the
    /// last processed cycle.
    fn fail_safe(&self, _rt: &Runtime, _last: Option<(i64, &Self::Output)>) -> Option<String> {
        None
    }
}

/// The subscriptions and timing of a [`spin`].
pub struct Inputs<'a, N: Node> {
    /// The primary subscription.
    pub primary: &'a RosSubscription<N::Primary>,
    /// The secondary subscription, if the node has one.
    pub secondary: Option<&'a RosSubscription<N::Secondary>>,
    /// How a cycle's secondary sample is chosen.
    pub pairing: Pairing,
    /// The tick period (timeouts, resends, diagnostics).
    pub tick: Duration,
    /// How far ahead of the node's clock a stamp may be (`suite.max_future_s`, in ns):
    /// beyond it a sample of either stream is rejected ([`too_far_ahead`]).
    pub max_future_ns: i64,
}

/// Whether the last processed stamp `last_ns` lies beyond `clock_ns + max_future_ns`: the
/// node processed a stamp its clock has since gone back behind (a `/clock` that jumped
/// ahead and back, the clock itself being the input). Then the node forgets its progress
/// ([`Cycles::reset`]), as ROS 2 resets on a backward time jump; otherwise every later
/// input would be "old" until the clock caught up.
pub fn latched_ahead(last_ns: Option<i64>, clock_ns: Option<i64>, max_future_ns: i64) -> bool {
    last_ns.is_some_and(|l| too_far_ahead(l, clock_ns, max_future_ns).is_some())
}

/// How far stamp `ns` lies beyond `clock_ns + max_future_ns` (ns), when it does: such a
/// sample is rejected at the boundary, so one far-future stamp can never latch a node's
/// progress (every later sample would be "old"). `clock_ns: None` (a simulated clock that
/// has not ticked yet) accepts every stamp: there is nothing to judge by, and nothing has
/// been processed whose progress a stamp could latch beyond what the next `/clock` shows.
pub fn too_far_ahead(ns: i64, clock_ns: Option<i64>, max_future_ns: i64) -> Option<i64> {
    let now = clock_ns?;
    let ahead = ns.saturating_sub(now);
    (ahead > max_future_ns).then_some(ahead)
}

/// Runs `node` on `inputs` until shutdown; publishes `/diagnostics` after every wake and
/// once more at the end. Returns the number of cycles run.
pub fn spin<N: Node>(
    node: &mut N,
    rt: &mut Runtime,
    inputs: Inputs<'_, N>,
    shutdown: &Shutdown,
) -> Result<u64, NodeError> {
    let mut cycles: Cycles<N::Primary, N::Secondary, N::Output> = Cycles::new(inputs.pairing);
    // One far-future `/clock` sample must not move the node's time (riskmerge_ros's
    // JumpGuard): the same bound as for the inputs' stamps.
    if let Some(sim) = rt.clock.sim() {
        sim.guard_jumps(inputs.max_future_ns);
    }
    let mut ticker = Ticker::new(inputs.tick);
    let primary_topic = inputs.primary.topic().to_owned();
    loop {
        let woke: Woke<N::Primary, N::Secondary> = match inputs.secondary {
            Some(b) => wait_two(inputs.primary, b, &mut ticker, shutdown),
            None => match wait_one(inputs.primary, &mut ticker, shutdown) {
                Woke::First(r) => Woke::First(r),
                Woke::Second(_) | Woke::Tick => Woke::Tick,
                Woke::Shutdown => Woke::Shutdown,
            },
        };
        match woke {
            Woke::Shutdown => break,
            Woke::Tick => {
                let last = cycles.last().map(|(k, _)| k);
                node.tick(rt, last)?;
            }
            Woke::First(Err(e)) | Woke::Second(Err(e)) => rt.read_error(&e),
            Woke::First(Ok((p, _))) => {
                let k = stamp_ns(p.stamp());
                let clock = rt.clock_ns();
                if latched_ahead(cycles.last().map(|(l, _)| l), clock, inputs.max_future_ns) {
                    cycles.reset();
                    rt.warn(
                        "jump",
                        "the clock went back behind the last processed stamp: progress reset",
                    );
                }
                if let Some(ahead) = too_far_ahead(k, clock, inputs.max_future_ns) {
                    rt.future_input(&primary_topic, ahead);
                } else {
                    match cycles.primary(k, p, Instant::now()) {
                        Primary::Fresh => {}
                        Primary::Old => rt.old_input(&primary_topic),
                        Primary::Repeat(o) => {
                            rt.counters.repeats += 1;
                            node.republish(o)?;
                        }
                    }
                }
            }
            Woke::Second(Ok((s, _))) => {
                let k = stamp_ns(s.stamp());
                if let Some(ahead) = too_far_ahead(k, rt.clock_ns(), inputs.max_future_ns) {
                    let topic = inputs.secondary.map_or("", |b| b.topic()).to_owned();
                    rt.future_input(&topic, ahead);
                } else if let Some(s) = node.admit_secondary(rt, s) {
                    cycles.secondary(k, s);
                }
            }
        }
        while let Some((k, p, s)) = cycles.next(Instant::now()) {
            rt.counters.processed += 1;
            rt.cycle_started();
            let o = node.cycle(rt, k, p, s)?;
            cycles.done(k, o);
        }
        let why = node.fail_safe(rt, cycles.last());
        rt.report(why.as_deref())?;
    }
    rt.flush()?;
    Ok(rt.counters.processed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_beyond_the_future_bound_are_rejected_and_an_unset_clock_judges_none() {
        let s = 1_000_000_000; // the node's clock: 1 s
        let bound = 500_000_000;
        assert_eq!(
            too_far_ahead(s + bound, Some(s), bound),
            None,
            "exactly the bound"
        );
        assert_eq!(
            too_far_ahead(s + bound + 1, Some(s), bound),
            Some(bound + 1)
        );
        assert_eq!(too_far_ahead(0, Some(s), bound), None, "old is not future");
        assert_eq!(too_far_ahead(i64::MAX, Some(-5), bound), Some(i64::MAX));
        assert_eq!(too_far_ahead(i64::MAX, None, bound), None);
        assert!(!latched_ahead(None, Some(s), bound));
        assert!(!latched_ahead(Some(s + bound), Some(s), bound));
        assert!(latched_ahead(Some(s + bound + 1), Some(s), bound));
        assert!(!latched_ahead(Some(i64::MAX), None, bound));
    }

    #[test]
    fn a_reset_forgets_a_latched_far_future_stamp() {
        let now = t0();
        let far = 1_000_000_000_000;
        let mut c: Cycles<&str, u32, u32> = Cycles::new(Pairing::Single);
        assert_eq!(c.primary(far, "far", now), Primary::Fresh);
        assert_eq!(c.next(now), Some((far, "far", None)));
        c.done(far, 1);
        // Latched: every normal stamp is now "old".
        assert_eq!(c.primary(20, "p20", now), Primary::Old);
        c.reset();
        assert_eq!(c.last(), None);
        assert_eq!(c.primary(20, "p20", now), Primary::Fresh);
        assert_eq!(c.next(now), Some((20, "p20", None)));
    }

    fn t0() -> Instant {
        Instant::now()
    }

    #[test]
    fn single_runs_each_stamp_once_and_answers_resends_from_the_cache() {
        let now = t0();
        let mut c: Cycles<&str, u32, String> = Cycles::new(Pairing::Single);
        assert_eq!(c.primary(10, "a", now), Primary::Fresh);
        assert_eq!(c.next(now), Some((10, "a", None)));
        assert_eq!(c.next(now), None);
        c.done(10, "out10".to_owned());
        assert_eq!(
            c.primary(10, "a again", now),
            Primary::Repeat(&"out10".to_owned())
        );
        assert_eq!(c.next(now), None, "a resend runs no cycle");
        assert_eq!(c.primary(5, "old", now), Primary::Old);
        assert_eq!(c.next(now), None);
        c.secondary(20, 2); // ignored without a secondary stream
        assert_eq!(c.primary(20, "b", now), Primary::Fresh);
        assert_eq!(c.next(now), Some((20, "b", None)));
        c.done(20, "out20".to_owned());
        assert_eq!(c.last(), Some((20, &"out20".to_owned())));
    }

    #[test]
    fn lockstep_runs_a_stamp_once_both_inputs_are_there() {
        let now = t0();
        let mut c: Cycles<&str, u32, u32> = Cycles::new(Pairing::Lockstep { wait: None });
        assert_eq!(c.last(), None);
        c.secondary(20, 2);
        assert_eq!(c.primary(10, "p10", now), Primary::Fresh);
        assert_eq!(c.next(now), None, "no secondary of stamp 10");
        assert_eq!(c.primary(20, "p20", now), Primary::Fresh);
        // 20 is matched; the unmatched 10 is dropped with it.
        assert_eq!(c.next(now), Some((20, "p20", Some(2))));
        c.done(20, 200);
        assert_eq!(c.next(now), None);
        // Without a wait bound, a missing secondary blocks for ever.
        assert_eq!(c.primary(30, "p30", now), Primary::Fresh);
        assert_eq!(c.next(now + Duration::from_secs(3600)), None);
        c.secondary(30, 3);
        assert_eq!(c.next(now), Some((30, "p30", Some(3))));
        c.done(30, 300);
        assert_eq!(c.primary(20, "late", now), Primary::Old);
        assert_eq!(c.primary(30, "resend", now), Primary::Repeat(&300));
    }

    #[test]
    fn lockstep_runs_without_the_secondary_after_the_wait() {
        let now = t0();
        let wait = Duration::from_secs(5);
        let mut c: Cycles<&str, u32, u32> = Cycles::new(Pairing::Lockstep { wait: Some(wait) });
        assert_eq!(c.primary(10, "p10", now), Primary::Fresh);
        assert_eq!(
            c.next(now + Duration::from_secs(5)),
            None,
            "exactly the wait: not yet"
        );
        assert_eq!(
            c.next(now + Duration::from_millis(5001)),
            Some((10, "p10", None))
        );
        c.done(10, 1);
        // A resend of 10 arriving later does not restart the wait of a processed stamp.
        assert_eq!(c.primary(10, "p10", now), Primary::Repeat(&1));
        // The wait runs from the first arrival of a stamp, not from its resends.
        let t1 = now + Duration::from_secs(10);
        assert_eq!(c.primary(20, "p20", t1), Primary::Fresh);
        assert_eq!(
            c.primary(20, "p20 resent", t1 + Duration::from_secs(3)),
            Primary::Fresh
        );
        assert_eq!(
            c.next(t1 + Duration::from_millis(5001)),
            Some((20, "p20 resent", None)),
            "the later sample of a stamp replaces the earlier"
        );
        c.done(20, 2);
        // A secondary of a processed stamp arriving late is never used.
        c.secondary(20, 99);
        assert_eq!(c.next(t1 + Duration::from_secs(60)), None);
    }

    #[test]
    fn latest_pairs_the_newest_with_the_newest_recent_secondary() {
        let now = t0();
        let mut c: Cycles<&str, u32, u32> = Cycles::new(Pairing::Latest {
            max_age_ns: Some(100),
        });
        c.secondary(1000, 1);
        c.secondary(900, 0); // older: not the newest
        assert_eq!(c.primary(1050, "p1050", now), Primary::Fresh);
        assert_eq!(c.primary(1100, "p1100", now), Primary::Fresh);
        assert_eq!(
            c.next(now),
            Some((1100, "p1100", Some(1))),
            "100 ns old: still paired"
        );
        c.done(1100, 11);
        assert_eq!(c.next(now), None, "the older buffered primary was dropped");
        assert_eq!(c.primary(1101, "p1101", now), Primary::Fresh);
        assert_eq!(
            c.next(now),
            Some((1101, "p1101", None)),
            "101 ns old: too old"
        );
        c.done(1101, 12);
        let mut any: Cycles<&str, u32, u32> = Cycles::new(Pairing::Latest { max_age_ns: None });
        any.secondary(0, 7);
        any.primary(1_000_000, "p", now);
        assert_eq!(any.next(now), Some((1_000_000, "p", Some(7))));
    }

    #[test]
    fn pairing_follows_the_clock_mode() {
        let w = Some(Duration::from_secs(1));
        assert_eq!(
            Pairing::for_mode(ClockMode::Lockstep, w, Some(5)),
            Pairing::Lockstep { wait: w }
        );
        assert_eq!(
            Pairing::for_mode(ClockMode::Realtime, w, Some(5)),
            Pairing::Latest {
                max_age_ns: Some(5)
            }
        );
    }
}
