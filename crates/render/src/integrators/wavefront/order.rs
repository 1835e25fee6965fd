//! Ray order for coherence: rays are traced sorted by direction octant, then by the Morton code
//! of their origin's cell in the scene bounds, so consecutive rays tend to visit the same BVH
//! nodes in the same order (Áfra et al. 2016; Barringer and Akenine-Möller 2014). The order only
//! changes which ray is traced when, never a result.

use glam::Vec3;

/// The scene's bounding box, to quantise origins.
#[derive(Clone, Copy, Debug)]
pub struct Bounds {
    /// Smallest corner.
    pub min: Vec3,
    /// Cells per unit length on each axis (16 cells across the box).
    pub scale: Vec3,
}

impl Bounds {
    /// The box around `points`.
    pub fn of(points: &[Vec3]) -> Self {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for &p in points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let extent = (hi - lo).max(Vec3::splat(1e-30));
        Self {
            min: lo,
            scale: Vec3::splat(15.0) / extent,
        }
    }

    /// Sort key of a ray (16 bits): 3 octant bits above a 12-bit Morton code of the origin's
    /// cell in a 16³ grid over the box. NaN origins land in cell 0.
    #[inline]
    pub fn key(&self, origin: Vec3, direction: Vec3) -> u32 {
        let octant = (direction.x < 0.0) as u32
            | ((direction.y < 0.0) as u32) << 1
            | ((direction.z < 0.0) as u32) << 2;
        octant << 12 | self.morton(origin)
    }

    /// Sort key of a shadow segment from `origin` to `target` (16 bits): the Morton code of the
    /// target's cell above the top 4 bits of the origin's, so segments to the same light (and
    /// the same part of a large light) from nearby points are traced together.
    #[inline]
    pub fn segment_key(&self, origin: Vec3, target: Vec3) -> u32 {
        self.morton(target) << 4 | self.morton(origin) >> 8
    }

    /// The 12-bit Morton code of `p`'s cell in a 16³ grid over the box. NaN lands in cell 0.
    #[inline]
    fn morton(&self, p: Vec3) -> u32 {
        let cell = ((p - self.min) * self.scale).clamp(Vec3::ZERO, Vec3::splat(15.0));
        spread(cell.x as u32) | spread(cell.y as u32) << 1 | spread(cell.z as u32) << 2
    }
}

/// The low 4 bits of `v` spread to every third bit.
#[inline]
fn spread(v: u32) -> u32 {
    let x = v & 0xf;
    (x & 1) | (x & 2) << 2 | (x & 4) << 4 | (x & 8) << 6
}

/// Fills `order` with `0..keys.len()` sorted by the low 16 bits of the keys (ties by index): an
/// LSD radix sort, two passes of 8 bits, through the `scratch` buffer.
pub fn sort_by_key(keys: &[u32], order: &mut Vec<u32>, scratch: &mut Vec<u32>) {
    let n = keys.len();
    order.clear();
    order.extend(0..n as u32);
    scratch.clear();
    scratch.resize(n, 0);
    for shift in [0u32, 8] {
        let mut count = [0u32; 1 << 8];
        for &k in keys {
            count[((k >> shift) & 0xff) as usize] += 1;
        }
        let mut sum = 0;
        for c in count.iter_mut() {
            let here = *c;
            *c = sum;
            sum += here;
        }
        for &i in order.iter() {
            let d = ((keys[i as usize] >> shift) & 0xff) as usize;
            scratch[count[d] as usize] = i;
            count[d] += 1;
        }
        std::mem::swap(order, scratch);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radix_sort_orders_by_key_then_index() {
        let keys = [5u32, 1 << 15, 3, 5, 0, 1 << 9, 3];
        let (mut order, mut scratch) = (Vec::new(), Vec::new());
        sort_by_key(&keys, &mut order, &mut scratch);
        assert_eq!(order, [4, 2, 6, 0, 3, 5, 1]);
    }

    #[test]
    fn key_orders_octant_first() {
        let b = Bounds::of(&[Vec3::ZERO, Vec3::ONE]);
        let pos = b.key(Vec3::ONE, Vec3::ONE);
        let neg = b.key(Vec3::ZERO, -Vec3::X);
        assert!(pos < neg);
        assert_eq!(b.key(Vec3::ZERO, Vec3::ONE), 0);
    }
}
