//! The lecture's recursive estimator "v0": L(x, ωo) = Le + 2π · f · cos θi · L(x', −ωi), with ωi
//! uniform on the hemisphere (pdf 1/(2π)) and a maximum depth; no light sampling, no MIS.
//!
//! It honours the strategy's Russian roulette (q = 1 with `off`), so it stays unbiased with the
//! same termination choices as the loop; delta materials are followed by their BSDF sample (the
//! only direction they reflect into).

use crate::shading::bsdf_dispatch;
use crate::shading::continuation::spawn_ray;
use crate::shading::direction::sample_direction;
use crate::shading::hidden::{is_hidden, past_hidden_emitters};
use crate::shading::light_sampling::escaped_radiance;
use crate::shading::sphere_surface::sphere_surface_hit;
use crate::shading::surface::SurfaceHit;
use crate::shading::surface::{emitted, surface_hit};
use crate::shading::triangle_table::TriangleTable;
use crate::strategy::{DirectLighting, DirectionSampling, Strategy};
use glam::Vec3;
use radiant_geometry::Ray;
use radiant_sampling::roulette::{RouletteInput, survives};
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;

/// The strategy this estimator runs when asked for `strategy`: uniform hemisphere directions and
/// no direct-light estimate (so light selection is unused), no guiding; roulette, depth and pixel filter
/// as given. Outputs record this, not what was asked for.
pub fn strategy_run(strategy: &Strategy) -> Strategy {
    Strategy {
        direction: DirectionSampling::Uniform,
        direct: DirectLighting::None,
        guiding: crate::strategy::Guiding::Off,
        ..*strategy
    }
}

/// The radiance arriving along `ray`, by the recursive form (`depth` segments traced so far,
/// throughput `beta` for the roulette policy).
pub fn radiance(scene: &Scene, strategy: &Strategy, ray: Ray, sampler: &mut impl Sampler) -> Vec3 {
    li(scene, strategy, ray, 1, Vec3::ONE, sampler)
}

fn li(
    scene: &Scene,
    strategy: &Strategy,
    ray: Ray,
    depth: u32,
    beta: Vec3,
    sampler: &mut impl Sampler,
) -> Vec3 {
    crate::control::count_rays(1);
    let Some(hit) = scene.intersect(&ray) else {
        // Without light sampling every escaped ray counts in full (as after a delta choice).
        let le = escaped_radiance(scene, strategy, depth, ray.direction, 1.0, true);
        return le.unwrap_or(Vec3::ZERO);
    };
    let s = match hit.sphere() {
        None => surface_hit(scene, ray.direction, &hit),
        Some(k) => sphere_surface_hit(scene, ray.origin, ray.direction, k, &hit),
    };
    if is_hidden(strategy, depth, &s) {
        let behind = past_hidden_emitters(scene, &mut TriangleTable::default(), ray.direction, &s);
        return match behind {
            Some(s) => shade(scene, strategy, &s, depth, beta, sampler),
            None => Vec3::ZERO,
        };
    }
    shade(scene, strategy, &s, depth, beta, sampler)
}

/// The estimate at the surface `s` a ray at `depth` found: Le plus the reflected estimate.
fn shade(
    scene: &Scene,
    strategy: &Strategy,
    s: &SurfaceHit,
    depth: u32,
    beta: Vec3,
    sampler: &mut impl Sampler,
) -> Vec3 {
    let le = emitted(scene, s);
    if depth >= strategy.max_depth || !s.reflects {
        return le;
    }
    let u = sampler.next_2d();
    let u_lobe = bsdf_dispatch::lobe_uniform(s.material, sampler);
    let Some(bs) = sample_direction(
        DirectionSampling::Uniform,
        &scene.materials,
        s.material,
        s.wo_local,
        u,
        u_lobe,
    ) else {
        return le;
    };
    let Some(next) = spawn_ray(s, bs.wi) else {
        return le;
    };
    let weight = s.perturbed_value(bs.weight, bs.wi);
    if weight == Vec3::ZERO {
        return le;
    }
    let input = RouletteInput {
        albedo: bsdf_dispatch::albedo(&scene.materials, s.material, s.wo_local).max_element(),
        sampled_weight: weight.max_element(),
        throughput: (beta * weight).max_element(),
        depth,
    };
    let q = strategy.roulette().survival(&input);
    if !survives(q, sampler.next_1d()) {
        return le;
    }
    // weight = f · cos / (1/(2π)) = 2π · f · cos: the lecture's estimator, divided by q.
    le + weight / q * li(scene, strategy, next, depth + 1, beta * weight / q, sampler)
}
