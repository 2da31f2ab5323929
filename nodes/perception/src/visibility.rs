//! How far upstream of the AV perception sees the target lane (`Surroundings.lag_view_m`,
//! **[choice]**, not in METHOD.md).
//!
//! With no lag vehicle tracked, "no lag" means "none seen": the target lane may be out of
//! range, or hidden behind a tracked vehicle (with the rear radar at the AV's centre, a
//! vehicle right behind the AV hid the lane on the left beyond ~8 m; it is now mounted at
//! the rear-left corner, `riskmerge_sensors::RadarSet`). The planner then assumes a vehicle
//! just beyond what is seen. Walking upstream along the target lane's centreline from the AV's rear
//! bumper in `STEP_M` steps, a point is seen when some radar has it within its range and
//! field of view and no confirmed track nearer to that radar covers its azimuth (the track's
//! footprint, `neighbour_width_m` wide, as the sensors' occlusion model); the view ends at
//! the last point seen before the first one that is not, and at `MAX_VIEW_M` at most.

use riskmerge_sensors::frames::rotate;

use crate::config::RadarFrame;
use crate::roles::EgoView;
use crate::tracker::TrackEstimate;

/// Spacing of the points checked along the lane (m).
pub const STEP_M: f64 = 1.0;
/// Farthest point checked (m upstream of the rear bumper).
pub const MAX_VIEW_M: f64 = 200.0;

struct Occluder {
    range: f64,
    az_lo: f64,
    az_hi: f64,
}

/// Road-aligned offsets from the AV (tracks, lane points) → a radar's frame.
fn to_sensor(r: &RadarFrame, heading: f64, s: f64, l: f64) -> (f64, f64) {
    let (x, y) = rotate(s, l, -heading);
    r.mount.av_to_sensor(x, y)
}

fn occluders(r: &RadarFrame, tracks: &[TrackEstimate], width: f64, heading: f64) -> Vec<Occluder> {
    tracks
        .iter()
        .filter_map(|t| {
            let (cx, cy) = to_sensor(r, heading, t.s, t.l);
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for (ds, dl) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                let (x, y) = to_sensor(
                    r,
                    heading,
                    t.s + ds * t.length / 2.0,
                    t.l + dl * width / 2.0,
                );
                let a = y.atan2(x);
                lo = lo.min(a);
                hi = hi.max(a);
            }
            let range = cx.hypot(cy);
            (range.is_finite() && lo.is_finite() && hi.is_finite()).then_some(Occluder {
                range,
                az_lo: lo,
                az_hi: hi,
            })
        })
        .collect()
}

/// Whether radar `r` sees the road-aligned offset `(s, l)` past `occ`.
fn sees(r: &RadarFrame, occ: &[Occluder], heading: f64, s: f64, l: f64) -> bool {
    let (x, y) = to_sensor(r, heading, s, l);
    let range = x.hypot(y);
    let az = y.atan2(x);
    range <= r.max_range_m
        && az.abs() <= r.half_fov_rad
        && !occ
            .iter()
            .any(|o| o.range < range && o.az_lo <= az && az <= o.az_hi)
}

/// How far upstream of the AV's rear bumper the centreline of the lane `lane_offset_m` to
/// the AV's left is seen (m), at most [`MAX_VIEW_M`]. Tracks and the lane are road-aligned
/// offsets from the AV (as [`TrackEstimate`]); the radars are mounted in the AV frame,
/// turned by the AV's heading.
pub fn upstream_view(
    radars: &[&RadarFrame],
    tracks: &[TrackEstimate],
    ego: &EgoView,
    lane_offset_m: f64,
    width: f64,
) -> f64 {
    let occ: Vec<Vec<Occluder>> = radars
        .iter()
        .map(|r| occluders(r, tracks, width, ego.heading))
        .collect();
    let rear = -ego.length / 2.0;
    let mut seen = 0.0;
    let mut d = 0.0;
    while d <= MAX_VIEW_M {
        let s = rear - d;
        if !radars
            .iter()
            .zip(&occ)
            .any(|(r, o)| sees(r, o, ego.heading, s, lane_offset_m))
        {
            break;
        }
        seen = d;
        d += STEP_M;
    }
    seen
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PerceptionConfig;

    fn ego() -> EgoView {
        EgoView {
            x: Some(600.0),
            y: 0.0,
            lane: 0,
            speed_along: 0.0,
            accel: 0.0,
            heading: 0.0,
            length: 5.0,
        }
    }

    fn car(s: f64, l: f64) -> TrackEstimate {
        TrackEstimate {
            id: 1,
            s,
            l,
            vs: 0.0,
            vl: 0.0,
            a_s: 0.0,
            length: 4.8,
        }
    }

    #[test]
    fn a_follower_hides_the_target_lane_behind_a_centred_rear_radar() {
        let cfg = PerceptionConfig::default();
        let follower = car(-2.5 - 2.0 - 2.4, 0.0);
        // Shipped: the rear radar at the rear-left corner (y = 1 m) sees lane 1 (3.7 m left)
        // past a car 2 m behind the AV, to about its 100 m range.
        let radars = cfg.radars.all();
        let open = upstream_view(&radars, &[], &ego(), 3.7, 1.8);
        assert!((95.0..=100.0).contains(&open), "{open}");
        let past = upstream_view(&radars, &[follower], &ego(), 3.7, 1.8);
        assert!(past >= 95.0, "{past}");
        // A rear radar at the centre: the same car hides lane 1 beyond ~10 m (the left radar
        // reaches 10 m back, 75° off its axis).
        let mut centred = cfg.radars.clone();
        centred.rear.mount.y_m = 0.0;
        let radars = centred.all();
        let hidden = upstream_view(&radars, &[follower], &ego(), 3.7, 1.8);
        assert!(hidden < 15.0, "{hidden}");
        // ... and the same car 40 m behind hides little of the neighbouring lane.
        let far = upstream_view(&radars, &[car(-45.0, 0.0)], &ego(), 3.7, 1.8);
        assert!(far > 60.0, "{far}");
        // A car in the lane itself ends the view where it stands (it is the lag; what is
        // behind it is hidden).
        let lag = upstream_view(&cfg.radars.all(), &[car(-30.0, 3.7)], &ego(), 3.7, 1.8);
        assert!((20.0..35.0).contains(&lag), "{lag}");
    }
}
