//! The `path` integrator's `max_depth`, `rr_depth` and `hide_emitters` as render defaults.
//! Radiant's max_depth counts path segments as Mitsuba does, and `rr_depth` is where its
//! throughput roulette starts. The `direct` integrator is the path integrator at depth 2:
//! emission seen directly plus one bounce of light, by MIS of light and BSDF samples, or by
//! the one technique its sample counts leave.

use super::errors::{Diagnostics, nearest, supported};
use super::props::Plugin;
use super::xml::Element;
use crate::error::SceneError;
use crate::render_defaults::DirectLighting;

/// The segment limit used for Mitsuba's `max_depth = -1` (no limit): roulette ends paths long
/// before it in any scene whose albedo is below one.
pub const UNLIMITED_DEPTH: u32 = 1024;

/// Mitsuba's default `rr_depth`.
pub const DEFAULT_RR_DEPTH: u32 = 5;

/// A path integrator's depth settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathSettings {
    /// Maximum path segments.
    pub max_depth: u32,
    /// Depth at which Russian roulette starts.
    pub rr_depth: u32,
    /// Mitsuba's `hide_emitters`: camera rays pass through emitters and see no background.
    pub hide_emitters: bool,
    /// The direct-lighting technique the integrator implies (`direct` with a sample count of
    /// 0), or `None` for Radiant's default.
    pub direct: Option<DirectLighting>,
}

impl Default for PathSettings {
    /// Mitsuba's defaults: no depth limit, roulette from depth 5.
    fn default() -> Self {
        Self {
            max_depth: UNLIMITED_DEPTH,
            rr_depth: DEFAULT_RR_DEPTH,
            hide_emitters: false,
            direct: None,
        }
    }
}

/// The settings of the `<integrator>` element `el`.
pub fn integrator_of(el: &Element, notes: &mut Diagnostics) -> Result<PathSettings, SceneError> {
    let plugin = Plugin::new(el)?;
    if plugin.kind == "direct" {
        return direct_of(plugin, el, notes);
    }
    if plugin.kind == "path" {
        plugin.check_names(&["max_depth", "rr_depth", "hide_emitters"], notes)?;
    } else {
        notes.unsupported(
            el,
            &format!(
                "integrator `{}` is not supported (supported: {}; nearest: {})",
                plugin.kind,
                supported("integrator"),
                nearest("integrator", plugin.kind)
            ),
            "`path` with its max_depth and rr_depth instead",
        )?;
    }
    let hide_emitters = plugin.boolean("hide_emitters")?.unwrap_or(false);
    let depth = |name: &str| -> Result<Option<i64>, SceneError> { plugin.integer(name) };
    let max_depth = match depth("max_depth")? {
        None | Some(-1) => UNLIMITED_DEPTH,
        Some(d) if d >= 1 => u32::try_from(d)
            .unwrap_or(UNLIMITED_DEPTH)
            .min(UNLIMITED_DEPTH),
        Some(d) => {
            return Err(plugin.error(
                plugin.property("max_depth").unwrap_or(el),
                format!("`max_depth` must be -1 (no limit) or at least 1, got {d}"),
            ));
        }
    };
    let rr_depth = match depth("rr_depth")? {
        None => DEFAULT_RR_DEPTH,
        Some(d) if d >= 1 => u32::try_from(d).unwrap_or(u32::MAX),
        Some(d) => {
            return Err(plugin.error(
                plugin.property("rr_depth").unwrap_or(el),
                format!("`rr_depth` must be at least 1, got {d}"),
            ));
        }
    };
    Ok(PathSettings {
        max_depth,
        rr_depth,
        hide_emitters,
        direct: None,
    })
}

/// Mitsuba's `direct` (`shading_samples`, `emitter_samples` and `bsdf_samples`, each default
/// the first's, 1; `hide_emitters`): depth 2 with MIS, light samples alone where
/// `bsdf_samples` is 0, BSDF samples alone where `emitter_samples` is 0, and emitters seen
/// directly alone where both are. Radiant takes one sample of each technique per camera
/// sample: the same expected image for any positive counts (noted when they are not 1).
fn direct_of(
    plugin: Plugin,
    el: &Element,
    notes: &mut Diagnostics,
) -> Result<PathSettings, SceneError> {
    plugin.check_names(
        &[
            "shading_samples",
            "emitter_samples",
            "bsdf_samples",
            "hide_emitters",
        ],
        notes,
    )?;
    let count = |name: &str, default: i64| -> Result<i64, SceneError> {
        match plugin.integer(name)? {
            None => Ok(default),
            Some(n) if n >= 0 => Ok(n),
            Some(n) => Err(plugin.error(
                plugin.property(name).unwrap_or(el),
                format!("`{name}` must be 0 or more, got {n}"),
            )),
        }
    };
    let shading = count("shading_samples", 1)?;
    let (emitter, bsdf) = (
        count("emitter_samples", shading)?,
        count("bsdf_samples", shading)?,
    );
    if (emitter > 1) || (bsdf > 1) {
        notes.approximated(
            el,
            format!(
                "integrator `direct` with {emitter} emitter and {bsdf} BSDF samples: one of each \
                 per camera sample (the same expected image, more camera samples for the noise)"
            ),
        );
    }
    if emitter > 0 && bsdf == 0 {
        notes.approximated(
            el,
            "integrator `direct` with bsdf_samples 0: light samples alone, but Radiant still \
             follows delta BSDFs (mirrors and glass show the lights they reflect, which \
             Mitsuba leaves black)",
        );
    }
    let (max_depth, direct) = match (emitter > 0, bsdf > 0) {
        (true, true) => (2, DirectLighting::MisBalance),
        (true, false) => (2, DirectLighting::Light),
        (false, true) => (2, DirectLighting::None),
        (false, false) => (1, DirectLighting::None),
    };
    Ok(PathSettings {
        max_depth,
        rr_depth: DEFAULT_RR_DEPTH,
        hide_emitters: plugin.boolean("hide_emitters")?.unwrap_or(false),
        direct: Some(direct),
    })
}
