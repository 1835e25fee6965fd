//! The analytic spheres against a tile of rays, as column loops: for each sphere, every ray of
//! the tile at once. Each lane calls the single-ray query's [`Sphere::nearest_root`] (always
//! inlined, selects only), so the loops vectorise (f64 lanes) and every ray's answer is bit for
//! bit the answer of [`closest_sphere`](super::closest_sphere) or
//! [`any_sphere`](super::any_sphere) for that ray.

use super::Sphere;
use crate::Ray;
use crate::batch::RayBatch;
use crate::traverse::TILE;
use glam::Vec3;

/// Rays `first .. first + len` (`len ≤ TILE`) of a batch, in world coordinates (invalid rays,
/// [`Ray::is_valid`], hit nothing).
pub(crate) struct SphereRays<'a> {
    origin: [&'a [f32]; 3],
    direction: [&'a [f32]; 3],
    tmin: &'a [f32],
    tmax: &'a [f32],
    len: usize,
}

impl<'a> SphereRays<'a> {
    /// Rays `first .. first + len` of `rays`.
    pub fn new(rays: &'a RayBatch, first: usize, len: usize) -> Self {
        let len = len.min(TILE);
        let r = first..first + len;
        Self {
            origin: [
                &rays.ox[r.clone()],
                &rays.oy[r.clone()],
                &rays.oz[r.clone()],
            ],
            direction: [
                &rays.dx[r.clone()],
                &rays.dy[r.clone()],
                &rays.dz[r.clone()],
            ],
            tmin: &rays.tmin[r.clone()],
            tmax: &rays.tmax[r],
            len,
        }
    }

    /// Whether ray `j` is valid ([`Ray::is_valid`]).
    #[inline(always)]
    fn valid(&self, j: usize) -> bool {
        let (o, d) = self.ray(j);
        Ray::is_valid_parts(o, d, self.tmin[j], self.tmax[j])
    }

    /// Whether any of the rays may hit `sphere` ([`Sphere::may_hit`], f32 lanes): when none
    /// may, the f64 loop over the tile is skipped, with the same answers.
    #[inline(always)]
    fn may_hit(&self, sphere: &Sphere) -> bool {
        (0..self.len).fold(false, |any, j| {
            let (o, d) = self.ray(j);
            any | sphere.may_hit(o, d)
        })
    }

    /// Ray `j`'s origin and direction.
    #[inline(always)]
    fn ray(&self, j: usize) -> (Vec3, Vec3) {
        let [ox, oy, oz] = self.origin;
        let [dx, dy, dz] = self.direction;
        (
            Vec3::new(ox[j], oy[j], oz[j]),
            Vec3::new(dx[j], dy[j], dz[j]),
        )
    }
}

/// The nearest sphere hit of each ray: `found[j]` with distance `t[j]` and sphere index `id[j]`
/// (the first sphere in list order on a tie), as [`closest_sphere`](super::closest_sphere)
/// with the ray's own `tmax`. Entries of rays without a hit are left unspecified.
#[inline(always)]
pub(crate) fn closest_spheres(
    spheres: &[Sphere],
    rays: &SphereRays<'_>,
    found: &mut [bool; TILE],
    t: &mut [f32; TILE],
    id: &mut [u32; TILE],
) {
    let n = rays.len;
    found[..n].fill(false);
    t[..n].copy_from_slice(&rays.tmax[..n]);
    for (k, sphere) in spheres.iter().enumerate() {
        if !rays.may_hit(sphere) {
            continue;
        }
        for j in 0..n {
            let (o, d) = rays.ray(j);
            let (hit, tk) = sphere.nearest_root(o, d, rays.tmin[j], t[j]);
            let better = rays.valid(j) & hit & (!found[j] | (tk < t[j]));
            t[j] = if better { tk } else { t[j] };
            id[j] = if better { k as u32 } else { id[j] };
            found[j] |= better;
        }
    }
}

/// Bit `j` set when ray `j` hits any sphere in `[tmin, tmax]`, as
/// [`any_sphere`](super::any_sphere).
#[inline(always)]
pub(crate) fn spheres_occlude(spheres: &[Sphere], rays: &SphereRays<'_>) -> u64 {
    let n = rays.len;
    let mut hit = [false; TILE];
    for sphere in spheres.iter().filter(|&s| rays.may_hit(s)) {
        for (j, h) in hit[..n].iter_mut().enumerate() {
            let (o, d) = rays.ray(j);
            *h |= rays.valid(j) & sphere.nearest_root(o, d, rays.tmin[j], rays.tmax[j]).0;
        }
    }
    hit[..n]
        .iter()
        .enumerate()
        .fold(0, |bits, (j, &h)| bits | (u64::from(h) << j))
}
