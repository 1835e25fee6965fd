//! The `[render]` defaults a scene file may carry, in the vocabulary of the render strategy.

use serde::Deserialize;

/// How continuation directions are sampled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DirectionSampling {
    /// Uniform over the hemisphere (pdf 1/(2π) per sr).
    Uniform,
    /// Cosine-weighted (pdf cosθ/π per sr).
    Cosine,
    /// The BSDF's own importance sampling.
    #[default]
    Bsdf,
}

/// How direct light is estimated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DirectLighting {
    /// Only by hitting emitters with sampled directions.
    None,
    /// Only by sampling points on lights (area sampling).
    Light,
    /// Both, combined by the balance heuristic.
    #[default]
    MisBalance,
    /// Both, combined by the power heuristic (β = 2).
    MisPower,
}

/// How a light is chosen for next-event estimation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LightSelection {
    /// Each light with probability 1/N.
    Uniform,
    /// Each light with probability proportional to its power Φ.
    #[default]
    Power,
    /// Every light, one shadow ray each.
    All,
}

/// Which Russian-roulette policy ends paths.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RouletteChoice {
    /// No roulette: only the maximum depth ends paths.
    Off,
    /// Survival q = ρ, the surface albedo.
    #[default]
    Reflectance,
    /// Survival q = min(1, f·cos/pdf) of the sampled direction.
    SampledDirection,
    /// Survival q = min(1, max throughput component).
    Throughput,
}

/// How camera samples are placed in a pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PixelFilter {
    /// Uniform in the pixel square.
    #[default]
    Box,
    /// Tent-distributed over two pixels' width (filter importance sampling, as Mitsuba's `tent`).
    Tent,
}

/// Render settings a scene suggests; command-line flags override them. `None` leaves the
/// renderer's default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderDefaults {
    /// Samples per pixel.
    pub spp: Option<u32>,
    /// Maximum path segments (Mitsuba's convention: 1 shows emitters only, 2 adds direct light).
    pub max_depth: Option<u32>,
    /// Direction sampling.
    pub direction: Option<DirectionSampling>,
    /// Direct lighting.
    pub direct: Option<DirectLighting>,
    /// Light selection.
    pub light_select: Option<LightSelection>,
    /// Russian roulette.
    pub rr: Option<RouletteChoice>,
    /// First depth at which throughput roulette applies.
    pub rr_start_depth: Option<u32>,
    /// Pixel filter.
    pub pixel_filter: Option<PixelFilter>,
}
