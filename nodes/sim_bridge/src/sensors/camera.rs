//! Side-looking lane-marking cameras.
//!
//! Each camera reports the nearest painted marking on its side of the AV's centre (see
//! [`crate::sensors::markings`]): the left camera the first marking with `y > y_AV`, the right one
//! the first with `y < y_AV`. Geometry, for an AV at heading ψ relative to the road:
//! - `lateral_offset_m`: distance from the AV origin to the marking **along the AV's y
//!   axis**, `(y_marking − y_AV) / cos ψ` (positive left), plus noise;
//! - `heading_rad`: the marking's direction relative to the AV heading, `−ψ`, plus noise;
//! - `curvature_per_m`: 0 (straight road);
//! - `quality`: `1 − 0.5·|offset| / max_lateral_range` (1 beside the AV, ½ at the range
//!   limit), a deterministic stand-in for a detector's confidence.
//!
//! `detected = false` (geometry and quality 0, type unknown) when there is no marking on
//! that side (the AV is beyond the road edge), the marking is farther than
//! `max_lateral_range_m`, or a miss is drawn (`miss_probability`). A dropout (no message)
//! is drawn first. Every due message draws the same four numbers (dropout, miss, two
//! normals) so the stream stays aligned.

use crate::road::Road;
use crate::vehicle::VehicleSnapshot;
use rand_chacha::ChaCha8Rng;
use riskmerge_msgs::riskmerge_msgs::msg::LaneMarking;
use riskmerge_msgs::std_msgs::msg::Header;

use crate::sensors::markings::markings_at;
use crate::sensors::noise::{chance, gauss};
use crate::sensors::schedule::Schedule;
use riskmerge_sensors::config::CameraConfig;
use riskmerge_sensors::time::to_ros_time;

/// One camera.
#[derive(Debug, Clone)]
pub struct Camera {
    cfg: CameraConfig,
    side: u8,
    schedule: Schedule,
    rng: ChaCha8Rng,
}

impl Camera {
    /// A camera on `side` (`LaneMarking::SIDE_LEFT` or `SIDE_RIGHT`).
    pub fn new(cfg: &CameraConfig, side: u8, rng: ChaCha8Rng) -> Camera {
        Camera {
            cfg: cfg.clone(),
            side,
            schedule: Schedule::new(cfg.rate_hz, cfg.phase_s),
            rng,
        }
    }

    /// The message due at `t`, if any.
    pub fn measure(&mut self, ego: &VehicleSnapshot, road: &Road, t: f64) -> Option<LaneMarking> {
        if !self.cfg.enabled || !self.schedule.due(t) {
            return None;
        }
        let dropped = chance(&mut self.rng, self.cfg.dropout_probability);
        let missed = chance(&mut self.rng, self.cfg.miss_probability);
        let n_off = gauss(&mut self.rng, self.cfg.offset_sd_m);
        let n_head = gauss(&mut self.rng, self.cfg.heading_sd_rad);
        if dropped {
            return None;
        }
        let header = Header {
            stamp: to_ros_time(t),
            frame_id: self.cfg.frame_id.clone(),
        };
        let mut msg = LaneMarking {
            header,
            side: self.side,
            ..LaneMarking::default()
        };
        let marks = markings_at(road, ego.x);
        let nearest = if self.side == LaneMarking::SIDE_LEFT {
            marks.iter().find(|m| m.y_m > ego.y)
        } else {
            marks.iter().rev().find(|m| m.y_m < ego.y)
        };
        let cos = ego.heading.cos();
        let Some(mark) = nearest else {
            return Some(msg);
        };
        let offset = (mark.y_m - ego.y) / cos;
        if missed || cos <= 0.1 || offset.abs() > self.cfg.max_lateral_range_m {
            return Some(msg);
        }
        msg.detected = true;
        msg.lateral_offset_m = offset + n_off;
        msg.heading_rad = -ego.heading + n_head;
        msg.curvature_per_m = 0.0;
        msg.quality = (1.0 - 0.5 * offset.abs() / self.cfg.max_lateral_range_m).clamp(0.0, 1.0);
        msg.marking_type = mark.marking_type;
        Some(msg)
    }
}
