//! Radiant's traversal of the 8-wide BVH ([`Node8`]).
//!
//! A node test checks the ray against all eight child boxes at once ([`NodeTest::hits`]): the
//! slab test with the near and far plane of each axis chosen by the ray's direction signs
//! (Williams et al. 2005), widened so that it never misses a box the watertight triangle test
//! could hit inside ([`BoxRay`]). The portable kernel ([`scalar`]) does it one child at a time,
//! the AVX2 kernel ([`avx2`]) in one step; both evaluate exactly the same f32 operations in the
//! same order, so they visit the same nodes and report bit-identical hits.
//!
//! The walk ([`walk`]) descends into the nearest hit child and keeps the others on a stack
//! sorted by entry distance ([`stack`]), as Embree's single-ray traversal does (Wald et al.
//! 2014); a popped entry farther than the closest hit so far is skipped. (Occlusion queries push
//! the children unsorted, which measured cheaper.) A node's hit leaves are tested right away:
//! a leaf is up to eight triangles in one [`TriangleSoA`] block, and the AVX2 kernel tests a
//! block in one 8-wide step.

mod boxray;
mod leaf;
mod prefetch;
mod ray_columns;
mod scalar;
mod stack;
mod tile;
mod walk;

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2;

pub(crate) use boxray::BoxRay;
pub(crate) use leaf::{Best, TriQuery};
pub(crate) use ray_columns::TILE;
pub(crate) use scalar::Scalar;
pub(crate) use tile::{RayTile, any_tile, closest_tile};
pub(crate) use walk::{any_hit, closest_hit};

use crate::node::Node8;
use crate::soa::{BLOCK, TriangleSoA};
use crate::sphere::Sphere;
use crate::sphere::columns::{SphereRays, closest_spheres, spheres_occlude};
use crate::{Hit, Ray};

/// The deepest tree traversal supports; the build rejects deeper trees. Each level keeps at
/// most seven children on the stack, so the fixed stack never overflows. Well-built trees are 5–15 deep;
/// obvhs builds far deeper chains for meshes at extreme scales (depth 181 was seen for 200
/// triangles spread over 1e-30), which still trace correctly. The stack is not initialised per
/// ray, so its size costs nothing.
pub const MAX_DEPTH: usize = 256;

/// Which node-test implementation traversal uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// Portable code, one child box at a time.
    Scalar,
    /// All eight child boxes in one step with 256-bit AVX2 (x86-64 only).
    Avx2,
}

impl Kernel {
    /// Whether this CPU can run the kernel.
    pub fn is_supported(self) -> bool {
        match self {
            Self::Scalar => true,
            Self::Avx2 => avx2_supported(),
        }
    }

    /// The fastest kernel this CPU supports.
    pub fn best() -> Self {
        if avx2_supported() {
            Self::Avx2
        } else {
            Self::Scalar
        }
    }
}

/// A supported kernel, holding the proof of CPU support where one is needed.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Dispatch {
    /// [`Kernel::Scalar`].
    Scalar,
    /// [`Kernel::Avx2`], with its detection token.
    #[cfg(target_arch = "x86_64")]
    Avx2(avx2::Avx2),
}

impl Dispatch {
    /// The kernel, if this CPU supports it.
    pub fn new(kernel: Kernel) -> Option<Self> {
        match kernel {
            Kernel::Scalar => Some(Self::Scalar),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => avx2::Avx2::detect().map(Self::Avx2),
            #[cfg(not(target_arch = "x86_64"))]
            Kernel::Avx2 => None,
        }
    }

    /// Which kernel this is.
    pub fn kernel(self) -> Kernel {
        match self {
            Self::Scalar => Kernel::Scalar,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(_) => Kernel::Avx2,
        }
    }

    /// Closest hit.
    #[inline]
    pub fn closest(self, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
        match self {
            Self::Scalar => closest_hit(Scalar, nodes, tris, ray),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.closest(nodes, tris, ray),
        }
    }

