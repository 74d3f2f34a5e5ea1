//! Angle helpers. Angles are radians, counter-clockwise positive.

use std::f64::consts::{PI, TAU};

/// Wrap to (-pi, pi].
pub fn wrap_pi(a: f64) -> f64 {
    let mut x = a % TAU;
    if x > PI {
        x -= TAU;
    } else if x <= -PI {
        x += TAU;
    }
    x
}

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
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-PI / 2.0 - TAU) + PI / 2.0).abs() < 1e-12);
        assert_eq!(wrap_2pi(-1e-300), 0.0);
        assert!((wrap_2pi(-PI / 2.0) - 1.5 * PI).abs() < 1e-12);
    }
}
