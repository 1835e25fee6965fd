//! Veach's MIS picture (thesis fig. 9.2) on `scenes/veach-mis`, measured: at equal samples per
//! pixel, BSDF sampling alone (`direct = none`) is noisier where the small lights reflect in the
//! rough plates, light sampling alone (`direct = light`) where the large lights reflect in the
//! smooth plates, and MIS (the power heuristic, β = 2, as in Veach's fig. 9.2) stays within
//! 1.5× of the better of the two in every region and beats both over the whole image.
//!
//! Noise is relMSE = mean((a − b)² / (b² + 10⁻²)) per region against a high-spp MIS reference
//! of the same scene, rendered here (different seed) at a low resolution. That reference uses
//! the technique under test, so an MIS bias would cancel in it:
//! `the_mis_reference_agrees_with_each_technique_alone` therefore holds the MIS render, region
//! by region, against the two estimators that use no MIS weight at all (BSDF sampling alone and
//! light sampling alone), each the independent reference where it is the better technique, with
//! a negative control (the light pdf without the pick probability) that it rejects.
//!
//! Regions come from the scene, not from pixel coordinates: pixel (x, y) belongs to region
//! (plate i, light j) when the primary ray through its centre hits plate i and the mirror
//! direction about the plate's normal there is angularly nearest to light j's centre (plates
//! are numbered from the farthest and roughest, α = 0.1, to the nearest and smoothest,
//! α = 0.005; lights from the smallest, r = 0.0333, to the largest, r = 0.9). That makes 16
//! regions covering the plates: "small lights in rough plates" are plates 0–1 × lights 0–1,
//! "large lights in smooth plates" light 3 in plates 2–3 and light 2 in plate 3 (light 2 in
//! plate 2 is the crossover, where light and lobe have about the same angular size).
//!
//! relMSE of a region is dominated by its few brightest outliers, so it is measured at 128 spp
//! (and the reference at 2048) on a 64 × 36 image, where every region has tens of pixels.
//!
//! The negative control: the same MIS check applied to light sampling alone and to BSDF
//! sampling alone (neither is within 1.5× of the better technique everywhere) must fail.
//!
//! `write_the_triptych` (ignored by default) renders BSDF | light | MIS side by side at a
//! nicer resolution into `docs/images/veach-triptych.png` and prints the per-region table of
//! `docs/veach-mis.md`:
//! `cargo test -p radiant-tests --test veach -- --ignored --nocapture` (the test profile is
//! optimised).

use glam::DVec3;
use glam::{Vec2, Vec3};
use radiant_geometry::Ray;
use radiant_render::compare::{REL_MSE_EPSILON, sidak_two_sided_z_threshold};
use radiant_render::film::Film;
use radiant_render::output::RgbImage;
use radiant_render::output::png::write_srgb_png;
use radiant_render::strategy::{DirectLighting, Fault, Strategy};
use radiant_scene::{Scene, load_scene};
use radiant_tests::films::film_of;
use std::path::Path;

const PLATES: usize = 4;
const LIGHTS: usize = 4;
/// (plate, light) regions where the light's angular radius seen from the plate is well below
/// the reflection lobe's width (about 2α): BSDF sampling rarely finds the light.
const SMALL_LIGHTS_IN_ROUGH_PLATES: [(usize, usize); 4] = [(0, 0), (0, 1), (1, 0), (1, 1)];
/// (plate, light) regions where the light is several times wider than the lobe: light samples
/// rarely fall in it. (Light 2 in plate 2, 0.065 rad against 2α = 0.04, is the crossover, where
/// the two are comparable, and is in neither set.)
const LARGE_LIGHTS_IN_SMOOTH_PLATES: [(usize, usize); 3] = [(2, 3), (3, 2), (3, 3)];
/// The MIS technique compared: the power heuristic (β = 2), as in Veach's fig. 9.2.
const MIS: DirectLighting = DirectLighting::MisPower;
/// MIS may be at most this much noisier than the better single technique in any region.
const MIS_SLACK: f64 = 1.5;

fn scene(resolution: [u32; 2]) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/veach-mis/scene.toml");
    let mut scene = load_scene(path).unwrap();
    scene.camera = scene.camera.with_resolution(resolution).unwrap();
    scene
}

