//! The loader on valid scenes and on every kind of malformed input: each malformed input must
//! give `Err` naming the file, the line or key, and the reason.

use super::*;
use crate::error::Location;
use crate::material::MaterialKind;

const QUAD_OBJ: &str = "\
mtllib quad.mtl
o floor
v -1 0 -1
v 1 0 -1
v 1 0 1
v -1 0 1
usemtl white
f 1 4 3 2
o light
v -0.2 1 -0.2
v 0.2 1 -0.2
v 0.2 1 0.2
v -0.2 1 0.2
usemtl light
f 5 6 7 8
";

const QUAD_MTL: &str = "\
newmtl white
Kd 0.8 0.8 0.8
newmtl light
Kd 0 0 0
Ke 10 10 10
";

const CAMERA: &str = "\
[camera]
position = [0, 1, 3]
look_at = [0, 0.5, 0]
fov = 40
resolution = [32, 24]
";

fn files(scene: &str) -> MemoryFiles {
    let mut f = MemoryFiles::default();
    f.insert("s/scene.toml", scene)
        .insert("s/quad.obj", QUAD_OBJ)
        .insert("s/quad.mtl", QUAD_MTL);
    f
}

fn scene_with(extra: &str) -> String {
    format!("{CAMERA}\n[[mesh]]\nfile = \"quad.obj\"\n{extra}")
}

fn load(files: &MemoryFiles) -> Result<Scene, SceneError> {
    load_scene_from(Path::new("s/scene.toml"), files)
}

