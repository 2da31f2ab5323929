//! WGS84 geodetic coordinates and the local road frame.
//!
//! The road frame (x along the road, y to the left, z up; see `riskmerge_sim_bridge::road`) is a
//! plane tangent to the WGS84 ellipsoid at the configured origin: road (x, y, z) is rotated
//! by `road_heading_rad` into local East-North-Up, and ENU is converted **exactly** (no
//! flat-earth approximation) through Earth-centred Earth-fixed (ECEF) coordinates:
//!
//! - geodetic → ECEF: `N = a / √(1 − e² sin²φ)`, `X = (N + h) cos φ cos λ`,
//!   `Y = (N + h) cos φ sin λ`, `Z = (N (1 − e²) + h) sin φ`;
//! - ECEF → ENU: the rotation by the origin's latitude and longitude;
//! - ECEF → geodetic: fixed-point iteration on φ (converges to < 1e-9 m in a few steps
//!   for points near the surface).
//!
//! Because the conversion is exact both ways, road → geodetic → road round-trips to well
//! below a millimetre anywhere within tens of kilometres of the origin. Note that a point
//! of the tangent plane lies above the ellipsoid by about d²/(2R) (8 cm at 1 km), so the
//! altitude of a fix grows slightly with distance; perception converts it back exactly.

use crate::config::GeoOrigin;

/// WGS84 semi-major axis (m).
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

fn e2() -> f64 {
    WGS84_F * (2.0 - WGS84_F)
}

/// Geodetic (latitude, longitude in degrees, ellipsoidal height in m) → ECEF (m).
pub fn geodetic_to_ecef(lat_deg: f64, lon_deg: f64, h: f64) -> [f64; 3] {
    let (sp, cp) = lat_deg.to_radians().sin_cos();
    let (sl, cl) = lon_deg.to_radians().sin_cos();
    let n = WGS84_A / (1.0 - e2() * sp * sp).sqrt();
    [
        (n + h) * cp * cl,
        (n + h) * cp * sl,
        (n * (1.0 - e2()) + h) * sp,
    ]
}

/// ECEF (m) → geodetic (latitude, longitude in degrees, ellipsoidal height in m).
pub fn ecef_to_geodetic(p: [f64; 3]) -> (f64, f64, f64) {
    let [x, y, z] = p;
    let lon = y.atan2(x);
    let r = x.hypot(y);
    let e2 = e2();
    let mut lat = z.atan2(r * (1.0 - e2));
    let mut h = 0.0;
    for _ in 0..8 {
        let s = lat.sin();
        let n = WGS84_A / (1.0 - e2 * s * s).sqrt();
        h = r / lat.cos() - n;
        lat = z.atan2(r * (1.0 - e2 * n / (n + h)));
    }
    (lat.to_degrees(), lon.to_degrees(), h)
}

/// The road frame anchored at a geodetic origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    origin: [f64; 3],
    sin_lat: f64,
    cos_lat: f64,
    sin_lon: f64,
    cos_lon: f64,
    sin_heading: f64,
    cos_heading: f64,
}

impl LocalFrame {
    /// The frame of `origin`.
    pub fn new(origin: &GeoOrigin) -> LocalFrame {
        let (sin_lat, cos_lat) = origin.latitude_deg.to_radians().sin_cos();
        let (sin_lon, cos_lon) = origin.longitude_deg.to_radians().sin_cos();
        let (sin_heading, cos_heading) = origin.road_heading_rad.sin_cos();
        LocalFrame {
            origin: geodetic_to_ecef(origin.latitude_deg, origin.longitude_deg, origin.altitude_m),
            sin_lat,
            cos_lat,
            sin_lon,
            cos_lon,
            sin_heading,
            cos_heading,
        }
    }

    /// Road (x, y) → (east, north).
    pub fn road_to_en(&self, x: f64, y: f64) -> (f64, f64) {
        (
            x * self.cos_heading - y * self.sin_heading,
            x * self.sin_heading + y * self.cos_heading,
        )
    }

    /// (east, north) → road (x, y).
    pub fn en_to_road(&self, e: f64, n: f64) -> (f64, f64) {
        (
            e * self.cos_heading + n * self.sin_heading,
            -e * self.sin_heading + n * self.cos_heading,
        )
    }

    /// ENU (m) → geodetic (degrees, degrees, m).
    pub fn enu_to_geodetic(&self, e: f64, n: f64, u: f64) -> (f64, f64, f64) {
        let (sp, cp, sl, cl) = (self.sin_lat, self.cos_lat, self.sin_lon, self.cos_lon);
        let dx = -sl * e - sp * cl * n + cp * cl * u;
        let dy = cl * e - sp * sl * n + cp * sl * u;
        let dz = cp * n + sp * u;
        let o = self.origin;
        ecef_to_geodetic([o[0] + dx, o[1] + dy, o[2] + dz])
    }

    /// Geodetic (degrees, degrees, m) → ENU (m).
    pub fn geodetic_to_enu(&self, lat_deg: f64, lon_deg: f64, h: f64) -> (f64, f64, f64) {
        let p = geodetic_to_ecef(lat_deg, lon_deg, h);
        let (dx, dy, dz) = (
            p[0] - self.origin[0],
            p[1] - self.origin[1],
            p[2] - self.origin[2],
        );
        let (sp, cp, sl, cl) = (self.sin_lat, self.cos_lat, self.sin_lon, self.cos_lon);
        (
            -sl * dx + cl * dy,
            -sp * cl * dx - sp * sl * dy + cp * dz,
            cp * cl * dx + cp * sl * dy + sp * dz,
        )
    }

    /// Road (x, y, z) → geodetic.
    pub fn road_to_geodetic(&self, x: f64, y: f64, z: f64) -> (f64, f64, f64) {
        let (e, n) = self.road_to_en(x, y);
        self.enu_to_geodetic(e, n, z)
    }

    /// Geodetic → road (x, y, z).
    pub fn geodetic_to_road(&self, lat_deg: f64, lon_deg: f64, h: f64) -> (f64, f64, f64) {
        let (e, n, u) = self.geodetic_to_enu(lat_deg, lon_deg, h);
        let (x, y) = self.en_to_road(e, n);
        (x, y, u)
    }
}
