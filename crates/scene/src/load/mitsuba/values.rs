//! The text of one value: a number, a list of numbers, a point's three coordinates. Below
//! both the plugin parameters ([`super::props`]) and the transforms ([`super::transform`]) that
//! read them.

use super::xml::Element;
use glam::Vec3;

/// A finite number, as Mitsuba writes them (`1`, `-4.37114e-008`, `.5`).
pub fn parse_f32(text: &str) -> Result<f32, String> {
    let t = text.trim();
    match t.parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("`{t}` is not a finite number")),
        Err(_) => Err(format!("`{t}` is not a number")),
    }
}

/// Numbers separated by commas and/or whitespace.
pub fn parse_list(text: &str) -> Result<Vec<f32>, String> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(parse_f32)
        .collect()
}

/// The point of an element with `x`, `y`, `z` attributes or `value="x y z"`. Attributes that
/// are absent take `default`, or are an error when it is `None` (as Mitsuba's `<point>`, which
/// needs all three; its `<translate>` defaults them to 0).
pub fn xyz(el: &Element, default: Option<f32>) -> Result<Vec3, String> {
    if let Some(v) = el.attr("value") {
        let n = parse_list(v)?;
        return match n.as_slice() {
            [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
            [s] => Ok(Vec3::splat(*s)),
            _ => Err(format!("`value` needs 3 numbers, got {}", n.len())),
        };
    }
    let axis = |a: &str| match (el.attr(a), default) {
        (Some(v), _) => parse_f32(v),
        (None, Some(d)) => Ok(d),
        (None, None) => Err(format!(
            "needs `x`, `y` and `z` (or a `value`); `{a}` is missing"
        )),
    };
    Ok(Vec3::new(axis("x")?, axis("y")?, axis("z")?))
}
