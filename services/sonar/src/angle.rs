//! The sonar's own angle wrap: head bearings in [0, 2 pi). Angles are
//! radians, counter-clockwise positive; the (-pi, pi] wrap is the suite's
//! one, `oberon_protocol::units::wrap_pi`.

use std::f64::consts::TAU;

/// Wrap to [0, 2 pi).
pub fn wrap_2pi(a: f64) -> f64 {
    let x = a % TAU;
    let x = if x < 0.0 { x + TAU } else { x };
    // -tiny % TAU + TAU rounds to TAU itself
    if x >= TAU {
        0.0
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps() {
        use oberon_protocol::units::wrap_pi;
        use std::f64::consts::PI;
        // The suite's wrap behaves as the sonar's own copy did.
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-PI / 2.0 - TAU) + PI / 2.0).abs() < 1e-12);
        assert_eq!(wrap_2pi(-1e-300), 0.0);
        assert!((wrap_2pi(-PI / 2.0) - 1.5 * PI).abs() < 1e-12);
    }
}
