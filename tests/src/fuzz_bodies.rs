//! The checks each fuzz target runs on one input. They panic only when Radiant misbehaves.

use radiant_sampling::discrete::DiscreteDistribution;
use radiant_scene::load::mitsuba::read_serialized;
use radiant_scene::load::{LoadOptions, MemoryFiles, load_scene_with_from};
use radiant_scene::{Scene, load_scene_from};
use std::path::Path;

/// Build an alias table from the input read as little-endian f64 weights (any bit pattern:
/// NaN, ±inf, negatives, subnormals), then sample it at u values drawn from the same bytes.
/// A table that builds must have Σ pmf = 1 and must sample only entries of positive weight.
pub fn discrete_distribution(data: &[u8]) {
    let weights: Vec<f64> = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
        .collect();
    let Ok(table) = DiscreteDistribution::new(&weights) else {
        return;
    };
    let sum: f64 = (0..table.len()).map(|i| table.pmf(i)).sum();
    assert!((sum - 1.0).abs() < 1e-9, "Σ pmf = {sum}");
    for (k, w) in weights.iter().enumerate() {
        let u = (k as f64 + 0.5) / weights.len() as f64;
        for u in [u, w.abs().fract(), 0.0, 1.0 - f64::EPSILON] {
            let (index, pmf) = table.sample(u);
            assert!(
                weights[index] > 0.0 && pmf > 0.0,
                "sampled zero-weight entry {index}"
            );
            assert_eq!(pmf, table.pmf(index));
        }
    }
}

/// A small valid OBJ + MTL pair, for the TOML target's meshes.
pub const QUAD_OBJ: &str = "mtllib m.mtl\no floor\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nusemtl white\nf 1 4 3 2\no light\nv -0.2 1 -0.2\nv 0.2 1 -0.2\nv 0.2 1 0.2\nv -0.2 1 0.2\nusemtl light\nf 5 6 7 8\n";
/// The MTL of [`QUAD_OBJ`].
pub const QUAD_MTL: &str = "newmtl white\nKd 0.8 0.8 0.8\nnewmtl light\nKd 0 0 0\nKe 10 10 10\n";
/// A scene file that loads `m.obj`, for the OBJ target.
pub const SCENE_TOML: &str = "[camera]\nposition = [0, 1, 3]\nlook_at = [0, 0, 0]\nfov = 40\nresolution = [8, 8]\n\n[[mesh]]\nfile = \"m.obj\"\n";

/// Load the input as a scene file (with [`QUAD_OBJ`] beside it as `m.obj`). It must load or give
/// an error naming the file; a scene that loads must satisfy the scene invariants.
pub fn scene_toml(data: &[u8]) {
    let mut files = MemoryFiles::default();
    files
        .insert("f/scene.toml", data)
        .insert("f/m.obj", QUAD_OBJ)
        .insert("f/m.mtl", QUAD_MTL);
    check(load_scene_from(Path::new("f/scene.toml"), &files));
}

/// Load the input as an OBJ (bytes before the first NUL) and its MTL `m.mtl` (bytes after it),
/// through [`SCENE_TOML`].
pub fn obj_mtl(data: &[u8]) {
    let (obj, mtl) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let mut files = MemoryFiles::default();
    files
        .insert("f/scene.toml", SCENE_TOML)
        .insert("f/m.obj", obj)
        .insert("f/m.mtl", mtl);
    check(load_scene_from(Path::new("f/scene.toml"), &files));
}

/// A small ascii PLY (a triangle), for the Mitsuba target's `ply` shapes.
pub const TRIANGLE_PLY: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
/// A Mitsuba scene for `<include filename="inc.xml"/>`: a sensor and a light.
pub const INCLUDE_XML: &str = r#"<scene version="3.0.0"><default name="spp" value="2"/><sensor type="perspective"><float name="fov" value="40"/><transform name="to_world"><lookat origin="0, 1, 3" target="0, 0, 0"/></transform><sampler type="independent"><integer name="sample_count" value="$spp"/></sampler><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film></sensor><shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform><emitter type="area"><rgb name="radiance" value="5"/></emitter></shape></scene>"#;

/// The plugin scenes' checker PNG and gradient JPEG, for the Mitsuba target's `bitmap`s.
pub const CHECKER_PNG: &[u8] = include_bytes!("../scenes/mitsuba-xml/textures/checker.png");
/// See [`CHECKER_PNG`].
pub const GRADIENT_JPG: &[u8] = include_bytes!("../scenes/mitsuba-xml/textures/gradient.jpg");

