//! One cycle: Autoware's object list and ego state → `riskmerge_msgs/Surroundings`.

use std::collections::HashMap;

use riskmerge_map::MapConfig;
use riskmerge_msgs::autoware_perception_msgs::msg::{PredictedObject, PredictedObjects, Shape};
use riskmerge_msgs::checks as msg_checks;
use riskmerge_msgs::geometry_msgs::msg::{AccelWithCovarianceStamped, Point, Quaternion};
use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, Surroundings};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_msgs::time::to_sec;
use riskmerge_perception::roles::{self, EgoView, FarLane, Neighbour, Roles};
use riskmerge_sensors::frames::{Pose2, quaternion_to_yaw};

use crate::config::AdapterConfig;
use crate::error::ConfigError;

/// Frame id of the output (the suite's `Surroundings` are about the AV).
pub const OUTPUT_FRAME_ID: &str = "base_link";
/// The name of the ego-state stream in `Surroundings.stale_sensors` (Autoware's topic).
pub const ODOMETRY_STREAM: &str = "/localization/kinematic_state";
/// The name of the object stream in `Surroundings.stale_sensors` (Autoware's topic).
pub const OBJECTS_STREAM: &str = "/perception/object_recognition/objects";

/// Why a cycle's input was not used (the message, the field and what was wrong).
#[derive(Debug, Clone, PartialEq)]
pub struct Rejection {
    /// `PredictedObjects`, `Odometry` or `AccelWithCovarianceStamped`.
    pub message: &'static str,
    /// The field, e.g. `objects[3].kinematics.initial_pose_with_covariance.pose.position.x`.
    pub field: String,
    /// What was wrong with it.
    pub detail: String,
}

impl std::fmt::Display for Rejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {} {}", self.message, self.field, self.detail)
    }
}

/// What one cycle produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    /// The surroundings (`lane_index = -1` and the unusable input named in
    /// `stale_sensors` when the cycle could not see the road).
    pub surroundings: Surroundings,
    /// The inputs rejected in this cycle.
    pub rejections: Vec<Rejection>,
    /// Whether the acceleration came from `/localization/acceleration` (else from the
    /// odometry's speeds).
    pub acceleration_measured: bool,
}

/// The adapter's state across cycles: the UUID → track id table and the last odometry
/// speed (for the acceleration when no acceleration message is fresh).
#[derive(Debug, Clone)]
pub struct Adapter {
    cfg: AdapterConfig,
    map: MapConfig,
    ids: HashMap<[u8; 16], u32>,
    next_id: u32,
    last_speed: Option<(f64, f64)>,
    rejected: u64,
}

/// One object in the road frame, for the role assignment.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Object {
    id: u32,
    /// Centre (map = road frame).
    x: f64,
    y: f64,
    /// Offset from the AV's centre along the road.
    s: f64,
    /// Longitudinal and lateral speed relative to the AV's over the road.
    vs: f64,
    vl: f64,
    /// Speed and acceleration along its own heading (what the suite reports).
    speed: f64,
    accel: f64,
    length: f64,
    /// Lateral half extent of its footprint's bounding box over the road.
    half_y: f64,
    /// Heading over the road (rad).
    heading: f64,
    /// The AV's centre x (for gaps measured as the simulator measures them).
    ego_x: f64,
    lane_overlap_min: f64,
    lane_change_heading: f64,
}

impl Object {
    /// Whether the footprint `[y − h, y + h]` overlaps `lane`'s band by more than the
    /// minimum (or half the footprint when it is narrower), the merge lane only where it
    /// exists.
    fn overlaps(&self, map: &MapConfig, lane: u8) -> bool {
        if !lane_exists(map, lane, self.x) {
            return false;
        }
        let half = map.lane_width_m / 2.0;
        let c = map.center_y(lane);
        let (lo, hi) = (self.y - self.half_y, self.y + self.half_y);
        let overlap = (hi.min(c + half) - lo.max(c - half)).max(0.0);
        overlap > self.lane_overlap_min.min(0.5 * (hi - lo))
    }

