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
    /// Only by sampling points on lights (in the measure of [`LightMeasure`]).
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

/// The measure in which next-event estimation samples the point on a triangle light's picked
/// triangle (the triangle itself is picked by area within its light either way).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LightMeasure {
    /// Uniform by area on the triangle: density 1/A_t per unit area, d²/(A_t·|cosθ_light|) per
    /// steradian at the shading point. The default: on the Cornell box solid-angle sampling
    /// cut relMSE per sample by 3% at 1.75× the cost per path (0.48× the efficiency).
    #[default]
    Area,
    /// Uniform in the solid angle Ω the triangle subtends at the shading point (Arvo 1995,
    /// density 1/Ω per steradian) where that pays by pbrt-v4's rule (Ω within
    /// [3·10⁻⁴, 6.22] sr, `radiant_sampling::warp::prefers_solid_angle`), by area elsewhere.
    SolidAngle,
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

/// The pixel reconstruction filter (Mitsuba 3's `box`, `tent`, `gaussian`, `mitchell`,
/// `catmullrom`, `lanczos`); its parameters are [`RenderDefaults::filter_radius`],
/// [`RenderDefaults::filter_stddev`], [`RenderDefaults::filter_b`] and
/// [`RenderDefaults::filter_c`], or [`RenderDefaults::filter_lobes`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PixelFilter {
    /// Weight 1 over the pixel square.
    #[default]
    Box,
    /// The separable tent 1 − |t|/radius.
    Tent,
    /// Mitsuba's windowed Gaussian, cut off at 4σ.
    Gaussian,
    /// The Mitchell–Netravali cubic of radius 2 (B = C = ⅓ by default).
    Mitchell,
    /// The Catmull–Rom spline (the cubic with B = 0, C = ½).
    #[serde(rename = "catmullrom")]
    CatmullRom,
    /// The Lanczos-windowed sinc (3 lobes by default).
    Lanczos,
}

/// How the film reconstructs pixels from samples with the filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reconstruction {
    /// Each sample, uniform in its pixel, is splatted into every pixel under the filter with the
    /// filter's weight; each pixel is normalised by its weight sum (Mitsuba 3's film).
    #[default]
    Splat,
    /// Filter importance sampling: each sample drawn from the filter's density about its pixel
    /// centre, weight 1 to that pixel alone (tent and box; a Gaussian is splatted).
    Importance,
}

/// Path guiding (Müller, Gross and Novák 2017, "Practical Path Guiding"): off, or an SD-tree
/// trained in doubling iterations before the image's samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Guiding {
    /// No guiding: directions from the direction strategy alone.
    #[default]
    Off,
    /// Directions from the one-sample mixture of the trained SD-tree's quadtree and the
    /// direction strategy, half each.
    SdTree,
}

/// Where a path's uniform numbers come from (`radiant_sampling::sampler`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SamplerKind {
    /// Independent uniform numbers (xoshiro256++): the per-pixel variance channels estimate the
    /// error of the mean exactly as the sample variance does.
    Independent,
    /// Owen-scrambled Sobol points, padded per request (Burley 2020): each 1D and 2D draw is
    /// stratified over a pixel's samples, which lowers the error per sample where the
    /// integrand is smooth; the variance channels then overestimate the error. The default.
    #[default]
    Sobol,
}

/// The widest filter support accepted (pixels), the renderer's `MAX_FILTER_RADIUS`.
pub const MAX_FILTER_RADIUS: f32 = 16.0;

/// Render settings a scene suggests; command-line flags override them. `None` leaves the
/// renderer's default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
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
    /// The measure triangle lights' points are sampled in.
    pub light_measure: Option<LightMeasure>,
    /// Russian roulette.
    pub rr: Option<RouletteChoice>,
    /// First depth at which throughput roulette applies.
    pub rr_start_depth: Option<u32>,
    /// Pixel filter.
    pub pixel_filter: Option<PixelFilter>,
    /// The tent's support radius in pixels (default 1, Mitsuba's `radius`).
    pub filter_radius: Option<f32>,
    /// The Gaussian's σ in pixels (default 0.5, Mitsuba's `stddev`; support 4σ).
    pub filter_stddev: Option<f32>,
    /// The Mitchell filter's B (default ⅓, Mitsuba's `B`).
    pub filter_b: Option<f32>,
    /// The Mitchell filter's C (default ⅓, Mitsuba's `C`).
    pub filter_c: Option<f32>,
    /// The Lanczos filter's lobes, its support radius in pixels (default 3, Mitsuba's `lobes`).
    pub filter_lobes: Option<u32>,
    /// Splatting (default) or filter importance sampling.
    pub reconstruction: Option<Reconstruction>,
    /// Path guiding (`"off"` or `"sd-tree"`).
    pub guiding: Option<Guiding>,
    /// The sampler (`"independent"` or `"sobol"`).
    pub sampler: Option<SamplerKind>,
    /// Mitsuba's `hide_emitters` (default false): camera rays pass through emitting shapes to
    /// what lies behind them and see no background; the light the emitters cast is unchanged.
    pub hide_emitters: Option<bool>,
}

