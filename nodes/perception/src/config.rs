//! Typed perception configuration; every default is in the [`Default`] impls here and
//! `config/perception.param.yaml` mirrors them (a test checks it).
//!
//! The road is not here: perception reads the map (`riskmerge_map::MapConfig`, parameters
//! `map.*` of `config/map/<scenario>.param.yaml`), the one source the simulator reads too.
//! The sensor mounts repeat values of `config/sensors.param.yaml`: perception runs in its own
//! process and knows the sensors only as a real stack knows them, from calibration. A test
//! (in `riskmerge_sim_bridge`, which sees both) checks the defaults agree.

use riskmerge_params::{Checker, NodeConfig, Range};
use riskmerge_sensors::config::check_origin;
use riskmerge_sensors::{GeoOrigin, Mount, SensorsConfig};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One radar as perception knows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RadarFrame {
    /// `header.frame_id` of its messages.
    pub frame_id: String,
    /// Pose in the AV frame.
    pub mount: Mount,
    /// Its maximum range (m); tracks beyond 1.5× this + 5 m are rejected as absurd.
    pub max_range_m: f64,
    /// Half its horizontal field of view (rad), for what it can see
    /// ([`crate::visibility`]).
    pub half_fov_rad: f64,
}

/// The four radars.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RadarFrames {
    /// Front radar.
    pub front: RadarFrame,
    /// Rear radar.
    pub rear: RadarFrame,
    /// Left radar.
    pub left: RadarFrame,
    /// Right radar.
    pub right: RadarFrame,
}

impl RadarFrames {
    /// The radars in the order front, rear, left, right.
    pub fn all(&self) -> [&RadarFrame; 4] {
        [&self.front, &self.rear, &self.left, &self.right]
    }
}

/// Frame ids and measurement noise of the AV's own sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EgoSensors {
    /// Left camera frame id.
    pub camera_left_frame_id: String,
    /// Right camera frame id.
    pub camera_right_frame_id: String,
    /// GPS frame id.
    pub gps_frame_id: String,
    /// The odometry's `child_frame_id` (the AV frame, which its twist is in).
    pub odometry_frame_id: String,
    /// Standard deviation of a camera's lateral offset (m).
    pub camera_offset_sd_m: f64,
    /// Standard deviation of the AV's heading estimate (rad); it rotates radar positions
    /// into the road frame, so it is added to their variance (`(range · σ)²`).
    pub heading_sd_rad: f64,
    /// GPS horizontal standard deviation used when a fix has no usable covariance (m).
    pub gps_sd_m: f64,
    /// Odometry speed standard deviation (m/s).
    pub odometry_speed_sd_mps: f64,
    /// Standard deviation of a camera's marking heading (rad).
    pub camera_heading_sd_rad: f64,
    /// Odometry yaw-rate standard deviation (rad/s).
    pub odometry_yaw_rate_sd_radps: f64,
}

/// Filter tuning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FilterConfig {
    /// White-jerk spectral density of the AV's longitudinal model (m²/s⁵).
    pub ego_jerk_psd: f64,
    /// White-acceleration spectral density of the AV's lateral model (m²/s³).
    pub ego_lateral_psd: f64,
    /// White-jerk spectral density of a track's relative longitudinal model (m²/s⁵).
    pub track_jerk_psd: f64,
    /// White-acceleration spectral density of a track's relative lateral model (m²/s³).
    pub track_lateral_psd: f64,
    /// Standard deviation of a new track's relative acceleration (m/s²).
    pub initial_accel_sd_mps2: f64,
    /// Floor on a radar position standard deviation (m).
    pub min_position_sd_m: f64,
    /// Floor on a radar velocity standard deviation (m/s).
    pub min_velocity_sd_mps: f64,
}

