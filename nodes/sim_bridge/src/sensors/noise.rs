//! Random streams: one ChaCha8 stream per sensor, all from the one sensor-noise seed, so
//! enabling, disabling or reconfiguring one sensor never changes another's noise.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Stream numbers of the sensors.
pub mod stream {
    /// Left camera.
    pub const CAMERA_LEFT: u64 = 1;
    /// Right camera.
    pub const CAMERA_RIGHT: u64 = 2;
    /// Radars front, rear, left, right are `RADAR_BASE + index`.
    pub const RADAR_BASE: u64 = 3;
    /// GPS.
    pub const GPS: u64 = 7;
    /// Wheel odometry.
    pub const ODOMETRY: u64 = 8;
}

/// The stream `id` of `seed`.
pub fn rng_stream(seed: u64, id: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(id);
    rng
}

/// A zero-mean normal draw with standard deviation `sd` (one draw even when `sd` is 0, so
/// the stream stays aligned).
pub fn gauss(rng: &mut ChaCha8Rng, sd: f64) -> f64 {
    let z: f64 = StandardNormal.sample(rng);
    sd * z
}

/// True with probability `p` (one uniform draw).
pub fn chance(rng: &mut ChaCha8Rng, p: f64) -> bool {
    rng.random::<f64>() < p
}
