//! `radiant info SCENE`: what a scene holds and what its BVH costs.

use clap::Args;
use radiant_geometry::{BuildPreset, Bvh};
use radiant_scene::material::MaterialKind;
use std::time::Instant;

/// Arguments of `radiant info`.
#[derive(Args)]
pub struct InfoArgs {
    #[command(flatten)]
    scene: crate::scene_args::SceneArgs,
}

/// Run `radiant info`; the error is one line for stderr.
pub fn run(args: &InfoArgs) -> Result<(), String> {
    let start = Instant::now();
    let scene = args.scene.load()?;
    let load_seconds = start.elapsed().as_secs_f64();
    // The loader builds the BVH inside; build it again alone to time it.
    let start = Instant::now();
    let bvh = Bvh::build(
        &scene.mesh.positions,
        &scene.mesh.indices,
        BuildPreset::Medium,
    )
    .map_err(|e| e.to_string())?;
    let build_seconds = start.elapsed().as_secs_f64();
    let [w, h] = scene.camera.resolution;
    println!("scene       {}", args.scene.path.display());
    println!("camera      {w}×{h}");
    println!("triangles   {}", scene.mesh.triangle_count());
    println!("shapes      {}", scene.shapes.len());
    let power: Vec<f64> = scene.lights.power.iter().map(|&p| f64::from(p)).collect();
    let total: f64 = power.iter().sum();
    if power.is_empty() {
        println!("lights      0");
    } else {
        let share = |p: f64| if total > 0.0 { 100.0 * p / total } else { 0.0 };
        let max = power.iter().copied().fold(f64::MIN, f64::max);
        let min = power.iter().copied().fold(f64::MAX, f64::min);
        println!(
            "lights      {} (total power {total:.4} W, largest {:.1}%, smallest {:.3}%)",
            power.len(),
            share(max),
            share(min)
        );
    }
    let kinds: Vec<String> = MaterialKind::ALL
        .iter()
        .map(|&k| format!("{} {}", scene.materials.count(k), k.name()))
        .collect();
    println!(
        "materials   {} ({})",
        scene.materials.names.len(),
        kinds.join(", ")
    );
    println!(
        "bvh         {} nodes, depth {}, built in {:.2} ms",
        bvh.node_count(),
        bvh.depth(),
        build_seconds * 1e3
    );
    let mesh_bytes = scene.mesh.positions.len() * 12
        + scene.mesh.normals.len() * 12
        + scene.mesh.indices.len() * 12
        + scene.mesh.shape.len() * 4;
    println!(
        "memory      BVH {:.2} MiB, mesh {:.2} MiB",
        bvh.memory_bytes() as f64 / (1 << 20) as f64,
        mesh_bytes as f64 / (1 << 20) as f64
    );
    println!("loaded in   {:.2} ms", load_seconds * 1e3);
    Ok(())
}
