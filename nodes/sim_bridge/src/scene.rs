//! The scene as RViz and Foxglove's 3D panel draw it (issue 20 item 2):
//! `visualization_msgs/MarkerArray`s in frame `map` (the road frame of the ground truth, the
//! root of `/tf`), built from the simulator's state. Pure: no DDS, no clock, no randomness —
//! the same world gives the same markers, byte for byte.
//!
//! - [`road_markers`] (sim_bridge's `/scene/road`, published once, transient local): the
//!   road in namespace [`NS_LANES`] — the freeway surface, the merge lane's surface and its
//!   merge area (where merging into lane 1 is allowed), the lane lines as the road has them:
//!   solid road edges, the gore (lane 1's right edge beside the ramp) and the line across the
//!   merge lane's hard end solid, the lines between freeway lanes and between the merge area
//!   and lane 1 dashed ([`DASH_M`] painted, [`DASH_GAP_M`] gap).
//! - [`moving_markers`] (`/scene/markers`, every few steps): first a `DELETEALL` (so a vehicle
//!   that left the road disappears with the next message), then every human vehicle's
//!   footprint as a `CUBE` (namespace [`NS_VEHICLES`], id = its simulator id, stable over the
//!   run), the AV's in its own colour (namespace [`NS_AV`]), and in namespace [`NS_RISK`] a
//!   `TEXT_VIEW_FACING` above the AV with the AV's newest risk messages (the posteriors of
//!   `/risk/merge` and, once the planner evaluated a lane change, the risks and decision of
//!   `/risk/lane_change`) and a
//!   label above the lead and the lag vehicle. Lead and lag are the **ground-truth**
//!   neighbours of the AV in its target lane (the simulator's queries), drawn in their own
//!   colours; with simulated sensors perception may see others (its tracks carry no simulator
//!   ids), so the labels say `(ground truth)`.
//!
//! Every number is checked finite: a NaN never reaches a message ([`SceneError`] names the
//! field).

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::geometry_msgs::msg::{Point, Pose, Quaternion, Vector3};
use riskmerge_msgs::riskmerge_msgs::msg::{LaneChangeRisk, MergeRisk, SideRisk};
use riskmerge_msgs::std_msgs::msg::{ColorRGBA, Header};
use riskmerge_msgs::visualization_msgs::msg::{Marker, MarkerArray};
use riskmerge_sensors::frames::{MAP_FRAME_ID, yaw_to_quaternion};
use thiserror::Error;

use crate::road::{LEFTMOST_LANE, MERGE_TARGET_LANE, Road};
use crate::vehicle::{VehicleId, VehicleSnapshot};

/// Namespace of the road: surfaces and lane lines.
pub const NS_LANES: &str = "lanes";
/// Namespace of the human vehicles' footprints (id = simulator vehicle id).
pub const NS_VEHICLES: &str = "vehicles";
/// Namespace of the AV's footprint.
pub const NS_AV: &str = "av";
/// Namespace of the risk texts (the AV's risk, the lead and lag labels).
pub const NS_RISK: &str = "risk";

/// Painted length of a dashed lane line (m): 10 ft, the MUTCD's broken line.
pub const DASH_M: f64 = 3.0;
/// Gap between two dashes (m): 30 ft, the MUTCD's broken line.
pub const DASH_GAP_M: f64 = 9.0;
/// Width of a painted line (m).
pub const LINE_WIDTH_M: f64 = 0.15;
/// Height of a vehicle's box (m).
pub const VEHICLE_HEIGHT_M: f64 = 1.5;
/// Height of a text's capital letters (m).
pub const TEXT_HEIGHT_M: f64 = 1.2;
/// Height of the AV's risk text above the road (m).
pub const RISK_TEXT_Z_M: f64 = 5.0;
/// Height of the lead / lag labels above the road (m).
pub const LABEL_Z_M: f64 = 3.0;

