//! The per-worker memo of [`TriangleFacts`]: a surface hit built from a triangle's stored facts
//! instead of facts derived from the scene, bit for bit the same. Above both the facts and the
//! surface reconstruction that reads them.

use super::instance_surface::instance_surface_hit;
use super::surface::{SurfaceHit, surface_hit, surface_hit_on};
use super::triangle_facts::TriangleFacts;
use glam::Vec3;
use radiant_geometry::{Hit, NO_INSTANCE};
use radiant_scene::Scene;

/// Meshes up to this many triangles have their triangle facts memoised (under 3 MB a worker);
/// larger ones build every surface from the scene.
pub const MAX_TABLE_TRIANGLES: usize = 1 << 16;

/// A memo of [`TriangleFacts`], one row per triangle id, filled on first use in each
/// *generation* ([`TriangleTable::begin`]): a tile that hits a few triangles thousands of times
/// derives each one's facts once. The loop and the wavefront integrators both build their
/// surfaces through one ([`TriangleTable::surface_hit`]), so their speed ratio measures their
/// designs, not a memo only one of them has.
///
/// Invariant: when `enabled`, `rows[t]` holds triangle `t`'s facts for the current scene
/// exactly when `stamp[t] == generation`; a new generation (a new run, perhaps of another
/// scene) therefore never sees an older one's rows. A table that is not `enabled` (the default,
/// or a mesh over [`MAX_TABLE_TRIANGLES`]) stores nothing and derives facts from the scene.
#[derive(Clone, Debug, Default)]
pub struct TriangleTable {
    rows: Vec<TriangleFacts>,
    stamp: Vec<u32>,
    generation: u32,
    enabled: bool,
}

impl TriangleTable {
    /// Starts a generation for `scene`: every row is stale until used. The memo is enabled
    /// for meshes of at most [`MAX_TABLE_TRIANGLES`] triangles.
    pub fn begin(&mut self, scene: &Scene) {
        self.enabled = scene.mesh.triangle_count() <= MAX_TABLE_TRIANGLES;
        if !self.enabled {
            return;
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        let n = scene.mesh.triangle_count();
        if self.rows.len() < n {
            self.rows.resize(n, TriangleFacts::PLACEHOLDER);
            self.stamp.resize(n, 0);
        }
    }

    /// The surface hit of a ray along unit direction `d` that hit `hit`: [`surface_hit`],
    /// bit for bit, from the memoised facts when the table is enabled.
    #[inline]
    pub fn surface_hit(&mut self, scene: &Scene, d: Vec3, hit: &Hit) -> SurfaceHit {
        if hit.instance != NO_INSTANCE {
            let facts = self.facts(scene, hit.triangle as usize);
            return instance_surface_hit(scene, d, hit, &facts);
        }
        if self.enabled {
            let facts = self.get(scene, hit.triangle as usize);
            surface_hit_on(scene, d, hit, facts)
        } else {
            surface_hit(scene, d, hit)
        }
    }

    /// The facts of triangle `t`: memoised when the table is enabled, else derived from the
    /// scene ([`TriangleFacts::of`], `flat` unset), as [`Self::surface_hit`] uses them.
    #[inline]
    pub fn facts(&mut self, scene: &Scene, t: usize) -> TriangleFacts {
        if self.enabled {
            *self.get(scene, t)
        } else {
            TriangleFacts::of(scene, t)
        }
    }

    /// [`Self::facts`] with the table-less derivation kept out of line: for the wavefront's
    /// surface stage, whose row loop the memo serves (inlined there, `TriangleFacts::of` made
    /// the loop spill registers).
    #[inline]
    pub fn facts_memoised(&mut self, scene: &Scene, t: usize) -> TriangleFacts {
        if self.enabled {
            *self.get(scene, t)
        } else {
            derive_out_of_line(scene, t)
        }
    }

    /// The facts of triangle `t` of the generation's `scene`, derived on first use. Only for
    /// an enabled table (after a [`TriangleTable::begin`] of a scene within
    /// [`MAX_TABLE_TRIANGLES`]).
    #[inline]
    pub fn get(&mut self, scene: &Scene, t: usize) -> &TriangleFacts {
        if self.stamp[t] != self.generation {
            self.rows[t] = TriangleFacts::of_with_flat(scene, t);
            self.stamp[t] = self.generation;
        }
        &self.rows[t]
    }
}

/// [`TriangleFacts::of`], never inlined.
#[inline(never)]
fn derive_out_of_line(scene: &Scene, t: usize) -> TriangleFacts {
    TriangleFacts::of(scene, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(name: &str) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../../scenes/{name}/scene.toml"));
        radiant_scene::load_scene(path).unwrap()
    }

    /// The facts as comparable bits.
    fn bits(f: &TriangleFacts) -> String {
        let n = f.ng_front.to_array().map(f32::to_bits);
        let e = f.test_error.to_bits();
        format!(
            "{n:?} {e} {} {:?} {} {:?}",
            f.flat, f.material, f.one_sided, f.light
        )
    }

    #[test]
    fn the_table_gives_each_generations_scene_its_own_facts() {
        let (cornell, veach) = (scene("cornell-box"), scene("veach-mis"));
        let mut table = TriangleTable::default();
        for scene in [&cornell, &veach, &cornell] {
            table.begin(scene);
            // Twice: derived on first use, then read back.
            for _ in 0..2 {
                for t in (0..scene.mesh.triangle_count()).rev() {
                    let expected = TriangleFacts::of_with_flat(scene, t);
                    assert_eq!(bits(table.get(scene, t)), bits(&expected), "triangle {t}");
                }
            }
        }
        // The control: the scenes' first triangles differ, so a row kept from the previous
        // generation would have been caught.
        assert_ne!(
            bits(&TriangleFacts::of_with_flat(&cornell, 0)),
            bits(&TriangleFacts::of_with_flat(&veach, 0))
        );
    }
}
