//! The one conversion between seconds (`f64`, the simulator's and the stages' time) and
//! `builtin_interfaces/msg/Time` (the stamps on the wire), used by every node, the simulator's
//! sensors and the in-process runner, so the lockstep path, which compares stamps exactly,
//! stamps every message of a step alike.
//!
//! [`from_sec`] rounds the time to the nearest nanosecond once (`round(t·10⁹)`, halves away
//! from zero), then splits it into whole seconds and nanoseconds (`nanosec` in 0..10⁹, so
//! −0.5 s is `{sec: −1, nanosec: 500000000}`). Times beyond the `int32` seconds range are
//! clamped to it; a non-finite time is 0. [`to_sec`] is `sec + nanosec·10⁻⁹`; [`to_nanos`]
//! the exact integer nanoseconds, for comparing stamps.

use crate::builtin_interfaces::msg::Time;

/// Nanoseconds per second.
const NANOS: i64 = 1_000_000_000;

/// Seconds → `Time`, rounded to the nanosecond (see the module documentation).
pub fn from_sec(t: f64) -> Time {
    let ns = (t * 1e9).round();
    let ns = if ns.is_finite() {
        // In range after the clamp, and integral: the cast is exact.
        ns.clamp(f64::from(i32::MIN) * 1e9, f64::from(i32::MAX) * 1e9) as i64
    } else {
        0
    };
    Time {
        // |ns / 10⁹| ≤ 2³¹ − 1 after the clamp, and the remainder is below 10⁹.
        sec: ns.div_euclid(NANOS) as i32,
        nanosec: ns.rem_euclid(NANOS) as u32,
    }
}

/// `Time` → seconds.
pub fn to_sec(t: &Time) -> f64 {
    f64::from(t.sec) + f64::from(t.nanosec) * 1e-9
}

/// `Time` → integer nanoseconds (exact).
pub fn to_nanos(t: &Time) -> i64 {
    i64::from(t.sec) * NANOS + i64::from(t.nanosec)
}

/// Integer nanoseconds (a node's clock) → seconds, exactly as [`to_sec`] converts the `Time`
/// of those nanoseconds (`ns·10⁻⁹` rounds differently, e.g. for 120.02 s, and a stage given
/// it would drift from the in-process run by the last bits). Beyond the `int32` seconds
/// range, clamped as [`from_sec`] clamps.
pub fn nanos_to_sec(ns: i64) -> f64 {
    let lo = i64::from(i32::MIN) * NANOS;
    let hi = i64::from(i32::MAX) * NANOS;
    let ns = ns.clamp(lo, hi);
    to_sec(&Time {
        sec: ns.div_euclid(NANOS) as i32,
        nanosec: ns.rem_euclid(NANOS) as u32,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanos_to_sec_is_to_sec_of_the_same_time() {
        // 120.02 s: sec + nanosec·1e-9 is the f64 nearest 120.02; ns·1e-9 is the next one up
        // (as for 2474 of the 6000 steps from 120 s).
        let ns = 120_020_000_000_i64;
        assert_eq!(nanos_to_sec(ns), 120.02);
        assert_ne!(ns as f64 * 1e-9, 120.02);
        assert_eq!(nanos_to_sec(-500_000_000), -0.5);
        for k in 0..5000_i64 {
            let ns = 120_000_000_000 + 20_000_000 * k;
            assert_eq!(nanos_to_sec(ns), to_sec(&from_sec(ns as f64 / 1e9)), "{ns}");
        }
    }

    fn t(sec: i32, nanosec: u32) -> Time {
        Time { sec, nanosec }
    }

    #[test]
    fn rounds_to_the_nanosecond_and_splits() {
        assert_eq!(from_sec(12.345_678_901), t(12, 345_678_901));
        // 0.9999999999 s rounds up to the next whole second.
        assert_eq!(from_sec(0.999_999_999_9), t(1, 0));
        assert_eq!(from_sec(-0.5), t(-1, 500_000_000));
        assert_eq!(from_sec(0.0), t(0, 0));
        assert_eq!(from_sec(f64::NAN), Time::default());
        assert_eq!(from_sec(f64::INFINITY), Time::default());
        assert_eq!(from_sec(1e12), t(i32::MAX, 0));
        assert_eq!(from_sec(-1e12), t(i32::MIN, 0));
    }

    #[test]
    fn simulation_step_times_are_exact_nanoseconds() {
        // Step k of a 0.02 s simulation is at k·0.02 s: k·20 000 000 ns exactly.
        for k in [0_i64, 1, 3, 50, 12_345, 1_000_000] {
            let s = from_sec(k as f64 * 0.02);
            assert_eq!(to_nanos(&s), k * 20_000_000, "step {k}");
            assert!((to_sec(&s) - k as f64 * 0.02).abs() < 1e-9);
        }
        assert_eq!(to_nanos(&t(-1, 500_000_000)), -500_000_000);
        assert_eq!(to_sec(&t(7, 250_000_000)), 7.25);
    }
}
