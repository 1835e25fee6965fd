//! The `path` integrator's `max_depth`, `rr_depth` and `hide_emitters` as render defaults.
//! Radiant's max_depth counts path segments as Mitsuba does, and `rr_depth` is where its
//! throughput roulette starts.

use super::errors::{Diagnostics, nearest, supported};
use super::props::Plugin;
use super::xml::Element;
use crate::error::SceneError;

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
}

impl Default for PathSettings {
    /// Mitsuba's defaults: no depth limit, roulette from depth 5.
    fn default() -> Self {
        Self {
            max_depth: UNLIMITED_DEPTH,
            rr_depth: DEFAULT_RR_DEPTH,
            hide_emitters: false,
        }
    }
}

/// The settings of the `<integrator>` element `el`.
pub fn integrator_of(el: &Element, notes: &mut Diagnostics) -> Result<PathSettings, SceneError> {
    let plugin = Plugin::new(el)?;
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
    })
}
