//! Radiant against an external reference: Mitsuba 3.9.1's converged render of Bitterli's Cornell
//! box (../shared/references/cornell-box/mitsuba-256.exr, 16384 spp), reproduced by
//! tests/scenes/mitsuba-cornell/scene.toml.
//!
//! - relMSE to the reference falls as 1/spp from 16 to 1024 spp: the log–log slope of a
//!   least-squares fit lies in [−1.15, −0.85]. A biased renderer plateaus and fails this.
//! - The image mean is within 1% of the reference mean.
//!
//! - A negative control on the same renders: the images scaled by 1.03 (a 3% bias) plateau and
//!   their slope leaves the band.
//!
//! The slope is measured at the reference's own 256 × 256 with its tent filter of radius one
//! pixel. (A first version rendered 128 × 128 against the reference box-filtered 2 × 2: the
//! filters then differ, a tent of two reference pixels against tent ⊛ box, and relMSE
//! plateaued at 4.5e-3 around the light's edges, slope −0.44, while the means agreed.)
//! The mean test below renders 128 × 128 against the 2 × 2 box-filtered reference, which has the
//! same mean.

use radiant_render::compare::compare_images;
use radiant_render::output::RgbImage;
use radiant_render::output::exr::read_exr;
use radiant_render::strategy::SamplerKind;
use radiant_render::{RenderSettings, Strategy, render};
use radiant_scene::load_scene;
use radiant_tests::films::film_of;
use std::path::Path;

/// Mitsuba's 256 × 256 reference.
fn reference_full_size() -> RgbImage {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/references/cornell-box/mitsuba-256.exr");
    read_exr(&path).unwrap_or_else(|e| panic!("{e}")).0
}

/// The reference box-filtered 2 × 2 (for the image mean, which filtering does not change).
fn reference_half_size() -> RgbImage {
    let full = reference_full_size();
    let (w, h) = (full.width / 2, full.height / 2);
    let mut half = RgbImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let at =
                |dx: u32, dy: u32| full.pixels[((2 * y + dy) * full.width + 2 * x + dx) as usize];
            half.pixels[(y * w + x) as usize] = 0.25 * (at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1));
        }
    }
    half
}

/// A render's errors against the reference: relMSE, the relMSE of the same image scaled by
/// 1.03 (the negative control: a renderer with a 3% bias plateaus), and the image mean's
/// ratio to the reference's.
struct Errors {
    rel_mse: f64,
    biased_rel_mse: f64,
    mean_ratio: f64,
}

/// [`Errors`] of `scene` rendered with `strategy` at `spp` and `seed`.
fn errors(
    scene: &radiant_scene::Scene,
    strategy: Strategy,
    spp: u32,
    seed: u64,
    reference: &RgbImage,
) -> Errors {
    let image = film_of(scene, strategy, spp, seed).mean_image();
    let c = compare_images(&image, reference).unwrap();
    let mut biased = image.clone();
    biased.pixels.iter_mut().for_each(|p| *p *= 1.03);
    let b = compare_images(&biased, reference).unwrap();
    Errors {
        rel_mse: c.rel_mse,
        biased_rel_mse: b.rel_mse,
        mean_ratio: c.test_mean.element_sum() / c.reference_mean.element_sum(),
    }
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
fn converges_to_mitsuba_at_the_rate_of_an_unbiased_estimator() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-cornell/scene.toml");
    let scene = load_scene(path).unwrap_or_else(|e| panic!("{e}"));
    let reference = reference_full_size();
    // Independent numbers: the estimator whose error falls exactly as 1/spp (the Sobol
    // sampler has its own test below).
    let strategy = Strategy {
        sampler: SamplerKind::Independent,
        ..Strategy::from_scene(&scene.render)
    };
    let (mut points, mut biased_points) = (Vec::new(), Vec::new());
    let mut last_mean = 0.0f64;
    for (i, spp) in [16u32, 64, 256, 1024].into_iter().enumerate() {
        let e = errors(&scene, strategy, spp, 100 + i as u64, &reference);
        println!(
            "{spp:5} spp: relMSE {:.3e} (biased control {:.3e})",
            e.rel_mse, e.biased_rel_mse
        );
        points.push((spp as f64, e.rel_mse));
        biased_points.push((spp as f64, e.biased_rel_mse));
        last_mean = e.mean_ratio;
    }
    let slope = log_log_slope(&points);
    let biased_slope = log_log_slope(&biased_points);
    println!("slope {slope:.3}, biased control slope {biased_slope:.3}");
    assert!(
        (-1.15..=-0.85).contains(&slope),
        "slope {slope:.3}: {points:?}"
    );
    assert!(
        (last_mean - 1.0).abs() < 0.01,
        "image mean ratio {last_mean:.4} at 1024 spp"
    );
    // The negative control must fail the same slope test.
    assert!(
        !(-1.15..=-0.85).contains(&biased_slope),
        "the 3% biased control kept slope {biased_slope:.3}: {biased_points:?}"
    );
}

