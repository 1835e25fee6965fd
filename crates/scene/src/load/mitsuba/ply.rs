//! A small PLY reader (ascii, binary little- and big-endian) for triangle meshes: the `vertex`
//! element's `x y z` (and `nx ny nz` when all three are present, and texture coordinates
//! under the names Mitsuba 3.9.1 reads: `u v`, `s t` or `texture_u texture_v`) and the
//! `face` element's
//! `vertex_indices` (or `vertex_index`) lists, fan-triangulated. Other elements and properties
//! are read past. Every read is bounds-checked, and counts are checked against the bytes left
//! before anything is allocated.
//!
//! (ply-rs, the usual crate, was last released in 2018; this covers the subset meshes use.)

use crate::error::SceneError;
use glam::{Vec2, Vec3};
use std::path::Path;

/// A PLY mesh in its own coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlyMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals (empty when the file has none).
    pub normals: Vec<Vec3>,
    /// Triangles (polygons fan-triangulated).
    pub indices: Vec<[u32; 3]>,
    /// Vertex texture coordinates, as stored (empty when the file has none).
    pub texcoords: Vec<Vec2>,
}

/// The names a PLY file may give its texture coordinates, as Mitsuba 3.9.1's ply plugin reads
/// them (it warns about and ignores `texture_s`/`texture_t`, and so does this reader).
const TEXCOORD_NAMES: [(&str, &str); 3] = [("u", "v"), ("s", "t"), ("texture_u", "texture_v")];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Ascii,
    Little,
    Big,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    /// Decode one value from exactly `self.size()` bytes.
    fn decode(self, b: &[u8], format: Format) -> f64 {
        macro_rules! num {
            ($t:ty) => {{
                let a = b.try_into().expect("caller passes size() bytes");
                (if format == Format::Big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }};
        }
        match self {
            Self::I8 => num!(i8),
            Self::U8 => num!(u8),
            Self::I16 => num!(i16),
            Self::U16 => num!(u16),
            Self::I32 => num!(i32),
            Self::U32 => num!(u32),
            Self::F32 => num!(f32),
            Self::F64 => num!(f64),
        }
    }
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    /// `Some(count type)` for a list.
    list: Option<Scalar>,
    value: Scalar,
}

#[derive(Clone, Debug)]
struct ElementDecl {
    name: String,
    count: usize,
    properties: Vec<Property>,
    line: usize,
}

/// Read the PLY file `path` from `bytes`.
pub fn read_ply(path: &Path, bytes: &[u8]) -> Result<PlyMesh, SceneError> {
    let (format, elements, body, header_lines) = header(path, bytes)?;
    let mut body = Body {
        path,
        bytes,
        at: body,
        format,
        line: header_lines,
    };
    let mut mesh = PlyMesh::default();
    for e in &elements {
        match e.name.as_str() {
            "vertex" => vertices(&mut body, e, &mut mesh)?,
            "face" => faces(&mut body, e, &mut mesh)?,
            _ => {
                body.check_count(e)?;
                for row in 0..e.count {
                    for p in &e.properties {
                        body.property(p, e, row)?;
                    }
                }
            }
        }
    }
    let n = mesh.positions.len();
    if let Some((t, bad)) = mesh
        .indices
        .iter()
        .enumerate()
        .find_map(|(t, tri)| tri.iter().find(|&&i| i as usize >= n).map(|&i| (t, i)))
    {
        return Err(SceneError::file(
            path,
            format!("triangle {t} refers to vertex {bad}, but the file has {n} vertices"),
        ));
    }
    Ok(mesh)
}

type Header = (Format, Vec<ElementDecl>, usize, usize);

