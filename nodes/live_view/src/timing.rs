//! The log time of a forwarded sample, as the recorder gives it in a bag: the receive wall
//! time, or with `use_sim_time` the last `/clock` time received. With `use_sim_time`, samples
//! that arrive before the first `/clock` are held (at most [`EARLY_LIMIT`], the oldest
//! dropped past it) and sent with the first clock time, so a client's timeline starts at the
//! run's sim time, not at 0.

use riskmerge_msgs::rosgraph_msgs::msg::Clock;
use thiserror::Error;

use crate::backlog::{Backlog, Limits};

/// Most samples held waiting for the first `/clock` (with `use_sim_time`).
pub const EARLY_LIMIT: usize = 10_000;
/// Most bytes held waiting for the first `/clock`.
pub const EARLY_BYTES: usize = 64 * 1024 * 1024;

/// A `/clock` sample that gives no time.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ClockError {
    /// Not a CDR `rosgraph_msgs/msg/Clock`.
    #[error("/clock: undecodable sample: {0}")]
    Decode(String),
    /// `clock.sec` before 1970 or `clock.nanosec` not below 10^9.
    #[error("/clock: clock.sec {sec}, clock.nanosec {nanosec}: not a time since the epoch")]
    OutOfRange {
        /// `clock.sec`.
        sec: i32,
        /// `clock.nanosec`.
        nanosec: u32,
    },
}

/// Nanoseconds of a raw `rosgraph_msgs/msg/Clock` sample (encapsulation header included).
pub fn clock_ns(cdr: &[u8]) -> Result<u64, ClockError> {
    let c: Clock = riskmerge_msgs::from_cdr(cdr).map_err(|e| ClockError::Decode(e.to_string()))?;
    let (sec, nanosec) = (c.clock.sec, c.clock.nanosec);
    if sec < 0 || nanosec >= 1_000_000_000 {
        return Err(ClockError::OutOfRange { sec, nanosec });
    }
    Ok(u64::from(sec.unsigned_abs()) * 1_000_000_000 + u64::from(nanosec))
}

/// Gives each sample its log time, holding early ones with `use_sim_time`.
#[derive(Debug)]
pub struct Stamper<T> {
    use_sim_time: bool,
    sim_now_ns: Option<u64>,
    early: Backlog<T>,
}

impl<T> Stamper<T> {
    /// Wall-clock log times, or sim time with `use_sim_time`.
    pub fn new(use_sim_time: bool) -> Self {
        Self {
            use_sim_time,
            sim_now_ns: None,
            early: Backlog::new(Limits {
                messages: EARLY_LIMIT,
                bytes: EARLY_BYTES,
            }),
        }
    }

    /// A `/clock` time arrived: the new sim time. Returns the samples held for it (each with
    /// this time), oldest first.
    pub fn clock(&mut self, t_ns: u64) -> Vec<(T, u64)> {
        self.sim_now_ns = Some(t_ns);
        std::iter::from_fn(|| self.early.pop())
            .map(|x| (x, t_ns))
            .collect()
    }

    /// The log time of `item` received at `received_ns` (wall clock), or `None` when it is
    /// held until the first `/clock`.
    pub fn stamp(&mut self, item: T, size: usize, received_ns: u64) -> Option<(T, u64)> {
        if !self.use_sim_time {
            return Some((item, received_ns));
        }
        match self.sim_now_ns {
            Some(t) => Some((item, t)),
            None => {
                self.early.push(item, size);
                None
            }
        }
    }

    /// The last sim time (`None` before the first `/clock` or without `use_sim_time`).
    pub fn sim_now(&self) -> Option<u64> {
        self.sim_now_ns.filter(|_| self.use_sim_time)
    }

    /// Samples held now, and dropped while waiting for the first `/clock`.
    pub fn early(&self) -> (usize, u64) {
        (self.early.len(), self.early.dropped())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_msgs::builtin_interfaces::msg::Time;

    fn clock_cdr(sec: i32, nanosec: u32) -> Vec<u8> {
        riskmerge_msgs::to_cdr(&Clock {
            clock: Time { sec, nanosec },
        })
    }

    #[test]
    fn clock_samples_decode_and_bad_ones_are_errors() {
        assert_eq!(clock_ns(&clock_cdr(20, 5)).unwrap(), 20_000_000_005);
        assert!(matches!(
            clock_ns(&clock_cdr(-1, 0)),
            Err(ClockError::OutOfRange { sec: -1, .. })
        ));
        assert!(clock_ns(&clock_cdr(1, 1_000_000_000)).is_err());
        for bad in [&[][..], &[0, 1, 0, 0, 1][..], &[9u8; 12][..]] {
            assert!(clock_ns(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn wall_time_passes_samples_through() {
        let mut s = Stamper::new(false);
        assert_eq!(s.stamp('a', 1, 7), Some(('a', 7)));
        assert!(s.clock(100).is_empty());
        assert_eq!(s.stamp('b', 1, 8), Some(('b', 8)));
        assert_eq!(s.sim_now(), None);
    }

    #[test]
    fn sim_time_holds_samples_until_the_first_clock() {
        let mut s = Stamper::new(true);
        assert_eq!(s.stamp('a', 1, 7), None);
        assert_eq!(s.stamp('b', 1, 8), None);
        assert_eq!(s.early(), (2, 0));
        assert_eq!(s.clock(20_000), [('a', 20_000), ('b', 20_000)]);
        assert_eq!(s.stamp('c', 1, 9), Some(('c', 20_000)));
        assert!(s.clock(20_020).is_empty());
        assert_eq!(s.stamp('d', 1, 10), Some(('d', 20_020)));
        assert_eq!(s.sim_now(), Some(20_020));
        // Bounded while waiting: the oldest go.
        let mut s = Stamper::new(true);
        for i in 0..EARLY_LIMIT + 5 {
            assert!(s.stamp(i, 1, 0).is_none());
        }
        assert_eq!(s.early(), (EARLY_LIMIT, 5));
        assert_eq!(s.clock(1).first(), Some(&(5, 1)));
    }
}