/// Id of the AV's risk text in [`NS_RISK`].
pub const RISK_TEXT_ID: i32 = 0;
/// Id of the lead label in [`NS_RISK`].
pub const LEAD_LABEL_ID: i32 = 1;
/// Id of the lag label in [`NS_RISK`].
pub const LAG_LABEL_ID: i32 = 2;

const ROAD_SURFACE: ColorRGBA = rgba(0.28, 0.28, 0.30, 1.0);
const MERGE_AREA: ColorRGBA = rgba(0.95, 0.80, 0.20, 0.35);
const PAINT: ColorRGBA = rgba(0.95, 0.95, 0.95, 1.0);
const HUMAN: ColorRGBA = rgba(0.55, 0.62, 0.75, 1.0);
const LEAD: ColorRGBA = rgba(1.0, 0.55, 0.0, 1.0);
const LAG: ColorRGBA = rgba(0.85, 0.25, 0.85, 1.0);
const AV: ColorRGBA = rgba(0.10, 0.80, 0.30, 1.0);
const TEXT: ColorRGBA = rgba(1.0, 1.0, 1.0, 1.0);

const fn rgba(r: f32, g: f32, b: f32, a: f32) -> ColorRGBA {
    ColorRGBA { r, g, b, a }
}

/// Why the scene could not be built: a value that would put a non-finite number (or an id
/// out of `int32`) into a marker, named.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneError {
    /// A non-finite or out-of-range number.
    #[error("scene: {field} = {value} cannot be drawn ({expected})")]
    Invalid {
        /// What it is, e.g. `vehicle 17: heading`.
        field: String,
        /// The value found.
        value: f64,
        /// What is allowed.
        expected: &'static str,
    },
    /// A vehicle id beyond `int32` (a marker id).
    #[error("scene: vehicle id {0} does not fit a marker id (int32)")]
    Id(VehicleId),
}

fn finite(field: impl FnOnce() -> String, value: f64) -> Result<f64, SceneError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SceneError::Invalid {
            field: field(),
            value,
            expected: "finite",
        })
    }
}

fn positive(field: impl FnOnce() -> String, value: f64) -> Result<f64, SceneError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SceneError::Invalid {
            field: field(),
            value,
            expected: "finite and > 0",
        })
    }
}

/// How many simulation steps of `dt_s` apart the moving markers are published at
/// `rate_hz` (at least 1: every step when the rate is the step rate or above).
pub fn decimation(rate_hz: f64, dt_s: f64) -> Result<u64, SceneError> {
    positive(|| "scene.rate_hz".into(), rate_hz)?;
    positive(|| "dt".into(), dt_s)?;
    let steps = (1.0 / (rate_hz * dt_s)).round();
    // Finite and >= 0 here; clamped into [1, u32::MAX] so the cast is exact.
    Ok(steps.clamp(1.0, f64::from(u32::MAX)) as u64)
}

fn header(stamp: &Time) -> Header {
    Header {
        stamp: stamp.clone(),
        frame_id: MAP_FRAME_ID.to_owned(),
    }
}

fn point(x: f64, y: f64, z: f64) -> Point {
    Point { x, y, z }
}

fn identity() -> Quaternion {
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    }
}

/// A marker of `ns`/`id` with the fields the scene does not use at their defaults.
fn marker(stamp: &Time, ns: &str, id: i32, kind: i32, color: ColorRGBA) -> Marker {
    Marker {
        header: header(stamp),
        ns: ns.to_owned(),
        id,
        r#type: kind,
        action: Marker::ADD,
        pose: Pose {
            position: point(0.0, 0.0, 0.0),
            orientation: identity(),
        },
        color,
        ..Marker::default()
    }
}

/// A flat box covering `[x0, x1] × [y0, y1]` with its top at `top_z`.
fn slab(
    stamp: &Time,
    id: i32,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    top_z: f64,
    color: ColorRGBA,
) -> Marker {
    let thickness = 0.05;
    let mut m = marker(stamp, NS_LANES, id, Marker::CUBE, color);
    m.pose.position = point(0.5 * (x0 + x1), 0.5 * (y0 + y1), top_z - 0.5 * thickness);
    m.scale = Vector3 {
        x: x1 - x0,
        y: y1 - y0,
        z: thickness,
    };
    m
}