    /// Whether it is leaving the lane its centre is in for `lane`: heading turned towards
    /// `lane` (beyond the threshold) with its centre not yet back towards its own lane's
    /// centre.
    fn leaving_for(&self, map: &MapConfig, lane: u8) -> bool {
        if self.heading.abs() <= self.lane_change_heading || self.heading == 0.0 {
            return false;
        }
        let Some(own) = roles::lane_of(map, self.y) else {
            return false;
        };
        let side = if self.heading > 0.0 { 1.0 } else { -1.0 };
        let next = i32::from(own) + if self.heading > 0.0 { 1 } else { -1 };
        next == i32::from(lane)
            && (self.y - map.center_y(own)) * side >= 0.0
            && lane_exists(map, lane, self.x)
    }
}

/// Whether `lane` is on the map at road x `x` (the merge lane only from the ramp's start to
/// its end).
fn lane_exists(map: &MapConfig, lane: u8, x: f64) -> bool {
    if lane < map.lowest_lane || lane > map.highest_lane {
        return false;
    }
    if lane == 0 {
        return match (map.ramp_start_x_m, map.merge_end_x_m) {
            (Some(a), Some(b)) => x >= a && x <= b,
            _ => true,
        };
    }
    true
}

impl Neighbour for Object {
    fn id(&self) -> u32 {
        self.id
    }
    fn s(&self) -> f64 {
        self.s
    }
    fn vs(&self) -> f64 {
        self.vs
    }
    fn vl(&self) -> f64 {
        self.vl
    }
    fn in_lane(&self, map: &MapConfig, _ego: &EgoView, lane: u8) -> bool {
        self.overlaps(map, lane) || self.leaving_for(map, lane)
    }
    fn perceived(&self, ego: &EgoView, ahead: bool) -> PerceivedVehicle {
        // Bumper to bumper along the road, as the simulator's ground truth measures it.
        let gap = if ahead {
            (self.x - self.length / 2.0) - (self.ego_x + ego.length / 2.0)
        } else {
            (self.ego_x - ego.length / 2.0) - (self.x + self.length / 2.0)
        };
        let (dx, dy) = (self.s, self.y - ego.y);
        let (sn, cs) = ego.heading.sin_cos();
        PerceivedVehicle {
            present: true,
            track_id: self.id,
            gap_m: gap,
            speed_mps: self.speed,
            accel_mps2: self.accel,
            relative_position: Point {
                x: cs * dx + sn * dy,
                y: -sn * dx + cs * dy,
                z: 0.0,
            },
            length_m: self.length,
        }
    }
    fn before(&self, _ego_x: f64, end_x: f64) -> bool {
        self.x <= end_x
    }
}

/// The AV's state from one odometry message.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ego {
    t: f64,
    pose: Pose2,
    speed: f64,
}

fn reject(message: &'static str, field: impl Into<String>, detail: impl Into<String>) -> Rejection {
    Rejection {
        message,
        field: field.into(),
        detail: detail.into(),
    }
}

fn finite_in(
    message: &'static str,
    field: &str,
    v: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, Rejection> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(reject(
            message,
            field,
            format!("= {v} is outside [{lo}, {hi}]"),
        ))
    }
}

fn yaw_of(message: &'static str, field: &str, q: &Quaternion) -> Result<f64, Rejection> {
    let n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if !n.is_finite() || !(0.5..=1.5).contains(&n) {
        return Err(reject(
            message,
            field,
            format!("is not a unit quaternion (squared norm {n})"),
        ));
    }
    Ok(quaternion_to_yaw(q))
}

/// The clock of a stamp (s).
fn stamp_s(h: &Header) -> f64 {
    to_sec(&h.stamp)
}

