//! ROS time: signed nanoseconds since the epoch of the active clock (Unix epoch for system
//! time, simulation start for sim time), convertible to `builtin_interfaces/msg/Time`.

use std::fmt;
use std::time::Duration;

/// A point in ROS time, in nanoseconds. Zero is "no time yet" under sim time, as in ROS 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct RosTime {
    nanos: i64,
}

const NANOS_PER_SEC: i64 = 1_000_000_000;

impl RosTime {
    /// Time zero.
    pub const ZERO: RosTime = RosTime { nanos: 0 };

    /// From nanoseconds.
    pub const fn from_nanos(nanos: i64) -> Self {
        Self { nanos }
    }

    /// From a `builtin_interfaces/Time` pair (`nanosec` above 1e9 carries into seconds).
    pub fn from_sec_nanosec(sec: i32, nanosec: u32) -> Self {
        Self {
            nanos: i64::from(sec) * NANOS_PER_SEC + i64::from(nanosec),
        }
    }

    /// From seconds; non-finite input gives zero, out-of-range saturates.
    pub fn from_secs_f64(secs: f64) -> Self {
        if !secs.is_finite() {
            return Self::ZERO;
        }
        // `as` saturates for out-of-range floats.
        Self {
            nanos: (secs * 1e9).round() as i64,
        }
    }

    /// Nanoseconds.
    pub const fn nanos(self) -> i64 {
        self.nanos
    }

    /// Seconds as a float.
    pub fn as_secs_f64(self) -> f64 {
        self.nanos as f64 * 1e-9
    }

    /// `(sec, nanosec)` with `0 <= nanosec < 1e9`, seconds clamped to the `i32` range.
    pub fn to_sec_nanosec(self) -> (i32, u32) {
        let sec = self.nanos.div_euclid(NANOS_PER_SEC);
        let nanosec = self.nanos.rem_euclid(NANOS_PER_SEC);
        match i32::try_from(sec) {
            // rem_euclid is in 0..1e9, so it fits in u32.
            Ok(s) => (s, nanosec as u32),
            Err(_) if sec < 0 => (i32::MIN, 0),
            Err(_) => (i32::MAX, 999_999_999),
        }
    }

    /// The wall clock now (Unix epoch).
    pub fn system_now() -> Self {
        let d = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or(Duration::ZERO);
        Self {
            nanos: i64::try_from(d.as_nanos()).unwrap_or(i64::MAX),
        }
    }

    /// `self + d`, saturating.
    pub fn saturating_add(self, d: Duration) -> Self {
        let dn = i64::try_from(d.as_nanos()).unwrap_or(i64::MAX);
        Self {
            nanos: self.nanos.saturating_add(dn),
        }
    }

    /// `self - earlier` if non-negative, else `None`.
    pub fn checked_since(self, earlier: RosTime) -> Option<Duration> {
        let diff = self.nanos.checked_sub(earlier.nanos)?;
        u64::try_from(diff).ok().map(Duration::from_nanos)
    }
}

impl fmt::Display for RosTime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (s, ns) = self.to_sec_nanosec();
        write!(f, "{s}.{ns:09}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sec_nanosec_round_trip_and_normalisation() {
        let t = RosTime::from_sec_nanosec(12, 345_000_000);
        assert_eq!(t.nanos(), 12_345_000_000);
        assert_eq!(t.to_sec_nanosec(), (12, 345_000_000));
        // -0.25 s is (-1 s, 0.75e9 ns) in builtin_interfaces/Time.
        assert_eq!(
            RosTime::from_nanos(-250_000_000).to_sec_nanosec(),
            (-1, 750_000_000)
        );
        assert_eq!(
            RosTime::from_sec_nanosec(1, 1_500_000_000).nanos(),
            2_500_000_000
        );
        assert_eq!(
            RosTime::from_nanos(i64::MAX).to_sec_nanosec(),
            (i32::MAX, 999_999_999)
        );
        assert_eq!(
            RosTime::from_nanos(i64::MIN).to_sec_nanosec(),
            (i32::MIN, 0)
        );
    }

    #[test]
    fn float_conversions() {
        assert_eq!(RosTime::from_secs_f64(1.5).nanos(), 1_500_000_000);
        assert_eq!(RosTime::from_secs_f64(f64::NAN), RosTime::ZERO);
        assert_eq!(RosTime::from_secs_f64(1e300).nanos(), i64::MAX);
        assert!((RosTime::from_nanos(2_500_000_000).as_secs_f64() - 2.5).abs() < 1e-12);
        assert_eq!(
            RosTime::from_nanos(1_000_000_007).to_string(),
            "1.000000007"
        );
    }

    #[test]
    fn arithmetic() {
        let t = RosTime::from_nanos(100);
        assert_eq!(t.saturating_add(Duration::from_nanos(5)).nanos(), 105);
        assert_eq!(
            RosTime::from_nanos(105).checked_since(t),
            Some(Duration::from_nanos(5))
        );
        assert_eq!(t.checked_since(RosTime::from_nanos(105)), None);
        assert!(RosTime::system_now().nanos() > 1_600_000_000 * NANOS_PER_SEC);
    }
}
