//! The AV's frames and ego state as the standard ROS messages (issue 16 item 5): what
//! sim_bridge publishes so that tools (RViz, Foxglove, tf2) and a real localisation stack
//! can take its place.
//!
//! - [`static_transforms`] (`/tf_static`): `base_link` → every sensor frame, as mounted in
//!   [`SensorsConfig`]: the radars at their mounts (x, y, yaw); the GPS antenna at the AV
//!   centre on the road surface (`riskmerge_sim_bridge::sensors::gps`), so identity; the
//!   lane cameras identity too, because a `LaneMarking` is expressed in the AV's own axes
//!   from its centre (`lateral_offset_m` along the AV's y axis), which is what their frame
//!   ids name. A frame id used twice, or equal to the AV frame, is given once / not at all
//!   (tf2 allows one parent per frame, and no self-transform).
//! - [`dynamic_transforms`] (`/tf`): `map` → `odom` (the configured `odometry.odom_origin`,
//!   identity by default) and `odom` → `base_link` (the AV's pose in `odom`), so that the
//!   two composed are the AV's ground-truth pose in `map`.
//! - [`odometry_message`] (`/odom`, `nav_msgs/Odometry`): header frame `odom`, child
//!   `base_link`; the pose is the AV's pose in `odom` (the same as `odom` → `base_link`),
//!   the twist is in `base_link`: `linear.x` the speed along the heading, `angular.z` the
//!   yaw rate, as the odometry measured them ([`OdometryTwist`]).
//!
//! Covariances (row-major 6×6, order x, y, z, rotation about x, y, z), as honest as the
//! simulation allows:
//! - pose: all 0. It is the simulator's own pose of the AV, exact; z, roll and pitch are 0
//!   on the planar road. (Perception does not use it.)
//! - twist: `linear.x` and `angular.z` the variances of the odometry's noise
//!   ([`OdometryTwist`]: `odometry.speed_sd_mps²` and `yaw_rate_sd_radps²` with simulated
//!   sensors, 0 for the exact odometry of ground-truth runs); `linear.y`
//!   [`UNMEASURED_VARIANCE`]: an odometer does not measure the sideslip of the AV's centre
//!   (up to v·sin β of the bicycle model) and reports 0; `linear.z`, rotation about x and y
//!   0 (planar, exact); off-diagonal 0 (independent noise).

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::geometry_msgs::msg::{
    PoseWithCovariance, TransformStamped, Twist, TwistWithCovariance, Vector3,
};
use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_msgs::tf2_msgs::msg::TFMessage;

use crate::config::{OdometryConfig, SensorsConfig};
use crate::frames::{MAP_FRAME_ID, Pose2};

/// Variance given to a twist component the odometry does not measure (`linear.y`): ROS has
/// no "unknown" marker for one entry of an `Odometry` covariance, and a variance far
/// beyond any plausible value ((1000 m/s)²) says the reported 0 carries no information.
pub const UNMEASURED_VARIANCE: f64 = 1e6;

/// Indices of the diagonal of a row-major 6×6 covariance: x, y, z, rotation about x, y, z.
pub const DIAGONAL: [usize; 6] = [0, 7, 14, 21, 28, 35];

fn stamped(parent: &str, child: &str, stamp: &Time, pose: Pose2) -> TransformStamped {
    TransformStamped {
        header: Header {
            stamp: stamp.clone(),
            frame_id: parent.to_owned(),
        },
        child_frame_id: child.to_owned(),
        transform: pose.to_transform(),
    }
}

/// The sensor frames and their poses in the AV frame, in the order cameras left and right,
/// radars front, rear, left, right, GPS; a frame id already given (or the AV frame's own)
/// is skipped.
pub fn sensor_frames(cfg: &SensorsConfig) -> Vec<(String, Pose2)> {
    let mut all: Vec<(&str, Pose2)> = vec![
        (cfg.camera_left.frame_id.as_str(), Pose2::default()),
        (cfg.camera_right.frame_id.as_str(), Pose2::default()),
    ];
    for r in cfg.radars.all() {
        all.push((r.frame_id.as_str(), r.mount.pose()));
    }
    all.push((cfg.gps.frame_id.as_str(), Pose2::default()));
    let mut out: Vec<(String, Pose2)> = Vec::new();
    for (frame, pose) in all {
        if frame != cfg.odometry.frame_id && !out.iter().any(|(f, _)| f == frame) {
            out.push((frame.to_owned(), pose));
        }
    }
    out
}

