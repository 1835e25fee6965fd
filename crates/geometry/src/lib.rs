//! radiant-geometry: Radiant's ray engine.
//!
//! - [`Bvh::build`] takes positions and triangle indices, validates them ([`BuildError`]),
//!   builds the tree with obvhs (PLOC and reinsertion; the [`BuildPreset`] is the
//!   speed/quality knob), collapses it into 8-wide nodes with exact f32 child boxes and leaves
//!   of up to eight triangles (by default Radiant's own largest-area collapse of the binary
//!   tree; [`Bvh::build_with`] also offers obvhs's CWBVH, [`WideCollapse`]), and gathers the
//!   triangles into leaf order as f32 columns, cut into blocks of eight slots
//!   ([`TriangleSoA`]) with every leaf inside one block.
//! - Traversal is Radiant's own: a portable kernel and an AVX2 kernel that tests all eight
//!   children of a node, and the triangles of a leaf, in one step; chosen at run time
//!   ([`Kernel`]) and bit-identical.
//! - The triangle test is watertight (Woop, Benthin and Wald 2013, [`triangle`]).
//! - Analytic [`Sphere`]s ([`Bvh::with_spheres`]): an f64 quadratic without cancellation and
//!   an error-bounded, re-projected hit point ([`Sphere::hit_point`], pbrt-v4 §6.2, §6.8);
//!   the same queries find the closest of both kinds, sphere hits tagged with [`SPHERE_ID`].
//! - [`Instances`]: a two-level BVH, a top tree over instance bounds whose leaves carry the
//!   ray into the object space of one shared bottom-level [`Bvh`] (a prototype).
//! - Queries: [`Bvh::intersect`], [`Bvh::occluded`], and SoA streams ([`RayBatch`],
//!   [`HitBatch`]) with sequential and rayon variants.
//! - [`offset_ray_origin_with_error`] and [`shadow_ray_with_error`] start secondary rays
//!   without self-intersection, offset by the hit point's error bound ([`barycentric_point`],
//!   pbrt-v4 §6.8.5–6.8.6).
//!
//! Speed against obvhs's stock traversal and Embree is measured by the `geometry` bench of
//! `radiant-benches`; see `docs/benchmarks.md`.
//!
//! ```
//! use glam::vec3;
//! use radiant_geometry::{Bvh, BuildPreset, Ray};
//!
//! let positions = [vec3(0.0, 0.0, 0.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0)];
//! let bvh = Bvh::build(&positions, &[[0, 1, 2]], BuildPreset::Medium)?;
//! let hit = bvh.intersect(&Ray::new(vec3(0.2, 0.2, 1.0), vec3(0.0, 0.0, -1.0))).unwrap();
//! assert_eq!(hit.triangle, 0);
//! assert!((hit.t - 1.0).abs() < 1e-6);
//! # Ok::<(), radiant_geometry::BuildError>(())
//! ```

mod batch;
mod build;
mod bvh;
mod collapse;
mod error;
mod flatten;
mod hugepage;
mod instances;
mod node;
mod offset;
mod preset;
mod ray;
mod soa;
mod sphere;
mod traverse;
pub mod triangle;

#[cfg(test)]
mod testing;

pub use batch::{HitBatch, RayBatch};
pub use bvh::Bvh;
pub use collapse::WideCollapse;
pub use error::BuildError;
pub use instances::{InstanceError, InstanceHit, Instances, transform_point_with_error};
pub use offset::{
    SHADOW_EPSILON, assumed_error, barycentric_point, facing, gamma, next_float_down,
    next_float_up, offset_ray_origin, offset_ray_origin_with_error, shadow_ray,
    shadow_ray_with_error, triangle_test_error,
};
pub use preset::BuildPreset;
pub use ray::{Hit, NO_INSTANCE, Ray, sphere_of};
pub use soa::TriangleSoA;
pub use sphere::{SPHERE_ID, Sphere, SpherePoint};
pub use traverse::{Kernel, MAX_DEPTH};