fn header(path: &Path, bytes: &[u8]) -> Result<Header, SceneError> {
    let mut at = 0;
    let mut line = 0;
    let mut format = None;
    let mut elements: Vec<ElementDecl> = Vec::new();
    loop {
        let rest = &bytes[at..];
        let end = rest
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| SceneError::file(path, "the PLY header has no `end_header` line"))?;
        line += 1;
        let text = String::from_utf8_lossy(&rest[..end]);
        at += end + 1;
        let err = |m: String| SceneError::line(path, line, m);
        let words: Vec<&str> = text.split_whitespace().collect();
        if line == 1 {
            if words != ["ply"] {
                return Err(err("not a PLY file: the first line must be `ply`".into()));
            }
            continue;
        }
        match words.as_slice() {
            ["format", f, _version] => {
                format = Some(match *f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Little,
                    "binary_big_endian" => Format::Big,
                    other => return Err(err(format!("unknown PLY format `{other}`"))),
                });
            }
            ["comment", ..] | ["obj_info", ..] | [] => {}
            ["element", name, count] => {
                let count = count
                    .parse::<usize>()
                    .map_err(|_| err(format!("`{count}` is not an element count")))?;
                elements.push(ElementDecl {
                    name: (*name).to_owned(),
                    count,
                    properties: Vec::new(),
                    line,
                });
            }
            ["property", "list", count, value, name] => {
                let (Some(c), Some(v)) = (Scalar::parse(count), Scalar::parse(value)) else {
                    return Err(err(format!("unknown list types `{count} {value}`")));
                };
                if matches!(c, Scalar::F32 | Scalar::F64) {
                    return Err(err("a list count must be an integer type".into()));
                }
                push_property(&mut elements, line, path, name, Some(c), v)?;
            }
            ["property", ty, name] => {
                let v = Scalar::parse(ty)
                    .ok_or_else(|| err(format!("unknown property type `{ty}`")))?;
                push_property(&mut elements, line, path, name, None, v)?;
            }
            ["end_header"] => break,
            _ => return Err(err(format!("unexpected PLY header line `{}`", text.trim()))),
        }
    }
    let format =
        format.ok_or_else(|| SceneError::file(path, "the PLY header has no `format` line"))?;
    Ok((format, elements, at, line))
}

fn push_property(
    elements: &mut [ElementDecl],
    line: usize,
    path: &Path,
    name: &str,
    list: Option<Scalar>,
    value: Scalar,
) -> Result<(), SceneError> {
    let e = elements
        .last_mut()
        .ok_or_else(|| SceneError::line(path, line, "a `property` line before any `element`"))?;
    e.properties.push(Property {
        name: name.to_owned(),
        list,
        value,
    });
    Ok(())
}

/// The data after the header, read row by row.
struct Body<'a> {
    path: &'a Path,
    bytes: &'a [u8],
    at: usize,
    format: Format,
    /// Ascii: the line of the last row read.
    line: usize,
}

/// One row's values, ascii or binary.
struct Row {
    values: Vec<f64>,
}

impl Body<'_> {
    fn end_error(&self, e: &ElementDecl, row: usize) -> SceneError {
        SceneError::file(
            self.path,
            format!(
                "the file ends inside `{}` row {row} of {} (declared at header line {})",
                e.name, e.count, e.line
            ),
        )
    }

    /// Check that `count` rows of at least one byte each can still follow.
    fn check_count(&self, e: &ElementDecl) -> Result<(), SceneError> {
        let min_row = if self.format == Format::Ascii {
            1
        } else {
            e.properties
                .iter()
                .map(|p| p.list.unwrap_or(p.value).size())
                .sum::<usize>()
                .max(1)
        };
        let left = self.bytes.len() - self.at;
        if e.count.saturating_mul(min_row) > left && e.count > 0 {
            return Err(self.end_error(e, left / min_row));
        }
        Ok(())
    }

    /// Read one row of `e`: every scalar property's value, and for lists the items in order.
    fn row(&mut self, e: &ElementDecl, row: usize) -> Result<Row, SceneError> {
        if self.format == Format::Ascii {
            return self.ascii_row(e, row);
        }
        let mut values = Vec::with_capacity(e.properties.len());
        for p in &e.properties {
            values.extend(self.property(p, e, row)?);
        }
        Ok(Row { values })
    }

    fn ascii_row(&mut self, e: &ElementDecl, row: usize) -> Result<Row, SceneError> {
        loop {
            let rest = &self.bytes[self.at..];
            if rest.is_empty() {
                return Err(self.end_error(e, row));
            }
            let end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
            let text = String::from_utf8_lossy(&rest[..end]).into_owned();
            self.at += (end + 1).min(rest.len());
            self.line += 1;
            if text.trim().is_empty() {
                continue;
            }
            let numbers = text
                .split_whitespace()
                .map(|w| w.parse::<f64>())
                .collect::<Result<Vec<_>, _>>()
                .map_err(|_| {
                    SceneError::line(
                        self.path,
                        self.line,
                        format!("`{}` row {row}: not numbers", e.name),
                    )
                })?;
            return Ok(Row { values: numbers });
        }
    }

    /// Read one property of one binary row (or, for ascii rows skipped whole, one row).
    fn property(
        &mut self,
        p: &Property,
        e: &ElementDecl,
        row: usize,
    ) -> Result<Vec<f64>, SceneError> {
        if self.format == Format::Ascii {
            // Rows are whole lines: skipping an element reads each line once, on its first
            // property.
            if std::ptr::eq(p, &e.properties[0]) {
                self.ascii_row(e, row)?;
            }
            return Ok(Vec::new());
        }
        let mut out = Vec::new();
        let n = match p.list {
            Some(c) => {
                let n = self.scalar(c, e, row)?;
                if !(n >= 0.0) {
                    return Err(SceneError::file(
                        self.path,
                        format!("`{}` row {row}: a list has negative length {n}", e.name),
                    ));
                }
                out.push(n);
                n as usize
            }
            None => 1,
        };
        if n.saturating_mul(p.value.size()) > self.bytes.len() - self.at {
            return Err(self.end_error(e, row));
        }
        for _ in 0..n {
            out.push(self.scalar(p.value, e, row)?);
        }
        Ok(out)
    }

    fn scalar(&mut self, s: Scalar, e: &ElementDecl, row: usize) -> Result<f64, SceneError> {
        let end = self.at + s.size();
        let b = self
            .bytes
            .get(self.at..end)
            .ok_or_else(|| self.end_error(e, row))?;
        self.at = end;
        Ok(s.decode(b, self.format))
    }
}

