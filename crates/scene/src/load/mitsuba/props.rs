//! A plugin element's parameters (`<float name=...>`, `<rgb name=...>`, ...), read by name and
//! type, with every malformed value reported at its own line.

use super::errors::Diagnostics;
use super::transform::matrix_of;
pub use super::values::{parse_f32, parse_list, xyz};
use super::xml::Element;
use crate::error::SceneError;
use glam::{Mat4, Vec3};

/// Tags that hold a value rather than an object.
pub const PROPERTY_TAGS: [&str; 9] = [
    "integer",
    "float",
    "boolean",
    "string",
    "rgb",
    "spectrum",
    "point",
    "vector",
    "transform",
];

/// One plugin element: `<CLASS type="KIND" ...>`.
#[derive(Clone, Copy)]
pub struct Plugin<'a> {
    /// The element.
    pub el: &'a Element,
    /// Its type attribute.
    pub kind: &'a str,
}

impl<'a> Plugin<'a> {
    /// The plugin of `el`, which must have a `type`.
    pub fn new(el: &'a Element) -> Result<Self, SceneError> {
        let kind = el.required("type", "the plugin")?;
        Ok(Self { el, kind })
    }

    /// `shape "obj"`, for messages.
    pub fn label(&self) -> String {
        format!("{} `{}`", self.el.tag, self.kind)
    }

    /// An error at `el` (this element or one of its children) about this plugin.
    pub fn error(&self, el: &Element, message: impl AsRef<str>) -> SceneError {
        el.error(format!("{}: {}", self.label(), message.as_ref()))
    }

