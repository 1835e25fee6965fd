//! The AVX2 kernel: all eight children of a node, and all triangles of a leaf, in one
//! 8 × f32 step each.

use core::arch::x86_64::*;

use super::boxray::SLACK;
use super::{
    Best, BoxRay, NodeTest, RayTile, TILE, TriQuery, any_hit, any_tile, closest_hit, closest_tile,
};
use crate::node::Node8;
use crate::soa::{BLOCK, Block, TriangleSoA};
use crate::sphere::Sphere;
use crate::sphere::columns::{SphereRays, closest_spheres, spheres_occlude};
use crate::triangle::TriangleHit;
use crate::{Hit, Ray};

/// Proof that the CPU supports AVX2 and FMA (and POPCNT, LZCNT, BMI1/2, which every AVX2 CPU
/// has and the traversal's bit manipulation uses): the only constructor, [`Avx2::detect`], checks
/// with `is_x86_feature_detected!`. Every `unsafe` call of a `#[target_feature]` function below
/// relies on holding this token.
///
/// `avx512` records whether the CPU also has AVX-512F and AVX-512VL; the batch loops are then
/// run from a second build of the same code with those features enabled. The source and so the
/// IEEE operations are the same (the results are bit-identical); the compiler may then encode
/// the same 256-bit operations with EVEX, use 32 vector registers instead of 16 (the traversal
/// no longer keeps its per-ray constants in stack slots) and compare into mask registers.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2 {
    avx512: bool,
}

impl Avx2 {
    /// The token, if this CPU has AVX2, FMA, POPCNT, LZCNT, BMI1 and BMI2.
    pub fn detect() -> Option<Self> {
        let all = is_x86_feature_detected!("avx2")
            && is_x86_feature_detected!("fma")
            && is_x86_feature_detected!("popcnt")
            && is_x86_feature_detected!("lzcnt")
            && is_x86_feature_detected!("bmi1")
            && is_x86_feature_detected!("bmi2");
        let avx512 = is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl");
        all.then_some(Self { avx512 })
    }

    /// The same token, using the AVX2-only build even where AVX-512 is available (tests
    /// compare the two builds).
    #[cfg(test)]
    pub fn without_avx512(self) -> Self {
        Self { avx512: false }
    }

    /// Whether the tile loops run the AVX-512 build (tests report which builds they compared).
    #[cfg(test)]
    pub fn has_avx512(self) -> bool {
        self.avx512
    }

    /// [`super::Dispatch::closest_spheres`] compiled with AVX2.
    pub fn closest_spheres(
        self,
        spheres: &[Sphere],
        rays: &SphereRays<'_>,
        found: &mut [bool; TILE],
        t: &mut [f32; TILE],
        id: &mut [u32; TILE],
    ) {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { closest_spheres_avx2(spheres, rays, found, t, id) }
    }

    /// [`super::Dispatch::spheres_occlude`] compiled with AVX2.
    pub fn spheres_occlude(self, spheres: &[Sphere], rays: &SphereRays<'_>) -> u64 {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { spheres_occlude_avx2(spheres, rays) }
    }

    /// Closest hit with the AVX2 kernel.
    pub fn closest(self, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { closest_avx2(self, nodes, tris, ray) }
    }

