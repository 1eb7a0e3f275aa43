//! The container: a `.gltf` JSON file or a `.glb` binary, parsed and validated into a
//! [`gltf::Document`], and its buffers, read with the same size limit as every other file.
//
// The GLB container and the buffer URIs are read here rather than by `gltf::Gltf::from_slice`
// and `gltf::import_buffers`, because those panic on some malformed inputs (a GLB header
// length below 12, a buffer URI whose percent-encoding is not UTF-8) and read external files
// without a size limit.

use std::path::{Path, PathBuf};

use gltf::json;
use gltf::json::validation::Checked;

use crate::error::{LoadError, read_file};

/// A parsed and validated glTF document with its buffers' bytes.
pub(super) struct Loaded {
    pub(super) document: gltf::Document,
    pub(super) buffers: Vec<Vec<u8>>,
}

/// Reads `path` (a `.gltf` or `.glb`), its buffers, and validates the document.
pub(super) fn load(path: &Path) -> Result<Loaded, LoadError> {
    let bytes = read_file(path)?;
    let (json_bytes, blob) = if bytes.starts_with(b"glTF") {
        split_glb(path, &bytes)?
    } else {
        (&bytes[..], None)
    };
    let root: json::Root = json::deserialize::from_slice(json_bytes)
        .map_err(|e| syntax(path, format!("glTF JSON: {e}")))?;
    precheck(path, &root)?;
    let document = gltf::Document::from_json(root).map_err(|e| validation(path, e))?;
    let buffers = read_buffers(path, &document, blob)?;
    Ok(Loaded { document, buffers })
}

fn syntax(path: &Path, message: String) -> LoadError {
    LoadError::Syntax {
        path: path.to_path_buf(),
        message,
    }
}

/// `table` / `key` / `message` as [`LoadError::Invalid`].
pub(super) fn invalid(
    path: &Path,
    table: impl Into<String>,
    key: &str,
    message: impl Into<String>,
) -> LoadError {
    LoadError::Invalid {
        path: path.to_path_buf(),
        table: table.into(),
        key: key.into(),
        message: message.into(),
    }
}

/// `what` as [`LoadError::Unsupported`].
pub(super) fn unsupported(path: &Path, what: impl Into<String>) -> LoadError {
    LoadError::Unsupported {
        path: path.to_path_buf(),
        what: what.into(),
    }
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits a GLB container into its JSON chunk and its BIN chunk (if any). Chunks of unknown
/// type after the JSON chunk are ignored, as the GLB specification asks.
fn split_glb<'a>(path: &Path, bytes: &'a [u8]) -> Result<(&'a [u8], Option<&'a [u8]>), LoadError> {
    let truncated = |what: &str| syntax(path, format!("truncated GLB: {what}"));
    let (Some(version), Some(length)) = (u32_at(bytes, 4), u32_at(bytes, 8)) else {
        return Err(truncated("the 12-byte header is incomplete"));
    };
    if version != 2 {
        return Err(unsupported(
            path,
            format!("GLB container version {version} (only 2)"),
        ));
    }
    let length = length as usize;
    if length > bytes.len() {
        return Err(truncated(&format!(
            "the header gives a length of {length} bytes, the file has {}",
            bytes.len()
        )));
    }
    // The container ends at `length`: a chunk (or its 8-byte header) must lie before it.
    let bytes = &bytes[..length];
    let mut at = 12;
    let (mut json, mut bin) = (None, None);
    while at < length {
        let (Some(chunk_length), Some(kind)) = (u32_at(bytes, at), bytes.get(at + 4..at + 8))
        else {
            return Err(truncated(&format!(
                "the chunk header at byte {at} crosses the end of the container ({length} bytes)"
            )));
        };
        let start = at + 8;
        let Some(data) = bytes.get(start..start.saturating_add(chunk_length as usize)) else {
            return Err(truncated(&format!(
                "the chunk at byte {at} needs {chunk_length} bytes, {} are left",
                length - start
            )));
        };
        let end = start + data.len();
        match (kind, json.is_some()) {
            (b"JSON", false) => json = Some(data),
            (_, false) => return Err(syntax(path, "GLB: the first chunk is not JSON".into())),
            (b"BIN\0", true) if bin.is_none() => bin = Some(data),
            _ => {}
        }
        at = end;
    }
    let json = json.ok_or_else(|| truncated("no JSON chunk"))?;
    Ok((json, bin))
}

