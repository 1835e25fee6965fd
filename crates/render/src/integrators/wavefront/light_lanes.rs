//! Stage 3b: the light samples of the wave's diffuse and GGX rough-conductor vertices, valued
//! by one column kernel per BSDF.
//!
//! Shading picks each such vertex's lights and points on them (scalar: random numbers, alias
//! tables, mesh reads) and writes one lane per light sample into [`LightLanes`]. The value of a
//! sample — direction, light pdf, the BSDF's f and pdf, the MIS weight and f·cosθi·Le·w / p_light
//! (Veach 1997, eq. 9.13 with the balance or power heuristic) — is then computed for all lanes at
//! once by [`value_lanes`], a loop over plain f32 and f64 columns that gathers each lane, calls
//! the functions [`crate::shading::light_sampling::sample_light`] calls and scatters their
//! results. Those functions are always inlined and branch-free (selects), so the compiler turns
//! the loop into SIMD across samples (16 lanes with AVX-512, 8 with AVX2, 4 with SSE2), and each lane's result is
//! bit for bit the scalar one (the same functions; IEEE operations are exact per lane whatever
//! the vector width, and Rust never contracts them into FMAs). For a rough conductor
//! ([`LaneBsdf::Ggx`]: GGX without a Fresnel term, as veach-mis's plates) the kernel calls
//! [`RoughConductor::eval`] and [`RoughConductor::pdf`] (Walter et al. 2007, eqs. 20 and 14),
//! for a diffuse vertex [`Diffuse::eval`] and [`Diffuse::pdf`]. Lanes that carry an estimate
//! then queue their shadow ray.

use super::lane_columns::{LaneIsa, VECTOR, padded, run_on};
use super::shadow::ShadowQueue;
use crate::shading::light_sampling::{
    LightSampleUniforms, TriangleLightSample, direction_to, heuristic, light_contribution,
    nee_weight, pick_lights, sample_triangle_light, usable_pdf,
};
use crate::shading::surface::SurfaceHit;
use crate::strategy::{DirectionSampling, LightMeasure, Strategy};
use glam::{BVec3, Vec2, Vec3};
use radiant_geometry::{
    SHADOW_EPSILON, Sphere, assumed_error, offset_ray_origin_with_error, shadow_ray_with_error,
};
use radiant_sampling::frame::Frame;
use radiant_sampling::measure::area_to_solid_angle;
use radiant_sampling::mis::Heuristic;
use radiant_sampling::sampler::Sampler;
use radiant_sampling::warp::uniform_hemisphere_pdf;
use radiant_scene::bsdf::{Diffuse, Fresnel, MicrofacetDistribution, RoughConductor};
use radiant_scene::sphere_light::sample_sphere_light;
use radiant_scene::{MaterialKind, Scene, emitted_towards, point_on_triangle};

/// Lanes per kernel call (a multiple of [`VECTOR`]); shading flushes the lanes before a vertex could
/// overflow them.
pub const LANES: usize = 256;
const _: () = assert!(LANES.is_multiple_of(VECTOR));

/// Length of each lane column ([`padded`]: not a power of two apart).
const COL: usize = padded(LANES);

/// What [`value_lanes`] reads: one entry per light sample (lane), `len` of them.
///
/// Invariant: lane `j < len` holds a sample of a vertex at wave row `row[j]` at which
/// next-event estimation runs: its shading point `p` (with error bound `e`), viewer-side
/// geometric normal `g`, shading normal `n`, the viewer's `wo.z` in the shading frame, the
/// Lambertian albedo ρ in `f`, the corners
/// `q` of the light triangle picked and the uniforms `uv` that place the light point on it, the
/// light's pick probability `pick` and total area `area`, its radiance `le` and whether it is
/// two-sided. For [`LaneBsdf::Ggx`] lanes, `f` holds the specular reflectance instead, and
/// the lane also holds the shading frame's tangents `s`, `t`, the viewer's `wo.x`, `wo.y` and
/// the roughness `alpha`.
#[derive(Clone, Debug)]
pub struct LaneInputs {
    /// Number of lanes in use.
    pub len: usize,
    /// The path's row in the wave.
    pub row: [u32; COL],
    p: [[f32; COL]; 3],
    e: [[f32; COL]; 3],
    g: [[f32; COL]; 3],
    s: [[f32; COL]; 3],
    t: [[f32; COL]; 3],
    n: [[f32; COL]; 3],
    wo: [[f32; COL]; 3],
    f: [[f32; COL]; 3],
    q: [[[f32; COL]; 3]; 3],
    uv: [[f32; COL]; 2],
    pick: [f32; COL],
    area: [f32; COL],
    le: [[f32; COL]; 3],
    two_sided: [bool; COL],
    alpha: [f32; COL],
    /// Lanes with given points ([`LightLanes::spheres`]): whether the lane's light point `l`, its
    /// front normal `m` and its solid-angle density are given (a sphere light's cone sample, or
    /// a triangle's solid-angle sample, drawn by the push), rather than placed by the kernel on
    /// the triangle `q` by area.
    given: [bool; COL],
    /// The given light point.
    l: [[f32; COL]; 3],
    /// The given light point's front normal (unit).
    m: [[f32; COL]; 3],
    /// The given sample's density per steradian at the offset origin, pick probability included.
    pdf: [f32; COL],
}

