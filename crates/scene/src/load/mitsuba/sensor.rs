//! The `perspective`, `thinlens` and `orthographic` sensors with their `hdrfilm` film, the
//! film's `rfilter` and the `sampler`: the camera, the resolution, the pixel filter and the
//! samples per pixel.

use super::errors::{Diagnostics, nearest, supported};
use super::props::{PROPERTY_TAGS, Plugin, parse_f32};
use super::xml::Element;
use crate::camera::{Camera, FovAxis, Projection, crop_fits};
use crate::error::SceneError;
use crate::render_defaults::{MAX_FILTER_RADIUS, PixelFilter, SamplerKind};
use glam::{Mat4, Vec3};

/// Mitsuba's `hdrfilm` default size.
pub const DEFAULT_RESOLUTION: [u32; 2] = [768, 576];

/// Mitsuba's `independent` default sample count.
pub const DEFAULT_SAMPLE_COUNT: u32 = 4;

/// What a sensor sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorSetup {
    /// The camera, at the film's resolution.
    pub camera: Camera,
    /// The sampler's samples per pixel.
    pub spp: u32,
    /// The sampler Radiant runs for Mitsuba's (`None`: Radiant's default, for `independent`).
    pub sampler: Option<SamplerKind>,
    /// The film's reconstruction filter (splatted, as in Mitsuba).
    pub pixel_filter: FilterSetup,
}

/// A film's `rfilter`: the kind and its parameter (`None`: Mitsuba's default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterSetup {
    /// `box`, `tent` or `gaussian`.
    pub kind: PixelFilter,
    /// The tent's `radius` in pixels.
    pub radius: Option<f32>,
    /// The Gaussian's `stddev` in pixels.
    pub stddev: Option<f32>,
    /// The Mitchell filter's `B` and `C`.
    pub b: Option<f32>,
    /// See `b`.
    pub c: Option<f32>,
    /// The Lanczos filter's `lobes`.
    pub lobes: Option<u32>,
}

impl FilterSetup {
    /// Mitsuba's default filter when a film names none: `gaussian` with σ = 0.5.
    pub const DEFAULT: FilterSetup = FilterSetup {
        kind: PixelFilter::Gaussian,
        radius: None,
        stddev: None,
        b: None,
        c: None,
        lobes: None,
    };
}

/// The setup of the `<sensor>` element `el`.
pub fn sensor_of(el: &Element, notes: &mut Diagnostics) -> Result<SensorSetup, SceneError> {
    let plugin = Plugin::new(el)?;
    let names: &[&str] = match plugin.kind {
        "perspective" => &[
            "fov",
            "fov_axis",
            "focal_length",
            "to_world",
            "near_clip",
            "far_clip",
            "principal_point_offset_x",
            "principal_point_offset_y",
        ],
        "thinlens" => &[
            "fov",
            "fov_axis",
            "focal_length",
            "to_world",
            "near_clip",
            "far_clip",
            "aperture_radius",
            "focus_distance",
        ],
        "orthographic" => &["to_world", "near_clip", "far_clip"],
        _ => {
            return Err(el.error(format!(
                "sensor `{}` is not supported (supported: {}; nearest: {})",
                plugin.kind,
                supported("sensor"),
                nearest("sensor", plugin.kind)
            )));
        }
    };
    plugin.check_names(names, notes)?;
    let (mut film, mut spp, mut sampler) = (None, DEFAULT_SAMPLE_COUNT, None);
    for child in el
        .children
        .iter()
        .filter(|c| !PROPERTY_TAGS.contains(&c.tag.as_str()))
    {
        match child.tag.as_str() {
            "film" if film.is_some() => return Err(plugin.error(child, "has more than one <film>")),
            "film" => film = Some(film_of(child, notes)?),
            "sampler" => (spp, sampler) = sampler_of(child, notes)?,
            other => notes.unsupported(
                child,
                &format!("{}: a nested <{other}> is not supported", plugin.label()),
                "ignored",
            )?,
        }
    }
    let (resolution, crop, pixel_filter) = match film {
        Some(f) => f,
        None => (DEFAULT_RESOLUTION, None, FilterSetup::DEFAULT),
    };
    for name in ["near_clip", "far_clip"] {
        if let Some(v) = plugin.float(name)? {
            notes.approximated(
                plugin.property(name).unwrap_or(el),
                format!(
                    "{}: `{name}` {v} is ignored (Radiant does not clip)",
                    plugin.label()
                ),
            );
        }
    }
    for name in ["principal_point_offset_x", "principal_point_offset_y"] {
        if plugin.kind == "perspective" && plugin.float(name)?.is_some_and(|v| v != 0.0) {
            notes.unsupported(
                plugin.property(name).unwrap_or(el),
                &format!("{}: `{name}` is not supported (nearest: 0)", plugin.label()),
                "0 instead",
            )?;
        }
    }
    let mut camera = camera_of(plugin, resolution)?;
    if let Some((offset, size)) = crop {
        camera = camera
            .with_crop(offset, size)
            .map_err(|e| plugin.error(el, e.to_string()))?;
    }
    Ok(SensorSetup {
        camera,
        spp,
        sampler,
        pixel_filter,
    })
}

