//! The sRGB transfer curve, undone: stored 8- and 16-bit colours to linear values.

/// Linear value of an sRGB-encoded value `c` in [0, 1] (IEC 61966-2-1, the piecewise curve
/// Mitsuba's `Bitmap::convert` applies when `raw` is false):
/// c/12.92 for c ≤ 0.04045, else ((c + 0.055)/1.055)^2.4.
#[inline]
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_of_the_curve() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        // Linear segment: 10/255 / 12.92.
        let c = 10.0 / 255.0;
        assert!((srgb_to_linear(c) - c / 12.92).abs() < 1e-9);
        // 128/255 → 0.2158605 (hand-computed: ((0.50196 + 0.055)/1.055)^2.4).
        assert!((srgb_to_linear(128.0 / 255.0) - 0.215_860_5).abs() < 1e-6);
        // 0.5 → 0.2140411.
        assert!((srgb_to_linear(0.5) - 0.214_041_1).abs() < 1e-6);
    }

    #[test]
    fn the_curve_is_continuous_and_increasing() {
        let below = srgb_to_linear(0.04045);
        let above = srgb_to_linear(0.040_451);
        assert!((above - below).abs() < 1e-6);
        let mut last = -1.0;
        for i in 0..=255 {
            let v = srgb_to_linear(i as f32 / 255.0);
            assert!(v > last, "not increasing at {i}");
            last = v;
        }
    }
}