/// A solid painted line along `y` over `[x0, x1]`.
fn solid(stamp: &Time, id: i32, y: f64, (x0, x1): (f64, f64)) -> Marker {
    let mut m = marker(stamp, NS_LANES, id, Marker::LINE_STRIP, PAINT);
    m.scale.x = LINE_WIDTH_M;
    m.points = vec![point(x0, y, 0.0), point(x1, y, 0.0)];
    m
}

/// A dashed line along `y` over `[x0, x1]`: dashes of [`DASH_M`] every
/// [`DASH_M`] + [`DASH_GAP_M`] from `x0`, the last one cut at `x1` (a `LINE_LIST`).
fn dashed(stamp: &Time, id: i32, y: f64, (x0, x1): (f64, f64)) -> Marker {
    let mut m = marker(stamp, NS_LANES, id, Marker::LINE_LIST, PAINT);
    m.scale.x = LINE_WIDTH_M;
    let period = DASH_M + DASH_GAP_M;
    let mut k = 0.0;
    loop {
        let a = x0 + k * period;
        if a >= x1 {
            break;
        }
        m.points.push(point(a, y, 0.0));
        m.points.push(point((a + DASH_M).min(x1), y, 0.0));
        k += 1.0;
    }
    m
}

/// A solid line across the road at `x` over `[y0, y1]`.
fn across(stamp: &Time, id: i32, x: f64, (y0, y1): (f64, f64)) -> Marker {
    let mut m = marker(stamp, NS_LANES, id, Marker::LINE_STRIP, PAINT);
    m.scale.x = LINE_WIDTH_M;
    m.points = vec![point(x, y0, 0.0), point(x, y1, 0.0)];
    m
}

/// The road of `road` stamped `stamp` (namespace [`NS_LANES`], ids from 0, in a fixed order):
/// surfaces, then the lines. Static: publish once.
pub fn road_markers(road: &Road, stamp: &Time) -> Result<MarkerArray, SceneError> {
    let w = positive(|| "map.lane_width_m".into(), road.lane_width)?;
    let length = positive(|| "map.length_m".into(), road.length)?;
    let half = 0.5 * w;
    let edge_right = road.center_y(MERGE_TARGET_LANE) - half;
    let edge_left = road.center_y(LEFTMOST_LANE) + half;
    let mut out = Vec::new();
    let mut id = 0;
    let mut next = || {
        id += 1;
        id - 1
    };
    out.push(slab(
        stamp,
        next(),
        (0.0, length),
        (edge_right, edge_left),
        0.0,
        ROAD_SURFACE,
    ));
    if let Some(m) = road.merge {
        let ramp = finite(|| "map.ramp_start_x_m".into(), m.ramp_start_x)?;
        let start = finite(|| "map.merge_start_x_m".into(), m.merge_start_x)?;
        let end = finite(|| "map.merge_end_x_m".into(), m.merge_end_x)?;
        let lane0 = (road.center_y(0) - half, road.center_y(0) + half);
        out.push(slab(stamp, next(), (ramp, end), lane0, 0.0, ROAD_SURFACE));
        // The merge area, a hair above the surface so it shows.
        out.push(slab(stamp, next(), (start, end), lane0, 0.005, MERGE_AREA));
        // Lane 1's right edge: the road edge upstream of the ramp and downstream of the merge
        // lane's end, the gore beside the ramp (solid), dashed along the merge area.
        out.push(solid(stamp, next(), edge_right, (0.0, start)));
        out.push(dashed(stamp, next(), edge_right, (start, end)));
        out.push(solid(stamp, next(), edge_right, (end, length)));
        // The merge lane's right edge and its hard end.
        out.push(solid(stamp, next(), lane0.0, (ramp, end)));
        out.push(across(stamp, next(), end, lane0));
    } else {
        out.push(solid(stamp, next(), edge_right, (0.0, length)));
    }
    for k in MERGE_TARGET_LANE..LEFTMOST_LANE {
        out.push(dashed(
            stamp,
            next(),
            road.center_y(k) + half,
            (0.0, length),
        ));
    }
    out.push(solid(stamp, next(), edge_left, (0.0, length)));
    Ok(MarkerArray { markers: out })
}

