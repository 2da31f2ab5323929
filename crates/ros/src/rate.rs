//! Fixed-rate loops for real-time mode (e.g. 50 Hz control), with missed deadlines counted.
//!
//! Wall-clock pacing only: the loop body must take its time from the node [`crate::Clock`],
//! never from this. [`Rate::advance`] is the pure schedule (tests pass instants in);
//! [`Rate::sleep`] applies it with [`std::time::Instant::now`].

use std::time::{Duration, Instant};

use crate::shutdown::Shutdown;

/// What [`Rate::sleep`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tick {
    /// Woke at the deadline.
    OnTime,
    /// The body overran: this many deadlines were skipped (the schedule stays aligned).
    Missed(u64),
    /// Shutdown was requested while waiting.
    Shutdown,
}

/// A periodic schedule starting at a given instant.
#[derive(Debug, Clone)]
pub struct Rate {
    period: Duration,
    next: Instant,
    missed: u64,
    ticks: u64,
}

impl Rate {
    /// Ticks every `period` (at least 1 µs), the first one `period` after `start`.
    pub fn new(period: Duration, start: Instant) -> Self {
        let period = period.max(Duration::from_micros(1));
        Self {
            period,
            next: start + period,
            missed: 0,
            ticks: 0,
        }
    }

    /// A rate of `hz` per second (non-finite or non-positive rates give 1 Hz).
    pub fn from_hz(hz: f64, start: Instant) -> Self {
        let period = if hz.is_finite() && hz > 0.0 {
            Duration::from_secs_f64(1.0 / hz)
        } else {
            Duration::from_secs(1)
        };
        Self::new(period, start)
    }

    /// The period.
    pub fn period(&self) -> Duration {
        self.period
    }

    /// At `now`: how long to wait for the next deadline, and how many deadlines were skipped
    /// because `now` is already past them. Advances the schedule by one tick (plus the
    /// skipped ones).
    pub fn advance(&mut self, now: Instant) -> (Duration, u64) {
        self.ticks += 1;
        if now <= self.next {
            let wait = self.next - now;
            self.next += self.period;
            return (wait, 0);
        }
        // Late: skip every deadline that already passed, keep the phase.
        let late = now - self.next;
        let skipped = (late.as_nanos() / self.period.as_nanos()) as u64 + 1;
        let skip_u32 = u32::try_from(skipped).unwrap_or(u32::MAX);
        // This tick runs at the first deadline still ahead; the one after it is a period later
        // (leaving `next` at the wake time would count every following tick as late).
        let wake = self.next + self.period * skip_u32;
        self.next = wake + self.period;
        self.missed += skipped;
        (wake.saturating_duration_since(now), skipped)
    }

    /// Waits for the next deadline (returning early on shutdown).
    pub fn sleep(&mut self, shutdown: &Shutdown) -> Tick {
        let (wait, skipped) = self.advance(Instant::now());
        if shutdown.wait_timeout(wait) {
            return Tick::Shutdown;
        }
        if skipped > 0 {
            Tick::Missed(skipped)
        } else {
            Tick::OnTime
        }
    }

    /// Deadlines skipped so far.
    pub fn missed(&self) -> u64 {
        self.missed
    }

    /// Calls to `advance`/`sleep` so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_time_ticks_wait_the_remaining_period() {
        let t0 = Instant::now();
        let ms = |m: u64| t0 + Duration::from_millis(m);
        let mut r = Rate::new(Duration::from_millis(20), t0);
        assert_eq!(r.advance(ms(5)), (Duration::from_millis(15), 0));
        // Deadline 2 is at 40 ms.
        assert_eq!(r.advance(ms(21)), (Duration::from_millis(19), 0));
        assert_eq!(r.missed(), 0);
    }

    #[test]
    fn overruns_skip_deadlines_and_keep_the_phase() {
        let t0 = Instant::now();
        let ms = |m: u64| t0 + Duration::from_millis(m);
        let mut r = Rate::new(Duration::from_millis(20), t0);
        // Deadline is 20 ms; at 65 ms deadlines 20, 40, 60 have passed -> next is 80 ms.
        assert_eq!(r.advance(ms(65)), (Duration::from_millis(15), 3));
        assert_eq!(r.missed(), 3);
        // The late tick ran at 80 ms; the next one is due at 100 ms, and is on time
        // (a tick after a late one must not count as late too).
        assert_eq!(r.advance(ms(81)), (Duration::from_millis(19), 0));
        assert_eq!(r.advance(ms(100)), (Duration::from_millis(20), 0));
        assert_eq!(r.missed(), 3);
        assert_eq!(r.ticks(), 3);
    }

    #[test]
    fn from_hz_and_bad_rates() {
        let t0 = Instant::now();
        assert_eq!(Rate::from_hz(50.0, t0).period(), Duration::from_millis(20));
        assert_eq!(Rate::from_hz(0.0, t0).period(), Duration::from_secs(1));
        assert_eq!(Rate::from_hz(f64::NAN, t0).period(), Duration::from_secs(1));
    }

    #[test]
    fn sleep_returns_on_shutdown() {
        let s = Shutdown::new();
        s.request();
        let mut r = Rate::new(Duration::from_secs(5), Instant::now());
        assert_eq!(r.sleep(&s), Tick::Shutdown);
    }
}
