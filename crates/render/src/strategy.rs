//! One value that describes how a render estimates light transport.

#[cfg(feature = "fault-injection")]
pub use crate::fault_kind::Fault;
pub use crate::pixel_filter::{PixelFilter, Placement, Reconstruction};
use radiant_sampling::roulette::RoulettePolicy;
use radiant_sampling::sampler::PathSampler;
use radiant_scene::RenderDefaults;
use radiant_scene::render_defaults as scene_file;
pub use radiant_scene::render_defaults::{
    DirectLighting, DirectionSampling, Guiding, LightMeasure, LightSelection, RouletteChoice,
    SamplerKind,
};

/// How paths are sampled. Every combination is an unbiased estimator of the same image, except
/// that delta lights (point, spot, directional) are reached only by next-event estimation:
/// with `direct` = `None` they cast no light.
///
/// `max_depth` counts path segments as Mitsuba 3 does: 1 shows only emitters seen directly,
/// 2 adds direct light, and so on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Strategy {
    /// How continuation directions are chosen.
    pub direction: DirectionSampling,
    /// How direct light is estimated.
    pub direct: DirectLighting,
    /// How a light is chosen for next-event estimation.
    pub light_select: LightSelection,
    /// The measure a triangle light's point is sampled in: by area (the default), or by the
    /// solid angle its triangle subtends where that pays.
    pub light_measure: LightMeasure,
    /// Which Russian-roulette policy ends paths.
    pub rr: RouletteChoice,
    /// First depth (segments traced) at which `Throughput` roulette applies.
    pub rr_start_depth: u32,
    /// Maximum path segments.
    pub max_depth: u32,
    /// The pixel reconstruction filter.
    pub pixel_filter: PixelFilter,
    /// How the film reconstructs pixels with it: splatting or filter importance sampling.
    pub reconstruction: Reconstruction,
    /// Path guiding: with [`Guiding::SdTree`] a render first trains an SD-tree
    /// ([`crate::guiding`]) and the loop integrator samples directions from its mixture with
    /// `direction` ([`crate::shading::guided`]).
    pub guiding: Guiding,
    /// Where each path's uniform numbers come from ([`Strategy::path_sampler`]).
    pub sampler: SamplerKind,
    /// Mitsuba's `hide_emitters`: camera rays pass through emitting shapes to what lies behind
    /// them ([`crate::shading::hidden`]) and see no background where they leave the scene; the
    /// light the emitters cast, and emission seen after a bounce, are unchanged.
    pub hide_emitters: bool,
    /// A deliberate fault, for negative-control tests only; `Fault::None` otherwise. Only with
    /// the feature `fault-injection` (the test package's): shipped builds have no faults.
    #[cfg(feature = "fault-injection")]
    pub fault: Fault,
}

impl Default for Strategy {
    /// BSDF sampling, MIS with the balance heuristic, lights by power, triangle lights by area,
    /// reflectance roulette, Owen-scrambled Sobol numbers (less error at equal time than
    /// independent ones on the three Bitterli scenes measured, docs/benchmarks.md);
    /// Mitsuba's rr_depth 5 and a max depth of 64 segments.
    fn default() -> Self {
        Self {
            direction: DirectionSampling::Bsdf,
            direct: DirectLighting::MisBalance,
            light_select: LightSelection::Power,
            light_measure: LightMeasure::Area,
            rr: RouletteChoice::Reflectance,
            rr_start_depth: 5,
            max_depth: 64,
            pixel_filter: PixelFilter::Box,
            reconstruction: Reconstruction::Splat,
            guiding: Guiding::Off,
            sampler: SamplerKind::Sobol,
            hide_emitters: false,
            #[cfg(feature = "fault-injection")]
            fault: Fault::None,
        }
    }
}

