//! The pinhole perspective camera.

use glam::{Vec2, Vec3};

/// The largest accepted image side, in pixels (2^15).
pub const MAX_RESOLUTION: u32 = 1 << 15;

/// Which image axis `fov` spans.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FovAxis {
    /// The horizontal field of view (Mitsuba's default).
    #[default]
    X,
    /// The vertical field of view.
    Y,
}

/// A pinhole camera.
///
/// Invariants: `forward`, `right` and `up` form an orthonormal, right-handed basis with
/// right = forward × up; `tan_half` holds tan(fov/2) along the image x and y axes; resolution
/// sides lie in 1..=[`MAX_RESOLUTION`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Centre of projection (world units).
    pub position: Vec3,
    /// Unit viewing direction.
    pub forward: Vec3,
    /// Unit image-right direction.
    pub right: Vec3,
    /// Unit image-up direction.
    pub up: Vec3,
    /// tan(fov/2) along image x and y.
    pub tan_half: Vec2,
    /// Image width and height in pixels.
    pub resolution: [u32; 2],
}

/// Why a camera cannot be made.
#[derive(Clone, Debug, PartialEq)]
pub enum CameraError {
    /// `look_at` equals `position`, or `up` is parallel to the view direction, or a value is not
    /// finite.
    DegenerateBasis,
    /// The field of view is not in (0, 180) degrees.
    FieldOfView(f32),
    /// A side is 0 or larger than [`MAX_RESOLUTION`].
    Resolution([u32; 2]),
}

impl std::fmt::Display for CameraError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::DegenerateBasis => write!(
                f,
                "position, look_at and up must be finite, look_at must differ from position, \
                 and up must not be parallel to the view direction"
            ),
            Self::FieldOfView(fov) => write!(
                f,
                "fov must lie strictly between 0 and 180 degrees, got {fov}"
            ),
            Self::Resolution([w, h]) => write!(
                f,
                "resolution must be 1..={MAX_RESOLUTION} pixels per side, got {w} x {h}"
            ),
        }
    }
}

impl std::error::Error for CameraError {}

impl Camera {
    /// A camera at `position` looking at `look_at`, with `fov_degrees` along `fov_axis`.
    pub fn new(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_degrees: f32,
        fov_axis: FovAxis,
        resolution: [u32; 2],
    ) -> Result<Self, CameraError> {
        let [w, h] = check_resolution(resolution)?;
        if !(fov_degrees > 0.0 && fov_degrees < 180.0) {
            return Err(CameraError::FieldOfView(fov_degrees));
        }
        let forward = (look_at - position).normalize_or_zero();
        let right = forward.cross(up).normalize_or_zero();
        if !position.is_finite() || forward == Vec3::ZERO || right == Vec3::ZERO {
            return Err(CameraError::DegenerateBasis);
        }
        let aspect = w as f32 / h as f32;
        let t = (0.5 * fov_degrees.to_radians()).tan();
        let tan_half = match fov_axis {
            FovAxis::X => Vec2::new(t, t / aspect),
            FovAxis::Y => Vec2::new(t * aspect, t),
        };
        Ok(Self {
            position,
            forward,
            right,
            up: right.cross(forward),
            tan_half,
            resolution,
        })
    }

    /// The unit direction through the film point `film` in pixel units, with (0, 0) the top-left
    /// corner of the image and (width, height) the bottom-right.
    #[inline]
    pub fn direction(&self, film: Vec2) -> Vec3 {
        let size = Vec2::new(self.resolution[0] as f32, self.resolution[1] as f32);
        let ndc = Vec2::new(2.0 * film.x / size.x - 1.0, 1.0 - 2.0 * film.y / size.y);
        let d =
            self.forward + ndc.x * self.tan_half.x * self.right + ndc.y * self.tan_half.y * self.up;
        d.normalize()
    }

    /// The same camera with another resolution, keeping the horizontal field of view (the
    /// vertical one follows the new aspect ratio).
    pub fn with_resolution(mut self, resolution: [u32; 2]) -> Result<Self, CameraError> {
        let [w, h] = check_resolution(resolution)?;
        self.tan_half.y = self.tan_half.x * h as f32 / w as f32;
        self.resolution = resolution;
        Ok(self)
    }

    /// Number of pixels.
    #[inline]
    pub fn pixel_count(&self) -> usize {
        self.resolution[0] as usize * self.resolution[1] as usize
    }
}

/// `resolution` if both sides lie in 1..=[`MAX_RESOLUTION`].
fn check_resolution(resolution: [u32; 2]) -> Result<[u32; 2], CameraError> {
    let side = 1..=MAX_RESOLUTION;
    if side.contains(&resolution[0]) && side.contains(&resolution[1]) {
        Ok(resolution)
    } else {
        Err(CameraError::Resolution(resolution))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(fov_axis: FovAxis) -> Camera {
        Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, fov_axis, [200, 100]).unwrap()
    }

    #[test]
    fn image_centre_looks_forward_and_corners_span_the_fov() {
        let c = camera(FovAxis::X);
        assert!((c.direction(Vec2::new(100.0, 50.0)) - -Vec3::Z).length() < 1e-6);
        // Right edge, centre row: 45° to the right of forward for a 90° horizontal fov.
        let d = c.direction(Vec2::new(200.0, 50.0));
        assert!(
            (d - Vec3::new(1.0, 0.0, -1.0).normalize()).length() < 1e-6,
            "{d}"
        );
        // Top edge: up, with half the tangent (aspect 2).
        let d = c.direction(Vec2::new(100.0, 0.0));
        assert!(
            (d - Vec3::new(0.0, 0.5, -1.0).normalize()).length() < 1e-6,
            "{d}"
        );
    }

    #[test]
    fn vertical_fov_axis() {
        let d = camera(FovAxis::Y).direction(Vec2::new(100.0, 0.0));
        assert!(
            (d - Vec3::new(0.0, 1.0, -1.0).normalize()).length() < 1e-6,
            "{d}"
        );
    }

    #[test]
    fn rejects_bad_cameras() {
        let new = |res, fov, up| Camera::new(Vec3::ZERO, Vec3::Z, up, fov, FovAxis::X, res);
        assert_eq!(
            new([0, 10], 45.0, Vec3::Y),
            Err(CameraError::Resolution([0, 10]))
        );
        assert!(new([MAX_RESOLUTION + 1, 10], 45.0, Vec3::Y).is_err());
        assert!(new([MAX_RESOLUTION, 1], 45.0, Vec3::Y).is_ok());
        assert_eq!(
            new([10, 10], 180.0, Vec3::Y),
            Err(CameraError::FieldOfView(180.0))
        );
        assert_eq!(
            new([10, 10], 45.0, Vec3::Z),
            Err(CameraError::DegenerateBasis)
        );
    }
}