const MAX_D: f64 = msg_checks::MAX_DISTANCE_M;
const MAX_V: f64 = msg_checks::SPEED_RANGE_MPS.1;
const MAX_A: f64 = msg_checks::MAX_ACCEL_MPS2;
const MAX_L: f64 = msg_checks::MAX_LENGTH_M;

impl Adapter {
    /// An adapter with `cfg` on the road `map` (both validated; a map error names its
    /// `map.*` key).
    pub fn new(cfg: AdapterConfig, map: MapConfig) -> Result<Adapter, ConfigError> {
        let mut check = riskmerge_params::Checker::new();
        riskmerge_params::NodeConfig::validate(&cfg, &mut check);
        check.group(riskmerge_map::GROUP, |c| map.validate(c));
        if let Some(v) = check.into_violations().into_iter().next() {
            return Err(ConfigError {
                key: v.key,
                value: v.value,
                allowed: v.allowed,
            });
        }
        Ok(Adapter {
            cfg,
            map,
            ids: HashMap::new(),
            next_id: 1,
            last_speed: None,
            rejected: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &AdapterConfig {
        &self.cfg
    }

    /// The road map.
    pub fn map(&self) -> &MapConfig {
        &self.map
    }

    /// Rejected inputs so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// One cycle on the object message `objects` (its stamp is the output's), the ego
    /// state `odometry` paired with it (none: the surroundings are unknown) and the
    /// newest acceleration message, if any. Never panics; every output value is finite
    /// and passes `riskmerge_msgs::checks::check_surroundings`.
    pub fn step(
        &mut self,
        objects: &PredictedObjects,
        odometry: Option<&Odometry>,
        acceleration: Option<&AccelWithCovarianceStamped>,
    ) -> Cycle {
        let mut rejections = Vec::new();
        let t = stamp_s(&objects.header);
        let mut out = Surroundings {
            header: Header {
                stamp: objects.header.stamp.clone(),
                frame_id: OUTPUT_FRAME_ID.to_owned(),
            },
            lane_index: -1,
            ..Surroundings::default()
        };
        let ego = match odometry.map(|o| self.ego(o)) {
            Some(Ok(e)) => Some(e),
            Some(Err(r)) => {
                rejections.push(r);
                None
            }
            None => None,
        };
        let Some(ego) = ego else {
            out.stale_sensors.push(ODOMETRY_STREAM.to_owned());
            self.rejected += rejections.len() as u64;
            return Cycle {
                surroundings: out,
                rejections,
                acceleration_measured: false,
            };
        };
        let (accel, measured) = match acceleration.map(|a| self.measured_accel(a, t)) {
            Some(Ok(Some(a))) => (a, true),
            Some(Err(r)) => {
                rejections.push(r);
                (self.speed_difference(&ego), false)
            }
            _ => (self.speed_difference(&ego), false),
        };
        if self.last_speed.is_none_or(|(t0, _)| ego.t > t0) {
            self.last_speed = Some((ego.t, ego.speed));
        }
        let heading = ego.pose.yaw;
        out.ego_speed_mps = ego.speed;
        out.ego_accel_mps2 = accel.clamp(-MAX_A, MAX_A);
        out.heading_error_rad = heading;
        let objs = match self.objects(objects, &ego) {
            Ok(v) => v,
            Err(r) => {
                rejections.push(r);
                out.stale_sensors.push(OBJECTS_STREAM.to_owned());
                self.rejected += rejections.len() as u64;
                return Cycle {
                    surroundings: out,
                    rejections,
                    acceleration_measured: measured,
                };
            }
        };
        self.rejected += rejections.len() as u64;
        let map = &self.map;
        let (x, y) = (ego.pose.x, ego.pose.y);
        let Some(lane) = roles::lane_of(map, y) else {
            return Cycle {
                surroundings: out,
                rejections,
                acceleration_measured: measured,
            };
        };
        out.lane_index = i32::from(lane);
        out.cross_track_error_m = y - map.center_y(lane);
        let front_x = x + self.cfg.ego_length_m / 2.0;
        if let (Some(end), 0, 0) = (map.merge_end_x_m, lane, map.lowest_lane)
            && front_x <= end
        {
            out.remaining_distance_valid = true;
            out.remaining_distance_m = end - front_x;
        }
        let view = EgoView {
            x: Some(x),
            y,
            lane,
            speed_along: ego.speed * heading.cos(),
            accel: out.ego_accel_mps2,
            heading,
            length: self.cfg.ego_length_m,
        };
        let target = Some(self.cfg.target_lane)
            .filter(|&k| k >= map.lowest_lane && k <= map.highest_lane)
            .or_else(|| roles::default_target(map, lane));
        let objs: Vec<Object> = objs
            .into_iter()
            .map(|o| Object {
                s: o.x - x,
                vl: o.vl - view.speed_along * heading.tan(),
                vs: o.vs - view.speed_along,
                ..o
            })
            .collect();
        let Roles {
            lead,
            lag,
            lag2,
            front,
            following,
            far_lead,
            far_lag,
            merging,
        } = roles::assign_neighbours(
            map,
            &objs,
            &view,
            target,
            FarLane {
                lateral_mps: self.cfg.far_lane_lateral_mps,
                closing_mps: self.cfg.far_lane_closing_mps,
            },
        );
        out.lead = sane(lead);
        out.lag = sane(lag);
        out.lag2 = sane(lag2);
        out.front = sane(front);
        out.following = sane(following);
        out.far_lead = sane(far_lead);
        out.far_lag = sane(far_lag);
        out.merging = sane(merging);
        // An object list is the whole picture (as ground truth): no view limit.
        out.lag_view_limited = false;
        Cycle {
            surroundings: out,
            rejections,
            acceleration_measured: measured,
        }
    }

    fn ego(&self, o: &Odometry) -> Result<Ego, Rejection> {
        const M: &str = "Odometry";
        if o.header.frame_id != self.cfg.map_frame_id {
            return Err(reject(
                M,
                "header.frame_id",
                format!(
                    "`{}` is not the map frame `{}`",
                    o.header.frame_id, self.cfg.map_frame_id
                ),
            ));
        }
        if o.child_frame_id != self.cfg.base_frame_id {
            return Err(reject(
                M,
                "child_frame_id",
                format!(
                    "`{}` is not the AV frame `{}`",
                    o.child_frame_id, self.cfg.base_frame_id
                ),
            ));
        }
        let p = &o.pose.pose;
        let x = finite_in(M, "pose.pose.position.x", p.position.x, -MAX_D, MAX_D)?;
        let y = finite_in(M, "pose.pose.position.y", p.position.y, -MAX_D, MAX_D)?;
        let yaw = yaw_of(M, "pose.pose.orientation", &p.orientation)?;
        let speed = finite_in(
            M,
            "twist.twist.linear.x",
            o.twist.twist.linear.x,
            msg_checks::SPEED_RANGE_MPS.0,
            MAX_V,
        )?;
        let t = stamp_s(&o.header);
        Ok(Ego {
            t,
            pose: Pose2::new(x, y, yaw),
            speed,
        })
    }

    /// The acceleration message's longitudinal value if it is fresh at `t`.
    fn measured_accel(
        &self,
        a: &AccelWithCovarianceStamped,
        t: f64,
    ) -> Result<Option<f64>, Rejection> {
        const M: &str = "AccelWithCovarianceStamped";
        let ta = stamp_s(&a.header);
        if !(t - ta <= self.cfg.acceleration_max_age_s && ta <= t + 1e-9) {
            return Ok(None);
        }
        if a.header.frame_id != self.cfg.base_frame_id {
            return Err(reject(
                M,
                "header.frame_id",
                format!(
                    "`{}` is not the AV frame `{}`",
                    a.header.frame_id, self.cfg.base_frame_id
                ),
            ));
        }
        finite_in(
            M,
            "accel.accel.linear.x",
            a.accel.accel.linear.x,
            -MAX_A,
            MAX_A,
        )
        .map(Some)
    }

    /// The acceleration from the last two odometry speeds (0 before the second).
    fn speed_difference(&self, ego: &Ego) -> f64 {
        match self.last_speed {
            Some((t0, v0)) if ego.t > t0 => {
                let a = (ego.speed - v0) / (ego.t - t0);
                if a.is_finite() { a } else { 0.0 }
            }
            _ => 0.0,
        }
    }

    /// Every object of the message in the road frame (ids from the UUID table); the first
    /// bad field rejects the message.
    fn objects(&mut self, msg: &PredictedObjects, ego: &Ego) -> Result<Vec<Object>, Rejection> {
        const M: &str = "PredictedObjects";
        let max = self.cfg.max_objects as usize;
        if msg.objects.len() > max {
            return Err(reject(
                M,
                "objects",
                format!(
                    "has {} objects, more than max_objects = {max}",
                    msg.objects.len()
                ),
            ));
        }
        let to_map = if msg.header.frame_id == self.cfg.map_frame_id {
            Pose2::new(0.0, 0.0, 0.0)
        } else if msg.header.frame_id == self.cfg.base_frame_id {
            ego.pose
        } else {
            return Err(reject(
                M,
                "header.frame_id",
                format!(
                    "`{}` is neither the map frame `{}` nor the AV frame `{}`",
                    msg.header.frame_id, self.cfg.map_frame_id, self.cfg.base_frame_id
                ),
            ));
        };
        let mut out = Vec::with_capacity(msg.objects.len());
        let mut seen: HashMap<[u8; 16], u32> = HashMap::with_capacity(msg.objects.len());
        for (i, o) in msg.objects.iter().enumerate() {
            let uuid = o.object_id.uuid;
            if seen.contains_key(&uuid) {
                return Err(reject(
                    M,
                    format!("objects[{i}].object_id"),
                    "repeats an earlier object's UUID",
                ));
            }
            let id = match self.ids.get(&uuid) {
                Some(&id) => id,
                None => {
                    let id = self.next_id;
                    self.next_id = self.next_id.wrapping_add(1).max(1);
                    id
                }
            };
            seen.insert(uuid, id);
            out.push(self.object(i, o, id, &to_map, ego)?);
        }
        // Only the objects of the latest message keep their ids (bounded by max_objects).
        self.ids = seen;
        Ok(out)
    }

    fn object(
        &self,
        i: usize,
        o: &PredictedObject,
        id: u32,
        to_map: &Pose2,
        ego: &Ego,
    ) -> Result<Object, Rejection> {
        const M: &str = "PredictedObjects";
        let f = |s: &str| format!("objects[{i}].{s}");
        let k = &o.kinematics;
        let p = &k.initial_pose_with_covariance.pose;
        let px = finite_in(
            M,
            &f("kinematics.initial_pose_with_covariance.pose.position.x"),
            p.position.x,
            -MAX_D,
            MAX_D,
        )?;
        let py = finite_in(
            M,
            &f("kinematics.initial_pose_with_covariance.pose.position.y"),
            p.position.y,
            -MAX_D,
            MAX_D,
        )?;
        let yaw = yaw_of(
            M,
            &f("kinematics.initial_pose_with_covariance.pose.orientation"),
            &p.orientation,
        )?;
        let tw = &k.initial_twist_with_covariance.twist.linear;
        let speed = finite_in(
            M,
            &f("kinematics.initial_twist_with_covariance.twist.linear.x"),
            tw.x,
            msg_checks::SPEED_RANGE_MPS.0,
            MAX_V,
        )?;
        let lat = finite_in(
            M,
            &f("kinematics.initial_twist_with_covariance.twist.linear.y"),
            tw.y,
            -MAX_V,
            MAX_V,
        )?;
        let accel = finite_in(
            M,
            &f("kinematics.initial_acceleration_with_covariance.accel.linear.x"),
            k.initial_acceleration_with_covariance.accel.linear.x,
            -MAX_A,
            MAX_A,
        )?;
        let (length, width) = self.footprint(i, &o.shape)?;
        let (x, y) = to_map.apply(px, py);
        let heading = to_map.yaw + yaw;
        // The map's road runs along x: the heading over the road is the map yaw.
        let (sn, cs) = heading.sin_cos();
        let half_y = length / 2.0 * sn.abs() + width / 2.0 * cs.abs();
        Ok(Object {
            id,
            x,
            y,
            s: x - ego.pose.x,
            vs: speed * cs - lat * sn,
            vl: speed * sn + lat * cs,
            speed,
            accel,
            length,
            half_y,
            heading,
            ego_x: ego.pose.x,
            lane_overlap_min: self.cfg.lane_overlap_min_m,
            lane_change_heading: self.cfg.lane_change_heading_rad,
        })
    }

    /// Length (along the object's x) and width of a shape.
    fn footprint(&self, i: usize, s: &Shape) -> Result<(f64, f64), Rejection> {
        const M: &str = "PredictedObjects";
        let f = |n: &str| format!("objects[{i}].shape.{n}");
        let dim = |n: &str, v: f64| finite_in(M, &f(n), v, 1e-3, MAX_L);
        match s.r#type {
            Shape::BOUNDING_BOX => Ok((
                dim("dimensions.x", s.dimensions.x)?,
                dim("dimensions.y", s.dimensions.y)?,
            )),
            Shape::CYLINDER => {
                let d = dim("dimensions.x", s.dimensions.x)?;
                Ok((d, d))
            }
            Shape::POLYGON => {
                let pts = &s.footprint.points;
                let max = self.cfg.max_footprint_points as usize;
                if pts.len() < 3 || pts.len() > max {
                    return Err(reject(
                        M,
                        f("footprint.points"),
                        format!("has {} points, allowed 3 ..= {max}", pts.len()),
                    ));
                }
                let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
                for (j, q) in pts.iter().enumerate() {
                    let qx = finite_in(
                        M,
                        &f(&format!("footprint.points[{j}].x")),
                        f64::from(q.x),
                        -MAX_L,
                        MAX_L,
                    )?;
                    let qy = finite_in(
                        M,
                        &f(&format!("footprint.points[{j}].y")),
                        f64::from(q.y),
                        -MAX_L,
                        MAX_L,
                    )?;
                    x0 = x0.min(qx);
                    x1 = x1.max(qx);
                    y0 = y0.min(qy);
                    y1 = y1.max(qy);
                }
                Ok((
                    dim("footprint (length)", x1 - x0)?,
                    dim("footprint (width)", y1 - y0)?,
                ))
            }
            other => Err(reject(
                M,
                f("type"),
                format!("= {other} is not BOUNDING_BOX (0), CYLINDER (1) or POLYGON (2)"),
            )),
        }
    }
}

/// A role with any non-finite field is reported absent; gap, speed and acceleration are
/// saturated to what the stages accept (`riskmerge_msgs::checks`), as perception does.
fn sane(v: PerceivedVehicle) -> PerceivedVehicle {
    let p = &v.relative_position;
    let ok = [
        v.gap_m,
        v.speed_mps,
        v.accel_mps2,
        p.x,
        p.y,
        p.z,
        v.length_m,
    ]
    .iter()
    .all(|x| x.is_finite());
    if !ok {
        return PerceivedVehicle::default();
    }
    PerceivedVehicle {
        gap_m: v.gap_m.clamp(msg_checks::MIN_GAP_M, MAX_D),
        speed_mps: v.speed_mps.clamp(msg_checks::SPEED_RANGE_MPS.0, MAX_V),
        accel_mps2: v.accel_mps2.clamp(-MAX_A, MAX_A),
        ..v
    }
}