    /// Any hit with the AVX2 kernel.
    pub fn occluded(self, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> bool {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { any_hit_avx2(self, nodes, tris, ray) }
    }

    /// [`super::Dispatch::closest_tile`] with the AVX2 kernel.
    pub fn closest_tile(
        self,
        nodes: &[Node8],
        tris: &TriangleSoA,
        tile: &mut RayTile,
        out: &mut [Option<Hit>; TILE],
    ) {
        if self.avx512 {
            // SAFETY: `avx512` is set only if the CPU has AVX-512F and VL (see `detect`),
            // besides the AVX2 and FMA that `self` proves.
            unsafe { closest_tile_avx512(self, nodes, tris, tile, out) }
        } else {
            // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
            unsafe { closest_tile_avx2(self, nodes, tris, tile, out) }
        }
    }

    /// [`super::Dispatch::occluded_tile`] with the AVX2 kernel.
    pub fn occluded_tile(self, nodes: &[Node8], tris: &TriangleSoA, tile: &mut RayTile) -> u64 {
        if self.avx512 {
            // SAFETY: as in `closest_tile`.
            unsafe { any_tile_avx512(self, nodes, tris, tile) }
        } else {
            // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
            unsafe { any_tile_avx2(self, nodes, tris, tile) }
        }
    }
}

/// The whole traversal compiled with AVX2 enabled.
///
/// The kernels below are `#[inline(always)] unsafe fn`s without `#[target_feature]` (the two
/// cannot be combined), free of closures, called only from `Avx2`'s `NodeTest` methods (which
/// hold the detection token) and so always inlined into this function or [`any_hit_avx2`]:
/// their intrinsics are compiled with AVX2 enabled. With `#[target_feature] #[inline]` kernels
/// LLVM's inlining was seen to change between builds, and with it the cost per ray. Safety
/// contract of every kernel: the CPU has the features [`Avx2::detect`] checks.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn closest_avx2(k: Avx2, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
    closest_hit(k, nodes, tris, ray)
}

/// The whole any-hit traversal compiled with AVX2 enabled.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn any_hit_avx2(k: Avx2, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> bool {
    any_hit(k, nodes, tris, ray)
}

/// The closest-hit loop over a tile compiled with AVX2 enabled: the column kernel of the
/// box-test constants is vectorised with it.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn closest_tile_avx2(
    k: Avx2,
    nodes: &[Node8],
    tris: &TriangleSoA,
    tile: &mut RayTile,
    out: &mut [Option<Hit>; TILE],
) {
    closest_tile(k, nodes, tris, tile, out)
}

/// The any-hit loop over a tile compiled with AVX2 enabled.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn any_tile_avx2(k: Avx2, nodes: &[Node8], tris: &TriangleSoA, tile: &mut RayTile) -> u64 {
    any_tile(k, nodes, tris, tile)
}

/// [`closest_tile_avx2`] compiled with AVX-512F and VL enabled too (see [`Avx2`]).
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2,avx512f,avx512vl")]
fn closest_tile_avx512(
    k: Avx2,
    nodes: &[Node8],
    tris: &TriangleSoA,
    tile: &mut RayTile,
    out: &mut [Option<Hit>; TILE],
) {
    closest_tile(k, nodes, tris, tile, out)
}

/// [`any_tile_avx2`] compiled with AVX-512F and VL enabled too (see [`Avx2`]).
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2,avx512f,avx512vl")]
fn any_tile_avx512(k: Avx2, nodes: &[Node8], tris: &TriangleSoA, tile: &mut RayTile) -> u64 {
    any_tile(k, nodes, tris, tile)
}

/// The sphere column loops (`crate::sphere::columns`) compiled with AVX2 (four f64 lanes),
/// also for the AVX-512 build, for the reason `fill_columns_avx2` gives. The same IEEE
/// operations as the baseline build (Rust does not contract them into FMAs): the same bits.
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
fn closest_spheres_avx2(
    spheres: &[Sphere],
    rays: &SphereRays<'_>,
    found: &mut [bool; TILE],
    t: &mut [f32; TILE],
    id: &mut [u32; TILE],
) {
    closest_spheres(spheres, rays, found, t, id)
}

/// [`closest_spheres_avx2`] for occlusion.
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
fn spheres_occlude_avx2(spheres: &[Sphere], rays: &SphereRays<'_>) -> u64 {
    spheres_occlude(spheres, rays)
}

/// A tile's column kernels compiled with AVX2 only, also for the AVX-512 build, and kept out
/// of line: with AVX-512 enabled LLVM vectorised them with 512-bit registers, and on this
/// Intel core family 512-bit operations in flight shut down one of the three vector ports
/// that the (256-bit) traversal uses. The same IEEE operations either way (same bits).
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
fn fill_columns_avx2(tile: &mut RayTile) {
    tile.fill_columns()
}