impl Strategy {
    /// The default strategy with a scene's `[render]` suggestions applied.
    pub fn from_scene(defaults: &RenderDefaults) -> Self {
        let d = Self::default();
        Self {
            direction: defaults.direction.unwrap_or(d.direction),
            direct: defaults.direct.unwrap_or(d.direct),
            light_select: defaults.light_select.unwrap_or(d.light_select),
            light_measure: defaults.light_measure.unwrap_or(d.light_measure),
            rr: defaults.rr.unwrap_or(d.rr),
            rr_start_depth: defaults.rr_start_depth.unwrap_or(d.rr_start_depth),
            max_depth: defaults.max_depth.unwrap_or(d.max_depth),
            pixel_filter: match defaults.pixel_filter {
                None => d.pixel_filter,
                Some(scene_file::PixelFilter::Box) => PixelFilter::Box,
                Some(scene_file::PixelFilter::Tent) => PixelFilter::Tent {
                    radius: defaults.filter_radius.unwrap_or(1.0),
                },
                Some(scene_file::PixelFilter::Gaussian) => PixelFilter::Gaussian {
                    stddev: defaults.filter_stddev.unwrap_or(0.5),
                },
                Some(scene_file::PixelFilter::Mitchell) => PixelFilter::Mitchell {
                    b: defaults.filter_b.unwrap_or(1.0 / 3.0),
                    c: defaults.filter_c.unwrap_or(1.0 / 3.0),
                },
                Some(scene_file::PixelFilter::CatmullRom) => PixelFilter::CatmullRom,
                Some(scene_file::PixelFilter::Lanczos) => PixelFilter::Lanczos {
                    lobes: defaults.filter_lobes.unwrap_or(3),
                },
            },
            reconstruction: match defaults.reconstruction {
                None => d.reconstruction,
                Some(scene_file::Reconstruction::Splat) => Reconstruction::Splat,
                Some(scene_file::Reconstruction::Importance) => Reconstruction::Importance,
            },
            guiding: defaults.guiding.unwrap_or(d.guiding),
            sampler: defaults.sampler.unwrap_or(d.sampler),
            hide_emitters: defaults.hide_emitters.unwrap_or(d.hide_emitters),
            #[cfg(feature = "fault-injection")]
            fault: Fault::None,
        }
    }

    /// The stream of sample `sample_index` of pixel `pixel` (a linear index) under `seed`: the
    /// one source of every path's numbers, the camera's film position first (the splatter
    /// recomputes it from here).
    #[inline]
    pub fn path_sampler(&self, pixel: u64, sample_index: u64, seed: u64) -> PathSampler {
        PathSampler::new(
            self.sampler == SamplerKind::Sobol,
            pixel,
            sample_index,
            seed,
        )
    }

    /// Where the camera places a sample about its pixel: the tent's density under filter
    /// importance sampling, uniform in the pixel otherwise (box, or any splatted filter). The
    /// Gaussian has no importance sampler: under [`Reconstruction::Importance`] it is splatted
    /// ([`Strategy::film_filter`]), which estimates the same image.
    pub fn placement(&self) -> Placement {
        match (self.reconstruction, self.pixel_filter) {
            (Reconstruction::Importance, PixelFilter::Tent { radius }) => Placement::Tent(radius),
            _ => Placement::Uniform,
        }
    }

    /// The filter the film weights samples with: the box (weight 1 to the sample's own pixel)
    /// under filter importance sampling of a tent, the pixel filter otherwise.
    pub fn film_filter(&self) -> PixelFilter {
        match self.placement() {
            Placement::Tent(_) => PixelFilter::Box,
            Placement::Uniform => self.pixel_filter,
        }
    }

    /// Whether a path at `depth` (segments traced, 1 for the camera ray) adds the background
    /// it misses into: not the camera ray's under `hide_emitters`.
    #[inline(always)]
    pub fn sees_emission(&self, depth: u32) -> bool {
        !(self.hide_emitters && depth == 1)
    }

    /// The roulette policy of `rr`.
    pub fn roulette(&self) -> RoulettePolicy {
        match self.rr {
            RouletteChoice::Off => RoulettePolicy::Off,
            RouletteChoice::Reflectance => RoulettePolicy::Reflectance,
            RouletteChoice::SampledDirection => RoulettePolicy::SampledDirection,
            RouletteChoice::Throughput => RoulettePolicy::Throughput {
                start_depth: self.rr_start_depth,
            },
        }
    }

    /// A short label such as `bsdf+mis_balance+power+reflectance`, for reports; `+sd_tree`
    /// is appended when guiding is on (labels of unguided strategies are unchanged).
    pub fn label(&self) -> String {
        let guided = match self.guiding {
            Guiding::Off => String::new(),
            g => format!("+{}", word(&g)),
        };
        format!(
            "{}+{}+{}+{}{guided}",
            word(&self.direction),
            word(&self.direct),
            word(&self.light_select),
            word(&self.rr)
        )
    }
}

/// The snake-case word of a strategy enum, from its Debug name.
fn word(value: &impl std::fmt::Debug) -> String {
    let name = format!("{value:?}");
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(c.to_ascii_lowercase());
    }
    out
}
