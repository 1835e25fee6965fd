//! The camera: a pinhole or thin-lens perspective projection, or an orthographic one.

use glam::{Vec2, Vec3};
use radiant_sampling::sampler::Sampler;
use radiant_sampling::warp::sample_concentric_disk;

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

/// How film points become rays. Invariants (checked by [`Camera::with_projection`]): every
/// length finite, `aperture_radius` ≥ 0, `focus_distance` > 0, `half_extent` > 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Projection {
    /// Pinhole perspective: every ray leaves `position` through the film point.
    #[default]
    Pinhole,
    /// Thin lens (Mitsuba 3's `thinlens`; Pharr, Jakob, Humphreys, pbrt-v4 §5.2.3): a ray
    /// leaves a point drawn uniformly on the aperture disk about `position` (in the
    /// right/up plane) towards the point where the pinhole ray through the film point meets the
    /// plane of focus, `focus_distance` (world units) ahead along `forward`.
    ThinLens {
        /// Aperture radius in world units (0: a pinhole).
        aperture_radius: f32,
        /// Distance from the lens to the plane in focus, along `forward`, in world units.
        focus_distance: f32,
    },
    /// Orthographic (Mitsuba 3's `orthographic`): rays parallel to `forward` from the film
    /// point's place on the image plane through `position`, which spans ±`half_extent` (world
    /// units) along right and up; `tan_half` is unused.
    Orthographic {
        /// Half the image plane's width and height, in world units.
        half_extent: Vec2,
    },
}

