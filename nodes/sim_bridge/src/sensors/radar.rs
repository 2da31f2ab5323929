//! Radars producing `radar_msgs/RadarTracks`.
//!
//! Conventions (all in the radar's own frame `frame_id`: origin at its mount, x along its
//! boresight, y to the left, as `radar_msgs` says):
//! - `position`: the target's footprint **centre**, from noisy range (σ `range_sd_m`) and
//!   azimuth (σ `azimuth_sd_rad`); `position_covariance` is that polar noise linearised
//!   into x, y (upper triangle xx, xy, xz, yy, yz, zz; z terms 0, 2-D radar).
//! - `velocity`, `acceleration`: **relative** — the target's over-ground velocity
//!   (acceleration) minus the AV's, expressed in the radar frame (the rotating-frame term
//!   of the AV's yaw rate is not added); per-axis noise, diagonal covariances. Target
//!   acceleration is along its heading (longitudinal only).
//! - `size`: (length, width, 0) of the target along its own axes, with noise; diagonal
//!   covariance.
//! - `uuid`: stable per (radar, target id): bytes 0..4 the target id (little endian),
//!   byte 4 the radar index (front 0, rear 1, left 2, right 3), RFC 4122 version 4 and
//!   variant bits set, the rest zero.
//! - `classification`: `DYNAMIC`.
//!
//! Visibility: the centre's range ≤ `max_range_m` and |azimuth| ≤ `half_fov_rad`. With
//! `occlusion`, a target is hidden when the azimuth interval of its four footprint corners
//! lies inside the interval of a single nearer visible target. Each visible, unoccluded
//! target is then reported with probability `detection_probability`. Every target
//! considered draws the same nine numbers (eight normals, one uniform), so the stream depends only on the scene.

use crate::vehicle::VehicleSnapshot;
use rand_chacha::ChaCha8Rng;
use riskmerge_msgs::geometry_msgs::msg::{Point, Vector3};
use riskmerge_msgs::radar_msgs::msg::{RadarTrack, RadarTracks};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_msgs::unique_identifier_msgs::msg::UUID;

use crate::sensors::noise::{chance, gauss};
use crate::sensors::schedule::Schedule;
use riskmerge_sensors::config::RadarConfig;
use riskmerge_sensors::frames::rotate;
use riskmerge_sensors::time::to_ros_time;

/// The uuid a radar gives target `id`.
pub fn track_uuid(radar_index: u8, id: u32) -> UUID {
    let mut uuid = [0u8; 16];
    uuid[..4].copy_from_slice(&id.to_le_bytes());
    uuid[4] = radar_index;
    uuid[6] = 0x40;
    uuid[8] = 0x80;
    UUID { uuid }
}

/// A target as this radar sees it, before noise.
#[derive(Debug, Clone, Copy)]
struct Seen {
    id: u32,
    range: f64,
    azimuth: f64,
    az_lo: f64,
    az_hi: f64,
    truth: VehicleSnapshot,
}

/// One radar.
#[derive(Debug, Clone)]
pub struct Radar {
    cfg: RadarConfig,
    index: u8,
    schedule: Schedule,
    rng: ChaCha8Rng,
}

impl Radar {
    /// Radar number `index` (0 front, 1 rear, 2 left, 3 right).
    pub fn new(cfg: &RadarConfig, index: u8, rng: ChaCha8Rng) -> Radar {
        Radar {
            cfg: cfg.clone(),
            index,
            schedule: Schedule::new(cfg.rate_hz, cfg.phase_s),
            rng,
        }
    }

    /// Road-frame point → this radar's frame, for an AV at `ego`.
    fn to_sensor(&self, ego: &VehicleSnapshot, x: f64, y: f64) -> (f64, f64) {
        let (ax, ay) = rotate(x - ego.x, y - ego.y, -ego.heading);
        self.cfg.mount.av_to_sensor(ax, ay)
    }

