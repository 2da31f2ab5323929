//! Wall-clock pacing of real-time mode with missed deadlines counted.
//!
//! Same contract as `riskmerge_ros::Rate`, whose late branch leaves its schedule one tick
//! behind (after one overrun every later tick counts as missed although none is): here,
//! after any call, `next` is the deadline after the one the caller is told to wait for.

use std::time::{Duration, Instant};

use riskmerge_ros::Shutdown;

/// A periodic schedule.
#[derive(Debug, Clone)]
pub struct Pacer {
    period: Duration,
    next: Instant,
    missed: u64,
}

impl Pacer {
    /// Deadlines every `period` (at least 1 µs), the first one `period` after `start`.
    pub fn new(period: Duration, start: Instant) -> Self {
        let period = period.max(Duration::from_micros(1));
        Pacer {
            period,
            next: start + period,
            missed: 0,
        }
    }

    /// A rate in Hz (non-finite or non-positive: 1 Hz).
    pub fn from_hz(hz: f64, start: Instant) -> Self {
        let p = if hz.is_finite() && hz > 0.0 {
            Duration::from_secs_f64(1.0 / hz)
        } else {
            Duration::from_secs(1)
        };
        Self::new(p, start)
    }

    /// At `now` (the end of a cycle's work): how long to wait for the next cycle, and how
    /// many deadlines had passed by `now` (0 when on time).
    pub fn advance(&mut self, now: Instant) -> (Duration, u64) {
        if now <= self.next {
            let wait = self.next - now;
            self.next += self.period;
            return (wait, 0);
        }
        let late = now - self.next;
        let passed = (late.as_nanos() / self.period.as_nanos()) as u64 + 1;
        let wake = self.next + self.period * u32::try_from(passed).unwrap_or(u32::MAX);
        self.next = wake + self.period;
        self.missed += passed;
        (wake.saturating_duration_since(now), passed)
    }

    /// Waits for the next deadline; returns the deadlines missed, or `None` on shutdown.
    pub fn sleep(&mut self, shutdown: &Shutdown) -> Option<u64> {
        let (wait, passed) = self.advance(Instant::now());
        if shutdown.wait_timeout(wait) {
            return None;
        }
        Some(passed)
    }

    /// Deadlines missed so far.
    pub fn missed(&self) -> u64 {
        self.missed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_overrun_counts_once_and_the_schedule_recovers() {
        let t0 = Instant::now();
        let ms = |m: u64| t0 + Duration::from_millis(m);
        let mut p = Pacer::new(Duration::from_millis(20), t0);
        // Work ends at 5 ms: wait for the 20 ms deadline.
        assert_eq!(p.advance(ms(5)), (Duration::from_millis(15), 0));
        // Woke at 20, work overran to 45: the 40 ms deadline passed; wake at 60.
        assert_eq!(p.advance(ms(45)), (Duration::from_millis(15), 1));
        // Woke at 60, work ends at 61: on time for 80.
        assert_eq!(p.advance(ms(61)), (Duration::from_millis(19), 0));
        assert_eq!(p.advance(ms(82)), (Duration::from_millis(18), 0));
        assert_eq!(p.missed(), 1);
    }

    #[test]
    fn long_stall_counts_every_passed_deadline() {
        let t0 = Instant::now();
        let ms = |m: u64| t0 + Duration::from_millis(m);
        let mut p = Pacer::new(Duration::from_millis(20), t0);
        // Deadlines 20, 40, 60 passed by 65: wake at 80.
        assert_eq!(p.advance(ms(65)), (Duration::from_millis(15), 3));
        assert_eq!(p.advance(ms(81)), (Duration::from_millis(19), 0));
        assert_eq!(p.missed(), 3);
        assert_eq!(Pacer::from_hz(50.0, t0).period, Duration::from_millis(20));
        assert_eq!(Pacer::from_hz(f64::NAN, t0).period, Duration::from_secs(1));
    }
}