/// A camera.
///
/// Invariants: `forward`, `right` and `up` form an orthonormal, right-handed basis with
/// right = forward × up; `tan_half` holds tan(fov/2) along the image x and y axes; resolution
/// sides lie in 1..=[`MAX_RESOLUTION`]; `projection` holds [`Projection`]'s invariants.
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
    /// Width and height in pixels of the image rendered: the crop window of the film.
    pub resolution: [u32; 2],
    /// How film points become rays.
    pub projection: Projection,
    /// Width and height in pixels of the whole film the projection spans (`resolution` unless
    /// cropped, [`Camera::with_crop`]).
    pub film_resolution: [u32; 2],
    /// Top-left pixel of the crop window in the film: image pixel (x, y) is film pixel
    /// (x + offset₀, y + offset₁). Invariant: offset + resolution ≤ film_resolution.
    pub crop_offset: [u32; 2],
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
    /// A crop window (offset, size) empty or not inside the film.
    Crop([u32; 2], [u32; 2]),
    /// A projection's length is not finite or out of range (see [`Projection`]).
    Projection(String),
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
            Self::Projection(reason) => f.write_str(reason),
            Self::Crop([x, y], [w, h]) => write!(
                f,
                "the crop window {w} x {h} at ({x}, {y}) must be non-empty and inside the film"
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
            projection: Projection::Pinhole,
            film_resolution: resolution,
            crop_offset: [0, 0],
        })
    }

    /// The same camera rendering only the window of `size` pixels at `offset` of its film
    /// (Mitsuba's `crop_offset_x/y`, `crop_width/height`); the projection still spans the whole
    /// film, so each pixel sees what it sees in the uncropped image.
    pub fn with_crop(mut self, offset: [u32; 2], size: [u32; 2]) -> Result<Self, CameraError> {
        if !crop_fits(self.film_resolution, offset, size) {
            return Err(CameraError::Crop(offset, size));
        }
        self.resolution = size;
        self.crop_offset = offset;
        Ok(self)
    }

    /// The same camera with `projection`, if its lengths hold [`Projection`]'s invariants.
    pub fn with_projection(mut self, projection: Projection) -> Result<Self, CameraError> {
        let bad = |what: &str| Err(CameraError::Projection(what.to_owned()));
        match projection {
            Projection::Pinhole => {}
            Projection::ThinLens {
                aperture_radius,
                focus_distance,
            } => {
                if !(aperture_radius.is_finite() && aperture_radius >= 0.0) {
                    return bad(&format!(
                        "the aperture radius must be finite and >= 0, got {aperture_radius}"
                    ));
                }
                if !(focus_distance.is_finite() && focus_distance > 0.0) {
                    return bad(&format!(
                        "the focus distance must be finite and > 0, got {focus_distance}"
                    ));
                }
            }
            Projection::Orthographic { half_extent } => {
                if !(half_extent.is_finite() && half_extent.min_element() > 0.0) {
                    return bad(&format!(
                        "the orthographic extent must be finite and > 0, got {half_extent}"
                    ));
                }
            }
        }
        self.projection = projection;
        Ok(self)
    }

    /// Whether a ray needs the two lens numbers of [`Camera::ray`] (a thin lens): the
    /// integrators draw them from the sample's stream right after the film position, and only
    /// then, so pinhole and orthographic streams are unchanged.
    #[inline]
    pub fn needs_lens_sample(&self) -> bool {
        matches!(self.projection, Projection::ThinLens { .. })
    }

    /// [`Camera::ray`] with the lens numbers drawn from `sampler` (right after the film position)
    /// only when the camera has a lens: the first ray of a path in both integrators.
    #[inline]
    pub fn sample_ray(&self, film: Vec2, sampler: &mut impl Sampler) -> (Vec3, Vec3) {
        let lens = if self.needs_lens_sample() {
            sampler.next_2d()
        } else {
            Vec2::ZERO
        };
        self.ray(film, lens)
    }

    /// The image point `film` (pixels of the rendered image) in normalised device coordinates
    /// of the whole film: x from −1 (left) to 1 (right), y from 1 (top) to −1 (bottom).
    #[inline(always)]
    fn ndc(&self, film: Vec2) -> Vec2 {
        let size = Vec2::new(
            self.film_resolution[0] as f32,
            self.film_resolution[1] as f32,
        );
        let film = film + Vec2::new(self.crop_offset[0] as f32, self.crop_offset[1] as f32);
        Vec2::new(2.0 * film.x / size.x - 1.0, 1.0 - 2.0 * film.y / size.y)
    }

    /// The ray (origin, unit direction) through film point `film` (pixel units, as
    /// [`Camera::direction`]); `lens` ∈ [0, 1)² places a thin lens's aperture sample (see
    /// [`Camera::needs_lens_sample`]) and is ignored otherwise. Each ray has importance 1, as in
    /// Mitsuba.
    #[inline]
    pub fn ray(&self, film: Vec2, lens: Vec2) -> (Vec3, Vec3) {
        match self.projection {
            Projection::Pinhole => (self.position, self.direction(film)),
            Projection::ThinLens {
                aperture_radius,
                focus_distance,
            } => {
                // The pinhole ray's forward component is 1: at `focus_distance` along it lies
                // the point of the plane of focus.
                let focus = self.position + focus_distance * self.pinhole_vector(film);
                let disk = aperture_radius * sample_concentric_disk(lens);
                let origin = self.position + disk.x * self.right + disk.y * self.up;
                (origin, (focus - origin).normalize())
            }
            Projection::Orthographic { half_extent } => {
                let p = self.ndc(film) * half_extent;
                (
                    self.position + p.x * self.right + p.y * self.up,
                    self.forward,
                )
            }
        }
    }

    /// The unit direction through the film point `film` in pixel units, with (0, 0) the top-left
    /// corner of the image and (width, height) the bottom-right.
    #[inline]
    pub fn direction(&self, film: Vec2) -> Vec3 {
        self.pinhole_vector(film).normalize()
    }

    /// The pinhole ray's direction through film point `film`, scaled so that its component
    /// along `forward` is 1 (the image plane at distance 1).
    #[inline(always)]
    fn pinhole_vector(&self, film: Vec2) -> Vec3 {
        let ndc = self.ndc(film);
        self.forward + ndc.x * self.tan_half.x * self.right + ndc.y * self.tan_half.y * self.up
    }

    /// The same camera with another resolution, keeping the horizontal field of view (the
    /// vertical one follows the new aspect ratio; so does an orthographic camera's height). A
    /// crop window is dropped: the whole film is rendered at the new size.
    pub fn with_resolution(mut self, resolution: [u32; 2]) -> Result<Self, CameraError> {
        let [w, h] = check_resolution(resolution)?;
        self.film_resolution = resolution;
        self.crop_offset = [0, 0];
        self.tan_half.y = self.tan_half.x * h as f32 / w as f32;
        if let Projection::Orthographic { half_extent } = &mut self.projection {
            half_extent.y = half_extent.x * h as f32 / w as f32;
        }
        self.resolution = resolution;
        Ok(self)
    }

    /// Number of pixels.
    #[inline]
    pub fn pixel_count(&self) -> usize {
        self.resolution[0] as usize * self.resolution[1] as usize
    }
}