/// The scene's strategy with direct lighting `direct`, drawing independent numbers: Veach's
/// claims (MIS at most about the better technique's variance) are about independent samples.
/// With the stratified Sobol sampler a single technique gains more than MIS does from the
/// stratification of its 2D draws (light sampling on plate 0 × light 1: relMSE 5.3e-2 →
/// 6.9e-3, MIS 4.8e-2 → 1.1e-2, median of three seeds), so there MIS can lose to it.
fn strategy(scene: &Scene, direct: DirectLighting) -> Strategy {
    Strategy {
        direct,
        sampler: radiant_render::strategy::SamplerKind::Independent,
        ..Strategy::from_scene(&scene.render)
    }
}

fn mean_image(scene: &Scene, direct: DirectLighting, spp: u32, seed: u64) -> RgbImage {
    film_of(scene, strategy(scene, direct), spp, seed).mean_image()
}

/// The shape named `name`'s triangles.
fn triangles_of(scene: &Scene, name: &str) -> std::ops::Range<usize> {
    let s = scene
        .shapes
        .name
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("scenes/veach-mis has no shape {name}"));
    let first = scene.shapes.first_triangle[s] as usize;
    first..first + scene.shapes.triangle_count[s] as usize
}

/// The area-weighted centroid of a shape (a light sphere's centre).
fn centroid(scene: &Scene, name: &str) -> Vec3 {
    let (mut sum, mut area) = (Vec3::ZERO, 0.0);
    for t in triangles_of(scene, name) {
        let [a, b, c] = scene.mesh.corners(t);
        let w = scene.mesh.area(t);
        sum += w * (a + b + c) / 3.0;
        area += w;
    }
    sum / area
}

/// Per pixel (row-major): `Some(plate * LIGHTS + light)` for the region it belongs to (see the
/// module docs), `None` off the plates.
fn regions(scene: &Scene) -> Vec<Option<usize>> {
    let plates: Vec<std::ops::Range<usize>> = (0..PLATES)
        .map(|i| triangles_of(scene, &format!("plate{i}")))
        .collect();
    let lights: Vec<Vec3> = (0..LIGHTS)
        .map(|j| centroid(scene, &format!("light{j}")))
        .collect();
    let [w, h] = scene.camera.resolution;
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let d = scene
                .camera
                .direction(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let region = scene
                .bvh
                .intersect(&Ray::new(scene.camera.position, d))
                .and_then(|hit| {
                    let t = hit.triangle as usize;
                    let plate = plates.iter().position(|r| r.contains(&t))?;
                    let p = scene.camera.position + hit.t * d;
                    let n = scene.mesh.geometric_normal(t);
                    let mirror = d - 2.0 * d.dot(n) * n;
                    let nearest = (0..LIGHTS).max_by(|&a, &b| {
                        let cos = |j: usize| mirror.dot((lights[j] - p).normalize());
                        cos(a).total_cmp(&cos(b))
                    })?;
                    Some(plate * LIGHTS + nearest)
                });
            out.push(region);
        }
    }
    out
}

/// relMSE of `test` against `reference` over the pixels `inside` selects.
fn rel_mse(test: &RgbImage, reference: &RgbImage, inside: impl Fn(usize) -> bool) -> f64 {
    let (mut sum, mut count) = (0.0f64, 0usize);
    for (i, (a, b)) in test.pixels.iter().zip(&reference.pixels).enumerate() {
        if inside(i) {
            let (a, b) = (a.as_dvec3(), b.as_dvec3());
            let d = a - b;
            sum += (d * d / (b * b + glam::DVec3::splat(REL_MSE_EPSILON))).element_sum();
            count += 3;
        }
    }
    assert!(count > 0, "an empty region");
    sum / count as f64
}

/// Per-region relMSE (16 entries, plate-major) and the whole image's.
struct Errors {
    regions: Vec<f64>,
    image: f64,
}

fn errors(test: &RgbImage, reference: &RgbImage, region_of: &[Option<usize>]) -> Errors {
    Errors {
        regions: (0..PLATES * LIGHTS)
            .map(|r| rel_mse(test, reference, |i| region_of[i] == Some(r)))
            .collect(),
        image: rel_mse(test, reference, |_| true),
    }
}

/// Whether `mis` is within [`MIS_SLACK`] of the better of `bsdf` and `light` in every region,
/// and below both over the image; the failures as messages.
fn mis_check(mis: &Errors, bsdf: &Errors, light: &Errors) -> Vec<String> {
    let mut failures = Vec::new();
    for r in 0..PLATES * LIGHTS {
        let better = bsdf.regions[r].min(light.regions[r]);
        if mis.regions[r] > MIS_SLACK * better {
            failures.push(format!(
                "plate {} × light {}: {:.3e} > {MIS_SLACK} × {better:.3e}",
                r / LIGHTS,
                r % LIGHTS,
                mis.regions[r]
            ));
        }
    }
    if !(mis.image < bsdf.image && mis.image < light.image) {
        failures.push(format!(
            "image: {:.3e} against bsdf {:.3e}, light {:.3e}",
            mis.image, bsdf.image, light.image
        ));
    }
    failures
}

