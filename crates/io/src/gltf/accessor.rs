//! Reading accessors by hand, every byte range checked, so that no input makes the reader
//! panic or read past a buffer (`gltf`'s own reader asserts on a byte stride smaller than an
//! element and overflows on a count of 0).

use std::path::Path;

use glam::{Vec2, Vec3, Vec4};
use gltf::accessor::{DataType, Dimensions};

use super::file::{invalid, unsupported};
use crate::error::LoadError;

/// Where an accessor is used, for error messages: e.g. `mesh "box" primitive 0: POSITION`.
pub(super) struct Use<'a> {
    pub(super) path: &'a Path,
    pub(super) place: &'a str,
    pub(super) attribute: &'a str,
}

impl Use<'_> {
    fn table(&self, accessor: &gltf::Accessor<'_>) -> String {
        format!(
            "{}: {} (accessors[{}])",
            self.place,
            self.attribute,
            accessor.index()
        )
    }
}

/// The bytes of each of `accessor.count()` elements of `size` bytes, and the stride.
fn elements<'b>(
    at: &Use<'_>,
    accessor: &gltf::Accessor<'_>,
    buffers: &'b [Vec<u8>],
    size: usize,
) -> Result<(&'b [u8], usize), LoadError> {
    let table = || at.table(accessor);
    if accessor.sparse().is_some() {
        return Err(unsupported(
            at.path,
            format!("{}: sparse accessor", table()),
        ));
    }
    let Some(view) = accessor.view() else {
        return Err(invalid(at.path, table(), "bufferView", "missing"));
    };
    let count = accessor.count();
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(invalid(
            at.path,
            table(),
            "byteStride",
            format!("{stride} is less than the element size {size}"),
        ));
    }
    let buffer = &buffers[view.buffer().index()];
    let view_end = view.offset().checked_add(view.length());
    let Some(bytes) = view_end.and_then(|end| buffer.get(view.offset()..end)) else {
        return Err(invalid(
            at.path,
            format!("bufferViews[{}]", view.index()),
            "byteLength",
            format!(
                "bytes {}..+{} lie outside buffer {} of {} bytes",
                view.offset(),
                view.length(),
                view.buffer().index(),
                buffer.len()
            ),
        ));
    };
    if count == 0 {
        return Ok((&[], stride));
    }
    let end = (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(size))
        .and_then(|n| n.checked_add(accessor.offset()));
    match end {
        Some(end) if end <= bytes.len() => Ok((&bytes[accessor.offset()..end], stride)),
        _ => Err(invalid(
            at.path,
            table(),
            "count",
            format!(
                "{count} elements of {size} bytes every {stride} from byte {} do not fit in buffer view {} of {} bytes",
                accessor.offset(),
                view.index(),
                bytes.len()
            ),
        )),
    }
}

fn le_u32(b: &[u8]) -> u32 {
    u32::from_le_bytes([b[0], b[1], b[2], b[3]])
}

/// Reads a `VEC3` of `FLOAT` accessor (the only type the core specification allows for
/// `POSITION`; quantized positions need `KHR_mesh_quantization`, which is not supported).
pub(super) fn read_vec3(
    at: &Use<'_>,
    accessor: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
) -> Result<Vec<Vec3>, LoadError> {
    if accessor.data_type() != DataType::F32 || accessor.dimensions() != Dimensions::Vec3 {
        return Err(unsupported(
            at.path,
            format!(
                "{}: {:?} of {:?} (only VEC3 of FLOAT)",
                at.table(accessor),
                accessor.dimensions(),
                accessor.data_type()
            ),
        ));
    }
    let (bytes, stride) = elements(at, accessor, buffers, 12)?;
    Ok((0..accessor.count())
        .map(|i| {
            let e = &bytes[i * stride..i * stride + 12];
            Vec3::new(
                f32::from_bits(le_u32(e)),
                f32::from_bits(le_u32(&e[4..])),
                f32::from_bits(le_u32(&e[8..])),
            )
        })
        .collect())
}

