//! Stage 3a: bucket the paths that go on by material kind, with a counting sort.

use crate::shading::surface::SurfaceHit;
use radiant_scene::MaterialKind;

/// Number of material kinds (the buckets).
pub const KINDS: usize = MaterialKind::ALL.len();

/// The rows to shade, grouped by kind: `rows[start[k]..start[k + 1]]` are the rows of kind `k`
/// (`MaterialKind as usize`), each group in increasing row order (the sort is stable).
#[derive(Clone, Debug, Default)]
pub struct KindBuckets {
    /// Rows, grouped by kind.
    pub rows: Vec<u32>,
    /// Group boundaries.
    pub start: [usize; KINDS + 1],
}

impl KindBuckets {
    /// The rows of kind `kind`.
    #[inline]
    pub fn of(&self, kind: MaterialKind) -> &[u32] {
        let k = kind as usize;
        &self.rows[self.start[k]..self.start[k + 1]]
    }

    /// Counting sort of the rows `i` with `alive[i]` by `surface[i].material.kind`: one pass to
    /// count, a prefix sum, one pass to scatter.
    pub fn sort(&mut self, alive: &[bool], surface: &[SurfaceHit]) {
        let mut count = [0usize; KINDS];
        for (s, _) in surface.iter().zip(alive).filter(|(_, a)| **a) {
            count[s.material.kind as usize] += 1;
        }
        let mut start = [0usize; KINDS + 1];
        for k in 0..KINDS {
            start[k + 1] = start[k] + count[k];
        }
        self.start = start;
        self.rows.clear();
        self.rows.resize(start[KINDS], 0);
        let mut cursor = start;
        for (i, (s, _)) in surface
            .iter()
            .zip(alive)
            .enumerate()
            .filter(|(_, (_, a))| **a)
        {
            let k = s.material.kind as usize;
            self.rows[cursor[k]] = i as u32;
            cursor[k] += 1;
        }
    }
}
