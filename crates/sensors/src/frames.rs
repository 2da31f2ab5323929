//! Frames: 2-D transforms between the road frame, the AV frame and a sensor frame, and
//! their ROS forms (`geometry_msgs/Quaternion`, `Pose`, `Transform`).
//!
//! The frames are REP 105's: `map` (the road frame of the ground truth: x along the road,
//! y to the left, z up, origin at the road's origin), `odom` (its pose in `map` is the
//! odometry's `odom_origin`, identity by default: the simulated odometry does not drift),
//! `base_link` (the AV: origin at its footprint centre on the road surface, x forward,
//! y left, z up) and one frame per sensor, fixed to `base_link` ([`crate::tf`]). Everything
//! is planar: a pose is x, y and a yaw about z; roll, pitch and z are 0.

use riskmerge_msgs::geometry_msgs::msg::{Point, Pose, Quaternion, Transform, Vector3};

use crate::config::Mount;

/// The fixed world frame: the road frame of the ground truth (`/sim/ground_truth`).
pub const MAP_FRAME_ID: &str = "map";

/// Rotate `(x, y)` by `angle` (counter-clockwise).
pub fn rotate(x: f64, y: f64, angle: f64) -> (f64, f64) {
    let (s, c) = angle.sin_cos();
    (c * x - s * y, s * x + c * y)
}

/// The unit quaternion of a rotation by `yaw` about z: `(0, 0, sin(yaw/2), cos(yaw/2))`.
pub fn yaw_to_quaternion(yaw: f64) -> Quaternion {
    let (s, c) = (0.5 * yaw).sin_cos();
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    }
}

/// The yaw (rad, in (−π, π]) of a quaternion: the rotation of the x axis about z,
/// `atan2(2(wz + xy), 1 − 2(y² + z²))` (exact for a rotation about z alone; for any other
/// the heading of the rotated x axis projected on the plane). Need not be normalised.
pub fn quaternion_to_yaw(q: &Quaternion) -> f64 {
    let n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    (2.0 * (q.w * q.z + q.x * q.y)).atan2(n - 2.0 * (q.y * q.y + q.z * q.z))
}

/// A planar pose: a frame's origin (x, y, m) and the yaw of its x axis (rad,
/// counter-clockwise) in its parent frame. As a transform it maps a point of the frame to
/// the parent: `p_parent = R(yaw)·p + (x, y)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose2 {
    /// Origin x in the parent (m).
    pub x: f64,
    /// Origin y in the parent (m).
    pub y: f64,
    /// Yaw of the x axis from the parent's (rad, counter-clockwise).
    pub yaw: f64,
}

impl Pose2 {
    /// The pose `(x, y, yaw)`.
    pub fn new(x: f64, y: f64, yaw: f64) -> Pose2 {
        Pose2 { x, y, yaw }
    }

    /// `self ∘ child`: the pose in `self`'s parent of a frame whose pose in `self` is
    /// `child` (tf2's `parent_T_self * self_T_child`).
    pub fn compose(&self, child: &Pose2) -> Pose2 {
        let (dx, dy) = rotate(child.x, child.y, self.yaw);
        Pose2 {
            x: self.x + dx,
            y: self.y + dy,
            yaw: self.yaw + child.yaw,
        }
    }

    /// The inverse transform: the parent's pose in this frame.
    pub fn inverse(&self) -> Pose2 {
        let (x, y) = rotate(-self.x, -self.y, -self.yaw);
        Pose2 {
            x,
            y,
            yaw: -self.yaw,
        }
    }

    /// A point of this frame in the parent.
    pub fn apply(&self, x: f64, y: f64) -> (f64, f64) {
        let (dx, dy) = rotate(x, y, self.yaw);
        (self.x + dx, self.y + dy)
    }

    /// As `geometry_msgs/Transform` (z = 0, rotation about z).
    pub fn to_transform(&self) -> Transform {
        Transform {
            translation: Vector3 {
                x: self.x,
                y: self.y,
                z: 0.0,
            },
            rotation: yaw_to_quaternion(self.yaw),
        }
    }

    /// As `geometry_msgs/Pose` (z = 0, orientation about z).
    pub fn to_pose(&self) -> Pose {
        Pose {
            position: Point {
                x: self.x,
                y: self.y,
                z: 0.0,
            },
            orientation: yaw_to_quaternion(self.yaw),
        }
    }