/// What [`value_lanes`] writes, lane for lane.
#[derive(Clone, Debug)]
pub struct LaneOutputs {
    /// f·cosθi·Le·w / p_light per channel.
    contribution: [[f32; COL]; 3],
    /// Whether the lane carries an estimate (the scalar code's `Some`).
    valid: [bool; COL],
    /// The shadow ray's origin: p moved off its surface towards the light.
    origin: [[f32; COL]; 3],
    /// The shadow ray's direction: to the light point moved off the light, unnormalised.
    direction: [[f32; COL]; 3],
}

/// The BSDF of every vertex in one set of lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LaneBsdf {
    /// Lambertian: f = ρ/π.
    #[default]
    Lambert,
    /// A rough conductor with the GGX distribution and no Fresnel term
    /// ([`LightLanes::takes_rough`]).
    Ggx,
}

/// The wave's light lanes: inputs, outputs and the BSDF of their vertices.
#[derive(Clone, Debug)]
pub struct LightLanes {
    /// The samples.
    pub inputs: Box<LaneInputs>,
    outputs: Box<LaneOutputs>,
    /// The BSDF of every lane.
    pub bsdf: LaneBsdf,
    /// Whether lanes may carry a given light point ([`LaneInputs`]`::given`: sphere lights, and
    /// triangles sampled by solid angle); without them the kernel has no select for it.
    spheres: bool,
}

impl Default for LightLanes {
    fn default() -> Self {
        Self::new(LaneBsdf::Lambert)
    }
}

impl LightLanes {
    /// Empty lanes for vertices of `bsdf`.
    pub fn new(bsdf: LaneBsdf) -> Self {
        let z = [[0.0; COL]; 3];
        Self {
            inputs: Box::new(LaneInputs {
                len: 0,
                row: [0; COL],
                p: z,
                e: z,
                g: z,
                s: z,
                t: z,
                n: z,
                wo: z,
                f: z,
                q: [z; 3],
                uv: [[0.0; COL]; 2],
                pick: [0.0; COL],
                area: [0.0; COL],
                le: z,
                two_sided: [false; COL],
                alpha: [0.0; COL],
                given: [false; COL],
                l: z,
                m: z,
                pdf: [0.0; COL],
            }),
            outputs: Box::new(LaneOutputs {
                contribution: z,
                valid: [false; COL],
                origin: z,
                direction: z,
            }),
            bsdf,
            spheres: false,
        }
    }
}

/// How the kernel weighs a sample: the MIS heuristic (none: weight 1, light sampling alone) and
/// whether the direction technique it competes with is uniform (density 1/2π) rather than the
/// cosine density cosθi/π of the BSDF's own or cosine sampling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LaneWeighting {
    heuristic: Option<Heuristic>,
    uniform_directions: bool,
}

impl LaneWeighting {
    /// The weighting of `strategy`.
    pub fn of(strategy: &Strategy) -> Self {
        Self {
            heuristic: heuristic(strategy.direct),
            uniform_directions: strategy.direction == DirectionSampling::Uniform,
        }
    }
}

impl LightLanes {
    /// Whether the lanes can take the samples of any vertex of `scene` (one per light at most):
    /// at most [`LANES`] lights.
    pub fn fit(scene: &Scene) -> bool {
        scene.lights.len() <= LANES
    }

