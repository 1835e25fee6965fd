//! Mitsuba 3.9.1's `mask`: a surface that rays pass through where it is clear, rendered as
//! Mitsuba 3.9.1's `path` integrator renders it.
//!
//! Mitsuba's `MaskBSDF` (`src/bsdfs/mask.cpp`) is the nested BSDF times the opacity α plus a
//! null component: `eval` and `pdf` are α times the nested BSDF's; `sample` picks the null
//! component with probability 1 − α (direction −wi, weight 1, pdf 1 − α, a delta), the nested
//! BSDF otherwise (its own weight f·cos/pdf and its own, unscaled, pdf). Its `path` integrator,
//! probed on Mitsuba 3.9.1 itself (docs/mitsuba-import.md, "mask"), does at a masked hit what it
//! does at any hit:
//!
//! - emission of the hit shape is added as usual;
//! - next-event estimation runs before the choice, with the BSDF's value α·f and the
//!   BSDF-side density α·p in its MIS weight ([`SurfaceHit::opacity`] in `light_sampling`);
//! - the shadow rays of every vertex stop at masked surfaces (`ray_test`): an opacity-0 mask
//!   between a light and the floor casts the full shadow at `max_depth` 2;
//! - the null sample goes on straight through, a path vertex like any other (it counts towards
//!   `max_depth`, and roulette plays there), the emission it finds weighted 1 (a delta);
//! - a path's radiance counts only once it is *valid* (Mitsuba's `valid_ray`, meant for the
//!   film's alpha): from the start in a scene with a background or environment (unless
//!   `hide_emitters`), else from the first vertex that samples a non-null component or hits an
//!   emitter. A path whose hits are all null crossings, ending without either, gives 0, light
//!   sampled at those crossings included: a lit masked floor with nothing behind it renders at
//!   α² of its unmasked brightness in Mitsuba's `path` (α with `direct` or `volpath`).
//!
//! Radiant does each of these the same way: [`passage`] after next-event estimation, and the
//! validity rule, tracked only in scenes with masks ([`tracks_validity`]); every other scene
//! pays one compare per hit.

use super::continuation::{Continuation, roulette_step};
use super::light_sampling::something_escapes;
use super::surface::SurfaceHit;
use crate::strategy::Strategy;
use glam::{Vec2, Vec3};
use radiant_geometry::{Ray, offset_ray_origin_with_error};
use radiant_sampling::roulette::{RoulettePolicy, survives};
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;
use radiant_scene::environment::luminance;
use radiant_scene::material::Opacity;

/// The opacity `opacity` at the hit whose texture coordinates `uv` gives (called only for a
/// texture): a constant as it is; a bitmap's grey value, or the luminance of an RGB texel
/// (Mitsuba's `eval_1`), clamped to [0, 1] as Mitsuba's `eval_opacity` clamps it.
#[inline]
pub fn opacity(scene: &Scene, opacity: Opacity, uv: impl FnOnce() -> Vec2) -> f32 {
    match opacity {
        Opacity::Opaque => 1.0,
        Opacity::Constant(a) => a,
        Opacity::Texture(t) => {
            let c = scene.materials.textures[t as usize].eval(uv());
            let y = if c.x == c.y && c.y == c.z {
                c.x
            } else {
                luminance(c)
            };
            y.clamp(0.0, 1.0)
        }
    }
}

/// Whether a render of `scene` under `strategy` must track which paths are valid (see the
/// module docs): only with masks, and only where paths do not start valid (no background or
/// environment, or `hide_emitters`). Constant over a render.
#[inline]
pub fn tracks_validity(scene: &Scene, strategy: &Strategy) -> bool {
    scene.materials.masked && (strategy.hide_emitters || !something_escapes(scene))
}

/// What a path does at a masked hit once its light samples are taken.
#[derive(Clone, Copy, Debug)]
pub enum Passage {
    /// The nested BSDF's sample continues it (probability α).
    Nested,
    /// It goes on straight through the surface (probability 1 − α, then roulette's).
    Through(Continuation),
    /// It went through and roulette ended it.
    Ends,
}

