//! [`Instances`]: a two-level BVH. A top-level binary tree over the world bounds of instances,
//! each an affine world-from-object transform of one shared bottom-level [`Bvh`] (a
//! prototype), so a thousand copies of a mesh hold its triangles once (Mitsuba 3's
//! `shapegroup` and `instance`; Embree's instanced scenes; pbrt-v4's `BVHAggregate` over
//! `TransformedPrimitive`s, §7.1.2).
//!
//! A query walks the top tree; at an instance leaf it carries the ray into object space
//! (origin as a point, direction as a vector, the same `[tmin, tmax]`: an affine map keeps the
//! ray's parameter, so object-space distances compare with world ones) and asks the
//! prototype, with `tmax` shortened to the closest hit so far.

use glam::{Affine3A, Vec3};
use obvhs::aabb::Aabb;
use obvhs::ploc::PlocBuilder;

use crate::soa::HOLE;
use crate::{BuildError, Bvh, Hit, Ray, gamma};

/// A node of the top-level binary tree (obvhs's `Bvh2Node`, copied into a compact row):
/// `count == 0` marks an inner node whose children are `first` and `first + 1`; otherwise
/// a leaf of `order[first .. first + count]`.
#[derive(Clone, Copy, Debug)]
struct TopNode {
    min: Vec3,
    max: Vec3,
    first: u32,
    count: u32,
}

/// The closest hit of a ray on an instance: `hit` as the prototype reports it (its triangle
/// id is the prototype's own, its `t` on the world ray's parameter; its `instance` set) and
/// the instance's index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InstanceHit {
    /// The prototype's hit (object-space triangle id and barycentrics; world `t`).
    pub hit: Hit,
    /// The instance, an index into the transforms given to [`Instances::build`].
    pub instance: u32,
}

/// Why a set of instances could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum InstanceError {
    /// An instance names a prototype that does not exist.
    NoSuchPrototype {
        /// The instance.
        instance: usize,
        /// The prototype it names.
        prototype: u32,
        /// How many prototypes there are.
        count: usize,
    },
    /// An instance's transform is not finite or not invertible.
    SingularTransform {
        /// The instance.
        instance: usize,
    },
    /// The top-level tree is deeper than its stack.
    TooDeep(BuildError),
}