/// The AV's newest risk messages, for the text above it.
#[derive(Debug, Clone, Copy, Default)]
pub struct RiskView<'a> {
    /// `/risk/merge` (risk_assessment, every cycle; in both scenarios).
    pub merge: Option<&'a MergeRisk>,
    /// `/risk/lane_change` (the planner, each cycle that evaluates a lane-change stage).
    pub lane_change: Option<&'a LaneChangeRisk>,
}

/// What the moving markers of one step are drawn from.
#[derive(Debug, Clone, Copy)]
pub struct SceneInput<'a> {
    /// The step's time (every marker's stamp; `/tf` has the AV's pose at it).
    pub stamp: &'a Time,
    /// Ground truth of every vehicle.
    pub vehicles: &'a [VehicleSnapshot],
    /// The AV's ground-truth lead in its target lane.
    pub lead: Option<VehicleId>,
    /// The AV's ground-truth lag in its target lane.
    pub lag: Option<VehicleId>,
    /// The AV's newest risk messages (none before the first).
    pub risk: RiskView<'a>,
}

fn seconds(t: &Time) -> f64 {
    f64::from(t.sec) + f64::from(t.nanosec) * 1e-9
}

fn side_text(name: &str, s: &SideRisk) -> String {
    if s.vehicle_seen {
        format!("{name}: posterior {:.3}, gap {:.1} m", s.posterior, s.gap_m)
    } else {
        format!("{name}: none seen")
    }
}

/// The text of the AV's risk messages: the merge posteriors, then the lane change's risks
/// and decision, each with the stamp it is from.
pub fn risk_text(risk: &RiskView<'_>) -> String {
    let mut lines = Vec::new();
    if let Some(r) = risk.merge {
        lines.push(side_text("lead", &r.lead));
        lines.push(side_text("lag", &r.lag));
        lines.push(format!(
            "{} (threshold {:.2}; /risk/merge at {:.2} s)",
            if r.safe_to_merge {
                "safe to merge"
            } else {
                "not safe to merge"
            },
            r.threshold,
            seconds(&r.header.stamp)
        ));
    }
    if let Some(r) = risk.lane_change {
        let decision = match r.decision {
            LaneChangeRisk::DECISION_KEEP => "keep",
            LaneChangeRisk::DECISION_ADJUST => "adjust",
            LaneChangeRisk::DECISION_START_MANEUVER => "start maneuver",
            LaneChangeRisk::DECISION_MANEUVER => "maneuver",
            LaneChangeRisk::DECISION_COMPLETE => "complete",
            _ => "unknown",
        };
        lines.push(format!(
            "lane change: t1 risk {:.3}, t2 risk {:.3} (threshold {:.2})",
            r.t1_risk, r.t2_risk, r.threshold
        ));
        lines.push(format!(
            "decision: {decision} (/risk/lane_change at {:.2} s)",
            seconds(&r.header.stamp)
        ));
    }
    if lines.is_empty() {
        "no risk message yet".to_owned()
    } else {
        lines.join("\n")
    }
}

/// A vehicle's footprint box; its pose and size checked finite.
fn footprint(
    stamp: &Time,
    ns: &str,
    id: i32,
    v: &VehicleSnapshot,
    color: ColorRGBA,
) -> Result<Marker, SceneError> {
    let name = |f: &str| format!("vehicle {}: {f}", v.id);
    let x = finite(|| name("x"), v.x)?;
    let y = finite(|| name("y"), v.y)?;
    let heading = finite(|| name("heading"), v.heading)?;
    let length = positive(|| name("length"), v.length)?;
    let width = positive(|| name("width"), v.width)?;
    let mut m = marker(stamp, ns, id, Marker::CUBE, color);
    m.pose = Pose {
        position: point(x, y, 0.5 * VEHICLE_HEIGHT_M),
        orientation: yaw_to_quaternion(heading),
    };
    m.scale = Vector3 {
        x: length,
        y: width,
        z: VEHICLE_HEIGHT_M,
    };
    Ok(m)
}

