//! radiant-scene: an ECS-style scene of shapes with component columns, per-kind material
//! tables, BSDFs, area and delta lights, a pinhole camera, and the TOML + OBJ/MTL loader.
//!
//! - [`Scene`]: camera, [`TriangleMesh`], [`Shapes`], [`MaterialTable`], [`LightTable`],
//!   background and the [`Bvh`](radiant_geometry::Bvh);
//! - [`bsdf`]: the BSDFs, in the local shading frame;
//! - [`texture`]: bitmap textures (PNG, JPEG) read as Mitsuba reads them;
//! - [`load`]: the TOML + OBJ/MTL loader, documented key by key in `docs/scene-format.md`.

pub mod bsdf;
pub mod camera;
pub mod contact;
pub mod delta_light;
pub mod environment;
pub mod error;
pub mod instancing;
pub mod light;
pub mod load;
pub mod material;
pub mod mesh;
pub mod render_defaults;
pub mod scene;
pub mod shape;
pub mod sphere_light;
pub mod spheres;
pub mod texture;

pub use camera::{Camera, FovAxis};
pub use contact::Contacts;
pub use delta_light::{DeltaLight, spot_falloff};
pub use environment::{EnvironmentMap, EnvironmentSample};
pub use error::{Location, SceneError};
pub use light::{LightPoint, LightTable, emitted_towards, point_on_triangle};
pub use load::{load_scene, load_scene_from};
pub use material::{MaterialDesc, MaterialKind, MaterialRef, MaterialTable};
pub use mesh::TriangleMesh;
pub use render_defaults::RenderDefaults;
pub use scene::{Scene, SceneBuilder};
pub use shape::Shapes;
pub use spheres::SphereShapes;