/// Rejects what would make `gltf`'s own validation panic: a `POSITION` attribute naming an
/// accessor that does not exist (its validation hook indexes the accessor array directly).
fn precheck(path: &Path, root: &json::Root) -> Result<(), LoadError> {
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(index) = primitive
                .attributes
                .get(&Checked::Valid(json::mesh::Semantic::Positions))
            {
                if index.value() >= root.accessors.len() {
                    return Err(invalid(
                        path,
                        format!("meshes[{m}].primitives[{p}].attributes"),
                        "POSITION",
                        format!(
                            "accessor {} does not exist (the file has {})",
                            index.value(),
                            root.accessors.len()
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Maps `gltf`'s validation errors: an unsupported required extension to
/// [`LoadError::Unsupported`], anything else (a missing field, an index out of range, an
/// invalid enum value) to [`LoadError::Invalid`] on the first path reported.
fn validation(path: &Path, error: gltf::Error) -> LoadError {
    let gltf::Error::Validation(errors) = error else {
        return syntax(path, error.to_string());
    };
    if let Some((p, _)) = errors
        .iter()
        .find(|(_, e)| *e == json::validation::Error::Unsupported)
    {
        return unsupported(path, format!("required extension {p}"));
    }
    let Some((p, e)) = errors.first() else {
        return syntax(path, "glTF validation failed".into());
    };
    let p = p.as_str();
    let (table, key) = match p.rfind('.') {
        Some(dot) => (&p[..dot], &p[dot + 1..]),
        None => (p, ""),
    };
    let more = match errors.len() {
        1 => String::new(),
        n => format!(" (and {} more problems)", n - 1),
    };
    invalid(path, table, key, format!("{e}{more}"))
}

/// Reads every buffer: the GLB BIN chunk, a `data:` URI (base64), or a file relative to the
/// glTF file (percent-decoded, read with the size limit; errors name that file).
fn read_buffers(
    path: &Path,
    document: &gltf::Document,
    blob: Option<&[u8]>,
) -> Result<Vec<Vec<u8>>, LoadError> {
    let mut blob = blob;
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let table = || format!("buffers[{}]", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| {
                    invalid(
                        path,
                        table(),
                        "uri",
                        "missing, and there is no GLB BIN chunk to use",
                    )
                })?
                .to_vec(),
            gltf::buffer::Source::Uri(uri) => read_uri(path, &table(), uri)?.0,
        };
        if data.len() < buffer.length() {
            return Err(invalid(
                path,
                table(),
                "byteLength",
                format!(
                    "{} bytes declared, {} available",
                    buffer.length(),
                    data.len()
                ),
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// The bytes of `uri` (of the object `table`, for errors): a `data:` URI (base64), or a file
/// relative to the glTF file `path` (percent-decoded, read with the size limit; errors name
/// that file), with the file's path.
pub(super) fn read_uri(
    path: &Path,
    table: &str,
    uri: &str,
) -> Result<(Vec<u8>, Option<PathBuf>), LoadError> {
    if uri.starts_with("data:") {
        let source = gltf::buffer::Source::Uri(uri);
        let data = gltf::buffer::Data::from_source(source, None)
            .map_err(|e| invalid(path, table, "uri", format!("bad data URI: {e}")))?;
        return Ok((data.0, None));
    }
    if uri.contains(':') {
        return Err(unsupported(
            path,
            format!("{table}: URI scheme of `{uri}` (only data: URIs and relative paths)"),
        ));
    }
    let relative = percent_decode(uri).ok_or_else(|| {
        invalid(
            path,
            table,
            "uri",
            format!("`{uri}` is not valid percent-encoded UTF-8"),
        )
    })?;
    let file: PathBuf = path.parent().unwrap_or(Path::new("")).join(relative);
    let data = read_file(&file)?;
    Ok((data, Some(file)))
}

/// Decodes `%XX` escapes (RFC 3986); `None` if an escape is malformed or the result is not UTF-8.
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3)?;
            if !hex.iter().all(u8::is_ascii_hexdigit) {
                return None;
            }
            out.push(u8::from_str_radix(std::str::from_utf8(hex).ok()?, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::percent_decode;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Some("a b.bin"));
        assert_eq!(percent_decode("%FF"), None);
        assert_eq!(percent_decode("%4"), None);
        assert_eq!(percent_decode("%zz"), None);
        assert_eq!(percent_decode("%C3%A9").as_deref(), Some("é"));
    }
}
