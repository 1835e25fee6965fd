//! The `radiant` binary, run as a user runs it: outputs, exit codes, and one-line errors.

use glam::Vec3;
use radiant_render::output::RgbImage;
use radiant_render::output::exr::{read_exr, read_film_exr, write_rgb_exr};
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
fn zero_spp_is_refused_in_one_line() {
    let out = radiant(&["render", "scene.toml", "--spp", "0", "--png", "x.png"]);
    assert_one_line_error(&out, "--spp");
}

#[test]
fn help_still_prints_in_full() {
    let out = radiant(&["render", "--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).lines().count() > 5);
}

fn cornell() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/cornell-box/scene.toml")
        .to_str()
        .unwrap()
        .to_owned()
}

fn furnace() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/furnace/scene.toml")
        .to_str()
        .unwrap()
        .to_owned()
}

/// `radiant render` of the Cornell box at `resolution` to `out` with extra arguments; asserts
/// success.
fn render_ok(resolution: &str, out: &Path, extra: &[&str]) {
    render_scene_ok(&cornell(), resolution, out, extra);
}

/// [`render_ok`] of another scene.
fn render_scene_ok(scene: &str, resolution: &str, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "render",
        scene,
        "--resolution",
        resolution,
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let result = radiant(&args);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
}

#[test]
fn a_resume_in_two_halves_is_bit_identical_to_a_straight_render() {
    let dir = tempfile::tempdir().unwrap();
    let (straight, half, resumed) = (
        dir.path().join("straight.exr"),
        dir.path().join("half.exr"),
        dir.path().join("resumed.exr"),
    );
    render_ok("24x20", &straight, &["--spp", "8", "--seed", "7"]);
    render_ok("24x20", &half, &["--spp", "4", "--seed", "7"]);
    render_ok(
        "24x20",
        &resumed,
        &["--spp", "8", "--resume", half.to_str().unwrap()],
    );
    let (a, meta_a) = read_film_exr(&straight).unwrap();
    let (b, meta_b) = read_film_exr(&resumed).unwrap();
    assert_eq!(meta_a, meta_b);
    assert_eq!(meta_b.spp, 8);
    assert_eq!(a, b);
    assert_eq!(
        std::fs::read(&straight).unwrap(),
        std::fs::read(&resumed).unwrap()
    );
    // The half render is not the whole one, so the comparison can fail.
    assert_ne!(read_film_exr(&half).unwrap().0, a);
}

