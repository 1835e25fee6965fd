//! The flags that choose the estimator (`--integrator`, `--direction`, …), shared by `render`
//! and `study`, and the strategy's text form written to EXR metadata.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, ValueEnum};
use radiant_render::guiding::GuidingConfig;
use radiant_render::output::exr::RenderMetadata;
use radiant_render::strategy::{
    DirectLighting, DirectionSampling, Guiding, LightMeasure, LightSelection, Reconstruction,
    RouletteChoice, SamplerKind,
};
use radiant_render::{IntegratorKind, Strategy};
use std::path::Path;

/// The integrators `--integrator` accepts, by [`IntegratorKind::name`]. Without the flag a
/// render takes [`IntegratorKind::default`] (the wavefront), or a resumed file's integrator.
/// Adding an integrator to the command line is one entry here.
pub const INTEGRATORS: &[IntegratorKind] = &[
    IntegratorKind::Wavefront,
    IntegratorKind::Loop,
    IntegratorKind::RecursiveV0,
];

/// The integrator of [`IntegratorKind::name`] `name`, if the command line knows it.
pub fn integrator_named(name: &str) -> Option<IntegratorKind> {
    INTEGRATORS.iter().copied().find(|k| k.name() == name)
}

/// The `--integrator` value parser: one of the [`INTEGRATORS`] names.
fn integrator_parser() -> impl TypedValueParser<Value = IntegratorKind> {
    PossibleValuesParser::new(INTEGRATORS.iter().map(|k| k.name()))
        .map(|name| integrator_named(&name).expect("the parser accepts only these names"))
}

/// Strategy and integrator flags; each strategy flag overrides the scene's `[render]` value.
#[derive(Args, Clone)]
pub struct StrategyArgs {
    /// The integrator (default: wavefront, the fastest; with --resume, the file's).
    #[arg(long, value_parser = integrator_parser())]
    integrator: Option<IntegratorKind>,
    /// Direction sampling.
    #[arg(long, value_enum)]
    direction: Option<Direction>,
    /// Direct lighting.
    #[arg(long, value_enum)]
    direct: Option<Direct>,
    /// Light selection for next-event estimation.
    #[arg(long, value_enum)]
    light_select: Option<Select>,
    /// The measure a triangle light's point is sampled in: `area` (default: uniform over the
    /// triangle, cheapest per sample) or `solid-angle` (uniform in the solid angle of its
    /// triangle where that pays, by pbrt-v4's rule, else by area).
    #[arg(long, value_enum)]
    light_measure: Option<Measure>,
    /// Russian roulette.
    #[arg(long, value_enum)]
    rr: Option<Roulette>,
    /// Maximum path segments (1 = emitters only, 2 = plus direct light).
    #[arg(long)]
    max_depth: Option<u32>,
    /// Pixel reconstruction with the scene's filter: `splat` each sample into every pixel under
    /// the filter (default; Mitsuba's film) or `importance`-sample the filter (one pixel per
    /// sample; tent and box, a Gaussian is splatted).
    #[arg(long, value_enum)]
    reconstruction: Option<ReconstructionArg>,
    /// Path guiding: `off` (default) or `sd-tree` (Müller et al. 2017: an SD-tree trained in
    /// doubling iterations, 1, 2, 4, … spp, up to as many spp as the image, or half the
    /// `--time`; the image is the samples after training). Runs in the loop integrator.
    #[arg(long, value_enum)]
    guiding: Option<GuidingArg>,
    /// Where each path's uniform numbers come from: `sobol` (default: Owen-scrambled Sobol
    /// points, stratified over each pixel's samples in every 1D and 2D draw, lower error per
    /// sample where the image is smooth; the EXR's variance channels then overestimate it) or
    /// `independent` (the variance channels are the sample variance's estimate of the error).
    #[arg(long, value_enum)]
    sampler: Option<SamplerArg>,
    /// Cap on the guiding tree's nodes (8 bytes each in the tree, 16 in each of at most 4
    /// record sets per thread; default 4194304). Training stops, with a message, at the iteration that would pass it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(16..))]
    guiding_max_nodes: Option<u64>,
}

#[derive(Clone, Copy, ValueEnum)]
enum GuidingArg {
    Off,
    SdTree,
}

#[derive(Clone, Copy, ValueEnum)]
enum SamplerArg {
    Independent,
    Sobol,
}

#[derive(Clone, Copy, ValueEnum)]
enum ReconstructionArg {
    Splat,
    Importance,
}

#[derive(Clone, Copy, ValueEnum)]
enum Direction {
    Uniform,
    Cosine,
    Bsdf,
}

#[derive(Clone, Copy, ValueEnum)]
enum Direct {
    None,
    Light,
    MisBalance,
    MisPower,
}

#[derive(Clone, Copy, ValueEnum)]
enum Select {
    Uniform,
    Power,
    All,
}

#[derive(Clone, Copy, ValueEnum)]
enum Measure {
    Area,
    SolidAngle,
}

#[derive(Clone, Copy, ValueEnum)]
enum Roulette {
    Off,
    Reflectance,
    SampledDirection,
    Throughput,
}