/// The film's 35 mm-equivalent diagonal, √(36² + 24²) mm, against which Mitsuba reads
/// `focal_length`.
const FILM_DIAGONAL_MM: f32 = 43.266_617;

/// `fov` with its `fov_axis` (default x), or `focal_length` (35 mm equivalent, default 50mm
/// when neither is given), which Mitsuba turns into the diagonal fov 2·atan(d / 2f).
fn field_of_view<'a>(plugin: Plugin<'a>) -> Result<(f32, &'a str), SceneError> {
    let el = plugin.el;
    let fov = plugin.float("fov")?;
    let focal = plugin.string("focal_length")?;
    match (fov, focal) {
        (Some(_), Some(_)) => Err(plugin.error(
            plugin.property("focal_length").unwrap_or(el),
            "give either `fov` or `focal_length`, not both",
        )),
        (Some(fov), None) => Ok((fov, plugin.string("fov_axis")?.unwrap_or("x"))),
        (None, focal) => {
            let text = focal.unwrap_or("50mm");
            let number = text.trim().trim_end_matches("mm");
            let f = parse_f32(number).ok().filter(|&f| f > 0.0).ok_or_else(|| {
                plugin.error(
                    plugin.property("focal_length").unwrap_or(el),
                    format!("`focal_length` must be a length such as `50mm`, got `{text}`"),
                )
            })?;
            let fov = 2.0 * (FILM_DIAGONAL_MM / (2.0 * f)).atan().to_degrees();
            Ok((fov, "diagonal"))
        }
    }
}

/// The camera of a sensor: `to_world` maps +z to the view direction, +y to up and +x to the
/// image's left (Mitsuba's convention); then the projection of its kind ([`projection_of`]).
fn camera_of(plugin: Plugin, resolution: [u32; 2]) -> Result<Camera, SceneError> {
    let el = plugin.el;
    let to_world = plugin.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
    let camera = perspective_of(plugin, to_world, resolution)?;
    let projection = projection_of(plugin, to_world, resolution)?;
    camera
        .with_projection(projection)
        .map_err(|e| plugin.error(el, e.to_string()))
}