/// The three techniques' errors at `spp` against a reference of `reference_spp`.
fn measure(resolution: [u32; 2], spp: u32, reference_spp: u32) -> [Errors; 3] {
    let scene = scene(resolution);
    let region_of = regions(&scene);
    for r in 0..PLATES * LIGHTS {
        assert!(
            region_of.contains(&Some(r)),
            "region plate {} × light {} is empty at {resolution:?}",
            r / LIGHTS,
            r % LIGHTS
        );
    }
    let reference = mean_image(&scene, MIS, reference_spp, 1);
    [DirectLighting::None, DirectLighting::Light, MIS]
        .map(|direct| errors(&mean_image(&scene, direct, spp, 2), &reference, &region_of))
}

/// The per-region table (Markdown): relMSE of each technique, plates as rows.
fn table(e: &[Errors; 3]) -> String {
    let mut out =
        String::from("| plate (α) | light (r) | BSDF | light | MIS |\n|---|---|---|---|---|\n");
    let alphas = [0.1, 0.05, 0.02, 0.005];
    let radii = [0.0333, 0.1, 0.3, 0.9];
    for r in 0..PLATES * LIGHTS {
        out += &format!(
            "| {} ({}) | {} ({}) | {:.2e} | {:.2e} | {:.2e} |\n",
            r / LIGHTS,
            alphas[r / LIGHTS],
            r % LIGHTS,
            radii[r % LIGHTS],
            e[0].regions[r],
            e[1].regions[r],
            e[2].regions[r]
        );
    }
    out += &format!(
        "| whole image | | {:.2e} | {:.2e} | {:.2e} |\n",
        e[0].image, e[1].image, e[2].image
    );
    out
}

#[test]
fn mis_combines_the_strengths_of_bsdf_and_light_sampling() {
    let measured = measure([64, 36], 128, 2048);
    eprintln!("{}", table(&measured));
    let [bsdf, light, mis] = measured;
    for (plate, l) in SMALL_LIGHTS_IN_ROUGH_PLATES {
        let r = plate * LIGHTS + l;
        assert!(
            bsdf.regions[r] > light.regions[r],
            "small light {l} in rough plate {plate}: BSDF {:.3e} should exceed light {:.3e}",
            bsdf.regions[r],
            light.regions[r]
        );
    }
    for (plate, l) in LARGE_LIGHTS_IN_SMOOTH_PLATES {
        let r = plate * LIGHTS + l;
        assert!(
            light.regions[r] > bsdf.regions[r],
            "large light {l} in smooth plate {plate}: light {:.3e} should exceed BSDF {:.3e}",
            light.regions[r],
            bsdf.regions[r]
        );
    }
    let failures = mis_check(&mis, &bsdf, &light);
    assert!(failures.is_empty(), "MIS:\n{}", failures.join("\n"));
    // Negative control: neither single technique passes the MIS check in MIS's place.
    assert!(!mis_check(&light, &bsdf, &light).is_empty());
    assert!(!mis_check(&bsdf, &bsdf, &light).is_empty());
}

/// Per region and, last, the whole image: (mean, variance of the mean), `None` if empty.
type RegionMeans = Vec<Option<(DVec3, DVec3)>>;

/// (mean, variance of the mean) of a film over each region and, last, the whole image.
fn region_means(film: &Film, region_of: &[Option<usize>]) -> RegionMeans {
    let w = film.width();
    (0..=PLATES * LIGHTS)
        .map(|r| {
            let inside: Vec<usize> = (0..region_of.len())
                .filter(|&i| r == PLATES * LIGHTS || region_of[i] == Some(r))
                .collect();
            if inside.is_empty() {
                return None;
            }
            let n = inside.len() as f64;
            let (mut mean, mut var) = (DVec3::ZERO, DVec3::ZERO);
            for i in inside {
                let (x, y) = (i as u32 % w, i as u32 / w);
                mean += film.mean(x, y);
                var += film.variance_of_mean(x, y).unwrap();
            }
            Some((mean / n, var / (n * n)))
        })
        .collect()
}

