//! A first program with radiant-geometry: load an OBJ, build the BVH, trace one camera ray per
//! pixel and write the hit distances as a 16-bit greyscale PNG (near is bright, misses black).
//!
//! ```text
//! cargo run --release -p radiant-geometry --example trace_obj -- scenes/cornell-box/cornell-box.obj depth.png [WIDTH HEIGHT]
//! ```
//!
//! The camera looks at the centre of the mesh's bounding box along -z from far enough away to
//! see all of it.

use std::error::Error;
use std::fs::File;
use std::io::BufWriter;
use std::time::Instant;

use glam::{Vec3, vec3};
use radiant_geometry::{BuildPreset, Bvh, HitBatch, Ray, RayBatch};

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(obj), Some(out)) = (args.get(1), args.get(2)) else {
        return Err("usage: trace_obj MODEL.obj OUT.png [WIDTH HEIGHT]".into());
    };
    let width: u32 = args.get(3).map_or(Ok(640), |s| s.parse())?;
    let height: u32 = args.get(4).map_or(Ok(480), |s| s.parse())?;

    let (positions, indices) = load(obj)?;
    let start = Instant::now();
    let bvh = Bvh::build(&positions, &indices, BuildPreset::Medium)?;
    println!(
        "{} triangles, built in {:.1} ms, {:.1} bytes/triangle, {:?} kernel",
        indices.len(),
        start.elapsed().as_secs_f64() * 1e3,
        bvh.memory_bytes() as f64 / indices.len().max(1) as f64,
        bvh.kernel()
    );

    let rays = camera(&positions, width, height);
    let mut hits = HitBatch::default();
    let start = Instant::now();
    bvh.par_intersect_batch(&rays, &mut hits);
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "{} rays in {:.1} ms ({:.2} Mrays/s)",
        rays.len(),
        seconds * 1e3,
        rays.len() as f64 / seconds / 1e6
    );

    write_depth_png(out, width, height, &hits)?;
    println!("wrote {out}");
    Ok(())
}

/// Vertex positions and triangle indices.
type Mesh = (Vec<Vec3>, Vec<[u32; 3]>);

/// All models of the OBJ file merged into one indexed mesh.
fn load(path: &str) -> Result<Mesh, Box<dyn Error>> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _materials) = tobj::load_obj(path, &options)?;
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for model in models {
        let base = positions.len() as u32;
        let m = model.mesh;
        positions.extend(m.positions.chunks_exact(3).map(|p| vec3(p[0], p[1], p[2])));
        indices.extend(
            m.indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
    }
    Ok((positions, indices))
}

/// A pinhole camera (40° vertical field of view) framing the bounding box from +z.
fn camera(positions: &[Vec3], width: u32, height: u32) -> RayBatch {
    let lo = positions
        .iter()
        .copied()
        .fold(Vec3::splat(f32::INFINITY), Vec3::min);
    let hi = positions
        .iter()
        .copied()
        .fold(Vec3::splat(f32::NEG_INFINITY), Vec3::max);
    let centre = 0.5 * (lo + hi);
    let radius = 0.5 * (hi - lo).length();
    let tan_half = (20f32).to_radians().tan();
    let eye = centre + vec3(0.0, 0.0, radius / tan_half + radius);
    let aspect = width as f32 / height as f32;
    let mut rays = RayBatch::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let px = (2.0 * (x as f32 + 0.5) / width as f32 - 1.0) * tan_half * aspect;
            let py = (1.0 - 2.0 * (y as f32 + 0.5) / height as f32) * tan_half;
            rays.push(&Ray::new(eye, vec3(px, py, -1.0).normalize()));
        }
    }
    rays
}

/// Hit distances mapped linearly from the nearest (white) to the farthest hit (dark grey).
fn write_depth_png(
    path: &str,
    width: u32,
    height: u32,
    hits: &HitBatch,
) -> Result<(), Box<dyn Error>> {
    let depths = (0..hits.len()).filter_map(|i| hits.get(i).map(|h| h.t));
    let (near, far) = depths.fold((f32::INFINITY, 0f32), |(n, f), t| (n.min(t), f.max(t)));
    let span = (far - near).max(f32::MIN_POSITIVE);
    let mut pixels = Vec::with_capacity(2 * hits.len());
    for i in 0..hits.len() {
        let value = hits
            .get(i)
            .map_or(0, |h| (65535.0 * (1.0 - 0.8 * (h.t - near) / span)) as u16);
        pixels.extend(value.to_be_bytes());
    }
    let mut encoder = png::Encoder::new(BufWriter::new(File::create(path)?), width, height);
    encoder.set_color(png::ColorType::Grayscale);
    encoder.set_depth(png::BitDepth::Sixteen);
    encoder.write_header()?.write_image_data(&pixels)?;
    Ok(())
}