    /// The property child called `name`.
    pub fn property(&self, name: &str) -> Option<&'a Element> {
        self.el
            .children
            .iter()
            .find(|c| PROPERTY_TAGS.contains(&c.tag.as_str()) && c.attr("name") == Some(name))
    }

    /// The `value` attribute of property `el`.
    fn value(&self, el: &'a Element) -> Result<&'a str, SceneError> {
        el.attr("value").ok_or_else(|| {
            self.error(
                el,
                format!("<{}> `{}` needs a `value`", el.tag, name_of(el)),
            )
        })
    }

    fn expect_tag(&self, el: &Element, tags: &[&str], what: &str) -> Result<(), SceneError> {
        if tags.contains(&el.tag.as_str()) {
            Ok(())
        } else {
            Err(self.error(
                el,
                format!("`{}` must be {what}, given as <{}>", name_of(el), el.tag),
            ))
        }
    }

    /// A number (`<float>` or `<integer>`).
    pub fn float(&self, name: &str) -> Result<Option<f32>, SceneError> {
        let Some(el) = self.property(name) else {
            return Ok(None);
        };
        self.expect_tag(el, &["float", "integer"], "a number (<float>)")?;
        let v = self.value(el)?;
        parse_f32(v)
            .map(Some)
            .map_err(|m| self.error(el, format!("`{name}`: {m}")))
    }

    /// An `<integer>`.
    pub fn integer(&self, name: &str) -> Result<Option<i64>, SceneError> {
        let Some(el) = self.property(name) else {
            return Ok(None);
        };
        self.expect_tag(el, &["integer"], "an <integer>")?;
        let v = self.value(el)?;
        v.trim()
            .parse::<i64>()
            .map(Some)
            .map_err(|_| self.error(el, format!("`{name}`: `{v}` is not a whole number")))
    }

    /// A `<boolean>`.
    pub fn boolean(&self, name: &str) -> Result<Option<bool>, SceneError> {
        let Some(el) = self.property(name) else {
            return Ok(None);
        };
        self.expect_tag(el, &["boolean"], "a <boolean>")?;
        match self.value(el)?.trim() {
            "true" => Ok(Some(true)),
            "false" => Ok(Some(false)),
            v => Err(self.error(el, format!("`{name}`: `{v}` is not true or false"))),
        }
    }

    /// A `<string>`.
    pub fn string(&self, name: &str) -> Result<Option<&'a str>, SceneError> {
        let Some(el) = self.property(name) else {
            return Ok(None);
        };
        self.expect_tag(el, &["string"], "a <string>")?;
        self.value(el).map(Some)
    }

    /// A colour: `<rgb>` (one or three numbers), `<spectrum>` with one constant value, or a
    /// `<float>` (grey). A texture in its place is refused by the caller's check of nested
    /// objects ([`Plugin::texture`]).
    pub fn color(&self, name: &str) -> Result<Option<Vec3>, SceneError> {
        let Some(el) = self.property(name) else {
            return Ok(None);
        };
        self.expect_tag(
            el,
            &["rgb", "spectrum", "float", "integer"],
            "a colour (<rgb>, <spectrum> or <float>)",
        )?;
        if el.tag == "spectrum" && el.attr("value").is_none() {
            return Err(self.error(
                el,
                format!("`{name}`: spectra from files are not supported; give an <rgb> instead"),
            ));
        }
        let v = self.value(el)?;
        if el.tag == "spectrum" && v.contains(':') {
            return Err(self.error(
                el,
                format!(
                    "`{name}`: sampled spectra (wavelength:value pairs) are not supported; \
                     give an <rgb> (or a single constant value)"
                ),
            ));
        }
        let numbers = parse_list(v).map_err(|m| self.error(el, format!("`{name}`: {m}")))?;
        match (el.tag.as_str(), numbers.as_slice()) {
            (_, [g]) => Ok(Some(Vec3::splat(*g))),
            ("rgb", [r, g, b]) => Ok(Some(Vec3::new(*r, *g, *b))),
            (tag, n) => Err(self.error(
                el,
                format!(
                    "`{name}`: <{tag}> needs {}, got {} numbers",
                    if tag == "rgb" {
                        "1 or 3 numbers"
                    } else {
                        "1 number"
                    },
                    n.len()
                ),
            )),
        }
    }

    /// A `<point>` or `<vector>`: `x`, `y`, `z` attributes (missing ones 0) or `value="x y z"`.
    pub fn vector3(&self, name: &str) -> Result<Option<Vec3>, SceneError> {
        let Some(el) = self.property(name) else {
            return Ok(None);
        };
        self.expect_tag(el, &["point", "vector"], "a <point>")?;
        xyz(el, None)
            .map(Some)
            .map_err(|m| self.error(el, format!("`{name}`: {m}")))
    }

    /// A `<transform>`.
    pub fn transform(&self, name: &str) -> Result<Option<Mat4>, SceneError> {
        let Some(el) = self.property(name) else {
            return Ok(None);
        };
        self.expect_tag(el, &["transform"], "a <transform>")?;
        matrix_of(el).map(Some)
    }

    /// A texture in place of parameter `name` (`<texture name=...>` or `<ref name=...>` to
    /// one), which this importer does not support there (only a diffuse `reflectance` may be
    /// one): an error, or when lenient a warning and
    /// `Ok(true)` so the caller substitutes.
    pub fn texture(
        &self,
        name: &str,
        notes: &mut Diagnostics,
        substitute: &str,
    ) -> Result<bool, SceneError> {
        let Some(el) = self
            .el
            .children
            .iter()
            .find(|c| (c.tag == "texture" || c.tag == "ref") && c.attr("name") == Some(name))
        else {
            return Ok(false);
        };
        let kind = el.attr("type").unwrap_or("by reference");
        notes.unsupported(
            el,
            &format!(
                "{}: `{name}` is a texture ({kind}); textures are supported only as a \
                 diffuse `reflectance` (nearest: an <rgb name=\"{name}\"> with the texture's \
                 mean colour)",
                self.label()
            ),
            substitute,
        )?;
        Ok(true)
    }

    /// Refuse property names outside `known`, and repeated names (a typo would otherwise be
    /// ignored silently). Lenient loads warn instead.
    pub fn check_names(&self, known: &[&str], notes: &mut Diagnostics) -> Result<(), SceneError> {
        let props = self
            .el
            .children
            .iter()
            .filter(|c| PROPERTY_TAGS.contains(&c.tag.as_str()));
        for (i, el) in props.clone().enumerate() {
            let name = el.required("name", &format!("a parameter of {}", self.label()))?;
            if props.clone().take(i).any(|p| p.attr("name") == Some(name)) {
                return Err(self.error(el, format!("`{name}` is given twice")));
            }
            if !known.contains(&name) {
                let problem = format!(
                    "{}: `{name}` is not a parameter it supports (supported: {})",
                    self.label(),
                    if known.is_empty() {
                        "none".to_owned()
                    } else {
                        known.join(", ")
                    }
                );
                notes.unsupported(el, &problem, "ignored")?;
            }
        }
        Ok(())
    }

    /// The nested object children with tag `tag` (`bsdf`, `emitter`, ...), `<ref>`s included
    /// when `tag` is given as their resolved class by the caller.
    pub fn children(&self, tag: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.el.children.iter().filter(move |c| c.tag == tag)
    }
}

/// The `name` attribute of `el`, or `?`.
pub fn name_of(el: &Element) -> &str {
    el.attr("name").unwrap_or("?")
}