impl NodeTest for Avx2 {
    #[inline(always)]
    fn hits<const NONNEG: bool>(
        self,
        node: &Node8,
        ray: &BoxRay,
        tmax: f32,
        dist: &mut [f32; 8],
    ) -> u32 {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { hits_avx2::<NONNEG>(node, ray, tmax, dist) }
    }

    #[inline(always)]
    fn fill_columns(self, tile: &mut RayTile) {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { fill_columns_avx2(tile) }
    }

    #[inline(always)]
    fn closest_in(self, q: &TriQuery, block: usize, lanes: u32, best: &mut Best) {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { closest_in_avx2(q, block, lanes, best) }
    }

    #[inline(always)]
    fn any_in(self, q: &TriQuery, block: usize, lanes: u32, tmax: f32) -> bool {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { any_in_avx2(q, block, lanes, tmax) }
    }
}

/// The `Node8::bounds` row at byte offset `offset` in `node` as eight lanes.
///
/// # Safety
/// The CPU supports AVX2 (see [`closest_avx2`]), and `offset` is one of [`BoxRay::offsets`].
#[inline(always)]
unsafe fn bounds8(node: &Node8, offset: usize) -> __m256 {
    debug_assert!(offset.is_multiple_of(32) && offset < 6 * 32);
    // SAFETY: AVX2 is available (the caller's contract). `offset` is `32 * row` with
    // `row < 6` (`BoxRay`'s invariant), the offset of `node.bounds[row]` (`bounds` is the first
    // field of the `repr(C)` `Node8`): 8 f32s (32 bytes) at a multiple of 32 bytes into a
    // 64-byte aligned `Node8`, so the aligned load reads exactly them. (A byte offset rather
    // than a checked index: the rows come from a table whose bound the compiler cannot see.)
    unsafe {
        _mm256_load_ps(
            (node as *const Node8)
                .cast::<u8>()
                .add(offset)
                .cast::<f32>(),
        )
    }
}

/// `row * inv + shift` for the eight lanes of the bounds row at byte offset `offset`: one plane
/// distance per child.
///
/// # Safety
/// The CPU supports AVX2 and FMA, and `offset` is one of [`BoxRay::offsets`].
#[inline(always)]
unsafe fn plane(node: &Node8, offset: usize, inv: f32, shift: f32) -> __m256 {
    // SAFETY: AVX2 and FMA are available and `offset` is a row's (the caller's contract).
    unsafe {
        _mm256_fmadd_ps(
            bounds8(node, offset),
            _mm256_set1_ps(inv),
            _mm256_set1_ps(shift),
        )
    }
}

/// The slab test of all eight children ([`super::Scalar`]'s `hits`, lane for lane the same
/// operations: one FMA per plane, `maxps`/`minps` in the same nesting, the widening by
/// [`SLACK`] as one FMA each, or with `NONNEG` one multiply each, as the scalar kernel does it).
/// FMA rounds once like scalar `mul_add`; `maxps`/`minps` pick
/// their second operand when unordered, as the scalar `max_ps`/`min_ps` do, and `_CMP_LE_OQ`
/// is false on NaN like scalar `<=`, so the mask and the distances are the scalar kernel's bits.
///
/// # Safety
/// The CPU supports AVX2 and FMA.
#[inline(always)]
unsafe fn hits_avx2<const NONNEG: bool>(
    node: &Node8,
    ray: &BoxRay,
    tmax: f32,
    dist: &mut [f32; 8],
) -> u32 {
    let r = ray.offsets();
    let (i, n, f) = (&ray.inv, &ray.near_shift, &ray.far_shift);
    // SAFETY: AVX2 and FMA are available (the caller's contract), `ray.offsets` are row offsets
    // as `plane` requires; `dist` is [f32; 8], 32
    // bytes, and `storeu` has no alignment need.
    unsafe {
        let entry = _mm256_max_ps(
            _mm256_max_ps(plane(node, r[0], i[0], n[0]), plane(node, r[1], i[1], n[1])),
            _mm256_max_ps(plane(node, r[2], i[2], n[2]), _mm256_set1_ps(ray.tmin)),
        );
        let exit = _mm256_min_ps(
            _mm256_min_ps(plane(node, r[3], i[0], f[0]), plane(node, r[4], i[1], f[1])),
            _mm256_min_ps(plane(node, r[5], i[2], f[2]), _mm256_set1_ps(tmax)),
        );
        let (entry, exit) = if NONNEG {
            // `tmin >= 0`: the same bits with one multiply each (see `NodeTest::hits`).
            (
                _mm256_mul_ps(entry, _mm256_set1_ps(1.0 - SLACK)),
                _mm256_mul_ps(exit, _mm256_set1_ps(1.0 + SLACK)),
            )
        } else {
            let abs = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
            let slack = _mm256_set1_ps(SLACK);
            (
                _mm256_fnmadd_ps(_mm256_and_ps(entry, abs), slack, entry),
                _mm256_fmadd_ps(_mm256_and_ps(exit, abs), slack, exit),
            )
        };
        _mm256_storeu_ps(dist.as_mut_ptr(), entry);
        _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(entry, exit)) as u32
    }
}

