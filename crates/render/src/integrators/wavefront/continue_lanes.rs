//! Stage 3c: the continuation of the wave's diffuse vertices, valued by one column kernel.
//!
//! Shading draws each diffuse vertex's two direction uniforms (after its light samples, as the
//! loop integrator draws them) and writes one lane per vertex into [`ContinueLanes`]. One loop
//! over the lanes then gathers each lane's columns, calls the functions that
//! [`crate::shading::continuation::continue_path`] calls for a Lambertian BSDF (pbrt-v4
//! §13.4.2–13.4.3: Malley's cosine-weighted direction through the concentric disk, whose sin and
//! cos are polynomials, [`radiant_sampling::warp::quarter_sin_cos`], so the loop has no call; the
//! frame to world and side test; β·ρ and the roulette survival probability; the offset origin)
//! and scatters their results. Those functions are always inlined and branch-free, so the
//! compiler runs the loop SIMD across vertices, with each lane's IEEE operations those of the
//! scalar code (the same functions: the same bits). A scalar pass then draws the roulette number of each vertex whose sample stands,
//! exactly when the scalar code draws it, and appends the survivors to the next bounce's rows.
//!
//! GGX rough conductors without a Fresnel term ([`LightLanes::takes_rough`]) have their own
//! lanes: the push draws the uniforms and forms the disk angle's sine and cosine with libm
//! ([`visible_disk_angle`], as `ggx::sample_visible` does), and the kernel runs the rest of the visible-normal sample
//! ([`RoughConductor::sample_ggx_at`], the rest of `RoughConductor::sample` itself).
//!
//! [`LightLanes::takes_rough`]: super::light_lanes::LightLanes::takes_rough

use super::lane_columns::{COL, Col3, LANES, LaneIsa, run_on};
use super::paths::PathColumns;
use crate::shading::continuation::{exit_side_parts, roulette_step};
use crate::shading::surface::SurfaceHit;
use glam::{Vec2, Vec3};
use radiant_geometry::offset_ray_origin_with_error;
use radiant_sampling::frame::Frame;
use radiant_sampling::roulette::{RoulettePolicy, survives};
use radiant_sampling::sampler::Sampler;
use radiant_scene::bsdf::{
    Diffuse, Fresnel, MicrofacetDistribution, RoughConductor, visible_disk_angle,
};

/// What the kernel reads, one lane per diffuse vertex, `len` of them.
///
/// Invariant: lane `j < len` is path `row[j]` at a diffuse vertex: direction uniforms `u`, the
/// shading frame `s`, `t`, `n`, the viewer-side geometric normal `g`, the point `p` with its
/// error bound `e`, the viewer's `wo.z` in the shading frame, the albedo ρ, the throughput β and
/// the depth of the segment just traced. In GGX lanes `albedo` holds the specular reflectance,
/// and the lane also holds ωo's x and y, α, and sin φ, cos φ of the disk angle 2π·u.y.
#[derive(Clone, Debug)]
struct Inputs {
    len: usize,
    row: [u32; COL],
    u: [[f32; COL]; 2],
    s: Col3,
    t: Col3,
    n: Col3,
    g: Col3,
    p: Col3,
    e: Col3,
    wo_z: [f32; COL],
    albedo: Col3,
    beta: Col3,
    depth: [u32; COL],
    wo_xy: [[f32; COL]; 2],
    alpha: [f32; COL],
    sin_cos: [[f32; COL]; 2],
}

/// What the kernel writes, lane for lane.
#[derive(Clone, Debug)]
struct Outputs {
    /// Whether the sample stands before roulette (sampled, on the viewer's side, ρ ≠ 0).
    stands: [bool; COL],
    /// ωi (world).
    wi: Col3,
    /// Its solid-angle density cosθi/π.
    pdf: [f32; COL],
    /// Roulette's survival probability q.
    q: [f32; COL],
    /// β·ρ / q, the throughput if the path survives.
    beta: Col3,
    /// The next ray's origin, off the surface on the viewer's side.
    origin: Col3,
}

/// The wave's continuation lanes.
#[derive(Clone, Debug)]
pub struct ContinueLanes {
    inputs: Box<Inputs>,
    outputs: Box<Outputs>,
    /// Whether the lanes hold GGX rough conductors (else Lambertian vertices).
    ggx: bool,
}

impl Default for ContinueLanes {
    fn default() -> Self {
        Self::new(false)
    }
}