fn load_err(files: &MemoryFiles) -> SceneError {
    match load(files) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

fn assert_key(e: &SceneError, file: &str, key: &str, reason: &str) {
    assert_eq!(e.file, Path::new(file), "{e}");
    assert_eq!(e.location, Location::Key(key.to_owned()), "{e}");
    assert!(e.message.contains(reason), "{e}");
}

fn assert_line(e: &SceneError, file: &str, line: usize, reason: &str) {
    assert_eq!(e.file, Path::new(file), "{e}");
    assert_eq!(e.location, Location::Line(line), "{e}");
    assert!(e.message.contains(reason), "{e}");
}

#[test]
fn a_valid_scene_loads_with_its_counts() {
    let scene = load(&files(&scene_with(""))).unwrap();
    assert_eq!(scene.mesh.triangle_count(), 4);
    assert_eq!(scene.shapes.len(), 2);
    assert_eq!(scene.lights.len(), 1);
    assert_eq!(scene.lights.radiance[0], Vec3::splat(10.0));
    assert!((scene.lights.area[0] - 0.16).abs() < 1e-6);
    assert_eq!(scene.materials.kinds_present(), vec![MaterialKind::Diffuse]);
    assert_eq!(scene.materials.count(MaterialKind::Diffuse), 2);
    assert_eq!(
        scene.shapes.name,
        vec!["floor".to_owned(), "light".to_owned()]
    );
}

#[test]
fn the_light_faces_where_its_winding_says() {
    let scene = load(&files(&scene_with(""))).unwrap();
    let t = scene.shapes.first_triangle[1] as usize;
    // f 5 6 7 8 runs counter-clockwise seen from below (-y), so the light emits downwards.
    assert!(scene.mesh.geometric_normal(t).y < -0.99);
}

#[test]
fn a_mirroring_transform_keeps_the_emitting_side() {
    let extra = "transform = { scale = [1, 1, -1] }\n";
    let scene = load(&files(&scene_with(extra))).unwrap();
    let t = scene.shapes.first_triangle[1] as usize;
    assert!(scene.mesh.geometric_normal(t).y < -0.99);
}

#[test]
fn toml_overrides_the_mtl_material_of_the_same_name() {
    let extra = "\n[materials.white]\ntype = \"rough_conductor\"\nalpha = 0.2\n\n[materials.light]\nemission = [1, 2, 3]\ntwo_sided = true\n";
    let scene = load(&files(&scene_with(extra))).unwrap();
    assert_eq!(scene.materials.count(MaterialKind::RoughConductor), 1);
    assert_eq!(scene.lights.radiance[0], Vec3::new(1.0, 2.0, 3.0));
    assert!(scene.lights.two_sided[0]);
    let expected = 2.0 * core::f32::consts::PI * 0.16 * 2.0;
    assert!(
        (scene.lights.power[0] - expected).abs() < 1e-4,
        "{}",
        scene.lights.power[0]
    );
}

#[test]
fn unused_materials_are_not_filed() {
    let extra = "\n[materials.gold]\ntype = \"conductor\"\neta = [0.14, 0.37, 1.44]\nk = [3.98, 2.38, 1.60]\n";
    let scene = load(&files(&scene_with(extra))).unwrap();
    assert_eq!(scene.materials.count(MaterialKind::Conductor), 0);
    assert!(scene.materials.id_of("gold").is_none());
}

#[test]
fn mesh_material_override_applies_to_every_object() {
    let extra = "material = \"gold\"\n\n[materials.gold]\ntype = \"conductor\"\n";
    let scene = load(&files(&scene_with(extra))).unwrap();
    assert_eq!(
        scene.materials.kinds_present(),
        vec![MaterialKind::Conductor]
    );
    assert!(scene.lights.is_empty());
}

#[test]
fn missing_scene_file() {
    let e = load_err(&MemoryFiles::default());
    assert_eq!(
        (e.file.as_path(), &e.location),
        (Path::new("s/scene.toml"), &Location::File)
    );
    assert!(e.message.contains("cannot read scene file"), "{e}");
}

#[test]
fn missing_obj_file() {
    let mut f = files(&scene_with(""));
    f.files.remove(Path::new("s/quad.obj"));
    let e = load_err(&f);
    assert_eq!(
        (e.file.as_path(), &e.location),
        (Path::new("s/quad.obj"), &Location::File)
    );
    assert!(e.message.contains("cannot read OBJ file"), "{e}");
}

#[test]
fn missing_mtl_file() {
    let mut f = files(&scene_with(""));
    f.files.remove(Path::new("s/quad.mtl"));
    let e = load_err(&f);
    assert_eq!(
        (e.file.as_path(), &e.location),
        (Path::new("s/quad.mtl"), &Location::File)
    );
}

#[test]
fn bad_toml_type() {
    let scene = scene_with("").replace("fov = 40", "fov = \"wide\"");
    let e = load_err(&files(&scene));
    assert_line(&e, "s/scene.toml", 4, "invalid type");
}

#[test]
fn unknown_key() {
    let e = load_err(&files(&scene_with("colour = 3\n")));
    assert_line(&e, "s/scene.toml", 9, "unknown field `colour`");
}

#[test]
fn unknown_material_type() {
    let e = load_err(&files(&scene_with(
        "\n[materials.white]\ntype = \"glass\"\n",
    )));
    assert_key(
        &e,
        "s/scene.toml",
        "materials.white.type",
        "unknown material type `glass`",
    );
}

#[test]
fn negative_radiance() {
    let e = load_err(&files(&scene_with(
        "\n[materials.light]\nemission = [1, -2, 1]\n",
    )));
    assert_key(
        &e,
        "s/scene.toml",
        "materials.light.emission",
        "finite and ≥ 0",
    );
}

#[test]
fn nan_radiance() {
    let e = load_err(&files(&scene_with(
        "\n[materials.light]\nemission = [1, nan, 1]\n",
    )));
    assert_key(
        &e,
        "s/scene.toml",
        "materials.light.emission",
        "finite and ≥ 0",
    );
}

#[test]
fn negative_radiance_in_the_mtl() {
    let mut f = files(&scene_with(""));
    f.insert("s/quad.mtl", QUAD_MTL.replace("Ke 10 10 10", "Ke 10 -1 10"));
    let e = load_err(&f);
    assert_key(&e, "s/quad.mtl", "newmtl light / Ke", "finite and ≥ 0");
}

#[test]
fn zero_area_light() {
    let mut f = files(&scene_with(""));
    f.insert(
        "s/quad.obj",
        QUAD_OBJ.replace("v 0.2 1 0.2\nv -0.2 1 0.2", "v 0.2 1 -0.2\nv -0.2 1 -0.2"),
    );
    let e = load_err(&f);
    assert_key(&e, "s/quad.obj", "o light", "zero area");
}

#[test]
fn resolution_zero() {
    let e = load_err(&files(&scene_with("").replace("[32, 24]", "[0, 24]")));
    assert_key(&e, "s/scene.toml", "camera.resolution", "got 0 x 24");
}

#[test]
fn resolution_over_the_limit() {
    let e = load_err(&files(&scene_with("").replace("[32, 24]", "[32, 32769]")));
    assert_key(&e, "s/scene.toml", "camera.resolution", "1..=32768");
}

#[test]
fn negative_resolution_is_a_type_error() {
    let e = load_err(&files(&scene_with("").replace("[32, 24]", "[-32, 24]")));
    assert_line(&e, "s/scene.toml", 5, "invalid value");
}

#[test]
fn obj_with_out_of_range_indices() {
    let mut f = files(&scene_with(""));
    f.insert("s/quad.obj", QUAD_OBJ.replace("f 5 6 7 8", "f 5 6 7 9"));
    let e = load_err(&f);
    assert_line(
        &e,
        "s/quad.obj",
        15,
        "vertex index 9 is out of range: 8 defined",
    );
}

#[test]
fn obj_with_a_bad_number() {
    let mut f = files(&scene_with(""));
    f.insert("s/quad.obj", QUAD_OBJ.replace("v 1 0 1", "v 1 zero 1"));
    let e = load_err(&f);
    assert_line(&e, "s/quad.obj", 5, "position parse error");
}

#[test]
fn obj_with_a_nan_vertex() {
    let mut f = files(&scene_with(""));
    f.insert("s/quad.obj", QUAD_OBJ.replace("v 1 0 1", "v 1 nan 1"));
    let e = load_err(&f);
    assert_key(&e, "s/quad.obj", "o floor", "not finite");
}

#[test]
fn empty_scene() {
    let e = load_err(&files(CAMERA));
    assert_key(&e, "s/scene.toml", "mesh", "no triangles");
}

#[test]
fn unknown_mesh_material() {
    let e = load_err(&files(&scene_with("material = \"nothing\"\n")));
    assert_key(
        &e,
        "s/scene.toml",
        "mesh[0].material",
        "no material is called `nothing`",
    );
}

#[test]
fn alpha_out_of_range() {
    let e = load_err(&files(&scene_with(
        "\n[materials.white]\ntype = \"rough_conductor\"\nalpha = 1.5\n",
    )));
    assert_key(&e, "s/scene.toml", "materials.white.alpha", "(0, 1]");
}

#[test]
fn albedo_over_one() {
    let e = load_err(&files(&scene_with(
        "\n[materials.white]\nalbedo = [1.2, 0.5, 0.5]\n",
    )));
    assert_key(&e, "s/scene.toml", "materials.white.albedo", "[0, 1]");
}

#[test]
fn degenerate_camera() {
    let e = load_err(&files(
        &scene_with("").replace("look_at = [0, 0.5, 0]", "look_at = [0, 1, 3]"),
    ));
    assert_key(&e, "s/scene.toml", "camera", "look_at must differ");
}

/// A quad with `vt` corners (0, 0) … (1, 1), for `reflectance_texture`.
const UV_QUAD_OBJ: &str = "\
v -1 0 -1
v 1 0 -1
v 1 0 1
vt 0 0
vt 1 0
vt 1 1
f 1/1 3/3 2/2
";

/// A 2 × 1 RGB PNG: red, then blue.
fn two_pixel_png() -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, 2, 1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().unwrap();
        w.write_image_data(&[255, 0, 0, 0, 0, 255]).unwrap();
    }
    out
}

