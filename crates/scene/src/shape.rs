//! Shapes: the scene's entities, as component columns.

use crate::material::MaterialRef;

/// The scene's shapes (entities), one row per shape across these columns.
///
/// Invariants: all columns have one entry per shape; a shape's triangles are
/// `first_triangle[s] .. first_triangle[s] + triangle_count[s]` in the scene's
/// [`TriangleMesh`](crate::TriangleMesh); `light[s]` indexes the [`LightTable`](crate::LightTable).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shapes {
    /// A name for messages: the OBJ object name, or the file name.
    pub name: Vec<String>,
    /// First triangle of the shape.
    pub first_triangle: Vec<u32>,
    /// Number of triangles.
    pub triangle_count: Vec<u32>,
    /// Global material id (index into [`MaterialTable::names`](crate::MaterialTable::names)).
    pub material: Vec<u32>,
    /// The material's kind and index in its kind's table (the hot-path form of `material`).
    pub material_ref: Vec<MaterialRef>,
    /// The shape's light, if it emits.
    pub light: Vec<Option<u32>>,
}

impl Shapes {
    /// Number of shapes.
    #[inline]
    pub fn len(&self) -> usize {
        self.name.len()
    }

    /// Whether the scene has no shapes.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.name.is_empty()
    }
}
