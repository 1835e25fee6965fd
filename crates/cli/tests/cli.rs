//! The `radiant` binary, run as a user runs it: outputs, exit codes, and one-line errors.

use glam::Vec3;
use radiant_render::output::RgbImage;
use radiant_render::output::exr::write_rgb_exr;
use std::path::Path;
use std::process::{Command, Output};

fn radiant(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_radiant"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn write_image(path: &Path, width: u32, height: u32, value: f32) {
    let image = RgbImage {
        width,
        height,
        pixels: vec![Vec3::splat(value); (width * height) as usize],
    };
    write_rgb_exr(path, &image, None).unwrap();
}

/// A failure is one readable line on stderr, a non-zero exit, and no panic or backtrace.
fn assert_one_line_error(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(needle) && !stderr.contains("panicked"),
        "{stderr}"
    );
}

#[test]
fn compare_reports_the_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    write_image(&a, 4, 3, 0.5);
    write_image(&b, 4, 3, 0.25);
    let out = radiant(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    // (0.5 − 0.25)² / (0.25² + 0.01) = 0.0625 / 0.0725.
    let expected = 0.0625f64 / 0.0725;
    let rel_mse: f64 = text
        .split("\"rel_mse\": ")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((rel_mse - expected).abs() < 1e-6, "{text}");
    assert!(text.contains("\"rmse\": 2.5e-1"), "{text}");
}

#[test]
fn compare_refuses_images_of_different_sizes() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    write_image(&a, 4, 3, 0.5);
    write_image(&b, 3, 4, 0.5);
    assert_one_line_error(
        &radiant(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]),
        "differ in size",
    );
}

#[test]
fn a_missing_scene_is_one_line() {
    assert_one_line_error(
        &radiant(&["render", "no/such/scene.toml", "--png", "x.png"]),
        "no/such/scene.toml",
    );
}

#[test]
fn an_unwritable_output_is_one_line() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/furnace/scene.toml");
    let out = radiant(&[
        "render",
        scene.to_str().unwrap(),
        "--spp",
        "1",
        "--png",
        "/no/such/dir/x.png",
    ]);
    assert_one_line_error(&out, "/no/such/dir");
}

#[test]
fn render_writes_a_png_and_an_exr() {
    let dir = tempfile::tempdir().unwrap();
    let (png, exr) = (dir.path().join("f.png"), dir.path().join("f.exr"));
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/furnace/scene.toml");
    let out = radiant(&[
        "render",
        scene.to_str().unwrap(),
        "--spp",
        "2",
        "--png",
        png.to_str().unwrap(),
        "--out",
        exr.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("2 spp"));
    assert!(
        std::fs::metadata(&png).unwrap().len() > 0 && std::fs::metadata(&exr).unwrap().len() > 0
    );
}

#[test]
fn a_bad_flag_value_is_one_line() {
    let out = radiant(&["render", "scene.toml", "--spp", "many", "--png", "x.png"]);
    assert_one_line_error(&out, "--spp");
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn help_still_prints_in_full() {
    let out = radiant(&["render", "--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).lines().count() > 5);
}