impl ContinueLanes {
    /// Empty lanes, for GGX rough conductors if `ggx`, else for Lambertian vertices.
    pub fn new(ggx: bool) -> Self {
        let z = [[0.0; COL]; 3];
        Self {
            inputs: Box::new(Inputs {
                len: 0,
                row: [0; COL],
                u: [[0.0; COL]; 2],
                s: z,
                t: z,
                n: z,
                g: z,
                p: z,
                e: z,
                wo_z: [0.0; COL],
                albedo: z,
                beta: z,
                depth: [0; COL],
                wo_xy: [[0.0; COL]; 2],
                alpha: [0.0; COL],
                sin_cos: [[0.0; COL]; 2],
            }),
            outputs: Box::new(Outputs {
                stands: [false; COL],
                wi: z,
                pdf: [0.0; COL],
                q: [0.0; COL],
                beta: z,
                origin: z,
            }),
            ggx,
        }
    }
}

impl ContinueLanes {
    /// Draws the direction uniforms of path `row` (of `paths`) at diffuse vertex `s` with
    /// albedo `albedo` and writes its lane.
    #[inline]
    pub fn push_vertex(
        &mut self,
        paths: &mut PathColumns,
        row: usize,
        s: &SurfaceHit,
        albedo: Vec3,
    ) {
        let u = paths.stream(row).next_2d();
        let (beta, depth) = (paths.beta[row], paths.depth[row]);
        let l = &mut *self.inputs;
        let k = l.len;
        assert!(k < LANES);
        let put = |c: &mut Col3, v: Vec3| (c[0][k], c[1][k], c[2][k]) = (v.x, v.y, v.z);
        l.row[k] = row as u32;
        (l.u[0][k], l.u[1][k]) = (u.x, u.y);
        put(&mut l.s, s.frame.s);
        put(&mut l.t, s.frame.t);
        put(&mut l.n, s.frame.n);
        put(&mut l.g, s.ng);
        put(&mut l.p, s.p);
        put(&mut l.e, s.p_error);
        put(&mut l.albedo, albedo);
        put(&mut l.beta, beta);
        l.wo_z[k] = s.wo_local.z;
        l.depth[k] = depth;
        l.len = k + 1;
    }

    /// [`Self::push_vertex`] for GGX lanes: a rough conductor `m` that
    /// [`LightLanes::takes_rough`](super::light_lanes::LightLanes::takes_rough); also forms the
    /// disk angle's sine and cosine (libm, outside the kernel).
    #[inline(never)]
    pub fn push_rough_vertex(
        &mut self,
        paths: &mut PathColumns,
        row: usize,
        s: &SurfaceHit,
        m: &RoughConductor,
    ) {
        let k = self.inputs.len;
        self.push_vertex(paths, row, s, m.specular_reflectance);
        let l = &mut *self.inputs;
        let (sin, cos) = visible_disk_angle(l.u[1][k]);
        (l.sin_cos[0][k], l.sin_cos[1][k]) = (sin, cos);
        (l.wo_xy[0][k], l.wo_xy[1][k]) = (s.wo_local.x, s.wo_local.y);
        l.alpha[k] = m.alpha;
    }

    /// Values every lane under `policy`, plays roulette for those whose sample stands (one
    /// number from the path's stream each, in lane order), appends the survivors to `next`
    /// with `dest[row]` set to their new row, and empties the lanes.
    pub fn flush(
        &mut self,
        policy: RoulettePolicy,
        paths: &mut PathColumns,
        next: &mut PathColumns,
        dest: &mut [u32],
    ) {
        let n = self.inputs.len;
        if n == 0 {
            return;
        }
        continue_lanes(&self.inputs, &mut self.outputs, policy, self.ggx);
        let (i, o) = (&*self.inputs, &*self.outputs);
        let mut kept = [0u8; LANES];
        let mut m = 0;
        for j in 0..n.min(LANES) {
            if o.stands[j] && survives(o.q[j], paths.stream(i.row[j] as usize).next_1d()) {
                kept[m] = j as u8;
                m += 1;
            }
        }
        append_survivors(i, o, &kept[..m], paths, next, dest);
        self.inputs.len = 0;
    }
}