/// The projection of the sensor's kind:
/// - `thinlens`: `aperture_radius` (required, as in Mitsuba 3.9.1) and `focus_distance`
///   (default: `far_clip`, itself 10⁴ by default, as Mitsuba 3.9.1 reports) in world units;
/// - `orthographic`: the image plane spans camera-space x ∈ [−1, 1] and y ∈ [−1/a, 1/a]
///   (a = width / height), mapped by `to_world`: half extents |to_world·x̂| and |to_world·ŷ|/a;
/// - `perspective`: the pinhole.
fn projection_of(
    plugin: Plugin,
    to_world: Mat4,
    resolution: [u32; 2],
) -> Result<Projection, SceneError> {
    Ok(match plugin.kind {
        "thinlens" => Projection::ThinLens {
            aperture_radius: plugin
                .float("aperture_radius")?
                .ok_or_else(|| plugin.error(plugin.el, "`thinlens` needs an `aperture_radius`"))?,
            focus_distance: match plugin.float("focus_distance")? {
                Some(d) => d,
                None => plugin.float("far_clip")?.unwrap_or(1e4),
            },
        },
        "orthographic" => {
            let aspect = resolution[0] as f32 / resolution[1] as f32;
            Projection::Orthographic {
                half_extent: glam::Vec2::new(
                    to_world.transform_vector3(Vec3::X).length(),
                    to_world.transform_vector3(Vec3::Y).length() / aspect,
                ),
            }
        }
        _ => Projection::Pinhole,
    })
}

/// The pinhole camera of `to_world` and the sensor's field of view (an `orthographic` sensor,
/// which has none, gets a placeholder 90° that its projection never reads).
fn perspective_of(
    plugin: Plugin,
    to_world: Mat4,
    resolution: [u32; 2],
) -> Result<Camera, SceneError> {
    let el = plugin.el;
    let (fov, axis_name) = if plugin.kind == "orthographic" {
        (90.0, "x")
    } else {
        field_of_view(plugin)?
    };
    let [w, h] = resolution.map(|v| v as f32);
    let (fov, axis) = match axis_name {
        "x" => (fov, FovAxis::X),
        "y" => (fov, FovAxis::Y),
        "smaller" if w <= h => (fov, FovAxis::X),
        "smaller" => (fov, FovAxis::Y),
        "larger" if w >= h => (fov, FovAxis::X),
        "larger" => (fov, FovAxis::Y),
        // tan(fov_x/2) = tan(fov_d/2) · w / √(w² + h²).
        "diagonal" => {
            let t = (0.5 * fov.to_radians()).tan() * w / (w * w + h * h).sqrt();
            (2.0 * t.atan().to_degrees(), FovAxis::X)
        }
        other => {
            return Err(plugin.error(
                plugin.property("fov_axis").unwrap_or(el),
                format!("`fov_axis` is `{other}`; expected x, y, diagonal, smaller or larger"),
            ));
        }
    };
    let position = to_world.transform_point3(Vec3::ZERO);
    let forward = to_world.transform_vector3(Vec3::Z);
    let up = to_world.transform_vector3(Vec3::Y);
    let left = to_world.transform_vector3(Vec3::X);
    let camera = Camera::new(position, position + forward, up, fov, axis, resolution)
        .map_err(|e| plugin.error(el, e.to_string()))?;
    if left.dot(camera.right) > 0.0 {
        return Err(plugin.error(
            plugin.property("to_world").unwrap_or(el),
            "`to_world` mirrors the image (its +x is the image's right); mirrored cameras are \
             not supported",
        ));
    }
    Ok(camera)
}

/// The film's crop window (offset, size) if it sets any of `crop_offset_x/y`,
/// `crop_width/height` (Mitsuba 3's defaults: offset 0, the film's width and height); it must
/// be non-empty and inside the film, as Mitsuba requires.
fn crop_of(plugin: &Plugin, film: [u32; 2]) -> Result<Option<CropWindow>, SceneError> {
    let names = [
        "crop_offset_x",
        "crop_offset_y",
        "crop_width",
        "crop_height",
    ];
    if names.iter().all(|n| plugin.property(n).is_none()) {
        return Ok(None);
    }
    let mut v = [0u32; 4];
    for (k, name) in names.into_iter().enumerate() {
        v[k] = match plugin.integer(name)? {
            None if k < 2 => 0,
            None => film[k - 2],
            Some(x) => u32::try_from(x).map_err(|_| {
                plugin.error(
                    plugin.property(name).unwrap_or(plugin.el),
                    format!("`{name}` must be a number of pixels >= 0, got {x}"),
                )
            })?,
        };
    }
    let (offset, size) = ([v[0], v[1]], [v[2], v[3]]);
    if !crop_fits(film, offset, size) {
        return Err(plugin.error(
            plugin.el,
            format!(
                "the crop window {} x {} at ({}, {}) must be non-empty and inside the {} x {} \
                 film",
                size[0], size[1], offset[0], offset[1], film[0], film[1]
            ),
        ));
    }
    Ok(Some((offset, size)))
}