impl StrategyArgs {
    /// The integrator named by `--integrator`, else the default (the wavefront).
    pub fn integrator(&self) -> IntegratorKind {
        self.integrator.unwrap_or_default()
    }

    /// The integrator that runs `strategy`: [`Self::integrator`], except that a guided
    /// strategy runs in the loop (the wavefront has no guided form; a note on stderr says so).
    pub fn integrator_for(&self, strategy: &Strategy) -> IntegratorKind {
        let asked = self.integrator();
        if strategy.guiding != Guiding::Off && asked == IntegratorKind::Wavefront {
            eprintln!(
                "radiant: note: --guiding sd-tree runs in the loop integrator (the wavefront \
                 has no guided form); rendering with --integrator loop"
            );
            return IntegratorKind::Loop;
        }
        asked
    }

    /// The guiding tree's configuration: the defaults with `--guiding-max-nodes`.
    pub fn guiding_config(&self) -> GuidingConfig {
        let d = GuidingConfig::default();
        GuidingConfig {
            max_nodes: self
                .guiding_max_nodes
                .map_or(d.max_nodes, |n| usize::try_from(n).unwrap_or(usize::MAX)),
            ..d
        }
    }

    /// These flags for a resume of `file`, whose metadata is `stored`: each flag not given takes
    /// the file's value (its integrator, and the choices its strategy text records), so a resume
    /// needs no flag repeated. A flag given that disagrees with the file is refused afterwards
    /// by [`crate::identity::check_resumable`], which compares the whole strategy text.
    pub fn resumed(&self, file: &Path, stored: &RenderMetadata) -> Result<Self, String> {
        let unreadable = || {
            format!(
                "{}: cannot read the integrator {:?} and strategy {:?} it records",
                file.display(),
                stored.integrator,
                stored.strategy
            )
        };
        let integrator = match self.integrator {
            Some(k) => k,
            None => integrator_named(&stored.integrator).ok_or_else(unreadable)?,
        };
        // `strategy_text`: the label's words (snake case of the same variant names the flags'
        // values spell in kebab case), then `;max_depth=N;...`.
        let mut parts = stored.strategy.split(';');
        let words: Vec<String> = parts
            .next()
            .unwrap_or_default()
            .split('+')
            .map(|w| w.replace('_', "-"))
            .collect();
        if words.iter().any(|w| w == "sd-tree") {
            return Err(format!(
                "{} is a guided render (strategy {:?}) and cannot be resumed: its SD-tree is not \
                 stored; render again with more samples instead",
                file.display(),
                stored.strategy
            ));
        }
        let rest: Vec<&str> = parts.collect();
        let max_depth = rest
            .iter()
            .find_map(|p| p.strip_prefix("max_depth="))
            .and_then(|n| n.parse().ok());
        // `strategy_text` appends `reconstruction=Importance` only for filter importance sampling.
        let reconstruction = if rest.contains(&"reconstruction=Importance") {
            ReconstructionArg::Importance
        } else {
            ReconstructionArg::Splat
        };
        // ... and `light_measure=SolidAngle` only for solid-angle sampling of triangle lights.
        let light_measure = if rest.contains(&"light_measure=SolidAngle") {
            Measure::SolidAngle
        } else {
            Measure::Area
        };
        // ... and `sampler=Sobol` only for Sobol points.
        let sampler = if rest.contains(&"sampler=Sobol") {
            SamplerArg::Sobol
        } else {
            SamplerArg::Independent
        };
        let [direction, direct, select, rr] = words.as_slice() else {
            return Err(unreadable());
        };
        let (Some(direction), Some(direct), Some(select), Some(rr), Some(max_depth)) = (
            parse_value(direction),
            parse_value(direct),
            parse_value(select),
            parse_value(rr),
            max_depth,
        ) else {
            return Err(unreadable());
        };
        // recursive-v0 implies its direction and direct lighting and takes no flag for them.
        let implied = integrator == IntegratorKind::RecursiveV0;
        Ok(Self {
            integrator: Some(integrator),
            direction: self.direction.or((!implied).then_some(direction)),
            direct: self.direct.or((!implied).then_some(direct)),
            light_select: self.light_select.or((!implied).then_some(select)),
            light_measure: self.light_measure.or((!implied).then_some(light_measure)),
            rr: self.rr.or(Some(rr)),
            max_depth: self.max_depth.or(Some(max_depth)),
            reconstruction: self.reconstruction.or(Some(reconstruction)),
            guiding: self.guiding,
            sampler: self.sampler.or(Some(sampler)),
            guiding_max_nodes: self.guiding_max_nodes,
        })
    }

