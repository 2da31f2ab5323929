//! Lateral motion of human lane changes (minimum-jerk profile, see
//! [`crate::vehicle::LaneChange`]): progress advances at `1/duration` per second, but never
//! so fast that the heading `atan(ẏ / v)` exceeds `max_lane_change_heading` — a slow or
//! stopped vehicle moves sideways only as it moves forward.

use crate::vehicle::{LaneChange, Vehicle};

/// Progress rate dp/dt (1/s) at progress `p` and speed `v`.
fn rate(lc: &LaneChange, v: f64, tan_max: f64) -> f64 {
    let nominal = 1.0 / lc.duration;
    let slope = lc.dy_dp(lc.progress).abs();
    if slope <= 0.0 {
        return nominal;
    }
    nominal.min(v.max(0.0) * tan_max / slope)
}

/// Advance the lane change of `veh` by `dt` (after its longitudinal update). Returns true
/// when the lane change has just ended.
pub(crate) fn advance(veh: &mut Vehicle, dt: f64, max_heading: f64) -> bool {
    let Some(mut lc) = veh.lane_change else {
        return false;
    };
    let tan_max = max_heading.tan();
    let r = rate(&lc, veh.v, tan_max);
    // A vehicle starting from standstill gets its first bit of progress from the nominal
    // rate only once it moves; at p = 0 the slope is zero, so it starts at the nominal rate.
    lc.progress = (lc.progress + r * dt).min(1.0);
    veh.y = lc.y_at(lc.progress);
    if lc.progress >= 1.0 {
        veh.y = lc.y_to;
        veh.heading = 0.0;
        veh.lane_change = None;
        return true;
    }
    let y_dot = lc.dy_dp(lc.progress) * rate(&lc, veh.v, tan_max);
    veh.heading = if veh.v > 0.0 { y_dot.atan2(veh.v) } else { 0.0 };
    veh.lane_change = Some(lc);
    false
}

/// Step of the look-ahead in [`distance_to_cross`] (s).
const CROSS_DT: f64 = 0.02;

/// Upper bound of the distance a vehicle travels before its centre leaves the lane it
/// starts in (progress 0.5 of a change by `lane_width`), starting at speed `v` and
/// accelerating at `a_max` up to `v_max`. The lateral progress per metre only falls with
/// speed, so the hardest acceleration travels farthest: an upper bound for any speed
/// profile with acceleration ≤ `a_max`. Integrated with the same rate law as [`advance`].
pub(crate) fn distance_to_cross(
    v: f64,
    duration: f64,
    lane_width: f64,
    max_heading: f64,
    a_max: f64,
    v_max: f64,
) -> f64 {
    let mut lc = LaneChange {
        from: 0,
        to: 1,
        y_from: 0.0,
        y_to: lane_width,
        duration,
        progress: 0.0,
    };
    let tan_max = max_heading.tan();
    let mut speed = v.max(0.0);
    let v_max = v_max.max(speed);
    let mut x = 0.0;
    // Progress 0.5 comes after duration/2 at the nominal rate; at low speed the bound on
    // the heading caps the rate, which can only stretch the time — cap the loop anyway.
    let max_iter = (100.0 * duration / CROSS_DT).ceil() as usize;
    for _ in 0..max_iter {
        if lc.progress >= 0.5 {
            break;
        }
        let r = rate(&lc, speed, tan_max);
        let v_next = (speed + a_max.max(0.0) * CROSS_DT).min(v_max);
        x += 0.5 * (speed + v_next) * CROSS_DT;
        speed = v_next;
        lc.progress += r * CROSS_DT;
    }
    // One extra step of travel covers the discretisation.
    x + speed * CROSS_DT
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Control, Origin};

    fn ego_like(v: f64) -> Vehicle {
        Vehicle {
            id: 1,
            control: Control::Ego,
            origin: Origin::Freeway,
            x: 0.0,
            y: 3.7,
            heading: 0.0,
            v,
            a: 0.0,
            length: 5.0,
            width: 2.0,
            lane: 2,
            lane_change: Some(LaneChange {
                from: 1,
                to: 2,
                y_from: 3.7,
                y_to: 7.4,
                duration: 4.0,
                progress: 0.0,
            }),
            last_lane_change_end: 0.0,
            zone_entry: None,
        }
    }

    #[test]
    fn nominal_duration_at_speed() {
        let mut v = ego_like(25.0);
        let mut steps = 0;
        while !advance(&mut v, 0.02, 0.5) {
            steps += 1;
            assert!(v.heading.abs() <= 0.5 + 1e-9);
            v.x += 25.0 * 0.02;
            assert!(steps < 1000);
        }
        // 4 s at 0.02 s (the heading limit 7.4°·… is far from binding at 25 m/s).
        assert!((199..=201).contains(&steps), "{steps}");
        assert!((v.y - 7.4).abs() < 1e-12);
    }

    #[test]
    fn slow_vehicle_keeps_heading_bound_and_crosses_within_bound() {
        let mut v = ego_like(1.0);
        let mut x = 0.0;
        let bound = distance_to_cross(1.0, 4.0, 3.7, 0.5, 0.0, 1.0);
        for _ in 0..100_000 {
            advance(&mut v, 0.02, 0.5);
            x += 1.0 * 0.02;
            assert!(v.heading.abs() <= 0.5 + 1e-9, "heading {}", v.heading);
            if v.y >= 5.55 {
                break;
            }
        }
        assert!(v.y >= 5.55);
        assert!(x <= bound, "crossed after {x} m, bound {bound}");
        // From standstill, accelerating at 1.5 m/s²: inside the lane-end stop margin.
        let from_rest = distance_to_cross(0.0, 3.5, 3.7, 0.3, 1.5, 30.0);
        assert!(
            from_rest > 1.85 / 0.3f64.tan()
                && from_rest < crate::longitudinal::LANE_END_STOP_MARGIN,
            "{from_rest}"
        );
        // At 25 m/s: about half the duration at speed.
        let fast = distance_to_cross(25.0, 3.5, 3.7, 0.5, 0.0, 25.0);
        assert!((fast - 25.0 * 1.75).abs() < 1.0, "{fast}");
        // Standing still: no lateral motion beyond the first step's nominal bit.
        let mut s = ego_like(0.0);
        for _ in 0..100 {
            advance(&mut s, 0.02, 0.5);
        }
        assert!(s.y - 3.7 < 1e-3);
    }
}
