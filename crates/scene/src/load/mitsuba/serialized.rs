//! Mitsuba's `serialized` mesh files, as Mitsuba 3.9.1's `serialized` plugin reads them.
//!
//! The layout (little-endian throughout): each mesh is a `u16` identifier `0x041C`, a `u16`
//! version (3 or 4), then one zlib stream (RFC 1950) holding a `u32` flag word, in version 4
//! a NUL-terminated name, `u64` vertex and triangle counts, the positions, the normals (flag
//! `0x0001`), the texture coordinates (`0x0002`), the vertex colours (`0x0008`; read past, as
//! Mitsuba does) as `f32` or, with flag `0x2000`, `f64`, and the triangles as `u32` index
//! triples. Meshes are concatenated; the file ends with a dictionary of each mesh's byte
//! offset (`u64` in version 4, `u32` in version 3) and a `u32` mesh count, read when the
//! `shape_index` is not 0. Flag `0x0010` (face normals) is ignored, as Mitsuba 3 ignores it:
//! only the plugin's `face_normals` parameter drops the normals.
//!
//! Hostile input: every offset and count is checked against the bytes actually there. The
//! counts declare how many bytes the stream inflates to; that is refused before anything is
//! allocated if it exceeds what the compressed bytes can hold (DEFLATE expands at most 1032:1),
//! and the inflate is read through a limit of exactly that length, growing its buffer only
//! as data arrives, so a lying count costs at most the data really present.

use flate2::read::ZlibDecoder;
use glam::{Vec2, Vec3};
use std::io::Read;

/// The identifier every mesh in a `serialized` file starts with.
pub const SERIALIZED_HEADER: u16 = 0x041C;

/// The most a DEFLATE stream can expand: a 258-byte match costs at least two bits, so 1032
/// output bytes per input byte (zlib's `deflateBound` notes the same ratio).
const MAX_INFLATE_RATIO: u64 = 1032;

/// The longest mesh name read (version 4 names are NUL-terminated).
const MAX_NAME_BYTES: usize = 4096;

const HAS_NORMALS: u32 = 0x0001;
const HAS_TEXCOORDS: u32 = 0x0002;
const HAS_COLORS: u32 = 0x0008;
const FACE_NORMALS: u32 = 0x0010;
const DOUBLE_PRECISION: u32 = 0x2000;

/// One mesh of a `serialized` file, in its own coordinates.
///
/// Invariant: `normals` and `texcoords` are empty or have one entry per position; every index
/// is below `positions.len()`; positions and texture coordinates are finite (a non-finite
/// normal is stored as zero, as the PLY reader does).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SerializedMesh {
    /// The mesh's name (version 4; empty in version 3).
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals, or empty when the file has none.
    pub normals: Vec<Vec3>,
    /// Vertex texture coordinates, or empty.
    pub texcoords: Vec<Vec2>,
    /// Triangles.
    pub indices: Vec<[u32; 3]>,
    /// Whether the file sets the face-normals flag (`0x0010`; Mitsuba 3 ignores it).
    pub face_normals_flag: bool,
}

/// Read mesh `shape_index` of the `serialized` file `bytes`. The error says what is wrong;
/// the caller names the file and the line that loads it.
pub fn read_serialized(bytes: &[u8], shape_index: u32) -> Result<SerializedMesh, String> {
    let version = header(bytes, 0)?;
    let offset = if shape_index == 0 {
        0
    } else {
        mesh_offset(bytes, version, shape_index)?
    };
    if offset != 0 && header(bytes, offset)? != version {
        return Err(format!(
            "mesh {shape_index} (at byte {offset}) has version {}, the file's first mesh {version}",
            header(bytes, offset)?
        ));
    }
    let compressed = &bytes[offset + 4..];
    let mut z = ZlibDecoder::new(compressed);
    let mut head = Head {
        z: &mut z,
        shape_index,
    };
    let flags = u32::from_le_bytes(head.take::<4>("the flag word")?);
    let name = if version == 4 {
        head.name()?
    } else {
        String::new()
    };
    let vertices = u64::from_le_bytes(head.take::<8>("the vertex count")?);
    let triangles = u64::from_le_bytes(head.take::<8>("the triangle count")?);
    if vertices > u64::from(u32::MAX) {
        return Err(format!(
            "mesh {shape_index} declares {vertices} vertices, more than 32-bit indices reach"
        ));
    }
    let float = if flags & DOUBLE_PRECISION != 0 { 8 } else { 4 };
    let per_vertex = 3
        + 3 * u64::from(flags & HAS_NORMALS != 0)
        + 2 * u64::from(flags & HAS_TEXCOORDS != 0)
        + 3 * u64::from(flags & HAS_COLORS != 0);
    let declared = vertices
        .checked_mul(per_vertex * float)
        .and_then(|v| triangles.checked_mul(12).and_then(|t| v.checked_add(t)));
    let limit = (compressed.len() as u64).saturating_mul(MAX_INFLATE_RATIO);
    let counts = format!("{vertices} vertices and {triangles} triangles");
    let declared = match declared {
        Some(d) if d <= limit => d,
        _ => {
            return Err(format!(
                "mesh {shape_index} declares {counts}, more data than its {} compressed bytes \
                 can hold",
                compressed.len()
            ));
        }
    };
    let mut data = Vec::new();
    z.by_ref()
        .take(declared)
        .read_to_end(&mut data)
        .map_err(|e| format!("mesh {shape_index}: corrupt or truncated zlib stream: {e}"))?;
    if (data.len() as u64) < declared {
        return Err(format!(
            "mesh {shape_index}: the compressed stream ends after {} of the {declared} bytes \
             its {counts} need (truncated, or the counts are wrong)",
            data.len()
        ));
    }
    decode(&data, flags, vertices as usize, triangles as usize, name)
        .map_err(|e| format!("mesh {shape_index}: {e}"))
}