/// Track management.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackerConfig {
    /// Association gate: squared Mahalanobis distance of the position innovation
    /// (2 degrees of freedom; 13.8 ≈ 99.9 %).
    pub gate_chi2: f64,
    /// A track is dropped when unseen for longer than this (s).
    pub max_unseen_s: f64,
    /// Updates needed before a track is reported.
    pub confirm_hits: u32,
    /// Most tracks kept; beyond it the oldest-unseen are dropped.
    pub max_tracks: usize,
    /// Tracks closer than this along the road and laterally are merged (m).
    pub merge_distance_m: f64,
}

/// Bad-input limits at the boundary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InputLimits {
    /// A radar message with more tracks than this is rejected whole.
    pub max_tracks_per_message: usize,
    /// Messages stamped more than this after `now` are rejected (s).
    pub max_future_s: f64,
    /// Messages stamped more than this before `now` are rejected (s).
    pub max_age_s: f64,
    /// Largest plausible speed or relative speed (m/s).
    pub max_speed_mps: f64,
    /// Most negative accepted odometry speed (m/s; noise around standstill).
    pub min_speed_mps: f64,
}

/// When a raw sensor stream counts as stale: no new message (stamp newer than the last
/// accepted one) for more than `cycles` of its period. A stuck sensor repeating its last
/// message (same stamp) is stale too. The periods are the sensors' nominal ones.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Freshness {
    /// Periods a stream may skip before it is stale (3: one or two lost messages are not).
    pub cycles: u32,
    /// Period of each lane camera (s).
    pub camera_period_s: f64,
    /// Period of each radar (s).
    pub radar_period_s: f64,
    /// Period of the GPS (s).
    pub gps_period_s: f64,
    /// Period of the wheel odometry (s).
    pub odometry_period_s: f64,
}

/// The whole perception config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PerceptionConfig {
    /// Geodetic anchor of the road frame (as the GPS's).
    pub origin: GeoOrigin,
    /// AV length (m).
    pub ego_length_m: f64,
    /// Width assumed for every tracked vehicle (m): a track is in every lane that its
    /// centre ± half of this reaches, so a vehicle straddling two lanes (changing lanes)
    /// is a neighbour in both **[choice]**. Radar tracks carry no reliable width.
    pub neighbour_width_m: f64,
    /// A track in the lane beyond the target lane is `far_lead` / `far_lag` only while it
    /// moves sideways towards the target lane faster than this (m/s, >= 0): it is starting
    /// a lane change into it ([`crate::roles`], **[choice]**).
    pub far_lane_lateral_mps: f64,
    /// ... or while it closes on the AV faster than this (m/s, >= 0): behind the AV and
    /// faster, or ahead and slower. Such a vehicle could still move over where the AV
    /// merges, before its sideways motion shows (**[choice]**).
    pub far_lane_closing_mps: f64,
    /// Radar mounts.
    pub radars: RadarFrames,
    /// The AV's own sensors.
    pub ego_sensors: EgoSensors,
    /// Filter tuning.
    pub filter: FilterConfig,
    /// Track management.
    pub tracker: TrackerConfig,
    /// Bad-input limits.
    pub limits: InputLimits,
    /// Stale sensor streams (`Surroundings.stale_sensors`).
    pub freshness: Freshness,
    /// The mission's target lane (the lane the AV merges or changes into), for the
    /// neighbour roles (`PerceptionInputs::target_lane`): 1 in the merge scenario, 3 in
    /// the lane change.
    pub target_lane: u8,
}