#[test]
fn image_mean_matches_mitsuba_within_one_percent() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-cornell/scene.toml");
    let mut scene = load_scene(path).unwrap_or_else(|e| panic!("{e}"));
    scene.camera = scene.camera.with_resolution([128, 128]).unwrap();
    let strategy = Strategy::from_scene(&scene.render);
    let settings = RenderSettings {
        strategy,
        spp: 128,
        seed: 7,
        ..RenderSettings::default()
    };
    let film = render(&scene, &settings).unwrap();
    let c = compare_images(&film.mean_image(), &reference_half_size()).unwrap();
    let ratio = c.test_mean.element_sum() / c.reference_mean.element_sum();
    assert!((ratio - 1.0).abs() < 0.01, "image mean ratio {ratio:.4}");
    // And per channel, so a colour error cannot hide in the sum.
    for ch in 0..3 {
        let r = c.test_mean[ch] / c.reference_mean[ch];
        assert!((r - 1.0).abs() < 0.01, "channel {ch}: ratio {r:.4}");
    }
}

/// The Sobol sampler (Owen-scrambled, padded per request) against the same reference: it is
/// unbiased (relMSE falls at least as fast as 1/spp from 16 to 256 spp, the image mean within
/// 1%, and a 3%-biased copy plateaus out of the band) and it leaves less error per sample than
/// independent numbers at 64 spp (at most 0.8 of theirs; measured 0.65 at 256², 64 spp).
#[test]
fn sobol_converges_to_mitsuba_with_less_error_per_sample() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-cornell/scene.toml");
    let scene = load_scene(path).unwrap_or_else(|e| panic!("{e}"));
    let reference = reference_full_size();
    let base = Strategy::from_scene(&scene.render);
    let with = |sampler: SamplerKind| Strategy { sampler, ..base };
    let (mut points, mut biased_points) = (Vec::new(), Vec::new());
    let mut sobol_64 = 0.0;
    for (i, spp) in [16u32, 64, 256].into_iter().enumerate() {
        let e = errors(
            &scene,
            with(SamplerKind::Sobol),
            spp,
            200 + i as u64,
            &reference,
        );
        println!(
            "sobol {spp:4} spp: relMSE {:.3e} (biased control {:.3e}), mean ratio {:.4}",
            e.rel_mse, e.biased_rel_mse, e.mean_ratio
        );
        assert!(
            (e.mean_ratio - 1.0).abs() < 0.01,
            "image mean ratio {:.4} at {spp} spp",
            e.mean_ratio
        );
        points.push((spp as f64, e.rel_mse));
        biased_points.push((spp as f64, e.biased_rel_mse));
        if spp == 64 {
            sobol_64 = e.rel_mse;
        }
    }
    let (slope, biased_slope) = (log_log_slope(&points), log_log_slope(&biased_points));
    println!("sobol slope {slope:.3}, biased control slope {biased_slope:.3}");
    assert!(
        (-1.4..=-0.9).contains(&slope),
        "slope {slope:.3}: {points:?}"
    );
    assert!(
        !(-1.4..=-0.9).contains(&biased_slope),
        "the 3% biased control kept slope {biased_slope:.3}: {biased_points:?}"
    );
    let independent_64 =
        errors(&scene, with(SamplerKind::Independent), 64, 201, &reference).rel_mse;
    let ratio = sobol_64 / independent_64;
    println!(
        "relMSE at 64 spp: sobol {sobol_64:.3e}, independent {independent_64:.3e}, ratio {ratio:.3}"
    );
    assert!(
        ratio < 0.8,
        "Sobol / independent relMSE at 64 spp = {ratio:.3}"
    );
}
