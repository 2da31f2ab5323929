//! Rate limiting of repeated log messages (e.g. one WARN per second per kind of bad input).
//!
//! [`Throttle`] is pure: the caller passes `now` (a monotonic [`Instant`]), so tests control
//! time. It remembers, per key, when it last let a message through and how many it held back
//! since, so the next message can say "(N similar suppressed)".

use std::collections::HashMap;
use std::time::{Duration, Instant};

/// Per-key rate limiter.
#[derive(Debug, Clone)]
pub struct Throttle {
    period: Duration,
    last: HashMap<String, (Instant, u64)>,
}

impl Throttle {
    /// Lets at most one message per key through every `period`.
    pub fn new(period: Duration) -> Self {
        Self {
            period,
            last: HashMap::new(),
        }
    }

    /// `Some(suppressed)` when a message for `key` may be emitted at `now` (`suppressed` =
    /// how many were held back since the last one); `None` when it must be dropped.
    pub fn check(&mut self, key: &str, now: Instant) -> Option<u64> {
        match self.last.get_mut(key) {
            Some((at, suppressed)) => {
                if now.saturating_duration_since(*at) >= self.period {
                    let n = *suppressed;
                    *at = now;
                    *suppressed = 0;
                    Some(n)
                } else {
                    *suppressed += 1;
                    None
                }
            }
            None => {
                self.last.insert(key.to_owned(), (now, 0));
                Some(0)
            }
        }
    }

    /// Logs `message` at WARN level (target `target`) unless `key` is throttled.
    /// Returns whether it was logged.
    pub fn warn(&mut self, target: &str, key: &str, now: Instant, message: &str) -> bool {
        self.log(log::Level::Warn, target, key, now, message)
    }

    /// Logs `message` at `level` unless `key` is throttled. Returns whether it was logged.
    pub fn log(
        &mut self,
        level: log::Level,
        target: &str,
        key: &str,
        now: Instant,
        message: &str,
    ) -> bool {
        match self.check(key, now) {
            Some(0) => {
                log::log!(target: target, level, "{message}");
                true
            }
            Some(n) => {
                log::log!(target: target, level, "{message} ({n} similar suppressed)");
                true
            }
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_message_per_period_per_key_with_suppressed_count() {
        let mut t = Throttle::new(Duration::from_secs(1));
        let t0 = Instant::now();
        let ms = |m: u64| t0 + Duration::from_millis(m);
        assert_eq!(t.check("nan", ms(0)), Some(0));
        assert_eq!(t.check("nan", ms(100)), None);
        assert_eq!(t.check("nan", ms(999)), None);
        // A different key is independent.
        assert_eq!(t.check("gap", ms(500)), Some(0));
        assert_eq!(t.check("nan", ms(1000)), Some(2));
        assert_eq!(t.check("nan", ms(1500)), None);
        assert_eq!(t.check("nan", ms(2100)), Some(1));
        assert_eq!(t.check("gap", ms(1400)), None);
        assert_eq!(t.check("gap", ms(1500)), Some(1));
    }

    #[test]
    fn warn_reports_whether_it_logged() {
        let mut t = Throttle::new(Duration::from_millis(50));
        let t0 = Instant::now();
        assert!(t.warn("test", "k", t0, "first"));
        assert!(!t.warn("test", "k", t0 + Duration::from_millis(10), "second"));
        assert!(t.warn("test", "k", t0 + Duration::from_millis(60), "third"));
    }
}