impl Default for PerceptionConfig {
    fn default() -> Self {
        let s = SensorsConfig::default();
        let frame = |r: &riskmerge_sensors::RadarConfig| RadarFrame {
            frame_id: r.frame_id.clone(),
            mount: r.mount,
            max_range_m: r.max_range_m,
            half_fov_rad: r.half_fov_rad,
        };
        PerceptionConfig {
            origin: s.gps.origin,
            ego_length_m: 5.0,
            neighbour_width_m: 1.8,
            far_lane_lateral_mps: 0.2,
            far_lane_closing_mps: 3.0,
            radars: RadarFrames {
                front: frame(&s.radars.front),
                rear: frame(&s.radars.rear),
                left: frame(&s.radars.left),
                right: frame(&s.radars.right),
            },
            ego_sensors: EgoSensors {
                camera_left_frame_id: s.camera_left.frame_id.clone(),
                camera_right_frame_id: s.camera_right.frame_id.clone(),
                gps_frame_id: s.gps.frame_id.clone(),
                odometry_frame_id: s.odometry.frame_id.clone(),
                camera_offset_sd_m: s.camera_left.offset_sd_m,
                heading_sd_rad: 0.004,
                gps_sd_m: s.gps.horizontal_sd_m,
                odometry_speed_sd_mps: s.odometry.speed_sd_mps,
                camera_heading_sd_rad: s.camera_left.heading_sd_rad,
                odometry_yaw_rate_sd_radps: s.odometry.yaw_rate_sd_radps,
            },
            filter: FilterConfig {
                ego_jerk_psd: 1.0,
                ego_lateral_psd: 0.5,
                track_jerk_psd: 4.0,
                track_lateral_psd: 1.0,
                initial_accel_sd_mps2: 2.0,
                min_position_sd_m: 0.1,
                min_velocity_sd_mps: 0.05,
            },
            tracker: TrackerConfig {
                gate_chi2: 13.8,
                max_unseen_s: 0.5,
                confirm_hits: 3,
                max_tracks: 128,
                merge_distance_m: 1.5,
            },
            limits: InputLimits {
                max_tracks_per_message: 256,
                max_future_s: 0.5,
                max_age_s: 1.0,
                max_speed_mps: 100.0,
                min_speed_mps: -1.0,
            },
            freshness: Freshness {
                cycles: 3,
                camera_period_s: 1.0 / s.camera_left.rate_hz,
                radar_period_s: 1.0 / s.radars.front.rate_hz,
                gps_period_s: 1.0 / s.gps.rate_hz,
                odometry_period_s: 1.0 / s.odometry.rate_hz,
            },
            target_lane: 1,
        }
    }
}

fn non_empty(c: &mut Checker, key: &str, v: &str) {
    c.rule(key, v, !v.is_empty(), "a non-empty frame id");
}

impl NodeConfig for PerceptionConfig {
    const NODE_NAME: &'static str = "perception";