fn textured_files(material: &str) -> MemoryFiles {
    let scene = format!(
        "{CAMERA}\n[[mesh]]\nfile = \"uv.obj\"\nmaterial = \"wood\"\n\n[materials.wood]\n{material}"
    );
    let mut f = MemoryFiles::default();
    f.insert("s/scene.toml", scene)
        .insert("s/uv.obj", UV_QUAD_OBJ)
        .insert("s/wood.png", two_pixel_png());
    f
}

#[test]
fn a_reflectance_texture_files_a_textured_diffuse_with_flipped_v() {
    let scene = load(&textured_files(
        "type = \"diffuse\"\nreflectance_texture = \"wood.png\"\n",
    ))
    .unwrap();
    let m = &scene.materials;
    assert_eq!(m.kinds_present(), vec![MaterialKind::TexturedDiffuse]);
    assert_eq!(m.textures.len(), 1);
    assert_eq!((m.textures[0].width, m.textures[0].height), (2, 1));
    // vt (u, v) becomes (u, 1 − v): OBJ's v runs up, a bitmap's down.
    use glam::Vec2;
    assert_eq!(
        scene.mesh.uvs,
        vec![[
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0)
        ]]
    );
    // The left pixel's centre is red and the right one's blue, in linear values.
    let tex = &m.textures[0];
    assert_eq!(tex.eval(Vec2::new(0.25, 0.5)), glam::Vec3::X);
    assert_eq!(tex.eval(Vec2::new(0.75, 0.5)), glam::Vec3::Z);
}

