//! Fixed-point sums of recorded flux.
//!
//! Floating-point addition is not associative, so a sum of records in f32 or f64 depends on
//! the order in which threads add them. Path guiding trains its tree from such sums, and the
//! trained tree decides every later sample: to keep renders identical for any thread count, the
//! sums are kept in 128-bit fixed point, where addition is exact, associative and commutative.
//! Any grouping of the same records (per thread, per tile, in any merge order) gives the same
//! bits.

/// Fractional bits of the fixed-point representation: flux is resolved to 2⁻⁶⁴ (≈ 5.4e-20).
const FRACTION_BITS: u32 = 64;

/// The largest flux one record carries, 2⁶³; larger finite values are clamped to it so that a
/// sum of two records cannot overflow the 128 bits (sums saturate beyond that).
pub const MAX_RECORD_FLUX: f32 = 9_223_372_036_854_775_808.0;

/// A sum of non-negative flux records in 64.64 fixed point (exact, order-independent).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FluxSum(u128);

impl FluxSum {
    /// The empty sum.
    pub const ZERO: Self = Self(0);

    /// One record of `flux` (clamped to [`MAX_RECORD_FLUX`]; parts below 2⁻⁶⁴ are truncated,
    /// the same way for every record), or `None` for a negative, NaN or infinite flux.
    #[inline]
    pub fn from_flux(flux: f32) -> Option<Self> {
        if !(flux >= 0.0) || flux == f32::INFINITY {
            return None;
        }
        // f32 → f64 is exact and scaling by 2⁶⁴ is exact; `as` truncates towards zero.
        let scaled = f64::from(flux.min(MAX_RECORD_FLUX)) * (FRACTION_BITS as f64).exp2();
        Some(Self(scaled as u128))
    }

    /// Whether no flux (or only flux below 2⁻⁶⁴) was recorded.
    #[inline]
    pub fn is_zero(self) -> bool {
        self.0 == 0
    }

    /// The sum as the nearest f32 (a deterministic rounding of the exact sum).
    #[inline]
    pub fn to_f32(self) -> f32 {
        // u128 → f64 rounds to nearest; the scale by 2⁻⁶⁴ is exact; f64 → f32 rounds again,
        // deterministically.
        (self.0 as f64 * (-(FRACTION_BITS as f64)).exp2()) as f32
    }
}

impl core::ops::Add for FluxSum {
    type Output = Self;

    /// The exact sum, saturating at the largest representable sum.
    #[inline]
    fn add(self, other: Self) -> Self {
        Self(self.0.saturating_add(other.0))
    }
}

impl core::ops::AddAssign for FluxSum {
    #[inline]
    fn add_assign(&mut self, other: Self) {
        *self = *self + other;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn representable_flux_round_trips() {
        for flux in [0.0, 1.0, 0.1, 3.5e-12, 1e9, MAX_RECORD_FLUX] {
            assert_eq!(FluxSum::from_flux(flux).unwrap().to_f32(), flux, "{flux}");
        }
    }

    #[test]
    fn bad_flux_is_refused_and_huge_flux_clamped() {
        assert_eq!(FluxSum::from_flux(-1.0), None);
        assert_eq!(FluxSum::from_flux(f32::NAN), None);
        assert_eq!(FluxSum::from_flux(f32::INFINITY), None);
        let max = FluxSum::from_flux(f32::MAX).unwrap();
        assert_eq!(max.to_f32(), MAX_RECORD_FLUX);
        assert_eq!((max + max + max).0, u128::MAX, "sums saturate");
    }

    /// The point of the type: the same records summed in another order give the same bits,
    /// where an f32 sum does not.
    #[test]
    fn sums_are_order_independent_where_f32_is_not() {
        // 1 is below half an ulp of 1e8 in f32: added one at a time after 1e8 each is lost.
        let records = [1e8f32, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 3.0e-3, 1e-7];
        let fixed = |rs: &mut dyn Iterator<Item = &f32>| {
            rs.fold(FluxSum::ZERO, |s, &f| s + FluxSum::from_flux(f).unwrap())
        };
        let forward = fixed(&mut records.iter());
        let backward = fixed(&mut records.iter().rev());
        assert_eq!(forward, backward);
        let f32_forward: f32 = records.iter().sum();
        let f32_backward: f32 = records.iter().rev().sum();
        assert_ne!(
            f32_forward.to_bits(),
            f32_backward.to_bits(),
            "control: f32 is order-dependent"
        );
    }
}
