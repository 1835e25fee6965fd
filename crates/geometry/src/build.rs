//! Building a [`Bvh`]: validation, the obvhs build, conversion to the traversal layout and
//! leaf-order gathering.

use glam::Vec3;
use obvhs::BvhBuildParams;
use obvhs::bvh2::Bvh2;
use obvhs::bvh2::reinsertion::ReinsertionOptimizer;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ploc::PlocBuilder;
use obvhs::splits::split_aabbs_preset;

use crate::flatten::{CwbvhSource, LargestAreaSource, flatten};
use crate::soa::TriangleSoA;
use crate::traverse::{Dispatch, Kernel, MAX_DEPTH};
use crate::triangle::is_degenerate;

/// The power of two `s` that brings the largest coordinate magnitude into `[1, 2)`, limited to
/// `2^±126` so that `s` and `1 / s` are normal floats. Multiplying by it is exact (except for
/// coordinates that become subnormal, far below the mesh's own scale).
fn normalising_scale(positions: &[Vec3]) -> f32 {
    let largest = positions
        .iter()
        .fold(0f32, |m, p| m.max(p.abs().max_element()));
    let exponent = ((largest.to_bits() >> 23) as i32).clamp(1, 253);
    f32::from_bits(((254 - exponent) as u32) << 23)
}
use crate::{BuildError, BuildPreset, Bvh, WideCollapse};

impl Bvh {
    /// Builds the tree over an indexed triangle mesh.
    ///
    /// Every vertex must be finite (else [`BuildError::NonFiniteVertex`]) and every index in range
    /// (else [`BuildError::IndexOutOfRange`]). Degenerate (zero-area) triangles are accepted and
    /// left out of the tree, so they are never hit. The fastest available traversal kernel is
    /// chosen ([`Kernel::best`]), and the default collapse ([`WideCollapse::LargestArea`]).
    pub fn build(
        positions: &[Vec3],
        indices: &[[u32; 3]],
        preset: BuildPreset,
    ) -> Result<Self, BuildError> {
        Self::build_with(positions, indices, preset, WideCollapse::default())
    }

    /// [`Bvh::build`] with the collapse of obvhs's tree into 8-wide nodes chosen: the same
    /// hits, a different tree shape.
    pub fn build_with(
        positions: &[Vec3],
        indices: &[[u32; 3]],
        preset: BuildPreset,
        collapse: WideCollapse,
    ) -> Result<Self, BuildError> {
        validate(positions, indices)?;
        // Work in coordinates normalised by a power of two: obvhs's builder overflows beyond
        // about 1e19 and builds degenerate trees for tiny meshes, and the watertight test's
        // products of three coordinates underflow below about 1e-12. Queries scale rays the
        // same way, which is exact, so results do not depend on the mesh's scale.
        let scale = normalising_scale(positions);
        let scaled: Vec<Vec3> = positions.iter().map(|&p| p * scale).collect();
        let positions = &scaled[..];
        let kept: Vec<u32> = (0..indices.len() as u32)
            .filter(|&i| {
                let [a, b, c] = indices[i as usize].map(|v| positions[v as usize]);
                !is_degenerate(a, b, c)
            })
            .collect();
        let dispatch = Dispatch::new(Kernel::best()).expect("the best kernel is supported");
        if kept.is_empty() {
            return Ok(Self {
                nodes: Vec::new(),
                triangles: TriangleSoA::gather(positions, indices, &[], scale),
                depth: 0,
                scale,
                dispatch,
                spheres: Vec::new(),
            });
        }
        let obvhs_tris: Vec<obvhs::triangle::Triangle> = kept
            .iter()
            .map(|&i| {
                let [v0, v1, v2] = indices[i as usize].map(|v| positions[v as usize].into());
                obvhs::triangle::Triangle { v0, v1, v2 }
            })
            .collect();
        let flat = match collapse {
            WideCollapse::LargestArea => {
                let bvh2 = build_bvh2(&obvhs_tris, preset.params());
                flatten(&LargestAreaSource::new(&bvh2), &kept, positions, indices)?
            }
            WideCollapse::ObvhsCwbvh => {
                let params = preset.params();
                let cw = build_cwbvh_from_tris(&obvhs_tris, params, &mut Default::default());
                flatten(&CwbvhSource::new(&cw), &kept, positions, indices)?
            }
        };
        if flat.depth > MAX_DEPTH {
            return Err(BuildError::TooDeep {
                depth: flat.depth,
                max: MAX_DEPTH,
            });
        }
        Ok(Self {
            triangles: TriangleSoA::gather(positions, indices, &flat.order, scale),
            nodes: flat.nodes,
            depth: flat.depth,
            scale,
            dispatch,
            spheres: Vec::new(),
        })
    }
}

