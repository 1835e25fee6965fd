//! Where a lookup at (u, v) reads: the pixel taps and weights of Mitsuba's `filter_type`.
//!
//! Convention (Mitsuba 3, Dr.Jit's `Texture`): u runs along a row, left to right; v runs down
//! the rows, v = 0 being the first (top) row of the file; pixel (i, j) has its centre at
//! ((i + ½)/width, (j + ½)/height).

use super::wrap::WrapMode;

/// How the texture is reconstructed between pixel centres (Mitsuba's `filter_type`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FilterMode {
    /// Bilinear interpolation of the four nearest pixel centres (the default).
    #[default]
    Bilinear,
    /// The pixel that contains (u, v).
    Nearest,
}

impl FilterMode {
    /// The mode Mitsuba calls `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "bilinear" => Some(Self::Bilinear),
            "nearest" => Some(Self::Nearest),
            _ => None,
        }
    }
}

/// The pixel (column, row) that contains (u, v), wrapped into a `width` × `height` image.
#[inline]
pub fn nearest_tap(u: f32, v: f32, width: u32, height: u32, wrap: WrapMode) -> (u32, u32) {
    let x = (u * width as f32).floor() as i64;
    let y = (v * height as f32).floor() as i64;
    (wrap.wrap(x, width), wrap.wrap(y, height))
}

/// The four (column, row, weight) taps of a bilinear lookup at (u, v), wrapped: with
/// x = u·width − ½, y = v·height − ½ and fractions fx, fy of x and y, the weights are
/// (1−fx)(1−fy), fx(1−fy), (1−fx)fy and fx·fy on (⌊x⌋, ⌊y⌋), (⌊x⌋+1, ⌊y⌋), (⌊x⌋, ⌊y⌋+1) and
/// (⌊x⌋+1, ⌊y⌋+1) (pbrt-v4 §10.4.2's bilinear lookup; Mitsuba's half-pixel shift).
#[inline]
pub fn bilinear_taps(
    u: f32,
    v: f32,
    width: u32,
    height: u32,
    wrap: WrapMode,
) -> [(u32, u32, f32); 4] {
    // A coordinate that overflows (or a NaN) reads as 0 rather than spreading NaN weights.
    let finite = |t: f32| if t.is_finite() { t } else { 0.0 };
    let x = finite(u * width as f32 - 0.5);
    let y = finite(v * height as f32 - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let col = |i: i64| wrap.wrap(i, width);
    let row = |j: i64| wrap.wrap(j, height);
    [
        (col(x0), row(y0), (1.0 - fx) * (1.0 - fy)),
        (col(x0 + 1), row(y0), fx * (1.0 - fy)),
        (col(x0), row(y0 + 1), (1.0 - fx) * fy),
        (col(x0 + 1), row(y0 + 1), fx * fy),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pixel_centre_takes_all_its_weight() {
        // 4 × 2 image: the centre of pixel (2, 1) is at u = 2.5/4, v = 1.5/2.
        let taps = bilinear_taps(2.5 / 4.0, 1.5 / 2.0, 4, 2, WrapMode::Repeat);
        assert_eq!(taps[0], (2, 1, 1.0));
        assert!(taps[1..].iter().all(|t| t.2 == 0.0));
    }

    #[test]
    fn bilinear_weights_match_a_hand_computation() {
        // 4 × 4 image, (u, v) = (0.3, 0.6): x = 0.7, y = 1.9 → taps (0, 1), (1, 1), (0, 2),
        // (1, 2) with fx = 0.7, fy = 0.9: weights 0.03, 0.07, 0.27, 0.63.
        let taps = bilinear_taps(0.3, 0.6, 4, 4, WrapMode::Clamp);
        let want = [(0, 1, 0.03), (1, 1, 0.07), (0, 2, 0.27), (1, 2, 0.63)];
        for (t, w) in taps.iter().zip(want) {
            assert_eq!((t.0, t.1), (w.0, w.1));
            assert!((t.2 - w.2).abs() < 1e-6, "{t:?} vs {w:?}");
        }
        assert!((taps.iter().map(|t| t.2).sum::<f32>() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bilinear_taps_wrap_past_the_edges() {
        // 2 × 2 image at u = 0.1: x = −0.3 → columns −1 and 0 with fx = 0.7.
        let repeat = bilinear_taps(0.1, 0.25, 2, 2, WrapMode::Repeat);
        assert_eq!((repeat[0].0, repeat[1].0), (1, 0));
        assert!((repeat[0].2 - 0.3).abs() < 1e-6 && (repeat[1].2 - 0.7).abs() < 1e-6);
        let clamp = bilinear_taps(0.1, 0.25, 2, 2, WrapMode::Clamp);
        assert_eq!((clamp[0].0, clamp[1].0), (0, 0));
        let mirror = bilinear_taps(0.1, 0.25, 2, 2, WrapMode::Mirror);
        assert_eq!((mirror[0].0, mirror[1].0), (0, 0));
    }

    #[test]
    fn nearest_picks_the_containing_pixel() {
        assert_eq!(nearest_tap(0.49, 0.51, 2, 2, WrapMode::Repeat), (0, 1));
        assert_eq!(nearest_tap(-0.25, 0.25, 2, 2, WrapMode::Repeat), (1, 0));
        assert_eq!(nearest_tap(-0.25, 0.25, 2, 2, WrapMode::Mirror), (0, 0));
        assert_eq!(nearest_tap(1.6, 0.25, 2, 2, WrapMode::Clamp), (1, 0));
    }

    #[test]
    fn non_finite_coordinates_stay_inside_the_image() {
        for u in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 3.0e38] {
            for mode in [WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp] {
                let (x, y) = nearest_tap(u, u, 3, 5, mode);
                assert!(x < 3 && y < 5);
                for (x, y, w) in bilinear_taps(u, u, 3, 5, mode) {
                    assert!(x < 3 && y < 5 && w.is_finite());
                }
            }
        }
    }
}