/// Whether the crop window of `size` at `offset` is non-empty and inside a film of `film`
/// pixels (the rule of [`Camera::with_crop`] and of Mitsuba's films).
pub fn crop_fits(film: [u32; 2], offset: [u32; 2], size: [u32; 2]) -> bool {
    (0..2).all(|k| size[k] > 0 && u64::from(offset[k]) + u64::from(size[k]) <= u64::from(film[k]))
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

    #[test]
    fn a_pinhole_ray_is_the_position_and_the_direction_bit_for_bit() {
        let c = camera(FovAxis::X);
        for film in [Vec2::new(3.25, 7.5), Vec2::new(199.9, 0.1)] {
            let (o, d) = c.ray(film, Vec2::new(0.3, 0.8));
            assert_eq!(o, c.position);
            assert_eq!(
                d.to_array().map(f32::to_bits),
                c.direction(film).to_array().map(f32::to_bits)
            );
        }
        assert!(!c.needs_lens_sample());
    }

    #[test]
    fn thin_lens_rays_meet_on_the_plane_of_focus_and_leave_the_aperture() {
        let (radius, focus) = (0.25, 4.0);
        let c = camera(FovAxis::X)
            .with_projection(Projection::ThinLens {
                aperture_radius: radius,
                focus_distance: focus,
            })
            .unwrap();
        assert!(c.needs_lens_sample());
        for film in [
            Vec2::new(100.0, 50.0),
            Vec2::new(20.5, 80.25),
            Vec2::new(199.0, 1.0),
        ] {
            // Where the pinhole ray meets the plane of focus.
            let d = c.direction(film);
            let target = c.position + d * (focus / d.dot(c.forward));
            let mut spread = 0.0f32;
            for lens in [[0.5, 0.5], [0.0, 0.0], [0.99, 0.1], [0.3, 0.9], [0.7, 0.6]] {
                let (o, w) = c.ray(film, Vec2::from(lens));
                let offset = o - c.position;
                assert!(offset.dot(c.forward).abs() < 1e-6, "{offset}");
                assert!(offset.length() <= radius * (1.0 + 1e-6), "{offset}");
                assert!((w.length() - 1.0).abs() < 1e-6);
                let t = (focus - offset.dot(c.forward)) / w.dot(c.forward);
                let hit = o + t * w;
                assert!(
                    (hit - target).length() < 1e-5,
                    "{film} {lens:?}: {hit} vs {target}"
                );
                spread = spread.max(offset.length());
            }
            // The origins do spread over the aperture (a pinhole would pass the checks above).
            assert!(spread > 0.5 * radius, "{spread}");
        }
    }

    #[test]
    fn orthographic_rays_are_parallel_and_span_the_extent() {
        let half = Vec2::new(2.0, 1.0);
        let c = camera(FovAxis::X)
            .with_projection(Projection::Orthographic { half_extent: half })
            .unwrap();
        assert!(!c.needs_lens_sample());
        let (o, d) = c.ray(Vec2::ZERO, Vec2::ZERO);
        assert_eq!(d, c.forward);
        assert!(
            (o - (c.position - 2.0 * c.right + c.up)).length() < 1e-6,
            "{o}"
        );
        let (o, _) = c.ray(Vec2::new(200.0, 100.0), Vec2::ZERO);
        assert!(
            (o - (c.position + 2.0 * c.right - c.up)).length() < 1e-6,
            "{o}"
        );
        // A new resolution keeps the width and follows the aspect ratio.
        let c = c.with_resolution([100, 100]).unwrap();
        assert_eq!(
            c.projection,
            Projection::Orthographic {
                half_extent: Vec2::new(2.0, 2.0)
            }
        );
    }

    #[test]
    fn rejects_bad_projections() {
        let c = camera(FovAxis::X);
        let lens = |aperture_radius, focus_distance| {
            c.with_projection(Projection::ThinLens {
                aperture_radius,
                focus_distance,
            })
        };
        assert!(lens(0.0, 1.0).is_ok());
        for (r, f) in [
            (-0.1, 1.0),
            (f32::NAN, 1.0),
            (0.1, 0.0),
            (0.1, f32::INFINITY),
        ] {
            assert!(
                matches!(lens(r, f), Err(CameraError::Projection(_))),
                "{r} {f}"
            );
        }
        for half in [Vec2::new(0.0, 1.0), Vec2::new(1.0, f32::NAN)] {
            let e = c.with_projection(Projection::Orthographic { half_extent: half });
            assert!(matches!(e, Err(CameraError::Projection(_))), "{half}");
        }
    }
}