/// The choice at the masked hit `s` (`s.opacity` < 1) of a path of throughput `beta` whose ray
/// ran along `direction` (segment `depth`): one uniform u of `sampler`, the nested BSDF when
/// u < α; else the ray straight on from `s`, offset past its error bound to the far side, β
/// unchanged (the null sample's weight (1 − α)/(1 − α)), flagged a delta, and roulette under
/// `policy` (one more uniform), as Mitsuba plays it after every sample.
#[cold]
#[inline(never)]
pub fn passage(
    policy: RoulettePolicy,
    s: &SurfaceHit,
    direction: Vec3,
    beta: Vec3,
    depth: u32,
    sampler: &mut impl Sampler,
) -> Passage {
    if sampler.next_1d() < s.opacity {
        return Passage::Nested;
    }
    let (q, beta) = roulette_step(policy, beta, Vec3::ONE, Vec3::ONE, depth);
    if !survives(q, sampler.next_1d()) {
        return Passage::Ends;
    }
    // `s.ng` faces the viewer: the far side is −ng.
    let ray = Ray::new(
        offset_ray_origin_with_error(s.p, s.p_error, -s.ng),
        direction,
    );
    Passage::Through(Continuation {
        ray,
        beta,
        pdf: 1.0 - s.opacity,
        is_delta: true,
        extra_depth: 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use radiant_sampling::sampler::{IndependentSampler, Sampler};

    /// A sampler that hands out one fixed number.
    struct Fixed(f32);
    impl Sampler for Fixed {
        fn next_1d(&mut self) -> f32 {
            self.0
        }
        fn next_f64(&mut self) -> f64 {
            f64::from(self.0)
        }
    }

    fn hit(opacity: f32) -> SurfaceHit {
        let g = crate::shading::surface::hit_geometry_at(
            Vec3::ZERO,
            Vec3::splat(1e-6),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::Z,
            Vec3::Z,
        );
        let facts = crate::shading::triangle_facts::TriangleFacts::PLACEHOLDER;
        let hit = radiant_geometry::Hit {
            t: 1.0,
            triangle: 0,
            u: 0.0,
            v: 0.0,
            instance: radiant_geometry::NO_INSTANCE,
        };
        let m = crate::shading::hit_material::HitMaterial::from(facts.material);
        SurfaceHit {
            opacity,
            ..crate::shading::surface::surface_with(&g, &hit, &facts, m)
        }
    }

    fn through(opacity: f32, sampler: &mut impl Sampler) -> Option<Ray> {
        let d = Vec3::new(0.0, 0.0, -1.0);
        match passage(RoulettePolicy::Off, &hit(opacity), d, Vec3::ONE, 1, sampler) {
            Passage::Through(c) => {
                assert!(c.is_delta && c.beta == Vec3::ONE, "{c:?}");
                Some(c.ray)
            }
            Passage::Nested => None,
            Passage::Ends => panic!("roulette is off"),
        }
    }

    /// The ray passes with probability 1 − α, leaves from the far side, keeps its direction and
    /// its throughput; the control: the opposite comparison (passing with probability α) fails
    /// the same count.
    #[test]
    fn rays_pass_with_probability_one_minus_the_opacity() {
        let d = Vec3::new(0.0, 0.0, -1.0);
        let ray = through(0.3, &mut Fixed(0.3)).expect("u = α passes");
        assert!(ray.origin.z < 0.0 && ray.direction == d, "{ray:?}");
        assert!(through(0.3, &mut Fixed(0.29)).is_none());
        assert!(through(0.0, &mut Fixed(0.0)).is_some());
        let n = 100_000;
        let mut sampler = IndependentSampler::new(7, 0, 0);
        let passed = (0..n)
            .filter(|_| through(0.3, &mut sampler).is_some())
            .count() as f64
            / n as f64;
        // 5 standard errors of a binomial proportion at n = 10⁵: 0.0072.
        assert!((passed - 0.7).abs() < 0.0072, "{passed}");
        assert!((1.0 - passed - 0.7).abs() > 0.0072, "the control passed");
    }
}
