//! Simulation time ↔ `builtin_interfaces/Time`.

/// Seconds ↔ ROS time: the one conversion of `riskmerge_msgs::time` (rounded to the
/// nanosecond; clamped to the `int32` seconds range; non-finite → 0).
pub use riskmerge_msgs::time::{from_sec as to_ros_time, to_sec as from_ros_time};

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
}