#[test]
fn a_bad_reflectance_texture_is_an_error_at_its_key() {
    let key = "materials.wood.reflectance_texture";
    let e = load_err(&textured_files(
        "type = \"diffuse\"\nreflectance_texture = \"missing.png\"\n",
    ));
    assert_key(&e, "s/scene.toml", key, "missing.png");
    let files = textured_files("type = \"diffuse\"\nreflectance_texture = \"uv.obj\"\n");
    assert_key(&load_err(&files), "s/scene.toml", key, "not a PNG or JPEG");
    let e = load_err(&textured_files(
        "type = \"diffuse\"\nalbedo = [0.5, 0.5, 0.5]\nreflectance_texture = \"wood.png\"\n",
    ));
    assert_key(&e, "s/scene.toml", key, "not both");
    let e = load_err(&textured_files(
        "type = \"conductor\"\nreflectance_texture = \"wood.png\"\n",
    ));
    assert_key(&e, "s/scene.toml", key, "does not apply");
}

#[test]
fn an_unused_textured_material_reads_no_file() {
    let scene = format!(
        "{}\n[materials.unused]\ntype = \"diffuse\"\nreflectance_texture = \"missing.png\"\n",
        scene_with("")
    );
    let scene = load(&files(&scene)).unwrap();
    assert!(scene.materials.textures.is_empty());
    assert!(scene.mesh.uvs.is_empty());
}

#[test]
fn dielectric_materials_file_both_sides() {
    let extra = "\n[materials.white]\ntype = \"dielectric\"\nint_ior = 1.33\n\
                 specular_transmittance = [0.9, 0.8, 0.7]\n\n\
                 [materials.light]\ntype = \"thin_dielectric\"\next_ior = 1.2\n";
    let scene = load(&files(&scene_with(extra))).unwrap();
    let m = &scene.materials;
    assert_eq!(m.count(MaterialKind::Dielectric), 1);
    assert_eq!(m.count(MaterialKind::ThinDielectric), 1);
    let id = m.id_of("white").unwrap() as usize;
    assert!(!m.one_sided[id], "a dielectric is never one-sided");
    let front = m.refs[id];
    assert_eq!(front.kind, MaterialKind::Dielectric);
    let eta = 1.33 / material_entry::DEFAULT_EXT_IOR;
    assert!((m.dielectric[front.index as usize].eta - eta).abs() < 1e-6);
    let back = front.seen_from(false);
    assert_eq!(back.index, front.index + 1);
    assert!((m.dielectric[back.index as usize].eta - 1.0 / eta).abs() < 1e-6);
    assert_eq!(
        m.dielectric[back.index as usize].specular_transmittance,
        glam::Vec3::new(0.9, 0.8, 0.7)
    );
    let thin = &m.thin_dielectric[0];
    assert!((thin.eta - material_entry::DEFAULT_INT_IOR / 1.2).abs() < 1e-6);
    assert_eq!(thin.specular_reflectance, glam::Vec3::ONE);
}