    /// Prepares the lanes for a render of `scene` under `strategy`: whether lanes may carry
    /// given points (its lights include spheres, or triangles that `strategy` may sample by
    /// solid angle).
    pub fn begin(&mut self, scene: &Scene, strategy: &Strategy) {
        let solid_angle = strategy.light_measure == LightMeasure::SolidAngle
            && scene.lights.sphere.iter().any(Option::is_none);
        self.spheres = solid_angle || scene.lights.sphere.iter().any(Option::is_some);
    }

    /// The rough conductor of vertex `s` if [`LaneBsdf::Ggx`] lanes value it exactly as the
    /// scalar code does: GGX, no Fresnel term, and directions sampled by the BSDF (the kernel's
    /// MIS density is the BSDF's own pdf).
    #[inline]
    pub fn takes_rough<'a>(
        scene: &'a Scene,
        strategy: &Strategy,
        s: &SurfaceHit,
    ) -> Option<&'a RoughConductor> {
        if s.material.kind != MaterialKind::RoughConductor
            || strategy.direction != DirectionSampling::Bsdf
        {
            return None;
        }
        let m = &scene.materials.rough_conductor[s.material.index as usize];
        let ggx = m.distribution == MicrofacetDistribution::Ggx && m.fresnel == Fresnel::None;
        ggx.then_some(m)
    }

    /// Whether one more vertex's samples might not fit.
    #[inline]
    pub fn nearly_full(&self, scene: &Scene) -> bool {
        self.inputs.len + scene.lights.len() > LANES
    }

    /// Picks the lights of diffuse vertex `s` (path row `row`) and a point on each, drawing from
    /// `sampler` exactly what [`crate::shading::light_sampling::sample_lights`] draws, and writes
    /// one lane per sample. The caller has checked that NEE runs at `s`, that `s` is diffuse with
    /// albedo `rho`, that these are [`LaneBsdf::Lambert`] lanes and that the vertex fits
    /// ([`Self::nearly_full`]).
    #[inline]
    pub fn push_vertex(
        &mut self,
        scene: &Scene,
        strategy: &Strategy,
        row: u32,
        s: &SurfaceHit,
        rho: Vec3,
        sampler: &mut impl Sampler,
    ) {
        self.push::<false>(scene, strategy, row, s, rho, 0.0, sampler);
    }

    /// [`Self::push_vertex`] for a rough conductor `m` that [`Self::takes_rough`], into
    /// [`LaneBsdf::Ggx`] lanes. Out of line: inlined into the large `shade_hit` beside the
    /// diffuse push, it pushed the light picks' alias-table reads out of line for every vertex.
    #[inline(never)]
    pub fn push_rough_vertex(
        &mut self,
        scene: &Scene,
        strategy: &Strategy,
        row: u32,
        s: &SurfaceHit,
        m: &RoughConductor,
        sampler: &mut impl Sampler,
    ) {
        let (f, alpha) = (m.specular_reflectance, m.alpha);
        self.push::<true>(scene, strategy, row, s, f, alpha, sampler);
    }

    /// The pushes: `GGX` also writes the lane's tangents, ωo's x and y and α.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn push<const GGX: bool>(
        &mut self,
        scene: &Scene,
        strategy: &Strategy,
        row: u32,
        s: &SurfaceHit,
        f: Vec3,
        alpha: f32,
        sampler: &mut impl Sampler,
    ) {
        let lanes = &mut *self.inputs;
        pick_lights(
            scene,
            strategy,
            sampler,
            // Inlined at both of `pick_lights`' call sites (out of line it spilled its state).
            #[inline(always)]
            |light, pmf, u: &LightSampleUniforms| {
                let pick = crate::fault::nee_pick_pmf(strategy, pmf);
                let k = lanes.len;
                assert!(k < LANES);
                let li = light as usize;
                match &scene.lights.sphere[li] {
                    None => {
                        if !push_triangle_point(lanes, k, scene, strategy, light, pick, s, u) {
                            return;
                        }
                    }
                    Some(sphere) => {
                        if !push_sphere_point(lanes, k, scene, li, sphere, pick, s, u.point) {
                            return;
                        }
                    }
                }
                lanes.row[k] = row;
                put(&mut lanes.p, k, s.p);
                put(&mut lanes.e, k, s.p_error);
                put(&mut lanes.g, k, s.ng);
                put(&mut lanes.n, k, s.frame.n);
                put(&mut lanes.f, k, f);
                put(&mut lanes.le, k, scene.lights.radiance[li]);
                lanes.wo[2][k] = s.wo_local.z;
                lanes.pick[k] = pick;
                lanes.area[k] = scene.lights.area[li];
                lanes.two_sided[k] = scene.lights.two_sided[li];
                if GGX {
                    put(&mut lanes.s, k, s.frame.s);
                    put(&mut lanes.t, k, s.frame.t);
                    (lanes.wo[0][k], lanes.wo[1][k]) = (s.wo_local.x, s.wo_local.y);
                    lanes.alpha[k] = alpha;
                }
                lanes.len = k + 1;
            },
        );
    }

    /// Values every lane ([`value_lanes`]), queues the shadow rays of those that carry an
    /// estimate (in lane order, so each path's samples keep their lights' order) and empties the
    /// lanes.
    pub fn flush(&mut self, weighting: LaneWeighting, queue: &mut ShadowQueue) {
        let n = self.inputs.len;
        if n == 0 {
            return;
        }
        value_lanes(
            &self.inputs,
            &mut self.outputs,
            weighting,
            self.bsdf,
            self.spheres,
        );
        let (i, o) = (&*self.inputs, &*self.outputs);
        let mut kept = [0u8; LANES];
        let mut m = 0;
        for j in 0..n.min(LANES) {
            kept[m] = j as u8;
            m += usize::from(o.valid[j]);
        }
        // One `extend` per queue column (no capacity check per value); the interval is
        // `shadow_ray_with_error`'s.
        // `% LANES` is the identity on the kept lanes (all below `n ≤ LANES`); it shows LLVM
        // that they are, so the column reads below carry no bounds check (an `and`, not a
        // compare and branch).
        let lanes = || kept[..m].iter().map(|&j| j as usize % LANES);
        let r = &mut queue.rays;
        for (column, c) in [&mut r.ox, &mut r.oy, &mut r.oz].into_iter().zip(&o.origin) {
            column.extend(lanes().map(|j| c[j]));
        }
        for (column, c) in [&mut r.dx, &mut r.dy, &mut r.dz]
            .into_iter()
            .zip(&o.direction)
        {
            column.extend(lanes().map(|j| c[j]));
        }
        r.tmin.extend(lanes().map(|_| 0.0));
        r.tmax.extend(lanes().map(|_| 1.0 - SHADOW_EPSILON));
        queue.row.extend(lanes().map(|j| i.row[j]));
        let c = &o.contribution;
        let value = |j: usize| Vec3::new(c[0][j], c[1][j], c[2][j]);
        queue.contribution.extend(lanes().map(value));
        self.inputs.len = 0;
    }
}