    /// The strategy: the scene's `[render]` defaults, overridden by the flags given, as the
    /// integrator runs it. `recursive-v0` refuses the flags it would ignore.
    pub fn strategy(
        &self,
        scene_defaults: &radiant_scene::RenderDefaults,
    ) -> Result<Strategy, String> {
        if self.integrator() == IntegratorKind::RecursiveV0 {
            let ignored: Vec<&str> = [
                ("--direction", self.direction.is_some()),
                ("--direct", self.direct.is_some()),
                ("--light-select", self.light_select.is_some()),
                ("--light-measure", self.light_measure.is_some()),
                (
                    "--guiding sd-tree",
                    matches!(self.guiding, Some(GuidingArg::SdTree)),
                ),
            ]
            .into_iter()
            .filter_map(|(flag, given)| given.then_some(flag))
            .collect();
            if !ignored.is_empty() {
                return Err(format!(
                    "--integrator recursive-v0 samples uniform directions without light sampling \
                     and does not take {}",
                    ignored.join(", ")
                ));
            }
        }
        let mut s = Strategy::from_scene(scene_defaults);
        if let Some(d) = self.direction {
            s.direction = match d {
                Direction::Uniform => DirectionSampling::Uniform,
                Direction::Cosine => DirectionSampling::Cosine,
                Direction::Bsdf => DirectionSampling::Bsdf,
            };
        }
        if let Some(d) = self.direct {
            s.direct = match d {
                Direct::None => DirectLighting::None,
                Direct::Light => DirectLighting::Light,
                Direct::MisBalance => DirectLighting::MisBalance,
                Direct::MisPower => DirectLighting::MisPower,
            };
        }
        if let Some(l) = self.light_select {
            s.light_select = match l {
                Select::Uniform => LightSelection::Uniform,
                Select::Power => LightSelection::Power,
                Select::All => LightSelection::All,
            };
        }
        if let Some(m) = self.light_measure {
            s.light_measure = match m {
                Measure::Area => LightMeasure::Area,
                Measure::SolidAngle => LightMeasure::SolidAngle,
            };
        }
        if let Some(r) = self.rr {
            s.rr = match r {
                Roulette::Off => RouletteChoice::Off,
                Roulette::Reflectance => RouletteChoice::Reflectance,
                Roulette::SampledDirection => RouletteChoice::SampledDirection,
                Roulette::Throughput => RouletteChoice::Throughput,
            };
        }
        if let Some(d) = self.max_depth {
            s.max_depth = d;
        }
        if let Some(r) = self.reconstruction {
            s.reconstruction = match r {
                ReconstructionArg::Splat => Reconstruction::Splat,
                ReconstructionArg::Importance => Reconstruction::Importance,
            };
        }
        if let Some(g) = self.guiding {
            s.guiding = match g {
                GuidingArg::Off => Guiding::Off,
                GuidingArg::SdTree => Guiding::SdTree,
            };
        }
        if let Some(k) = self.sampler {
            s.sampler = match k {
                SamplerArg::Independent => SamplerKind::Independent,
                SamplerArg::Sobol => SamplerKind::Sobol,
            };
        }
        Ok(match self.integrator() {
            IntegratorKind::RecursiveV0 => {
                radiant_render::integrators::recursive_v0::strategy_run(&s)
            }
            IntegratorKind::Loop | IntegratorKind::Wavefront => s,
        })
    }
}

/// The flag value `word` names (a value as `--help` lists it).
fn parse_value<T: ValueEnum>(word: &str) -> Option<T> {
    T::from_str(word, false).ok()
}

/// Every choice of the strategy as text, e.g.
/// `bsdf+mis_balance+power+reflectance;max_depth=64;rr_start_depth=5;pixel_filter=Box`, with
/// `;reconstruction=Importance` appended when the film filter is not the pixel filter itself
/// (filter importance sampling of a tent), `;light_measure=SolidAngle` when triangle lights are
/// sampled by solid angle where it pays, `;sampler=Sobol` for Sobol points, `;hide_emitters=true`
/// when camera rays do not see emitters (a scene setting: a resumed render takes it from its
/// scene), and `+sd_tree` after
/// the label words when guided: two
/// renders may be resumed or merged only if these agree.
pub fn strategy_text(s: &Strategy) -> String {
    let mut text = format!(
        "{};max_depth={};rr_start_depth={};pixel_filter={:?}",
        s.label(),
        s.max_depth,
        s.rr_start_depth,
        s.pixel_filter
    );
    if s.film_filter() != s.pixel_filter {
        text.push_str(";reconstruction=Importance");
    }
    if s.light_measure == LightMeasure::SolidAngle {
        text.push_str(";light_measure=SolidAngle");
    }
    if s.sampler == SamplerKind::Sobol {
        text.push_str(";sampler=Sobol");
    }
    if s.hide_emitters {
        text.push_str(";hide_emitters=true");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_strategy_text_tells_apart_what_the_label_does_not() {
        let a = Strategy::default();
        let b = Strategy { max_depth: 3, ..a };
        assert_eq!(a.label(), b.label());
        assert_ne!(strategy_text(&a), strategy_text(&b));
        let c = Strategy {
            light_measure: LightMeasure::SolidAngle,
            ..a
        };
        assert_eq!(a.label(), c.label());
        assert_ne!(strategy_text(&a), strategy_text(&c));
        let d = Strategy {
            sampler: SamplerKind::Independent,
            ..a
        };
        assert_ne!(strategy_text(&a), strategy_text(&d));
        let e = Strategy {
            hide_emitters: true,
            ..a
        };
        assert_ne!(strategy_text(&a), strategy_text(&e));
    }
}
