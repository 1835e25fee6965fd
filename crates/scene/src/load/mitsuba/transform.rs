//! `<transform>`: `translate`, `rotate`, `scale`, `matrix` and `lookat` children composed in
//! Mitsuba's order — each one applies after the ones above it, M = op · M.

use super::values::{parse_f32, parse_list, xyz};
use super::xml::Element;
use crate::error::SceneError;
use glam::{Mat3, Mat4, Quat, Vec3, Vec4};

/// The matrix of a `<transform>` element; refused when it is not finite or not invertible.
pub fn matrix_of(el: &Element) -> Result<Mat4, SceneError> {
    let mut m = Mat4::IDENTITY;
    for op in &el.children {
        let at = |message: String| op.error(format!("<transform> <{}>: {message}", op.tag));
        let step = match op.tag.as_str() {
            "translate" => Mat4::from_translation(xyz(op, Some(0.0)).map_err(at)?),
            "scale" => Mat4::from_scale(scale_of(op).map_err(at)?),
            "rotate" => rotation_of(op).map_err(at)?,
            "matrix" => matrix_value(op).map_err(at)?,
            "lookat" => look_at(op).map_err(at)?,
            other => {
                return Err(op.error(format!(
                    "<transform> cannot hold <{other}>; it takes translate, rotate, scale, \
                     matrix and lookat"
                )));
            }
        };
        m = step * m;
    }
    let det = m.determinant();
    if !m.is_finite() || !det.is_finite() || det == 0.0 {
        return Err(el.error(format!(
            "<transform name=\"{}\"> must be finite and invertible (determinant {det})",
            el.attr("name").unwrap_or("?")
        )));
    }
    Ok(m)
}

/// `<scale value="s"/>`, `value="x y z"`, or `x`/`y`/`z` attributes (absent ones 1).
fn scale_of(op: &Element) -> Result<Vec3, String> {
    xyz(op, Some(1.0))
}

/// `<rotate x=".." y=".." z=".." angle="degrees"/>` (or `value="x y z"`): counter-clockwise
/// about the axis, as Mitsuba's `Transform4f::rotate`.
fn rotation_of(op: &Element) -> Result<Mat4, String> {
    let axis = xyz(op, Some(0.0))?.normalize_or_zero();
    let angle = parse_f32(op.attr("angle").ok_or("needs an `angle` in degrees")?)?;
    if axis == Vec3::ZERO {
        return Err("needs a non-zero axis (x, y, z)".into());
    }
    Ok(Mat4::from_quat(Quat::from_axis_angle(
        axis,
        angle.to_radians(),
    )))
}

/// `<matrix value="16 numbers, row by row"/>` (or 9 for a 3 × 3 linear part).
fn matrix_value(op: &Element) -> Result<Mat4, String> {
    let v = parse_list(op.attr("value").ok_or("needs a `value` of 16 numbers")?)?;
    match v.len() {
        16 => Ok(Mat4::from_cols_slice(&v).transpose()),
        9 => Ok(Mat4::from_mat3(Mat3::from_cols_slice(&v).transpose())),
        n => Err(format!("needs 16 numbers (or 9), got {n}")),
    }
}

