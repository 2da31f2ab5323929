//! Bad input at the boundary (issue 7): every kind of bad message is rejected with its
//! counter, and a rejected message has no effect at all — a perception fed the good
//! messages plus the bad ones produces exactly the output of one fed the good ones only.
//! Random garbage never panics and never yields a non-finite output.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use riskmerge_map::MapConfig;
use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::radar_msgs::msg::{RadarTrack, RadarTracks};
use riskmerge_msgs::riskmerge_msgs::msg::{LaneMarking, PerceivedVehicle, Surroundings};
use riskmerge_msgs::sensor_msgs::msg::{NavSatFix, NavSatStatus};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_perception::{Perception, PerceptionConfig, PerceptionInputs, Reason};
use riskmerge_sensors::time::to_ros_time;

mod perception_scenes;
use perception_scenes::car;

/// The good inputs of `steps` simulation steps of a simple scene (AV in lane 1).
fn good_inputs(steps: u32) -> Vec<(f64, PerceptionInputs)> {
    perception_scenes::inputs(steps, 11, |t| {
        vec![
            car(0, 100.0 + 25.0 * t, 3.7, 25.0),
            car(1, 130.0 + 24.0 * t, 3.7, 24.0),
            car(2, 90.0 + 26.0 * t, 7.4, 26.0),
            car(3, 60.0 + 26.0 * t, 7.4, 26.0),
        ]
    })
}

fn header(frame: &str, t: f64) -> Header {
    Header {
        stamp: to_ros_time(t),
        frame_id: frame.to_owned(),
    }
}

fn finite(v: &PerceivedVehicle) -> bool {
    let p = &v.relative_position;
    [v.gap_m, v.speed_mps, v.accel_mps2, p.x, p.y, p.z]
        .iter()
        .all(|x| x.is_finite())
}

fn all_finite(s: &Surroundings) -> bool {
    [
        s.ego_speed_mps,
        s.ego_accel_mps2,
        s.cross_track_error_m,
        s.heading_error_rad,
        s.remaining_distance_m,
    ]
    .iter()
    .all(|x| x.is_finite())
        && [&s.lead, &s.lag, &s.front, &s.following, &s.lag2]
            .iter()
            .all(|v| finite(v))
}

/// Adds bad messages to step `k`'s inputs (at stamp `t`); returns the reasons expected.
fn inject(k: usize, t: f64, inp: &mut PerceptionInputs) -> Vec<Reason> {
    let mut expect = Vec::new();
    match k {
        59 => {
            // (Step 59, t = 1.20 s, has radar messages.) NaN in one radar track, 1e9 m in another, both appended to a good message.
            if let Some(m) = inp.radars.first_mut() {
                let mut nan = RadarTrack::default();
                nan.position.x = f64::NAN;
                let mut far = RadarTrack::default();
                far.position.x = 1e9;
                far.size.x = 4.0;
                m.tracks.push(nan);
                m.tracks.push(far);
                expect.extend([Reason::NonFinite, Reason::Absurd]);
            }
        }
        61 => {
            inp.gps.push(NavSatFix {
                header: header("gps", t),
                latitude: f64::INFINITY,
                ..NavSatFix::default()
            });
            expect.push(Reason::NonFinite);
        }
        62 => {
            // A GPS fix older than the last accepted one, after the good ones.
            inp.gps.push(NavSatFix {
                header: header("gps", t - 0.3),
                latitude: 34.6834,
                longitude: -82.8374,
                altitude: 250.0,
                ..NavSatFix::default()
            });
            expect.push(Reason::StampNotIncreasing);
        }
        63 => {
            inp.cameras.push(LaneMarking {
                header: header("", t),
                detected: true,
                ..LaneMarking::default()
            });
            inp.radars.push(RadarTracks {
                header: header("radar_top", t),
                tracks: vec![],
            });
            expect.extend([Reason::EmptyFrameId, Reason::UnknownFrameId]);
        }
        64 => {
            let mut o = Odometry {
                header: header("odom", t + 10.0),
                child_frame_id: "base_link".to_owned(),
                ..Odometry::default()
            };
            inp.odometry.push(o.clone());
            o.header = header("odom", t);
            o.twist.twist.linear.x = -50.0;
            inp.odometry.insert(0, o.clone());
            // The twist of an odometry in another child frame is not the AV's.
            o.twist.twist.linear.x = 20.0;
            o.child_frame_id = "imu_link".to_owned();
            inp.odometry.push(o);
            inp.cameras.insert(
                0,
                LaneMarking {
                    header: header("camera_left", t),
                    detected: true,
                    lateral_offset_m: 1e3,
                    ..LaneMarking::default()
                },
            );
            expect.extend([
                Reason::FutureStamp,
                Reason::Absurd,
                Reason::Absurd,
                Reason::UnknownFrameId,
            ]);
        }
        65 => {
            // A huge track list is rejected on its length alone (no per-track work).
            inp.radars.push(RadarTracks {
                header: header("radar_front", t + 0.001),
                tracks: vec![RadarTrack::default(); 200_000],
            });
            expect.push(Reason::TooManyTracks);
        }
        66 => {
            inp.gps.push(NavSatFix {
                header: Header {
                    stamp: Time {
                        sec: 1,
                        nanosec: 2_000_000_000,
                    },
                    frame_id: "gps".into(),
                },
                latitude: 34.6834,
                longitude: -82.8374,
                altitude: 250.0,
                ..NavSatFix::default()
            });
            inp.gps.push(NavSatFix {
                header: header("gps", t + 0.001),
                status: NavSatStatus {
                    status: NavSatStatus::STATUS_NO_FIX,
                    service: 0,
                },
                ..NavSatFix::default()
            });
            expect.extend([Reason::BadStamp, Reason::NoFix]);
        }
        _ => {}
    }
    expect
}

