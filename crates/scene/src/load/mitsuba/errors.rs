//! What a Mitsuba import reports besides the scene: errors for what it cannot map, and, when
//! the caller asked for a lenient load, warnings for what it substituted instead.

use super::xml::Element;
use crate::error::SceneError;

/// The warnings of one load, and whether unsupported plugins are substituted (lenient) or
/// refused.
#[derive(Debug, Default)]
pub struct Diagnostics {
    /// Substitute the nearest supported plugin instead of refusing.
    pub lenient: bool,
    /// Each substitution or approximation made, at the element it concerns.
    pub warnings: Vec<SceneError>,
}

impl Diagnostics {
    /// Something at `el` that is refused unless the load is lenient: an error when strict; when
    /// lenient a warning. Both end with what a lenient load does instead (`substitute`).
    pub fn unsupported(
        &mut self,
        el: &Element,
        problem: &str,
        substitute: &str,
    ) -> Result<(), SceneError> {
        if self.lenient {
            self.warnings
                .push(el.error(format!("{problem}; lenient: {substitute}")));
            Ok(())
        } else {
            Err(el.error(format!("{problem}; with --lenient: {substitute}")))
        }
    }

    /// An approximation made whatever the mode, at `el`.
    pub fn approximated(&mut self, el: &Element, message: impl Into<String>) {
        self.warnings.push(el.error(message));
    }
}

/// The supported plugins of each class, for messages.
pub fn supported(class: &str) -> &'static str {
    match class {
        "shape" => "obj, ply, serialized, rectangle, cube, sphere, disk, cylinder",
        "bsdf" => {
            "twosided, diffuse, conductor, roughconductor, dielectric, thindielectric, \
             roughdielectric, plastic, roughplastic, normalmap (around a reflecting BSDF), mask"
        }
        "emitter" => "area (inside a shape), constant, envmap, point, spot, directional",
        "sensor" => "perspective, thinlens, orthographic",
        "film" => "hdrfilm",
        "rfilter" => "box, tent, gaussian, mitchell, catmullrom, lanczos",
        "sampler" => "independent",
        "integrator" => "path, direct",
        _ => "none",
    }
}

/// The nearest supported plugin to the unsupported `kind` of `class`, as advice.
pub fn nearest(class: &str, kind: &str) -> &'static str {
    match (class, kind) {
        ("bsdf", "pplastic") => "`roughplastic` (unpolarised) with the same parameters",
        ("bsdf", "principled") => {
            "`roughplastic` with the base colour as diffuse_reflectance (or `roughconductor` for \
             a metallic one)"
        }
        ("bsdf", "principledthin") => "`thindielectric`",
        ("bsdf", "blendbsdf" | "bumpmap" | "coating" | "roughcoating") => {
            "the nested BSDF on its own"
        }
        ("bsdf", _) => "`diffuse`",
        ("shape", _) => "`obj` or `ply`",
        ("emitter", "skybox" | "sunsky") => "`envmap` with a rendered sky image",
        ("emitter", "projector") => "`spot`",
        ("emitter", "directionalarea") => "`directional` or a distant `area` emitter",
        ("emitter", _) => "`area`",
        ("sensor", _) => "`perspective`",
        ("film", _) => "`hdrfilm`",
        ("rfilter", _) => "`gaussian`, `tent` or `box`",
        ("sampler", _) => "`independent`",
        ("integrator", _) => "`path`",
        _ => "nothing",
    }
}