/// The f32 vector operations the triangle test needs, implemented for 8 lanes (`__m256`):
/// the test then reads like the scalar one. Every operation is the lane-wise IEEE operation
/// (or comparison, with the same predicate), so each lane gives the scalar test's bits.
/// (A 4-lane SSE instantiation for leaves in one half of a block was tried: it halves the
/// vector micro-operations of such a test on CPUs that split 256-bit operations (AMD Zen 1),
/// but its dispatch cost more than it saved, so it was not kept; docs/benchmarks-history.md.)
///
/// # Safety
/// Every method needs the CPU features of [`Avx2::detect`]; `load` needs 8 readable
/// f32s at `p`, `store` 8 writable f32s at `out`.
trait Simd: Copy {
    unsafe fn load(p: *const f32) -> Self;
    unsafe fn splat(x: f32) -> Self;
    unsafe fn add(self, b: Self) -> Self;
    unsafe fn sub(self, b: Self) -> Self;
    unsafe fn mul(self, b: Self) -> Self;
    unsafe fn div(self, b: Self) -> Self;
    unsafe fn or(self, b: Self) -> Self;
    unsafe fn and(self, b: Self) -> Self;
    /// `!self & b`.
    unsafe fn andnot(self, b: Self) -> Self;
    /// Ordered `==`, `<`, `>`, `>=`, `<=` and unordered `!=` (false, false, false, false,
    /// false and true on NaN, like the scalar operators).
    unsafe fn eq(self, b: Self) -> Self;
    unsafe fn lt(self, b: Self) -> Self;
    unsafe fn gt(self, b: Self) -> Self;
    unsafe fn ge(self, b: Self) -> Self;
    unsafe fn le(self, b: Self) -> Self;
    unsafe fn ne(self, b: Self) -> Self;
    /// The lanes' sign bits.
    unsafe fn mask(self) -> u32;
    /// Writes the lanes to `out[..8]`.
    unsafe fn store(self, out: *mut f32);
}

impl Simd for __m256 {
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self {
        // SAFETY: AVX is available; the caller guarantees 8 readable f32s at `p`.
        unsafe { _mm256_loadu_ps(p) }
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_set1_ps(x) }
    }
    #[inline(always)]
    unsafe fn add(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_add_ps(self, b) }
    }
    #[inline(always)]
    unsafe fn sub(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_sub_ps(self, b) }
    }
    #[inline(always)]
    unsafe fn mul(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_mul_ps(self, b) }
    }
    #[inline(always)]
    unsafe fn div(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_div_ps(self, b) }
    }
    #[inline(always)]
    unsafe fn or(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_or_ps(self, b) }
    }
    #[inline(always)]
    unsafe fn and(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_and_ps(self, b) }
    }
    #[inline(always)]
    unsafe fn andnot(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_andnot_ps(self, b) }
    }
    #[inline(always)]
    unsafe fn eq(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_cmp_ps::<_CMP_EQ_OQ>(self, b) }
    }
    #[inline(always)]
    unsafe fn lt(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self, b) }
    }
    #[inline(always)]
    unsafe fn gt(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self, b) }
    }
    #[inline(always)]
    unsafe fn ge(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(self, b) }
    }
    #[inline(always)]
    unsafe fn le(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(self, b) }
    }
    #[inline(always)]
    unsafe fn ne(self, b: Self) -> Self {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_cmp_ps::<_CMP_NEQ_UQ>(self, b) }
    }
    #[inline(always)]
    unsafe fn mask(self) -> u32 {
        // SAFETY: AVX is available (the trait's contract); register operation only.
        unsafe { _mm256_movemask_ps(self) as u32 }
    }
    #[inline(always)]
    unsafe fn store(self, out: *mut f32) {
        // SAFETY: AVX is available; the caller guarantees 8 writable f32s at `out`.
        unsafe { _mm256_storeu_ps(out, self) }
    }
}