#[test]
fn dielectric_parameters_are_checked() {
    for (keys, key, reason) in [
        ("int_ior = 0", "int_ior", "finite and > 0"),
        ("int_ior = -1.5", "int_ior", "finite and > 0"),
        ("ext_ior = nan", "ext_ior", "finite and > 0"),
        ("ext_ior = inf", "ext_ior", "finite and > 0"),
        (
            "int_ior = 1e-30\next_ior = 1e30",
            "int_ior",
            "not a finite ratio",
        ),
        (
            "specular_transmittance = [1, 2, 1]",
            "specular_transmittance",
            "[0, 1]",
        ),
        ("one_sided = true", "one_sided", "cannot be one-sided"),
        ("albedo = [0.5, 0.5, 0.5]", "albedo", "does not apply"),
        ("eta = [1, 1, 1]", "eta", "does not apply"),
    ] {
        for kind in ["dielectric", "thin_dielectric"] {
            let extra = format!("\n[materials.white]\ntype = \"{kind}\"\n{keys}\n");
            let e = load_err(&files(&scene_with(&extra)));
            assert_key(
                &e,
                "s/scene.toml",
                &format!("materials.white.{key}"),
                reason,
            );
        }
    }
    let e = load_err(&files(&scene_with(
        "\n[materials.white]\ntype = \"diffuse\"\nint_ior = 1.5\n",
    )));
    assert_key(
        &e,
        "s/scene.toml",
        "materials.white.int_ior",
        "does not apply",
    );
}

#[test]
fn rough_dielectrics_file_both_sides() {
    let extra = "\n[materials.white]\ntype = \"rough_dielectric\"\nalpha = 0.3\nint_ior = 1.33\n\
                 specular_transmittance = [0.9, 0.8, 0.7]\n\n\
                 [materials.light]\ntype = \"rough_dielectric\"\nalpha = 1e-6\n\
                 distribution = \"beckmann\"\n";
    let scene = load(&files(&scene_with(extra))).unwrap();
    let m = &scene.materials;
    assert_eq!(m.count(MaterialKind::RoughDielectric), 2);
    let id = m.id_of("white").unwrap() as usize;
    assert!(!m.one_sided[id], "a rough dielectric is never one-sided");
    let front = m.refs[id];
    assert_eq!(front.kind, MaterialKind::RoughDielectric);
    let glass = m.rough_dielectric[front.index as usize];
    let eta = 1.33 / material_entry::DEFAULT_EXT_IOR;
    assert!((glass.eta - eta).abs() < 1e-6);
    assert_eq!(glass.alpha, 0.3);
    assert_eq!(glass.distribution, crate::bsdf::MicrofacetDistribution::Ggx);
    assert_eq!(glass.specular_reflectance, glam::Vec3::ONE);
    let back = front.seen_from(false);
    assert_eq!(back.index, front.index + 1);
    let inside = m.rough_dielectric[back.index as usize];
    assert!((inside.eta - 1.0 / eta).abs() < 1e-6);
    assert_eq!(
        inside.specular_transmittance,
        glam::Vec3::new(0.9, 0.8, 0.7)
    );
    let light = m.rough_dielectric[m.refs[m.id_of("light").unwrap() as usize].index as usize];
    assert_eq!(
        light.distribution,
        crate::bsdf::MicrofacetDistribution::Beckmann
    );
    assert_eq!(light.alpha, 1e-4, "α below 1e-4 is raised to it");
}

#[test]
fn rough_dielectric_parameters_are_checked() {
    for (keys, key, reason) in [
        ("alpha = 0", "alpha", "(0, 1]"),
        ("alpha = -0.1", "alpha", "(0, 1]"),
        ("alpha = nan", "alpha", "(0, 1]"),
        ("alpha = 1.5", "alpha", "(0, 1]"),
        ("int_ior = 1.5", "alpha", "missing"),
        ("alpha = 0.1\nint_ior = 0", "int_ior", "finite and > 0"),
        ("alpha = 0.1\nint_ior = -1.5", "int_ior", "finite and > 0"),
        (
            "alpha = 0.1\nint_ior = 1.2\next_ior = 1.2",
            "int_ior",
            "must differ",
        ),
        (
            "alpha = 0.1\ndistribution = \"phong\"",
            "distribution",
            "expected ggx or beckmann",
        ),
        (
            "alpha = 0.1\none_sided = true",
            "one_sided",
            "cannot be one-sided",
        ),
        (
            "alpha = 0.1\nalbedo = [0.5, 0.5, 0.5]",
            "albedo",
            "does not apply",
        ),
        (
            "alpha = 0.1\nspecular_reflectance = [1, 2, 1]",
            "specular_reflectance",
            "[0, 1]",
        ),
    ] {
        let extra = format!("\n[materials.white]\ntype = \"rough_dielectric\"\n{keys}\n");
        let e = load_err(&files(&scene_with(&extra)));
        assert_key(
            &e,
            "s/scene.toml",
            &format!("materials.white.{key}"),
            reason,
        );
    }
}

