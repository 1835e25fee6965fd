//! The importer on small in-memory scenes: each plugin's mapping, and each kind of malformed
//! input giving an error at its line.

use super::*;
use crate::error::Location;
use crate::load::MemoryFiles;
use crate::material::{MaterialDesc, MaterialKind};

const SENSOR: &str = r#"<sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="8"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/><rfilter type="box"/></film>
    </sensor>"#;

fn scene(body: &str) -> String {
    format!("<scene version=\"3.0.0\">\n    {SENSOR}\n{body}\n</scene>\n")
}

fn load_text(text: &str, options: &LoadOptions) -> Result<LoadedScene, SceneError> {
    let mut files = MemoryFiles::default();
    files.insert("s/scene.xml", text);
    load_mitsuba(Path::new("s/scene.xml"), options, &files)
}

fn load(text: &str) -> LoadedScene {
    load_text(text, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn load_err(text: &str) -> SceneError {
    match load_text(text, &LoadOptions::default()) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

/// The line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle in text")
        + 1
}

#[test]
fn sensor_film_sampler_and_filter_map_to_camera_and_render_defaults() {
    let s = load(&scene(r#"<shape type="rectangle"/>"#)).scene;
    assert_eq!(s.camera.resolution, [16, 12]);
    assert!((s.camera.position - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-6);
    assert!((s.camera.forward + Vec3::Z).length() < 1e-6);
    // Mitsuba's +x is the image's left: looking down −z with +y up, the image right is +x.
    assert!((s.camera.right - Vec3::X).length() < 1e-6);
    assert!((s.camera.tan_half.x - (22.5f32).to_radians().tan()).abs() < 1e-6);
    assert_eq!(s.render.spp, Some(8));
    assert_eq!(
        s.render.pixel_filter,
        Some(crate::render_defaults::PixelFilter::Box)
    );
    assert_eq!(s.render.max_depth, Some(integrator::UNLIMITED_DEPTH));
    assert_eq!(s.render.rr_start_depth, Some(5));
}

#[test]
fn defaults_are_substituted_and_the_caller_overrides_them() {
    let text = scene(
        r#"<default name="d" value="3"/>
    <integrator type="path"><integer name="max_depth" value="$d"/></integrator>
    <shape type="cube"/>"#,
    );
    assert_eq!(load(&text).scene.render.max_depth, Some(3));
    let options = LoadOptions {
        defines: vec![("d".into(), "7".into())],
        lenient: false,
    };
    let s = load_text(&text, &options).unwrap().scene;
    assert_eq!(s.render.max_depth, Some(7));
    let e = load_err(&scene(
        r#"<shape type="sphere"><float name="radius" value="$r"/></shape>"#,
    ));
    assert!(e.message.contains("`$r` is not defined"), "{e}");
}

#[test]
fn bsdfs_map_onto_radiant_materials() {
    let text = scene(
        r#"<bsdf type="twosided" id="white"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.7, 0.6"/></bsdf></bsdf>
    <bsdf type="roughconductor" id="rough">
        <string name="distribution" value="ggx"/><float name="alpha" value="0.2"/>
        <rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/>
    </bsdf>
    <shape type="rectangle"><ref id="white"/></shape>
    <shape type="cube"><ref id="rough"/></shape>
    <shape type="sphere"><bsdf type="conductor"/></shape>
    <shape type="rectangle"/>
    <shape type="cube"><bsdf type="roughconductor"><string name="material" value="Cu"/></bsdf></shape>"#,
    );
    let s = load(&text).scene;
    let m = &s.materials;
    assert_eq!(m.count(MaterialKind::Diffuse), 2);
    assert_eq!(m.count(MaterialKind::RoughConductor), 2);
    // A named metal takes Mitsuba's RGB index; the default distribution is Beckmann, α 0.1.
    let cu = m.rough_conductor[1];
    assert_eq!(
        cu.distribution,
        crate::bsdf::MicrofacetDistribution::Beckmann
    );
    assert_eq!(cu.alpha, 0.1);
    let (eta, k) = metals::metal("Cu").unwrap();
    assert_eq!(
        cu.fresnel,
        crate::bsdf::Fresnel::Conductor {
            eta: Vec3::from(eta),
            k: Vec3::from(k)
        }
    );
    assert_eq!(m.count(MaterialKind::Conductor), 1);
    assert_eq!(m.diffuse[0].albedo, Vec3::new(0.8, 0.7, 0.6));
    assert_eq!(m.one_sided, vec![false, true, true, true, true]);
    let r = m.rough_conductor[0];
    assert_eq!(r.distribution, crate::bsdf::MicrofacetDistribution::Ggx);
    assert_eq!(r.alpha, 0.2);
    assert!(matches!(r.fresnel, crate::bsdf::Fresnel::Conductor { .. }));
    assert_eq!(m.conductor[0].fresnel, crate::bsdf::Fresnel::None);
    // The last rectangle has Mitsuba's default BSDF: one-sided diffuse 0.5.
    assert_eq!(MaterialDesc::Diffuse(m.diffuse[1]), DEFAULT_MATERIAL.desc);
}

#[test]
fn area_emitters_are_one_sided_lights_and_constant_is_the_background() {
    let text = scene(
        r#"<emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
    <shape type="rectangle"><emitter type="area"><rgb name="radiance" value="4, 5, 6"/></emitter></shape>"#,
    );
    let s = load(&text).scene;
    assert_eq!(s.background, Some(Vec3::splat(0.1)));
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.lights.radiance[0], Vec3::new(4.0, 5.0, 6.0));
    assert!(!s.lights.two_sided[0]);
    assert!((s.lights.area[0] - 4.0).abs() < 1e-6);
    // As in Mitsuba, an emitter without a BSDF is black: it does not also reflect.
    let m = s.shapes.material[0] as usize;
    assert_eq!(s.materials.names[m], "default emitter");
    assert_eq!(
        s.materials.diffuse[s.materials.refs[m].index as usize].albedo,
        Vec3::ZERO
    );
}

#[test]
fn a_constant_emission_spectrum_takes_mitsubas_tint() {
    let text = scene(
        r#"<shape type="rectangle"><emitter type="area"><spectrum name="radiance" value="3"/></emitter></shape>"#,
    );
    let le = load(&text).scene.lights.radiance[0];
    // Mitsuba 3.9.1 scalar_rgb: (3.61438, 2.84487, 2.72675).
    let mitsuba = Vec3::new(3.61438, 2.84487, 2.72675);
    assert!((le - mitsuba).abs().max_element() < 1e-4, "{le}");
}

#[test]
fn flip_normals_and_mirroring_transforms_set_the_front_side() {
    let front = |body: &str| {
        let s = load(&scene(body)).scene;
        s.mesh.geometric_normal(0)
    };
    assert!((front(r#"<shape type="rectangle"/>"#) - Vec3::Z).length() < 1e-6);
    let flipped = r#"<shape type="rectangle"><boolean name="flip_normals" value="true"/></shape>"#;
    assert!((front(flipped) + Vec3::Z).length() < 1e-6);
    let mirrored =
        r#"<shape type="rectangle"><transform name="to_world"><scale x="-1"/></transform></shape>"#;
    assert!((front(mirrored) - Vec3::Z).length() < 1e-6);
}

#[test]
fn malformed_scenes_give_errors_at_their_lines() {
    let cases: [(&str, &str, &str); 6] = [
        (r#"<shape type="cube">"#, "", "malformed XML"),
        (
            r#"<shape type="cube"><ref id="nope"/></shape>"#,
            "nope",
            "no object has the id",
        ),
        (
            r#"<shape type="sphere"><float name="radius" value="1.x"/></shape>"#,
            "1.x",
            "not a number",
        ),
        (
            r#"<shape type="obj"><string name="filename" value="missing.obj"/></shape>"#,
            "missing.obj",
            "cannot read",
        ),
        (
            r#"<shape type="cube"><bsdf type="pplastic"/></shape>"#,
            "pplastic",
            "not supported",
        ),
        (r#"<shape type="teapot"/>"#, "teapot", "nearest"),
    ];
    for (body, needle, message) in cases {
        let text = scene(body);
        let e = load_err(&text);
        assert!(e.message.contains(message), "{body}: {e}");
        assert_eq!(e.file, Path::new("s/scene.xml"), "{e}");
        if !needle.is_empty() {
            assert_eq!(
                e.location,
                Location::Line(line_of(&text, needle)),
                "{body}: {e}"
            );
        }
    }
}

#[test]
fn lenient_loads_substitute_grey_diffuse_and_warn() {
    let text = scene(r#"<shape type="cube"><bsdf type="principled"/></shape>"#);
    let options = LoadOptions {
        defines: Vec::new(),
        lenient: true,
    };
    let loaded = load_text(&text, &options).unwrap();
    assert_eq!(loaded.scene.materials.diffuse[0].albedo, Vec3::splat(0.5));
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    let w = &loaded.warnings[0];
    assert!(
        w.message.contains("principled") && w.message.contains("lenient: grey diffuse"),
        "{w}"
    );
    assert_eq!(w.location, Location::Line(line_of(&text, "principled")));
}

#[test]
fn includes_are_read_relative_to_the_including_file_and_cycles_stop() {
    let mut files = MemoryFiles::default();
    files
        .insert(
            "s/scene.xml",
            scene(r#"<include filename="parts/box.xml"/>"#),
        )
        .insert(
            "s/parts/box.xml",
            r#"<scene version="3.0.0"><shape type="cube"/></scene>"#,
        )
        .insert(
            "s/loop.xml",
            r#"<scene version="3.0.0"><include filename="loop.xml"/></scene>"#,
        );
    // A chain of files that each include the next twice: 2¹¹ reads unless the count stops it.
    for i in 0..11 {
        let next = format!("<include filename=\"f{}.xml\"/>", i + 1);
        files.insert(
            format!("s/f{i}.xml"),
            format!("<scene version=\"3.0.0\">{next}{next}</scene>"),
        );
    }
    files.insert("s/f11.xml", r#"<scene version="3.0.0"/>"#);
    let s = load_mitsuba(Path::new("s/scene.xml"), &LoadOptions::default(), &files).unwrap();
    assert_eq!(s.scene.mesh.triangle_count(), 12);
    let e = load_mitsuba(Path::new("s/loop.xml"), &LoadOptions::default(), &files)
        .err()
        .unwrap();
    assert!(e.message.contains("nests more than"), "{e}");
    let e = load_mitsuba(Path::new("s/f0.xml"), &LoadOptions::default(), &files)
        .err()
        .unwrap();
    assert!(e.message.contains("includes in one scene"), "{e}");
}

#[test]
fn obj_meshes_ignore_their_mtl_and_get_vertex_normals() {
    let mut files = MemoryFiles::default();
    files
        .insert(
            "s/scene.xml",
            scene(r#"<shape type="obj"><string name="filename" value="m.obj"/></shape>"#),
        )
        .insert(
            "s/m.obj",
            "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
        );
    let s = load_mitsuba(Path::new("s/scene.xml"), &LoadOptions::default(), &files)
        .unwrap()
        .scene;
    assert_eq!(s.mesh.triangle_count(), 2);
    assert!(
        s.mesh
            .normals
            .iter()
            .all(|n| (*n - Vec3::Z).length() < 1e-6)
    );
}

#[test]
fn approximations_are_reported_as_warnings_whatever_the_mode() {
    let text = r#"<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <float name="near_clip" value="0.5"/>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <shape type="cube"/>
</scene>"#;
    let loaded = load(text);
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert!(
        loaded.warnings[0].message.contains("near_clip"),
        "{}",
        loaded.warnings[0]
    );
    // A film without an rfilter has Mitsuba's default, the real gaussian (σ = 0.5), splatted,
    // with no warning.
    let render = loaded.scene.render;
    assert_eq!(
        render.pixel_filter,
        Some(crate::render_defaults::PixelFilter::Gaussian)
    );
    assert_eq!((render.filter_radius, render.filter_stddev), (None, None));
    assert_eq!(
        render.reconstruction,
        Some(crate::render_defaults::Reconstruction::Splat)
    );
}

#[test]
fn stratified_samplers_become_sobol_and_independent_stays_the_default() {
    let with_sampler = |kind: &str| {
        format!(
            r#"<scene version="3.0.0">
    <sensor type="perspective">
        <sampler type="{kind}"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <shape type="cube"/>
</scene>"#
        )
    };
    let independent = load(&with_sampler("independent"));
    assert!(
        independent.warnings.is_empty(),
        "{:?}",
        independent.warnings
    );
    assert_eq!(independent.scene.render.sampler, None);
    assert_eq!(independent.scene.render.spp, Some(16));
    for kind in ["stratified", "multijitter", "orthogonal", "ldsampler"] {
        let loaded = load(&with_sampler(kind));
        assert_eq!(
            loaded.scene.render.sampler,
            Some(crate::render_defaults::SamplerKind::Sobol),
            "{kind}"
        );
        assert_eq!(loaded.scene.render.spp, Some(16), "{kind}");
        assert!(
            loaded.warnings.len() == 1 && loaded.warnings[0].message.contains("Sobol"),
            "{kind}: {:?}",
            loaded.warnings
        );
    }
}

#[test]
fn the_direct_integrator_is_depth_two_with_the_techniques_its_counts_leave() {
    use crate::render_defaults::DirectLighting;
    let with = |params: &str| {
        load(&scene(&format!(
            r#"<integrator type="direct">{params}</integrator><shape type="cube"/>"#
        )))
    };
    for (params, depth, direct, warnings) in [
        ("", 2, DirectLighting::MisBalance, 0),
        (
            r#"<integer name="shading_samples" value="4"/>"#,
            2,
            DirectLighting::MisBalance,
            1,
        ),
        (
            r#"<integer name="bsdf_samples" value="0"/>"#,
            2,
            DirectLighting::Light,
            1,
        ),
        (
            r#"<integer name="emitter_samples" value="0"/>"#,
            2,
            DirectLighting::None,
            0,
        ),
        (
            r#"<integer name="shading_samples" value="0"/>"#,
            1,
            DirectLighting::None,
            0,
        ),
    ] {
        let loaded = with(params);
        let render = loaded.scene.render;
        assert_eq!(render.max_depth, Some(depth), "{params}");
        assert_eq!(render.direct, Some(direct), "{params}");
        assert_eq!(
            loaded.warnings.len(),
            warnings,
            "{params}: {:?}",
            loaded.warnings
        );
    }
    let text = scene(
        r#"<integrator type="direct"><integer name="bsdf_samples" value="-1"/></integrator>"#,
    );
    let e = load_err(&text);
    assert!(e.message.contains("bsdf_samples"), "{e}");
}

#[test]
fn filter_parameters_are_read_and_bad_ones_are_errors_naming_them() {
    let film = |filter: &str| {
        format!(
            r#"<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
            {filter}
        </film>
    </sensor>
    <shape type="cube"/>
</scene>"#
        )
    };
    let tent = load(&film(
        r#"<rfilter type="tent"><float name="radius" value="1.5"/></rfilter>"#,
    ));
    assert_eq!(tent.scene.render.filter_radius, Some(1.5));
    assert!(tent.warnings.is_empty(), "{:?}", tent.warnings);
    let gaussian = load(&film(
        r#"<rfilter type="gaussian"><float name="stddev" value="0.3"/></rfilter>"#,
    ));
    assert_eq!(gaussian.scene.render.filter_stddev, Some(0.3));
    assert_eq!(
        gaussian.scene.render.pixel_filter,
        Some(crate::render_defaults::PixelFilter::Gaussian)
    );
    for bad in [
        r#"<rfilter type="tent"><float name="radius" value="0"/></rfilter>"#,
        r#"<rfilter type="tent"><float name="radius" value="-1"/></rfilter>"#,
        r#"<rfilter type="tent"><float name="radius" value="1e9"/></rfilter>"#,
        r#"<rfilter type="gaussian"><float name="stddev" value="nan"/></rfilter>"#,
        r#"<rfilter type="gaussian"><float name="stddev" value="5"/></rfilter>"#,
    ] {
        let text = film(bad);
        let e = load_err(&text);
        let named = e.message.contains("`radius`") || e.message.contains("`stddev`");
        assert!(named && e.message.contains("number"), "{bad}: {e}");
        assert_eq!(
            e.location,
            Location::Line(line_of(&text, "rfilter")),
            "{bad}"
        );
    }
}

#[test]
fn unknown_parameters_list_the_supported_ones() {
    let text = scene(r#"<shape type="sphere"><float name="radus" value="2"/></shape>"#);
    let e = load_err(&text);
    assert!(
        e.message.contains("`radus`") && e.message.contains("radius"),
        "{e}"
    );
    assert_eq!(e.location, Location::Line(line_of(&text, "radus")));
    let lenient = LoadOptions {
        defines: Vec::new(),
        lenient: true,
    };
    let loaded = load_text(&text, &lenient).unwrap();
    assert_eq!(loaded.warnings.len(), 1);
}

#[test]
fn structural_mistakes_are_errors() {
    let e = load_err(r#"<scene version="0.6.0"><shape type="cube"/></scene>"#);
    assert!(e.message.contains("0.x"), "{e}");
    let text = scene(
        r#"<bsdf type="diffuse" id="a"/>
    <bsdf type="diffuse" id="a"/>"#,
    );
    let e = load_err(&text);
    assert!(e.message.contains("already used"), "{e}");
    let text = scene(
        r#"<shape type="cube" id="box"/>
    <shape type="cube"><ref id="box"/></shape>"#,
    );
    let e = load_err(&text);
    assert!(e.message.contains("nested <shape>"), "{e}");
    let e = load_err(r#"<scene version="3.0.0"><shape type="cube"/></scene>"#);
    assert!(e.message.contains("no <sensor>"), "{e}");
    let e = load_err("<scene version=\"3.0.0\">\n<shape type=\"cube\">\n");
    assert_eq!(e.location, Location::Line(2), "{e}");
    assert!(e.message.contains("ends before"), "{e}");
    let deep = format!(
        "<scene version=\"3.0.0\">{}{}</scene>",
        "<shape type=\"cube\">".repeat(100),
        "</shape>".repeat(100)
    );
    let e = load_err(&deep);
    assert!(e.message.contains("nest more than"), "{e}");
}

#[test]
fn focal_length_gives_mitsubas_field_of_view() {
    // Mitsuba 3.9.1 (scalar_rgb) reports these `x_fov`s for a perspective sensor with
    // `focal_length` and an hdrfilm of the given size.
    let cases = [
        (Some("50mm"), [768, 576], 38.184_84),
        (Some("35mm"), [100, 200], 30.903_75),
        (None, [256, 256], 34.022_06),
    ];
    for (focal, [w, h], x_fov) in cases {
        let focal = focal.map_or(String::new(), |f| {
            format!(r#"<string name="focal_length" value="{f}"/>"#)
        });
        let text = format!(
            r#"<scene version="3.0.0"><sensor type="perspective">{focal}
            <film type="hdrfilm"><integer name="width" value="{w}"/><integer name="height" value="{h}"/><rfilter type="box"/></film>
            </sensor><shape type="cube"/></scene>"#
        );
        let camera = load(&text).scene.camera;
        let expected = (0.5f32 * x_fov).to_radians().tan();
        assert!(
            (camera.tan_half.x / expected - 1.0).abs() < 1e-5,
            "{focal} {w}x{h}: tan {} vs {expected}",
            camera.tan_half.x
        );
    }
}

#[test]
fn dielectrics_map_with_mitsubas_named_iors_and_are_two_sided() {
    let text = scene(
        r#"<shape type="sphere"><bsdf type="dielectric"/></shape>
        <shape type="cube"><bsdf type="dielectric">
            <float name="int_ior" value="1.7"/><string name="ext_ior" value="Water"/>
            <rgb name="specular_reflectance" value="0.9, 0.8, 0.7"/>
            <rgb name="specular_transmittance" value="0.5"/>
        </bsdf></shape>
        <shape type="rectangle"><bsdf type="thindielectric">
            <string name="int_ior" value="diamond"/>
        </bsdf></shape>"#,
    );
    let loaded = load(&text);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let m = &loaded.scene.materials;
    assert_eq!(m.count(MaterialKind::Dielectric), 2);
    assert_eq!(m.count(MaterialKind::ThinDielectric), 1);
    assert!(m.one_sided.iter().all(|&one| !one), "{:?}", m.one_sided);
    let bk7_in_air = m.dielectric[0];
    assert!((bk7_in_air.eta - 1.5046 / 1.000277).abs() < 1e-6);
    assert_eq!(bk7_in_air.specular_transmittance, Vec3::ONE);
    assert!((m.dielectric[1].eta - 1.000277 / 1.5046).abs() < 1e-6);
    let block = m.dielectric[2];
    assert!((block.eta - 1.7 / 1.333).abs() < 1e-6);
    assert_eq!(block.specular_reflectance, Vec3::new(0.9, 0.8, 0.7));
    assert_eq!(block.specular_transmittance, Vec3::splat(0.5));
    assert!((m.thin_dielectric[0].eta - 2.419 / 1.000277).abs() < 1e-6);
}

#[test]
fn bad_dielectric_parameters_are_errors_at_their_lines() {
    for (bsdf, needle, message) in [
        (
            r#"<string name="int_ior" value="glass"/>"#,
            "glass",
            "no medium is called `glass`",
        ),
        (
            r#"<float name="ext_ior" value="0"/>"#,
            "ext_ior",
            "finite and > 0",
        ),
        (
            r#"<float name="int_ior" value="-1.5"/>"#,
            "int_ior",
            "finite and > 0",
        ),
        (
            r#"<rgb name="specular_transmittance" value="1.5"/>"#,
            "specular_transmittance",
            "[0, 1]",
        ),
        (r#"<float name="alpha" value="0.1"/>"#, "alpha", "alpha"),
    ] {
        for kind in ["dielectric", "thindielectric"] {
            let text = scene(&format!(
                "<shape type=\"cube\"><bsdf type=\"{kind}\">\n{bsdf}\n</bsdf></shape>"
            ));
            let e = load_err(&text);
            assert!(e.message.contains(message), "{kind} {bsdf}: {e}");
            assert_eq!(e.location, Location::Line(line_of(&text, needle)), "{e}");
        }
    }
}

#[test]
fn rough_dielectrics_map_with_mitsubas_defaults_and_are_two_sided() {
    let text = scene(
        r#"<shape type="sphere"><bsdf type="roughdielectric"/></shape>
        <shape type="cube"><bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/><float name="alpha_u" value="0.3"/>
            <float name="alpha_v" value="0.3"/><boolean name="sample_visible" value="false"/>
            <float name="int_ior" value="1.7"/><string name="ext_ior" value="water"/>
            <rgb name="specular_reflectance" value="0.9, 0.8, 0.7"/>
            <rgb name="specular_transmittance" value="0.5"/>
        </bsdf></shape>"#,
    );
    let loaded = load(&text);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let m = &loaded.scene.materials;
    assert_eq!(m.count(MaterialKind::RoughDielectric), 2);
    assert!(m.one_sided.iter().all(|&one| !one), "{:?}", m.one_sided);
    let default = m.rough_dielectric[0];
    assert_eq!(
        default.distribution,
        crate::bsdf::MicrofacetDistribution::Beckmann
    );
    assert_eq!(default.alpha, 0.1);
    assert!((default.eta - 1.5046 / 1.000277).abs() < 1e-6);
    assert_eq!(default.specular_reflectance, Vec3::ONE);
    assert_eq!(default.specular_transmittance, Vec3::ONE);
    // The inside row follows the outside one.
    assert!((m.rough_dielectric[1].eta - 1.000277 / 1.5046).abs() < 1e-6);
    let block = m.rough_dielectric[2];
    assert_eq!(block.distribution, crate::bsdf::MicrofacetDistribution::Ggx);
    assert_eq!(block.alpha, 0.3);
    assert!((block.eta - 1.7 / 1.333).abs() < 1e-6);
    assert_eq!(block.specular_reflectance, Vec3::new(0.9, 0.8, 0.7));
    assert_eq!(block.specular_transmittance, Vec3::splat(0.5));
}

#[test]
fn bad_rough_dielectric_parameters_are_errors_at_their_lines() {
    for (bsdf, needle, message) in [
        (r#"<float name="alpha" value="0"/>"#, "alpha", "(0, 1]"),
        (r#"<float name="alpha" value="-0.2"/>"#, "alpha", "(0, 1]"),
        (r#"<float name="alpha" value="nan"/>"#, "alpha", ""),
        (
            r#"<string name="distribution" value="phong"/>"#,
            "phong",
            "expected beckmann or ggx",
        ),
        (
            r#"<float name="int_ior" value="0"/>"#,
            "int_ior",
            "finite and > 0",
        ),
        (
            r#"<float name="int_ior" value="-1.5"/>"#,
            "int_ior",
            "finite and > 0",
        ),
        (
            r#"<float name="int_ior" value="1.000277"/>"#,
            "int_ior",
            "must differ",
        ),
        (
            r#"<string name="int_ior" value="glass"/>"#,
            "glass",
            "no medium is called `glass`",
        ),
        (
            r#"<rgb name="specular_transmittance" value="1.5"/>"#,
            "specular_transmittance",
            "[0, 1]",
        ),
        (
            r#"<float name="diffuse_reflectance" value="0.5"/>"#,
            "diffuse_reflectance",
            "not a parameter",
        ),
    ] {
        let text = scene(&format!(
            "<shape type=\"cube\"><bsdf type=\"roughdielectric\">\n{bsdf}\n</bsdf></shape>"
        ));
        let e = load_err(&text);
        assert!(e.message.contains(message), "{bsdf}: {e}");
        assert_eq!(e.location, Location::Line(line_of(&text, needle)), "{e}");
    }
}

#[test]
fn a_twosided_dielectric_is_reported_as_approximated() {
    let text = scene(
        r#"<shape type="cube"><bsdf type="twosided"><bsdf type="dielectric"/></bsdf></shape>"#,
    );
    let loaded = load(&text);
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert!(
        loaded.warnings[0]
            .message
            .contains("both faces as the outside")
    );
    assert_eq!(loaded.scene.materials.one_sided, vec![false]);
}

#[test]
fn plastics_map_with_named_iors_and_mitsubas_defaults() {
    let text = scene(
        r#"<shape type="cube"><bsdf type="plastic"/></shape>
    <shape type="cube"><bsdf type="plastic">
        <rgb name="diffuse_reflectance" value="0.1, 0.27, 0.36"/>
        <string name="int_ior" value="BK7"/><float name="ext_ior" value="1.0"/>
        <boolean name="nonlinear" value="true"/>
    </bsdf></shape>
    <shape type="cube"><bsdf type="roughplastic"/></shape>
    <shape type="cube"><bsdf type="roughplastic">
        <string name="distribution" value="ggx"/><float name="alpha" value="0.3"/>
        <float name="int_ior" value="1.9"/><rgb name="specular_reflectance" value="0.5"/>
    </bsdf></shape>"#,
    );
    let m = load(&text).scene.materials;
    assert_eq!(m.count(MaterialKind::Plastic), 2);
    assert_eq!(m.count(MaterialKind::RoughPlastic), 2);
    let default = m.plastic[0].params();
    assert_eq!(default.diffuse_reflectance, Vec3::splat(0.5));
    assert_eq!(default.specular_reflectance, Vec3::ONE);
    assert!((default.eta - 1.49 / 1.000277).abs() < 1e-6);
    assert!(!default.nonlinear);
    let shiny = m.plastic[1].params();
    assert_eq!(shiny.eta, 1.5046);
    assert!(shiny.nonlinear);
    assert_eq!(shiny.diffuse_reflectance, Vec3::new(0.1, 0.27, 0.36));
    let rough = &m.rough_plastic[0];
    assert_eq!(
        rough.distribution(),
        crate::bsdf::MicrofacetDistribution::Beckmann
    );
    assert_eq!(rough.alpha(), 0.1);
    let ggx = &m.rough_plastic[1];
    assert_eq!(ggx.distribution(), crate::bsdf::MicrofacetDistribution::Ggx);
    assert_eq!(ggx.alpha(), 0.3);
    assert!((ggx.params().eta - 1.9 / 1.000277).abs() < 1e-6);
    assert_eq!(ggx.params().specular_reflectance, Vec3::splat(0.5));
}

#[test]
fn bad_plastic_parameters_are_errors_at_their_line() {
    let cases = [
        (
            r#"<shape type="cube"><bsdf type="plastic"><string name="int_ior" value="glassy"/></bsdf></shape>"#,
            "no dielectric is called `glassy`",
        ),
        (
            r#"<shape type="cube"><bsdf type="roughplastic"><float name="int_ior" value="1.0"/></bsdf></shape>"#,
            "must lie in (1, 10]",
        ),
        (
            r#"<shape type="cube"><bsdf type="plastic"><float name="ext_ior" value="-1"/></bsdf></shape>"#,
            "finite index of refraction > 0",
        ),
        (
            r#"<shape type="cube"><bsdf type="plastic"><rgb name="diffuse_reflectance" value="1.5"/></bsdf></shape>"#,
            "[0, 1]",
        ),
        (
            r#"<shape type="cube"><bsdf type="roughplastic"><string name="distribution" value="phong"/></bsdf></shape>"#,
            "expected beckmann or ggx",
        ),
        (
            r#"<shape type="cube"><bsdf type="plastic"><float name="alpha" value="0.1"/></bsdf></shape>"#,
            "`alpha` is not a parameter",
        ),
    ];
    for (body, message) in cases {
        let text = scene(body);
        let e = load_err(&text);
        assert!(e.message.contains(message), "{body}: {e}");
        assert_eq!(e.location, Location::Line(line_of(&text, "bsdf")), "{e}");
    }
}

#[test]
fn spheres_become_analytic_under_a_similarity_and_stay_triangles_under_a_stretch() {
    let text = scene(
        r#"<shape type="sphere">
        <point name="center" x="1" y="0" z="0"/><float name="radius" value="0.5"/>
        <transform name="to_world"><rotate y="1" angle="90"/><scale value="2"/><translate x="0" y="3" z="0"/></transform>
        <emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter>
    </shape>
    <shape type="sphere"><boolean name="flip_normals" value="true"/></shape>
    <shape type="sphere"><transform name="to_world"><scale x="1" y="2" z="1"/></transform></shape>"#,
    );
    let loaded = load(&text);
    let s = &loaded.scene;
    assert_eq!(s.spheres.len(), 2, "two analytic spheres, one tessellated");
    let g = s.spheres.geometry[0];
    // Centre (1, 0, 0) scaled by 2, rotated 90° about +y (x → −z), then moved up 3.
    assert!(
        (g.center - Vec3::new(0.0, 3.0, -2.0)).length() < 1e-5,
        "{g:?}"
    );
    assert!((g.radius - 1.0).abs() < 1e-6, "{g:?}");
    assert_eq!(s.spheres.inward, vec![false, true]);
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.lights.sphere[0], Some(g));
    let power = core::f32::consts::PI * 4.0 * core::f32::consts::PI * 2.0;
    assert!((s.lights.power[0] / power - 1.0).abs() < 1e-5);
    assert!(
        s.mesh.triangle_count() > 10_000,
        "the ellipsoid is tessellated"
    );
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.message.contains("non-uniform")),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn a_sphere_radius_of_zero_nan_or_below_is_an_error_at_its_line() {
    for value in ["0", "-1", "nan", "inf"] {
        let text = scene(&format!(
            r#"<shape type="sphere">
        <float name="radius" value="{value}"/>
    </shape>"#
        ));
        let e = load_err(&text);
        assert_eq!(
            e.location,
            Location::Line(line_of(&text, "name=\"radius\"")),
            "{value}: {e}"
        );
        assert!(e.message.contains("radius"), "{value}: {e}");
    }
}

#[test]
fn a_bad_cylinder_is_an_error_at_its_line() {
    for (line, key) in [
        (r#"<float name="radius" value="0"/>"#, "radius"),
        (r#"<float name="radius" value="nan"/>"#, "radius"),
        (r#"<point name="p1" x="0" y="0" z="0"/>"#, "p1"),
        (r#"<point name="p0" x="inf" y="0" z="0"/>"#, "p0"),
    ] {
        let text = scene(&format!(
            r#"<shape type="cylinder">
        {line}
    </shape>"#
        ));
        let e = load_err(&text);
        assert_eq!(
            e.location,
            Location::Line(line_of(&text, line)),
            "{line}: {e}"
        );
        assert!(e.message.contains(key), "{line}: {e}");
    }
    // The defaults are a valid unit tube of 512 triangles, and a disk a fan of 256.
    for (kind, triangles) in [("cylinder", 512), ("disk", 256)] {
        let loaded = load(&scene(&format!(r#"<shape type="{kind}"/>"#)));
        assert_eq!(loaded.scene.mesh.triangle_count(), triangles, "{kind}");
    }
}

/// A scene with `sensor` (its camera at z = 5 looking at the origin, 16 × 8 pixels) and one
/// rectangle.
fn with_sensor(kind: &str, inner: &str, scale: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <sensor type="{kind}">
        {inner}
        <transform name="to_world">{scale}<lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="8"/></film>
    </sensor>
    <shape type="rectangle"/>
</scene>
"#
    )
}

#[test]
fn thinlens_takes_its_aperture_and_focus_and_needs_the_aperture() {
    use crate::camera::Projection;
    let text = with_sensor(
        "thinlens",
        r#"<float name="fov" value="30"/><float name="aperture_radius" value="0.1"/><float name="focus_distance" value="2.5"/>"#,
        "",
    );
    let camera = load(&text).scene.camera;
    assert_eq!(
        camera.projection,
        Projection::ThinLens {
            aperture_radius: 0.1,
            focus_distance: 2.5
        }
    );
    // The fov is read as for `perspective`.
    assert!((camera.tan_half.x - 15f32.to_radians().tan()).abs() < 1e-6);
    // No focus_distance: Mitsuba 3.9.1's default, far_clip (10⁴).
    let text = with_sensor(
        "thinlens",
        r#"<float name="aperture_radius" value="0.1"/>"#,
        "",
    );
    assert_eq!(
        load(&text).scene.camera.projection,
        Projection::ThinLens {
            aperture_radius: 0.1,
            focus_distance: 1e4
        }
    );
    let text = with_sensor("thinlens", r#"<float name="fov" value="30"/>"#, "");
    let e = load_err(&text).to_string();
    assert!(e.contains("aperture_radius") && e.contains(":2"), "{e}");
    let text = with_sensor(
        "thinlens",
        r#"<float name="aperture_radius" value="-1"/>"#,
        "",
    );
    let e = load_err(&text).to_string();
    assert!(e.contains("aperture radius"), "{e}");
}

#[test]
fn orthographic_extent_is_the_to_world_scale() {
    use crate::camera::Projection;
    let text = with_sensor("orthographic", "", r#"<scale x="3" y="3"/>"#);
    let camera = load(&text).scene.camera;
    // Camera-space x spans [−1, 1] and y [−1/a, 1/a] (a = 16/8), times the scale.
    assert_eq!(
        camera.projection,
        Projection::Orthographic {
            half_extent: glam::Vec2::new(3.0, 1.5)
        }
    );
    assert!((camera.forward - glam::Vec3::NEG_Z).length() < 1e-6);
    // A field of view has no meaning here.
    let text = with_sensor("orthographic", r#"<float name="fov" value="30"/>"#, "");
    assert!(load_err(&text).to_string().contains("fov"));
}

#[test]
fn a_crop_window_renders_part_of_the_film_and_must_fit() {
    let film = |crop: &str| {
        format!(
            r#"<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="8"/>{crop}</film>
    </sensor>
    <shape type="rectangle"/>
</scene>
"#
        )
    };
    let camera = load(&film(
        r#"<integer name="crop_offset_x" value="4"/><integer name="crop_offset_y" value="2"/><integer name="crop_width" value="6"/><integer name="crop_height" value="5"/>"#,
    ))
    .scene
    .camera;
    assert_eq!(
        (
            camera.resolution,
            camera.film_resolution,
            camera.crop_offset
        ),
        ([6, 5], [16, 8], [4, 2])
    );
    // The window's pixel (0, 0) looks where the film's pixel (4, 2) does.
    let full = load(&film("")).scene.camera;
    let d = camera.direction(glam::Vec2::new(0.5, 0.5));
    assert!((d - full.direction(glam::Vec2::new(4.5, 2.5))).length() < 1e-6);
    // An offset alone leaves the full width, so the window does not fit (as in Mitsuba).
    for bad in [
        r#"<integer name="crop_offset_x" value="4"/>"#,
        r#"<integer name="crop_width" value="0"/>"#,
        r#"<integer name="crop_height" value="9"/>"#,
        r#"<integer name="crop_offset_y" value="-1"/>"#,
    ] {
        let e = load_err(&film(bad)).to_string();
        assert!(
            e.contains("crop") && e.contains("scene.xml:4"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn point_spot_and_directional_emitters_are_delta_lights_with_mitsubas_defaults() {
    use crate::delta_light::DeltaLight;
    let text = scene(
        r#"<shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
    <emitter type="point"><point name="position" x="1" y="2" z="3"/><rgb name="intensity" value="4, 5, 6"/></emitter>
    <emitter type="point"><transform name="to_world"><translate x="-1"/></transform></emitter>
    <emitter type="spot"><transform name="to_world"><lookat origin="0, 2, 0" target="0, 0, 0" up="0, 0, 1"/></transform></emitter>
    <emitter type="spot"><float name="cutoff_angle" value="40"/><float name="beam_width" value="10"/></emitter>
    <emitter type="directional"><vector name="direction" x="0" y="-3" z="0"/><spectrum name="irradiance" value="2"/></emitter>
    <emitter type="directional"><transform name="to_world"><rotate x="1" angle="90"/></transform></emitter>
    <integrator type="path"><boolean name="hide_emitters" value="true"/></integrator>"#,
    );
    let loaded = load(&text);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let s = loaded.scene;
    assert_eq!(s.render.hide_emitters, Some(true));
    assert_eq!(s.lights.len(), 7);
    assert!(s.lights.has_delta());
    assert_eq!(s.lights.delta[0], None);
    assert_eq!(
        s.lights.delta[1],
        Some(DeltaLight::Point {
            position: Vec3::new(1.0, 2.0, 3.0),
            intensity: Vec3::new(4.0, 5.0, 6.0)
        })
    );
    // Mitsuba's default intensity 1 is white.
    assert_eq!(
        s.lights.delta[2],
        Some(DeltaLight::Point {
            position: Vec3::new(-1.0, 0.0, 0.0),
            intensity: Vec3::ONE
        })
    );
    let Some(DeltaLight::Spot {
        position,
        to_local,
        intensity,
        cutoff,
        beam,
        ..
    }) = s.lights.delta[3]
    else {
        panic!("{:?}", s.lights.delta[3])
    };
    assert!((position - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-6);
    // The beam axis (local +z) points down to the target.
    assert!(
        (to_local * -Vec3::Y - Vec3::Z).length() < 1e-6,
        "{to_local}"
    );
    assert_eq!(intensity, Vec3::ONE);
    assert!((cutoff - 20f32.to_radians()).abs() < 1e-7);
    assert!((beam - 15f32.to_radians()).abs() < 1e-7);
    let Some(DeltaLight::Spot { cutoff, beam, .. }) = s.lights.delta[4] else {
        panic!()
    };
    assert!((cutoff - 40f32.to_radians()).abs() < 1e-7);
    assert!((beam - 10f32.to_radians()).abs() < 1e-7);
    let Some(DeltaLight::Directional {
        direction,
        irradiance,
    }) = s.lights.delta[5]
    else {
        panic!()
    };
    assert_eq!(direction, -Vec3::Y);
    assert!((irradiance - 2.0 * emitters::UNIFORM_EMISSION_RGB).length() < 1e-6);
    let Some(DeltaLight::Directional { direction, .. }) = s.lights.delta[6] else {
        panic!()
    };
    // +z rotated 90° about x is −y.
    assert!((direction + Vec3::Y).length() < 1e-6, "{direction}");
    // Powers: the rectangle's bounding sphere has radius √2 (its 2 × 2 square), so the white
    // directional light's Φ = π·2·1.
    let pi = core::f32::consts::PI;
    assert!((s.lights.scene_radius - 2f32.sqrt()).abs() < 1e-6);
    assert!((s.lights.power[1] - 4.0 * pi * 5.0).abs() < 1e-4);
    assert!((s.lights.power[6] - pi * 2.0).abs() < 1e-5);
    let spot = 2.0 * pi * (1.0 - 17.5f32.to_radians().cos());
    assert!((s.lights.power[3] - spot).abs() < 1e-6);
}

#[test]
fn bad_delta_lights_are_errors_at_their_lines() {
    let cases: [(&str, &str, &[&str]); 10] = [
        (
            r#"<emitter type="spot"><float name="cutoff_angle" value="0"/></emitter>"#,
            "cutoff_angle",
            &[
                "emitter `spot`",
                "`cutoff_angle` must be in (0, 90]",
                "got 0",
            ],
        ),
        (
            r#"<emitter type="spot"><float name="cutoff_angle" value="95"/></emitter>"#,
            "cutoff_angle",
            &["`cutoff_angle` must be in (0, 90]", "got 95"],
        ),
        (
            r#"<emitter type="spot"><float name="cutoff_angle" value="10"/><float name="beam_width" value="12"/></emitter>"#,
            "cutoff_angle",
            &["`beam_width` must be in [0, cutoff_angle = 10]", "got 12"],
        ),
        (
            r#"<emitter type="point"><point name="position" value="0 1 0"/><rgb name="intensity" value="nan"/></emitter>"#,
            "intensity",
            &[
                "emitter `point`",
                "`intensity`",
                "`nan` is not a finite number",
            ],
        ),
        (
            r#"<emitter type="point"><point name="position" value="0 1 0"/><rgb name="intensity" value="1, -1, 1"/></emitter>"#,
            "intensity",
            &[
                "emitter `point`",
                "`intensity`: intensity must be finite and ≥ 0",
            ],
        ),
        (
            r#"<emitter type="point"><rgb name="intensity" value="1"/></emitter>"#,
            "type=\"point\"",
            &["emitter `point`", "needs a `position`", "or a `to_world`"],
        ),
        (
            r#"<emitter type="point"><point name="position" value="0 1 0"/><transform name="to_world"><translate x="1"/></transform></emitter>"#,
            "type=\"point\"",
            &["only one of `position` and `to_world`"],
        ),
        (
            r#"<emitter type="directional"><vector name="direction" value="0 0 0"/></emitter>"#,
            "directional",
            &["emitter `directional`", "non-zero vector"],
        ),
        (
            r#"<emitter type="spot"><texture type="bitmap" name="texture"><string name="filename" value="a.png"/></texture></emitter>"#,
            "spot",
            &["emitter `spot`", "projected `texture`", "--lenient"],
        ),
        (
            r#"<emitter type="point"><point name="position" value="0 1 0"/><rgb name="intensity" value="0"/></emitter>"#,
            "type=\"point\"",
            &["emitter `point`", "all zero"],
        ),
    ];
    for (body, needle, words) in cases {
        let text = scene(&format!("<shape type=\"rectangle\"/>\n    {body}"));
        let e = load_err(&text);
        println!("{e}");
        assert_eq!(e.location, Location::Line(line_of(&text, needle)), "{e}");
        assert!(e.file.ends_with("scene.xml"), "{e}");
        for w in words {
            assert!(e.to_string().contains(w), "`{w}` not in: {e}");
        }
    }
}

/// A shape group of a rectangle and a cube, placed twice: the group's triangles are stored
/// once (object space) and left out of the world tree, each instance seeing them through its
/// transform.
#[test]
fn shapegroups_are_stored_once_and_placed_by_instances() {
    let text = scene(
        r#"<shape type="shapegroup" id="G">
        <shape type="rectangle"><bsdf type="diffuse"/></shape>
        <shape type="cube"><transform name="to_world"><scale value="0.1"/></transform></shape>
    </shape>
    <shape type="instance"><ref id="G"/><transform name="to_world"><translate x="-2"/></transform></shape>
    <shape type="instance"><ref id="G"/><transform name="to_world"><translate x="2"/></transform></shape>
    <shape type="rectangle"><transform name="to_world"><translate z="-1"/></transform></shape>"#,
    );
    let s = load(&text).scene;
    assert_eq!(
        s.mesh.triangle_count(),
        2 + 12 + 2,
        "the group's triangles once"
    );
    let instances = s.instances.as_ref().expect("instances");
    assert_eq!(instances.tree.len(), 2);
    // World shapes first (the rectangle behind), then the group.
    assert_eq!(instances.first_triangle, vec![2]);
    // A ray down the middle meets only the world rectangle behind: no group triangle at the
    // origin.
    let centre = radiant_geometry::Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
    let hit = s.intersect(&centre).expect("the world rectangle");
    assert_eq!(
        (hit.instance, hit.triangle < 2),
        (radiant_geometry::NO_INSTANCE, true)
    );
    for (x, instance) in [(-2.0, 0), (2.0, 1)] {
        let ray = radiant_geometry::Ray::new(Vec3::new(x + 0.5, 0.5, 5.0), -Vec3::Z);
        let hit = s.intersect(&ray).expect("the instanced rectangle");
        assert_eq!(hit.instance, instance);
        assert!(
            (2..4).contains(&hit.triangle),
            "the group's rectangle: {hit:?}"
        );
        assert!((hit.t - 5.0).abs() < 1e-5);
        assert!(s.occluded(&ray));
    }
}

#[test]
fn bad_shapegroups_and_instances_are_errors_at_their_line() {
    let group = r#"<shape type="shapegroup" id="G"><shape type="rectangle"/></shape>"#;
    for (body, needle, words) in [
        (
            format!(r#"{group}
    <shape type="instance"><ref id="Missing"/></shape>"#),
            "Missing",
            "no object has the id `Missing`",
        ),
        (
            r#"<shape type="shapegroup" id="Outer">
        <shape type="shapegroup" id="Inner"><shape type="rectangle"/></shape>
    </shape>"#
                .to_owned(),
            "Inner",
            "groups do not nest",
        ),
        (
            r#"<shape type="shapegroup" id="Empty">
    </shape>"#
                .to_owned(),
            "Empty",
            "the shape group is empty",
        ),
        (
            r#"<shape type="shapegroup" id="Lit">
        <shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
    </shape>"#
                .to_owned(),
            "emitter type",
            "instancing of emitters is not supported",
        ),
        (
            format!(r#"{group}
    <shape type="instance"><transform name="to_world"><scale x="0"/></transform></shape>"#),
            "scale x",
            "names no shape group",
        ),
        (
            format!(r#"{group}
    <shape type="rectangle" id="R"/>
    <shape type="instance"><ref id="R"/></shape>"#),
            "ref id=\"R\"",
            "needs a `shapegroup`",
        ),
        (
            format!(r#"{group}
    <shape type="instance"><ref id="G"/><transform name="to_world"><scale x="0"/></transform></shape>"#),
            "scale x",
            "invertible",
        ),
    ] {
        let text = scene(&body);
        let e = load_err(&text);
        assert!(e.message.contains(words), "{words}: {e}");
        let line = line_of(&text, needle);
        assert_eq!(e.location, Location::Line(line), "{words}: {e}");
        assert!(e.to_string().contains("scene.xml"), "{e}");
    }
}