/// Row `row` of a block as eight lanes.
///
/// # Safety
/// The CPU supports AVX2, and `row < 9`.
#[inline(always)]
unsafe fn load_row<V: Simd>(block: &Block, row: usize) -> V {
    debug_assert!(row < 9);
    // SAFETY: AVX2 is available and `row < 9` (the caller's contract), so the row exists; it
    // is 8 f32s, exactly what `load` reads. (Unchecked because the bounds checks of the nine
    // loads per test were measurable.)
    unsafe { V::load(block.coords.get_unchecked(row).as_ptr()) }
}

/// A vertex coordinate sheared into the ray's space: `(p - o) - s * z`.
///
/// # Safety
/// As [`load_row`].
#[inline(always)]
unsafe fn shear<V: Simd>(block: &Block, row: usize, o: V, s: V, z: V) -> V {
    // SAFETY: the caller's contract is `load_row`'s.
    unsafe { load_row::<V>(block, row).sub(o).sub(s.mul(z)) }
}

/// The results of [`test_lanes`]: which lanes hit, which need the scalar f64 fallback (both as
/// bit masks over the block's eight lanes), and per tested lane `t` and the scaled
/// barycentrics `v`, `w` with their sum `det` (the hit's `u = v / det`, `v = w / det`, divided
/// only for the lanes that are kept).
struct Lanes<V> {
    hit: u32,
    fallback: u32,
    t: V,
    v: V,
    w: V,
    det: V,
}

/// The watertight test ([`crate::triangle::intersect_permuted`]) of the slots of one block,
/// lane for lane the same f32 operations in the same order (multiply, then add or subtract; no
/// FMA; IEEE division), so every lane equals the scalar result bit for bit. Lanes where an edge
/// function is exactly zero are reported in `fallback` instead: the scalar test recomputes those
/// in f64. The caller masks out lanes it did not ask for (not in
/// `wanted`); when none of the wanted lanes passes the sign tests, `hit` is 0 and the distances
/// are not computed (`t` then holds no distance).
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn test_lanes<V: Simd>(q: &TriQuery, block: &Block, wanted: u32, tmax: f32) -> Lanes<V> {
    let r = &q.rows;
    let [sx, sy, sz] = q.wray.shear;
    let [ox, oy, oz] = q.wray.origin;
    // SAFETY: AVX2 is available (the caller's contract), and every
    // entry of `q.rows` is below 9 (`TriQuery`'s invariant), as `load_row` and `shear` require.
    unsafe {
        let (sx, sy, sz) = (V::splat(sx), V::splat(sy), V::splat(sz));
        let (ox, oy, oz) = (V::splat(ox), V::splat(oy), V::splat(oz));
        let az = load_row::<V>(block, r[2]).sub(oz);
        let bz = load_row::<V>(block, r[5]).sub(oz);
        let cz = load_row::<V>(block, r[8]).sub(oz);
        let (ax, ay) = (
            shear(block, r[0], ox, sx, az),
            shear(block, r[1], oy, sy, az),
        );
        let (bx, by) = (
            shear(block, r[3], ox, sx, bz),
            shear(block, r[4], oy, sy, bz),
        );
        let (cx, cy) = (
            shear(block, r[6], ox, sx, cz),
            shear(block, r[7], oy, sy, cz),
        );
        let u = cx.mul(by).sub(cy.mul(bx));
        let v = ax.mul(cy).sub(ay.mul(cx));
        let w = bx.mul(ay).sub(by.mul(ax));
        let zero = V::splat(0.0);
        let fallback = u.eq(zero).or(v.eq(zero)).or(w.eq(zero));
        let negative = u.lt(zero).or(v.lt(zero)).or(w.lt(zero));
        let positive = u.gt(zero).or(v.gt(zero)).or(w.gt(zero));
        let det = u.add(v).add(w);
        let inside = negative.and(positive).andnot(det.ne(zero));
        let fallback = fallback.mask();
        let inside = inside.mask() & !fallback;
        if inside & wanted == 0 {
            // No wanted lane passes the sign tests: no hit whatever `t` is, so the distance
            // (its division) is not computed. The results are the same as the full test's.
            return Lanes {
                hit: 0,
                fallback,
                t: det,
                v,
                w,
                det,
            };
        }
        let t_scaled = u
            .mul(sz.mul(az))
            .add(v.mul(sz.mul(bz)))
            .add(w.mul(sz.mul(cz)));
        let t = t_scaled.div(det);
        let in_range = t
            .ge(V::splat(q.tmin))
            .and(t.le(V::splat(tmax)))
            .and(t.lt(V::splat(f32::INFINITY)));
        let hit = in_range.mask() & inside;
        Lanes {
            hit,
            fallback,
            t,
            v,
            w,
            det,
        }
    }
}