#[test]
fn plastic_kinds_load_with_their_defaults() {
    let extra = "\n[materials.white]\ntype = \"plastic\"\nalbedo = [0.8, 0.3, 0.2]\nint_ior = 1.9\nnonlinear = true\n\n[materials.light]\ntype = \"rough_plastic\"\nalpha = 0.2\ndistribution = \"beckmann\"\n";
    let scene = load(&files(&scene_with(extra))).unwrap();
    let m = &scene.materials;
    assert_eq!(m.count(MaterialKind::Plastic), 1);
    assert_eq!(m.count(MaterialKind::RoughPlastic), 1);
    let p = m.plastic[0].params();
    assert_eq!(p.diffuse_reflectance, Vec3::new(0.8, 0.3, 0.2));
    assert!((p.eta - 1.9 / 1.000277).abs() < 1e-6 && p.nonlinear);
    let r = &m.rough_plastic[0];
    assert_eq!(r.alpha(), 0.2);
    assert_eq!(
        r.distribution(),
        crate::bsdf::MicrofacetDistribution::Beckmann
    );
    assert_eq!(r.params().diffuse_reflectance, Vec3::splat(0.5));
    assert!((r.params().eta - 1.49 / 1.000277).abs() < 1e-6 && !r.params().nonlinear);
}

#[test]
fn bad_plastic_entries_name_their_key() {
    let cases = [
        ("type = \"plastic\"\nint_ior = 1.0\n", "int_ior", "(1, 10]"),
        ("type = \"plastic\"\next_ior = -2\n", "ext_ior", "> 0"),
        (
            "type = \"plastic\"\nalpha = 0.1\n",
            "alpha",
            "does not apply",
        ),
        (
            "type = \"plastic\"\neta = [1, 1, 1]\n",
            "eta",
            "does not apply",
        ),
        ("type = \"rough_plastic\"\n", "alpha", "missing"),
        (
            "type = \"rough_plastic\"\nalpha = 0.1\ndistribution = \"phong\"\n",
            "distribution",
            "ggx or beckmann",
        ),
        (
            "type = \"rough_plastic\"\nalpha = 0.1\nspecular_reflectance = [2, 1, 1]\n",
            "specular_reflectance",
            "[0, 1]",
        ),
        (
            "type = \"diffuse\"\nint_ior = 1.5\n",
            "int_ior",
            "does not apply",
        ),
        (
            "type = \"conductor\"\nnonlinear = true\n",
            "nonlinear",
            "does not apply",
        ),
    ];
    for (entry, key, message) in cases {
        let e = load_err(&files(&scene_with(&format!(
            "\n[materials.white]\n{entry}"
        ))));
        assert_key(
            &e,
            "s/scene.toml",
            &format!("materials.white.{key}"),
            message,
        );
    }
}

#[test]
fn spheres_are_analytic_and_can_emit() {
    let f = files(&scene_with(
        "[[sphere]]\ncenter = [0, 2, 0]\nradius = 0.25\nmaterial = \"light\"\n\
         [[sphere]]\ncenter = [1, 0.5, 0]\nradius = 0.5\nflip_normals = true\n",
    ));
    let scene = load(&f).unwrap();
    assert_eq!(scene.spheres.len(), 2);
    assert_eq!(scene.spheres.inward, vec![false, true]);
    assert_eq!(
        scene.lights.len(),
        2,
        "the quad's light and the first sphere"
    );
    let l = scene
        .lights
        .sphere
        .iter()
        .position(|s| s.is_some())
        .unwrap();
    let area = 4.0 * core::f32::consts::PI * 0.0625;
    assert!((scene.lights.area[l] / area - 1.0).abs() < 1e-6);
    let shape = scene.spheres.shape[0] as usize;
    assert_eq!(scene.shapes.light[shape], Some(l as u32));
    assert_eq!(scene.shapes.triangle_count[shape], 0);
    let hit = scene
        .bvh
        .intersect(&radiant_geometry::Ray::new(
            Vec3::new(0.0, 3.0, 0.0),
            -Vec3::Y,
        ))
        .unwrap();
    assert_eq!((hit.sphere(), hit.t), (Some(0), 0.75));
}

