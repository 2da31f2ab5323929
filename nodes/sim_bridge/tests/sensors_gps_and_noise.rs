//! GPS conversion against independent computations, publishing rates, dropout, and noise
//! determinism per seed and per sensor stream.

use riskmerge_sensors::geodetic::{WGS84_A, WGS84_F};
use riskmerge_sensors::{GeoOrigin, LocalFrame, SensorsConfig};
use riskmerge_sim_bridge::road::Road;
use riskmerge_sim_bridge::{Origin, ScenarioKind, VehicleSnapshot};
use riskmerge_sim_bridge::{SensorFrame, SensorSuite};

/// Textbook geodetic → ECEF, restated here (not the crate's code).
fn ecef(lat_deg: f64, lon_deg: f64, h: f64) -> [f64; 3] {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let (sp, cp) = lat_deg.to_radians().sin_cos();
    let (sl, cl) = lon_deg.to_radians().sin_cos();
    let n = WGS84_A / (1.0 - e2 * sp * sp).sqrt();
    [
        (n + h) * cp * cl,
        (n + h) * cp * sl,
        (n * (1.0 - e2) + h) * sp,
    ]
}

fn origin(lat: f64, lon: f64, alt: f64, heading: f64) -> GeoOrigin {
    GeoOrigin {
        latitude_deg: lat,
        longitude_deg: lon,
        altitude_m: alt,
        road_heading_rad: heading,
    }
}

#[test]
fn ecef_reference_points() {
    // Published WGS84 values: equator/prime meridian = a; pole = b = 6 356 752.314 245 m.
    let f = LocalFrame::new(&origin(0.0, 0.0, 0.0, 0.0));
    let (lat, lon, h) = f.enu_to_geodetic(0.0, 0.0, 0.0);
    assert!(lat.abs() < 1e-12 && lon.abs() < 1e-12 && h.abs() < 1e-6);
    let p = ecef(90.0, 0.0, 0.0);
    assert!((p[2] - 6_356_752.314_245).abs() < 1e-3, "{}", p[2]);
}

#[test]
fn east_offset_at_the_equator_closed_form() {
    // Tangent plane at (0°, 0°, 0): 1000 m east is ECEF (a, 1000, 0), so
    // lon = atan(1000 / a), lat = 0, h = √(a² + 1000²) − a (7.84 cm).
    let f = LocalFrame::new(&origin(0.0, 0.0, 0.0, 0.0));
    let (lat, lon, h) = f.road_to_geodetic(1000.0, 0.0, 0.0);
    let want_lon = (1000.0 / WGS84_A).atan().to_degrees();
    let want_h = WGS84_A.hypot(1000.0) - WGS84_A;
    assert!(lat.abs() < 1e-12, "{lat}");
    // 1e-9 degree ≈ 0.1 mm.
    assert!((lon - want_lon).abs() < 1e-9, "{lon} vs {want_lon}");
    assert!((h - want_h).abs() < 1e-4, "{h} vs {want_h}");
    assert!((want_h - 0.0784).abs() < 1e-3);
}

#[test]
fn rotated_road_frame_at_mid_latitude() {
    // Clemson, road heading 30° north of east; a point 2 km along and 500 m left.
    let o = origin(34.6834, -82.8374, 250.0, 30f64.to_radians());
    let f = LocalFrame::new(&o);
    let (x, y) = (2000.0, 500.0);
    let (s, c) = 30f64.to_radians().sin_cos();
    let (e, n) = (x * c - y * s, x * s + y * c);
    let (lat, lon, h) = f.road_to_geodetic(x, y, 0.0);
    // Independent check: the ECEF displacement from the origin has the ENU vector's length,
    // and its components along the origin's east, north and up unit vectors are e, n, 0.
    let p0 = ecef(o.latitude_deg, o.longitude_deg, o.altitude_m);
    let p1 = ecef(lat, lon, h);
    let d = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
    let (sp, cp) = o.latitude_deg.to_radians().sin_cos();
    let (sl, cl) = o.longitude_deg.to_radians().sin_cos();
    let east = [-sl, cl, 0.0];
    let north = [-sp * cl, -sp * sl, cp];
    let up = [cp * cl, cp * sl, sp];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    assert!(
        (dot(d, east) - e).abs() < 0.01,
        "east {} vs {e}",
        dot(d, east)
    );
    assert!(
        (dot(d, north) - n).abs() < 0.01,
        "north {} vs {n}",
        dot(d, north)
    );
    assert!(dot(d, up).abs() < 0.01, "up {}", dot(d, up));
    // The tangent plane rises above the ellipsoid by ≈ d² / (2R): 2062 m → ≈ 0.33 m.
    let r2 = e * e + n * n;
    assert!(
        (h - o.altitude_m - r2 / (2.0 * 6.371e6)).abs() < 0.01,
        "h {h}"
    );
    // First-order check of the latitude with the meridian radius M (error ~ d²/R ≈ 0.5 m).
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let m = WGS84_A * (1.0 - e2) / (1.0 - e2 * sp * sp).powf(1.5);
    assert!(((lat - o.latitude_deg).to_radians() * m - n).abs() < 1.0);
}