/// A crop window: (offset, size) in pixels.
type CropWindow = ([u32; 2], [u32; 2]);

/// The film's resolution, crop window and filter.
type FilmSetup = ([u32; 2], Option<CropWindow>, FilterSetup);

fn film_of(el: &Element, notes: &mut Diagnostics) -> Result<FilmSetup, SceneError> {
    let plugin = Plugin::new(el)?;
    if plugin.kind != "hdrfilm" {
        notes.unsupported(
            el,
            &format!(
                "film `{}` is not supported (nearest: {})",
                plugin.kind,
                nearest("film", plugin.kind)
            ),
            "`hdrfilm` with its width and height instead",
        )?;
    }
    plugin.check_names(
        &[
            "width",
            "height",
            "file_format",
            "pixel_format",
            "component_format",
            "sample_border",
            "crop_offset_x",
            "crop_offset_y",
            "crop_width",
            "crop_height",
        ],
        notes,
    )?;
    let side = |name: &str, default: u32| -> Result<u32, SceneError> {
        match plugin.integer(name)? {
            None => Ok(default),
            Some(v) => u32::try_from(v).ok().filter(|&v| v > 0).ok_or_else(|| {
                plugin.error(
                    plugin.property(name).unwrap_or(el),
                    format!("`{name}` must be a positive number of pixels, got {v}"),
                )
            }),
        }
    };
    let resolution = [
        side("width", DEFAULT_RESOLUTION[0])?,
        side("height", DEFAULT_RESOLUTION[1])?,
    ];
    let crop = crop_of(&plugin, resolution)?;
    let filters: Vec<&Element> = plugin.children("rfilter").collect();
    let filter = match filters.as_slice() {
        [] => FilterSetup::DEFAULT,
        [f] => filter_of(f, notes)?,
        [_, second, ..] => return Err(plugin.error(second, "has more than one <rfilter>")),
    };
    Ok((resolution, crop, filter))
}

/// A positive, finite filter parameter whose support (`support` · value) is at most
/// [`MAX_FILTER_RADIUS`] pixels; the error names the property.
fn filter_parameter(
    plugin: &Plugin,
    el: &Element,
    name: &str,
    support: f32,
) -> Result<Option<f32>, SceneError> {
    let Some(v) = plugin.float(name)? else {
        return Ok(None);
    };
    if v.is_finite() && v > 0.0 && v * support <= MAX_FILTER_RADIUS {
        Ok(Some(v))
    } else {
        Err(plugin.error(
            plugin.property(name).unwrap_or(el),
            format!(
                "`{name}` must be a positive number with a support of at most \
                 {MAX_FILTER_RADIUS} pixels, got {v}"
            ),
        ))
    }
}

