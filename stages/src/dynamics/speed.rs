//! Rotational speed between the units drive modes are given in (r/min) and the model's (rad/s):
//! the one place the factor π/30 is written.

use std::f64::consts::PI;

/// `rpm` revolutions per minute in rad/s.
pub fn rpm_to_rad_per_s(rpm: f64) -> f64 {
    rpm * PI / 30.0
}

/// `rad_per_s` in revolutions per minute.
pub fn rad_per_s_to_rpm(rad_per_s: f64) -> f64 {
    rad_per_s * 30.0 / PI
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thousand_rpm_is_104_7_rad_per_s_and_back() {
        assert!((rpm_to_rad_per_s(1000.0) - 104.719_755).abs() < 1e-6);
        assert!((rad_per_s_to_rpm(rpm_to_rad_per_s(540.0)) - 540.0).abs() < 1e-12);
    }
}
