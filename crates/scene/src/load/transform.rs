//! `transform = { ... }` to a matrix.

use super::scene_file::{RotateEntry, ScaleEntry, TransformEntry};
use glam::{Mat4, Quat, Vec3};

/// The matrix of `entry`: `matrix` as given (row-major, acting on column vectors), or
/// translate · rotate · scale — scale first, then rotate, then translate. Returns the reason when
/// the transform is not finite or is singular.
pub fn matrix_of(entry: &TransformEntry) -> Result<Mat4, (String, String)> {
    let m = match entry.matrix {
        Some(rows) => {
            if entry.scale.is_some() || entry.rotate.is_some() || entry.translate.is_some() {
                return Err((
                    "matrix".into(),
                    "give either `matrix` or scale/rotate/translate, not both".into(),
                ));
            }
            Mat4::from_cols_array_2d(&rows).transpose()
        }
        None => {
            let scale = match entry.scale {
                None => Vec3::ONE,
                Some(ScaleEntry::Uniform(s)) => Vec3::splat(s),
                Some(ScaleEntry::PerAxis(s)) => Vec3::from(s),
            };
            let rotation = match &entry.rotate {
                None => Quat::IDENTITY,
                Some(r) => rotation_of(r)?,
            };
            let translation = Vec3::from(entry.translate.unwrap_or([0.0; 3]));
            Mat4::from_scale_rotation_translation(scale, rotation, translation)
        }
    };
    let det = m.determinant();
    if !m.is_finite() || !det.is_finite() || det == 0.0 {
        return Err((
            "".into(),
            format!("must be finite and invertible (determinant {det})"),
        ));
    }
    Ok(m)
}

/// The rotation of `rotate = { axis, angle }` (degrees, counter-clockwise looking down the
/// axis), or the reason it is not one.
pub fn rotation_of(r: &RotateEntry) -> Result<Quat, (String, String)> {
    let axis = Vec3::from(r.axis).normalize_or_zero();
    if axis == Vec3::ZERO || !axis.is_finite() || !r.angle.is_finite() {
        return Err((
            "rotate".into(),
            "needs a non-zero finite axis and a finite angle".into(),
        ));
    }
    Ok(Quat::from_axis_angle(axis, r.angle.to_radians()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::scene_file::RotateEntry;

    #[test]
    fn scales_then_rotates_then_translates() {
        let entry = TransformEntry {
            scale: Some(ScaleEntry::Uniform(2.0)),
            rotate: Some(RotateEntry {
                axis: [0.0, 0.0, 1.0],
                angle: 90.0,
            }),
            translate: Some([10.0, 0.0, 0.0]),
            ..Default::default()
        };
        let p = matrix_of(&entry).unwrap().transform_point3(Vec3::X);
        assert!((p - Vec3::new(10.0, 2.0, 0.0)).length() < 1e-5, "{p}");
    }

    #[test]
    fn matrix_rows_act_on_column_vectors() {
        let rows = [
            [1.0, 0.0, 0.0, 5.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let entry = TransformEntry {
            matrix: Some(rows),
            ..Default::default()
        };
        assert_eq!(
            matrix_of(&entry).unwrap().transform_point3(Vec3::ZERO),
            Vec3::new(5.0, 0.0, 0.0)
        );
    }

    #[test]
    fn singular_transforms_are_refused() {
        let entry = TransformEntry {
            scale: Some(ScaleEntry::PerAxis([1.0, 0.0, 1.0])),
            ..Default::default()
        };
        assert!(matrix_of(&entry).is_err());
    }
}
