//! Typed sensor configuration. Every default lives in the [`Default`] impls of this file
//! (and nowhere else); `config/sensors.param.yaml` mirrors them (a test checks it).
//!
//! Frames: the AV frame `base_link` has its origin at the AV's footprint centre, x forward,
//! y left, z up. A sensor's mount is its position and yaw in that frame.

use riskmerge_params::{Checker, NodeConfig, Range};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default AV length and width (m), as `riskmerge_dynamics::bicycle::BicycleParams`.
const AV_LENGTH: f64 = 5.0;
const AV_WIDTH: f64 = 2.0;

/// Pose of a sensor in the AV frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Mount {
    /// Position x (m, forward of the AV centre).
    pub x_m: f64,
    /// Position y (m, left of the AV centre).
    pub y_m: f64,
    /// Yaw of the sensor's x axis (boresight) from the AV's x axis (rad, counter-clockwise).
    pub yaw_rad: f64,
}

/// Geodetic anchor of the road frame (WGS84) used by the GPS and by perception.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GeoOrigin {
    /// Latitude of the road frame's origin (x = 0, y = 0) (degrees, north positive).
    pub latitude_deg: f64,
    /// Longitude of the origin (degrees, east positive).
    pub longitude_deg: f64,
    /// Ellipsoidal height of the road surface at the origin (m above WGS84).
    pub altitude_m: f64,
    /// Direction of the road's +x axis, counter-clockwise from east (rad); 0 = x east,
    /// y north.
    pub road_heading_rad: f64,
}

impl Default for GeoOrigin {
    fn default() -> Self {
        // Near Clemson, SC (the dissertation's university); any origin works.
        GeoOrigin {
            latitude_deg: 34.6834,
            longitude_deg: -82.8374,
            altitude_m: 250.0,
            road_heading_rad: 0.0,
        }
    }
}

/// One side-looking lane-marking camera.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CameraConfig {
    /// Whether the camera publishes at all.
    pub enabled: bool,
    /// `header.frame_id` of its messages.
    pub frame_id: String,
    /// Publishing rate (Hz, in simulation time).
    pub rate_hz: f64,
    /// Time of the first message (s).
    pub phase_s: f64,
    /// Probability that a due message is not published at all.
    pub dropout_probability: f64,
    /// Probability that a published message reports `detected = false` (marking missed).
    pub miss_probability: f64,
    /// Farthest lateral distance at which a marking is detected (m).
    pub max_lateral_range_m: f64,
    /// Standard deviation of the lateral-offset noise (m).
    pub offset_sd_m: f64,
    /// Standard deviation of the heading noise (rad).
    pub heading_sd_rad: f64,
}

impl CameraConfig {
    fn side(frame_id: &str) -> Self {
        CameraConfig {
            enabled: true,
            frame_id: frame_id.to_owned(),
            rate_hz: 20.0,
            phase_s: 0.0,
            dropout_probability: 0.0,
            miss_probability: 0.02,
            max_lateral_range_m: 4.0,
            offset_sd_m: 0.05,
            heading_sd_rad: 0.005,
        }
    }
}

/// Noise and detection model of one radar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RadarConfig {
    /// Whether the radar publishes at all.
    pub enabled: bool,
    /// `header.frame_id` (the frame its tracks are expressed in).
    pub frame_id: String,
    /// Pose in the AV frame.
    pub mount: Mount,
    /// Maximum range to a target's centre (m).
    pub max_range_m: f64,
    /// Half of the horizontal field of view (rad); a target is seen when its centre's
    /// azimuth lies within ±this.
    pub half_fov_rad: f64,
    /// Publishing rate (Hz).
    pub rate_hz: f64,
    /// Time of the first message (s).
    pub phase_s: f64,
    /// Probability that a due message is not published.
    pub dropout_probability: f64,
    /// Probability that a visible target appears in a published message.
    pub detection_probability: f64,
    /// Hide targets whose angular extent is covered by one nearer target.
    pub occlusion: bool,
    /// Range noise (m, standard deviation).
    pub range_sd_m: f64,
    /// Azimuth noise (rad).
    pub azimuth_sd_rad: f64,
    /// Relative velocity noise per axis (m/s).
    pub velocity_sd_mps: f64,
    /// Relative acceleration noise per axis (m/s²).
    pub accel_sd_mps2: f64,
    /// Size (length, width) noise (m).
    pub size_sd_m: f64,
}

