//! Stage 2b: the surface reconstruction of the wave's hits, as one column kernel.
//!
//! A scalar pass reads what each hit row needs of its triangle (the memoised facts, the
//! corners and, for a triangle with vertex normals, the interpolated shading normal) into
//! [`SurfaceLanes`]. One loop over the rows then runs [`hit_geometry`] — the hit point and its
//! error bound, the viewer-side normals, the shading frame (Duff et al. 2017) and ωo in it —
//! for every row at once, SIMD across rows: the function is the scalar code's, applied lane by
//! lane, so each row gets the loop integrator's bits. Shading then builds each row's
//! [`SurfaceHit`] from the columns ([`surface_from`]: the material and its texel, scalar).

use super::lane_columns::{COL, Col3, LANES, LaneIsa, run_on};
use crate::shading::sphere_surface::sphere_facts;
use crate::shading::surface::{HitGeometry, SurfaceHit, hit_geometry, surface_from};
use crate::shading::triangle_facts::TriangleFacts;
use crate::shading::triangle_table::TriangleTable;
use glam::Vec3;
use radiant_geometry::{Hit, HitBatch, RayBatch, sphere_of};
use radiant_sampling::frame::Frame;
use radiant_scene::{MaterialKind, Scene};

/// What the kernel reads, one lane per wave row (`len` rows; miss rows hold stale values whose
/// results are never read).
///
/// Invariant: for hit row `j`, `q` are its triangle's corners, `u`, `v` the hit's
/// barycentrics, `test_error` and `ng_front` its facts', `ns` the shading normal at the hit
/// (`ng_front` for a flat triangle) and `d` the ray's unit direction.
#[derive(Clone, Debug)]
struct Inputs {
    len: usize,
    q: [Col3; 3],
    u: [f32; COL],
    v: [f32; COL],
    test_error: [f32; COL],
    d: Col3,
    ng_front: Col3,
    ns: Col3,
}

/// What the kernel writes: [`HitGeometry`] by columns (ωo is −d), its two flags as 0 or 1
/// (stored as `bool`, they kept the loop from vectorising).
#[derive(Clone, Debug)]
struct Outputs {
    p: Col3,
    p_error: Col3,
    ng: Col3,
    s: Col3,
    t: Col3,
    n: Col3,
    wo_local: Col3,
    front: [u32; COL],
    above: [u32; COL],
}

/// The wave's surface lanes, and each hit row's triangle facts.
#[derive(Clone, Debug)]
pub struct SurfaceLanes {
    inputs: Box<Inputs>,
    outputs: Box<Outputs>,
    facts: Vec<TriangleFacts>,
}

impl Default for SurfaceLanes {
    fn default() -> Self {
        let z = [[0.0; COL]; 3];
        let l = [0.0; COL];
        Self {
            inputs: Box::new(Inputs {
                len: 0,
                q: [z; 3],
                u: l,
                v: l,
                test_error: l,
                d: z,
                ng_front: z,
                ns: z,
            }),
            outputs: Box::new(Outputs {
                p: z,
                p_error: z,
                ng: z,
                s: z,
                t: z,
                n: z,
                wo_local: z,
                front: [0; COL],
                above: [0; COL],
            }),
            facts: Vec::new(),
        }
    }
}

impl SurfaceLanes {
    /// Reads the triangles of the first `n` (at most [`WAVE_SIZE`](super::wave::WAVE_SIZE)) rows of `hits`, hit along
    /// the directions of `rays`, and runs the kernel over them.
    pub fn build(
        &mut self,
        scene: &Scene,
        triangles: &mut TriangleTable,
        hits: &HitBatch,
        rays: &RayBatch,
        n: usize,
    ) {
        assert!(n <= LANES);
        let l = &mut *self.inputs;
        l.len = n;
        l.u[..n].copy_from_slice(&hits.u[..n]);
        l.v[..n].copy_from_slice(&hits.v[..n]);
        for (c, r) in l.d.iter_mut().zip([&rays.dx, &rays.dy, &rays.dz]) {
            c[..n].copy_from_slice(&r[..n]);
        }
        self.facts.resize(n, TriangleFacts::PLACEHOLDER);
        let facts_out = &mut self.facts[..n];
        for (j, &t) in hits.triangle[..n].iter().enumerate() {
            if t == HitBatch::MISS {
                continue;
            }
            if let Some(k) = sphere_of(t) {
                // Built by `sphere_surface_hit` at shading; its facts give the kind now.
                facts_out[j] = sphere_facts(scene, k as usize);
                continue;
            }
            let t = t as usize;
            let facts = triangles.facts_memoised(scene, t);
            let ns = if facts.flat {
                facts.ng_front
            } else {
                scene.mesh.shading_normal(t, l.u[j], l.v[j])
            };
            let put = |c: &mut Col3, v: Vec3| (c[0][j], c[1][j], c[2][j]) = (v.x, v.y, v.z);
            for (c, q) in l.q.iter_mut().zip(scene.mesh.corners(t)) {
                put(c, q);
            }
            put(&mut l.ng_front, facts.ng_front);
            put(&mut l.ns, ns);
            l.test_error[j] = facts.test_error;
            facts_out[j] = facts;
        }
        geometry_lanes(&self.inputs, &mut self.outputs);
    }

