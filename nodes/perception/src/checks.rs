//! Boundary checks of every input message: a message (or a radar track) that fails is
//! rejected with a [`Reason`] and a detail naming the sensor and field.

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::radar_msgs::msg::RadarTrack;
use riskmerge_msgs::riskmerge_msgs::msg::LaneMarking;
use riskmerge_msgs::sensor_msgs::msg::{NavSatFix, NavSatStatus};
use riskmerge_sensors::time::from_ros_time;

use crate::config::InputLimits;
use crate::rejections::Reason;

/// A failed check.
pub type Fail = (Reason, String);

fn finite(name: &str, v: f64) -> Result<(), Fail> {
    if v.is_finite() {
        Ok(())
    } else {
        Err((Reason::NonFinite, format!("{name} = {v}")))
    }
}

fn within(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), Fail> {
    finite(name, v)?;
    if v < lo || v > hi {
        return Err((Reason::Absurd, format!("{name} = {v} not in [{lo}, {hi}]")));
    }
    Ok(())
}

/// The stamp in seconds, checked against `now` (the caller checks monotonicity).
pub fn stamp(t: &Time, now: f64, lim: &InputLimits) -> Result<f64, Fail> {
    if t.nanosec >= 1_000_000_000 {
        return Err((Reason::BadStamp, format!("stamp.nanosec = {}", t.nanosec)));
    }
    let s = from_ros_time(t);
    if s > now + lim.max_future_s {
        return Err((
            Reason::FutureStamp,
            format!("stamp {s:.6} s > now {now:.6} s"),
        ));
    }
    if s < now - lim.max_age_s {
        return Err((
            Reason::StaleStamp,
            format!("stamp {s:.6} s, now {now:.6} s"),
        ));
    }
    Ok(s)
}

/// A lane-marking message's geometry.
pub fn camera(m: &LaneMarking) -> Result<(), Fail> {
    if m.side != LaneMarking::SIDE_LEFT && m.side != LaneMarking::SIDE_RIGHT {
        return Err((Reason::Absurd, format!("side = {}", m.side)));
    }
    finite("lateral_offset_m", m.lateral_offset_m)?;
    finite("heading_rad", m.heading_rad)?;
    finite("curvature_per_m", m.curvature_per_m)?;
    finite("quality", m.quality)?;
    if m.detected {
        within("lateral_offset_m", m.lateral_offset_m, -20.0, 20.0)?;
        within("heading_rad", m.heading_rad, -1.0, 1.0)?;
        within("curvature_per_m", m.curvature_per_m, -1.0, 1.0)?;
        within("quality", m.quality, 0.0, 1.0)?;
    }
    Ok(())
}

/// A GPS fix: status, finite and in-range coordinates, covariance.
pub fn gps(f: &NavSatFix) -> Result<(), Fail> {
    if f.status.status < NavSatStatus::STATUS_FIX {
        return Err((Reason::NoFix, format!("status = {}", f.status.status)));
    }
    within("latitude", f.latitude, -90.0, 90.0)?;
    within("longitude", f.longitude, -180.0, 180.0)?;
    within("altitude", f.altitude, -1e4, 1e5)?;
    for (i, c) in f.position_covariance.iter().enumerate() {
        finite(&format!("position_covariance[{i}]"), *c)?;
    }
    Ok(())
}

/// Odometry speed and yaw rate (the twist; the pose is not used and not checked).
pub fn odometry(o: &Odometry, lim: &InputLimits) -> Result<(), Fail> {
    let l = &o.twist.twist.linear;
    let a = &o.twist.twist.angular;
    for (n, v) in [("x", l.x), ("y", l.y), ("z", l.z)] {
        finite(&format!("twist.linear.{n}"), v)?;
    }
    for (n, v) in [("x", a.x), ("y", a.y), ("z", a.z)] {
        finite(&format!("twist.angular.{n}"), v)?;
    }
    within("twist.linear.x", l.x, lim.min_speed_mps, lim.max_speed_mps)?;
    within("twist.angular.z", a.z, -3.0, 3.0)
}

/// One radar track: finite fields, range within `max_range`, plausible velocity and size,
/// non-negative variances.
pub fn radar_track(t: &RadarTrack, max_range: f64, lim: &InputLimits) -> Result<(), Fail> {
    let p = &t.position;
    let v = &t.velocity;
    let a = &t.acceleration;
    let s = &t.size;
    for (n, x) in [
        ("position.x", p.x),
        ("position.y", p.y),
        ("position.z", p.z),
        ("velocity.x", v.x),
        ("velocity.y", v.y),
        ("velocity.z", v.z),
        ("acceleration.x", a.x),
        ("acceleration.y", a.y),
        ("acceleration.z", a.z),
        ("size.x", s.x),
        ("size.y", s.y),
        ("size.z", s.z),
    ] {
        finite(n, x)?;
    }
    for (n, c) in [
        ("position_covariance", &t.position_covariance),
        ("velocity_covariance", &t.velocity_covariance),
    ] {
        for (i, x) in c.iter().enumerate() {
            finite(&format!("{n}[{i}]"), f64::from(*x))?;
        }
        // Diagonal entries of the upper triangle: xx, yy, zz.
        for i in [0, 3, 5] {
            within(&format!("{n}[{i}]"), f64::from(c[i]), 0.0, 1e6)?;
        }
    }
    within("range", p.x.hypot(p.y), 0.0, 1.5 * max_range + 5.0)?;
    within("|velocity|", v.x.hypot(v.y), 0.0, lim.max_speed_mps)?;
    within("size.x", s.x, 0.0, 30.0)?;
    within("size.y", s.y, 0.0, 10.0)
}
