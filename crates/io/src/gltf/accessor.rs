//! Reading accessors by hand, every byte range checked, so that no input makes the reader
//! panic or read past a buffer (`gltf`'s own reader asserts on a byte stride smaller than an
//! element and overflows on a count of 0).

use std::path::Path;

use glam::Vec3;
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