/// `/tf_static`: the AV frame (`odometry.frame_id`) → every sensor frame
/// ([`sensor_frames`]), stamped `stamp`, in one message (as tf2's
/// `StaticTransformBroadcaster` keeps them).
pub fn static_transforms(cfg: &SensorsConfig, stamp: &Time) -> TFMessage {
    let base = cfg.odometry.frame_id.as_str();
    TFMessage {
        transforms: sensor_frames(cfg)
            .into_iter()
            .map(|(frame, pose)| stamped(base, &frame, stamp, pose))
            .collect(),
    }
}

/// The AV's pose in the odom frame for its pose `av_in_map` in `map`.
pub fn pose_in_odom(cfg: &OdometryConfig, av_in_map: Pose2) -> Pose2 {
    cfg.odom_origin.pose().inverse().compose(&av_in_map)
}

/// `/tf` of one instant: `map` → `odom` (`odometry.odom_origin`) and `odom` → the AV frame
/// ([`pose_in_odom`]), stamped `stamp`.
pub fn dynamic_transforms(cfg: &OdometryConfig, stamp: &Time, av_in_map: Pose2) -> TFMessage {
    TFMessage {
        transforms: vec![
            stamped(
                MAP_FRAME_ID,
                &cfg.odom_frame_id,
                stamp,
                cfg.odom_origin.pose(),
            ),
            stamped(
                &cfg.odom_frame_id,
                &cfg.frame_id,
                stamp,
                pose_in_odom(cfg, av_in_map),
            ),
        ],
    }
}

/// What the odometry measured: the twist of an [`odometry_message`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OdometryTwist {
    /// Speed along the AV's heading (m/s), `twist.linear.x`.
    pub speed_mps: f64,
    /// Yaw rate (rad/s), `twist.angular.z`.
    pub yaw_rate_radps: f64,
    /// Variance of the speed ((m/s)²).
    pub speed_var: f64,
    /// Variance of the yaw rate ((rad/s)²).
    pub yaw_rate_var: f64,
}