/// `<lookat origin=".." target=".." up=".."/>`: the frame whose +z looks from `origin` at
/// `target`, with columns (left, up', dir, origin) as in Mitsuba's `Transform4f::look_at`.
fn look_at(op: &Element) -> Result<Mat4, String> {
    let point = |name: &str| -> Result<Option<Vec3>, String> {
        match op.attr(name) {
            None => Ok(None),
            Some(v) => match parse_list(v)?.as_slice() {
                [x, y, z] => Ok(Some(Vec3::new(*x, *y, *z))),
                n => Err(format!("`{name}` needs 3 numbers, got {}", n.len())),
            },
        }
    };
    let origin = point("origin")?.ok_or("needs an `origin`")?;
    let target = point("target")?.ok_or("needs a `target`")?;
    let dir = (target - origin).normalize_or_zero();
    if dir == Vec3::ZERO {
        return Err("`origin` and `target` must differ".into());
    }
    let up = match point("up")? {
        Some(up) => up,
        None if dir.cross(Vec3::Y).length() > 1e-3 => Vec3::Y,
        None => Vec3::Z,
    };
    let left = up.cross(dir).normalize_or_zero();
    if left == Vec3::ZERO {
        return Err("`up` must not be parallel to the view direction".into());
    }
    let new_up = dir.cross(left);
    Ok(Mat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        Vec4::new(origin.x, origin.y, origin.z, 1.0),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::rc::Rc;

    fn op(tag: &str, attrs: &[(&str, &str)]) -> Element {
        Element {
            tag: tag.into(),
            attrs: attrs
                .iter()
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect(),
            children: Vec::new(),
            file: Rc::new(PathBuf::from("t.xml")),
            line: 1,
            uid: 0,
        }
    }

    fn transform(ops: Vec<Element>) -> Result<Mat4, SceneError> {
        let mut t = op("transform", &[("name", "to_world")]);
        t.children = ops;
        matrix_of(&t)
    }

    #[test]
    fn later_operations_apply_after_earlier_ones() {
        // Mitsuba: translate then rotate = R · T, so the translated point is rotated too.
        let m = transform(vec![
            op("translate", &[("x", "1")]),
            op("rotate", &[("z", "1"), ("angle", "90")]),
        ])
        .unwrap();
        let p = m.transform_point3(Vec3::ZERO);
        assert!((p - Vec3::Y).length() < 1e-6, "{p}");
        let m = transform(vec![
            op("rotate", &[("z", "1"), ("angle", "90")]),
            op("translate", &[("x", "1")]),
        ])
        .unwrap();
        let p = m.transform_point3(Vec3::ZERO);
        assert!((p - Vec3::X).length() < 1e-6, "{p}");
    }

    #[test]
    fn matrices_are_row_major_and_scale_defaults_missing_axes_to_one() {
        let m = transform(vec![op(
            "matrix",
            &[("value", "1 0 0 5  0 1 0 0  0 0 1 0  0 0 0 1")],
        )])
        .unwrap();
        assert_eq!(m.transform_point3(Vec3::ZERO), Vec3::new(5.0, 0.0, 0.0));
        let m = transform(vec![op("scale", &[("y", "2")])]).unwrap();
        assert_eq!(m.transform_point3(Vec3::ONE), Vec3::new(1.0, 2.0, 1.0));
    }

    #[test]
    fn look_at_maps_plus_z_to_the_view_direction_and_x_to_the_left() {
        let m = transform(vec![op(
            "lookat",
            &[
                ("origin", "0, 1, 6.8"),
                ("target", "0, 1, 5.8"),
                ("up", "0, 1, 0"),
            ],
        )])
        .unwrap();
        // The Cornell box's sensor matrix: diag(-1, 1, -1) with translation (0, 1, 6.8).
        let expected = Mat4::from_cols_array_2d(&[
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 1.0, 6.8, 1.0],
        ]);
        assert!(m.abs_diff_eq(expected, 1e-6), "{m}");
    }

    #[test]
    fn malformed_operations_name_their_problem() {
        let e = transform(vec![op("rotate", &[("x", "1")])]).unwrap_err();
        assert!(e.message.contains("angle"), "{e}");
        let e = transform(vec![op("matrix", &[("value", "1 2 3")])]).unwrap_err();
        assert!(e.message.contains("16"), "{e}");
        let e = transform(vec![op("scale", &[("x", "0")])]).unwrap_err();
        assert!(e.message.contains("invertible"), "{e}");
        let e = transform(vec![op("translate", &[("x", "abc")])]).unwrap_err();
        assert!(e.message.contains("`abc` is not a number"), "{e}");
    }
}