/// `--resume FILE` alone continues the render the file records: its size, integrator, strategy
/// and seed (none repeated here), bit-identical to a straight render with those flags; a flag
/// that disagrees with the file is still refused.
#[test]
fn a_resume_takes_size_integrator_strategy_and_seed_from_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let (straight, half) = (dir.path().join("straight.exr"), dir.path().join("half.exr"));
    let flags = [
        "--seed",
        "7",
        "--integrator",
        "wavefront",
        "--direct",
        "light",
        "--max-depth",
        "3",
    ];
    render_ok("24x20", &straight, &[&["--spp", "8"][..], &flags].concat());
    render_ok("24x20", &half, &[&["--spp", "4"][..], &flags].concat());
    let scene = cornell();
    let resume = |extra: &[&str]| {
        let mut args = vec![
            "render",
            &scene,
            "--quiet",
            "--spp",
            "8",
            "--resume",
            half.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        radiant(&args)
    };
    assert_one_line_error(&resume(&["--resolution", "20x24"]), "half.exr");
    assert_one_line_error(&resume(&["--integrator", "loop"]), "integrator");
    assert_one_line_error(&resume(&["--max-depth", "4"]), "strategy");
    let out = resume(&[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, meta_a) = read_film_exr(&straight).unwrap();
    let (b, meta_b) = read_film_exr(&half).unwrap();
    assert_eq!((b.width(), b.height()), (24, 20));
    assert_eq!(meta_a, meta_b);
    assert_eq!(a, b);
}

#[test]
fn a_splatted_xml_render_resumes_bit_identically_and_importance_is_a_flag() {
    let xml = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/scenes/mitsuba-xml/diffuse.xml")
        .to_str()
        .unwrap()
        .to_owned();
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name);
    let seed = ["--seed", "3"];
    render_scene_ok(
        &xml,
        "20x18",
        &path("straight.exr"),
        &[&["--spp", "6"][..], &seed].concat(),
    );
    render_scene_ok(
        &xml,
        "20x18",
        &path("half.exr"),
        &[&["--spp", "3"][..], &seed].concat(),
    );
    let half = path("half.exr");
    render_scene_ok(
        &xml,
        "20x18",
        &path("resumed.exr"),
        &["--spp", "6", "--resume", half.to_str().unwrap()],
    );
    let (a, meta) = read_film_exr(&path("straight.exr")).unwrap();
    assert_eq!(read_film_exr(&path("resumed.exr")).unwrap().0, a);
    assert_eq!(
        std::fs::read(path("straight.exr")).unwrap(),
        std::fs::read(path("resumed.exr")).unwrap()
    );
    // Splatted: the weight sums are not the sample counts.
    assert!(
        a.weight_sums()
            .iter()
            .zip(a.sample_counts())
            .any(|(&w, &n)| w != f64::from(n))
    );
    render_scene_ok(
        &xml,
        "20x18",
        &path("fis.exr"),
        &[&["--spp", "6", "--reconstruction", "importance"][..], &seed].concat(),
    );
    let (b, fis_meta) = read_film_exr(&path("fis.exr")).unwrap();
    assert_ne!(b, a);
    assert_ne!(fis_meta.strategy, meta.strategy);
    // A resume across reconstructions is refused (another strategy).
    let out = radiant(&[
        "render",
        &xml,
        "--resolution",
        "20x18",
        "--quiet",
        "--spp",
        "8",
        "--reconstruction",
        "importance",
        "--resume",
        half.to_str().unwrap(),
        "--out",
        path("mixed.exr").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
}

/// Per-pixel relative squared errors (a − r)² / (r² + 0.01), averaged over channels.
fn relative_errors(test: &Path, reference: &Path) -> Vec<f64> {
    let (a, _) = read_exr(test).unwrap();
    let (r, _) = read_exr(reference).unwrap();
    a.pixels
        .iter()
        .zip(&r.pixels)
        .map(|(a, r)| {
            (0..3)
                .map(|c| {
                    let (a, r) = (f64::from(a[c]), f64::from(r[c]));
                    (a - r).powi(2) / (r * r + 1e-2)
                })
                .sum::<f64>()
                / 3.0
        })
        .collect()
}

/// Paired z statistic of mean(e_test − e_base) over pixels.
fn paired_z(test: &[f64], base: &[f64]) -> f64 {
    let d: Vec<f64> = test.iter().zip(base).map(|(t, b)| t - b).collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    mean / (var / n).sqrt()
}

#[test]
fn resumed_and_merged_renders_are_as_accurate_as_straight_ones() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name);
    // The furnace: every pixel's error is of the same kind (no light-edge outliers), so a
    // per-pixel paired test is well-behaved.
    let scene = furnace();
    let res = "64x64";
    render_scene_ok(
        &scene,
        res,
        &path("ref.exr"),
        &["--spp", "16", "--seed", "100"],
    );
    render_scene_ok(
        &scene,
        res,
        &path("straight.exr"),
        &["--spp", "16", "--seed", "1"],
    );
    render_scene_ok(
        &scene,
        res,
        &path("resumed.exr"),
        &["--spp", "8", "--seed", "2"],
    );
    let resumed = path("resumed.exr");
    render_scene_ok(
        &scene,
        res,
        &resumed,
        &["--spp", "16", "--resume", resumed.to_str().unwrap()],
    );
    render_scene_ok(&scene, res, &path("p3.exr"), &["--spp", "8", "--seed", "3"]);
    render_scene_ok(&scene, res, &path("p4.exr"), &["--spp", "8", "--seed", "4"]);
    let merged = radiant(&[
        "merge",
        path("p3.exr").to_str().unwrap(),
        path("p4.exr").to_str().unwrap(),
        "--out",
        path("merged.exr").to_str().unwrap(),
    ]);
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    assert_eq!(read_film_exr(&path("merged.exr")).unwrap().1.spp, 16);

    let reference = path("ref.exr");
    let base = relative_errors(&path("straight.exr"), &reference);
    for name in ["resumed.exr", "merged.exr"] {
        let z = paired_z(&relative_errors(&path(name), &reference), &base);
        eprintln!("{name}: z = {z}");
        assert!(z.abs() < 4.0, "{name}: z = {z}");
    }
    // Negative control: one part alone (8 spp) has ~1.5× the error, and the test sees it.
    let z = paired_z(&relative_errors(&path("p3.exr"), &reference), &base);
    eprintln!("control: z = {z}");
    assert!(z > 4.0, "8 spp against 16 spp: z = {z}");
}