impl std::fmt::Display for InstanceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoSuchPrototype {
                instance,
                prototype,
                count,
            } => write!(
                f,
                "instance {instance} names prototype {prototype}, but there are only {count}"
            ),
            Self::SingularTransform { instance } => write!(
                f,
                "instance {instance}'s transform is not finite or not invertible"
            ),
            Self::TooDeep(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for InstanceError {}

/// The deepest top-level tree the fixed traversal stack holds.
const TOP_STACK: usize = 64;

/// Instances of shared prototypes under one top-level tree.
///
/// Invariants (established by [`Instances::build`]): `to_world`, `to_object` and `prototype`
/// have one row per instance, `to_object[i]` is the inverse of `to_world[i]` and both are
/// finite; every `prototype[i]` indexes `prototypes`; `top` is a binary tree of depth below
/// `TOP_STACK` (64) whose leaves cover `order`, a permutation of the instances, and whose boxes
/// contain the world bounds of their instances (conservatively rounded).
#[derive(Clone, Debug)]
pub struct Instances {
    prototypes: Vec<Bvh>,
    to_world: Vec<Affine3A>,
    to_object: Vec<Affine3A>,
    prototype: Vec<u32>,
    top: Vec<TopNode>,
    order: Vec<u32>,
}

/// The object-space bounds of a prototype's triangles (`None` when it has none).
fn prototype_bounds(bvh: &Bvh) -> Option<(Vec3, Vec3)> {
    let soa = bvh.triangles();
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for slot in 0..soa.len() {
        if soa.original_id(slot) == HOLE {
            continue;
        }
        for corner in 0..3 {
            let p = soa.vertex(slot, corner);
            (lo, hi) = (lo.min(p), hi.max(p));
        }
    }
    (lo.cmple(hi).all()).then_some((lo, hi))
}

/// The world box of the object box `[lo, hi]` under `m`: its eight corners transformed, grown
/// by each corner's rounding bound (pbrt-v4's `Transform::operator()(Point3fi)`, §6.8.4).
fn world_bounds(m: &Affine3A, lo: Vec3, hi: Vec3) -> (Vec3, Vec3) {
    let (mut wlo, mut whi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for k in 0..8 {
        let c = Vec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let (p, e) = transform_point_with_error(m, c, Vec3::ZERO);
        (wlo, whi) = (wlo.min(p - e), whi.max(p + e));
    }
    (wlo, whi)
}

/// `m` applied to the point `p` whose coordinates are known to within `p_error`: the rounded
/// image and a conservative bound of its error, γ₃·(|M|·|p| + |t|) + (1 + γ₃)·|M|·p_error
/// (pbrt-v4 §6.8.4, `Transform::operator()(Point3fi)`; three products and two sums per
/// coordinate, plus the translation).
#[inline]
pub fn transform_point_with_error(m: &Affine3A, p: Vec3, p_error: Vec3) -> (Vec3, Vec3) {
    let image = m.transform_point3(p);
    let abs = glam::Mat3::from_cols(
        Vec3::from(m.matrix3.x_axis).abs(),
        Vec3::from(m.matrix3.y_axis).abs(),
        Vec3::from(m.matrix3.z_axis).abs(),
    );
    let g3 = gamma(3);
    let rounding = g3 * (abs * p.abs() + Vec3::from(m.translation).abs());
    let carried = (1.0 + g3) * (abs * p_error);
    // Grown once more by γ₁ for the rounding of this very bound (its sums and products).
    (image, (rounding + carried) * (1.0 + gamma(2)))
}

impl Instances {
    /// The two-level tree over instance `i` = prototype `prototype[i]` placed by `to_world[i]`
    /// (world from object). Prototypes without triangles and instances of them are kept (they
    /// are never hit). Errors name the instance: a missing prototype, a transform that is not
    /// finite or not invertible.
    pub fn build(
        prototypes: Vec<Bvh>,
        to_world: &[Affine3A],
        prototype: &[u32],
    ) -> Result<Self, InstanceError> {
        assert_eq!(
            to_world.len(),
            prototype.len(),
            "one prototype per transform"
        );
        let bounds: Vec<Option<(Vec3, Vec3)>> = prototypes.iter().map(prototype_bounds).collect();
        let mut to_object = Vec::with_capacity(to_world.len());
        let mut boxes = Vec::with_capacity(to_world.len());
        for (i, (m, &p)) in to_world.iter().zip(prototype).enumerate() {
            let Some(b) = bounds.get(p as usize) else {
                return Err(InstanceError::NoSuchPrototype {
                    instance: i,
                    prototype: p,
                    count: prototypes.len(),
                });
            };
            let inv = m.inverse();
            if !m.is_finite() || !inv.is_finite() || m.matrix3.determinant() == 0.0 {
                return Err(InstanceError::SingularTransform { instance: i });
            }
            to_object.push(inv);
            // An empty prototype gets an empty (inverted) box, which no ray enters.
            boxes.push(match b {
                Some((lo, hi)) => world_bounds(m, *lo, *hi),
                None => (Vec3::INFINITY, Vec3::NEG_INFINITY),
            });
        }
        let (top, order) = build_top(&boxes)?;
        Ok(Self {
            prototypes,
            to_world: to_world.to_vec(),
            to_object,
            prototype: prototype.to_vec(),
            top,
            order,
        })
    }

    /// Number of instances.
    pub fn len(&self) -> usize {
        self.to_world.len()
    }

    /// Whether there are no instances.
    pub fn is_empty(&self) -> bool {
        self.to_world.is_empty()
    }

    /// Instance `i`'s world-from-object transform.
    pub fn to_world(&self, i: u32) -> &Affine3A {
        &self.to_world[i as usize]
    }

    /// Instance `i`'s object-from-world transform (the inverse of [`Self::to_world`]).
    pub fn to_object(&self, i: u32) -> &Affine3A {
        &self.to_object[i as usize]
    }

    /// The prototype instance `i` places.
    pub fn prototype_of(&self, i: u32) -> u32 {
        self.prototype[i as usize]
    }

    /// The bottom-level trees.
    pub fn prototypes(&self) -> &[Bvh] {
        &self.prototypes
    }

    /// Heap bytes: the prototypes' [`Bvh::memory_bytes`], the top tree and the transforms.
    pub fn memory_bytes(&self) -> usize {
        self.prototypes.iter().map(Bvh::memory_bytes).sum::<usize>()
            + self.prototypes.capacity() * size_of::<Bvh>()
            + self.top.capacity() * size_of::<TopNode>()
            + self.order.capacity() * 4
            + (self.to_world.capacity() + self.to_object.capacity()) * size_of::<Affine3A>()
            + self.prototype.capacity() * 4
    }

    /// The ray in instance `i`'s object space: origin as a point, direction as a vector, the
    /// same interval (so object-space `t` is world `t`, up to the transform's rounding).
    #[inline(always)]
    fn object_ray(&self, i: usize, ray: &Ray, tmax: f32) -> Ray {
        let m = &self.to_object[i];
        Ray {
            origin: m.transform_point3(ray.origin),
            direction: m.transform_vector3(ray.direction),
            tmin: ray.tmin,
            tmax,
        }
    }

    /// The closest instance hit in `[ray.tmin, ray.tmax]`, or `None`. On exactly equal
    /// distances the instance met first in the top tree's fixed order wins (deterministic).
    pub fn intersect(&self, ray: &Ray) -> Option<InstanceHit> {
        let mut best: Option<InstanceHit> = None;
        let mut tmax = ray.tmax;
        self.walk(ray, &mut tmax, |i, t| {
            let r = self.object_ray(i, ray, t);
            let h = self.prototypes[self.prototype[i] as usize].intersect(&r)?;
            // `intersect` accepts t == tmax; keep the first of equal hits.
            if best.is_some_and(|b| h.t >= b.hit.t) {
                return None;
            }
            best = Some(InstanceHit {
                hit: Hit {
                    instance: i as u32,
                    ..h
                },
                instance: i as u32,
            });
            Some(h.t)
        });
        best
    }

    /// Whether any instance is hit in `[ray.tmin, ray.tmax]`.
    pub fn occluded(&self, ray: &Ray) -> bool {
        let mut found = false;
        let mut tmax = ray.tmax;
        self.walk(ray, &mut tmax, |i, t| {
            let r = self.object_ray(i, ray, t);
            if self.prototypes[self.prototype[i] as usize].occluded(&r) {
                found = true;
                // Stop: a negative bound ends the walk.
                return Some(f32::NEG_INFINITY);
            }
            None
        });
        found
    }

    /// Visits the instances whose boxes `ray` enters within `[tmin, *tmax]`, nearer child
    /// first; `visit(i, tmax)` returns a shorter `tmax` when it found a closer hit.
    #[inline]
    fn walk(&self, ray: &Ray, tmax: &mut f32, mut visit: impl FnMut(usize, f32) -> Option<f32>) {
        if self.top.is_empty() || !ray.is_valid() {
            return;
        }
        let inv = ray.direction.recip();
        // Depth-first, nearer child last: at most one pending sibling per level.
        let mut stack = [0u32; 2 * TOP_STACK];
        let mut len = 1;
        while len > 0 {
            len -= 1;
            let node = self.top[stack[len] as usize];
            if slab_entry(&node, ray.origin, inv, ray.tmin, *tmax).is_none() {
                continue;
            }
            if node.count > 0 {
                for &i in &self.order[node.first as usize..(node.first + node.count) as usize] {
                    if let Some(t) = visit(i as usize, *tmax) {
                        *tmax = t;
                        if t < ray.tmin {
                            return;
                        }
                    }
                }
                continue;
            }
            let (a, b) = (node.first, node.first + 1);
            let ta = slab_entry(&self.top[a as usize], ray.origin, inv, ray.tmin, *tmax);
            let tb = slab_entry(&self.top[b as usize], ray.origin, inv, ray.tmin, *tmax);
            // Push the farther first so the nearer pops first.
            match (ta, tb) {
                (Some(x), Some(y)) => {
                    let (near, far) = if y < x { (b, a) } else { (a, b) };
                    stack[len] = far;
                    stack[len + 1] = near;
                    len += 2;
                }
                (Some(_), None) => {
                    stack[len] = a;
                    len += 1;
                }
                (None, Some(_)) => {
                    stack[len] = b;
                    len += 1;
                }
                (None, None) => {}
            }
        }
    }
}

/// The distance at which the ray enters `node`'s box within `[tmin, tmax]`, or `None`. The far
/// distance is grown by 1 + 2γ₃ so rounding never culls a box the ray touches (pbrt-v4 §6.8.2,
/// `Bounds3::IntersectP`); a NaN from 0 · ∞ on a slab plane counts as entering.
#[inline(always)]
fn slab_entry(node: &TopNode, o: Vec3, inv: Vec3, tmin: f32, tmax: f32) -> Option<f32> {
    let t0 = (node.min - o) * inv;
    let t1 = (node.max - o) * inv;
    let near = t0.min(t1);
    let far = t0.max(t1) * (1.0 + 2.0 * gamma(3));
    let enter = near.max_element().max(tmin);
    let exit = far.min_element().min(tmax);
    (enter <= exit).then_some(enter)
}

/// obvhs's PLOC tree over the instance boxes (one instance per leaf), copied into [`TopNode`]s
/// and checked against the stack depth.
fn build_top(boxes: &[(Vec3, Vec3)]) -> Result<(Vec<TopNode>, Vec<u32>), InstanceError> {
    let live: Vec<u32> = (0..boxes.len() as u32)
        .filter(|&i| boxes[i as usize].0.cmple(boxes[i as usize].1).all())
        .collect();
    if live.is_empty() {
        return Ok((Vec::new(), Vec::new()));
    }
    let aabbs: Vec<Aabb> = live
        .iter()
        .map(|&i| Aabb::new(boxes[i as usize].0.into(), boxes[i as usize].1.into()))
        .collect();
    let params = crate::BuildPreset::Medium.params();
    let bvh2 = PlocBuilder::with_capacity(aabbs.len()).build(
        params.ploc_search_distance,
        &aabbs,
        (0..aabbs.len() as u32).collect(),
        params.sort_precision,
        params.search_depth_threshold,
    );
    let top: Vec<TopNode> = bvh2
        .nodes
        .iter()
        .map(|n| TopNode {
            min: n.aabb.min.into(),
            max: n.aabb.max.into(),
            first: n.first_index,
            count: n.prim_count,
        })
        .collect();
    let order = bvh2
        .primitive_indices
        .iter()
        .map(|&k| live[k as usize])
        .collect();
    let depth = depth_of(&top, 0);
    if depth >= TOP_STACK {
        return Err(InstanceError::TooDeep(BuildError::TooDeep {
            depth,
            max: TOP_STACK - 1,
        }));
    }
    Ok((top, order))
}

/// Depth of the subtree at `node` (a leaf is 1).
fn depth_of(top: &[TopNode], node: u32) -> usize {
    let n = top[node as usize];
    if n.count > 0 {
        1
    } else {
        1 + depth_of(top, n.first).max(depth_of(top, n.first + 1))
    }
}

#[cfg(test)]
mod tests;
