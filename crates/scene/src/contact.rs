//! Coplanar contacts: where a dielectric's boundary (a glass block's bottom face) lies in the
//! plane of another, opaque surface (the floor it rests on).
//!
//! Ray origins are offset off their surface by a bound on the point's rounding error
//! (`radiant_geometry::offset_ray_origin_with_error`, pbrt-v4 §6.8.6): 10⁻⁵–10⁻⁴ world units
//! for the large triangles of a floor. A second surface inside that slab is skipped by every ray
//! leaving the first, and which of two coincident surfaces a ray arriving there reports is left
//! to the rounding of two intersection tests. At a glass-on-floor contact that mixed two wrong
//! answers: the floor seen from inside the glass with no glass interface between (its scattered
//! rays skip the glass's bottom face), or the glass's bottom face with no floor behind it (its
//! transmitted rays skip the floor and leave the scene).
//!
//! The renderer resolves a contact as the limit of a gap of the outside medium shrinking to
//! zero (the block lifted by ε → 0): along the dielectric's outward normal the order is inside,
//! the dielectric's boundary, the gap, the other surface. This table lists, per triangle, the
//! triangles of other shapes it is in contact with; the render crate's `shading::contact` uses
//! it.

use crate::Scene;
use crate::material::MaterialKind;
use crate::mesh::TriangleMesh;
use crate::shape::Shapes;
use glam::Vec3;
use std::collections::HashMap;

/// Per triangle, its contact partners, in compressed rows: triangle `t`'s partners are
/// `partners[start[t] as usize..start[t + 1] as usize]`.
///
/// Invariant: either both vectors are empty (no contact in the scene: the renderer then does no
/// work per hit), or `start` has one entry per triangle plus one, non-decreasing, ending at
/// `partners.len()`. A pair is listed in both triangles' rows; exactly one of the two is a
/// [`Contacts::is_dielectric`] triangle.
#[derive(Clone, Debug, Default)]
pub struct Contacts {
    start: Vec<u32>,
    partners: Vec<u32>,
    /// Whether each triangle's shape is a (smooth or rough) dielectric; empty with `start`.
    dielectric: Vec<bool>,
}

/// |n₁·n₂| at least this for two triangles to count as coplanar (angle below 1.4·10⁻³ rad).
const PARALLEL: f32 = 1.0 - 1e-6;