#[test]
fn round_trip_is_sub_millimetre_over_kilometres() {
    let f = LocalFrame::new(&origin(34.6834, -82.8374, 250.0, 0.7));
    for &(x, y, z) in &[
        (0.0, 0.0, 0.0),
        (5000.0, -20.0, 1.0),
        (-3000.0, 11.1, 0.0),
        (1400.0, 3.7, -2.0),
    ] {
        let (lat, lon, h) = f.road_to_geodetic(x, y, z);
        let (bx, by, bz) = f.geodetic_to_road(lat, lon, h);
        assert!((bx - x).abs() < 1e-3 && (by - y).abs() < 1e-3 && (bz - z).abs() < 1e-3);
    }
}

fn ego(x: f64) -> VehicleSnapshot {
    VehicleSnapshot {
        id: 0,
        x,
        y: 3.7,
        heading: 0.0,
        speed: 25.0,
        accel: 0.0,
        lane: Some(1),
        target_lane: None,
        length: 5.0,
        width: 2.0,
        is_av: true,
        origin: Origin::Placed,
    }
}

fn other(id: u32, x: f64, y: f64) -> VehicleSnapshot {
    VehicleSnapshot {
        id,
        is_av: false,
        origin: Origin::Freeway,
        y,
        ..ego(x)
    }
}

/// One second of 0.02 s steps with traffic moving along.
fn run(cfg: &SensorsConfig, seed: u64, seconds: f64) -> Vec<SensorFrame> {
    let road = Road::shipped(ScenarioKind::Merge);
    let mut s = SensorSuite::new(cfg, seed).expect("valid");
    let steps = (seconds / 0.02).round() as u32;
    (0..steps)
        .map(|k| {
            let t = f64::from(k) * 0.02;
            let x = 100.0 + 25.0 * t;
            let scene = [
                ego(x),
                other(1, x + 30.0, 3.7),
                other(2, x - 20.0, 7.4),
                other(3, x + 2.0, 0.0),
            ];
            s.step(&scene, &road, t)
        })
        .collect()
}

#[test]
fn rates_in_simulation_time() {
    let frames = run(&SensorsConfig::default(), 5, 1.0);
    let count = |f: &dyn Fn(&SensorFrame) -> usize| frames.iter().map(f).sum::<usize>();
    assert_eq!(count(&|f| f.radars.len()), 4 * 20);
    assert_eq!(count(&|f| usize::from(f.camera_left.is_some())), 20);
    assert_eq!(count(&|f| usize::from(f.camera_right.is_some())), 20);
    assert_eq!(count(&|f| usize::from(f.gps.is_some())), 10);
    assert_eq!(count(&|f| usize::from(f.odometry.is_some())), 50);
    // GPS fix: covariance and status filled honestly.
    let fix = frames.iter().find_map(|f| f.gps.clone()).expect("a fix");
    assert_eq!(fix.position_covariance[0], 0.25);
    assert_eq!(fix.position_covariance[4], 0.25);
    assert_eq!(fix.position_covariance[8], 1.0);
    assert_eq!(fix.position_covariance_type, 2);
    assert_eq!(fix.status.status, 0);
}

#[test]
fn dropout_fraction_matches_probability() {
    let mut cfg = SensorsConfig::default();
    cfg.odometry.dropout_probability = 0.3;
    let frames = run(&cfg, 9, 40.0);
    let n = frames.iter().filter(|f| f.odometry.is_some()).count();
    // 2000 due messages, binomial sd ≈ 20.5: 1400 ± 5 sd.
    assert!((1297..=1503).contains(&n), "{n}");
}

#[test]
fn noise_is_deterministic_per_seed_and_independent_per_sensor() {
    let cfg = SensorsConfig::default();
    let a = run(&cfg, 42, 2.0);
    assert_eq!(a, run(&cfg, 42, 2.0), "same seed, same messages");
    let b = run(&cfg, 43, 2.0);
    assert_ne!(a, b, "another seed, other noise");
    // Turning the GPS off changes nothing else.
    let mut no_gps = cfg.clone();
    no_gps.gps.enabled = false;
    let c = run(&no_gps, 42, 2.0);
    for (fa, fc) in a.iter().zip(&c) {
        assert!(fc.gps.is_none());
        assert_eq!(fa.radars, fc.radars);
        assert_eq!(fa.camera_left, fc.camera_left);
        assert_eq!(fa.camera_right, fc.camera_right);
        assert_eq!(fa.odometry, fc.odometry);
    }
    // Noisier radars change only the radar messages.
    let mut loud = cfg.clone();
    loud.radars.front.range_sd_m = 1.0;
    let d = run(&loud, 42, 2.0);
    assert!(a.iter().zip(&d).any(|(x, y)| x.radars != y.radars));
    assert!(
        a.iter()
            .zip(&d)
            .all(|(x, y)| x.gps == y.gps && x.camera_left == y.camera_left)
    );
}
