//! The perception stage: raw sensor messages in, `riskmerge_msgs/Surroundings` out.

use riskmerge_map::MapConfig;
use riskmerge_msgs::checks as msg_checks;
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, Surroundings};
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_params::Checker;
use riskmerge_sensors::LocalFrame;
use riskmerge_sensors::time::to_ros_time;

use crate::checks::{self, Fail};
use crate::config::PerceptionConfig;
use crate::ego::{EgoEstimate, EgoEstimator};
use crate::error::ConfigError;
use crate::inputs::PerceptionInputs;
use crate::intake;
use crate::rejections::{Reason, Rejections};
use crate::roles::{self, EgoView, Roles};
use crate::tracker::{Detection, Tracker};
use crate::visibility;

/// Frame id of the output.
pub const OUTPUT_FRAME_ID: &str = "base_link";

/// Index of each known sensor stream in `last_stamp`.
const CAM_L: usize = 0;
const CAM_R: usize = 1;
const GPS: usize = 2;
const ODOM: usize = 3;
const RADAR0: usize = 4;

#[derive(Debug, Clone, Copy)]
enum EgoMeas {
    Gps { x: f64, y: f64, var: f64 },
    Odometry { speed: f64, yaw_rate: f64 },
    Camera { offset: f64, heading: f64 },
}

impl EgoMeas {
    /// Order of application among measurements of one instant.
    fn rank(&self) -> u8 {
        match self {
            EgoMeas::Gps { .. } => 0,
            EgoMeas::Odometry { .. } => 1,
            EgoMeas::Camera { .. } => 2,
        }
    }
}

/// Perception of one AV.
#[derive(Debug, Clone)]
pub struct Perception {
    cfg: PerceptionConfig,
    map: MapConfig,
    frame: LocalFrame,
    ego: EgoEstimator,
    tracker: Tracker,
    last_stamp: [f64; RADAR0 + 4],
    last_now: Option<f64>,
    last_output: Surroundings,
    rejections: Rejections,
    /// Accepted scans per radar (saturating), for [`Perception::surroundings_known`].
    radar_scans: [u32; 4],
    /// Stamp of the first accepted ego measurement.
    first_ego: Option<f64>,
    /// Latched once the neighbours are known (see [`Perception::surroundings_known`]).
    known: bool,
}

/// At start-up the neighbours count as known at the latest this long after the first ego
/// measurement, even with no radar or with tentative tracks left (s) **[choice]**.
const START_UP_MAX_S: f64 = 1.0;

