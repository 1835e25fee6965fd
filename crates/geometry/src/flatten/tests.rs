//! The converted tree's invariants, for every preset and collapse.

use glam::Vec3;

use crate::node::{Child, WIDTH};
use crate::soa::BLOCK;
use crate::testing::{Rng, random_mesh};
use crate::triangle::is_degenerate;
use crate::{BuildPreset, Bvh, WideCollapse};

#[test]
fn box_planes_are_never_subnormal() {
    // A grid through the origin: one ulp outward from its zero coordinates is subnormal.
    let n = 40;
    let positions: Vec<Vec3> = (0..n * n)
        .map(|i| Vec3::new((i % n) as f32 - 20.0, 0.0, (i / n) as f32 - 20.0))
        .collect();
    let indices: Vec<[u32; 3]> = (0..(n - 1) * (n - 1))
        .flat_map(|c| {
            let (x, z) = ((c % (n - 1)) as u32, (c / (n - 1)) as u32);
            let v = |dx: u32, dz: u32| (z + dz) * n as u32 + x + dx;
            [[v(0, 0), v(0, 1), v(1, 0)], [v(1, 0), v(0, 1), v(1, 1)]]
        })
        .collect();
    let bvh = Bvh::build(&positions, &indices, BuildPreset::Medium).unwrap();
    assert!(bvh.nodes.len() > 10);
    for node in &bvh.nodes {
        for row in &node.bounds {
            assert!(row.iter().all(|b| !b.is_subnormal()), "{row:?}");
        }
    }
    // The widening still moves the zero heights outward, on every non-empty lane.
    for node in &bvh.nodes {
        for (&lo, &hi) in node.bounds[2].iter().zip(&node.bounds[3]) {
            assert!(lo == f32::INFINITY || (lo < 0.0 && hi > 0.0), "{lo} {hi}");
        }
    }
}

#[test]
fn converted_tree_keeps_its_invariants() {
    let mut rng = Rng::new(5);
    let mesh = random_mesh(&mut rng, 3000, 1.0, Vec3::ZERO);
    let cases = BuildPreset::ALL
        .into_iter()
        .flat_map(|p| WideCollapse::ALL.map(|c| (p, c)));
    for (preset, collapse) in cases {
        let bvh = Bvh::build_with(&mesh.positions, &mesh.indices, preset, collapse).unwrap();
        let tris = bvh.triangles();
        let mut seen = vec![false; mesh.indices.len()];
        for (i, node) in bvh.nodes.iter().enumerate() {
            for lane in 0..WIDTH {
                let lo = |k: usize| node.bounds[2 * k][lane];
                let hi = |k: usize| node.bounds[2 * k + 1][lane];
                let c = node.children[lane];
                if lo(0) == f32::INFINITY {
                    assert!((0..3).all(|k| lo(k) == f32::INFINITY && hi(k) == -f32::INFINITY));
                    assert_eq!(
                        node.leaf_lanes >> lane & 1,
                        0,
                        "{preset:?} {collapse:?}: empty leaf"
                    );
                    continue;
                }
                let inside = |p: Vec3| (0..3).all(|k| lo(k) < p[k] && p[k] < hi(k));
                if Child::is_leaf(c) {
                    assert_eq!(node.leaf_lanes >> lane & 1, 1, "{preset:?} {collapse:?}");
                    let (block, mut mask) = Child::slots(c);
                    assert!(
                        mask != 0 && mask < 1 << BLOCK,
                        "{preset:?} {collapse:?}: leaf crosses a block"
                    );
                    while mask != 0 {
                        let slot = block * BLOCK + mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        let id = tris.original_id(slot) as usize;
                        seen[id] = true;
                        for &v in &mesh.indices[id] {
                            let p = mesh.positions[v as usize] * bvh.scale;
                            assert!(
                                inside(p),
                                "{preset:?} {collapse:?}: vertex outside its leaf box"
                            );
                        }
                    }
                } else {
                    assert_eq!(node.leaf_lanes >> lane & 1, 0, "{preset:?} {collapse:?}");
                    let child = &bvh.nodes[c as usize];
                    assert!(
                        c as usize > i,
                        "{preset:?} {collapse:?}: child before parent"
                    );
                    for l in 0..WIDTH {
                        for k in 0..3 {
                            let (clo, chi) = (child.bounds[2 * k][l], child.bounds[2 * k + 1][l]);
                            assert!(clo == f32::INFINITY || (lo(k) < clo && chi < hi(k)));
                        }
                    }
                }
            }
        }
        for (id, &s) in seen.iter().enumerate() {
            let [a, b, c] = mesh.triangle(id);
            // Degenerate triangles are left out of the tree by design.
            assert!(
                s || is_degenerate(a, b, c),
                "{preset:?} {collapse:?}: triangle {id} is in no leaf"
            );
        }
    }
}