fn vertices(body: &mut Body, e: &ElementDecl, mesh: &mut PlyMesh) -> Result<(), SceneError> {
    let index = |n: &str| {
        e.properties
            .iter()
            .position(|p| p.name == n && p.list.is_none())
    };
    let (Some(x), Some(y), Some(z)) = (index("x"), index("y"), index("z")) else {
        return Err(SceneError::line(
            body.path,
            e.line,
            "the `vertex` element needs scalar `x`, `y` and `z` properties",
        ));
    };
    if e.properties.iter().any(|p| p.list.is_some()) {
        return Err(SceneError::line(
            body.path,
            e.line,
            "list properties on `vertex` are not supported",
        ));
    }
    let normal = match (index("nx"), index("ny"), index("nz")) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    let texcoord = TEXCOORD_NAMES
        .iter()
        .find_map(|&(u, v)| Some([index(u)?, index(v)?]));
    body.check_count(e)?;
    for row in 0..e.count {
        let r = body.row(e, row)?;
        let get = |i: usize| r.values.get(i).copied();
        let wrong = || {
            SceneError::line(
                body.path,
                body.line.max(e.line),
                format!(
                    "`vertex` row {row} has {} values, the header declares {}",
                    r.values.len(),
                    e.properties.len()
                ),
            )
        };
        if r.values.len() != e.properties.len() {
            return Err(wrong());
        }
        let p = Vec3::new(
            get(x).unwrap_or(0.0) as f32,
            get(y).unwrap_or(0.0) as f32,
            get(z).unwrap_or(0.0) as f32,
        );
        if !p.is_finite() {
            return Err(SceneError::file(
                body.path,
                format!("vertex {row} is not finite: {p}"),
            ));
        }
        mesh.positions.push(p);
        if let Some([a, b, c]) = normal {
            let n = Vec3::new(r.values[a] as f32, r.values[b] as f32, r.values[c] as f32);
            mesh.normals
                .push(if n.is_finite() { n } else { Vec3::ZERO });
        }
        if let Some([a, b]) = texcoord {
            let uv = Vec2::new(r.values[a] as f32, r.values[b] as f32);
            if !uv.is_finite() {
                return Err(SceneError::file(
                    body.path,
                    format!("the texture coordinates of vertex {row} are not finite: {uv}"),
                ));
            }
            mesh.texcoords.push(uv);
        }
    }
    Ok(())
}

