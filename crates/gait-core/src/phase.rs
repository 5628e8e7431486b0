//! Arithmetic on phases (fractions of a stride, on the unit circle).

/// Wraps a finite value into [0, 1).
pub(crate) fn wrap01(x: f64) -> f64 {
    let w = x - libm::floor(x);
    // `x - floor(x)` can round up to exactly 1.0 for tiny negative x.
    if w >= 1.0 { 0.0 } else { w }
}

/// Signed circular difference `b − a` wrapped into (−0.5, 0.5].
pub(crate) fn circular_delta(a: f64, b: f64) -> f64 {
    let d = wrap01(b - a);
    if d > 0.5 { d - 1.0 } else { d }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap01_stays_in_unit_interval() {
        assert_eq!(wrap01(1.25), 0.25);
        assert_eq!(wrap01(-0.25), 0.75);
        assert_eq!(wrap01(-1e-18), 0.0);
        assert_eq!(wrap01(1.0), 0.0);
        assert_eq!(wrap01(0.0), 0.0);
    }

    #[test]
    fn circular_delta_takes_the_short_way() {
        assert!((circular_delta(0.9, 0.1) - 0.2).abs() < 1e-15);
        assert!((circular_delta(0.1, 0.9) + 0.2).abs() < 1e-15);
        assert_eq!(circular_delta(0.0, 0.5), 0.5);
    }
}
