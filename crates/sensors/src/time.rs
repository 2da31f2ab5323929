//! Simulation time ↔ `builtin_interfaces/Time`.

use riskmerge_msgs::builtin_interfaces::msg::Time;

/// Seconds → ROS time (rounded to the nanosecond; clamped to the `int32` seconds range;
/// non-finite → 0).
pub fn to_ros_time(t: f64) -> Time {
    if !t.is_finite() {
        return Time::default();
    }
    let t = t.clamp(f64::from(i32::MIN), f64::from(i32::MAX));
    let mut sec = t.floor();
    let mut nanosec = ((t - sec) * 1e9).round();
    if nanosec >= 1e9 {
        sec += 1.0;
        nanosec -= 1e9;
    }
    // Both are integral and in range after the clamps.
    Time {
        sec: sec as i32,
        nanosec: nanosec as u32,
    }
}

/// ROS time → seconds.
pub fn from_ros_time(t: &Time) -> f64 {
    f64::from(t.sec) + f64::from(t.nanosec) * 1e-9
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
        assert_eq!(to_ros_time(f64::NAN), Time::default());
    }
}
