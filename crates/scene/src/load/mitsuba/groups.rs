//! `shapegroup` and `instance` (Mitsuba 3's instancing): a group's shapes are stored once and
//! seen only through the instances that place it. As in Mitsuba 3.9.1, a group holds shapes
//! with their BSDFs but no emitters ("Instancing of emitters is not supported"), and groups do
//! not nest.

use super::errors::Diagnostics;
use super::props::{PROPERTY_TAGS, Plugin};
use super::refs::Objects;
use super::shapes::{WorldShape, shape_of};
use super::xml::Element;
use crate::error::SceneError;
use crate::load::files::FileSource;
use glam::{Affine3A, Mat4};

/// A `shapegroup`: its element and its shapes (object space).
pub struct Group<'a> {
    /// The group element.
    pub el: &'a Element,
    /// Its shapes, in document order.
    pub shapes: Vec<WorldShape<'a>>,
}

/// An `instance`: the group element it names (by `uid`) and its world-from-object transform.
pub struct Instance<'a> {
    /// The instance element.
    pub el: &'a Element,
    /// The named group's element uid.
    pub group: usize,
    /// `to_world`.
    pub to_world: Affine3A,
}

/// The shapes of `shapegroup` element `el`: every child shape, none an emitter, an analytic
/// sphere, a group or an instance; at least one.
pub fn group_of<'a>(
    el: &'a Element,
    objects: &Objects<'a>,
    files: &dyn FileSource,
    notes: &mut Diagnostics,
) -> Result<Group<'a>, SceneError> {
    let plugin = Plugin::new(el)?;
    plugin.check_names(&[], notes)?;
    let mut shapes = Vec::new();
    for child in &el.children {
        if PROPERTY_TAGS.contains(&child.tag.as_str()) {
            continue;
        }
        if child.tag != "shape" {
            return Err(plugin.error(
                child,
                format!("a <{}> in a shape group (it holds shapes only)", child.tag),
            ));
        }
        match child.attr("type") {
            Some(kind @ ("shapegroup" | "instance")) => {
                return Err(plugin.error(
                    child,
                    format!(
                        "a `{kind}` inside a shape group: groups do not nest (as in Mitsuba 3); \
                         move it to the top level"
                    ),
                ));
            }
            Some("sphere") => {
                return Err(plugin.error(
                    child,
                    "an analytic `sphere` in a shape group is not supported; use a mesh sphere \
                     (`obj` or `ply`)",
                ));
            }
            _ => {}
        }
        let shape = shape_of(child, objects, files, notes)?;
        if shape.emission.is_some() {
            return Err(plugin.error(
                child,
                format!(
                    "shape `{}` is an emitter: instancing of emitters is not supported (as in \
                     Mitsuba 3.9.1); place the emitter outside the group",
                    shape.name
                ),
            ));
        }
        shapes.push(shape);
    }
    if shapes.is_empty() {
        return Err(plugin.error(el, "the shape group is empty (give it at least one shape)"));
    }
    Ok(Group { el, shapes })
}

/// The `instance` element `el`: one `<ref>` (or nested element) naming a `shapegroup`, and
/// `to_world`.
pub fn instance_of<'a>(
    el: &'a Element,
    objects: &Objects<'a>,
    notes: &mut Diagnostics,
) -> Result<Instance<'a>, SceneError> {
    let plugin = Plugin::new(el)?;
    plugin.check_names(&["to_world"], notes)?;
    let mut group = None;
    for child in &el.children {
        if PROPERTY_TAGS.contains(&child.tag.as_str()) {
            continue;
        }
        if group.is_some() {
            return Err(plugin.error(child, "names more than one shape group"));
        }
        let target = objects.resolve(child, "shape")?;
        if target.attr("type") != Some("shapegroup") {
            return Err(plugin.error(
                child,
                format!(
                    "<ref id=\"{}\"> names a shape `{}` (line {}), but an instance needs a \
                     `shapegroup`",
                    child.attr("id").unwrap_or("?"),
                    target.attr("type").unwrap_or("?"),
                    target.line
                ),
            ));
        }
        if !std::ptr::eq(child, target) {
            group = Some(target.uid);
        } else {
            return Err(plugin.error(
                child,
                "a shape group nested in an instance is not supported; define the \
                 `shapegroup` at the top level with an id and refer to it with <ref id=\"...\"/>",
            ));
        }
    }
    let group = group.ok_or_else(|| {
        plugin.error(
            el,
            "names no shape group; add <ref id=\"...\"/> naming a `shapegroup`",
        )
    })?;
    let m = plugin.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
    let to_world = Affine3A::from_mat4(m);
    if !to_world.is_finite() || to_world.matrix3.determinant() == 0.0 {
        let at = plugin.property("to_world").unwrap_or(el);
        return Err(plugin.error(at, "`to_world` is not invertible"));
    }
    Ok(Instance {
        el,
        group,
        to_world,
    })
}
