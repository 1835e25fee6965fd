//! Small in-memory scenes with analytic spheres, for the cross-crate sphere tests: a room with
//! two sphere lights (analytic, or the same spheres as lat–long triangle meshes) and the
//! furnace inside an analytic sphere.

use glam::Vec3;
use radiant_scene::load::MemoryFiles;
use radiant_scene::{Scene, load_scene_from};
use std::fmt::Write;
use std::path::Path;

/// The two lights of [`sphere_light_scene`]: (centre, radius, material).
pub const LIGHTS: [(Vec3, f32, &str); 2] = [
    (Vec3::new(-0.6, 1.2, 0.0), 0.08, "small"),
    (Vec3::new(0.7, 0.9, -0.4), 0.35, "big"),
];

const ROOM_OBJ: &str = "\
o floor
v -3 0 -3
v 3 0 -3
v 3 0 3
v -3 0 3
usemtl white
f 1 4 3 2
o wall
v -3 0 -1.5
v 3 0 -1.5
v 3 3 -1.5
v -3 3 -1.5
usemtl plate
f 5 6 7 8
";

const ROOM_MTL: &str = "\
newmtl white
Kd 0.7 0.7 0.7
newmtl plate
Kd 0.5 0.5 0.5
newmtl small
Kd 0 0 0
Ke 40 30 20
newmtl big
Kd 0 0 0
Ke 2 3 4
";

const CAMERA: &str = "\
[camera]
position = [0, 1.2, 4]
look_at = [0, 0.7, 0]
fov = 50
resolution = [24, 16]

[render]
spp = 4
max_depth = 6

[materials.plate]
type = \"rough_conductor\"
distribution = \"ggx\"
alpha = 0.05
specular_reflectance = [0.8, 0.8, 0.8]

[materials.ball]
type = \"diffuse\"
albedo = [0.5, 0.4, 0.3]
";

/// A lat–long mesh of the sphere (`segments` × `rings`), counter-clockwise seen from outside,
/// as OBJ text with object name `name` and material `material`; `first` is the OBJ index of its
/// first vertex.
pub fn sphere_obj(
    centre: Vec3,
    radius: f32,
    name: &str,
    material: &str,
    first: usize,
    (segments, rings): (usize, usize),
) -> String {
    let mut out = format!("o {name}\nusemtl {material}\n");
    for i in 0..=rings {
        let theta = core::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..segments {
            let phi = core::f32::consts::TAU * j as f32 / segments as f32;
            let n = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            let p = centre + radius * n;
            writeln!(out, "v {} {} {}", p.x, p.y, p.z).unwrap();
        }
    }
    let v = |i: usize, j: usize| first + i * segments + (j % segments);
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j));
            // Seen from outside, (a, b, c) and (a, c, d) run counter-clockwise.
            if i > 0 {
                writeln!(out, "f {a} {b} {c}").unwrap();
            }
            if i + 1 < rings {
                writeln!(out, "f {a} {c} {d}").unwrap();
            }
        }
    }
    out
}

/// The room (diffuse floor, a rough-conductor wall) with a diffuse analytic ball and the two
/// [`LIGHTS`], analytic spheres when `analytic`, else lat–long meshes of `tessellation`.
pub fn sphere_light_scene(analytic: bool, tessellation: (usize, usize)) -> Scene {
    let mut toml = format!(
        "{CAMERA}\n[[mesh]]\nfile = \"room.obj\"\n\n[[sphere]]\ncenter = [0, 0.3, 0.5]\nradius = 0.3\nmaterial = \"ball\"\n"
    );
    let mut obj = ROOM_OBJ.to_owned();
    let mut first = 9;
    for (k, (c, r, m)) in LIGHTS.iter().enumerate() {
        if analytic {
            write!(
                toml,
                "\n[[sphere]]\ncenter = [{}, {}, {}]\nradius = {r}\nmaterial = \"{m}\"\n",
                c.x, c.y, c.z
            )
            .unwrap();
        } else {
            obj += &sphere_obj(*c, *r, &format!("light{k}"), m, first, tessellation);
            first += (tessellation.1 + 1) * tessellation.0;
        }
    }
    let mut files = MemoryFiles::default();
    obj.insert_str(0, "mtllib room.mtl\n");
    files
        .insert("s/scene.toml", toml)
        .insert("s/room.obj", obj)
        .insert("s/room.mtl", ROOM_MTL);
    load_scene_from(Path::new("s/scene.toml"), &files).unwrap_or_else(|e| panic!("{e}"))
}

/// The camera inside an analytic sphere of radius 1, or (when `far`) of radius 100 at 10⁵ from
/// the origin, diffuse albedo `rho`, emitting Le = 1 on its inside (`flip_normals`): the
/// radiance everywhere is Le / (1 − ρ). (A unit sphere at 10⁵ is only 128 f32 ulps across:
/// offsets of spawned rays, γ·10⁵ ≈ 0.03, are then a few percent of its radius and the
/// furnace loses about 1% to the geometry's own rounding, as a triangle mesh would.)
pub fn sphere_furnace(rho: f32, far: bool) -> Scene {
    let (c, radius) = if far {
        (Vec3::splat(1e5), 100.0)
    } else {
        (Vec3::ZERO, 1.0)
    };
    let toml = format!(
        "[camera]\nposition = [{x}, {y}, {z}]\nlook_at = [{x}, {y}, {lz}]\nfov = 60\nresolution = [32, 32]\n\n\
         [render]\nspp = 16\nmax_depth = 1000\n\n\
         [materials.shell]\ntype = \"diffuse\"\nalbedo = [{rho}, {rho}, {rho}]\nemission = [1, 1, 1]\n\n\
         [[sphere]]\ncenter = [{x}, {y}, {z}]\nradius = {radius}\nmaterial = \"shell\"\nflip_normals = true\n",
        x = c.x,
        y = c.y,
        z = c.z,
        lz = c.z - 1.0
    );
    let mut files = MemoryFiles::default();
    files.insert("s/scene.toml", toml);
    load_scene_from(Path::new("s/scene.toml"), &files).unwrap_or_else(|e| panic!("{e}"))
}