/// Appends the paths of lanes `kept` to `next`, column by column (one `extend` per column: no
/// capacity check per value), as [`PathColumns::push_continued`] would row by row: the ray from
/// the offset origin along ωi, β·ρ/q, the density of ωi (not a delta), its origin; slot,
/// radiance and stream carried over, depth + 1. Sets `dest[row]` to each path's new row.
fn append_survivors(
    i: &Inputs,
    o: &Outputs,
    kept: &[u8],
    paths: &PathColumns,
    next: &mut PathColumns,
    dest: &mut [u32],
) {
    let base = next.len();
    // `% LANES` is the identity on the kept lanes (all below `LANES`); it shows LLVM that they
    // are, so the column reads below carry no bounds check (an `and`, not a compare and branch).
    let lanes = || kept.iter().map(|&j| j as usize % LANES);
    let rows = || lanes().map(|j| i.row[j] as usize);
    for (k, row) in rows().enumerate() {
        dest[row] = (base + k) as u32;
    }
    let v = |c: &Col3, j: usize| Vec3::new(c[0][j], c[1][j], c[2][j]);
    let r = &mut next.rays;
    for (column, c) in [&mut r.ox, &mut r.oy, &mut r.oz].into_iter().zip(&o.origin) {
        column.extend(lanes().map(|j| c[j]));
    }
    for (column, c) in [&mut r.dx, &mut r.dy, &mut r.dz].into_iter().zip(&o.wi) {
        column.extend(lanes().map(|j| c[j]));
    }
    // Ray::new's interval.
    r.tmin.extend(lanes().map(|_| 0.0));
    r.tmax.extend(lanes().map(|_| f32::INFINITY));
    next.beta.extend(lanes().map(|j| v(&o.beta, j)));
    next.radiance.extend(rows().map(|row| paths.radiance[row]));
    next.slot.extend(rows().map(|row| paths.slot[row]));
    next.depth.extend(rows().map(|row| paths.depth[row] + 1));
    next.prev_pdf.extend(lanes().map(|j| o.pdf[j]));
    next.prev_delta.extend(lanes().map(|_| false));
    next.prev_p.extend(lanes().map(|j| v(&o.origin, j)));
    next.sampler
        .extend(rows().map(|row| paths.sampler[row].clone()));
}

/// The kernel over the lanes, compiled for the widest SIMD the CPU has ([`LaneIsa::best`]).
fn continue_lanes(i: &Inputs, o: &mut Outputs, policy: RoulettePolicy, ggx: bool) {
    continue_lanes_on(LaneIsa::best(), i, o, policy, ggx);
}

/// [`continue_lanes`] with the loop compiled for `isa` (the baseline if the CPU lacks it).
fn continue_lanes_on(isa: LaneIsa, i: &Inputs, o: &mut Outputs, policy: RoulettePolicy, ggx: bool) {
    run_on(
        isa,
        #[inline(always)]
        |step| continue_lanes_loop(i, o, policy, ggx, step),
    );
}

/// One loop per roulette policy and BSDF (a `match` inside the loop keeps it from vectorising).
#[inline(always)]
fn continue_lanes_loop(
    i: &Inputs,
    o: &mut Outputs,
    policy: RoulettePolicy,
    ggx: bool,
    step: usize,
) {
    match (ggx, policy) {
        (false, RoulettePolicy::Off) => lanes_loop::<0, false>(i, o, 0, step),
        (false, RoulettePolicy::Reflectance) => lanes_loop::<1, false>(i, o, 0, step),
        (false, RoulettePolicy::SampledDirection) => lanes_loop::<2, false>(i, o, 0, step),
        (false, RoulettePolicy::Throughput { start_depth }) => {
            lanes_loop::<3, false>(i, o, start_depth, step)
        }
        (true, RoulettePolicy::Off) => lanes_loop::<0, true>(i, o, 0, step),
        (true, RoulettePolicy::Reflectance) => lanes_loop::<1, true>(i, o, 0, step),
        (true, RoulettePolicy::SampledDirection) => lanes_loop::<2, true>(i, o, 0, step),
        (true, RoulettePolicy::Throughput { start_depth }) => {
            lanes_loop::<3, true>(i, o, start_depth, step)
        }
    }
}

