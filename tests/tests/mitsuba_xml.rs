//! The Mitsuba 3 XML importer across crates: Bitterli's Cornell box loads unchanged from
//! ../shared/references/cornell-box/scene_v3.xml, matches the hand-written TOML scene, and
//! renders to Mitsuba 3.9.1's reference; every plugin scene in tests/scenes/mitsuba-xml renders;
//! every kind of malformed file gives an error at its line.
//!
//! The convergence test renders 256 spp of the whole image once, as passes of 16, 48 and 192
//! samples (fresh sample indices each), at the reference's 256 × 256 with its tent filter
//! splatted as Mitsuba's film does (the XML's default reconstruction), and measures relMSE
//! against the reference after 16, 64 and 256 spp: it must fall as 1/spp (log–log slope in
//! [−1.15, −0.85]) and the mean must end within 1%, per channel too. A 3% bias applied to the
//! same images must leave the slope band (negative control).

use radiant_render::compare::compare_images;
use radiant_render::control::RenderControl;
use radiant_render::output::exr::read_exr;
use radiant_render::progressive::ProgressiveRender;
use radiant_render::strategy::{PixelFilter, Reconstruction};
use radiant_render::{RenderSettings, Strategy, render};
use radiant_scene::load::{LoadOptions, LoadedScene, load_scene_with};
use radiant_scene::material::MaterialDesc;
use radiant_scene::{Location, Scene, SceneError, load_scene};
use std::path::{Path, PathBuf};

fn shared(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/references/cornell-box")
        .join(file)
}

fn scenes(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/mitsuba-xml")
        .join(file)
}

fn defines(pairs: &[(&str, &str)]) -> LoadOptions {
    LoadOptions {
        defines: pairs
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        lenient: false,
    }
}

