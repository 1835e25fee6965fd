//! Shading: the local frame at a hit, BSDF dispatch by material kind, direction sampling
//! strategies, guided direction sampling, and light sampling (next-event estimation) with MIS.

pub mod bsdf_dispatch;
pub mod contact;
pub mod continuation;
pub mod direction;
pub mod guided;
pub mod hidden;
pub mod hit_material;
pub mod instance_surface;
pub mod light_sampling;
pub mod mask;
pub mod normal_map;
pub mod sphere_surface;
pub mod surface;
pub mod triangle_facts;
pub mod triangle_table;
