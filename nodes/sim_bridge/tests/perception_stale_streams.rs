//! Stale sensor streams (issue 7, fail-safe): a stream with no new message for more than
//! `freshness.cycles` of its period is listed in `Surroundings.stale_sensors`, a stuck
//! sensor repeating its last message (same stamp) counts as silent, one or two lost
//! messages do not, and the list clears as soon as the stream is back.

use riskmerge_map::MapConfig;
use riskmerge_perception::{Perception, PerceptionConfig, PerceptionInputs, Reason};
use riskmerge_sensors::SensorsConfig;

mod perception_scenes;
use perception_scenes::car;

/// The sensor messages of simulation steps `1..=steps` (0.02 s) of a simple scene.
fn inputs(steps: u32) -> Vec<(f64, PerceptionInputs)> {
    perception_scenes::inputs(steps, 5, |t| {
        vec![
            car(0, 100.0 + 25.0 * t, 3.7, 25.0),
            car(1, 130.0 + 24.0 * t, 3.7, 24.0),
        ]
    })
}

#[test]
fn defaults_are_the_sensor_periods() {
    let f = PerceptionConfig::default().freshness;
    let s = SensorsConfig::default();
    assert_eq!(f.cycles, 3);
    assert!((f.gps_period_s - 1.0 / s.gps.rate_hz).abs() < 1e-12);
    assert!((f.radar_period_s - 1.0 / s.radars.front.rate_hz).abs() < 1e-12);
    assert!((f.camera_period_s - 1.0 / s.camera_left.rate_hz).abs() < 1e-12);
    assert!((f.odometry_period_s - 1.0 / s.odometry.rate_hz).abs() < 1e-12);
}

#[test]
fn silent_gps_is_stale_after_three_periods_and_clears_when_back() {
    let mut p = Perception::new(PerceptionConfig::default(), MapConfig::merge()).expect("valid");
    let mut last_gps = None;
    let mut stale_at = None;
    let mut cleared_at = None;
    for (t, mut inp) in inputs(150) {
        // GPS silent from 1.0 s to 2.0 s.
        if (1.0..2.0).contains(&t) {
            inp.gps.clear();
        }
        if let Some(f) = inp.gps.last() {
            last_gps = Some(riskmerge_sensors::time::from_ros_time(&f.header.stamp));
        }
        let out = p.step(&inp, t);
        if (0.5..1.0).contains(&t) {
            assert!(
                out.stale_sensors.is_empty(),
                "t {t}: {:?}",
                out.stale_sensors
            );
        }
        let gps_stale = out.stale_sensors.iter().any(|s| s == "gps");
        if gps_stale && stale_at.is_none() && t > 0.5 {
            stale_at = Some((t, last_gps));
            // Nothing else went quiet.
            assert_eq!(out.stale_sensors, ["gps"], "t {t}");
        }
        if stale_at.is_some() && cleared_at.is_none() && !gps_stale {
            cleared_at = Some(t);
        }
    }
    let (t, last) = stale_at.expect("GPS went stale");
    let last = last.expect("a fix before");
    // The first step more than 3 × 0.1 s after the last fix.
    assert!(
        t - last > 0.3 && t - last <= 0.32 + 1e-9,
        "stale at {t}, last fix {last}"
    );
    let back = cleared_at.expect("cleared");
    assert!((2.0..=2.1).contains(&back), "cleared at {back}");
}

#[test]
fn a_stuck_gps_repeating_its_last_fix_is_stale_and_counted() {
    let mut p = Perception::new(PerceptionConfig::default(), MapConfig::merge()).expect("valid");
    let mut frozen = None;
    let mut stale = false;
    for (t, mut inp) in inputs(100) {
        if t >= 1.0 {
            // The receiver repeats the fix it had at 1.0 s, stamp and all.
            if !inp.gps.is_empty() {
                let f = frozen.get_or_insert_with(|| inp.gps[0].clone()).clone();
                inp.gps = vec![f];
            }
        }
        let out = p.step(&inp, t);
        stale |= out.stale_sensors.iter().any(|s| s == "gps");
    }
    assert!(stale, "a frozen GPS must be reported stale");
    assert!(p.rejections().count(Reason::StampNotIncreasing) >= 5);
}

#[test]
fn one_or_two_lost_radar_scans_are_not_stale_three_are() {
    let mut p = Perception::new(PerceptionConfig::default(), MapConfig::merge()).expect("valid");
    let mut front_scans = 0;
    let mut seen_stale = Vec::new();
    for (t, mut inp) in inputs(150) {
        inp.radars.retain(|r| {
            if r.header.frame_id != "radar_front" {
                return true;
            }
            front_scans += 1;
            // Scans 21-22 lost (two in a row), then 41-43 (three in a row).
            !matches!(front_scans, 21 | 22 | 41..=43)
        });
        let out = p.step(&inp, t);
        if t > 0.5 && out.stale_sensors.iter().any(|s| s == "radar_front") {
            seen_stale.push(front_scans);
        }
    }
    assert!(
        !seen_stale.is_empty(),
        "three lost scans (0.2 s > 0.15 s) are stale"
    );
    assert!(
        seen_stale.iter().all(|&n| (41..=44).contains(&n)),
        "stale only in the three-scan gap: {seen_stale:?}"
    );
}

#[test]
fn streams_never_seen_are_stale() {
    let mut p = Perception::new(PerceptionConfig::default(), MapConfig::merge()).expect("valid");
    let out = p.step(&PerceptionInputs::default(), 0.0);
    assert_eq!(out.stale_sensors.len(), 8, "{:?}", out.stale_sensors);
    assert_eq!(p.stale_streams(0.0), out.stale_sensors);
}
