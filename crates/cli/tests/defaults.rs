//! The integrator a render takes when the user names none: the wavefront (the fastest; the same
//! image as the loop), and, on a resume, the file's.

use radiant_render::output::exr::read_film_exr;
use std::path::Path;
use std::process::{Command, Output};

fn cornell() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/cornell-box/scene.toml")
        .display()
        .to_string()
}

fn render(out: &Path, extra: &[&str]) -> Output {
    let scene = cornell();
    let mut args = vec![
        "render",
        scene.as_str(),
        "--resolution",
        "20x16",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    Command::new(env!("CARGO_BIN_EXE_radiant"))
        .args(&args)
        .output()
        .expect("the binary runs")
}

fn render_ok(out: &Path, extra: &[&str]) -> String {
    let result = render(out, extra);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    read_film_exr(out).unwrap().1.integrator
}

#[test]
fn without_integrator_a_render_takes_the_wavefront() {
    let dir = tempfile::tempdir().unwrap();
    let (default, looped) = (dir.path().join("d.exr"), dir.path().join("l.exr"));
    assert_eq!(render_ok(&default, &["--spp", "2"]), "wavefront");
    // Naming one still takes it (so the assertion above can fail).
    assert_eq!(
        render_ok(&looped, &["--spp", "2", "--integrator", "loop"]),
        "loop"
    );
    assert_eq!(
        read_film_exr(&default).unwrap().0,
        read_film_exr(&looped).unwrap().0
    );
}

#[test]
fn a_resume_without_integrator_continues_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let (part, straight) = (dir.path().join("part.exr"), dir.path().join("full.exr"));
    render_ok(&part, &["--spp", "2", "--integrator", "loop"]);
    let resumed = render(&part, &["--spp", "5", "--resume", part.to_str().unwrap()]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let (film, meta) = read_film_exr(&part).unwrap();
    assert_eq!((meta.integrator.as_str(), meta.spp), ("loop", 5));
    render_ok(&straight, &["--spp", "5", "--integrator", "loop"]);
    assert_eq!(film, read_film_exr(&straight).unwrap().0);
    // Naming another integrator on the resume is still refused, naming both.
    let other = render(
        &part,
        &[
            "--spp",
            "6",
            "--integrator",
            "wavefront",
            "--resume",
            part.to_str().unwrap(),
        ],
    );
    let stderr = String::from_utf8_lossy(&other.stderr);
    assert!(!other.status.success(), "{stderr}");
    assert!(
        stderr.contains("integrator loop") && stderr.contains("wavefront"),
        "{stderr}"
    );
}
