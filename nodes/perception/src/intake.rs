//! Conversion of accepted sensor messages into measurements in the road frame.

use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use riskmerge_sensors::LocalFrame;
use riskmerge_sensors::frames::rotate;

use crate::checks::{self, Fail};
use crate::config::PerceptionConfig;
use crate::rejections::Reason;
use crate::tracker::Detection;

/// A GPS fix as road-frame (x, y) and horizontal variance: the fix's own east/north
/// variance (the larger) when its covariance type is known and plausible, else
/// `default_sd²`. Far off the map (|x| > 100 km, |y| > 10 km) is absurd.
pub fn gps_position(
    frame: &LocalFrame,
    default_sd: f64,
    f: &NavSatFix,
) -> Result<(f64, f64, f64), Fail> {
    let (x, y, _) = frame.geodetic_to_road(f.latitude, f.longitude, f.altitude);
    if !(x.is_finite() && y.is_finite()) || x.abs() > 1e5 || y.abs() > 1e4 {
        return Err((
            Reason::Absurd,
            format!("road position ({x:.1}, {y:.1}) m is far off the map"),
        ));
    }
    let c = &f.position_covariance;
    let known = f.position_covariance_type != NavSatFix::COVARIANCE_TYPE_UNKNOWN;
    let var = if known && c[0] > 0.0 && c[4] > 0.0 && c[0] < 1e6 && c[4] < 1e6 {
        c[0].max(c[4])
    } else {
        default_sd * default_sd
    };
    Ok((x, y, var))
}

/// The valid tracks of radar `radar`'s message as detections in the AV-centred road frame
/// (AV heading `psi` relative to the road), and the rejected ones with their reasons.
///
/// Position: sensor frame → AV frame (mount) → road-aligned (rotation by ψ). Velocity:
/// rotated by mount yaw + ψ. Variances: the diagonal of the rotated covariance, floored at
/// `min_position_sd_m` / `min_velocity_sd_mps`, plus the heading uncertainty's effect
/// `(range · heading_sd_rad)²` on the positions.
pub fn radar_detections(
    cfg: &PerceptionConfig,
    radar: usize,
    psi: f64,
    msg: &RadarTracks,
) -> (Vec<Detection>, Vec<(String, Fail)>) {
    let r = cfg.radars.all()[radar];
    let f = &cfg.filter;
    let (pmin, vmin) = (f.min_position_sd_m.powi(2), f.min_velocity_sd_mps.powi(2));
    let hsd = cfg.ego_sensors.heading_sd_rad;
    let rot = r.mount.yaw_rad + psi;
    let mut out = Vec::with_capacity(msg.tracks.len());
    let mut fails = Vec::new();
    for (i, tr) in msg.tracks.iter().enumerate() {
        if let Err(fail) = checks::radar_track(tr, r.max_range_m, &cfg.limits) {
            fails.push((format!("{} track {i}", r.frame_id), fail));
            continue;
        }
        let (ax, ay) = r.mount.sensor_to_av(tr.position.x, tr.position.y);
        let (s, l) = rotate(ax, ay, psi);
        let (vs, vl) = rotate(tr.velocity.x, tr.velocity.y, rot);
        let pc = &tr.position_covariance;
        let vc = &tr.velocity_covariance;
        let (ps, pl) = rotated_diag(f64::from(pc[0]), f64::from(pc[1]), f64::from(pc[3]), rot);
        let (vsv, vlv) = rotated_diag(f64::from(vc[0]), f64::from(vc[1]), f64::from(vc[3]), rot);
        out.push(Detection {
            s,
            l,
            vs,
            vl,
            var: [
                ps.max(pmin) + (l * hsd).powi(2),
                pl.max(pmin) + (s * hsd).powi(2),
                vsv.max(vmin),
                vlv.max(vmin),
            ],
            length: tr.size.x,
            // radar < 4 by construction.
            radar: radar as u8,
            uuid: tr.uuid.uuid,
        });
    }
    (out, fails)
}

/// Diagonal of `R Σ Rᵀ` for the 2×2 covariance (xx, xy, yy) rotated by `angle`.
fn rotated_diag(xx: f64, xy: f64, yy: f64, angle: f64) -> (f64, f64) {
    let (s, c) = angle.sin_cos();
    (
        c * c * xx - 2.0 * c * s * xy + s * s * yy,
        s * s * xx + 2.0 * c * s * xy + c * c * yy,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covariance_rotation_by_hand() {
        // A quarter turn swaps the axes; xy changes sign on the way, not the diagonal.
        let (a, b) = rotated_diag(4.0, 1.0, 9.0, std::f64::consts::FRAC_PI_2);
        assert!((a - 9.0).abs() < 1e-12 && (b - 4.0).abs() < 1e-12);
        // 45°: xx' = (xx + yy)/2 − xy, yy' = (xx + yy)/2 + xy.
        let (a, b) = rotated_diag(4.0, 1.0, 9.0, std::f64::consts::FRAC_PI_4);
        assert!((a - 5.5).abs() < 1e-12 && (b - 7.5).abs() < 1e-12);
    }
}
