//! What a lookup outside the image reads: Mitsuba's `wrap_mode` on integer pixel indices.

/// How pixel indices outside [0, n) map into it (Mitsuba's `wrap_mode`, Dr.Jit's `WrapMode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WrapMode {
    /// Tile the image: i mod n (the default).
    #[default]
    Repeat,
    /// Reflect at each edge: period 2n, the second half read backwards (…, 1, 0 | 0, 1, …).
    Mirror,
    /// Read the edge pixel: clamp(i, 0, n − 1).
    Clamp,
}

impl WrapMode {
    /// The mode Mitsuba calls `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "repeat" => Some(Self::Repeat),
            "mirror" => Some(Self::Mirror),
            "clamp" => Some(Self::Clamp),
            _ => None,
        }
    }

    /// Pixel index `i` mapped into [0, n), for n ≥ 1.
    #[inline]
    pub fn wrap(self, i: i64, n: u32) -> u32 {
        let n = i64::from(n);
        let w = match self {
            Self::Repeat => i.rem_euclid(n),
            Self::Clamp => i.clamp(0, n - 1),
            Self::Mirror => {
                let j = i.rem_euclid(2 * n);
                if j < n { j } else { 2 * n - 1 - j }
            }
        };
        w as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeat_tiles() {
        let got: Vec<u32> = (-4..7).map(|i| WrapMode::Repeat.wrap(i, 3)).collect();
        assert_eq!(got, [2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0]);
    }

    #[test]
    fn mirror_reflects_at_both_edges() {
        let got: Vec<u32> = (-4..7).map(|i| WrapMode::Mirror.wrap(i, 3)).collect();
        // Period 6: 0 1 2 2 1 0 from i = 0; backwards i = −1, −2, −3, −4 read 0, 1, 2, 2.
        assert_eq!(got, [2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0]);
    }

    #[test]
    fn clamp_reads_the_edges() {
        let got: Vec<u32> = (-2..5).map(|i| WrapMode::Clamp.wrap(i, 3)).collect();
        assert_eq!(got, [0, 0, 0, 1, 2, 2, 2]);
    }

    #[test]
    fn huge_indices_stay_in_range() {
        for mode in [WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp] {
            for i in [
                i64::from(i32::MIN),
                -1_000_000_007,
                1_000_000_007,
                i64::from(i32::MAX),
            ] {
                assert!(mode.wrap(i, 5) < 5);
            }
        }
    }
}