impl RadarConfig {
    fn new(frame_id: &str, mount: Mount, max_range_m: f64, half_fov_deg: f64) -> Self {
        RadarConfig {
            enabled: true,
            frame_id: frame_id.to_owned(),
            mount,
            max_range_m,
            half_fov_rad: half_fov_deg.to_radians(),
            rate_hz: 20.0,
            phase_s: 0.0,
            dropout_probability: 0.0,
            detection_probability: 0.98,
            occlusion: true,
            range_sd_m: 0.15,
            azimuth_sd_rad: 0.003,
            velocity_sd_mps: 0.1,
            accel_sd_mps2: 0.5,
            size_sd_m: 0.2,
        }
    }
}

/// The four radars.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RadarSet {
    /// Forward-looking long-range radar.
    pub front: RadarConfig,
    /// Rear-looking radar.
    pub rear: RadarConfig,
    /// Left side radar.
    pub left: RadarConfig,
    /// Right side radar.
    pub right: RadarConfig,
}

impl RadarSet {
    /// The radars in the fixed order front, rear, left, right.
    pub fn all(&self) -> [&RadarConfig; 4] {
        [&self.front, &self.rear, &self.left, &self.right]
    }
}

impl Default for RadarSet {
    fn default() -> Self {
        let (hl, hw) = (AV_LENGTH / 2.0, AV_WIDTH / 2.0);
        let m = |x_m, y_m, yaw_rad| Mount { x_m, y_m, yaw_rad };
        RadarSet {
            front: RadarConfig::new("radar_front", m(hl, 0.0, 0.0), 150.0, 30.0),
            // At the rear-left corner **[choice]**: the AV merges and changes lanes to the
            // left, and from the corner the radar looks past a vehicle right behind the AV
            // into the lane on the left (from the centre that vehicle hides all of it beyond
            // ~8 m; `riskmerge_perception::visibility`).
            rear: RadarConfig::new("radar_rear", m(-hl, hw, std::f64::consts::PI), 100.0, 30.0),
            left: RadarConfig::new(
                "radar_left",
                m(0.0, hw, std::f64::consts::FRAC_PI_2),
                40.0,
                75.0,
            ),
            right: RadarConfig::new(
                "radar_right",
                m(0.0, -hw, -std::f64::consts::FRAC_PI_2),
                40.0,
                75.0,
            ),
        }
    }
}

/// The GPS receiver (antenna at the AV centre).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GpsConfig {
    /// Whether the receiver publishes.
    pub enabled: bool,
    /// `header.frame_id`.
    pub frame_id: String,
    /// Publishing rate (Hz).
    pub rate_hz: f64,
    /// Time of the first fix (s).
    pub phase_s: f64,
    /// Probability that a due fix is not published.
    pub dropout_probability: f64,
    /// Horizontal noise per axis (east, north) (m, standard deviation).
    pub horizontal_sd_m: f64,
    /// Vertical noise (m).
    pub vertical_sd_m: f64,
    /// Geodetic anchor of the road frame.
    pub origin: GeoOrigin,
}

impl Default for GpsConfig {
    fn default() -> Self {
        GpsConfig {
            enabled: true,
            frame_id: "gps".to_owned(),
            rate_hz: 10.0,
            phase_s: 0.0,
            dropout_probability: 0.0,
            horizontal_sd_m: 0.5,
            vertical_sd_m: 1.0,
            origin: GeoOrigin::default(),
        }
    }
}

/// A planar pose in a parent frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanarPose {
    /// Origin x in the parent frame (m).
    pub x_m: f64,
    /// Origin y in the parent frame (m).
    pub y_m: f64,
    /// Yaw of the x axis from the parent's x axis (rad, counter-clockwise).
    pub yaw_rad: f64,
}