    fn validate(&self, c: &mut Checker) {
        c.group("origin", |c| check_origin(c, &self.origin));
        c.rule(
            "target_lane",
            self.target_lane,
            self.target_lane <= 16,
            "0 ..= 16",
        );
        c.range("ego_length_m", self.ego_length_m, Range::closed(1.0, 30.0));
        c.range(
            "neighbour_width_m",
            self.neighbour_width_m,
            Range::closed(0.0, 5.0),
        );
        c.range(
            "far_lane_lateral_mps",
            self.far_lane_lateral_mps,
            Range::closed(0.0, 10.0),
        );
        c.range(
            "far_lane_closing_mps",
            self.far_lane_closing_mps,
            Range::closed(0.0, 100.0),
        );
        c.group("radars", |c| {
            for (name, r) in ["front", "rear", "left", "right"]
                .iter()
                .zip(self.radars.all())
            {
                c.group(name, |c| {
                    non_empty(c, "frame_id", &r.frame_id);
                    c.range("max_range_m", r.max_range_m, Range::closed(1.0, 1000.0));
                    c.range(
                        "half_fov_rad",
                        r.half_fov_rad,
                        Range::closed(0.0, std::f64::consts::PI),
                    );
                    c.group("mount", |c| {
                        c.range("x_m", r.mount.x_m, Range::closed(-50.0, 50.0));
                        c.range("y_m", r.mount.y_m, Range::closed(-50.0, 50.0));
                        c.range("yaw_rad", r.mount.yaw_rad, Range::closed(-7.0, 7.0));
                    });
                });
            }
        });
        c.group("ego_sensors", |c| {
            let e = &self.ego_sensors;
            non_empty(c, "camera_left_frame_id", &e.camera_left_frame_id);
            non_empty(c, "camera_right_frame_id", &e.camera_right_frame_id);
            non_empty(c, "gps_frame_id", &e.gps_frame_id);
            non_empty(c, "odometry_frame_id", &e.odometry_frame_id);
            c.range(
                "camera_offset_sd_m",
                e.camera_offset_sd_m,
                Range::closed(0.001, 5.0),
            );
            c.range("heading_sd_rad", e.heading_sd_rad, Range::closed(0.0, 0.5));
            c.range("gps_sd_m", e.gps_sd_m, Range::closed(0.001, 100.0));
            c.range(
                "odometry_speed_sd_mps",
                e.odometry_speed_sd_mps,
                Range::closed(0.001, 10.0),
            );
            c.range(
                "camera_heading_sd_rad",
                e.camera_heading_sd_rad,
                Range::closed(1e-5, 0.5),
            );
            c.range(
                "odometry_yaw_rate_sd_radps",
                e.odometry_yaw_rate_sd_radps,
                Range::closed(1e-6, 1.0),
            );
        });
        c.group("filter", |c| {
            let f = &self.filter;
            c.range("ego_jerk_psd", f.ego_jerk_psd, Range::closed(1e-4, 1e3));
            c.range(
                "ego_lateral_psd",
                f.ego_lateral_psd,
                Range::closed(1e-4, 1e3),
            );
            c.range("track_jerk_psd", f.track_jerk_psd, Range::closed(1e-4, 1e3));
            c.range(
                "track_lateral_psd",
                f.track_lateral_psd,
                Range::closed(1e-4, 1e3),
            );
            c.range(
                "initial_accel_sd_mps2",
                f.initial_accel_sd_mps2,
                Range::closed(0.01, 20.0),
            );
            c.range(
                "min_position_sd_m",
                f.min_position_sd_m,
                Range::closed(1e-3, 10.0),
            );
            c.range(
                "min_velocity_sd_mps",
                f.min_velocity_sd_mps,
                Range::closed(1e-3, 10.0),
            );
        });
        c.group("tracker", |c| {
            let t = &self.tracker;
            c.range("gate_chi2", t.gate_chi2, Range::closed(1.0, 1000.0));
            c.range("max_unseen_s", t.max_unseen_s, Range::closed(0.01, 10.0));
            c.rule(
                "confirm_hits",
                t.confirm_hits,
                (1..=100).contains(&t.confirm_hits),
                "1..=100",
            );
            c.range(
                "merge_distance_m",
                t.merge_distance_m,
                Range::closed(0.0, 5.0),
            );
            c.rule(
                "max_tracks",
                t.max_tracks,
                (1..=10_000).contains(&t.max_tracks),
                "1..=10000",
            );
        });
        c.group("limits", |c| {
            let l = &self.limits;
            c.rule(
                "max_tracks_per_message",
                l.max_tracks_per_message,
                (1..=100_000).contains(&l.max_tracks_per_message),
                "1..=100000",
            );
            c.range("max_future_s", l.max_future_s, Range::closed(0.0, 60.0));
            c.range("max_age_s", l.max_age_s, Range::closed(0.01, 60.0));
            c.range("max_speed_mps", l.max_speed_mps, Range::closed(1.0, 1000.0));
            c.range("min_speed_mps", l.min_speed_mps, Range::closed(-100.0, 0.0));
        });
        c.group("freshness", |c| {
            let f = &self.freshness;
            c.rule(
                "cycles",
                f.cycles,
                (1..=1000).contains(&f.cycles),
                "1..=1000",
            );
            let period = Range::closed(1e-3, 10.0);
            c.range("camera_period_s", f.camera_period_s, period);
            c.range("radar_period_s", f.radar_period_s, period);
            c.range("gps_period_s", f.gps_period_s, period);
            c.range("odometry_period_s", f.odometry_period_s, period);
        });
    }
}