/// The largest |z| of `test`'s region means against each region's independent reference:
/// light sampling alone where the small lights reflect in the rough plates, BSDF sampling alone
/// where the large lights reflect in the smooth plates, and both elsewhere (and over the whole
/// image). Returns (largest |z|, where, tests made).
fn largest_z(test: &RegionMeans, bsdf: &RegionMeans, light: &RegionMeans) -> (f64, String, usize) {
    let (mut largest, mut at, mut tests) = (0.0f64, String::new(), 0);
    for r in 0..=PLATES * LIGHTS {
        let pair = (r / LIGHTS, r % LIGHTS);
        let references: &[(&str, &RegionMeans)] = if SMALL_LIGHTS_IN_ROUGH_PLATES.contains(&pair) {
            &[("light", light)]
        } else if LARGE_LIGHTS_IN_SMOOTH_PLATES.contains(&pair) {
            &[("bsdf", bsdf)]
        } else {
            &[("light", light), ("bsdf", bsdf)]
        };
        for (name, reference) in references {
            let (Some((m, v)), Some((rm, rv))) = (test[r], reference[r]) else {
                continue;
            };
            let z = ((m - rm) / (v + rv).map(f64::sqrt)).abs().max_element();
            tests += 3;
            if z > largest {
                largest = z;
                at = format!("region {r} against {name}");
            }
        }
    }
    (largest, at, tests)
}

/// The MIS render (the relMSE test's reference, 2048 spp) against BSDF sampling alone and light
/// sampling alone (8192 spp each; neither uses an MIS weight), region mean by region mean at
/// 32 × 18 pixels, each |z| below the Šidák threshold of all the tests at 1%. Negative control:
/// the light pdf without its pick probability (`Fault::OmitPickProbability`: four lights, so the
/// light technique's density is 4× too high in the weights and the estimate) is rejected.
#[test]
fn the_mis_reference_agrees_with_each_technique_alone() {
    let scene = scene([32, 18]);
    let region_of = regions(&scene);
    let bsdf = region_means(
        &film_of(&scene, strategy(&scene, DirectLighting::None), 8192, 3),
        &region_of,
    );
    let light = region_means(
        &film_of(&scene, strategy(&scene, DirectLighting::Light), 8192, 4),
        &region_of,
    );
    let mis = region_means(&film_of(&scene, strategy(&scene, MIS), 2048, 1), &region_of);
    let (z, at, tests) = largest_z(&mis, &bsdf, &light);
    let threshold = sidak_two_sided_z_threshold(0.01, tests);
    eprintln!("MIS: largest |z| {z:.2} at {at} ({tests} tests, threshold {threshold:.2})");
    assert!(z <= threshold, "MIS: |z| {z:.2} at {at} > {threshold:.2}");
    let faulty = Strategy {
        fault: Fault::OmitPickProbability,
        ..strategy(&scene, MIS)
    };
    let control = region_means(&film_of(&scene, faulty, 2048, 1), &region_of);
    let (z, at, _) = largest_z(&control, &bsdf, &light);
    eprintln!("negative control: largest |z| {z:.2} at {at}");
    assert!(z > threshold, "the faulty light pdf passed: |z| {z:.2}");
}

/// Renders the triptych (BSDF | light | MIS, equal spp) into docs/images/veach-triptych.png and
/// prints the per-region relMSE table of docs/veach-mis.md.
#[test]
#[ignore = "writes docs/images/veach-triptych.png (about a minute)"]
fn write_the_triptych() {
    let (resolution, spp, reference_spp) = ([320, 180], 16, 512);
    let scene = scene(resolution);
    let [w, h] = resolution;
    let panels = [DirectLighting::None, DirectLighting::Light, MIS]
        .map(|direct| mean_image(&scene, direct, spp, 2));
    let gap = 4;
    let mut triptych = RgbImage::new(3 * w + 2 * gap, h);
    for (k, panel) in panels.iter().enumerate() {
        for y in 0..h {
            for x in 0..w {
                let to = (y * triptych.width + k as u32 * (w + gap) + x) as usize;
                triptych.pixels[to] = panel.pixel(x, y);
            }
        }
    }
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/images/veach-triptych.png");
    write_srgb_png(&out, &triptych, 0.0).unwrap();
    let region_of = regions(&scene);
    let reference = mean_image(&scene, MIS, reference_spp, 1);
    let e = panels.map(|p| errors(&p, &reference, &region_of));
    println!(
        "{w}×{h}, {spp} spp, reference MIS {reference_spp} spp\n{}",
        table(&e)
    );
}
