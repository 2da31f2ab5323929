//! The suite's controller command (`ackermann_msgs/AckermannDriveStamped` on
//! `control/command`) as Autoware's `autoware_control_msgs/Control`.
//!
//! Mapping: both stamps and both `control_time`s are the command's `header.stamp`;
//! `lateral.steering_tire_angle` = `drive.steering_angle` (the virtual front tyre of the
//! bicycle model, positive to the left, in both messages); `lateral.steering_tire_rotation_rate`
//! = `drive.steering_angle_velocity`, defined only when non-zero (0 is Ackermann's "as fast as
//! possible"); `longitudinal.velocity` = `drive.speed`, `acceleration` = `drive.acceleration`
//! (always defined: the suite's controller commands an acceleration),
//! `jerk` = `drive.jerk`, defined only when non-zero (as the rotation rate).

use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::autoware_control_msgs::msg::{Control, Lateral, Longitudinal};

/// The command as Autoware's `Control`; a non-finite field is an error naming it.
pub fn control_from_ackermann(cmd: &AckermannDriveStamped) -> Result<Control, String> {
    let d = &cmd.drive;
    for (name, v) in [
        ("drive.steering_angle", d.steering_angle),
        ("drive.steering_angle_velocity", d.steering_angle_velocity),
        ("drive.speed", d.speed),
        ("drive.acceleration", d.acceleration),
        ("drive.jerk", d.jerk),
    ] {
        if !v.is_finite() {
            return Err(format!("AckermannDriveStamped: {name} = {v} is not finite"));
        }
    }
    let stamp = cmd.header.stamp.clone();
    Ok(Control {
        stamp: stamp.clone(),
        control_time: stamp.clone(),
        lateral: Lateral {
            stamp: stamp.clone(),
            control_time: stamp.clone(),
            steering_tire_angle: d.steering_angle,
            steering_tire_rotation_rate: d.steering_angle_velocity,
            is_defined_steering_tire_rotation_rate: d.steering_angle_velocity != 0.0,
        },
        longitudinal: Longitudinal {
            stamp: stamp.clone(),
            control_time: stamp,
            velocity: d.speed,
            acceleration: d.acceleration,
            jerk: d.jerk,
            is_defined_acceleration: true,
            is_defined_jerk: d.jerk != 0.0,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_msgs::time::from_sec;

    #[test]
    fn fields_map_one_to_one_and_non_finite_is_named() {
        let mut cmd = AckermannDriveStamped::default();
        cmd.header.stamp = from_sec(12.5);
        cmd.drive.steering_angle = -0.03;
        cmd.drive.speed = 21.5;
        cmd.drive.acceleration = 1.25;
        let c = control_from_ackermann(&cmd).unwrap();
        assert_eq!(c.stamp, from_sec(12.5));
        assert_eq!(c.longitudinal.control_time, from_sec(12.5));
        assert_eq!(c.lateral.steering_tire_angle, -0.03);
        assert!(!c.lateral.is_defined_steering_tire_rotation_rate);
        assert_eq!(
            (c.longitudinal.velocity, c.longitudinal.acceleration),
            (21.5, 1.25)
        );
        assert!(c.longitudinal.is_defined_acceleration && !c.longitudinal.is_defined_jerk);
        cmd.drive.jerk = 0.5;
        assert!(
            control_from_ackermann(&cmd)
                .unwrap()
                .longitudinal
                .is_defined_jerk
        );
        cmd.drive.speed = f32::NAN;
        let e = control_from_ackermann(&cmd).unwrap_err();
        assert!(e.contains("drive.speed"), "{e}");
    }
}
