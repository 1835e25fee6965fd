//! [`BuildPreset`]: the speed/quality knob of the obvhs build.

use obvhs::BvhBuildParams;

/// Which obvhs build preset to use: faster builds give slower traversal.
///
/// Each maps to the obvhs `BvhBuildParams` constructor of the same name (PLOC, Meister and
/// Bittner 2018, then parallel reinsertion, Meister and Bittner 2018; Radiant then collapses
/// the binary tree into its 8-wide one). `Slow` and `VerySlow` also pre-split large
/// triangles, so one triangle may be referenced by several leaves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BuildPreset {
    /// `fastest_build`: PLOC radius 1, no reinsertion.
    Fastest,
    /// `very_fast_build`.
    VeryFast,
    /// `fast_build`.
    Fast,
    /// `medium_build`: obvhs's balance of build time and tree quality.
    #[default]
    Medium,
    /// `slow_build`: with triangle pre-splitting.
    Slow,
    /// `very_slow_build`: with triangle pre-splitting and full reinsertion.
    VerySlow,
}

impl BuildPreset {
    /// Every preset, fastest build first.
    pub const ALL: [BuildPreset; 6] = [
        Self::Fastest,
        Self::VeryFast,
        Self::Fast,
        Self::Medium,
        Self::Slow,
        Self::VerySlow,
    ];

    /// The preset's name in snake case, as obvhs spells it (without `_build`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Fastest => "fastest",
            Self::VeryFast => "very_fast",
            Self::Fast => "fast",
            Self::Medium => "medium",
            Self::Slow => "slow",
            Self::VerySlow => "very_slow",
        }
    }

    /// The obvhs parameters.
    pub(crate) fn params(self) -> BvhBuildParams {
        match self {
            Self::Fastest => BvhBuildParams::fastest_build(),
            Self::VeryFast => BvhBuildParams::very_fast_build(),
            Self::Fast => BvhBuildParams::fast_build(),
            Self::Medium => BvhBuildParams::medium_build(),
            Self::Slow => BvhBuildParams::slow_build(),
            Self::VerySlow => BvhBuildParams::very_slow_build(),
        }
    }
}