fn text(stamp: &Time, id: i32, (x, y, z): (f64, f64, f64), body: String) -> Marker {
    let mut m = marker(stamp, NS_RISK, id, Marker::TEXT_VIEW_FACING, TEXT);
    m.pose.position = point(x, y, z);
    m.scale.z = TEXT_HEIGHT_M;
    m.text = body;
    m
}

/// The moving markers of one step: `DELETEALL`, the vehicles in id order (humans in
/// [`NS_VEHICLES`], the AV in [`NS_AV`]), then the texts of [`NS_RISK`] (the AV's risk, the
/// lead and lag labels, when there is an AV).
pub fn moving_markers(input: &SceneInput<'_>) -> Result<MarkerArray, SceneError> {
    let stamp = input.stamp;
    let mut clear = marker(stamp, "", 0, Marker::CUBE, rgba(0.0, 0.0, 0.0, 0.0));
    clear.action = Marker::DELETEALL;
    let mut out = vec![clear];
    let mut vehicles: Vec<&VehicleSnapshot> = input.vehicles.iter().collect();
    vehicles.sort_by_key(|v| v.id);
    let mut labels = Vec::new();
    let mut av = None;
    for v in vehicles {
        let id = i32::try_from(v.id).map_err(|_| SceneError::Id(v.id))?;
        if v.is_av {
            out.push(footprint(stamp, NS_AV, id, v, AV)?);
            av = Some((v.x, v.y));
            continue;
        }
        let role = if Some(v.id) == input.lead {
            Some((LEAD_LABEL_ID, "lead", LEAD))
        } else if Some(v.id) == input.lag {
            Some((LAG_LABEL_ID, "lag", LAG))
        } else {
            None
        };
        let color = role.as_ref().map_or(HUMAN, |(_, _, c)| c.clone());
        out.push(footprint(stamp, NS_VEHICLES, id, v, color)?);
        if let Some((label_id, name, _)) = role {
            labels.push(text(
                stamp,
                label_id,
                (v.x, v.y, LABEL_Z_M),
                format!("{name} (ground truth)"),
            ));
        }
    }
    if let Some((x, y)) = av {
        out.push(text(
            stamp,
            RISK_TEXT_ID,
            (x, y, RISK_TEXT_Z_M),
            risk_text(&input.risk),
        ));
        labels.sort_by_key(|m| m.id);
        out.extend(labels);
    }
    Ok(MarkerArray { markers: out })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ScenarioKind;
    use crate::vehicle::{EGO_ID, Origin};

    fn car(id: VehicleId, x: f64, y: f64, is_av: bool) -> VehicleSnapshot {
        VehicleSnapshot {
            id,
            x,
            y,
            heading: 0.0,
            speed: 25.0,
            accel: 0.0,
            lane: None,
            target_lane: None,
            length: 4.5,
            width: 1.8,
            is_av,
            origin: Origin::Placed,
        }
    }

    fn t(sec: i32) -> Time {
        Time { sec, nanosec: 0 }
    }

    fn by_id(a: &MarkerArray, ns: &str, id: i32) -> Marker {
        let found: Vec<&Marker> = a
            .markers
            .iter()
            .filter(|m| m.ns == ns && m.id == id)
            .collect();
        assert_eq!(found.len(), 1, "{ns}/{id}");
        found[0].clone()
    }

    #[test]
    fn the_merge_road_has_its_lines_where_the_map_puts_them() {
        let road = Road::shipped(ScenarioKind::Merge);
        let a = road_markers(&road, &t(120)).unwrap_or_else(|e| panic!("{e}"));
        let w = road.lane_width;
        let m = road.merge.unwrap_or_else(|| panic!("merge road"));
        for mk in &a.markers {
            assert_eq!(mk.header.frame_id, "map");
            assert_eq!(mk.ns, NS_LANES);
            assert_eq!(mk.action, Marker::ADD);
        }
        let ids: Vec<i32> = a.markers.iter().map(|m| m.id).collect();
        assert_eq!(ids, (0..ids.len() as i32).collect::<Vec<_>>());
        // Lane k's centre is at k·w: the freeway's edges are at 0.5 w and 3.5 w, the lines
        // between its lanes at 1.5 w and 2.5 w, the merge lane's right edge at -0.5 w.
        let lines: Vec<&Marker> = a
            .markers
            .iter()
            .filter(|m| m.r#type == Marker::LINE_STRIP || m.r#type == Marker::LINE_LIST)
            .collect();
        let along_y = |y: f64| -> Vec<&Marker> {
            lines
                .iter()
                .copied()
                .filter(|m| m.points.iter().all(|p| (p.y - y).abs() < 1e-9))
                .collect()
        };
        // Left edge of lane 3: one solid line over the whole road.
        let left = along_y(3.5 * w);
        assert_eq!(left.len(), 1);
        assert_eq!(left[0].r#type, Marker::LINE_STRIP);
        assert_eq!(
            (left[0].points[0].x, left[0].points[1].x),
            (0.0, road.length)
        );
        // Between lanes 1|2 and 2|3: dashed, 3 m dashes every 12 m.
        for y in [1.5 * w, 2.5 * w] {
            let d = along_y(y);
            assert_eq!(d.len(), 1, "y {y}");
            assert_eq!(d[0].r#type, Marker::LINE_LIST);
            assert_eq!(d[0].points.len() % 2, 0);
            assert_eq!((d[0].points[0].x, d[0].points[1].x), (0.0, 3.0));
            assert_eq!((d[0].points[2].x, d[0].points[3].x), (12.0, 15.0));
            assert_eq!(d[0].points.len(), 2 * (road.length / 12.0).ceil() as usize);
        }
        // Lane 1's right edge (y = w/2): solid to the merge area, dashed along it, solid after
        // (the shipped map: merge area 600-725 m, road 1400 m).
        let r = along_y(0.5 * w);
        let kinds: Vec<(i32, f64, f64)> = r
            .iter()
            .map(|m| (m.r#type, m.points[0].x, m.points[m.points.len() - 1].x))
            .collect();
        assert_eq!(
            kinds,
            vec![
                (Marker::LINE_STRIP, 0.0, m.merge_start_x),
                // Dashes from 600 m every 12 m: the last starts at 720 m, ends at 723 m.
                (Marker::LINE_LIST, 600.0, 723.0),
                (Marker::LINE_STRIP, m.merge_end_x, road.length),
            ]
        );
        // The merge lane's right edge (y = -w/2) and the line across its end.
        let r0 = along_y(-0.5 * w);
        assert_eq!(r0.len(), 1);
        assert_eq!(
            (r0[0].points[0].x, r0[0].points[1].x),
            (m.ramp_start_x, m.merge_end_x)
        );
        assert!(lines.iter().any(|l| l.points.len() == 2
            && l.points.iter().all(|p| p.x == m.merge_end_x)
            && l.points[0].y == -0.5 * w
            && l.points[1].y == 0.5 * w));
        // The merge area: the lane-0 band over [merge_start, merge_end].
        let area = a
            .markers
            .iter()
            .find(|mk| mk.r#type == Marker::CUBE && mk.color.a < 1.0)
            .unwrap_or_else(|| panic!("merge area"));
        assert!((area.scale.x - (m.merge_end_x - m.merge_start_x)).abs() < 1e-9);
        assert!((area.pose.position.x - 0.5 * (m.merge_start_x + m.merge_end_x)).abs() < 1e-9);
        assert!((area.scale.y - w).abs() < 1e-9 && area.pose.position.y.abs() < 1e-9);
    }

    #[test]
    fn the_lane_change_road_has_no_merge_lane() {
        let road = Road::shipped(ScenarioKind::LaneChange);
        let a = road_markers(&road, &t(0)).unwrap_or_else(|e| panic!("{e}"));
        assert!(a.markers.iter().all(|m| m.points.iter().all(|p| p.y > 0.0)));
        let cubes = a
            .markers
            .iter()
            .filter(|m| m.r#type == Marker::CUBE)
            .count();
        assert_eq!(cubes, 1);
        // Right edge solid, two dashed lines, left edge solid.
        let kinds: Vec<i32> = a.markers[1..].iter().map(|m| m.r#type).collect();
        assert_eq!(
            kinds,
            vec![
                Marker::LINE_STRIP,
                Marker::LINE_LIST,
                Marker::LINE_LIST,
                Marker::LINE_STRIP
            ]
        );
    }

    fn merge_risk(lead_p: f64) -> MergeRisk {
        let mut r = MergeRisk {
            threshold: 0.5,
            safe_to_merge: lead_p < 0.5,
            ..MergeRisk::default()
        };
        r.header.stamp = Time {
            sec: 121,
            nanosec: 340_000_000,
        };
        r.lead.vehicle_seen = true;
        r.lead.posterior = lead_p;
        r.lead.gap_m = 12.26;
        r.lag.vehicle_seen = false;
        r
    }

    #[test]
    fn vehicles_av_and_risk_are_drawn_with_stable_ids() {
        let vehicles = [
            car(42, 400.0, 3.7, false),
            car(EGO_ID, 380.0, 0.4, true),
            car(7, 360.0, 3.7, false),
            car(9, 900.0, 7.4, false),
        ];
        let risk = merge_risk(0.1234);
        let input = SceneInput {
            stamp: &t(121),
            vehicles: &vehicles,
            lead: Some(42),
            lag: Some(7),
            risk: RiskView {
                merge: Some(&risk),
                lane_change: None,
            },
        };
        let a = moving_markers(&input).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(a.markers[0].action, Marker::DELETEALL);
        assert_eq!(a.markers[0].ns, "");
        assert!(
            a.markers
                .iter()
                .all(|m| m.header.frame_id == "map" && m.header.stamp == t(121))
        );
        let ego = by_id(&a, NS_AV, 0);
        assert_eq!(ego.r#type, Marker::CUBE);
        assert_eq!((ego.pose.position.x, ego.pose.position.y), (380.0, 0.4));
        assert_eq!((ego.scale.x, ego.scale.y), (4.5, 1.8));
        assert_eq!(ego.color, AV);
        assert_eq!(by_id(&a, NS_VEHICLES, 42).color, LEAD);
        assert_eq!(by_id(&a, NS_VEHICLES, 7).color, LAG);
        assert_eq!(by_id(&a, NS_VEHICLES, 9).color, HUMAN);
        // Vehicles in id order, then the texts.
        let order: Vec<(String, i32)> = a.markers[1..]
            .iter()
            .map(|m| (m.ns.clone(), m.id))
            .collect();
        let s = |n: &str, i| (n.to_owned(), i);
        assert_eq!(
            order,
            vec![
                s(NS_AV, 0),
                s(NS_VEHICLES, 7),
                s(NS_VEHICLES, 9),
                s(NS_VEHICLES, 42),
                s(NS_RISK, RISK_TEXT_ID),
                s(NS_RISK, LEAD_LABEL_ID),
                s(NS_RISK, LAG_LABEL_ID),
            ]
        );
        let txt = by_id(&a, NS_RISK, RISK_TEXT_ID);
        assert_eq!(txt.r#type, Marker::TEXT_VIEW_FACING);
        assert_eq!(
            txt.text,
            "lead: posterior 0.123, gap 12.3 m\nlag: none seen\nsafe to merge (threshold 0.50; /risk/merge at 121.34 s)"
        );
        assert_eq!(
            (txt.pose.position.x, txt.pose.position.z),
            (380.0, RISK_TEXT_Z_M)
        );
        assert_eq!(by_id(&a, NS_RISK, LAG_LABEL_ID).text, "lag (ground truth)");
        assert_eq!(by_id(&a, NS_RISK, LEAD_LABEL_ID).pose.position.x, 400.0);
        // Deterministic: the same world in another order gives the same bytes.
        let mut shuffled = vehicles;
        shuffled.reverse();
        let b = moving_markers(&SceneInput {
            vehicles: &shuffled,
            ..input
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(riskmerge_msgs::to_cdr(&a), riskmerge_msgs::to_cdr(&b));
        // A vehicle gone is simply absent: DELETEALL clears it.
        let fewer = moving_markers(&SceneInput {
            vehicles: &vehicles[..2],
            ..input
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            !fewer
                .markers
                .iter()
                .any(|m| m.ns == NS_VEHICLES && m.id == 9)
        );
    }

    #[test]
    fn the_footprint_is_rotated_by_the_heading() {
        let mut v = car(3, 10.0, 3.7, false);
        v.heading = 0.2;
        let a = moving_markers(&SceneInput {
            stamp: &t(1),
            vehicles: &[v],
            lead: None,
            lag: None,
            risk: RiskView::default(),
        })
        .unwrap_or_else(|e| panic!("{e}"));
        let m = by_id(&a, NS_VEHICLES, 3);
        // Rotation about z by 0.2 rad: (0, 0, sin 0.1, cos 0.1).
        assert!((m.pose.orientation.z - 0.1f64.sin()).abs() < 1e-15);
        assert!((m.pose.orientation.w - 0.1f64.cos()).abs() < 1e-15);
        // Without an AV there is no risk text.
        assert!(!a.markers.iter().any(|m| m.ns == NS_RISK));
    }

    #[test]
    fn bad_values_are_errors_naming_the_field() {
        let mut v = car(5, 10.0, 3.7, false);
        v.heading = f64::NAN;
        let e = moving_markers(&SceneInput {
            stamp: &t(1),
            vehicles: &[v],
            lead: None,
            lag: None,
            risk: RiskView::default(),
        })
        .expect_err("NaN heading");
        assert!(e.to_string().contains("vehicle 5: heading"), "{e}");
        let big = car(u32::MAX, 10.0, 3.7, false);
        let e = moving_markers(&SceneInput {
            stamp: &t(1),
            vehicles: &[big],
            lead: None,
            lag: None,
            risk: RiskView::default(),
        })
        .expect_err("id");
        assert_eq!(e, SceneError::Id(u32::MAX));
        let e = decimation(0.0, 0.02).expect_err("rate 0");
        assert!(e.to_string().contains("scene.rate_hz"), "{e}");
    }

    #[test]
    fn decimation_of_the_rate() {
        assert_eq!(decimation(10.0, 0.02), Ok(5));
        assert_eq!(decimation(50.0, 0.02), Ok(1));
        assert_eq!(decimation(200.0, 0.02), Ok(1));
        assert_eq!(decimation(3.0, 0.02), Ok(17));
    }

    #[test]
    fn lane_change_risk_text() {
        let r = LaneChangeRisk {
            t1_risk: 0.25,
            t2_risk: 0.0,
            threshold: 0.4,
            decision: LaneChangeRisk::DECISION_ADJUST,
            ..LaneChangeRisk::default()
        };
        let view = RiskView {
            merge: None,
            lane_change: Some(&r),
        };
        assert_eq!(
            risk_text(&view),
            "lane change: t1 risk 0.250, t2 risk 0.000 (threshold 0.40)\ndecision: adjust (/risk/lane_change at 0.00 s)"
        );
        let m = merge_risk(0.7);
        let both = RiskView {
            merge: Some(&m),
            ..view
        };
        assert!(risk_text(&both).starts_with("lead: posterior 0.700"));
        assert!(risk_text(&both).contains("not safe to merge"));
        assert!(risk_text(&both).ends_with("(/risk/lane_change at 0.00 s)"));
        assert_eq!(risk_text(&RiskView::default()), "no risk message yet");
    }
}