impl PlanarPose {
    /// As a [`Pose2`](crate::frames::Pose2).
    pub fn pose(&self) -> crate::frames::Pose2 {
        crate::frames::Pose2::new(self.x_m, self.y_m, self.yaw_rad)
    }
}

/// Wheel odometry: speed along the AV's heading and yaw rate, published as the twist of
/// `nav_msgs/Odometry` (`/odom`: pose in `odom_frame_id`, twist in `frame_id`; see
/// [`crate::tf`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OdometryConfig {
    /// Whether it publishes.
    pub enabled: bool,
    /// `child_frame_id`: the AV frame, which the twist is expressed in.
    pub frame_id: String,
    /// `header.frame_id`: the frame of the pose (REP 105's `odom`), the child of `map` on
    /// `/tf`.
    pub odom_frame_id: String,
    /// Pose of the odom frame in `map` (the `map` → `odom` transform on `/tf`); identity
    /// by default: the simulated odometry does not drift.
    pub odom_origin: PlanarPose,
    /// Publishing rate (Hz).
    pub rate_hz: f64,
    /// Time of the first message (s).
    pub phase_s: f64,
    /// Probability that a due message is not published.
    pub dropout_probability: f64,
    /// Speed noise (m/s, standard deviation).
    pub speed_sd_mps: f64,
    /// Yaw-rate noise (rad/s).
    pub yaw_rate_sd_radps: f64,
}

impl Default for OdometryConfig {
    fn default() -> Self {
        OdometryConfig {
            enabled: true,
            frame_id: "base_link".to_owned(),
            odom_frame_id: "odom".to_owned(),
            odom_origin: PlanarPose::default(),
            rate_hz: 50.0,
            phase_s: 0.0,
            dropout_probability: 0.0,
            speed_sd_mps: 0.05,
            yaw_rate_sd_radps: 0.002,
        }
    }
}

/// Every sensor of the AV (METHOD.md §10: two cameras, four radars, one GPS; plus wheel
/// odometry for the AV's own speed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsConfig {
    /// Left lane-marking camera.
    pub camera_left: CameraConfig,
    /// Right lane-marking camera.
    pub camera_right: CameraConfig,
    /// The four radars.
    pub radars: RadarSet,
    /// GPS receiver.
    pub gps: GpsConfig,
    /// Wheel odometry.
    pub odometry: OdometryConfig,
}

impl Default for SensorsConfig {
    fn default() -> Self {
        SensorsConfig {
            camera_left: CameraConfig::side("camera_left"),
            camera_right: CameraConfig::side("camera_right"),
            radars: RadarSet::default(),
            gps: GpsConfig::default(),
            odometry: OdometryConfig::default(),
        }
    }
}

fn check_rate(c: &mut Checker, rate: f64, phase: f64, dropout: f64, frame_id: &str) {
    c.range("rate_hz", rate, Range::closed(0.1, 1000.0));
    c.range("phase_s", phase, Range::closed(0.0, 3600.0));
    c.range("dropout_probability", dropout, Range::unit());
    c.rule(
        "frame_id",
        frame_id,
        !frame_id.is_empty(),
        "a non-empty frame id",
    );
}

fn check_camera(c: &mut Checker, cam: &CameraConfig) {
    check_rate(
        c,
        cam.rate_hz,
        cam.phase_s,
        cam.dropout_probability,
        &cam.frame_id,
    );
    c.range("miss_probability", cam.miss_probability, Range::unit());
    c.range(
        "max_lateral_range_m",
        cam.max_lateral_range_m,
        Range::closed(0.1, 50.0),
    );
    c.range("offset_sd_m", cam.offset_sd_m, Range::closed(0.0, 5.0));
    c.range(
        "heading_sd_rad",
        cam.heading_sd_rad,
        Range::closed(0.0, 1.0),
    );
}

