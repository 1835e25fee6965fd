//! The strategy combinations the render tests sweep.

use radiant_render::Strategy;
use radiant_render::strategy::{DirectLighting, DirectionSampling, LightSelection, RouletteChoice};

/// Every direct-lighting choice.
pub const ALL_DIRECT: [DirectLighting; 4] = [
    DirectLighting::None,
    DirectLighting::Light,
    DirectLighting::MisBalance,
    DirectLighting::MisPower,
];

/// The direct-lighting choices that sample lights.
pub const LIGHT_SAMPLING_DIRECT: [DirectLighting; 3] = [
    DirectLighting::Light,
    DirectLighting::MisBalance,
    DirectLighting::MisPower,
];

/// Every direction × `directs` × light selection × roulette combination, other fields from `base`.
pub fn combinations(base: Strategy, directs: &[DirectLighting]) -> Vec<Strategy> {
    let mut out = Vec::new();
    for direction in [
        DirectionSampling::Uniform,
        DirectionSampling::Cosine,
        DirectionSampling::Bsdf,
    ] {
        for &direct in directs {
            for light_select in [
                LightSelection::Uniform,
                LightSelection::Power,
                LightSelection::All,
            ] {
                for rr in [
                    RouletteChoice::Off,
                    RouletteChoice::Reflectance,
                    RouletteChoice::SampledDirection,
                    RouletteChoice::Throughput,
                ] {
                    out.push(Strategy {
                        direction,
                        direct,
                        light_select,
                        rr,
                        ..base
                    });
                }
            }
        }
    }
    out
}