impl RenderDefaults {
    /// Checks the filter parameters: each finite and positive with a support of at most
    /// [`MAX_FILTER_RADIUS`] pixels. The error names the key and says what is wrong.
    pub fn check_filter(&self) -> Result<(), (&'static str, String)> {
        for (key, value, support) in [
            ("filter_radius", self.filter_radius, 1.0),
            ("filter_stddev", self.filter_stddev, 4.0),
        ] {
            if let Some(v) = value
                && !(v.is_finite() && v > 0.0 && v * support <= MAX_FILTER_RADIUS)
            {
                return Err((
                    key,
                    format!(
                        "must be a positive number with a support of at most \
                         {MAX_FILTER_RADIUS} pixels, got {v}"
                    ),
                ));
            }
        }
        for (key, value) in [("filter_b", self.filter_b), ("filter_c", self.filter_c)] {
            if let Some(v) = value
                && !v.is_finite()
            {
                return Err((key, format!("must be a finite number, got {v}")));
            }
        }
        if let Some(lobes) = self.filter_lobes
            && !(1..=MAX_FILTER_RADIUS as u32).contains(&lobes)
        {
            return Err((
                "filter_lobes",
                format!("must be 1 to {MAX_FILTER_RADIUS} lobes, got {lobes}"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_parameters_are_checked_by_key() {
        let parsed: RenderDefaults = toml::from_str(
            "pixel_filter = \"gaussian\"\nfilter_stddev = 0.7\nreconstruction = \"importance\"",
        )
        .unwrap();
        assert_eq!(parsed.pixel_filter, Some(PixelFilter::Gaussian));
        assert_eq!(parsed.reconstruction, Some(Reconstruction::Importance));
        assert_eq!(parsed.check_filter(), Ok(()));
        for (text, key) in [
            ("filter_radius = 0.0", "filter_radius"),
            ("filter_radius = -2.0", "filter_radius"),
            ("filter_radius = 17.0", "filter_radius"),
            ("filter_radius = nan", "filter_radius"),
            ("filter_stddev = 4.5", "filter_stddev"),
            ("filter_stddev = inf", "filter_stddev"),
        ] {
            let parsed: RenderDefaults = toml::from_str(text).unwrap();
            let (k, message) = parsed.check_filter().unwrap_err();
            assert_eq!(k, key, "{text}");
            assert!(message.contains("positive"), "{text}: {message}");
        }
        for (text, key) in [
            ("filter_b = nan", "filter_b"),
            ("filter_c = -inf", "filter_c"),
            ("filter_lobes = 0", "filter_lobes"),
            ("filter_lobes = 17", "filter_lobes"),
        ] {
            let parsed: RenderDefaults = toml::from_str(text).unwrap();
            assert_eq!(parsed.check_filter().unwrap_err().0, key, "{text}");
        }
        let parsed: RenderDefaults =
            toml::from_str("pixel_filter = \"catmullrom\"\nfilter_lobes = 16").unwrap();
        assert_eq!(parsed.pixel_filter, Some(PixelFilter::CatmullRom));
        assert_eq!(parsed.check_filter(), Ok(()));
        assert!(toml::from_str::<RenderDefaults>("reconstruction = \"blur\"").is_err());
    }
}

#[cfg(test)]
mod guiding_tests {
    use super::*;

    #[test]
    fn the_guiding_key_takes_off_or_sd_tree() {
        let on: RenderDefaults = toml::from_str("guiding = \"sd-tree\"").unwrap();
        assert_eq!(on.guiding, Some(Guiding::SdTree));
        let off: RenderDefaults = toml::from_str("guiding = \"off\"").unwrap();
        assert_eq!(off.guiding, Some(Guiding::Off));
        assert_eq!(RenderDefaults::default().guiding, None);
        assert!(toml::from_str::<RenderDefaults>("guiding = \"sd_tree\"").is_err());
    }

    #[test]
    fn the_hide_emitters_key_takes_a_boolean() {
        let on: RenderDefaults = toml::from_str("hide_emitters = true").unwrap();
        assert_eq!(on.hide_emitters, Some(true));
        assert_eq!(RenderDefaults::default().hide_emitters, None);
        assert!(toml::from_str::<RenderDefaults>("hide_emitters = 1").is_err());
    }
}