/// The version of the mesh header at `at`, checked.
fn header(bytes: &[u8], at: usize) -> Result<u16, String> {
    let h = bytes
        .get(at..at.saturating_add(4))
        .ok_or_else(|| format!("the file ends inside the mesh header at byte {at}"))?;
    let id = u16::from_le_bytes([h[0], h[1]]);
    let version = u16::from_le_bytes([h[2], h[3]]);
    if id != SERIALIZED_HEADER {
        return Err(format!(
            "not a Mitsuba serialized mesh: the identifier at byte {at} is {id:#06x}, not \
             {SERIALIZED_HEADER:#06x}"
        ));
    }
    if version != 3 && version != 4 {
        return Err(format!(
            "serialized version {version} at byte {at} is not supported (3 and 4 are)"
        ));
    }
    Ok(version)
}

/// The byte offset of mesh `index`, from the dictionary at the end of the file.
fn mesh_offset(bytes: &[u8], version: u16, index: u32) -> Result<usize, String> {
    let n = bytes.len();
    let count = u32::from_le_bytes(
        bytes[n.saturating_sub(4)..]
            .try_into()
            .map_err(|_| "the file is too short for its mesh dictionary".to_owned())?,
    );
    if index >= count {
        return Err(format!(
            "shape_index {index} is out of range: the file's dictionary lists {count} meshes"
        ));
    }
    let entry: usize = if version == 4 { 8 } else { 4 };
    // Entry `index` of `count`, just before the count.
    let table = (count as usize)
        .checked_mul(entry)
        .filter(|&t| t <= n - 4)
        .ok_or_else(|| {
            format!("the dictionary's {count} entries do not fit in the file's {n} bytes")
        })?;
    let at = n - 4 - table + index as usize * entry;
    let raw = &bytes[at..at + entry];
    let offset = if version == 4 {
        u64::from_le_bytes(raw.try_into().expect("8 bytes"))
    } else {
        u64::from(u32::from_le_bytes(raw.try_into().expect("4 bytes")))
    };
    // A mesh needs its header and at least a zlib stream's 2 + 4 bytes before the dictionary.
    if offset.saturating_add(10) > (n - 4 - table) as u64 {
        return Err(format!(
            "the dictionary puts mesh {index} at byte {offset}, past the data ({} bytes)",
            n - 4 - table
        ));
    }
    Ok(offset as usize)
}

/// The uncompressed fields before the arrays, read one at a time.
struct Head<'a, 'b> {
    z: &'a mut ZlibDecoder<&'b [u8]>,
    shape_index: u32,
}

impl Head<'_, '_> {
    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut b = [0; N];
        self.z.read_exact(&mut b).map_err(|e| {
            let why = if e.kind() == std::io::ErrorKind::UnexpectedEof {
                "the stream ends there".to_owned()
            } else {
                format!("corrupt or truncated zlib stream: {e}")
            };
            format!("mesh {}: cannot read {what}: {why}", self.shape_index)
        })?;
        Ok(b)
    }

    fn name(&mut self) -> Result<String, String> {
        let mut name = Vec::new();
        loop {
            let [c] = self.take::<1>("the mesh name")?;
            if c == 0 {
                return Ok(String::from_utf8_lossy(&name).into_owned());
            }
            if name.len() == MAX_NAME_BYTES {
                return Err(format!(
                    "mesh {}: the name is longer than {MAX_NAME_BYTES} bytes (no NUL)",
                    self.shape_index
                ));
            }
            name.push(c);
        }
    }
}