/// For each lane, `continue_path` for a Lambertian BSDF sampled by its own (cosine) density, or
/// (`GGX`) a GGX rough conductor sampled by visible normals, up to the roulette number: the
/// lane's columns gathered, the scalar code's functions called ([`Diffuse::sample_parts`],
/// [`RoughConductor::sample_ggx_at`], [`exit_side_parts`], [`roulette_step`],
/// [`offset_ray_origin_with_error`]; all inlined, selects only) and their results scattered,
/// the scalar code's early returns becoming the mask `stands`. `P` is the roulette policy (0
/// off, 1 reflectance, 2 sampled direction, 3 throughput from `start_depth`), constant over the
/// loop so that one case of [`RoulettePolicy::survival`] remains.
#[inline(always)]
fn lanes_loop<const P: u8, const GGX: bool>(
    i: &Inputs,
    o: &mut Outputs,
    start_depth: u32,
    step: usize,
) {
    let policy = match P {
        0 => RoulettePolicy::Off,
        1 => RoulettePolicy::Reflectance,
        2 => RoulettePolicy::SampledDirection,
        _ => RoulettePolicy::Throughput { start_depth },
    };
    // Whole vectors only: lanes past `len` hold stale but harmless values (no operation here can
    // fault), and their results are never read; a scalar remainder loop would cost more.
    for j in 0..i.len.next_multiple_of(step).min(LANES) {
        let v = |c: &Col3| Vec3::new(c[0][j], c[1][j], c[2][j]);
        let albedo = v(&i.albedo);
        let wo = Vec3::new(i.wo_xy[0][j], i.wo_xy[1][j], i.wo_z[j]);
        let ((sampled, bs), rho) = if GGX {
            let m = RoughConductor {
                distribution: MicrofacetDistribution::Ggx,
                alpha: i.alpha[j],
                fresnel: Fresnel::None,
                specular_reflectance: albedo,
            };
            let (sin, cos) = (i.sin_cos[0][j], i.sin_cos[1][j]);
            (m.sample_ggx_at(wo, i.u[0][j], sin, cos), m.albedo(wo))
        } else {
            // Only wo.z is read: Lambertian lanes leave wo's x and y unset.
            let wo = Vec3::new(0.0, 0.0, wo.z);
            let d = Diffuse { albedo };
            let u = Vec2::new(i.u[0][j], i.u[1][j]);
            (d.sample_parts(wo, u), d.albedo(wo))
        };
        let frame = Frame {
            s: v(&i.s),
            t: v(&i.t),
            n: v(&i.n),
        };
        let (exits, wi, ng) = exit_side_parts(&frame, v(&i.g), bs.wi, false);
        let (q, beta_q) = roulette_step(policy, v(&i.beta), bs.weight, rho, i.depth[j]);
        o.stands[j] = sampled & exits & (bs.weight != Vec3::ZERO);
        let origin = offset_ray_origin_with_error(v(&i.p), v(&i.e), ng).to_array();
        for k in 0..3 {
            o.wi[k][j] = wi[k];
            o.beta[k][j] = beta_q[k];
            o.origin[k][j] = origin[k];
        }
        o.pdf[j] = bs.pdf;
        o.q[j] = q;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::wavefront::lane_columns::{isa_testable, test_numbers};

    #[test]
    fn the_avx2_and_baseline_builds_of_the_kernel_agree_bit_for_bit() {
        builds_agree(LaneIsa::Avx2);
    }

    #[test]
    fn the_avx512_and_baseline_builds_of_the_kernel_agree_bit_for_bit() {
        builds_agree(LaneIsa::Avx512);
    }

    /// The kernel compiled for `isa` against its baseline build, lane for lane; skipped, with a
    /// notice, where the CPU lacks `isa`.
    fn builds_agree(isa: LaneIsa) {
        if !isa_testable(isa) {
            return;
        }
        // `continue_lanes_loop` is the baseline build. Random lanes exercise every output.
        let mut r = test_numbers(0x9e37_79b9_7f4a_7c15);
        let mut lanes = ContinueLanes::default();
        let i = &mut *lanes.inputs;
        for c in [&mut i.s, &mut i.t, &mut i.n, &mut i.g, &mut i.p, &mut i.e] {
            c.iter_mut().flatten().for_each(|v| *v = r());
        }
        i.u.iter_mut()
            .flatten()
            .for_each(|v| *v = 0.5 * (r() + 1.0));
        i.albedo.iter_mut().flatten().for_each(|v| *v = r().abs());
        i.beta
            .iter_mut()
            .flatten()
            .for_each(|v| *v = 2.0 * r().abs());
        i.wo_z.iter_mut().for_each(|v| *v = r());
        i.wo_xy.iter_mut().flatten().for_each(|v| *v = r());
        i.alpha.iter_mut().for_each(|v| *v = r().abs());
        i.sin_cos.iter_mut().flatten().for_each(|v| *v = r());
        i.depth
            .iter_mut()
            .enumerate()
            .for_each(|(j, d)| *d = j as u32 % 7);
        i.len = LANES - 5;
        let mut other = ContinueLanes::default();
        for policy in [
            RoulettePolicy::Off,
            RoulettePolicy::Reflectance,
            RoulettePolicy::SampledDirection,
            RoulettePolicy::Throughput { start_depth: 3 },
        ] {
            for ggx in [false, true] {
                continue_lanes_on(isa, &lanes.inputs, &mut lanes.outputs, policy, ggx);
                continue_lanes_loop(&lanes.inputs, &mut other.outputs, policy, ggx, 8);
                let (a, b) = (&*lanes.outputs, &*other.outputs);
                for j in 0..LANES - 5 {
                    assert_eq!(a.stands[j], b.stands[j], "lane {j}");
                    assert_eq!(a.pdf[j].to_bits(), b.pdf[j].to_bits(), "lane {j}");
                    assert_eq!(a.q[j].to_bits(), b.q[j].to_bits(), "lane {j}");
                    for k in 0..3 {
                        let bits = |c: &Col3| c[k][j].to_bits();
                        assert_eq!(bits(&a.wi), bits(&b.wi), "lane {j}");
                        assert_eq!(bits(&a.beta), bits(&b.beta), "lane {j}");
                        assert_eq!(bits(&a.origin), bits(&b.origin), "lane {j}");
                    }
                }
                assert!(a.stands[..LANES - 5].iter().any(|&v| v), "no lane stands");
            }
        }
    }
}