/// Reads a `VEC2` accessor of `FLOAT`, or of normalized unsigned bytes or shorts (`c / 255`,
/// `c / 65535`): `TEXCOORD_n`.
pub(super) fn read_vec2(
    at: &Use<'_>,
    accessor: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
) -> Result<Vec<Vec2>, LoadError> {
    let v = read_normalized(at, accessor, buffers, &[Dimensions::Vec2])?;
    Ok(v.into_iter().map(|c| Vec2::new(c[0], c[1])).collect())
}

/// Reads a `VEC3` or `VEC4` accessor of `FLOAT`, or of normalized unsigned bytes or shorts:
/// `COLOR_n`, as RGBA (a `VEC3`'s alpha is 1).
pub(super) fn read_color(
    at: &Use<'_>,
    accessor: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
) -> Result<Vec<Vec4>, LoadError> {
    let v = read_normalized(at, accessor, buffers, &[Dimensions::Vec3, Dimensions::Vec4])?;
    Ok(v.into_iter().map(Vec4::from_array).collect())
}

/// Reads an accessor of one of the `dimensions`, of `FLOAT` or normalized `UNSIGNED_BYTE` or
/// `UNSIGNED_SHORT` components (the types the core specification allows for texture
/// coordinates and colours), each element padded to four components with `(0, 0, 0, 1)`.
fn read_normalized(
    at: &Use<'_>,
    accessor: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
    dimensions: &[Dimensions],
) -> Result<Vec<[f32; 4]>, LoadError> {
    let n = match accessor.dimensions() {
        d if !dimensions.contains(&d) => {
            return Err(invalid(
                at.path,
                at.table(accessor),
                "type",
                format!("{d:?} (expected one of {dimensions:?})"),
            ));
        }
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        _ => 4,
    };
    let size = match accessor.data_type() {
        DataType::F32 => 4,
        DataType::U8 if accessor.normalized() => 1,
        DataType::U16 if accessor.normalized() => 2,
        other => {
            return Err(unsupported(
                at.path,
                format!(
                    "{}: {other:?} components{} (only FLOAT, or normalized UNSIGNED_BYTE or \
                     UNSIGNED_SHORT; quantized attributes need KHR_mesh_quantization)",
                    at.table(accessor),
                    if accessor.normalized() {
                        ", normalized"
                    } else {
                        ""
                    }
                ),
            ));
        }
    };
    let (bytes, stride) = elements(at, accessor, buffers, n * size)?;
    Ok((0..accessor.count())
        .map(|i| {
            let e = &bytes[i * stride..];
            let mut v = [0.0, 0.0, 0.0, 1.0];
            for (k, c) in v.iter_mut().take(n).enumerate() {
                let b = &e[k * size..];
                *c = match size {
                    1 => f32::from(b[0]) / 255.0,
                    2 => f32::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0,
                    _ => f32::from_bits(le_u32(b)),
                };
            }
            v
        })
        .collect())
}

/// Reads a `SCALAR` accessor of unsigned bytes, shorts or ints as `u32` indices.
pub(super) fn read_indices(
    at: &Use<'_>,
    accessor: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
) -> Result<Vec<u32>, LoadError> {
    let size = match accessor.data_type() {
        DataType::U8 => 1,
        DataType::U16 => 2,
        DataType::U32 => 4,
        other => {
            return Err(invalid(
                at.path,
                at.table(accessor),
                "componentType",
                format!("{other:?} (indices are unsigned byte, short or int)"),
            ));
        }
    };
    if accessor.dimensions() != Dimensions::Scalar {
        return Err(invalid(
            at.path,
            at.table(accessor),
            "type",
            format!("{:?} (indices are SCALAR)", accessor.dimensions()),
        ));
    }
    let (bytes, stride) = elements(at, accessor, buffers, size)?;
    Ok((0..accessor.count())
        .map(|i| {
            let e = &bytes[i * stride..];
            match size {
                1 => u32::from(e[0]),
                2 => u32::from(u16::from_le_bytes([e[0], e[1]])),
                _ => le_u32(e),
            }
        })
        .collect())
}