/// Writes `v` into lane `k` of column `c`.
#[inline(always)]
fn put(c: &mut [[f32; COL]; 3], k: usize, v: Vec3) {
    (c[0][k], c[1][k], c[2][k]) = (v.x, v.y, v.z);
}

/// The scalar half of [`crate::shading::light_sampling::sample_light`] for sphere light `li`
/// (pick probability `pick`) at vertex `s`: a point from the cone the sphere subtends at the
/// offset origin (by area from inside), written to lane `k` as a given point with its front
/// normal and density `pick · pdf` per sr. False, writing nothing the kernel reads, when the
/// sampler returns no point (as the scalar code's `None`).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn push_sphere_point(
    lanes: &mut LaneInputs,
    k: usize,
    scene: &Scene,
    li: usize,
    sphere: &Sphere,
    pick: f32,
    s: &SurfaceHit,
    u: Vec2,
) -> bool {
    let o = offset_ray_origin_with_error(s.p, s.p_error, s.ng);
    let Some(sp) = sample_sphere_light(sphere, o, u) else {
        return false;
    };
    let row = scene.lights.sphere_row[li] as usize;
    put(&mut lanes.l, k, sp.p);
    put(&mut lanes.m, k, scene.spheres.front_normal(row, sp.n));
    lanes.pdf[k] = pick * sp.pdf;
    lanes.given[k] = true;
    true
}

