//! Conversion of pdfs between the area measure on a surface and the solid-angle measure at a
//! point that looks at it.

/// A pdf per unit area at a light point, converted to per steradian as seen from the shading
/// point: `pdf_ω = pdf_A · dist² / |cos θ_light|` (Veach 1997, eq. 8.10; pbrt-v4 §4.2.3).
///
/// `dist_sq` is the squared distance between the two points; `cos_light` the cosine between the
/// light's normal and the direction to the shading point.
///
/// Degenerate cases never give NaN:
/// - `dist_sq` → 0 (the points coincide, so the direction is undefined): returns 0;
/// - `cos_light` → 0 (the light is seen edge-on: an infinite density in solid angle): returns +inf;
/// - `pdf_area` of 0, negative or NaN, or NaN inputs: returns 0.
///
/// Callers treat 0 and +inf alike as "this sample carries no estimate" and skip it.
///
/// Selects on values computed regardless (no branch) and always inlined: the wavefront's
/// light-sample kernel calls it per lane.
#[inline(always)]
pub fn area_to_solid_angle(pdf_area: f32, dist_sq: f32, cos_light: f32) -> f32 {
    let cos = cos_light.abs();
    let pdf = pdf_area * dist_sq / cos;
    if !(pdf_area > 0.0) | !(dist_sq > 0.0) | cos_light.is_nan() {
        0.0
    } else if cos == 0.0 {
        f32::INFINITY
    } else {
        pdf
    }
}

/// A pdf per steradian at a shading point, converted to per unit area on the surface it hit:
/// `pdf_A = pdf_ω · |cos θ_light| / dist²` (Veach 1997, eq. 8.10, inverted).
///
/// Degenerate cases never give NaN:
/// - `dist_sq` → 0 (the points coincide): returns +inf;
/// - `cos_light` → 0 (grazing): returns 0;
/// - `pdf_solid_angle` of 0, negative or NaN, or NaN inputs: returns 0.
#[inline]
pub fn solid_angle_to_area(pdf_solid_angle: f32, dist_sq: f32, cos_light: f32) -> f32 {
    if !(pdf_solid_angle > 0.0) || dist_sq.is_nan() || !(cos_light.abs() > 0.0) {
        return 0.0;
    }
    if !(dist_sq > 0.0) {
        return f32::INFINITY;
    }
    pdf_solid_angle * cos_light.abs() / dist_sq
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn documented_limits() {
        assert_eq!(area_to_solid_angle(2.0, 0.0, 0.5), 0.0);
        assert_eq!(area_to_solid_angle(2.0, 4.0, 0.0), f32::INFINITY);
        assert_eq!(area_to_solid_angle(2.0, 0.0, 0.0), 0.0);
        assert_eq!(area_to_solid_angle(0.0, 4.0, 0.0), 0.0);
        assert_eq!(area_to_solid_angle(f32::NAN, 4.0, 0.5), 0.0);
        assert_eq!(solid_angle_to_area(2.0, 0.0, 0.5), f32::INFINITY);
        assert_eq!(solid_angle_to_area(2.0, 4.0, 0.0), 0.0);
        assert_eq!(solid_angle_to_area(2.0, 4.0, f32::NAN), 0.0);
    }

    #[test]
    fn matches_the_formula() {
        assert_eq!(area_to_solid_angle(0.25, 9.0, -0.5), 4.5);
        assert_eq!(solid_angle_to_area(4.5, 9.0, 0.5), 0.25);
    }

    proptest! {
        #[test]
        fn round_trips_and_never_nans(
            pdf in prop_oneof![Just(0.0f32), 1e-30f32..1e30, Just(f32::INFINITY)],
            d2 in prop_oneof![Just(0.0f32), 1e-12f32..1e12],
            cos in prop_oneof![Just(0.0f32), -1.0f32..1.0],
        ) {
            let sa = area_to_solid_angle(pdf, d2, cos);
            let back = solid_angle_to_area(sa, d2, cos);
            prop_assert!(!sa.is_nan() && sa >= 0.0);
            prop_assert!(!back.is_nan() && back >= 0.0);
            if sa.is_finite() && sa > 0.0 && back.is_finite() && back > 0.0 && pdf.is_finite() {
                prop_assert!((back / pdf - 1.0).abs() < 1e-5, "{pdf} -> {sa} -> {back}");
            }
        }
    }
}