#[test]
fn bad_sphere_keys_are_errors_naming_the_key() {
    let cases = [
        ("radius = 0", "sphere[0].radius"),
        ("radius = -1", "sphere[0].radius"),
        ("radius = nan", "sphere[0].radius"),
        ("radius = inf", "sphere[0].radius"),
        ("radius = 1\nmaterial = \"nope\"", "sphere[0].material"),
    ];
    for (body, want) in cases {
        let f = files(&scene_with(&format!(
            "[[sphere]]\ncenter = [0, 0, 0]\n{body}\n"
        )));
        let e = load_err(&f);
        assert_eq!(e.location, Location::Key(want.into()), "{body}: {e}");
    }
    let f = files(&scene_with(
        "[[sphere]]\ncenter = [nan, 0, 0]\nradius = 1\n",
    ));
    let e = load_err(&f);
    assert_eq!(e.location, Location::Key("sphere[0].center".into()), "{e}");
    let f = files(&scene_with("[[sphere]]\nradius = 1\n"));
    let e = load_err(&f);
    assert!(e.to_string().contains("center"), "{e}");
}

/// `[environment]` reads the same map as Mitsuba's `envmap` with the same file, scale and
/// rotation (radiance and density equal in every direction tried); a missing file and a bad
/// scale are errors at their keys.
#[test]
fn the_toml_environment_is_mitsubas_envmap() {
    let sky = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/scenes/mitsuba-xml/textures/sky.exr"),
    )
    .unwrap();
    let toml = scene_with(
        "[environment]\nfile = \"sky.exr\"\nscale = 0.8\nrotate = { axis = [0, 1, 0], angle = 60 }\n",
    );
    let mut f = files(&toml);
    f.insert("s/sky.exr", sky.clone());
    let from_toml = load(&f).unwrap();
    let xml = "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n\
        <emitter type=\"envmap\"><string name=\"filename\" value=\"sky.exr\"/>\
        <float name=\"scale\" value=\"0.8\"/><transform name=\"to_world\">\
        <rotate y=\"1\" angle=\"60\"/></transform></emitter>\n\
        <shape type=\"sphere\"/>\n</scene>\n";
    let mut g = MemoryFiles::default();
    g.insert("x/scene.xml", xml).insert("x/sky.exr", sky);
    let from_xml = load_scene_from(Path::new("x/scene.xml"), &g).unwrap();
    let (a, b) = (
        from_toml.lights.environment.as_ref().unwrap(),
        from_xml.lights.environment.as_ref().unwrap(),
    );
    for k in 0..50 {
        let t = k as f32 * 0.37;
        let w = Vec3::new(t.sin() * (0.3 * t).cos(), (0.7 * t).cos(), t.cos()).normalize();
        assert!((a.radiance(w) - b.radiance(w)).length() < 1e-5, "{w}");
        assert!(
            (a.pdf(w) - b.pdf(w)).abs() <= 1e-5 * a.pdf(w).max(1.0),
            "{w}"
        );
    }
    assert!(a.radiance(Vec3::Y).max_element() > 0.0);
    let missing = load_err(&files(&scene_with("[environment]\nfile = \"none.exr\"\n")));
    assert_key(&missing, "s/scene.toml", "environment.file", "cannot read");
    let mut f = files(&scene_with(
        "[environment]\nfile = \"sky.exr\"\nscale = -1\n",
    ));
    f.insert(
        "s/sky.exr",
        std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../tests/scenes/mitsuba-xml/textures/sky.exr"),
        )
        .unwrap(),
    );
    assert_key(&load_err(&f), "s/scene.toml", "environment.scale", "> 0");
}