impl Contacts {
    /// The contacts of `mesh`, whose triangles belong to `shapes`: each pair of triangles of
    /// different, non-emitting shapes, one with a dielectric or rough-dielectric material and
    /// the other with neither, whose planes are parallel (either orientation), whose boxes
    /// overlap, and where the other surface lies outside the dielectric by less than the
    /// larger of the two triangles' offset bounds (rays cannot resolve so thin a gap: the
    /// offset of a ray leaving one surface moves it past the other) or inside it by no more
    /// than the rounding of a point on them (coplanar). A surface deeper inside, or farther
    /// out, is traced as it is. Partners are found through a hash of the plane's distance
    /// from the origin, so the cost is near linear in the triangles.
    pub fn find(mesh: &TriangleMesh, shapes: &Shapes) -> Self {
        let n = mesh.triangle_count();
        let shape_of = |t: usize| mesh.shape[t] as usize;
        let eligible = |t: usize| shapes.light[shape_of(t)].is_none();
        let is_dielectric = |t: usize| {
            matches!(
                shapes.material_ref[shape_of(t)].kind,
                MaterialKind::Dielectric | MaterialKind::RoughDielectric
            )
        };
        let glass: Vec<(usize, Plane)> = (0..n)
            .filter(|&t| eligible(t) && is_dielectric(t))
            .filter_map(|t| Plane::of(mesh.corners(t)).map(|p| (t, p)))
            .collect();
        if glass.is_empty() {
            return Self::default();
        }
        // The bucket width: above any contact tolerance (the larger offset bound of a pair),
        // so that a partner's plane is in the bucket of the glass's or a neighbour.
        let width = (0..n)
            .filter(|&t| eligible(t))
            .map(|t| offset_bound(mesh.corners(t)))
            .fold(0.0f32, f32::max)
            * 8.0
            + f32::MIN_POSITIVE;
        let key = |d: f32| (d / width).floor() as i64;
        // Glass triangles by the buckets a partner's plane may fall in: the glass plane's and
        // its neighbours, at ±d (a partner of the other canonical orientation, where the
        // normal's largest component is a tie, has the opposite distance).
        let mut buckets: HashMap<i64, Vec<usize>> = HashMap::new();
        for (i, (_, p)) in glass.iter().enumerate() {
            for k in [key(p.d), key(-p.d)] {
                for k in k - 1..=k + 1 {
                    let list = buckets.entry(k).or_default();
                    if list.last() != Some(&i) {
                        list.push(i);
                    }
                }
            }
        }
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for o in (0..n).filter(|&t| eligible(t) && !is_dielectric(t)) {
            let corners = mesh.corners(o);
            let Some(po) = Plane::of(corners) else {
                continue;
            };
            for &i in buckets.get(&key(po.d)).map_or(&[][..], Vec::as_slice) {
                let (g, pg) = &glass[i];
                if shape_of(o) != shape_of(*g) && pg.in_contact_with(&po) {
                    pairs.push((*g as u32, o as u32));
                    pairs.push((o as u32, *g as u32));
                }
            }
        }
        if pairs.is_empty() {
            return Self::default();
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut start = vec![0u32; n + 1];
        for &(a, _) in &pairs {
            start[a as usize + 1] += 1;
        }
        for t in 0..n {
            start[t + 1] += start[t];
        }
        Self {
            start,
            partners: pairs.into_iter().map(|(_, b)| b).collect(),
            dielectric: (0..n).map(is_dielectric).collect(),
        }
    }

    /// Whether the scene has no contact (then every hit is its own).
    #[inline(always)]
    pub fn is_empty(&self) -> bool {
        self.partners.is_empty()
    }

    /// Triangle `t`'s contact partners (none for a sphere id or out-of-range `t`).
    #[inline]
    pub fn partners(&self, t: u32) -> &[u32] {
        let t = t as usize;
        if t + 1 >= self.start.len() {
            return &[];
        }
        &self.partners[self.start[t] as usize..self.start[t + 1] as usize]
    }

    /// Whether triangle `t` of a contact is the dielectric one.
    #[inline]
    pub fn is_dielectric(&self, t: u32) -> bool {
        self.dielectric.get(t as usize).copied().unwrap_or(false)
    }
}

/// A triangle's plane: its normal in canonical orientation (largest component positive, for
/// the hash) and as wound (the front, a dielectric's outside), its box, extent and offset
/// bound.
struct Plane {
    n: Vec3,
    d: f32,
    front: Vec3,
    corners: [Vec3; 3],
    lo: Vec3,
    hi: Vec3,
    bound: f32,
    round: f32,
}

impl Plane {
    /// `None` for a degenerate triangle.
    fn of(corners: [Vec3; 3]) -> Option<Self> {
        let [a, b, c] = corners;
        let front = (b - a).cross(c - a).normalize_or_zero();
        if front == Vec3::ZERO || !front.is_finite() {
            return None;
        }
        let m = front.abs().max_element();
        let flip = (front.x.abs() == m && front.x < 0.0)
            || (front.x.abs() != m && front.y.abs() == m && front.y < 0.0)
            || (front.x.abs() != m && front.y.abs() != m && front.z < 0.0);
        let n = if flip { -front } else { front };
        let magnitude = corners
            .iter()
            .map(|c| c.abs().max_element())
            .fold(0.0f32, f32::max);
        Some(Self {
            n,
            d: n.dot(a),
            front,
            corners,
            lo: a.min(b).min(c),
            hi: a.max(b).max(c),
            bound: offset_bound(corners),
            round: 3.0 * radiant_geometry::gamma(7) * magnitude,
        })
    }

    /// For `self` a dielectric's triangle: whether `o` is in contact with it (see
    /// [`Contacts::find`]). The corners of the smaller of the two are measured against the
    /// plane of the larger, along the dielectric's front (outward) normal: from −(rounding) to
    /// +(offset bound).
    fn in_contact_with(&self, o: &Plane) -> bool {
        let tol = self.bound.max(o.bound);
        let round = self.round.max(o.round);
        if self.n.dot(o.n).abs() < PARALLEL
            || (self.lo - tol).cmpgt(o.hi).any()
            || (o.lo - tol).cmpgt(self.hi).any()
        {
            return false;
        }
        let size = |p: &Plane| (p.hi - p.lo).max_element();
        // How far each corner of `from` lies beyond the plane of `onto` along the front.
        let beyond = |from: &Plane, onto: &Plane| {
            from.corners
                .map(|c| self.front.dot(c) - self.front.dot(onto.corners[0]))
        };
        let outside = if size(o) <= size(self) {
            beyond(o, self)
        } else {
            beyond(self, o).map(|s| -s)
        };
        outside.iter().all(|&s| s >= -round && s <= tol)
    }
}

/// How far a ray leaving the triangle is moved off its plane, at most (world units): the
/// rounding bound γ(7)·max|corner| of a reconstructed point plus the watertight test's own
/// error ε·(18·L + 66·L³/A) (`radiant_geometry::barycentric_point`), summed over the three
/// axes as the offset is.
fn offset_bound(corners: [Vec3; 3]) -> f32 {
    let m = corners
        .iter()
        .map(|c| c.abs().max_element())
        .fold(0.0f32, f32::max);
    let e = radiant_geometry::gamma(7) * m + radiant_geometry::triangle_test_error(corners);
    3.0 * e
}

impl Scene {
    /// The scene's coplanar contacts ([`Contacts`]).
    #[inline(always)]
    pub fn contacts(&self) -> &Contacts {
        &self.contacts
    }
}