/// `nav_msgs/Odometry` of the AV at `stamp`: pose [`pose_in_odom`] (covariance 0: exact),
/// twist `twist` in the AV frame (see the module's covariances).
pub fn odometry_message(
    cfg: &OdometryConfig,
    stamp: &Time,
    av_in_map: Pose2,
    twist: &OdometryTwist,
) -> Odometry {
    let mut tc = [0.0; 36];
    tc[DIAGONAL[0]] = twist.speed_var;
    tc[DIAGONAL[1]] = UNMEASURED_VARIANCE;
    tc[DIAGONAL[5]] = twist.yaw_rate_var;
    Odometry {
        header: Header {
            stamp: stamp.clone(),
            frame_id: cfg.odom_frame_id.clone(),
        },
        child_frame_id: cfg.frame_id.clone(),
        pose: PoseWithCovariance {
            pose: pose_in_odom(cfg, av_in_map).to_pose(),
            covariance: [0.0; 36],
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: Vector3 {
                    x: twist.speed_mps,
                    y: 0.0,
                    z: 0.0,
                },
                angular: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: twist.yaw_rate_radps,
                },
            },
            covariance: tc,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PlanarPose;
    use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

    fn near(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    fn stamp() -> Time {
        Time {
            sec: 120,
            nanosec: 20_000_000,
        }
    }

    #[test]
    fn static_frames_are_the_shipped_mounts() {
        let tf = static_transforms(&SensorsConfig::default(), &stamp());
        let got: Vec<(&str, &str)> = tf
            .transforms
            .iter()
            .map(|t| (t.header.frame_id.as_str(), t.child_frame_id.as_str()))
            .collect();
        assert_eq!(
            got,
            [
                ("base_link", "camera_left"),
                ("base_link", "camera_right"),
                ("base_link", "radar_front"),
                ("base_link", "radar_rear"),
                ("base_link", "radar_left"),
                ("base_link", "radar_right"),
                ("base_link", "gps"),
            ]
        );
        assert!(tf.transforms.iter().all(|t| t.header.stamp == stamp()));
        let by = |f: &str| {
            let t = tf
                .transforms
                .iter()
                .find(|t| t.child_frame_id == f)
                .unwrap();
            (
                t.transform.translation.clone(),
                t.transform.rotation.clone(),
            )
        };
        // Front radar: 2.5 m ahead of the centre (half the 5 m AV), looking forward.
        let (p, q) = by("radar_front");
        assert_eq!((p.x, p.y, p.z, q.z, q.w), (2.5, 0.0, 0.0, 0.0, 1.0));
        // Rear radar at the rear-left corner (−2.5, 1.0) looking back: yaw π, q = (0,0,1,0).
        let (p, q) = by("radar_rear");
        assert_eq!((p.x, p.y), (-2.5, 1.0));
        assert!(near(q.z, 1.0) && near(q.w, 0.0), "{q:?}");
        // Left radar at (0, 1) looking left: yaw 90°, q = (0, 0, √2/2, √2/2); right mirrored.
        let (p, q) = by("radar_left");
        assert_eq!((p.x, p.y), (0.0, 1.0));
        assert!(near(q.z, SQRT_2 / 2.0) && near(q.w, SQRT_2 / 2.0));
        let (p, q) = by("radar_right");
        assert_eq!((p.x, p.y), (0.0, -1.0));
        assert!(near(q.z, -SQRT_2 / 2.0) && near(q.w, SQRT_2 / 2.0));
        for f in ["camera_left", "camera_right", "gps"] {
            let (p, q) = by(f);
            assert_eq!(
                (p.x, p.y, p.z, q.x, q.y, q.z, q.w),
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
            );
        }
    }

    #[test]
    fn repeated_frames_are_given_once() {
        let mut cfg = SensorsConfig::default();
        cfg.camera_right.frame_id = "camera_left".to_owned();
        cfg.gps.frame_id = "base_link".to_owned();
        let frames: Vec<String> = sensor_frames(&cfg).into_iter().map(|(f, _)| f).collect();
        assert_eq!(
            frames,
            [
                "camera_left",
                "radar_front",
                "radar_rear",
                "radar_left",
                "radar_right"
            ]
        );
    }

    #[test]
    fn dynamic_transforms_compose_to_the_av_pose() {
        let mut cfg = OdometryConfig::default();
        let av = Pose2::new(812.25, 3.9, 0.02);
        // Identity map → odom: odom → base_link is the AV pose itself, exactly.
        let tf = dynamic_transforms(&cfg, &stamp(), av);
        let [m, o] = &tf.transforms[..] else {
            panic!("two transforms")
        };
        assert_eq!(
            (m.header.frame_id.as_str(), m.child_frame_id.as_str()),
            ("map", "odom")
        );
        assert_eq!(
            (o.header.frame_id.as_str(), o.child_frame_id.as_str()),
            ("odom", "base_link")
        );
        assert_eq!(Pose2::from_transform(&m.transform), Pose2::default());
        assert_eq!(
            (o.transform.translation.x, o.transform.translation.y),
            (812.25, 3.9)
        );
        assert!(near(Pose2::from_transform(&o.transform).yaw, 0.02));
        // odom at (800, 0) in map, turned 90° left: the AV 12.25 m ahead and 3.9 m left of
        // odom's origin in map is (3.9, −12.25) in odom (odom's x axis is map's y).
        cfg.odom_origin = PlanarPose {
            x_m: 800.0,
            y_m: 0.0,
            yaw_rad: FRAC_PI_2,
        };
        let tf = dynamic_transforms(&cfg, &stamp(), av);
        let odom_base = Pose2::from_transform(&tf.transforms[1].transform);
        assert!(
            near(odom_base.x, 3.9) && near(odom_base.y, -12.25),
            "{odom_base:?}"
        );
        assert!(near(odom_base.yaw, 0.02 - FRAC_PI_2));
        let back = Pose2::from_transform(&tf.transforms[0].transform).compose(&odom_base);
        assert!(near(back.x, av.x) && near(back.y, av.y) && near(back.yaw, av.yaw));
    }

    #[test]
    fn odometry_message_by_hand() {
        let cfg = OdometryConfig::default();
        let twist = OdometryTwist {
            speed_mps: 24.5,
            yaw_rate_radps: -0.01,
            speed_var: 0.0025,
            yaw_rate_var: 4e-6,
        };
        let o = odometry_message(&cfg, &stamp(), Pose2::new(100.0, -3.7, PI / 6.0), &twist);
        assert_eq!(o.header.frame_id, "odom");
        assert_eq!(o.child_frame_id, "base_link");
        assert_eq!(o.header.stamp, stamp());
        let p = &o.pose.pose;
        assert_eq!(
            (p.position.x, p.position.y, p.position.z),
            (100.0, -3.7, 0.0)
        );
        // 30°: (0, 0, sin 15°, cos 15°).
        assert!(near(p.orientation.z, (15f64).to_radians().sin()));
        assert!(near(p.orientation.w, (15f64).to_radians().cos()));
        assert_eq!(o.pose.covariance, [0.0; 36]);
        let t = &o.twist.twist;
        assert_eq!((t.linear.x, t.linear.y, t.linear.z), (24.5, 0.0, 0.0));
        assert_eq!((t.angular.x, t.angular.y, t.angular.z), (0.0, 0.0, -0.01));
        let c = &o.twist.covariance;
        assert_eq!(
            (c[0], c[7], c[14], c[21], c[28], c[35]),
            (0.0025, 1e6, 0.0, 0.0, 0.0, 4e-6)
        );
        assert_eq!(c.iter().filter(|v| **v != 0.0).count(), 3);
    }
}