fn faces(body: &mut Body, e: &ElementDecl, mesh: &mut PlyMesh) -> Result<(), SceneError> {
    let Some(list) = e
        .properties
        .iter()
        .position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index"))
    else {
        return Err(SceneError::line(
            body.path,
            e.line,
            "the `face` element needs a `vertex_indices` list",
        ));
    };
    body.check_count(e)?;
    for row in 0..e.count {
        let values = if body.format == Format::Ascii {
            body.ascii_row(e, row)?.values
        } else {
            let mut values = Vec::new();
            for (i, p) in e.properties.iter().enumerate() {
                let v = body.property(p, e, row)?;
                if i == list {
                    values = v;
                }
            }
            values
        };
        // Ascii rows: the list comes first in every mesh writer we know; find it by position.
        let start = if body.format == Format::Ascii {
            e.properties[..list]
                .iter()
                .map(|p| if p.list.is_some() { usize::MAX } else { 1 })
                .try_fold(0usize, |a, b| a.checked_add(b))
                .filter(|&s| s != usize::MAX)
                .ok_or_else(|| {
                    SceneError::line(body.path, e.line, "a list before `vertex_indices` in ascii")
                })?
        } else {
            0
        };
        let bad = |m: String| {
            let line = if body.format == Format::Ascii {
                body.line
            } else {
                e.line
            };
            SceneError::line(body.path, line, format!("`face` row {row}: {m}"))
        };
        let count = *values
            .get(start)
            .ok_or_else(|| bad("has no vertex list".into()))?;
        let left = values.len() - start - 1;
        if !(count >= 3.0 && count.fract() == 0.0) {
            return Err(bad(format!("a face needs 3 or more vertices, has {count}")));
        }
        if count > left as f64 {
            return Err(bad(format!("declares {count} vertices but has {left}")));
        }
        let n = count as usize;
        let items = &values[start + 1..start + 1 + n];
        let idx = items
            .iter()
            .map(|&v| {
                if v >= 0.0 && v <= u32::MAX as f64 && v.fract() == 0.0 {
                    Ok(v as u32)
                } else {
                    Err(bad(format!("`{v}` is not a vertex index")))
                }
            })
            .collect::<Result<Vec<u32>, _>>()?;
        for k in 1..n - 1 {
            mesh.indices.push([idx[0], idx[k], idx[k + 1]]);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASCII: &str = "ply\nformat ascii 1.0\ncomment a quad\nelement vertex 4\n\
property float x\nproperty float y\nproperty float z\nelement face 1\n\
property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

    fn binary(big: bool) -> Vec<u8> {
        let name = if big { "big" } else { "little" };
        let mut b = format!(
            "ply\nformat binary_{name}_endian 1.0\nelement vertex 3\nproperty float x\n\
property float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
        )
        .into_bytes();
        let f = |b: &mut Vec<u8>, v: f32| {
            b.extend(if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            })
        };
        for p in [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            for v in p {
                f(&mut b, v);
            }
            for v in [0.0, 0.0, 1.0] {
                f(&mut b, v);
            }
        }
        b.push(3);
        for i in [0u32, 1, 2] {
            b.extend(if big {
                i.to_be_bytes()
            } else {
                i.to_le_bytes()
            });
        }
        b
    }

    #[test]
    fn ascii_quads_are_fan_triangulated() {
        let m = read_ply(Path::new("q.ply"), ASCII.as_bytes()).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(m.normals.is_empty());
        assert!(m.texcoords.is_empty());
    }

    #[test]
    fn texture_coordinates_are_read_under_each_name() {
        for (u, v) in TEXCOORD_NAMES {
            let text = format!(
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nproperty float {u}\nproperty float {v}\nelement face 1\n\
property list uchar int vertex_indices\nend_header\n0 0 0 0.1 0.2\n1 0 0 0.3 0.4\n\
0 1 0 0.5 0.6\n3 0 1 2\n"
            );
            let m = read_ply(Path::new("uv.ply"), text.as_bytes()).unwrap();
            assert_eq!(
                m.texcoords,
                [
                    Vec2::new(0.1, 0.2),
                    Vec2::new(0.3, 0.4),
                    Vec2::new(0.5, 0.6)
                ],
                "{u} {v}"
            );
        }
        let nan = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
property float z\nproperty float u\nproperty float v\nend_header\n0 0 0 nan 0\n";
        let e = read_ply(Path::new("uv.ply"), nan.as_bytes()).unwrap_err();
        assert!(e.message.contains("texture coordinates"), "{e}");
    }

    #[test]
    fn both_binary_byte_orders_read_the_same_mesh() {
        let little = read_ply(Path::new("t.ply"), &binary(false)).unwrap();
        let big = read_ply(Path::new("t.ply"), &binary(true)).unwrap();
        assert_eq!(little, big);
        assert_eq!(little.positions[1], Vec3::X);
        assert_eq!(little.normals, vec![Vec3::Z; 3]);
        assert_eq!(little.indices, vec![[0, 1, 2]]);
    }

    #[test]
    fn truncated_and_malformed_files_are_errors() {
        let b = binary(false);
        let header = b.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        for cut in [b.len() - 1, b.len() - 13, header + 5] {
            let e = read_ply(Path::new("t.ply"), &b[..cut]).unwrap_err();
            assert!(e.message.contains("ends inside"), "{cut}: {e}");
        }
        let bad_index = ASCII.replace("4 0 1 2 3", "3 0 1 9");
        let e = read_ply(Path::new("q.ply"), bad_index.as_bytes()).unwrap_err();
        assert!(e.message.contains("vertex 9"), "{e}");
        let huge = ASCII.replace("element vertex 4", "element vertex 99999999999");
        assert!(read_ply(Path::new("q.ply"), huge.as_bytes()).is_err());
        let e = read_ply(
            Path::new("q.ply"),
            b"ply\nformat ascii 1.0\nelement vertex x\n",
        )
        .unwrap_err();
        assert_eq!(e.location, crate::error::Location::Line(3), "{e}");
    }
}