    /// The material kind of hit row `i`'s triangle (built by [`Self::build`]).
    #[inline]
    pub fn kind(&self, i: usize) -> MaterialKind {
        self.facts[i].material.kind
    }

    /// The surface hit of hit row `i` on `triangle` (built by [`Self::build`]), bit for bit
    /// [`crate::shading::surface::surface_hit`]'s. The barycentrics are the lanes' copies of the
    /// hit's (read with the other columns, under one bound).
    #[inline]
    pub fn surface(&self, scene: &Scene, i: usize, triangle: u32) -> SurfaceHit {
        let (l, o) = (&*self.inputs, &*self.outputs);
        // `surface_from` reads the hit's triangle and barycentrics, not its distance.
        let hit = Hit {
            t: 0.0,
            triangle,
            u: l.u[i],
            v: l.v[i],
            instance: radiant_geometry::NO_INSTANCE,
        };
        let v = |c: &Col3| Vec3::new(c[0][i], c[1][i], c[2][i]);
        let g = HitGeometry {
            p: v(&o.p),
            p_error: v(&o.p_error),
            ng: v(&o.ng),
            frame: Frame {
                s: v(&o.s),
                t: v(&o.t),
                n: v(&o.n),
            },
            wo_local: v(&o.wo_local),
            wo: -v(&l.d),
            front: o.front[i] != 0,
            above: o.above[i] != 0,
        };
        surface_from(scene, &g, &hit, &self.facts[i])
    }
}

/// The kernel, compiled for the widest SIMD the CPU has ([`LaneIsa::best`]).
fn geometry_lanes(i: &Inputs, o: &mut Outputs) {
    geometry_lanes_on(LaneIsa::best(), i, o);
}

/// [`geometry_lanes`] with the loop compiled for `isa` (the baseline if the CPU lacks it).
fn geometry_lanes_on(isa: LaneIsa, i: &Inputs, o: &mut Outputs) {
    run_on(
        isa,
        #[inline(always)]
        |step| geometry_lanes_loop(i, o, step),
    );
}

/// For each lane, [`hit_geometry`] of its inputs, stored by columns.
#[inline(always)]
fn geometry_lanes_loop(i: &Inputs, o: &mut Outputs, step: usize) {
    // Whole vectors only: lanes past `len` (and miss rows) hold stale but harmless values (no
    // operation here can fault), and their results are never read.
    for j in 0..i.len.next_multiple_of(step).min(LANES) {
        let v = |c: &Col3| Vec3::new(c[0][j], c[1][j], c[2][j]);
        let corners = [v(&i.q[0]), v(&i.q[1]), v(&i.q[2])];
        let g = hit_geometry(
            corners,
            i.u[j],
            i.v[j],
            i.test_error[j],
            v(&i.d),
            v(&i.ng_front),
            v(&i.ns),
        );
        let put = |c: &mut Col3, x: Vec3| (c[0][j], c[1][j], c[2][j]) = (x.x, x.y, x.z);
        put(&mut o.p, g.p);
        put(&mut o.p_error, g.p_error);
        put(&mut o.ng, g.ng);
        put(&mut o.s, g.frame.s);
        put(&mut o.t, g.frame.t);
        put(&mut o.n, g.frame.n);
        put(&mut o.wo_local, g.wo_local);
        o.front[j] = u32::from(g.front);
        o.above[j] = u32::from(g.above);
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
        // Random lanes exercise both sides and both horizons.
        let mut r = test_numbers(0x2545_f491_4f6c_dd1d);
        let mut lanes = SurfaceLanes::default();
        let i = &mut *lanes.inputs;
        let [q0, q1, q2] = &mut i.q;
        for c in [q0, q1, q2, &mut i.d, &mut i.ng_front, &mut i.ns] {
            c.iter_mut().flatten().for_each(|v| *v = r());
        }
        for c in [&mut i.u, &mut i.v, &mut i.test_error] {
            c.iter_mut().for_each(|v| *v = 0.5 * (r() + 1.0));
        }
        i.len = LANES - 3;
        let mut other = SurfaceLanes::default();
        geometry_lanes_on(isa, &lanes.inputs, &mut lanes.outputs);
        geometry_lanes_loop(&lanes.inputs, &mut other.outputs, 8);
        let (a, b) = (&*lanes.outputs, &*other.outputs);
        for j in 0..LANES - 3 {
            assert_eq!(
                (a.front[j], a.above[j]),
                (b.front[j], b.above[j]),
                "lane {j}"
            );
            for k in 0..3 {
                let bits = |c: &Col3| c[k][j].to_bits();
                for (x, y) in [
                    (&a.p, &b.p),
                    (&a.p_error, &b.p_error),
                    (&a.ng, &b.ng),
                    (&a.s, &b.s),
                    (&a.t, &b.t),
                    (&a.n, &b.n),
                    (&a.wo_local, &b.wo_local),
                ] {
                    assert_eq!(bits(x), bits(y), "lane {j}");
                }
            }
        }
        let some = |f: &[u32]| {
            let f = &f[..LANES - 3];
            f.iter().any(|&v| v != 0) && f.contains(&0)
        };
        assert!(some(&a.front) && some(&a.above), "one-sided test data");
    }
}