/// The arrays of `data` (exactly the length the counts declare).
fn decode(
    data: &[u8],
    flags: u32,
    vertices: usize,
    triangles: usize,
    name: String,
) -> Result<SerializedMesh, String> {
    let double = flags & DOUBLE_PRECISION != 0;
    let float = if double { 8 } else { 4 };
    let mut at = 0;
    let mut floats = |dim: usize| -> Vec<f32> {
        let len = vertices * dim * float;
        let chunk = &data[at..at + len];
        at += len;
        if double {
            chunk
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")) as f32)
                .collect()
        } else {
            chunk
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
                .collect()
        }
    };
    let positions: Vec<Vec3> = floats(3).chunks_exact(3).map(Vec3::from_slice).collect();
    if let Some(v) = positions.iter().position(|p| !p.is_finite()) {
        return Err(format!("vertex {v} is not finite: {}", positions[v]));
    }
    let normals = if flags & HAS_NORMALS != 0 {
        floats(3)
            .chunks_exact(3)
            .map(|c| {
                let n = Vec3::from_slice(c);
                if n.is_finite() { n } else { Vec3::ZERO }
            })
            .collect()
    } else {
        Vec::new()
    };
    let texcoords: Vec<Vec2> = if flags & HAS_TEXCOORDS != 0 {
        floats(2).chunks_exact(2).map(Vec2::from_slice).collect()
    } else {
        Vec::new()
    };
    if let Some(v) = texcoords.iter().position(|t| !t.is_finite()) {
        return Err(format!(
            "the texture coordinates of vertex {v} are not finite: {}",
            texcoords[v]
        ));
    }
    if flags & HAS_COLORS != 0 {
        floats(3);
    }
    let mut indices = Vec::with_capacity(triangles);
    for (t, c) in data[at..].chunks_exact(12).enumerate() {
        let tri = [0, 4, 8].map(|k| u32::from_le_bytes(c[k..k + 4].try_into().expect("4 bytes")));
        if let Some(&bad) = tri.iter().find(|&&i| i as usize >= vertices) {
            return Err(format!(
                "triangle {t} refers to vertex {bad}, but the mesh has {vertices} vertices"
            ));
        }
        indices.push(tri);
    }
    Ok(SerializedMesh {
        name,
        positions,
        normals,
        texcoords,
        indices,
        face_normals_flag: flags & FACE_NORMALS != 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::Compression;
    use flate2::write::ZlibEncoder;
    use std::io::Write;

    /// One mesh's payload (before compression): a triangle, with the given flags.
    fn payload(version: u16, flags: u32, name: &str, vertices: u64, triangles: u64) -> Vec<u8> {
        let mut p = flags.to_le_bytes().to_vec();
        if version == 4 {
            p.extend(name.as_bytes());
            p.push(0);
        }
        p.extend(vertices.to_le_bytes());
        p.extend(triangles.to_le_bytes());
        let double = flags & DOUBLE_PRECISION != 0;
        let put = |p: &mut Vec<u8>, v: f32| {
            if double {
                p.extend(f64::from(v).to_le_bytes())
            } else {
                p.extend(v.to_le_bytes())
            }
        };
        let corners = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        corners.iter().flatten().for_each(|&v| put(&mut p, v));
        if flags & HAS_NORMALS != 0 {
            (0..3).for_each(|_| [0.0, 0.0, 1.0].iter().for_each(|&v| put(&mut p, v)));
        }
        if flags & HAS_TEXCOORDS != 0 {
            [0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
                .iter()
                .for_each(|&v| put(&mut p, v));
        }
        if flags & HAS_COLORS != 0 {
            (0..9).for_each(|_| put(&mut p, 0.5));
        }
        [0u32, 1, 2].iter().for_each(|i| p.extend(i.to_le_bytes()));
        p
    }

    fn zlib(data: &[u8]) -> Vec<u8> {
        let mut e = ZlibEncoder::new(Vec::new(), Compression::default());
        e.write_all(data).unwrap();
        e.finish().unwrap()
    }

    /// A file of the given meshes' payloads, with its dictionary.
    fn file(version: u16, payloads: &[Vec<u8>]) -> Vec<u8> {
        let mut f = Vec::new();
        let mut offsets = Vec::new();
        for p in payloads {
            offsets.push(f.len() as u64);
            f.extend(SERIALIZED_HEADER.to_le_bytes());
            f.extend(version.to_le_bytes());
            f.extend(zlib(p));
        }
        for o in &offsets {
            if version == 4 {
                f.extend(o.to_le_bytes());
            } else {
                f.extend((*o as u32).to_le_bytes());
            }
        }
        f.extend((offsets.len() as u32).to_le_bytes());
        f
    }

    #[test]
    fn both_versions_and_precisions_read_every_mesh() {
        let all = HAS_NORMALS | HAS_TEXCOORDS | HAS_COLORS;
        for version in [3, 4] {
            let f = file(
                version,
                &[
                    payload(version, 0, "plain", 3, 1),
                    payload(version, all | DOUBLE_PRECISION, "double", 3, 1),
                    payload(version, all | FACE_NORMALS, "single", 3, 1),
                ],
            );
            let plain = read_serialized(&f, 0).unwrap();
            assert_eq!(plain.positions[1], Vec3::X);
            assert!(plain.normals.is_empty() && plain.texcoords.is_empty());
            assert_eq!(plain.indices, [[0, 1, 2]]);
            let double = read_serialized(&f, 1).unwrap();
            let single = read_serialized(&f, 2).unwrap();
            assert_eq!(double.positions, single.positions);
            assert_eq!(double.normals, [Vec3::Z; 3]);
            assert_eq!(double.texcoords[2], Vec2::Y);
            assert!(single.face_normals_flag && !double.face_normals_flag);
            let names = if version == 4 {
                ["plain", "double"]
            } else {
                ["", ""]
            };
            assert_eq!([plain.name.as_str(), double.name.as_str()], names);
        }
    }

    #[test]
    fn hostile_files_are_errors() {
        let good = file(4, &[payload(4, HAS_NORMALS, "m", 3, 1)]);
        let err = |bytes: &[u8], index: u32| read_serialized(bytes, index).unwrap_err();
        // Truncated anywhere: an error, or (cut only in the checksum or the dictionary, which
        // mesh 0 does not need) the same mesh.
        let whole = read_serialized(&good, 0).unwrap();
        let mut errors = 0;
        for cut in 0..good.len() {
            match read_serialized(&good[..cut], 0) {
                Ok(m) => assert_eq!(m, whole, "{cut}"),
                Err(e) => {
                    errors += 1;
                    assert!(
                        ["header", "ends", "zlib", "cannot read"]
                            .iter()
                            .any(|w| e.contains(w)),
                        "{cut}: {e}"
                    );
                }
            }
        }
        assert!(errors > good.len() - 20, "{errors} of {}", good.len());
        let mut bad = good.clone();
        bad[0] = 0x1D;
        assert!(err(&bad, 0).contains("0x041d"), "{}", err(&bad, 0));
        let mut bad = good.clone();
        bad[2] = 5;
        assert!(err(&bad, 0).contains("version 5"));
        assert!(err(&good, 1).contains("out of range"));
        // A dictionary that lies about its count or its offsets.
        let mut bad = good.clone();
        let n = bad.len();
        bad[n - 4..].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(err(&bad, 7).contains("do not fit"), "{}", err(&bad, 7));
        let two = file(4, &[payload(4, 0, "a", 3, 1), payload(4, 0, "b", 3, 1)]);
        let mut bad = two.clone();
        let n = bad.len();
        bad[n - 12..n - 4].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(err(&bad, 1).contains("past the data"), "{}", err(&bad, 1));
        // Counts that lie: more vertices than the stream holds, or than memory should hold.
        let lying = file(4, &[payload(4, 0, "m", 4, 1)]);
        assert!(err(&lying, 0).contains("ends after"), "{}", err(&lying, 0));
        let huge = file(4, &[payload(4, 0, "m", 1 << 31, 1 << 40)]);
        assert!(err(&huge, 0).contains("can hold"), "{}", err(&huge, 0));
        let wide = file(4, &[payload(4, 0, "m", u64::MAX, 1)]);
        assert!(err(&wide, 0).contains("32-bit"), "{}", err(&wide, 0));
        // An index past the vertices.
        let mut p = payload(3, 0, "", 3, 1);
        let n = p.len();
        p[n - 4..].copy_from_slice(&3u32.to_le_bytes());
        assert!(err(&file(3, &[p]), 0).contains("vertex 3"));
        // Not zlib at all.
        let mut garbage = good[..4].to_vec();
        garbage.extend([0xFFu8; 64]);
        assert!(err(&garbage, 0).contains("zlib"), "{}", err(&garbage, 0));
        // A NaN position.
        let mut p = payload(4, 0, "m", 3, 1);
        let at = 4 + 2 + 16;
        p[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(err(&file(4, &[p]), 0).contains("not finite"));
    }
}
