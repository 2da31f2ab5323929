//! 2-D frame transforms between the road frame, the AV frame and a sensor frame.

use crate::config::Mount;

/// Rotate `(x, y)` by `angle` (counter-clockwise).
pub fn rotate(x: f64, y: f64, angle: f64) -> (f64, f64) {
    let (s, c) = angle.sin_cos();
    (c * x - s * y, s * x + c * y)
}

impl Mount {
    /// A point of the AV frame → this sensor's frame.
    pub fn av_to_sensor(&self, x: f64, y: f64) -> (f64, f64) {
        rotate(x - self.x_m, y - self.y_m, -self.yaw_rad)
    }

    /// A point of this sensor's frame → the AV frame.
    pub fn sensor_to_av(&self, x: f64, y: f64) -> (f64, f64) {
        let (ax, ay) = rotate(x, y, self.yaw_rad);
        (ax + self.x_m, ay + self.y_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rear_mount_round_trip_by_hand() {
        let rear = Mount {
            x_m: -2.5,
            y_m: 0.0,
            yaw_rad: std::f64::consts::PI,
        };
        // 20 m behind the AV centre, 3.7 m left: 17.5 m behind the rear radar, which looks
        // backwards, so +17.5 along its boresight and 3.7 m to its right (y = −3.7).
        let (x, y) = rear.av_to_sensor(-20.0, 3.7);
        assert!(
            (x - 17.5).abs() < 1e-12 && (y + 3.7).abs() < 1e-12,
            "{x} {y}"
        );
        let (bx, by) = rear.sensor_to_av(x, y);
        assert!((bx + 20.0).abs() < 1e-12 && (by - 3.7).abs() < 1e-12);
        let left = Mount {
            x_m: 0.0,
            y_m: 1.0,
            yaw_rad: std::f64::consts::FRAC_PI_2,
        };
        // 4 m ahead, 3.7 m left of the centre: 2.7 m along the left boresight, 4 m to its right.
        let (x, y) = left.av_to_sensor(4.0, 3.7);
        assert!(
            (x - 2.7).abs() < 1e-12 && (y + 4.0).abs() < 1e-12,
            "{x} {y}"
        );
    }
}