/// The scalar half of [`crate::shading::light_sampling::sample_light`] for triangle light
/// `light` (pick probability `pick`) at vertex `s`, into lane `k`: the triangle picked by area
/// and, as [`sample_triangle_light`] decides, either its corners and the uniforms that place the
/// point by area (the kernel places it and takes the normal) or the point sampled by solid angle
/// with its normal and density per sr (a given point, as a sphere light's). `false` when the
/// solid-angle sampler returns no point (as the scalar code's `None`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn push_triangle_point(
    lanes: &mut LaneInputs,
    k: usize,
    scene: &Scene,
    strategy: &Strategy,
    light: u32,
    pick: f32,
    s: &SurfaceHit,
    u: &LightSampleUniforms,
) -> bool {
    let (triangle, tri_pmf) = scene.lights.sample_triangle_with_pmf(light, u.triangle);
    let corners = scene.mesh.corners(triangle as usize);
    let o = offset_ray_origin_with_error(s.p, s.p_error, s.ng);
    match sample_triangle_light(strategy, corners, o, pick, tri_pmf, u.point) {
        TriangleLightSample::Area => {
            for (c, q) in lanes.q.iter_mut().zip(corners) {
                put(c, k, q);
            }
            (lanes.uv[0][k], lanes.uv[1][k]) = (u.point.x, u.point.y);
            lanes.given[k] = false;
            true
        }
        TriangleLightSample::SolidAngle(Some(g)) => {
            put(&mut lanes.l, k, g.p);
            put(&mut lanes.m, k, g.n);
            lanes.pdf[k] = g.pdf;
            lanes.given[k] = true;
            true
        }
        TriangleLightSample::SolidAngle(None) => false,
    }
}

/// Values the lanes of `inputs` (vertices of `bsdf`; with given sphere-light points if
/// `spheres`) into `outputs` under `weighting`, with the widest SIMD the CPU has
/// ([`LaneIsa::best`]) for the one loop (`value_lanes_in`).
pub fn value_lanes(
    inputs: &LaneInputs,
    outputs: &mut LaneOutputs,
    weighting: LaneWeighting,
    bsdf: LaneBsdf,
    spheres: bool,
) {
    value_lanes_on(LaneIsa::best(), inputs, outputs, weighting, bsdf, spheres);
}

/// [`value_lanes`] with the loop compiled for `isa` (the baseline if the CPU lacks it).
fn value_lanes_on(
    isa: LaneIsa,
    inputs: &LaneInputs,
    outputs: &mut LaneOutputs,
    weighting: LaneWeighting,
    bsdf: LaneBsdf,
    spheres: bool,
) {
    run_on(
        isa,
        #[inline(always)]
        |step| value_lanes_in(inputs, outputs, weighting, bsdf, spheres, step),
    );
}

/// The kernel: for each lane, [`sample_light`](crate::shading::light_sampling::sample_light)'s
/// arithmetic for the lanes' BSDF, each early return turned into a lane mask. The strategy's
/// choices, the BSDF and whether points may be given are constant over the loop, so each
/// combination is its own loop (GGX lanes only exist under BSDF direction sampling,
/// [`LightLanes::takes_rough`]).
#[inline(always)]
fn value_lanes_in(
    inputs: &LaneInputs,
    outputs: &mut LaneOutputs,
    weighting: LaneWeighting,
    bsdf: LaneBsdf,
    spheres: bool,
    step: usize,
) {
    // Whole steps only: lanes past `len` hold stale but harmless values (no operation in the
    // loop can fault), and their results are never read; a scalar remainder loop would cost
    // more.
    let n = inputs.len.next_multiple_of(step).min(LANES);
    if spheres {
        value_lanes_of::<true>(inputs, outputs, weighting, bsdf, n);
    } else {
        value_lanes_of::<false>(inputs, outputs, weighting, bsdf, n);
    }
}