    /// The planar part of a transform (its z, roll and pitch are dropped).
    pub fn from_transform(t: &Transform) -> Pose2 {
        Pose2 {
            x: t.translation.x,
            y: t.translation.y,
            yaw: quaternion_to_yaw(&t.rotation),
        }
    }

    /// The planar part of a pose (its z, roll and pitch are dropped).
    pub fn from_pose(p: &Pose) -> Pose2 {
        Pose2 {
            x: p.position.x,
            y: p.position.y,
            yaw: quaternion_to_yaw(&p.orientation),
        }
    }
}

impl Mount {
    /// A point of the AV frame → this sensor's frame.
    pub fn av_to_sensor(&self, x: f64, y: f64) -> (f64, f64) {
        rotate(x - self.x_m, y - self.y_m, -self.yaw_rad)
    }

    /// A point of this sensor's frame → the AV frame.
    pub fn sensor_to_av(&self, x: f64, y: f64) -> (f64, f64) {
        self.pose().apply(x, y)
    }

    /// The sensor frame's pose in the AV frame (`base_link`).
    pub fn pose(&self) -> Pose2 {
        Pose2::new(self.x_m, self.y_m, self.yaw_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_6, PI, SQRT_2};

    fn near(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn rear_mount_round_trip_by_hand() {
        let rear = Mount {
            x_m: -2.5,
            y_m: 0.0,
            yaw_rad: std::f64::consts::PI,
        };
        // 20 m behind the AV centre, 3.7 m left: 17.5 m behind the rear radar, which looks
        // backwards, so +17.5 along its boresight and 3.7 m to its right (y = −3.7).
        let (x, y) = rear.av_to_sensor(-20.0, 3.7);
        assert!(
            (x - 17.5).abs() < 1e-12 && (y + 3.7).abs() < 1e-12,
            "{x} {y}"
        );
        let (bx, by) = rear.sensor_to_av(x, y);
        assert!((bx + 20.0).abs() < 1e-12 && (by - 3.7).abs() < 1e-12);
        let left = Mount {
            x_m: 0.0,
            y_m: 1.0,
            yaw_rad: std::f64::consts::FRAC_PI_2,
        };
        // 4 m ahead, 3.7 m left of the centre: 2.7 m along the left boresight, 4 m to its right.
        let (x, y) = left.av_to_sensor(4.0, 3.7);
        assert!(
            (x - 2.7).abs() < 1e-12 && (y + 4.0).abs() < 1e-12,
            "{x} {y}"
        );
    }

    #[test]
    fn quaternions_of_hand_computed_yaws() {
        // Identity; a quarter turn left: (0, 0, sin 45°, cos 45°) = (0, 0, √2/2, √2/2);
        // a half turn: (0, 0, 1, 0) (w = cos 90° = 6e-17); a quarter turn right.
        let q = yaw_to_quaternion(0.0);
        assert_eq!((q.x, q.y, q.z, q.w), (0.0, 0.0, 0.0, 1.0));
        let q = yaw_to_quaternion(FRAC_PI_2);
        assert!(near(q.z, SQRT_2 / 2.0) && near(q.w, SQRT_2 / 2.0) && q.x == 0.0 && q.y == 0.0);
        let q = yaw_to_quaternion(PI);
        assert!(near(q.z, 1.0) && near(q.w, 0.0));
        let q = yaw_to_quaternion(-FRAC_PI_2);
        assert!(near(q.z, -SQRT_2 / 2.0) && near(q.w, SQRT_2 / 2.0));
        // 30°: (0, 0, sin 15°, cos 15°) = (0, 0, (√6 − √2)/4, (√6 + √2)/4).
        let q = yaw_to_quaternion(FRAC_PI_6);
        let (s6, s2) = (6f64.sqrt(), 2f64.sqrt());
        assert!(near(q.z, (s6 - s2) / 4.0) && near(q.w, (s6 + s2) / 4.0));
        // Unit length.
        for yaw in [-3.0, -1.0, 0.3, 2.5, 7.0] {
            let q = yaw_to_quaternion(yaw);
            assert!(near(q.z * q.z + q.w * q.w, 1.0));
        }
    }

    #[test]
    fn yaw_back_from_quaternions() {
        for yaw in [0.0, 0.3, -0.3, FRAC_PI_2, -FRAC_PI_2, 3.0, -3.0, PI] {
            assert!(
                near(quaternion_to_yaw(&yaw_to_quaternion(yaw)), yaw),
                "{yaw}"
            );
        }
        // Beyond ±π the yaw comes back wrapped; the sign of the quaternion does not matter.
        assert!(near(
            quaternion_to_yaw(&yaw_to_quaternion(2.0 * PI + 0.5)),
            0.5
        ));
        let q = yaw_to_quaternion(1.0);
        let minus = Quaternion {
            x: -q.x,
            y: -q.y,
            z: -q.z,
            w: -q.w,
        };
        assert!(near(quaternion_to_yaw(&minus), 1.0));
        // Not normalised: a quaternion scaled by 2 is the same rotation.
        let q2 = Quaternion {
            x: 0.0,
            y: 0.0,
            z: 2.0 * FRAC_PI_4.sin(),
            w: 2.0 * FRAC_PI_4.cos(),
        };
        assert!(near(quaternion_to_yaw(&q2), FRAC_PI_2));
        // A rotation of 90° about x (roll) leaves the x axis where it was: yaw 0.
        let roll = Quaternion {
            x: FRAC_PI_4.sin(),
            y: 0.0,
            z: 0.0,
            w: FRAC_PI_4.cos(),
        };
        assert!(near(quaternion_to_yaw(&roll), 0.0));
    }

    #[test]
    fn composition_and_inverse_by_hand() {
        // odom at (100, 3) in map turned 90° left; base_link at (10, 2) in odom, yaw 0.1:
        // in map x = 100 − 2 = 98, y = 3 + 10 = 13, yaw 90° + 0.1.
        let map_odom = Pose2::new(100.0, 3.0, FRAC_PI_2);
        let odom_base = Pose2::new(10.0, 2.0, 0.1);
        let map_base = map_odom.compose(&odom_base);
        assert!(
            near(map_base.x, 98.0) && near(map_base.y, 13.0),
            "{map_base:?}"
        );
        assert!(near(map_base.yaw, FRAC_PI_2 + 0.1));
        // The inverse of (100, 3, 90°): map's origin in odom is (−100, −3) rotated by −90°,
        // (−3, 100), and map's x axis points along odom's −y (yaw −90°).
        let inv = map_odom.inverse();
        assert!(near(inv.x, -3.0) && near(inv.y, 100.0) && near(inv.yaw, -FRAC_PI_2));
        let back = inv.compose(&map_base);
        assert!(
            near(back.x, 10.0) && near(back.y, 2.0) && near(back.yaw, 0.1),
            "{back:?}"
        );
        let id = map_odom.compose(&inv);
        assert!(near(id.x, 0.0) && near(id.y, 0.0) && near(id.yaw, 0.0));
        // apply: the point (1, 0) of odom is 1 m along its x axis, i.e. (100, 4) in map.
        let (x, y) = map_odom.apply(1.0, 0.0);
        assert!(near(x, 100.0) && near(y, 4.0));
        // The identity leaves a pose exactly as it is (the default map → odom).
        let p = Pose2::new(1234.5678, 3.7, -0.0123);
        assert_eq!(Pose2::default().inverse().compose(&p), p);
    }

    #[test]
    fn ros_forms_by_hand() {
        let p = Pose2::new(2.5, -1.0, FRAC_PI_2);
        let t = p.to_transform();
        assert_eq!(
            (t.translation.x, t.translation.y, t.translation.z),
            (2.5, -1.0, 0.0)
        );
        assert!(near(t.rotation.z, SQRT_2 / 2.0) && near(t.rotation.w, SQRT_2 / 2.0));
        let q = p.to_pose();
        assert_eq!((q.position.x, q.position.y, q.position.z), (2.5, -1.0, 0.0));
        assert_eq!(q.orientation, t.rotation);
        let back = Pose2::from_transform(&t);
        assert!(near(back.x, 2.5) && near(back.y, -1.0) && near(back.yaw, FRAC_PI_2));
        assert_eq!(Pose2::from_pose(&q), back);
        // A mount's pose: the rear radar at the rear-left corner looking back.
        let m = Mount {
            x_m: -2.5,
            y_m: 1.0,
            yaw_rad: PI,
        };
        assert_eq!(m.pose(), Pose2::new(-2.5, 1.0, PI));
        // Its pose maps sensor points as sensor_to_av does.
        let (ax, ay) = m.pose().apply(17.5, -3.7);
        let (bx, by) = m.sensor_to_av(17.5, -3.7);
        assert!(near(ax, bx) && near(ay, by));
    }
}