impl Perception {
    /// Perception with `cfg` on the road `map` (both validated; a map error names its
    /// `map.*` key).
    pub fn new(cfg: PerceptionConfig, map: MapConfig) -> Result<Perception, ConfigError> {
        riskmerge_sensors::first_violation(&cfg)?;
        let mut check = Checker::new();
        check.group(riskmerge_map::GROUP, |c| map.validate(c));
        if let Some(v) = check.into_violations().into_iter().next() {
            return Err(ConfigError {
                key: v.key,
                value: v.value,
                allowed: v.allowed,
            });
        }
        Ok(Perception {
            frame: LocalFrame::new(&cfg.origin),
            ego: EgoEstimator::new(&cfg.filter, &map, &cfg.ego_sensors),
            map,
            tracker: Tracker::new(&cfg.tracker, &cfg.filter),
            last_stamp: [f64::NEG_INFINITY; RADAR0 + 4],
            last_now: None,
            last_output: Surroundings {
                lane_index: -1,
                ..Surroundings::default()
            },
            rejections: Rejections::default(),
            radar_scans: [0; 4],
            first_ego: None,
            known: false,
            cfg,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PerceptionConfig {
        &self.cfg
    }

    /// The road map.
    pub fn map(&self) -> &MapConfig {
        &self.map
    }

    /// Rejected-input counters (for `/diagnostics`) and the last step's details.
    pub fn rejections(&self) -> &Rejections {
        &self.rejections
    }

    /// Number of live radar tracks.
    pub fn track_count(&self) -> usize {
        self.tracker.len()
    }

    /// The confirmed tracks predicted to `now` (AV-centred road frame), for diagnostics.
    pub fn tracks(&self, now: f64) -> Vec<crate::tracker::TrackEstimate> {
        self.tracker.confirmed(now)
    }

    /// The AV's estimate at `now` (road frame), for tests and diagnostics.
    pub fn ego_estimate(&self, now: f64) -> EgoEstimate {
        self.ego.at(now)
    }

    /// One perception cycle at `now` (s, the clock of the message stamps). Never panics;
    /// every output value is finite. With a non-finite or decreasing `now` the inputs are
    /// ignored and the previous output is returned.
    pub fn step(&mut self, inputs: &PerceptionInputs, now: f64) -> Surroundings {
        self.rejections.start_step();
        if !now.is_finite() || self.last_now.is_some_and(|l| now < l) {
            self.rejections.add(Reason::BadClock, || {
                format!("now = {now}, previous {:?}", self.last_now)
            });
            return self.last_output.clone();
        }
        self.last_now = Some(now);
        let mut ego_meas = self.collect_ego(inputs, now);
        if self.first_ego.is_none() {
            self.first_ego = ego_meas.iter().map(|(t, _)| *t).reduce(f64::min);
        }
        // In time order; at one instant GPS, then odometry, then cameras (see `ego`).
        ego_meas.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.rank().cmp(&b.1.rank())));
        let var_odo = self.cfg.ego_sensors.odometry_speed_sd_mps.powi(2);
        for (t, m) in ego_meas {
            match m {
                EgoMeas::Gps { x, y, var } => self.ego.gps(t, x, y, var),
                EgoMeas::Odometry { speed, yaw_rate } => {
                    self.ego.odometry(t, speed, yaw_rate, var_odo)
                }
                EgoMeas::Camera { offset, heading } => self.ego.camera(t, offset, heading),
            }
        }
        let mut radar: Vec<(f64, usize, &RadarTracks)> = Vec::new();
        for msg in &inputs.radars {
            if let Some((t, k)) = self.accept_radar(msg, now) {
                if let Some(n) = self.radar_scans.get_mut(k) {
                    *n = n.saturating_add(1);
                }
                radar.push((t, k, msg));
            }
        }
        radar.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (t, k, msg) in radar {
            let dets = self.detections(t, k, msg);
            self.tracker.process(t, &dets);
        }
        self.tracker.prune(now);
        self.update_known(now);
        let out = self.output(inputs, now);
        self.last_output = out.clone();
        out
    }

    /// Whether the neighbours can be reported. At start-up "no vehicle" only means "not
    /// confirmed yet", and a planner reading an empty target lane could start a maneuver
    /// into traffic, so until then the output has `lane_index = -1` (unknown; the planner
    /// and the controller fail safe on it). Known, once and for all, when every radar that
    /// has reported delivered `tracker.confirm_hits` scans and no track is tentative any
    /// more (every vehicle in view has been confirmed), or [`START_UP_MAX_S`] after the
    /// first ego measurement (no radar, or clutter keeping a track tentative).
    pub fn surroundings_known(&self) -> bool {
        self.known
    }

    fn update_known(&mut self, now: f64) {
        if self.known {
            return;
        }
        let need = self.cfg.tracker.confirm_hits;
        let reported: Vec<u32> = self
            .radar_scans
            .iter()
            .copied()
            .filter(|n| *n > 0)
            .collect();
        let scanned = !reported.is_empty() && reported.iter().all(|n| *n >= need);
        let late = self.first_ego.is_some_and(|t0| now - t0 >= START_UP_MAX_S);
        self.known = late || (scanned && self.tracker.tentative() == 0);
    }

    /// Check the common header of a message of stream `k`; on success its stamp (s).
    fn accept_header(&mut self, k: usize, header: &Header, now: f64, what: &str) -> Option<f64> {
        match checks::stamp(&header.stamp, now, &self.cfg.limits) {
            Err((r, d)) => {
                self.rejections.add(r, || format!("{what}: {d}"));
                None
            }
            Ok(t) if t <= self.last_stamp[k] => {
                let last = self.last_stamp[k];
                self.rejections.add(Reason::StampNotIncreasing, || {
                    format!("{what}: stamp {t:.6} s ≤ previous {last:.6} s")
                });
                None
            }
            Ok(t) => {
                self.last_stamp[k] = t;
                Some(t)
            }
        }
    }

    fn frame_index(
        &mut self,
        frame_id: &str,
        candidates: &[(usize, &str)],
        what: &str,
    ) -> Option<usize> {
        if frame_id.is_empty() {
            self.rejections
                .add(Reason::EmptyFrameId, || format!("{what}: empty frame_id"));
            return None;
        }
        let found = candidates
            .iter()
            .find(|(_, f)| *f == frame_id)
            .map(|(k, _)| *k);
        if found.is_none() {
            self.rejections.add(Reason::UnknownFrameId, || {
                format!("{what}: frame_id `{frame_id}`")
            });
        }
        found
    }

    fn reject(&mut self, what: &str, fail: Fail) {
        self.rejections
            .add(fail.0, || format!("{what}: {}", fail.1));
    }

    fn collect_ego(&mut self, inputs: &PerceptionInputs, now: f64) -> Vec<(f64, EgoMeas)> {
        let es = self.cfg.ego_sensors.clone();
        let mut out = Vec::new();
        let cams = [
            (CAM_L, es.camera_left_frame_id.as_str()),
            (CAM_R, es.camera_right_frame_id.as_str()),
        ];
        for m in &inputs.cameras {
            let Some(k) = self.frame_index(&m.header.frame_id, &cams, "camera") else {
                continue;
            };
            if let Err(f) = checks::camera(m) {
                self.reject(&m.header.frame_id, f);
                continue;
            }
            let Some(t) = self.accept_header(k, &m.header, now, &m.header.frame_id) else {
                continue;
            };
            if m.detected {
                out.push((
                    t,
                    EgoMeas::Camera {
                        offset: m.lateral_offset_m,
                        heading: m.heading_rad,
                    },
                ));
            }
        }
        for f in &inputs.gps {
            let Some(k) = self.frame_index(
                &f.header.frame_id,
                &[(GPS, es.gps_frame_id.as_str())],
                "gps",
            ) else {
                continue;
            };
            let meas = checks::gps(f).and_then(|()| self.gps_position(f));
            match meas {
                Err(fail) => self.reject("gps", fail),
                Ok(m) => {
                    if let Some(t) = self.accept_header(k, &f.header, now, "gps") {
                        out.push((t, m));
                    }
                }
            }
        }
        for o in &inputs.odometry {
            // The twist is in the child frame, which must be the AV's.
            let Some(k) = self.frame_index(
                &o.child_frame_id,
                &[(ODOM, es.odometry_frame_id.as_str())],
                "odometry",
            ) else {
                continue;
            };
            if let Err(f) = checks::odometry(o, &self.cfg.limits) {
                self.reject("odometry", f);
                continue;
            }
            if let Some(t) = self.accept_header(k, &o.header, now, "odometry") {
                out.push((
                    t,
                    EgoMeas::Odometry {
                        speed: o.twist.twist.linear.x,
                        yaw_rate: o.twist.twist.angular.z,
                    },
                ));
            }
        }
        out
    }

    /// A fix in the road frame, with its horizontal variance.
    fn gps_position(&self, f: &NavSatFix) -> Result<EgoMeas, Fail> {
        let (x, y, var) = intake::gps_position(&self.frame, self.cfg.ego_sensors.gps_sd_m, f)?;
        Ok(EgoMeas::Gps { x, y, var })
    }

    fn accept_radar(&mut self, msg: &RadarTracks, now: f64) -> Option<(f64, usize)> {
        let frames: Vec<(usize, String)> = self
            .cfg
            .radars
            .all()
            .iter()
            .enumerate()
            .map(|(i, r)| (RADAR0 + i, r.frame_id.clone()))
            .collect();
        let cands: Vec<(usize, &str)> = frames.iter().map(|(k, f)| (*k, f.as_str())).collect();
        let k = self.frame_index(&msg.header.frame_id, &cands, "radar")?;
        let max = self.cfg.limits.max_tracks_per_message;
        if msg.tracks.len() > max {
            let n = msg.tracks.len();
            self.rejections.add(Reason::TooManyTracks, || {
                format!("{}: {n} tracks > {max}", msg.header.frame_id)
            });
            return None;
        }
        let t = self.accept_header(k, &msg.header, now, &msg.header.frame_id)?;
        Some((t, k - RADAR0))
    }

    /// The valid tracks of a radar message in the AV-centred road frame.
    fn detections(&mut self, t: f64, radar: usize, msg: &RadarTracks) -> Vec<Detection> {
        let psi = self.ego.at(t).heading;
        let (dets, fails) = intake::radar_detections(&self.cfg, radar, psi, msg);
        for (what, fail) in fails {
            self.reject(&what, fail);
        }
        dets
    }

    /// The raw sensor streams (frame ids) with no new message within their freshness bound
    /// at `now` (never seen counts as stale), in a fixed order: cameras, GPS, odometry,
    /// radars front, rear, left, right.
    pub fn stale_streams(&self, now: f64) -> Vec<String> {
        let f = &self.cfg.freshness;
        let es = &self.cfg.ego_sensors;
        let n = f64::from(f.cycles);
        let mut streams: Vec<(usize, &str, f64)> = vec![
            (CAM_L, es.camera_left_frame_id.as_str(), f.camera_period_s),
            (CAM_R, es.camera_right_frame_id.as_str(), f.camera_period_s),
            (GPS, es.gps_frame_id.as_str(), f.gps_period_s),
            (ODOM, es.odometry_frame_id.as_str(), f.odometry_period_s),
        ];
        for (i, r) in self.cfg.radars.all().iter().enumerate() {
            streams.push((RADAR0 + i, r.frame_id.as_str(), f.radar_period_s));
        }
        streams
            .into_iter()
            .filter(|(k, _, period)| {
                // 1 µs of slack for stamps that are whole nanoseconds.
                let last = self
                    .last_stamp
                    .get(*k)
                    .copied()
                    .unwrap_or(f64::NEG_INFINITY);
                let age = now - last;
                !(age.is_finite() && age <= n * period + 1e-6)
            })
            .map(|(_, name, _)| name.to_owned())
            .collect()
    }

    fn output(&self, inputs: &PerceptionInputs, now: f64) -> Surroundings {
        let e = self.ego.at(now);
        let map = &self.map;
        let mut out = Surroundings {
            stale_sensors: self.stale_streams(now),
            header: Header {
                stamp: to_ros_time(now),
                frame_id: OUTPUT_FRAME_ID.to_owned(),
            },
            ego_speed_mps: plausible_speed(finite_or_zero(e.speed)),
            ego_accel_mps2: plausible_accel(finite_or_zero(e.accel)),
            lane_index: -1,
            heading_error_rad: finite_or_zero(e.heading),
            ..Surroundings::default()
        };
        if !self.known {
            return out;
        }
        let Some(y) = e.y.filter(|y| y.is_finite()) else {
            return out;
        };
        let Some(lane) = roles::lane_of(map, y) else {
            return out;
        };
        out.lane_index = i32::from(lane);
        out.cross_track_error_m = y - f64::from(lane) * map.lane_width_m;
        // From the front bumper; valid in the merge lane while its end is ahead.
        if let (Some(end), Some(x), 0) = (map.merge_end_x_m, e.x, lane)
            && map.lowest_lane == 0
            && x.is_finite()
            && x + self.cfg.ego_length_m / 2.0 <= end
        {
            out.remaining_distance_valid = true;
            out.remaining_distance_m = end - (x + self.cfg.ego_length_m / 2.0);
        }
        let view = EgoView {
            x: e.x.filter(|x| x.is_finite()),
            y,
            lane,
            speed_along: out.ego_speed_mps * out.heading_error_rad.cos(),
            accel: out.ego_accel_mps2,
            heading: out.heading_error_rad,
            length: self.cfg.ego_length_m,
        };
        let target = inputs
            .target_lane
            .filter(|&k| k >= map.lowest_lane && k <= map.highest_lane)
            .or_else(|| roles::default_target(map, lane));
        let tracks = self.tracker.confirmed(now);
        let Roles {
            lead,
            lag,
            lag2,
            front,
            following,
            far_lead,
            far_lag,
            merging,
        } = roles::assign(
            map,
            &tracks,
            &view,
            target,
            self.cfg.neighbour_width_m,
            roles::FarLane {
                lateral_mps: self.cfg.far_lane_lateral_mps,
                closing_mps: self.cfg.far_lane_closing_mps,
            },
        );
        if let Some(k) = target {
            out.lag_view_limited = true;
            out.lag_view_m = visibility::upstream_view(
                &self.cfg.radars.all(),
                &tracks,
                &view,
                f64::from(k) * map.lane_width_m - y,
                self.cfg.neighbour_width_m,
            );
        }
        out.lead = sane(lead);
        out.lag = sane(lag);
        out.lag2 = sane(lag2);
        out.front = sane(front);
        out.following = sane(following);
        out.far_lead = sane(far_lead);
        out.far_lag = sane(far_lag);
        out.merging = sane(merging);
        out
    }
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

/// A role with any non-finite field is reported absent (cannot happen with finite tracks);
/// its gap, speed and acceleration are saturated to what the stages accept
/// (`riskmerge_msgs::checks`), so perception never publishes a `Surroundings` its readers
/// reject: the filter's estimates may overshoot for a moment (a track switch, a vehicle
/// standing still, a neighbour alongside).
fn sane(v: PerceivedVehicle) -> PerceivedVehicle {
    let p = &v.relative_position;
    let ok = [v.gap_m, v.speed_mps, v.accel_mps2, p.x, p.y, p.z]
        .iter()
        .all(|x| x.is_finite());
    if !ok {
        return PerceivedVehicle::default();
    }
    PerceivedVehicle {
        gap_m: v
            .gap_m
            .clamp(msg_checks::MIN_GAP_M, msg_checks::MAX_DISTANCE_M),
        speed_mps: plausible_speed(v.speed_mps),
        accel_mps2: plausible_accel(v.accel_mps2),
        ..v
    }
}

/// A speed saturated to the stages' plausible range.
fn plausible_speed(v: f64) -> f64 {
    v.clamp(msg_checks::SPEED_RANGE_MPS.0, msg_checks::SPEED_RANGE_MPS.1)
}

/// An acceleration saturated to the stages' plausible range.
fn plausible_accel(a: f64) -> f64 {
    a.clamp(-msg_checks::MAX_ACCEL_MPS2, msg_checks::MAX_ACCEL_MPS2)
}