    /// Any hit.
    #[inline]
    pub fn occluded(self, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> bool {
        match self {
            Self::Scalar => any_hit(Scalar, nodes, tris, ray),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.occluded(nodes, tris, ray),
        }
    }

    /// Closest hit of each ray of `tile` into `out[..tile.len]`: the same answers as
    /// [`Dispatch::closest`] ray by ray, the whole tile traced in one call of the kernel (no
    /// call, dispatch or stack-frame setup per ray; the box-test constants as columns).
    #[inline]
    pub fn closest_tile(
        self,
        nodes: &[Node8],
        tris: &TriangleSoA,
        tile: &mut RayTile,
        out: &mut [Option<Hit>; TILE],
    ) {
        match self {
            Self::Scalar => closest_tile(Scalar, nodes, tris, tile, out),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.closest_tile(nodes, tris, tile, out),
        }
    }

    /// Occlusion of each ray of `tile` (bit `j` for ray `j`): [`Dispatch::occluded`] ray by
    /// ray, the tile traced in one call of the kernel.
    #[inline]
    pub fn occluded_tile(self, nodes: &[Node8], tris: &TriangleSoA, tile: &mut RayTile) -> u64 {
        match self {
            Self::Scalar => any_tile(Scalar, nodes, tris, tile),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.occluded_tile(nodes, tris, tile),
        }
    }
}

impl Dispatch {
    /// [`closest_spheres`]: the nearest sphere hit of each ray of a tile (the loops compiled
    /// for the kernel's ISA, the same bits).
    #[inline]
    pub fn closest_spheres(
        self,
        spheres: &[Sphere],
        rays: &SphereRays<'_>,
        found: &mut [bool; TILE],
        t: &mut [f32; TILE],
        id: &mut [u32; TILE],
    ) {
        match self {
            Self::Scalar => closest_spheres(spheres, rays, found, t, id),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.closest_spheres(spheres, rays, found, t, id),
        }
    }

    /// [`spheres_occlude`]: bit `j` set when ray `j` of a tile hits a sphere.
    #[inline]
    pub fn spheres_occlude(self, spheres: &[Sphere], rays: &SphereRays<'_>) -> u64 {
        match self {
            Self::Scalar => spheres_occlude(spheres, rays),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.spheres_occlude(spheres, rays),
        }
    }
}

fn avx2_supported() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        avx2::Avx2::detect().is_some()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// A kernel: how to test the eight children of a node, and the triangles of a leaf.
pub(crate) trait NodeTest: Copy {
    /// Bit `i` is set when child lane `i`'s box overlaps the ray's `[tmin, tmax]` (`tmax`
    /// already in the box test's scaled units, see [`BoxRay`]); `dist[i]` is then that child's
    /// (widened) entry distance. Other lanes of `dist` hold unspecified values.
    ///
    /// `NONNEG` promises `ray.tmin >= 0`: every entry distance is then at least 0, the widening
    /// `e - |e| * SLACK` of an entry `e` equals `e * (1 - SLACK)`, and the widening of an exit
    /// `x >= 0` equals `x * (1 + SLACK)` (`1 ∓ SLACK` are exact and each form rounds the same
    /// exact value once); a negative exit gives a miss with either form. So the kernels may
    /// widen with one multiply and report the same bits.
    fn hits<const NONNEG: bool>(
        self,
        node: &Node8,
        ray: &BoxRay,
        tmax: f32,
        dist: &mut [f32; 8],
    ) -> u32;

    /// [`RayTile::fill_columns`]: the per-ray constants of a tile, as column kernels.
    #[inline(always)]
    fn fill_columns(self, tile: &mut RayTile) {
        tile.fill_columns();
    }

    /// Folds the hits of lanes `lanes` (bit `i` for lane `i`) of block `block` into `best`.
    #[inline(always)]
    fn closest_in(self, q: &TriQuery, block: usize, lanes: u32, best: &mut Best) {
        leaf::closest_in(q, block * BLOCK, lanes, best);
    }

    /// Whether any lane in `lanes` of block `block` is hit in `[tmin, tmax]`.
    #[inline(always)]
    fn any_in(self, q: &TriQuery, block: usize, lanes: u32, tmax: f32) -> bool {
        leaf::any_in(q, block * BLOCK, lanes, tmax)
    }
}

#[cfg(test)]
mod tests;
