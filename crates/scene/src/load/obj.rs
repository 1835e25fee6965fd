//! Reading OBJ files (through tobj) and their MTL libraries, with line numbers in errors.

use super::files::FileSource;
use super::line_counter::{LineCounter, current_line};
use crate::error::SceneError;
use glam::{Vec2, Vec3};
use std::cell::{Cell, RefCell};
use std::path::{Path, PathBuf};

/// One OBJ object (or material group), as loaded: local-space triangles.
#[derive(Clone, Debug, Default)]
pub struct ObjShape {
    /// Object name from the file (or the file name).
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex normals (empty when the file gives none).
    pub normals: Vec<Vec3>,
    /// Triangles.
    pub indices: Vec<[u32; 3]>,
    /// Per-vertex texture coordinates as the file stores them (`vt`: v up from the image's
    /// bottom), or empty when the file gives none.
    pub texcoords: Vec<Vec2>,
    /// Index into [`ObjFile::materials`].
    pub material: Option<usize>,
}

/// An OBJ file and the materials of its MTL libraries.
#[derive(Clone, Debug, Default)]
pub struct ObjFile {
    /// The objects.
    pub shapes: Vec<ObjShape>,
    /// The materials, with the MTL file each came from.
    pub materials: Vec<(tobj::Material, PathBuf)>,
}

/// Read and triangulate the OBJ at `path`, and the MTL files it names (relative to it).
pub fn read_obj(path: &Path, files: &dyn FileSource) -> Result<ObjFile, SceneError> {
    let bytes = files
        .read(path)
        .map_err(|e| SceneError::file(path, format!("cannot read OBJ file: {e}")))?;
    check_elements(path, &bytes)?;
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let mtl_error: RefCell<Option<SceneError>> = RefCell::new(None);
    let mtl_paths: RefCell<Vec<PathBuf>> = RefCell::new(Vec::new());
    let load_mtl = |name: &Path| {
        let mtl_path = dir.join(name);
        let result = read_mtl(&mtl_path, files);
        match result {
            Ok(materials) => {
                mtl_paths
                    .borrow_mut()
                    .extend(std::iter::repeat_n(mtl_path, materials.0.len()));
                Ok(materials)
            }
            Err(error) => {
                mtl_error.borrow_mut().get_or_insert(error);
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    };
    let (newlines, partial) = (Cell::new(0), Cell::new(false));
    let mut reader = LineCounter::new(&bytes, &newlines, &partial);
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let loaded = guard_parser(|| tobj::load_obj_buf(&mut reader, &options, load_mtl));
    if let Some(error) = mtl_error.into_inner() {
        return Err(error);
    }
    let at = current_line(&newlines, &partial);
    let (models, materials) = loaded
        .ok_or_else(|| SceneError::line(path, at, "the OBJ parser failed on this line"))?
        .map_err(|e| SceneError::line(path, at, e.to_string()))?;
    let materials = materials.unwrap_or_default();
    let paths = mtl_paths.into_inner();
    let default_name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let shapes = models
        .into_iter()
        .map(|m| shape_of(m, &default_name))
        .collect();
    let materials = materials
        .into_iter()
        .zip(paths.into_iter().chain(std::iter::repeat(PathBuf::new())))
        .collect();
    Ok(ObjFile { shapes, materials })
}

fn shape_of(model: tobj::Model, default_name: &str) -> ObjShape {
    let mesh = model.mesh;
    let vec3s = |v: &[f32]| {
        v.chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect::<Vec<_>>()
    };
    let indices = mesh
        .indices
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let name = if model.name.is_empty() || model.name == "unnamed_object" {
        default_name.to_owned()
    } else {
        model.name
    };
    ObjShape {
        name,
        positions: vec3s(&mesh.positions),
        normals: vec3s(&mesh.normals),
        indices,
        texcoords: mesh
            .texcoords
            .chunks_exact(2)
            .map(|c| Vec2::new(c[0], c[1]))
            .collect(),
        material: mesh.material_id,
    }
}

/// Read one MTL library.
fn read_mtl(
    path: &Path,
    files: &dyn FileSource,
) -> Result<(Vec<tobj::Material>, MaterialNames), SceneError> {
    let bytes = files
        .read(path)
        .map_err(|e| SceneError::file(path, format!("cannot read MTL file: {e}")))?;
    check_mtl_colours(path, &bytes)?;
    let (newlines, partial) = (Cell::new(0), Cell::new(false));
    let mut reader = LineCounter::new(&bytes, &newlines, &partial);
    let loaded = guard_parser(|| tobj::load_mtl_buf(&mut reader));
    let at = || current_line(&newlines, &partial);
    match loaded {
        Some(result) => result.map_err(|e| SceneError::line(path, at(), e.to_string())),
        None => Err(SceneError::line(
            path,
            at(),
            "the MTL parser failed on this line",
        )),
    }
}

/// Run one of tobj's parsers, turning a panic inside it into `None`.
///
/// tobj 4.0.5 unwraps on some malformed input (for example a colour with fewer than three
/// numbers). The known cases are checked before parsing so that they get a precise message; this
/// guard is the backstop that keeps any other case from crashing a render. The closure only
/// reads its input and writes tobj's own result, which is discarded after a panic, so no
/// broken state is observable afterwards.
fn guard_parser<T>(parse: impl FnOnce() -> T) -> Option<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(parse)).ok()
}