fn filter_of(el: &Element, notes: &mut Diagnostics) -> Result<FilterSetup, SceneError> {
    let plugin = Plugin::new(el)?;
    plugin.check_names(&["radius", "stddev", "B", "C", "lobes"], notes)?;
    let mut setup = FilterSetup {
        kind: PixelFilter::Box,
        ..FilterSetup::DEFAULT
    };
    let ignored = match plugin.kind {
        "box" => {
            setup.kind = PixelFilter::Box;
            ["radius", "stddev"].as_slice()
        }
        "tent" => {
            setup.kind = PixelFilter::Tent;
            setup.radius = filter_parameter(&plugin, el, "radius", 1.0)?;
            ["stddev"].as_slice()
        }
        "gaussian" => {
            setup.kind = PixelFilter::Gaussian;
            setup.stddev = filter_parameter(&plugin, el, "stddev", 4.0)?;
            ["radius"].as_slice()
        }
        "mitchell" => {
            setup.kind = PixelFilter::Mitchell;
            for (name, slot) in [("B", &mut setup.b), ("C", &mut setup.c)] {
                *slot = plugin.float(name)?;
                if slot.is_some_and(|v| !v.is_finite()) {
                    return Err(plugin.error(
                        plugin.property(name).unwrap_or(el),
                        format!("`{name}` must be a finite number"),
                    ));
                }
            }
            ["radius", "stddev"].as_slice()
        }
        "catmullrom" => {
            setup.kind = PixelFilter::CatmullRom;
            ["radius", "stddev"].as_slice()
        }
        "lanczos" => {
            setup.kind = PixelFilter::Lanczos;
            if let Some(lobes) = plugin.integer("lobes")? {
                setup.lobes = Some(
                    u32::try_from(lobes)
                        .ok()
                        .filter(|l| (1..=MAX_FILTER_RADIUS as u32).contains(l))
                        .ok_or_else(|| {
                            plugin.error(
                                plugin.property("lobes").unwrap_or(el),
                                format!(
                                    "`lobes` must be 1 to {MAX_FILTER_RADIUS} (its support \
                                     radius in pixels), got {lobes}"
                                ),
                            )
                        })?,
                );
            }
            ["radius", "stddev"].as_slice()
        }
        kind => {
            notes.unsupported(
                el,
                &format!(
                    "rfilter `{kind}` is not supported (supported: {}; nearest: {})",
                    supported("rfilter"),
                    nearest("rfilter", kind)
                ),
                "`gaussian` (Mitsuba's default) instead",
            )?;
            return Ok(FilterSetup::DEFAULT);
        }
    };
    for &name in ignored {
        if let Some(v) = plugin.float(name)?
            && !(plugin.kind == "box" && name == "radius" && v == 0.5)
        {
            notes.unsupported(
                plugin.property(name).unwrap_or(el),
                &format!(
                    "{}: `{name}` {v} is not a parameter of this filter",
                    plugin.label()
                ),
                "ignored",
            )?;
        }
    }
    Ok(setup)
}

/// The sample count and the sampler of a `<sampler>`: `independent` keeps Radiant's default
/// sampler (Owen-scrambled Sobol: the same expected image); the stratified and low-discrepancy ones (`stratified`,
/// `multijitter`, `orthogonal`, `ldsampler`) become Radiant's Owen-scrambled Sobol sampler,
/// with a note (the same expected image, different noise).
fn sampler_of(
    el: &Element,
    notes: &mut Diagnostics,
) -> Result<(u32, Option<SamplerKind>), SceneError> {
    let plugin = Plugin::new(el)?;
    plugin.check_names(&["sample_count", "seed", "jitter", "strata"], notes)?;
    let sampler = (plugin.kind != "independent").then_some(SamplerKind::Sobol);
    if sampler.is_some() {
        notes.approximated(
            el,
            format!(
                "sampler `{}` is approximated by Radiant's Owen-scrambled Sobol sampler with the \
                 same sample_count (stratified in every draw; same expected image, different \
                 noise)",
                plugin.kind
            ),
        );
    }
    if plugin.property("seed").is_some() {
        notes.approximated(
            el,
            "sampler `seed` is ignored: Radiant's seed is a render setting",
        );
    }
    let spp = match plugin.integer("sample_count")? {
        None => DEFAULT_SAMPLE_COUNT,
        Some(n) => u32::try_from(n).ok().filter(|&n| n > 0).ok_or_else(|| {
            plugin.error(
                plugin.property("sample_count").unwrap_or(el),
                format!("`sample_count` must be a positive whole number, got {n}"),
            )
        })?,
    };
    Ok((spp, sampler))
}
