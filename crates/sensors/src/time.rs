//! Simulation time ↔ `builtin_interfaces/Time`, and per-sensor publishing schedules.

/// Seconds ↔ ROS time: the one conversion of `riskmerge_msgs::time` (rounded to the
/// nanosecond; clamped to the `int32` seconds range; non-finite → 0).
pub use riskmerge_msgs::time::{from_sec as to_ros_time, to_sec as from_ros_time};

/// When a sensor publishes: at `phase + n / rate` for n = 0, 1, 2, … — at the first
/// simulation step whose time reaches the instant (the stamp is that step's time). When
/// the simulator's step is longer than the period, one message is published per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    phase: f64,
    period: f64,
    next: u64,
}

impl Schedule {
    /// A schedule at `rate_hz` starting at `phase_s` (validated positive and finite).
    pub fn new(rate_hz: f64, phase_s: f64) -> Schedule {
        Schedule {
            phase: phase_s,
            period: 1.0 / rate_hz,
            next: 0,
        }
    }

    /// Whether a message is due at `t`; if so the schedule moves past `t`.
    pub fn due(&mut self, t: f64) -> bool {
        const EPS: f64 = 1e-9;
        let next_time = self.phase + self.next as f64 * self.period;
        if t.is_nan() || t + EPS < next_time {
            return false;
        }
        let n = ((t - self.phase) / self.period + EPS).floor().max(0.0);
        // n is a non-negative integer-valued float here.
        self.next = n as u64 + 1;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ros_time_round_trip() {
        let t = to_ros_time(12.345_678_901);
        assert_eq!((t.sec, t.nanosec), (12, 345_678_901));
        let t = to_ros_time(0.999_999_999_9);
        assert_eq!((t.sec, t.nanosec), (1, 0));
        assert!((from_ros_time(&to_ros_time(7.25)) - 7.25).abs() < 1e-12);
        assert_eq!(
            to_ros_time(f64::NAN),
            riskmerge_msgs::builtin_interfaces::msg::Time::default()
        );
    }

    #[test]
    fn schedule_fires_at_first_step_past_each_instant() {
        // 20 Hz on a 0.02 s step: instants 0, 0.05, 0.10, ... → steps 0, 0.06, 0.10, 0.16, 0.20.
        let mut s = Schedule::new(20.0, 0.0);
        let fired: Vec<u32> = (0..11).filter(|&k| s.due(f64::from(k) * 0.02)).collect();
        assert_eq!(fired, vec![0, 3, 5, 8, 10]);
        // 100 Hz on a 0.02 s step: every step, no burst.
        let mut s = Schedule::new(100.0, 0.0);
        assert!((0..5).all(|k| s.due(f64::from(k) * 0.02)));
        let mut s = Schedule::new(10.0, 0.03);
        assert!(!s.due(0.02));
        assert!(s.due(0.04));
    }
}