/// [`value_lanes_in`] for lanes that may (`SPHERES`) or may not carry given points.
#[inline(always)]
fn value_lanes_of<const SPHERES: bool>(
    inputs: &LaneInputs,
    outputs: &mut LaneOutputs,
    weighting: LaneWeighting,
    bsdf: LaneBsdf,
    n: usize,
) {
    let (i, o) = (inputs, outputs);
    match (bsdf, weighting.heuristic, weighting.uniform_directions) {
        (LaneBsdf::Lambert, None, _) => lanes_loop::<0, false, false, SPHERES>(i, o, n),
        (LaneBsdf::Lambert, Some(Heuristic::Balance), false) => {
            lanes_loop::<1, false, false, SPHERES>(i, o, n)
        }
        (LaneBsdf::Lambert, Some(Heuristic::Balance), true) => {
            lanes_loop::<1, true, false, SPHERES>(i, o, n)
        }
        (LaneBsdf::Lambert, Some(Heuristic::Power), false) => {
            lanes_loop::<2, false, false, SPHERES>(i, o, n)
        }
        (LaneBsdf::Lambert, Some(Heuristic::Power), true) => {
            lanes_loop::<2, true, false, SPHERES>(i, o, n)
        }
        (LaneBsdf::Ggx, None, _) => lanes_loop::<0, false, true, SPHERES>(i, o, n),
        (LaneBsdf::Ggx, Some(Heuristic::Balance), _) => {
            lanes_loop::<1, false, true, SPHERES>(i, o, n)
        }
        (LaneBsdf::Ggx, Some(Heuristic::Power), _) => {
            lanes_loop::<2, false, true, SPHERES>(i, o, n)
        }
    }
}

