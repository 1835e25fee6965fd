//! [`TriangleSoA`]: the triangles in BVH leaf order, one f32 column per vertex coordinate.

use glam::Vec3;

/// Triangles reordered into BVH leaf order, stored as nine f32 columns
/// (`p0.x, p0.y, p0.z, p1.x, …, p2.z`) plus the caller's triangle id for each slot.
///
/// Invariants:
/// - all nine columns and `ids` have the same length;
/// - slot `i` holds the triangle that the wide BVH's primitive index `i` refers to, so traversal
///   reads triangles directly, without an index indirection;
/// - no slot holds a degenerate triangle ([`is_degenerate`](crate::triangle::is_degenerate));
/// - a triangle may occupy several slots when the build preset splits large triangles;
/// - every column has [`TriangleSoA::PADDING`] extra zero entries after the last slot, so a
///   kernel may load 8 consecutive slots starting at any valid slot.
///
/// The columns hold the raw vertex positions: the watertight test needs each vertex relative
/// to the ray origin, so precomputing edges would break watertightness (Woop et al. 2013).
#[derive(Clone, Debug)]
pub struct TriangleSoA {
    columns: [Vec<f32>; 9],
    ids: Vec<u32>,
}

impl TriangleSoA {
    /// Zero entries after the last slot of every column.
    pub const PADDING: usize = 7;

    /// Gathers `order` (caller triangle ids, in leaf order) from an indexed mesh.
    /// The caller guarantees every index is in range.
    pub(crate) fn gather(positions: &[Vec3], indices: &[[u32; 3]], order: &[u32]) -> Self {
        let mut columns: [Vec<f32>; 9] = Default::default();
        for column in &mut columns {
            column.reserve_exact(order.len() + Self::PADDING);
        }
        for &id in order {
            for (corner, &vertex) in indices[id as usize].iter().enumerate() {
                let p = positions[vertex as usize];
                for axis in 0..3 {
                    columns[3 * corner + axis].push(p[axis]);
                }
            }
        }
        for column in &mut columns {
            column.resize(order.len() + Self::PADDING, 0.0);
        }
        Self {
            columns,
            ids: order.to_vec(),
        }
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether there are no slots.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The column of coordinate `axis` (0..3) of vertex `corner` (0..3), without the padding.
    pub fn column(&self, corner: usize, axis: usize) -> &[f32] {
        &self.columns[3 * corner + axis][..self.len()]
    }

    /// The caller's triangle id of every slot.
    pub fn original_ids(&self) -> &[u32] {
        &self.ids
    }

    /// Vertex `corner` of the triangle in slot `slot`.
    pub fn vertex(&self, slot: usize, corner: usize) -> Vec3 {
        Vec3::new(
            self.columns[3 * corner][slot],
            self.columns[3 * corner + 1][slot],
            self.columns[3 * corner + 2][slot],
        )
    }

    /// The nine padded columns with the axes of each vertex permuted to `axes` (the watertight test's
    /// `[kx, ky, kz]`), so a ray reads its sheared coordinates without shuffling.
    #[inline(always)]
    pub(crate) fn permuted(&self, axes: [usize; 3]) -> [&[f32]; 9] {
        let c = &self.columns;
        let [x, y, z] = axes;
        [
            &c[x],
            &c[y],
            &c[z],
            &c[3 + x],
            &c[3 + y],
            &c[3 + z],
            &c[6 + x],
            &c[6 + y],
            &c[6 + z],
        ]
    }

    /// Heap bytes held.
    pub fn memory_bytes(&self) -> usize {
        self.columns
            .iter()
            .map(|c| c.capacity() * size_of::<f32>())
            .sum::<usize>()
            + self.ids.capacity() * size_of::<u32>()
    }
}