#[test]
fn rejected_inputs_have_no_effect_and_are_counted() {
    let cfg = PerceptionConfig::default();
    let mut clean = Perception::new(cfg.clone(), MapConfig::merge()).expect("valid");
    let mut dirty = Perception::new(cfg, MapConfig::merge()).expect("valid");
    let mut expected: Vec<Reason> = Vec::new();
    for (k, (t, inp)) in good_inputs(150).into_iter().enumerate() {
        let a = clean.step(&inp, t);
        let mut bad = inp.clone();
        expected.extend(inject(k, t, &mut bad));
        let b = dirty.step(&bad, t);
        assert_eq!(a, b, "step {k}: a rejected input changed the output");
        assert!(all_finite(&b));
    }
    assert_eq!(clean.rejections().total(), 0, "{:?}", clean.rejections());
    for r in Reason::ALL {
        let want = expected.iter().filter(|&&e| e == r).count() as u64;
        assert_eq!(dirty.rejections().count(r), want, "{r:?}");
    }
    assert_eq!(expected.len(), 13);
    // The perception really perceived: lane 1, the car ahead as `front`, the two cars of
    // lane 2 (the default target, left) as `lag` and `lag2`, nobody as `lead`.
    let (t, inp) = good_inputs(151).pop().expect("one more");
    let out = clean.step(&inp, t);
    assert_eq!(out.lane_index, 1);
    assert!(out.front.present && out.lag.present && out.lag2.present && !out.lead.present);
    // Car 1: 30 m − 1 m/s · t ahead, centre to centre; gap minus two half lengths.
    let want_front = 30.0 - t - 4.8;
    assert!(
        (out.front.gap_m - want_front).abs() < 0.3,
        "{} vs {want_front}",
        out.front.gap_m
    );
    assert!(
        (out.lag.speed_mps - 26.0).abs() < 0.3,
        "{}",
        out.lag.speed_mps
    );
}

#[test]
fn bad_clock_returns_the_previous_output() {
    let mut p = Perception::new(PerceptionConfig::default(), MapConfig::merge()).expect("valid");
    let inputs = good_inputs(50);
    let mut last = None;
    for (t, inp) in &inputs {
        last = Some(p.step(inp, *t));
    }
    let last = last.expect("ran");
    let (t, inp) = &inputs[10];
    assert_eq!(p.step(inp, f64::NAN), last);
    assert_eq!(p.step(inp, *t), last, "now went backwards");
    assert_eq!(p.rejections().count(Reason::BadClock), 2);
    let (recent, dropped) = p.rejections().recent();
    assert_eq!((recent.len(), dropped), (1, 0));
    assert!(recent[0].detail.contains("now"), "{}", recent[0].detail);
}

fn wild(rng: &mut ChaCha8Rng) -> f64 {
    match rng.random_range(0..6) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::from_bits(rng.random()),
        3 => rng.random_range(-1e12..1e12),
        _ => rng.random_range(-50.0..50.0),
    }
}

#[test]
fn random_garbage_never_yields_non_finite_output() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut p = Perception::new(PerceptionConfig::default(), MapConfig::merge()).expect("valid");
    let frames = [
        "radar_front",
        "radar_rear",
        "radar_left",
        "radar_right",
        "",
        "x",
    ];
    for (k, (t, mut inp)) in good_inputs(400).into_iter().enumerate() {
        if k % 3 == 0 {
            let n = rng.random_range(0..20);
            let tracks = (0..n)
                .map(|_| {
                    let mut tr = RadarTrack::default();
                    tr.position.x = wild(&mut rng);
                    tr.position.y = wild(&mut rng);
                    tr.velocity.x = wild(&mut rng);
                    tr.size.x = wild(&mut rng);
                    tr.size.y = wild(&mut rng);
                    tr.position_covariance[0] = wild(&mut rng) as f32;
                    tr.position_covariance[3] = wild(&mut rng) as f32;
                    tr.uuid.uuid[0] = rng.random();
                    tr
                })
                .collect();
            let frame = frames[rng.random_range(0..frames.len())];
            inp.radars.push(RadarTracks {
                header: header(frame, t + wild(&mut rng) * 1e-3),
                tracks,
            });
            inp.gps.insert(
                0,
                NavSatFix {
                    header: header("gps", t - 0.01),
                    latitude: 34.6834 + wild(&mut rng) * 1e-5,
                    longitude: -82.8374 + wild(&mut rng) * 1e-5,
                    altitude: wild(&mut rng),
                    position_covariance: [wild(&mut rng); 9],
                    position_covariance_type: rng.random(),
                    ..NavSatFix::default()
                },
            );
            inp.cameras.insert(
                0,
                LaneMarking {
                    header: header("camera_right", t - 0.01),
                    side: rng.random_range(0..3),
                    detected: rng.random(),
                    lateral_offset_m: wild(&mut rng),
                    heading_rad: wild(&mut rng),
                    quality: wild(&mut rng),
                    ..LaneMarking::default()
                },
            );
        }
        let out = p.step(&inp, t);
        assert!(all_finite(&out), "step {k}: {out:?}");
    }
    assert!(p.rejections().total() > 0);
}
