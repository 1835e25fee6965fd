//! Errors reported by [`Bvh::build`](crate::Bvh::build).

use std::fmt;

/// Why a BVH could not be built from the given mesh.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildError {
    /// A vertex position has a NaN or infinite coordinate.
    NonFiniteVertex {
        /// Index of the offending vertex in the caller's `positions`.
        vertex: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// Index of the offending triangle in the caller's `indices`.
        triangle: usize,
        /// The vertex index it refers to.
        index: u32,
        /// Number of vertices given.
        vertex_count: usize,
    },
    /// A sphere whose centre is not finite or whose radius is not finite and positive.
    InvalidSphere {
        /// Index of the offending sphere in the caller's slice.
        sphere: usize,
        /// Its centre.
        center: [f32; 3],
        /// Its radius.
        radius: f32,
    },
    /// More triangles (or spheres) than an id below (or from) `SPHERE_ID` can name.
    TooManyTriangles {
        /// Number of triangles given.
        count: usize,
    },
    /// The tree obvhs built is deeper than the fixed traversal stack.
    TooDeep {
        /// Depth of the built tree, in wide nodes.
        depth: usize,
        /// The largest depth traversal supports.
        max: usize,
    },
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFiniteVertex { vertex } => {
                write!(f, "vertex {vertex} has a NaN or infinite coordinate")
            }
            Self::IndexOutOfRange {
                triangle,
                index,
                vertex_count,
            } => write!(
                f,
                "triangle {triangle} refers to vertex {index}, but there are only {vertex_count} vertices"
            ),
            Self::InvalidSphere {
                sphere,
                center,
                radius,
            } => write!(
                f,
                "sphere {sphere} (centre {center:?}, radius {radius}) needs a finite centre and a finite radius > 0"
            ),
            Self::TooManyTriangles { count } => {
                write!(f, "{count} primitives do not fit in a 31-bit id")
            }
            Self::TooDeep { depth, max } => write!(
                f,
                "the BVH is {depth} nodes deep; traversal supports at most {max}"
            ),
        }
    }
}

impl std::error::Error for BuildError {}