    fn visible(&self, ego: &VehicleSnapshot, others: &[VehicleSnapshot]) -> Vec<Seen> {
        let mut seen: Vec<Seen> = others
            .iter()
            .filter(|v| !v.is_av)
            .filter_map(|v| {
                let (x, y) = self.to_sensor(ego, v.x, v.y);
                let range = x.hypot(y);
                let azimuth = y.atan2(x);
                if range > self.cfg.max_range_m || azimuth.abs() > self.cfg.half_fov_rad {
                    return None;
                }
                let (s, c) = v.heading.sin_cos();
                let (hl, hw) = (v.length / 2.0, v.width / 2.0);
                let (mut az_lo, mut az_hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for (dl, dw) in [(hl, hw), (hl, -hw), (-hl, hw), (-hl, -hw)] {
                    let (cx, cy) =
                        self.to_sensor(ego, v.x + c * dl - s * dw, v.y + s * dl + c * dw);
                    let a = cy.atan2(cx);
                    az_lo = az_lo.min(a);
                    az_hi = az_hi.max(a);
                }
                Some(Seen {
                    id: v.id,
                    range,
                    azimuth,
                    az_lo,
                    az_hi,
                    truth: *v,
                })
            })
            .collect();
        seen.sort_by(|a, b| a.range.total_cmp(&b.range).then(a.id.cmp(&b.id)));
        seen
    }

    /// The message due at `t`, if any. `others` may include the AV (it is skipped).
    pub fn measure(
        &mut self,
        ego: &VehicleSnapshot,
        others: &[VehicleSnapshot],
        t: f64,
    ) -> Option<RadarTracks> {
        if !self.cfg.enabled || !self.schedule.due(t) {
            return None;
        }
        if chance(&mut self.rng, self.cfg.dropout_probability) {
            return None;
        }
        let seen = self.visible(ego, others);
        let mut tracks = Vec::with_capacity(seen.len());
        for (i, s) in seen.iter().enumerate() {
            let occluded = self.cfg.occlusion
                && seen[..i]
                    .iter()
                    .any(|n| n.range < s.range && n.az_lo <= s.az_lo && n.az_hi >= s.az_hi);
            let noise: [f64; 8] = [
                gauss(&mut self.rng, self.cfg.range_sd_m),
                gauss(&mut self.rng, self.cfg.azimuth_sd_rad),
                gauss(&mut self.rng, self.cfg.velocity_sd_mps),
                gauss(&mut self.rng, self.cfg.velocity_sd_mps),
                gauss(&mut self.rng, self.cfg.accel_sd_mps2),
                gauss(&mut self.rng, self.cfg.accel_sd_mps2),
                gauss(&mut self.rng, self.cfg.size_sd_m),
                gauss(&mut self.rng, self.cfg.size_sd_m),
            ];
            let detected = chance(&mut self.rng, self.cfg.detection_probability);
            if occluded || !detected {
                continue;
            }
            tracks.push(self.track(ego, s, &noise));
        }
        Some(RadarTracks {
            header: Header {
                stamp: to_ros_time(t),
                frame_id: self.cfg.frame_id.clone(),
            },
            tracks,
        })
    }

    fn track(&self, ego: &VehicleSnapshot, s: &Seen, n: &[f64; 8]) -> RadarTrack {
        let c = &self.cfg;
        let r = (s.range + n[0]).max(0.0);
        let az = s.azimuth + n[1];
        let (sa, ca) = s.azimuth.sin_cos();
        let (vr, va) = (c.range_sd_m.powi(2), (s.range * c.azimuth_sd_rad).powi(2));
        let position_covariance = [
            (vr * ca * ca + va * sa * sa) as f32,
            ((vr - va) * sa * ca) as f32,
            0.0,
            (vr * sa * sa + va * ca * ca) as f32,
            0.0,
            0.0,
        ];
        let frame_yaw = ego.heading + c.mount.yaw_rad;
        let t = &s.truth;
        let (th_s, th_c) = t.heading.sin_cos();
        let (eg_s, eg_c) = ego.heading.sin_cos();
        let (vx, vy) = rotate(
            t.speed * th_c - ego.speed * eg_c,
            t.speed * th_s - ego.speed * eg_s,
            -frame_yaw,
        );
        let (ax, ay) = rotate(
            t.accel * th_c - ego.accel * eg_c,
            t.accel * th_s - ego.accel * eg_s,
            -frame_yaw,
        );
        let diag = |sd: f64| {
            let v = (sd * sd) as f32;
            [v, 0.0, 0.0, v, 0.0, 0.0]
        };
        RadarTrack {
            uuid: track_uuid(self.index, s.id),
            position: Point {
                x: r * az.cos(),
                y: r * az.sin(),
                z: 0.0,
            },
            velocity: Vector3 {
                x: vx + n[2],
                y: vy + n[3],
                z: 0.0,
            },
            acceleration: Vector3 {
                x: ax + n[4],
                y: ay + n[5],
                z: 0.0,
            },
            size: Vector3 {
                x: (t.length + n[6]).max(0.1),
                y: (t.width + n[7]).max(0.1),
                z: 0.0,
            },
            classification: RadarTrack::DYNAMIC,
            position_covariance,
            velocity_covariance: diag(c.velocity_sd_mps),
            acceleration_covariance: diag(c.accel_sd_mps2),
            size_covariance: diag(c.size_sd_m),
        }
    }
}