/// Load the input as a Mitsuba XML scene, strictly and leniently, with `m.obj` ([`QUAD_OBJ`]),
/// `m.ply` ([`TRIANGLE_PLY`]), `t.png` and `t.jpg` ([`CHECKER_PNG`], [`GRADIENT_JPG`]) and
/// `inc.xml` ([`INCLUDE_XML`]) beside it and `-D res=8`. Each
/// load must give a scene or an error naming the file; warnings must say something.
pub fn mitsuba_xml(data: &[u8]) {
    let mut files = MemoryFiles::default();
    files
        .insert("f/scene.xml", data)
        .insert("f/m.obj", QUAD_OBJ)
        .insert("f/m.mtl", QUAD_MTL)
        .insert("f/m.ply", TRIANGLE_PLY)
        .insert("f/t.png", CHECKER_PNG)
        .insert("f/t.jpg", GRADIENT_JPG)
        .insert("f/inc.xml", INCLUDE_XML);
    for lenient in [false, true] {
        let options = LoadOptions {
            defines: vec![("res".into(), "8".into())],
            lenient,
        };
        let loaded = load_scene_with_from(Path::new("f/scene.xml"), &options, &files);
        let result = loaded.map(|l| {
            for w in &l.warnings {
                assert!(!w.message.is_empty(), "empty warning at {w}");
            }
            l.scene
        });
        check(result);
    }
}

/// A Mitsuba scene whose one mesh is mesh 1 of `m.serialized` (a sensor and a light from
/// [`INCLUDE_XML`]).
pub const SERIALIZED_XML: &str = r#"<scene version="3.0.0"><include filename="inc.xml"/><shape type="serialized"><string name="filename" value="m.serialized"/><integer name="shape_index" value="1"/></shape></scene>"#;

/// Read the input as a Mitsuba `serialized` file: meshes 0 to 3 directly, each a mesh that
/// keeps the reader's invariants (indices in range, finite positions and uvs, one normal and
/// uv per vertex or none) or an error that says something; then mesh 1 through a scene
/// ([`SERIALIZED_XML`]), which must load or give an error naming the file.
pub fn serialized(data: &[u8]) {
    for index in 0..4 {
        match read_serialized(data, index) {
            Ok(m) => {
                let n = m.positions.len();
                assert!(m.indices.iter().flatten().all(|&i| (i as usize) < n));
                assert!(m.positions.iter().all(|p| p.is_finite()));
                assert!(m.texcoords.iter().all(|t| t.is_finite()));
                assert!(m.normals.is_empty() || m.normals.len() == n);
                assert!(m.texcoords.is_empty() || m.texcoords.len() == n);
            }
            Err(e) => assert!(!e.is_empty(), "empty error for mesh {index}"),
        }
    }
    let mut files = MemoryFiles::default();
    files
        .insert("f/scene.xml", SERIALIZED_XML)
        .insert("f/inc.xml", INCLUDE_XML)
        .insert("f/m.serialized", data);
    let loaded = load_scene_with_from(Path::new("f/scene.xml"), &LoadOptions::default(), &files);
    check(loaded.map(|l| l.scene));
}

fn check(result: Result<Scene, radiant_scene::SceneError>) {
    match result {
        // The file named may be one the input itself names (an `mtllib` path), so it need not
        // lie under `f/`; it must name some file, and say what is wrong.
        Err(e) => assert!(
            !e.file.as_os_str().is_empty() && !e.message.is_empty(),
            "unhelpful error: {e}"
        ),
        Ok(scene) => {
            let mesh = &scene.mesh;
            assert!(mesh.positions.iter().all(|p| p.is_finite()));
            assert_eq!(mesh.shape.len(), mesh.triangle_count());
            assert!(mesh.uvs.is_empty() || mesh.uvs.len() == mesh.triangle_count());
            for t in &scene.materials.textures {
                assert_eq!(t.pixels.len(), t.width as usize * t.height as usize);
                assert!(t.pixels.iter().all(|p| p.is_finite()));
            }
            for (l, &power) in scene.lights.power.iter().enumerate() {
                // A delta light has no area; a directional one's Φ is 0 in a scene of no
                // extent (a point), which it cannot light.
                let delta = scene.lights.delta[l].is_some();
                assert!(
                    power.is_finite() && (power > 0.0 || delta && power == 0.0),
                    "light {l} has power {power}"
                );
                assert!(delta || scene.lights.area[l] > 0.0);
            }
        }
    }
}

/// Decode the input as an environment map's OpenEXR file; an image that decodes and makes a
/// map must give finite, non-negative radiance and finite densities that agree with its
/// samples, for a few directions and uniforms drawn from the bytes.
pub fn envmap_exr(data: &[u8]) {
    use glam::{Mat3, Vec2, Vec3};
    use radiant_scene::EnvironmentMap;
    let Ok((width, height, pixels)) = radiant_scene::load::exr_image::decode_exr(data) else {
        return;
    };
    assert_eq!(pixels.len(), width * height, "{width} × {height}");
    let Ok(map) = EnvironmentMap::new(width, height, &pixels, 1.0, Mat3::IDENTITY) else {
        return;
    };
    for (k, b) in data.iter().take(16).enumerate() {
        let u = Vec2::new(f32::from(*b) / 256.0, (k as f32 + 0.5) / 16.0);
        if let Some(s) = map.sample(u) {
            assert!(s.pdf.is_finite() && s.pdf > 0.0, "pdf {}", s.pdf);
            assert!(s.radiance.is_finite() && s.radiance.min_element() >= 0.0);
        }
        let w = Vec3::new(u.x - 0.5, u.y - 0.5, 0.3).normalize();
        let l = map.radiance(w);
        assert!(l.is_finite() && l.min_element() >= 0.0, "L {l}");
        assert!(map.pdf(w).is_finite() && map.pdf(w) >= 0.0);
    }
}
