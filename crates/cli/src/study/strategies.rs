//! The strategies `radiant study` compares, by name.

use radiant_render::Strategy;
use radiant_render::strategy::{
    DirectLighting, DirectionSampling, Guiding, LightMeasure, SamplerKind,
};

/// A named strategy of `radiant study`: a base strategy with direction sampling, direct
/// lighting and guiding set, and the light measure if the name says it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NamedStrategy {
    /// The name used on the command line and in reports.
    pub name: &'static str,
    /// Continuation directions.
    pub direction: DirectionSampling,
    /// Direct light.
    pub direct: DirectLighting,
    /// The measure triangle lights are sampled in (`None`: the base strategy's).
    pub light_measure: Option<LightMeasure>,
    /// Path guiding.
    pub guiding: Guiding,
    /// The sampler (`None`: the base strategy's).
    pub sampler: Option<SamplerKind>,
}

/// The strategies `radiant study --strategies` knows; `all` selects every one, the default
/// the first four.
pub const NAMED_STRATEGIES: [NamedStrategy; 13] = [
    NamedStrategy {
        name: "mis-balance",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisBalance,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "mis-power",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisPower,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "bsdf-only",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::None,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "light-only",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::Light,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "cosine-mis",
        direction: DirectionSampling::Cosine,
        direct: DirectLighting::MisBalance,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "uniform-mis",
        direction: DirectionSampling::Uniform,
        direct: DirectLighting::MisBalance,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "mis-area",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisBalance,
        light_measure: Some(LightMeasure::Area),
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "mis-solid-angle",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisBalance,
        light_measure: Some(LightMeasure::SolidAngle),
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "light-area",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::Light,
        light_measure: Some(LightMeasure::Area),
        guiding: Guiding::Off,
        sampler: None,
    },
    NamedStrategy {
        name: "light-solid-angle",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::Light,
        light_measure: Some(LightMeasure::SolidAngle),
        guiding: Guiding::Off,
        sampler: None,
    },
    // MIS with independent numbers, and with Owen-scrambled Sobol points (stratified per
    // pixel in every draw).
    NamedStrategy {
        name: "mis-independent",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisBalance,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: Some(SamplerKind::Independent),
    },
    NamedStrategy {
        name: "mis-sobol",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisBalance,
        light_measure: None,
        guiding: Guiding::Off,
        sampler: Some(SamplerKind::Sobol),
    },
    // MIS with the BSDF side guided by an SD-tree (Müller et al. 2017); its training time
    // counts in its equal-time budget.
    NamedStrategy {
        name: "guided-mis",
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisBalance,
        light_measure: None,
        guiding: Guiding::SdTree,
        sampler: None,
    },
];

impl NamedStrategy {
    /// This strategy over `base` (the scene's defaults and the flags).
    pub fn apply(&self, base: Strategy) -> Strategy {
        Strategy {
            direction: self.direction,
            direct: self.direct,
            light_measure: self.light_measure.unwrap_or(base.light_measure),
            guiding: self.guiding,
            sampler: self.sampler.unwrap_or(base.sampler),
            ..base
        }
    }
}

/// Parses `--strategies`: `all`, or a comma-separated list of [`NAMED_STRATEGIES`] names.
pub fn parse_strategy_list(list: &str) -> Result<Vec<NamedStrategy>, String> {
    if list.trim() == "all" {
        return Ok(NAMED_STRATEGIES.to_vec());
    }
    let mut out: Vec<NamedStrategy> = Vec::new();
    for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        let Some(s) = NAMED_STRATEGIES.iter().find(|s| s.name == name) else {
            let known: Vec<&str> = NAMED_STRATEGIES.iter().map(|s| s.name).collect();
            return Err(format!(
                "unknown strategy {name:?} in --strategies (known: {}, or all)",
                known.join(", ")
            ));
        };
        if !out.contains(s) {
            out.push(*s);
        }
    }
    if out.is_empty() {
        return Err("--strategies names no strategy".to_owned());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strategy_lists_parse_and_refuse_unknown_names() {
        assert_eq!(
            parse_strategy_list("all").unwrap().len(),
            NAMED_STRATEGIES.len()
        );
        let two = parse_strategy_list("bsdf-only, mis-balance,bsdf-only").unwrap();
        assert_eq!(
            two.iter().map(|s| s.name).collect::<Vec<_>>(),
            ["bsdf-only", "mis-balance"]
        );
        assert!(
            parse_strategy_list("mis,nope")
                .unwrap_err()
                .contains("\"mis\"")
        );
        assert!(parse_strategy_list(" , ").is_err());
    }
}