#[test]
fn merging_renders_of_different_scenes_is_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    render_ok("8x8", &a, &["--spp", "2", "--seed", "1"]);
    let scene = furnace();
    let out = radiant(&[
        "render",
        &scene,
        "--resolution",
        "8x8",
        "--spp",
        "2",
        "--seed",
        "2",
        "--quiet",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let merged = dir.path().join("m.exr");
    assert_one_line_error(
        &radiant(&[
            "merge",
            a.to_str().unwrap(),
            b.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ]),
        "different scene",
    );
    assert!(!merged.exists());
}

#[test]
fn merging_a_seed_twice_is_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.exr");
    render_ok("8x8", &a, &["--spp", "2", "--seed", "1"]);
    let out = dir.path().join("m.exr");
    assert_one_line_error(
        &radiant(&[
            "merge",
            a.to_str().unwrap(),
            a.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]),
        "seed 1",
    );
}

#[test]
fn resuming_with_another_strategy_is_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.exr");
    render_ok("8x8", &a, &["--spp", "2"]);
    let scene = cornell();
    assert_one_line_error(
        &radiant(&[
            "render",
            &scene,
            "--resolution",
            "8x8",
            "--spp",
            "4",
            "--direct",
            "light",
            "--resume",
            a.to_str().unwrap(),
        ]),
        "strategy",
    );
}

/// `recursive-v0` samples uniform directions without light sampling: it refuses the flags it
/// would ignore, and its EXR records the strategy it ran, not the scene's defaults.
#[test]
fn recursive_v0_refuses_the_flags_it_ignores_and_records_what_ran() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.exr");
    let scene = cornell();
    for flags in [["--direction", "bsdf"], ["--direct", "mis-power"]] {
        let mut args = vec![
            "render",
            &scene,
            "--resolution",
            "8x8",
            "--spp",
            "1",
            "--integrator",
            "recursive-v0",
            "--out",
            a.to_str().unwrap(),
        ];
        args.extend_from_slice(&flags);
        assert_one_line_error(&radiant(&args), flags[0]);
        assert!(!a.exists(), "{flags:?} wrote {}", a.display());
    }
    render_ok("8x8", &a, &["--spp", "1", "--integrator", "recursive-v0"]);
    let (_, meta) = read_film_exr(&a).unwrap();
    assert_eq!(meta.integrator, "recursive-v0");
    assert!(
        meta.strategy.starts_with("uniform+none+"),
        "{}",
        meta.strategy
    );
    // The same flags are taken by the loop, and recorded.
    render_ok("8x8", &a, &["--spp", "1", "--direction", "bsdf"]);
    assert!(read_film_exr(&a).unwrap().1.strategy.starts_with("bsdf+"));
}

