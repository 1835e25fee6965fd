//! Stage 2a: the wave's hit rows bucketed by material kind (a counting sort), so that shading
//! runs kind by kind: one BSDF's code and tables at a time.
//!
//! Each row's key is its triangle's material kind, read from the triangle facts the surface
//! stage fetched for the row (the kind is the same from either side). A scene with one
//! material kind needs no buckets: the wave skips this stage and shades in row order.

use radiant_geometry::HitBatch;
use radiant_scene::MaterialKind;

/// Number of material kinds (bucket count).
const KINDS: usize = MaterialKind::ALL.len();

/// Hit rows in kind order.
///
/// Invariant after [`KindBuckets::sort`]: `order` lists every hit row of the wave once, the
/// rows of kind `k` (in table order, [`MaterialKind::ALL`]) before those of kind `k + 1`, each
/// kind's rows in increasing order (the sort is stable).
#[derive(Clone, Debug, Default)]
pub struct KindBuckets {
    /// Each row's kind, `KINDS` for a miss.
    key: Vec<u8>,
    /// The hit rows, bucket by bucket.
    pub order: Vec<u32>,
}

impl KindBuckets {
    /// Sorts the first `n` rows of `hits` by `kind_of(row)` (the kind of the row's triangle);
    /// `on_miss(row)` is called for every miss (which joins no bucket), in row order.
    pub fn sort(
        &mut self,
        hits: &HitBatch,
        n: usize,
        mut kind_of: impl FnMut(usize) -> MaterialKind,
        mut on_miss: impl FnMut(usize),
    ) {
        let mut start = [0u32; KINDS + 1];
        self.key.clear();
        for i in 0..n {
            let t = hits.triangle[i];
            let k = if t == HitBatch::MISS {
                on_miss(i);
                KINDS
            } else {
                kind_of(i) as usize
            };
            self.key.push(k as u8);
            start[k] += 1;
        }
        // Counts to starting offsets (misses last, never placed).
        let mut sum = 0;
        for s in &mut start {
            (*s, sum) = (sum, sum + *s);
        }
        self.order.clear();
        self.order.resize(start[KINDS] as usize, 0);
        for (i, &k) in self.key.iter().enumerate() {
            let k = k as usize;
            if k < KINDS {
                self.order[start[k] as usize] = i as u32;
                start[k] += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_grouped_by_kind_in_row_order_and_misses_left_out() {
        let kinds = [
            MaterialKind::Plastic,
            MaterialKind::Diffuse,
            MaterialKind::Plastic,
            MaterialKind::Dielectric,
            MaterialKind::Diffuse,
        ];
        let hits = HitBatch {
            t: vec![1.0; 6],
            triangle: vec![0, 1, HitBatch::MISS, 2, 3, 4],
            u: vec![0.0; 6],
            v: vec![0.0; 6],
            instance: Vec::new(),
        };
        let mut buckets = KindBuckets::default();
        let mut misses = Vec::new();
        let kind_of = |row: usize| kinds[hits.triangle[row] as usize];
        buckets.sort(&hits, 6, kind_of, |row| misses.push(row));
        // Diffuse (rows 1, 5), then Dielectric (row 4), then Plastic (rows 0, 3).
        assert_eq!(buckets.order, [1, 5, 4, 0, 3]);
        assert_eq!(misses, [2]);
    }
}