/// tobj panics on `Ka`/`Kd`/`Ks`/`Ke` with fewer than three values: refuse them first.
fn check_mtl_colours(path: &Path, bytes: &[u8]) -> Result<(), SceneError> {
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = String::from_utf8_lossy(raw);
        let mut words = line.split_whitespace();
        if let Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")) = words.next() {
            let values = words.count();
            if values < 3 {
                return Err(SceneError::line(
                    path,
                    i + 1,
                    format!("`{key}` needs three numbers (r g b), found {values}"),
                ));
            }
        }
    }
    Ok(())
}

/// tobj's map from material names to indices.
type MaterialNames = std::collections::HashMap<String, usize>;

/// Counts of the OBJ elements seen so far, for checking face references.
#[derive(Default)]
struct ElementCounts {
    v: usize,
    vt: usize,
    vn: usize,
}

/// Check every face's references against the elements declared before it, and reject line and
/// point elements, so errors name their line (tobj reports range errors only per object).
fn check_elements(path: &Path, bytes: &[u8]) -> Result<(), SceneError> {
    let mut counts = ElementCounts::default();
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = String::from_utf8_lossy(raw);
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => counts.v += 1,
            Some("vt") => counts.vt += 1,
            Some("vn") => counts.vn += 1,
            Some("f") => check_face(words, &counts)
                .map_err(|message| SceneError::line(path, i + 1, message))?,
            Some(kind @ ("l" | "p")) => {
                return Err(SceneError::line(
                    path,
                    i + 1,
                    format!(
                        "`{kind}` elements (lines and points) have no area and are not supported"
                    ),
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

fn check_face<'a>(
    words: impl Iterator<Item = &'a str>,
    counts: &ElementCounts,
) -> Result<(), String> {
    let mut corners = 0;
    for word in words {
        corners += 1;
        let mut parts = word.split('/');
        let names = [
            ("vertex", counts.v),
            ("texture coordinate", counts.vt),
            ("normal", counts.vn),
        ];
        for (part, (what, count)) in parts.by_ref().zip(names) {
            if part.is_empty() && what != "vertex" {
                continue;
            }
            check_reference(part, what, count)?;
        }
    }
    if corners < 3 {
        return Err(format!(
            "a face needs at least 3 vertices, this one has {corners}"
        ));
    }
    Ok(())
}

fn check_reference(part: &str, what: &str, count: usize) -> Result<(), String> {
    let index: i64 = part
        .parse()
        .map_err(|_| format!("`{part}` is not a valid {what} index"))?;
    let in_range = match index {
        0 => false,
        i if i > 0 => i as u64 <= count as u64,
        i => i.unsigned_abs() <= count as u64,
    };
    if in_range {
        Ok(())
    } else {
        Err(format!(
            "{what} index {index} is out of range: {count} defined so far"
        ))
    }
}