/// obvhs's binary tree over `triangles`, as its `build_cwbvh_from_tris` makes it before its
/// conversion to a compressed wide BVH: optional pre-splitting of large triangles, PLOC
/// (Meister and Bittner 2018), then reinsertion. Leaves hold one reference each.
fn build_bvh2(triangles: &[obvhs::triangle::Triangle], config: BvhBuildParams) -> Bvh2 {
    let mut aabbs: Vec<obvhs::aabb::Aabb> = triangles.iter().map(|t| t.aabb()).collect();
    let mut refs: Vec<u32> = (0..triangles.len() as u32).collect();
    if config.pre_split {
        let largest = aabbs.iter().fold(0f32, |m, b| m.max(b.half_area()));
        let average = aabbs.iter().map(|b| b.half_area()).sum::<f32>() / aabbs.len() as f32;
        split_aabbs_preset(&mut aabbs, &mut refs, triangles, average, largest);
    }
    let mut bvh2 = PlocBuilder::with_capacity(aabbs.len()).build(
        config.ploc_search_distance,
        &aabbs,
        refs,
        config.sort_precision,
        config.search_depth_threshold,
    );
    bvh2.uses_spatial_splits = config.pre_split;
    ReinsertionOptimizer::default().run(&mut bvh2, config.reinsertion_batch_ratio, None);
    bvh2
}

fn validate(positions: &[Vec3], indices: &[[u32; 3]]) -> Result<(), BuildError> {
    if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
        return Err(BuildError::NonFiniteVertex { vertex });
    }

    // Ids from `SPHERE_ID` up name spheres.
    if indices.len() >= crate::sphere::SPHERE_ID as usize {
        return Err(BuildError::TooManyTriangles {
            count: indices.len(),
        });
    }
    for (triangle, tri) in indices.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(BuildError::IndexOutOfRange {
                triangle,
                index,
                vertex_count: positions.len(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use glam::{Vec3, vec3};

    use crate::{BuildError, BuildPreset, Bvh};

    const TRI: [Vec3; 3] = [
        vec3(0.0, 0.0, 0.0),
        vec3(1.0, 0.0, 0.0),
        vec3(0.0, 1.0, 0.0),
    ];

    #[test]
    fn non_finite_vertices_are_rejected_by_index() {
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let mut positions = TRI.to_vec();
            positions.push(vec3(1.0, 1.0, 1.0));
            positions[2].y = bad;
            let err = Bvh::build(&positions, &[[0, 1, 3]], BuildPreset::Medium).unwrap_err();
            assert_eq!(err, BuildError::NonFiniteVertex { vertex: 2 });
            assert!(err.to_string().contains("vertex 2"), "{err}");
        }
    }

    #[test]
    fn out_of_range_indices_are_rejected() {
        let err = Bvh::build(&TRI, &[[0, 1, 2], [0, 3, 1]], BuildPreset::Fast).unwrap_err();
        assert_eq!(
            err,
            BuildError::IndexOutOfRange {
                triangle: 1,
                index: 3,
                vertex_count: 3
            }
        );
        let source: &dyn std::error::Error = &err;
        assert!(source.to_string().contains("triangle 1"), "{source}");
    }

    #[test]
    fn every_preset_builds_a_valid_tree() {
        let mesh = crate::testing::icosphere(3);
        for preset in BuildPreset::ALL {
            let bvh = Bvh::build(&mesh.positions, &mesh.indices, preset).unwrap();
            assert!(bvh.node_count() > 0 && bvh.depth() >= 2, "{preset:?}");
            // Pre-splitting presets may reference a triangle from several leaves.
            assert!(bvh.triangles().len() >= mesh.indices.len(), "{preset:?}");
            let mut seen = vec![false; mesh.indices.len()];
            for id in bvh.triangles().original_ids() {
                seen[id as usize] = true;
            }
            assert!(seen.iter().all(|&s| s), "{preset:?}: a triangle is missing");
        }
    }
}