fn cornell_xml() -> LoadedScene {
    load_scene_with(
        shared("scene_v3.xml"),
        &defines(&[("resx", "256"), ("resy", "256")]),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Per triangle, its material (with one-sidedness) and whether it emits, sorted: the same
/// multiset means the same surfaces whatever the order the files list them in.
fn surfaces(scene: &Scene) -> Vec<String> {
    let mut out: Vec<String> = (0..scene.mesh.triangle_count())
        .map(|t| {
            let s = scene.mesh.shape[t] as usize;
            let m = scene.shapes.material[s] as usize;
            let desc = match scene.materials.refs[m].kind {
                radiant_scene::MaterialKind::Diffuse => MaterialDesc::Diffuse(
                    scene.materials.diffuse[scene.materials.refs[m].index as usize],
                ),
                other => panic!("the Cornell box has only diffuse materials, got {other:?}"),
            };
            let light = scene.shapes.light[s].map(|l| scene.lights.radiance[l as usize]);
            format!(
                "{desc:?} one_sided={} light={light:?}",
                scene.materials.one_sided[m]
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn cornell_xml_matches_the_hand_written_toml_scene() {
    let loaded = cornell_xml();
    let xml = loaded.scene;
    let toml =
        load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-cornell/scene.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    assert_eq!(xml.mesh.triangle_count(), toml.mesh.triangle_count());
    assert_eq!(surfaces(&xml), surfaces(&toml));
    assert_eq!(xml.lights.len(), 1);
    assert_eq!(toml.lights.len(), 1);
    assert_eq!(xml.lights.radiance, toml.lights.radiance);
    assert_eq!(xml.lights.two_sided, toml.lights.two_sided);
    assert!((xml.lights.area[0] / toml.lights.area[0] - 1.0).abs() < 1e-4);
    let (a, b) = (xml.camera, toml.camera);
    assert_eq!(a.resolution, b.resolution);
    for (u, v) in [
        (a.position, b.position),
        (a.forward, b.forward),
        (a.right, b.right),
        (a.up, b.up),
    ] {
        assert!((u - v).length() < 1e-5, "{u} vs {v}");
    }
    assert!((a.tan_half - b.tan_half).length() < 1e-6);
    assert_eq!(xml.render.max_depth, toml.render.max_depth);
    assert_eq!(xml.render.rr, toml.render.rr);
    assert_eq!(xml.render.rr_start_depth, toml.render.rr_start_depth);
    assert_eq!(xml.render.pixel_filter, toml.render.pixel_filter);
    assert_eq!(xml.render.spp, Some(64));
    // Same world: every vertex of the XML scene lies on the TOML scene's bounding box.
    let bounds = |s: &Scene| {
        s.mesh.positions.iter().fold(
            (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
    };
    let ((lo_a, hi_a), (lo_b, hi_b)) = (bounds(&xml), bounds(&toml));
    assert!((lo_a - lo_b).length() < 1e-4 && (hi_a - hi_b).length() < 1e-4);
}

/// Least-squares slope of log(relMSE) against log(spp).
fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|&(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

#[test]
fn cornell_xml_converges_to_mitsuba_at_the_rate_of_an_unbiased_estimator() {
    let scene = cornell_xml().scene;
    let full = read_exr(&shared("mitsuba-256.exr"))
        .unwrap_or_else(|e| panic!("{e}"))
        .0;
    assert_eq!([full.width, full.height], scene.camera.resolution);
    let reference = full;
    let strategy = Strategy::from_scene(&scene.render);
    assert_eq!(strategy.reconstruction, Reconstruction::Splat);
    assert_eq!(strategy.pixel_filter, PixelFilter::TENT);
    let (mut points, mut biased_points) = (Vec::new(), Vec::new());
    let mut last = (0.0, [0.0; 3]);
    let settings = RenderSettings {
        strategy,
        seed: 11,
        ..RenderSettings::default()
    };
    let mut run = ProgressiveRender::new(&scene, &settings).unwrap();
    let control = RenderControl::new();
    for pass in [16u32, 48, 192] {
        assert!(run.run_pass(pass, &control));
        let total = run.spp_done();
        let image = run.film().mean_image();
        let c = compare_images(&image, &reference).unwrap();
        let mut biased = image.clone();
        biased.pixels.iter_mut().for_each(|p| *p *= 1.03);
        let b = compare_images(&biased, &reference).unwrap();
        println!(
            "{total:5} spp: relMSE {:.3e} (biased control {:.3e}), mean ratio {:.4}",
            c.rel_mse,
            b.rel_mse,
            c.test_mean.element_sum() / c.reference_mean.element_sum()
        );
        points.push((total as f64, c.rel_mse));
        biased_points.push((total as f64, b.rel_mse));
        last = (
            c.test_mean.element_sum() / c.reference_mean.element_sum(),
            [0, 1, 2].map(|ch| c.test_mean[ch] / c.reference_mean[ch]),
        );
    }
    let slope = log_log_slope(&points);
    println!("slope {slope:.3}");
    assert!(
        (-1.15..=-0.85).contains(&slope),
        "slope {slope:.3}: {points:?}"
    );
    let (ratio, channels) = last;
    assert!((ratio - 1.0).abs() < 0.01, "image mean ratio {ratio:.4}");
    for (ch, r) in channels.iter().enumerate() {
        assert!((r - 1.0).abs() < 0.01, "channel {ch}: ratio {r:.4}");
    }
    let biased_slope = log_log_slope(&biased_points);
    assert!(
        !(-1.15..=-0.85).contains(&biased_slope),
        "the 3% biased control kept slope {biased_slope:.3}: {biased_points:?}"
    );
}

/// One scene per supported plugin (tests/scenes/mitsuba-xml), each with the options given.
const PLUGIN_SCENES: [(&str, &[(&str, &str)]); 35] = [
    ("obj.xml", &[]),
    ("instance.xml", &[]),
    ("mask.xml", &[]),
    ("ply.xml", &[]),
    ("serialized.xml", &[]),
    ("normalmap.xml", &[]),
    ("rectangle.xml", &[]),
    ("cube.xml", &[]),
    ("sphere.xml", &[]),
    ("twosided.xml", &[]),
    ("diffuse.xml", &[]),
    ("conductor.xml", &[]),
    ("roughconductor.xml", &[]),
    ("plastic.xml", &[]),
    ("roughplastic.xml", &[]),
    ("area.xml", &[]),
    ("constant.xml", &[]),
    ("bitmap.xml", &[]),
    ("dielectric.xml", &[]),
    ("thindielectric.xml", &[]),
    ("roughdielectric.xml", &[]),
    ("disk.xml", &[]),
    ("cylinder.xml", &[]),
    ("point.xml", &[]),
    ("spot.xml", &[]),
    ("directional.xml", &[]),
    ("hide_emitters.xml", &[]),
    ("direct.xml", &[]),
    ("coplanar.xml", &[]),
    ("envmap.xml", &[]),
    ("cube.xml", &[("rfilter", "box")]),
    ("cube.xml", &[("fov_axis", "y")]),
    ("cube.xml", &[("fov_axis", "diagonal")]),
    ("cube.xml", &[("fov_axis", "smaller")]),
    ("cube.xml", &[("fov_axis", "larger")]),
];

#[test]
fn every_plugin_scene_loads_and_renders() {
    for (file, pairs) in PLUGIN_SCENES {
        let loaded = load_scene_with(scenes(file), &defines(pairs))
            .unwrap_or_else(|e| panic!("{file} {pairs:?}: {e}"));
        assert!(loaded.warnings.is_empty(), "{file}: {:?}", loaded.warnings);
        let scene = loaded.scene;
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp: scene.render.spp.unwrap_or(4),
            seed: 3,
            ..RenderSettings::default()
        };
        let film = render(&scene, &settings).unwrap();
        assert_eq!(film.total_rejected(), 0, "{file}");
        let image = film.mean_image();
        assert!(
            image
                .pixels
                .iter()
                .all(|p| p.is_finite() && p.min_element() >= 0.0),
            "{file}: a pixel is not finite and non-negative"
        );
        let mean = film.image_mean();
        assert!(mean.min_element() > 0.0, "{file}: black image {mean}");
    }
}

/// The plugin scenes Mitsuba 3.9.1 rendered (scalar_rgb, 16384 spp, seed 0, box filter) into
/// tests/scenes/mitsuba-xml/references/NAME.exr with references/generate.py.
///
/// `obj.xml` and `ply.xml` shade coarse meshes with interpolated vertex normals: they agree
/// since the renderer, like Mitsuba, shows black where the viewer is below the shading normal's
/// horizon (before, it shaded those points with the geometric normal and came out 1.8% and 1.5%
/// brighter, z ≈ 20–34).
///
/// `coplanar`, `dielectric` and `roughdielectric` have a glass cube resting on the floor; their
/// references lift it by 10⁻³ (references/generate.py), the gap-to-zero limit Radiant renders
/// the contact as (see [`a_coplanar_contact_is_a_vanishing_gap`]).
const MITSUBA_RENDERED: [&str; 32] = [
    "obj",
    "instance",
    "mask",
    "ply",
    "serialized",
    "normalmap",
    "rectangle",
    "cube",
    "sphere",
    "twosided",
    "diffuse",
    "conductor",
    "roughconductor",
    "plastic",
    "roughplastic",
    "area",
    "constant",
    "bitmap",
    "dielectric",
    "thindielectric",
    "thinlens",
    "orthographic",
    "disk",
    "cylinder",
    "roughdielectric",
    "point",
    "spot",
    "directional",
    "hide_emitters",
    "direct",
    "coplanar",
    "envmap",
];

/// Radiant's samples per pixel for a plugin scene of [`MITSUBA_RENDERED`]: 1024, and 4096 for
/// the dielectric scenes, whose caustics (light through glass onto the floor, found only by
/// BSDF sampling from the floor) make a heavy-tailed estimator: at 1024 spp the 3% bias control
/// sits at only 4σ there.
fn spp_for(name: &str) -> u32 {
    if name.contains("dielectric") || name == "coplanar" {
        4096
    } else {
        1024
    }
}

/// Each plugin scene's image mean agrees with Mitsuba's, per channel, to within four standard
/// errors of the difference (Radiant's at 1024 or 4096 spp ([`spp_for`]), combined with the
/// reference's at 16384), both with the box filter.
/// The same renders scaled by 1.03 (a 3% bias) must fail in every scene (negative control).
#[test]
fn every_plugin_scene_matches_mitsubas_image_mean() {
    let mut failures = Vec::new();
    for name in MITSUBA_RENDERED {
        let scene = load_scene_with(
            scenes(&format!("{name}.xml")),
            &defines(&[("rfilter", "box")]),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .scene;
        let MeanZ {
            z,
            z_biased,
            radiant,
            mitsuba,
        } = image_mean_z(&scene, name, spp_for(name));
        println!(
            "{name:15} radiant {radiant:.5} mitsuba {mitsuba:.5} z {:+.2} {:+.2} {:+.2} (3% bias: {:+.1})",
            z.x,
            z.y,
            z.z,
            z_biased.element_sum() / 3.0
        );
        if z.abs().max_element() >= 4.0 {
            failures.push(format!("{name}: z = {z}"));
        }
        if z_biased.abs().max_element() <= 4.0 {
            failures.push(format!("{name}: the 3% bias passed, z = {z_biased}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A render's image mean against its Mitsuba reference's.
struct MeanZ {
    /// Per channel, (Radiant's mean − Mitsuba's) / σ.
    z: glam::DVec3,
    /// The same with Radiant's image scaled by 1.03 (the negative control).
    z_biased: glam::DVec3,
    /// Radiant's mean over the channels.
    radiant: f64,
    /// Mitsuba's mean over the channels.
    mitsuba: f64,
}

/// [`MeanZ`] of `scene` rendered at `spp` (seed 5; the box filter must be the scene's)
/// against references/NAME.exr: σ is the standard error of Radiant's mean combined with the
/// reference's, from its 16384 spp of the same estimator.
fn image_mean_z(scene: &Scene, name: &str, spp: u32) -> MeanZ {
    let reference = read_exr(&scenes(&format!("references/{name}.exr")))
        .unwrap_or_else(|e| panic!("{e}"))
        .0;
    let settings = RenderSettings {
        strategy: Strategy::from_scene(&scene.render),
        spp,
        seed: 5,
        ..RenderSettings::default()
    };
    let film = render(scene, &settings).unwrap();
    assert_eq!(film.total_rejected(), 0, "{name}");
    let c = compare_images(&film.mean_image(), &reference).unwrap();
    let se = film
        .image_mean_standard_error()
        .expect("more than one sample");
    // The reference's error, from its 16× more samples of the same estimator's variance.
    let sigma = se * (1.0 + spp as f64 / 16384.0).sqrt();
    MeanZ {
        z: (c.test_mean - c.reference_mean) / sigma,
        z_biased: (1.03 * c.test_mean - c.reference_mean) / sigma,
        radiant: c.test_mean.element_sum() / 3.0,
        mitsuba: c.reference_mean.element_sum() / 3.0,
    }
}

#[test]
fn the_fov_axis_sets_which_side_the_fov_spans() {
    let tan_half = |axis: &str| {
        load_scene_with(scenes("cube.xml"), &defines(&[("fov_axis", axis)]))
            .unwrap()
            .scene
            .camera
            .tan_half
    };
    // The film is 32 × 24 and fov 40°: x and larger span the width, y and smaller the height.
    let t = (20f32).to_radians().tan();
    assert!((tan_half("x").x - t).abs() < 1e-6);
    assert!((tan_half("larger").x - t).abs() < 1e-6);
    assert!((tan_half("y").y - t).abs() < 1e-6);
    assert!((tan_half("smaller").y - t).abs() < 1e-6);
    let d = tan_half("diagonal");
    assert!((d.length() - t).abs() < 1e-6, "diagonal {d}");
}

fn malformed(file: &str) -> SceneError {
    let path = scenes("malformed").join(file);
    match load_scene(&path) {
        Ok(_) => panic!("{file} loaded"),
        Err(e) => {
            println!("{e}");
            e
        }
    }
}

fn assert_at(e: &SceneError, file: &str, line: usize, words: &[&str]) {
    assert!(e.file.ends_with(file), "{e}");
    assert_eq!(e.location, Location::Line(line), "{e}");
    for w in words {
        assert!(e.to_string().contains(w), "`{w}` not in: {e}");
    }
}

#[test]
fn an_unclosed_tag_is_an_error_at_its_line() {
    let e = malformed("unclosed_tag.xml");
    assert_at(
        &e,
        "unclosed_tag.xml",
        4,
        &["malformed XML", "<bsdf>", "still open"],
    );
}

#[test]
fn an_unknown_reference_is_an_error_at_its_line() {
    let e = malformed("unknown_ref.xml");
    assert_at(
        &e,
        "unknown_ref.xml",
        4,
        &["NoSuchBSDF", "no object has the id"],
    );
}

#[test]
fn a_bad_number_is_an_error_at_its_line() {
    let e = malformed("bad_number.xml");
    assert_at(
        &e,
        "bad_number.xml",
        4,
        &["shape `sphere`", "radius", "`0.5.1` is not a number"],
    );
}

#[test]
fn a_missing_obj_is_an_error_at_its_line() {
    let e = malformed("missing_obj.xml");
    assert_at(
        &e,
        "missing_obj.xml",
        4,
        &["shape `obj`", "no_such_mesh.obj"],
    );
}

/// A hostile `serialized` mesh (truncated, a bad identifier or version, counts that lie, zlib
/// garbage, a `shape_index` past the file's meshes or below 0) is an error at the line of the
/// parameter at fault, naming the mesh file and the problem.
#[test]
fn a_bad_serialized_mesh_is_an_error_at_its_line() {
    let bad = |pairs: &[(&str, &str)]| {
        let path = scenes("malformed/bad_serialized.xml");
        match load_scene_with(&path, &defines(pairs)) {
            Ok(_) => panic!("{pairs:?} loaded"),
            Err(e) => {
                println!("{e}");
                e
            }
        }
    };
    let cases: [(&str, &str, &[&str]); 5] = [
        ("truncated", "0", &["truncated zlib stream"]),
        (
            "bad_header",
            "0",
            &["not a Mitsuba serialized mesh", "0x041d"],
        ),
        ("bad_version", "0", &["version 5", "not supported"]),
        ("lying_count", "0", &["1000000 vertices", "can hold"]),
        ("garbage_zlib", "0", &["corrupt or truncated zlib stream"]),
    ];
    for (file, index, words) in cases {
        let name = format!("{file}.serialized");
        let e = bad(&[("file", &name), ("index", index)]);
        assert_at(&e, "bad_serialized.xml", 6, words);
        assert!(e.message.contains(&name), "{e}");
    }
    let e = bad(&[("file", "../meshes/meshes_v4.serialized"), ("index", "2")]);
    assert_at(
        &e,
        "bad_serialized.xml",
        6,
        &[
            "meshes_v4.serialized",
            "shape_index 2 is out of range",
            "2 meshes",
        ],
    );
    let e = bad(&[("file", "../meshes/meshes_v4.serialized"), ("index", "-1")]);
    assert_at(&e, "bad_serialized.xml", 7, &["shape_index", "≥ 0", "-1"]);
    // The same file with a shape_index in range loads: the errors are the file's.
    let ok = defines(&[("file", "../meshes/meshes_v3.serialized"), ("index", "1")]);
    load_scene_with(scenes("malformed/bad_serialized.xml"), &ok).unwrap();
}

/// A `normalmap` Radiant cannot render as Mitsuba does is an error at the line at fault: around
/// a transmitting BSDF (at the nested BSDF), on an analytic sphere (at the shape), with a
/// missing texture (at its `filename`); around a reflecting BSDF on a mesh it loads.
#[test]
fn a_bad_normal_map_is_an_error_at_its_line() {
    let load = |pairs: &[(&str, &str)]| {
        load_scene_with(scenes("malformed/bad_normalmap.xml"), &defines(pairs))
    };
    let err = |pairs: &[(&str, &str)]| match load(pairs) {
        Ok(_) => panic!("{pairs:?} loaded"),
        Err(e) => {
            println!("{e}");
            e
        }
    };
    let e = err(&[]);
    assert_at(
        &e,
        "bad_normalmap.xml",
        11,
        &["normalmap", "transmitting", "dielectric"],
    );
    let e = err(&[("nested", "diffuse"), ("shape", "sphere")]);
    assert_at(
        &e,
        "bad_normalmap.xml",
        6,
        &["normalmap", "analytic sphere"],
    );
    let e = err(&[("nested", "diffuse"), ("file", "none.png")]);
    assert_at(&e, "bad_normalmap.xml", 9, &["none.png", "cannot read"]);
    let loaded = load(&[("nested", "diffuse")]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        loaded
            .scene
            .materials
            .normal_map
            .iter()
            .filter(|&&m| m == 0)
            .count(),
        1
    );
}

/// A bad bitmap (missing, corrupt, not an image, a bad `wrap_mode`) is an error at the line of
/// the parameter at fault, naming the texture file.
#[test]
fn a_bad_texture_is_an_error_at_its_line() {
    let bad = |pairs: &[(&str, &str)]| {
        let path = scenes("malformed/bad_textures.xml");
        match load_scene_with(&path, &defines(pairs)) {
            Ok(_) => panic!("{pairs:?} loaded"),
            Err(e) => {
                println!("{e}");
                e
            }
        }
    };
    let e = bad(&[("file", "no_such_texture.png")]);
    assert_at(
        &e,
        "bad_textures.xml",
        8,
        &["texture `bitmap`", "no_such_texture.png", "cannot read"],
    );
    let e = bad(&[]);
    assert_at(&e, "bad_textures.xml", 8, &["corrupt.png", "corrupt PNG"]);
    let e = bad(&[("file", "not_an_image.jpg")]);
    assert_at(
        &e,
        "bad_textures.xml",
        8,
        &["not_an_image.jpg", "not a PNG or JPEG"],
    );
    let e = bad(&[("file", "../textures/checker.png"), ("wrap", "tile")]);
    assert_at(&e, "bad_textures.xml", 9, &["wrap_mode", "tile", "mirror"]);
    // A texture where only a colour is supported names the plugin and the parameter.
    let e = malformed("texture_on_conductor.xml");
    assert_at(
        &e,
        "texture_on_conductor.xml",
        5,
        &[
            "bsdf `conductor`",
            "specular_reflectance",
            "diffuse `reflectance`",
        ],
    );
}

/// The plugin scene's textured materials really read their bitmaps: its five textured shapes
/// are TexturedDiffuse and only their triangles' uvs are stored.
#[test]
fn the_bitmap_scene_files_its_textures() {
    use radiant_scene::MaterialKind;
    let scene = load_scene(scenes("bitmap.xml")).unwrap_or_else(|e| panic!("{e}"));
    let m = &scene.materials;
    assert_eq!(m.count(MaterialKind::TexturedDiffuse), 5);
    assert_eq!(m.textures.len(), 4, "the referenced checker is read once");
    assert_eq!(scene.mesh.uvs.len(), scene.mesh.triangle_count());
    let plain = load_scene(scenes("diffuse.xml")).unwrap();
    assert!(
        plain.mesh.uvs.is_empty(),
        "a scene without textures stores no uvs"
    );
}

/// Textured hits go through the shading code the loop and the wavefront share, so the two
/// integrators give bit-identical films on the bitmap scene too (and a different seed does not:
/// the comparison can fail).
#[test]
fn the_wavefront_equals_the_loop_on_the_bitmap_scene() {
    use radiant_render::IntegratorKind;
    let scene = load_scene(scenes("bitmap.xml")).unwrap_or_else(|e| panic!("{e}"));
    let settings = |integrator, seed| RenderSettings {
        strategy: Strategy::from_scene(&scene.render),
        spp: 16,
        seed,
        integrator,
        ..RenderSettings::default()
    };
    let reference = render(&scene, &settings(IntegratorKind::Loop, 7)).unwrap();
    let wavefront = render(&scene, &settings(IntegratorKind::Wavefront, 7)).unwrap();
    assert!(
        wavefront == reference,
        "the wavefront differs from the loop"
    );
    let reseeded = render(&scene, &settings(IntegratorKind::Wavefront, 8)).unwrap();
    assert!(reseeded != reference, "another seed gave the same film");
}

#[test]
fn an_unsupported_plugin_names_the_nearest_alternative() {
    let e = malformed("unsupported_plugin.xml");
    assert_at(
        &e,
        "unsupported_plugin.xml",
        4,
        &["bsdf `pplastic`", "nearest", "roughplastic", "--lenient"],
    );
    let lenient = LoadOptions {
        defines: Vec::new(),
        lenient: true,
    };
    let loaded = load_scene_with(scenes("malformed/unsupported_plugin.xml"), &lenient).unwrap();
    // Lenient: grey diffuse instead, with one warning, at the BSDF.
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert_at(
        &loaded.warnings[0],
        "unsupported_plugin.xml",
        4,
        &["pplastic", "lenient: grey diffuse"],
    );
}

/// The largest |z| of `film` against Mitsuba's `reference` (16384 spp) over the pixel-channels,
/// each z = (radiant − mitsuba) / √(σ²·(1 + spp/16384)) with Radiant's variance of the mean σ²
/// (the reference's from its 16384/spp times more samples of the same estimator), and the
/// count of pixel-channels tested. Channels both renderers leave exactly 0 agree without a z.
fn largest_pixel_z(
    film: &radiant_render::film::Film,
    reference: &[glam::Vec3],
    spp: u32,
) -> (f64, usize) {
    let mean = film.mean_image();
    let variance = film.variance_of_mean_image();
    let scale = 1.0 + f64::from(spp) / 16384.0;
    let mut largest = 0.0f64;
    for ((m, v), r) in mean.pixels.iter().zip(&variance).zip(reference) {
        for c in 0..3 {
            let d = f64::from(m[c]) - f64::from(r[c]);
            if d == 0.0 {
                continue;
            }
            let z = d / (f64::from(v[c]) * scale).sqrt();
            largest = largest.max(if z.is_finite() {
                z.abs()
            } else {
                f64::INFINITY
            });
        }
    }
    (largest, 3 * mean.pixels.len())
}

/// Asserts that `name`'s largest pixel |z| (`z` over `tests` pixel-channels, from
/// [`largest_pixel_z`]) is within the Šidák-corrected two-sided 1% threshold and its negative
/// control's (`z_control`, what `control` names) above it, after printing both.
fn assert_pixels_match(name: &str, (z, tests): (f64, usize), control: &str, z_control: f64) {
    let threshold = radiant_render::compare::sidak_two_sided_z_threshold(0.01, tests);
    println!("{name}: largest |z| {z:.2}, {control} {z_control:.2} (threshold {threshold:.2})");
    assert!(z <= threshold, "{name}: |z| = {z} > {threshold}");
    assert!(
        z_control > threshold,
        "{name}: the control ({control}) passed, |z| = {z_control}"
    );
}

/// `normalmap.xml` and `serialized.xml` pixel by pixel (the perturbation moves light between
/// the pixels of a surface; the mesh's uvs and normals place the texture and the shading): each
/// pixel-channel z-tested against Mitsuba's render at the Šidák-corrected 1% level. The
/// negative control, the normal-map scene with its maps removed, is rejected.
#[test]
fn normal_maps_and_serialized_meshes_match_mitsubas_pixel_by_pixel() {
    let spp = 1024;
    let z_of = |scene: &Scene, reference: &[glam::Vec3]| {
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp,
            seed: 9,
            ..RenderSettings::default()
        };
        largest_pixel_z(&render(scene, &settings).unwrap(), reference, spp)
    };
    for name in ["normalmap", "serialized"] {
        let load = || {
            load_scene_with(
                scenes(&format!("{name}.xml")),
                &defines(&[("rfilter", "box")]),
            )
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .scene
        };
        let reference = read_exr(&scenes(&format!("references/{name}.exr")))
            .unwrap_or_else(|e| panic!("{e}"))
            .0
            .pixels;
        let (z, tests) = z_of(&load(), &reference);
        let threshold = radiant_render::compare::sidak_two_sided_z_threshold(0.01, tests);
        println!("{name}: largest |z| {z:.2} (threshold {threshold:.2})");
        assert!(z <= threshold, "{name}: |z| = {z} > {threshold}");
        if name == "normalmap" {
            let mut flat = load();
            flat.materials
                .normal_map
                .fill(radiant_scene::material::NO_NORMAL_MAP);
            let (z_control, _) = z_of(&flat, &reference);
            println!("{name} without its maps: largest |z| {z_control:.2}");
            assert!(
                z_control > threshold,
                "the flat control passed: {z_control}"
            );
        }
    }
}

/// `instance.xml` pixel by pixel (shape groups placed by translated, rotated, non-uniformly
/// scaled and mirrored instances): each pixel-channel z-tested against Mitsuba 3.9.1's render
/// at the Šidák-corrected 1% level. The negative control, the mirrored instance unmirrored, is
/// rejected.
#[test]
fn instances_match_mitsubas_pixel_by_pixel() {
    let spp = 1024;
    let reference = read_exr(&scenes("references/instance.exr"))
        .unwrap_or_else(|e| panic!("{e}"))
        .0
        .pixels;
    let z_of = |mirror_x: &str| {
        let scene = load_scene_with(
            scenes("instance.xml"),
            &defines(&[("rfilter", "box"), ("mirror_x", mirror_x)]),
        )
        .unwrap_or_else(|e| panic!("instance: {e}"))
        .scene;
        assert!(scene.instances.is_some());
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp,
            seed: 9,
            ..RenderSettings::default()
        };
        let film = render(&scene, &settings).unwrap();
        // A silhouette that grazes a pixel (under 0.1% of it covered: Mitsuba's value below
        // 1e-3 of the image's brightest) may get none of Radiant's 1024 samples, a zero with
        // zero variance whose z is infinite; such channels are left out of the test.
        let variance = film.variance_of_mean_image();
        let brightest = reference
            .iter()
            .map(|r| r.max_element())
            .fold(0.0, f32::max);
        let mut kept = reference.clone();
        let mean = film.mean_image();
        for ((m, v), r) in mean.pixels.iter().zip(&variance).zip(&mut kept) {
            for c in 0..3 {
                if v[c] == 0.0 && m[c] == 0.0 && r[c] < 1e-3 * brightest {
                    r[c] = 0.0;
                }
            }
        }
        largest_pixel_z(&film, &kept, spp)
    };
    let (z, tests) = z_of("-0.7");
    let threshold = radiant_render::compare::sidak_two_sided_z_threshold(0.01, tests);
    println!("instance: largest |z| {z:.2} (threshold {threshold:.2})");
    assert!(z <= threshold, "instance: |z| = {z} > {threshold}");
    let (z_control, _) = z_of("0.7");
    println!("instance unmirrored: largest |z| {z_control:.2}");
    assert!(
        z_control > threshold,
        "the unmirrored control passed: {z_control}"
    );
}

/// `mask.xml` pixel by pixel (a bitmap opacity on a quad, constant ones on a cube and an
/// analytic sphere; the pass-through, the shadow rays blocked at masks and Mitsuba's `valid_ray`
/// rule all move light between pixels): each pixel-channel z-tested against Mitsuba's render at
/// the Šidák-corrected 1% level. The negative control, the same scene with its masks ignored
/// (opaque), is rejected.
#[test]
fn masks_match_mitsubas_pixel_by_pixel() {
    // 4096: the floor in the masks' shadows is lit only by directions sampled through them
    // (shadow rays stop at masks), a heavy-tailed estimator whose variance 1024 samples
    // underestimate in a few pixels (|z| up to 7 at 1024 spp; those pixels agree within 1-3%
    // at 16384).
    let spp = 4096;
    let load = || {
        load_scene_with(scenes("mask.xml"), &defines(&[("rfilter", "box")]))
            .unwrap_or_else(|e| panic!("mask: {e}"))
            .scene
    };
    let reference = read_exr(&scenes("references/mask.exr"))
        .unwrap_or_else(|e| panic!("{e}"))
        .0
        .pixels;
    // The quad's edges graze a few pixels that Mitsuba's 16384 samples found lit by 10⁻⁵ and
    // Radiant's 1024 may miss entirely (zero mean and zero variance: an infinite z); a channel
    // Radiant saw no light in is compared only where the reference is above 10⁻⁴.
    let z_of = |scene: &Scene| {
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp,
            seed: 13,
            ..RenderSettings::default()
        };
        let film = render(scene, &settings).unwrap();
        let mean = film.mean_image();
        let reference: Vec<glam::Vec3> = reference
            .iter()
            .zip(&mean.pixels)
            .map(|(r, m)| {
                glam::Vec3::from_array([0, 1, 2].map(|c| {
                    if m[c] == 0.0 && r[c] < 1e-4 {
                        0.0
                    } else {
                        r[c]
                    }
                }))
            })
            .collect();
        largest_pixel_z(&film, &reference, spp)
    };
    let (z, tests) = z_of(&load());
    let threshold = radiant_render::compare::sidak_two_sided_z_threshold(0.01, tests);
    println!("mask: largest |z| {z:.2} (threshold {threshold:.2})");
    assert!(z <= threshold, "mask: |z| = {z} > {threshold}");
    let mut opaque = load();
    opaque
        .materials
        .opacity
        .fill(radiant_scene::material::Opacity::Opaque);
    let (z_control, _) = z_of(&opaque);
    println!("mask with its masks ignored: largest |z| {z_control:.2}");
    assert!(
        z_control > threshold,
        "the opaque control passed: {z_control}"
    );
}

/// A `mask` Radiant cannot read is an error at the line at fault: an opacity outside [0, 1] or
/// NaN (at the `opacity`), a missing opacity texture (at its `filename`), no nested BSDF (at
/// the mask); a good one loads with its opacity.
#[test]
fn a_bad_mask_is_an_error_at_its_line() {
    use radiant_scene::material::Opacity;
    let load =
        |pairs: &[(&str, &str)]| load_scene_with(scenes("malformed/bad_mask.xml"), &defines(pairs));
    let err = |pairs: &[(&str, &str)]| match load(pairs) {
        Ok(_) => panic!("{pairs:?} loaded"),
        Err(e) => {
            println!("{e}");
            e
        }
    };
    let e = err(&[("opacity", "1.5")]);
    assert_at(&e, "bad_mask.xml", 9, &["mask", "opacity", "1.5", "[0, 1]"]);
    let e = err(&[("opacity", "-0.1")]);
    assert_at(&e, "bad_mask.xml", 9, &["opacity", "-0.1", "[0, 1]"]);
    let e = err(&[("opacity", "NaN")]);
    assert_at(&e, "bad_mask.xml", 9, &["opacity"]);
    let e = err(&[("which", "textured"), ("file", "none.png")]);
    assert_at(&e, "bad_mask.xml", 14, &["none.png", "cannot read"]);
    let e = err(&[("which", "bare")]);
    assert_at(
        &e,
        "bad_mask.xml",
        18,
        &["mask", "nested <bsdf>", "found 0"],
    );
    let loaded = load(&[]).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        loaded
            .scene
            .materials
            .opacity
            .contains(&Opacity::Constant(0.25)),
        "{:?}",
        loaded.scene.materials.opacity
    );
    let loaded = load(&[("which", "textured")]).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        loaded
            .scene
            .materials
            .opacity
            .contains(&Opacity::Texture(0))
    );
}

/// `thinlens` and `orthographic` pixel by pixel: an image mean cannot tell a plane of focus or
/// an extent (blur and framing move light between pixels, not in or out of the image), so each
/// pixel-channel is z-tested against Mitsuba's render at the Šidák-corrected 1% level. Negative
/// controls, the same test on the same scenes with the plane of focus 30% farther and the
/// orthographic image plane 5% wider, are rejected.
#[test]
fn lens_and_orthographic_images_match_mitsubas_pixel_by_pixel() {
    use radiant_scene::camera::Projection;
    let spp = 1024;
    for name in ["thinlens", "orthographic"] {
        let load = || {
            load_scene_with(
                scenes(&format!("{name}.xml")),
                &defines(&[("rfilter", "box")]),
            )
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .scene
        };
        let scene = load();
        let reference = read_exr(&scenes(&format!("references/{name}.exr")))
            .unwrap_or_else(|e| panic!("{e}"))
            .0
            .pixels;
        let wrong = match scene.camera.projection {
            Projection::ThinLens {
                aperture_radius,
                focus_distance,
            } => Projection::ThinLens {
                aperture_radius,
                focus_distance: 1.3 * focus_distance,
            },
            Projection::Orthographic { half_extent } => Projection::Orthographic {
                half_extent: 1.05 * half_extent,
            },
            Projection::Pinhole => panic!("{name}: a pinhole camera"),
        };
        let mut control = load();
        control.camera = scene.camera.with_projection(wrong).unwrap();
        let z_of = |scene: &Scene| {
            let settings = RenderSettings {
                strategy: Strategy::from_scene(&scene.render),
                spp,
                seed: 7,
                ..RenderSettings::default()
            };
            largest_pixel_z(&render(scene, &settings).unwrap(), &reference, spp)
        };
        let (z_control, _) = z_of(&control);
        assert_pixels_match(name, z_of(&scene), "control", z_control);
    }
}

/// `envmap` pixel by pixel: the sky seen directly (the map's orientation: which way u runs,
/// where +y is, the half-texel shift, `to_world`) and the light it casts (its bright sun
/// importance-sampled), each pixel-channel z-tested against Mitsuba's render at the
/// Šidák-corrected 1% level. Negative control: the map turned 20° further about +y, rejected.
///
/// At 16384 spp, as the reference: the pixels where the floor's far edge meets the sky see the
/// lit floor through a sliver of well under 0.1% of their area, 0 or 1 of 1024 samples, so at
/// 1024 spp their mean and variance jump with the seed (|z| from 3 to 400 over seeds 11–16,
/// either sampler) while at 16384 the sliver takes about 11 samples.
#[test]
fn envmap_image_matches_mitsubas_pixel_by_pixel() {
    let spp = 16384;
    let reference = read_exr(&scenes("references/envmap.exr"))
        .unwrap_or_else(|e| panic!("{e}"))
        .0
        .pixels;
    let z_of = |angle: &str| {
        let scene = load_scene_with(
            scenes("envmap.xml"),
            &defines(&[("rfilter", "box"), ("env_angle", angle)]),
        )
        .unwrap_or_else(|e| panic!("envmap: {e}"))
        .scene;
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp,
            seed: 11,
            ..RenderSettings::default()
        };
        largest_pixel_z(&render(&scene, &settings).unwrap(), &reference, spp)
    };
    let (z_control, _) = z_of("80");
    assert_pixels_match("envmap", z_of("60"), "control (80°)", z_control);
}

/// Bad environment maps: a missing file, an empty one, one that is not OpenEXR (text, RGBE),
/// one too small, with a NaN, an infinite or a negative pixel, and a zero scale: each an error
/// at the line of the parameter, naming the file and what is wrong.
#[test]
fn bad_envmaps_are_errors_at_their_lines() {
    let bad = |pairs: &[(&str, &str)]| {
        let path = scenes("malformed/bad_envmap.xml");
        match load_scene_with(&path, &defines(pairs)) {
            Ok(_) => panic!("{pairs:?} loaded"),
            Err(e) => {
                println!("{e}");
                e
            }
        }
    };
    let file = "bad_envmap.xml";
    /// (defines, line, words the message holds).
    type Case = (
        &'static [(&'static str, &'static str)],
        usize,
        &'static [&'static str],
    );
    let cases: [Case; 9] = [
        (&[], 6, &["emitter `envmap`", "cannot read", "missing.exr"]),
        (
            &[("file", "envmap_empty.exr")],
            6,
            &["envmap_empty.exr", "empty"],
        ),
        (
            &[("file", "envmap_text.exr")],
            6,
            &["envmap_text.exr", "not an OpenEXR"],
        ),
        (
            &[("file", "envmap.hdr")],
            6,
            &["envmap.hdr", "RGBE", "convert it"],
        ),
        (
            &[("file", "envmap_tiny.exr")],
            6,
            &["envmap_tiny.exr", "1 × 1", "at least 2 × 3"],
        ),
        (
            &[("file", "envmap_nan.exr")],
            6,
            &["envmap_nan.exr", "pixel (3, 2)", "finite"],
        ),
        (
            &[("file", "envmap_inf.exr")],
            6,
            &["envmap_inf.exr", "pixel (0, 3)", "finite"],
        ),
        (
            &[("file", "envmap_negative.exr")],
            6,
            &["envmap_negative.exr", "pixel (5, 1)", "≥ 0"],
        ),
        (
            &[("file", "../textures/sky.exr"), ("scale", "0")],
            7,
            &["`scale`", "> 0", "got 0"],
        ),
    ];
    for (pairs, line, words) in cases {
        assert_at(&bad(pairs), file, line, words);
    }
}

/// The splatted filters with negative lobes, pixel by pixel: `cube.xml` with `mitchell`,
/// `catmullrom` and `lanczos` against Mitsuba's renders of the same file with the same filter
/// (references/cube-FILTER.exr), each pixel-channel z-tested at the Šidák-corrected 1% level.
/// Negative control: each reference against the render with the next filter of the three (as
/// negative-lobed and as smooth, so the test is not rejecting a zero-variance pixel), rejected.
#[test]
fn negative_lobed_filters_match_mitsubas_pixel_by_pixel() {
    let spp = 1024;
    let filters = ["mitchell", "catmullrom", "lanczos"];
    for (k, name) in filters.into_iter().enumerate() {
        let film_with = |rfilter: &str| {
            let scene = load_scene_with(scenes("cube.xml"), &defines(&[("rfilter", rfilter)]))
                .unwrap_or_else(|e| panic!("{rfilter}: {e}"))
                .scene;
            let settings = RenderSettings {
                strategy: Strategy::from_scene(&scene.render),
                spp,
                seed: 11,
                ..RenderSettings::default()
            };
            assert_eq!(settings.strategy.pixel_filter.name(), rfilter);
            render(&scene, &settings).unwrap()
        };
        let reference = read_exr(&scenes(&format!("references/cube-{name}.exr")))
            .unwrap_or_else(|e| panic!("{e}"))
            .0
            .pixels;
        let (z, tests) = largest_pixel_z(&film_with(name), &reference, spp);
        let other = filters[(k + 1) % filters.len()];
        let (z_control, _) = largest_pixel_z(&film_with(other), &reference, spp);
        assert_pixels_match(name, (z, tests), &format!("control ({other})"), z_control);
    }
}

/// A film crop window, pixel by pixel: `crop.xml` is `cube.xml` rendering only the 14 × 12
/// window at (9, 11) of its 32 × 24 film (below the floor's far edge, whose rare hits a
/// 1024-spp render may miss); with the box filter each of its pixels is the
/// uncropped film's pixel, so it is z-tested against that window of Mitsuba's render of the
/// whole film (references/cube.exr). Negative control: the window read one pixel to the right.
#[test]
fn a_crop_window_matches_that_window_of_mitsubas_whole_film() {
    let spp = 1024;
    let scene = load_scene_with(scenes("crop.xml"), &defines(&[("rfilter", "box")]))
        .unwrap_or_else(|e| panic!("{e}"))
        .scene;
    assert_eq!(scene.camera.resolution, [14, 12]);
    let whole = read_exr(&scenes("references/cube.exr"))
        .unwrap_or_else(|e| panic!("{e}"))
        .0;
    let window = |dx: u32| -> Vec<glam::Vec3> {
        (0..12)
            .flat_map(|y| (0..14).map(move |x| (x, y)))
            .map(|(x, y)| whole.pixels[((y + 11) * whole.width + x + 9 + dx) as usize])
            .collect()
    };
    let settings = RenderSettings {
        strategy: Strategy::from_scene(&scene.render),
        spp,
        seed: 3,
        ..RenderSettings::default()
    };
    let film = render(&scene, &settings).unwrap();
    let (z_control, _) = largest_pixel_z(&film, &window(1), spp);
    let z = largest_pixel_z(&film, &window(0), spp);
    assert_pixels_match("crop", z, "shifted control", z_control);
}

/// The delta-light scenes whose light is not a plain brightness, pixel by pixel against
/// Mitsuba's renders (each pixel-channel z-tested at the Šidák-corrected 1% level): `spot`
/// (its falloff rings; control: the same spots without the ramp, full intensity to the
/// cutoff) and `hide_emitters` (the glowing ball and background black where seen directly;
/// control: the same scene with the emitters shown).
#[test]
fn spot_falloff_and_hidden_emitters_match_mitsubas_pixel_by_pixel() {
    use radiant_scene::DeltaLight;
    let spp = 1024;
    for name in ["spot", "hide_emitters"] {
        let scene = load_scene_with(
            scenes(&format!("{name}.xml")),
            &defines(&[("rfilter", "box")]),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .scene;
        let reference = read_exr(&scenes(&format!("references/{name}.exr")))
            .unwrap_or_else(|e| panic!("{e}"))
            .0
            .pixels;
        let strategy = Strategy::from_scene(&scene.render);
        assert_eq!(strategy.hide_emitters, name == "hide_emitters");
        let z_of = |scene: &Scene, strategy: Strategy| {
            let settings = RenderSettings {
                strategy,
                spp,
                seed: 13,
                ..RenderSettings::default()
            };
            largest_pixel_z(&render(scene, &settings).unwrap(), &reference, spp)
        };
        let (z, tests) = z_of(&scene, strategy);
        let z_control = if name == "spot" {
            let mut control = load_scene_with(scenes("spot.xml"), &defines(&[("rfilter", "box")]))
                .unwrap()
                .scene;
            let mut spots = 0;
            for light in control.lights.delta.iter_mut().flatten() {
                if let DeltaLight::Spot {
                    position,
                    to_local,
                    intensity,
                    cutoff,
                    ..
                } = *light
                {
                    *light = DeltaLight::spot(position, to_local, intensity, cutoff, cutoff);
                    spots += 1;
                }
            }
            assert_eq!(spots, 2);
            z_of(&control, strategy).0
        } else {
            let shown = Strategy {
                hide_emitters: false,
                ..strategy
            };
            z_of(&scene, shown).0
        };
        assert_pixels_match(name, (z, tests), "control", z_control);
    }
}

/// Bad delta lights: a spot's cutoff of 0° or above 90°, a NaN intensity, a point light with
/// neither `position` nor `to_world`: each an error at its line, naming the file, the plugin
/// and the parameter.
#[test]
fn bad_delta_lights_are_errors_at_their_lines() {
    let bad = |pairs: &[(&str, &str)]| {
        let path = scenes("malformed/bad_delta_lights.xml");
        match load_scene_with(&path, &defines(pairs)) {
            Ok(_) => panic!("{pairs:?} loaded"),
            Err(e) => {
                println!("{e}");
                e
            }
        }
    };
    let file = "bad_delta_lights.xml";
    let e = bad(&[]);
    assert_at(
        &e,
        file,
        6,
        &["emitter `spot`", "`cutoff_angle`", "(0, 90]", "got 0"],
    );
    let e = bad(&[("cutoff", "95")]);
    assert_at(&e, file, 6, &["emitter `spot`", "`cutoff_angle`", "got 95"]);
    let e = bad(&[("cutoff", "30"), ("intensity", "nan")]);
    assert_at(
        &e,
        file,
        7,
        &["emitter `spot`", "`intensity`", "not a finite number"],
    );
    let e = bad(&[("cutoff", "30")]);
    assert_at(
        &e,
        file,
        9,
        &["emitter `point`", "needs a `position`", "`to_world`"],
    );
}

/// `coplanar.xml` (its glass cube on the floor), with `block_y` the cube's centre height.
fn coplanar_scene(block_y: &str) -> Scene {
    load_scene_with(scenes("coplanar.xml"), &defines(&[("block_y", block_y)]))
        .unwrap_or_else(|e| panic!("{e}"))
        .scene
}

/// Whether triangle `t` is the glass cube's (the scene's only dielectric).
fn on_glass(scene: &Scene, t: u32) -> bool {
    let shape = scene.mesh.shape[t as usize] as usize;
    scene.shapes.material_ref[shape].kind == radiant_scene::MaterialKind::Dielectric
}

/// Point `i` of `n` in the disc of radius 0.3 about the cube's axis (x 0.6, z 0; inside its
/// footprint, an inscribed disc of radius 0.35, however it is turned), at height `y`.
fn in_footprint(i: usize, n: usize, y: f32) -> glam::Vec3 {
    let r = 0.3 * ((i as f32 + 0.5) / n as f32).sqrt();
    let phi = i as f32 * 2.399_963; // the golden angle: a Vogel spiral
    glam::Vec3::new(0.6 + r * phi.cos(), y, r * phi.sin())
}

/// The contact of `coplanar.xml`'s glass cube and the floor is found where the two are closer
/// than the rays' offsets resolve, on the outside of the glass or in its plane, and nowhere
/// else: not for a gap of 10⁻³ (traced as it is), nor for a cube sunk 10⁻⁴ into the floor (the
/// floor then lies inside the glass, which tracing also gets right).
#[test]
fn contacts_are_found_between_coplanar_glass_and_floor_only() {
    for (block_y, contact) in [
        ("0.35", true),
        ("0.35001", true),
        ("0.3501", true),
        ("0.351", false),
        ("0.3499", false),
        ("0.45", false),
    ] {
        let scene = coplanar_scene(block_y);
        assert_eq!(!scene.contacts.is_empty(), contact, "block_y {block_y}");
        if contact {
            // Both bottom triangles of the cube, with both floor triangles, listed both ways.
            let glass: Vec<u32> = (0..scene.mesh.triangle_count() as u32)
                .filter(|&t| on_glass(&scene, t) && !scene.contacts.partners(t).is_empty())
                .collect();
            assert_eq!(glass.len(), 2, "block_y {block_y}");
            for t in glass {
                assert!(scene.contacts.is_dielectric(t));
                for &f in scene.contacts.partners(t) {
                    assert!(!on_glass(&scene, f) && scene.contacts.partners(f).contains(&t));
                }
            }
        }
    }
}

/// The mechanism of the glass-on-floor bias, and its fix, ray by ray. A ray from inside the
/// glass cube reaching its bottom face meets the floor at the same distance: the BVH reports
/// whichever triangle's test rounded nearer, the floor for many of them, as if the floor lay
/// inside the glass (the negative control: the raw hits); the contact order reports the glass's
/// boundary for every one, and the floor for every ray from below. A direction leaving the
/// glass's bottom into the gap enters the floor in place (`gap_entered`), where the ray an
/// offset origin gives it (the old continuation) misses the floor (it starts below it) for
/// every one; and the floor's own ray up from the contact skips the glass's bottom face (it
/// starts above it), meeting the glass only at its far side.
#[test]
fn a_coplanar_contact_is_a_vanishing_gap() {
    use radiant_geometry::{Ray, offset_ray_origin_with_error};
    use radiant_render::shading::contact::{gap_entered, resolve_hit};
    use radiant_render::shading::surface::surface_hit;
    let scene = coplanar_scene("0.35");
    let n = 4000;
    let (mut raw_floor, mut floor_skipped_glass) = (0, 0);
    for i in 0..n {
        let target = in_footprint(i, n, 0.0);
        let origin = in_footprint((i * 7 + 3) % n, n, 0.5);
        let ray = Ray::new(origin, (target - origin).normalize());
        let hit = scene.bvh.intersect(&ray).expect("the cube's bottom");
        raw_floor += usize::from(!on_glass(&scene, hit.triangle));
        let resolved = resolve_hit(&scene, &ray, hit);
        assert!(on_glass(&scene, resolved.triangle), "ray {i}: {resolved:?}");
        // Out of the glass's bottom into the gap, straight on.
        let s = surface_hit(&scene, ray.direction, &resolved);
        let partner = gap_entered(&scene, &s, ray.direction);
        assert!(
            partner.is_some_and(|(f, _)| !on_glass(&scene, f)),
            "ray {i}"
        );
        let old = Ray::new(
            offset_ray_origin_with_error(s.p, s.p_error, -s.ng),
            ray.direction,
        );
        assert!(scene.bvh.intersect(&old).is_none(), "ray {i}: {old:?}");
        // From below the floor, up to the same point: the floor first.
        let below = Ray::new(target + ray.direction, -ray.direction);
        let up = scene.bvh.intersect(&below).expect("the floor");
        let resolved = resolve_hit(&scene, &below, up);
        assert!(!on_glass(&scene, resolved.triangle), "ray {i} from below");
        // The floor's ray up (the old continuation's, had the floor been hit from above).
        let f = surface_hit(&scene, ray.direction, &resolved);
        let floor_ray = Ray::new(
            offset_ray_origin_with_error(f.p, f.p_error, f.ng),
            -ray.direction,
        );
        let next = scene.bvh.intersect(&floor_ray).expect("the glass");
        floor_skipped_glass += usize::from(on_glass(&scene, next.triangle) && next.t > 0.1);
    }
    println!("raw hits on the floor: {raw_floor} of {n}");
    assert!(raw_floor > n / 10, "raw floor hits {raw_floor} of {n}");
    assert_eq!(floor_skipped_glass, n);
}

/// The render-level negative control of `coplanar` in [`MITSUBA_RENDERED`]: with its contacts
/// forgotten (the old tracing) the same render misses the reference by more than 4σ.
#[test]
fn the_old_tracing_of_the_contact_fails_the_mitsuba_comparison() {
    let mut scene = load_scene_with(scenes("coplanar.xml"), &defines(&[("rfilter", "box")]))
        .unwrap_or_else(|e| panic!("{e}"))
        .scene;
    assert!(!scene.contacts.is_empty());
    scene.contacts = radiant_scene::Contacts::default();
    let z = image_mean_z(&scene, "coplanar", spp_for("coplanar")).z;
    println!("coplanar without contacts: z = {z}");
    assert!(z.min_element() >= 4.0, "z = {z}");
}

/// Mitsuba's `valid_ray` rule at masks (`shading::mask`): a lit masked floor with nothing
/// behind it (`mask_floor.xml`, no background) renders at α² of its unmasked brightness in
/// Mitsuba 3.9.1's `path` (measured there: 0.1214 at α = 0.35, 0.2505 at α = 0.5, over the
/// floor's rows), in both of Radiant's integrators. The control: the same ratio is far from α,
/// what the opacity alone (Mitsuba's `direct` and `volpath`) gives.
#[test]
fn a_masked_floor_over_nothing_renders_at_the_opacity_squared() {
    use radiant_render::integrators::IntegratorKind;
    let floor_mean = |opacity: &str, integrator: IntegratorKind| {
        let scene = load_scene_with(scenes("mask_floor.xml"), &defines(&[("opacity", opacity)]))
            .unwrap_or_else(|e| panic!("{e}"))
            .scene;
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp: 4096,
            seed: 17,
            integrator,
            ..RenderSettings::default()
        };
        let image = render(&scene, &settings).unwrap().mean_image();
        // The lower half of the 8 × 8 image: the floor.
        let rows = &image.pixels[32..];
        rows.iter().map(|p| f64::from(p.element_sum())).sum::<f64>()
    };
    for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
        let opaque = floor_mean("1", integrator);
        for (alpha, mitsuba) in [(0.35, 0.1214), (0.5, 0.2505)] {
            let ratio = floor_mean(&alpha.to_string(), integrator) / opaque;
            println!("{integrator:?} α = {alpha}: ratio {ratio:.4} (Mitsuba {mitsuba})");
            assert!(
                (ratio - mitsuba).abs() < 0.01,
                "{integrator:?} α = {alpha}: {ratio}"
            );
            assert!((ratio - alpha).abs() > 0.1, "the control passed: {ratio}");
        }
    }
}