#[cfg(unix)]
fn signal(child: &std::process::Child, name: &str) {
    let status = Command::new("kill")
        .args([name, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

#[cfg(unix)]
#[test]
fn sigint_writes_the_whole_passes_done_and_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.exr");
    let scene = cornell();
    let child = Command::new(env!("CARGO_BIN_EXE_radiant"))
        .args([
            "render",
            &scene,
            "--resolution",
            "32x32",
            "--spp",
            "1000000",
            "--checkpoint",
            "0.1",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first checkpoint, so some passes are done.
    let start = std::time::Instant::now();
    while !out.exists() {
        assert!(start.elapsed().as_secs() < 60, "no checkpoint written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(200));
    signal(&child, "-INT");
    let output = child.wait_with_output().unwrap();
    assert_eq!(
        output.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (film, meta) = read_film_exr(&out).unwrap();
    assert!(meta.spp > 0 && meta.spp < 1_000_000, "spp {}", meta.spp);
    // Whole passes only: every pixel has exactly the recorded spp (no sample is rejected here).
    assert!(
        film.sample_counts()
            .iter()
            .all(|&n| u64::from(n) == meta.spp)
    );
    assert!(String::from_utf8_lossy(&output.stdout).contains("interrupted"));
}

#[cfg(unix)]
#[test]
fn sigkill_during_checkpoints_never_leaves_a_corrupt_file() {
    let dir = tempfile::tempdir().unwrap();
    let scene = cornell();
    for round in 0..6u64 {
        let out = dir.path().join(format!("x{round}.exr"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_radiant"))
            .args([
                "render",
                &scene,
                "--resolution",
                "40x40",
                "--spp",
                "1000000",
                "--checkpoint",
                "0.02",
                "--quiet",
                "--out",
            ])
            .arg(&out)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(30 + 97 * round));
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        if out.exists() {
            let (film, meta) = read_film_exr(&out)
                .unwrap_or_else(|e| panic!("round {round}: corrupt output: {e}"));
            assert!(meta.spp > 0);
            assert_eq!(film.min_samples_per_pixel() as u64, meta.spp);
        }
    }
}

#[test]
fn study_reports_errors_that_compare_reproduces_from_the_saved_images() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let scene = cornell();
    let result = radiant(&[
        "study",
        &scene,
        "--resolution",
        "16x16",
        "--time",
        "0.2",
        "--strategies",
        "mis-balance,bsdf-only",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let report = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(report.contains("rendered by this study"), "{report}");
    for png in ["convergence.png", "equal-time.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png}");
    }
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    let reference = out.join("reference.exr");
    let mut checked = 0;
    for line in csv.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 8, "{line}");
        if fields[1] != "equal-time" {
            continue;
        }
        let rmse: f64 = fields[4].parse().unwrap();
        let image = out.join(fields[7]);
        let compared = radiant(&[
            "compare",
            image.to_str().unwrap(),
            reference.to_str().unwrap(),
            "--json",
        ]);
        assert!(compared.status.success());
        let text = String::from_utf8_lossy(&compared.stdout);
        let reproduced: f64 = text
            .split("\"rmse\": ")
            .nth(1)
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            (reproduced - rmse).abs() <= 1e-6,
            "{line}: compare says {reproduced}"
        );
        assert!(rmse > 0.0);
        checked += 1;
    }
    assert_eq!(checked, 2, "{csv}");
}

#[test]
fn study_refuses_an_unknown_strategy_in_one_line() {
    let scene = cornell();
    assert_one_line_error(
        &radiant(&[
            "study",
            &scene,
            "--strategies",
            "mis-balance,magic",
            "--quiet",
        ]),
        "magic",
    );
}

#[test]
fn info_describes_the_scene() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/many-lights/scene.toml");
    let out = radiant(&["info", scene.to_str().unwrap()]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "triangles",
        "shapes",
        "lights      64",
        "largest",
        "smallest",
        "diffuse",
        "bvh",
        "memory",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
}

#[test]
fn a_closed_stdout_is_no_panic() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    write_image(&a, 64, 64, 0.5);
    write_image(&b, 64, 64, 0.25);
    let mut child = Command::new(env!("CARGO_BIN_EXE_radiant"))
        .args(["compare", a.to_str().unwrap(), b.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader quits at once, like `| head -0`
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// The Mitsuba plugin scenes the scene loader's tests use.
fn mitsuba_scene(name: &str) -> String {
    format!(
        "{}/../../tests/scenes/mitsuba-xml/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn a_mitsuba_parameter_given_with_d_reaches_the_render() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("diffuse.exr");
    let scene = mitsuba_scene("diffuse.xml");
    let run = radiant(&[
        "render",
        &scene,
        "-D",
        "spp=3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // The scene's sampler has sample_count = $spp, default 4; -D makes it 3.
    assert_eq!(read_film_exr(&out).unwrap().1.spp, 3);
}

#[test]
fn a_bad_mitsuba_parameter_is_one_line() {
    let scene = mitsuba_scene("diffuse.xml");
    assert_one_line_error(
        &radiant(&["render", &scene, "-D", "spp", "--png", "x.png"]),
        "NAME=VALUE",
    );
    let toml = format!(
        "{}/../../scenes/furnace/scene.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    assert_one_line_error(
        &radiant(&["render", &toml, "-D", "spp=4", "--png", "x.png"]),
        "only to Mitsuba",
    );
}

#[test]
fn lenient_swaps_an_unsupported_bsdf_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lenient.exr");
    let scene = mitsuba_scene("malformed/unsupported_plugin.xml");
    let strict = radiant(&["render", &scene, "--out", out.to_str().unwrap()]);
    assert_one_line_error(&strict, "pplastic");
    assert!(!out.exists());
    let lenient = radiant(&[
        "render",
        &scene,
        "--lenient",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&lenient.stderr);
    assert!(lenient.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning") && stderr.contains("pplastic"),
        "{stderr}"
    );
    assert!(out.exists());
}

#[test]
fn the_wavefront_integrator_renders_the_loops_image() {
    let dir = tempfile::tempdir().unwrap();
    let (looped, wave) = (dir.path().join("loop.exr"), dir.path().join("wave.exr"));
    render_ok("24x20", &looped, &["--spp", "4", "--integrator", "loop"]);
    render_ok("24x20", &wave, &["--spp", "4", "--integrator", "wavefront"]);
    let ((a, meta_a), (b, meta_b)) = (
        read_film_exr(&looped).unwrap(),
        read_film_exr(&wave).unwrap(),
    );
    // The two integrators draw the same numbers in the same order: the same pixels, bit for bit.
    assert_eq!(a, b);
    assert_eq!(
        (meta_a.integrator.as_str(), meta_b.integrator.as_str()),
        ("loop", "wavefront")
    );
}