/// The eight lanes of `v`.
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn lanes<V: Simd>(v: V) -> [f32; BLOCK] {
    let mut out = [0f32; BLOCK];
    // SAFETY: AVX2 is available (the caller's contract), and the 8 lanes written fill `out`:
    // store writes inside `out`.
    unsafe { v.store(out.as_mut_ptr()) };
    out
}

/// [`super::leaf::closest_in`] for the lanes `wanted` of block `b`. The barycentrics are
/// divided per kept lane: the same IEEE division as the scalar test's.
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn closest_lanes<V: Simd>(q: &TriQuery, b: usize, wanted: u32, best: &mut Best) {
    let block = &q.blocks[b];
    // SAFETY: the caller's contract.
    let result = unsafe { test_lanes::<V>(q, block, wanted, best.t) };
    let mut hit = result.hit & wanted;
    if hit != 0 {
        // SAFETY: as above.
        let (t, v, w, det) = unsafe {
            (
                lanes(result.t),
                lanes(result.v),
                lanes(result.w),
                lanes(result.det),
            )
        };
        while hit != 0 {
            let i = hit.trailing_zeros() as usize & 7;
            hit &= hit - 1;
            let h = TriangleHit {
                t: t[i],
                u: v[i] / det[i],
                v: w[i] / det[i],
            };
            best.offer(h, block.ids[i]);
        }
    }
    let fallback = result.fallback & wanted;
    if fallback != 0 {
        super::leaf::closest_in(q, b * BLOCK, fallback, best);
    }
}

/// [`super::leaf::any_in`] for the lanes `wanted` of block `b`.
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn any_lanes<V: Simd>(q: &TriQuery, b: usize, wanted: u32, tmax: f32) -> bool {
    // SAFETY: the caller's contract.
    let result = unsafe { test_lanes::<V>(q, &q.blocks[b], wanted, tmax) };
    result.hit & wanted != 0
        || (result.fallback & wanted != 0
            && super::leaf::any_in(q, b * BLOCK, result.fallback & wanted, tmax))
}

/// [`super::leaf::closest_in`] for the lanes `wanted` of block `b`, in one 8-wide step.
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn closest_in_avx2(q: &TriQuery, b: usize, wanted: u32, best: &mut Best) {
    // SAFETY: AVX2 is available (the caller's contract).
    unsafe { closest_lanes::<__m256>(q, b, wanted, best) }
}

/// [`super::leaf::any_in`] for the lanes `wanted` of block `b`, in one 8-wide step.
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn any_in_avx2(q: &TriQuery, b: usize, wanted: u32, tmax: f32) -> bool {
    // SAFETY: AVX2 is available (the caller's contract).
    unsafe { any_lanes::<__m256>(q, b, wanted, tmax) }
}