fn check_radar(c: &mut Checker, r: &RadarConfig) {
    check_rate(c, r.rate_hz, r.phase_s, r.dropout_probability, &r.frame_id);
    c.group("mount", |c| {
        c.range("x_m", r.mount.x_m, Range::closed(-50.0, 50.0));
        c.range("y_m", r.mount.y_m, Range::closed(-50.0, 50.0));
        c.range("yaw_rad", r.mount.yaw_rad, Range::closed(-7.0, 7.0));
    });
    c.range("max_range_m", r.max_range_m, Range::closed(1.0, 1000.0));
    c.range("half_fov_rad", r.half_fov_rad, Range::closed(0.01, 1.5));
    c.range(
        "detection_probability",
        r.detection_probability,
        Range::unit(),
    );
    c.range("range_sd_m", r.range_sd_m, Range::closed(0.0, 10.0));
    c.range("azimuth_sd_rad", r.azimuth_sd_rad, Range::closed(0.0, 0.5));
    c.range(
        "velocity_sd_mps",
        r.velocity_sd_mps,
        Range::closed(0.0, 10.0),
    );
    c.range("accel_sd_mps2", r.accel_sd_mps2, Range::closed(0.0, 10.0));
    c.range("size_sd_m", r.size_sd_m, Range::closed(0.0, 5.0));
}

/// Range checks of a geodetic origin (shared with perception's config).
pub fn check_origin(c: &mut Checker, o: &GeoOrigin) {
    c.range("latitude_deg", o.latitude_deg, Range::closed(-89.0, 89.0));
    c.range(
        "longitude_deg",
        o.longitude_deg,
        Range::closed(-180.0, 180.0),
    );
    c.range("altitude_m", o.altitude_m, Range::closed(-500.0, 9000.0));
    c.range(
        "road_heading_rad",
        o.road_heading_rad,
        Range::closed(-7.0, 7.0),
    );
}

impl NodeConfig for SensorsConfig {
    const NODE_NAME: &'static str = "sensors";

    fn validate(&self, c: &mut Checker) {
        c.group("camera_left", |c| check_camera(c, &self.camera_left));
        c.group("camera_right", |c| check_camera(c, &self.camera_right));
        c.group("radars", |c| {
            c.group("front", |c| check_radar(c, &self.radars.front));
            c.group("rear", |c| check_radar(c, &self.radars.rear));
            c.group("left", |c| check_radar(c, &self.radars.left));
            c.group("right", |c| check_radar(c, &self.radars.right));
        });
        c.group("gps", |c| {
            let g = &self.gps;
            check_rate(c, g.rate_hz, g.phase_s, g.dropout_probability, &g.frame_id);
            c.range(
                "horizontal_sd_m",
                g.horizontal_sd_m,
                Range::closed(0.0, 100.0),
            );
            c.range("vertical_sd_m", g.vertical_sd_m, Range::closed(0.0, 100.0));
            c.group("origin", |c| check_origin(c, &g.origin));
        });
        c.group("odometry", |c| {
            let o = &self.odometry;
            check_rate(c, o.rate_hz, o.phase_s, o.dropout_probability, &o.frame_id);
            let odom = &o.odom_frame_id;
            c.rule(
                "odom_frame_id",
                odom,
                !odom.is_empty() && *odom != o.frame_id && odom != crate::frames::MAP_FRAME_ID,
                "a non-empty frame id other than `frame_id` and `map`",
            );
            c.group("odom_origin", |c| {
                let p = &o.odom_origin;
                c.range("x_m", p.x_m, Range::closed(-1e5, 1e5));
                c.range("y_m", p.y_m, Range::closed(-1e5, 1e5));
                c.range("yaw_rad", p.yaw_rad, Range::closed(-7.0, 7.0));
            });
            c.range("speed_sd_mps", o.speed_sd_mps, Range::closed(0.0, 10.0));
            c.range(
                "yaw_rate_sd_radps",
                o.yaw_rate_sd_radps,
                Range::closed(0.0, 1.0),
            );
        });
    }
}