/// The loop over lanes `0..n`: `H` is 0 (no MIS), 1 (balance) or 2 (power); `UNIFORM` says the
/// direction technique's density is 1/2π; `GGX` that the lanes' BSDF is [`LaneBsdf::Ggx`]
/// (else Lambertian); `SPHERES` that a lane may carry a given point (a sphere light's), taken
/// instead of the triangle's.
///
/// Each lane gathers its columns, calls the functions `sample_light` and `value_light_sample`
/// call (all inlined, selects only; the BSDF's own `eval` and `pdf` with a constant
/// distribution and Fresnel term) and scatters the results; the scalar code's early returns
/// are the mask `valid`.
#[inline(always)]
fn lanes_loop<const H: u8, const UNIFORM: bool, const GGX: bool, const SPHERES: bool>(
    i: &LaneInputs,
    o: &mut LaneOutputs,
    n: usize,
) {
    let heuristic = match H {
        0 => None,
        1 => Some(Heuristic::Balance),
        _ => Some(Heuristic::Power),
    };
    for j in 0..n.min(LANES) {
        let v = |c: &[[f32; COL]; 3]| Vec3::new(c[0][j], c[1][j], c[2][j]);
        let (sp, se, sg) = (v(&i.p), v(&i.e), v(&i.g));
        // sample_point's second half: the point at `uv` on the light triangle, its front
        // normal, and 1/A; or the given point of a sphere light.
        let q = [v(&i.q[0]), v(&i.q[1]), v(&i.q[2])];
        let uv = Vec2::new(i.uv[0][j], i.uv[1][j]);
        let (mut l, mut m, pdf_area) = point_on_triangle(q, uv, i.area[j]);
        let given = SPHERES && i.given[j];
        if SPHERES {
            let select = |a: Vec3, b: Vec3| Vec3::select(BVec3::splat(given), a, b);
            l = select(v(&i.l), l);
            m = select(v(&i.m), m);
        }
        // From the offset origin (sample_light's).
        let so = offset_ray_origin_with_error(sp, se, sg);
        let (wi, dist_sq) = direction_to(so, l);
        let above = sg.dot(wi) > 0.0;
        let le = emitted_towards(v(&i.le), i.two_sided[j], m, -wi);
        // A given point's density is per sr already (the cone's, pick included).
        let converted = area_to_solid_angle(i.pick[j] * pdf_area, dist_sq, m.dot(wi));
        let pdf_light = if given { i.pdf[j] } else { converted };
        // The BSDF at (ωo, ωi) in the shading frame: the rough conductor's f and pdf, or ρ/π
        // and cosθi/π (whose only coordinates read are the z's).
        let (f, pdf_bsdf, cos) = if GGX {
            let frame = Frame {
                s: v(&i.s),
                t: v(&i.t),
                n: v(&i.n),
            };
            let wi_local = frame.to_local(wi);
            let bsdf = RoughConductor {
                distribution: MicrofacetDistribution::Ggx,
                alpha: i.alpha[j],
                fresnel: Fresnel::None,
                specular_reflectance: v(&i.f),
            };
            let wo = v(&i.wo);
            (bsdf.eval(wo, wi_local), bsdf.pdf(wo, wi_local), wi_local.z)
        } else {
            let cos = v(&i.n).dot(wi);
            let (wo, wi_local) = (Vec3::new(0.0, 0.0, i.wo[2][j]), Vec3::new(0.0, 0.0, cos));
            let bsdf = Diffuse { albedo: v(&i.f) };
            (bsdf.eval(wo, wi_local), bsdf.pdf(wo, wi_local), cos)
        };
        let pdf_dir = if UNIFORM {
            uniform_hemisphere_pdf(Vec3::new(0.0, 0.0, cos))
        } else {
            pdf_bsdf
        };
        let w = nee_weight(heuristic, pdf_light, pdf_dir);
        let c = light_contribution(f, le, cos, w, pdf_light);
        let stands = above & (le != Vec3::ZERO) & usable_pdf(pdf_light);
        o.valid[j] = stands & (cos > 0.0) & (f != Vec3::ZERO) & c.is_finite();
        // light_shadow_ray: the light point's error bound assumed from its magnitude.
        let ray = shadow_ray_with_error(sp, se, sg, l, assumed_error(l), m);
        for k in 0..3 {
            o.contribution[k][j] = c[k];
            o.origin[k][j] = ray.origin[k];
            o.direction[k][j] = ray.direction[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::wavefront::lane_columns::{isa_testable, test_numbers};
    use crate::strategy::DirectLighting;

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
        // `value_lanes_in` is the baseline build. Random lanes (most invalid) exercise every
        // output.
        let mut lanes = LightLanes::default();
        let mut r = test_numbers(0x2545_f491_4f6c_dd1d);
        let i = &mut *lanes.inputs;
        let [q0, q1, q2] = &mut i.q;
        for c in [&mut i.p, &mut i.e, &mut i.g, &mut i.n, &mut i.f, q0, q1, q2] {
            c.iter_mut().flatten().for_each(|v| *v = r());
        }
        for c in [&mut i.s, &mut i.t, &mut i.wo, &mut i.l, &mut i.m] {
            c.iter_mut().flatten().for_each(|v| *v = r());
        }
        i.pdf.iter_mut().for_each(|v| *v = r().abs() * 10.0);
        i.given.iter_mut().for_each(|v| *v = r() > 0.0);
        i.alpha.iter_mut().for_each(|v| *v = r().abs());
        i.uv.iter_mut()
            .flatten()
            .for_each(|v| *v = 0.5 * (r() + 1.0));
        i.area.iter_mut().for_each(|v| *v = r().abs() + 0.01);
        i.le.iter_mut().flatten().for_each(|v| *v = r().max(0.0));
        i.pick.iter_mut().for_each(|v| *v = r() + 0.5);
        i.two_sided.iter_mut().for_each(|v| *v = r() > 0.0);
        i.len = LANES - 3;
        let mut other = LightLanes::default();
        let kinds = [
            (LaneBsdf::Lambert, DirectionSampling::Bsdf),
            (LaneBsdf::Lambert, DirectionSampling::Uniform),
            (LaneBsdf::Ggx, DirectionSampling::Bsdf),
        ];
        for direct in [
            DirectLighting::Light,
            DirectLighting::MisBalance,
            DirectLighting::MisPower,
        ] {
            for ((bsdf, direction), spheres) in
                kinds.into_iter().flat_map(|k| [(k, false), (k, true)])
            {
                let strategy = Strategy {
                    direct,
                    direction,
                    ..Strategy::default()
                };
                let w = LaneWeighting::of(&strategy);
                value_lanes_on(isa, &lanes.inputs, &mut lanes.outputs, w, bsdf, spheres);
                value_lanes_in(&lanes.inputs, &mut other.outputs, w, bsdf, spheres, 8);
                let (a, b) = (&*lanes.outputs, &*other.outputs);
                for j in 0..LANES - 3 {
                    assert_eq!(a.valid[j], b.valid[j], "lane {j}");
                    for k in 0..3 {
                        let bits = |c: &[[f32; COL]; 3]| c[k][j].to_bits();
                        assert_eq!(bits(&a.contribution), bits(&b.contribution), "lane {j}");
                        assert_eq!(bits(&a.origin), bits(&b.origin), "lane {j}");
                        assert_eq!(bits(&a.direction), bits(&b.direction), "lane {j}");
                    }
                }
                assert!(
                    a.valid[..LANES - 3].iter().any(|&v| v),
                    "no valid lane {bsdf:?} {spheres}"
                );
            }
        }
    }
}
