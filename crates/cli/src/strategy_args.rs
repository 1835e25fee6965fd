//! The flags that choose the estimator (`--integrator`, `--direction`, …), shared by `render`
//! and `study`, and the strategy's text form written to EXR metadata.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, ValueEnum};
use radiant_render::strategy::{DirectLighting, DirectionSampling, LightSelection, RouletteChoice};
use radiant_render::{IntegratorKind, Strategy};

/// The integrators `--integrator` accepts, by [`IntegratorKind::name`]; the first is the
/// default. Adding an integrator to the command line is one entry here.
pub const INTEGRATORS: &[IntegratorKind] = &[
    IntegratorKind::Loop,
    IntegratorKind::Wavefront,
    IntegratorKind::RecursiveV0,
];

/// The `--integrator` value parser: one of the [`INTEGRATORS`] names.
fn integrator_parser() -> impl TypedValueParser<Value = IntegratorKind> {
    PossibleValuesParser::new(INTEGRATORS.iter().map(|k| k.name())).map(|name| {
        *INTEGRATORS
            .iter()
            .find(|k| k.name() == name)
            .expect("the parser accepts only these names")
    })
}

/// Strategy and integrator flags; each strategy flag overrides the scene's `[render]` value.
#[derive(Args, Clone)]
pub struct StrategyArgs {
    /// The integrator.
    #[arg(long, value_parser = integrator_parser(), default_value = INTEGRATORS[0].name())]
    pub integrator: IntegratorKind,
    /// Direction sampling.
    #[arg(long, value_enum)]
    direction: Option<Direction>,
    /// Direct lighting.
    #[arg(long, value_enum)]
    direct: Option<Direct>,
    /// Light selection for next-event estimation.
    #[arg(long, value_enum)]
    light_select: Option<Select>,
    /// Russian roulette.
    #[arg(long, value_enum)]
    rr: Option<Roulette>,
    /// Maximum path segments (1 = emitters only, 2 = plus direct light).
    #[arg(long)]
    max_depth: Option<u32>,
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
enum Roulette {
    Off,
    Reflectance,
    SampledDirection,
    Throughput,
}

impl StrategyArgs {
    /// The strategy: the scene's `[render]` defaults, overridden by the flags given.
    pub fn strategy(&self, scene_defaults: &radiant_scene::RenderDefaults) -> Strategy {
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
        s
    }
}

/// Every choice of the strategy as text, e.g.
/// `bsdf+mis_balance+power+reflectance;max_depth=64;rr_start_depth=5;pixel_filter=Box`: two
/// renders may be resumed or merged only if these agree.
pub fn strategy_text(s: &Strategy) -> String {
    format!(
        "{};max_depth={};rr_start_depth={};pixel_filter={:?}",
        s.label(),
        s.max_depth,
        s.rr_start_depth,
        s.pixel_filter
    )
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
    }
}
