//! Fixture writers for the glTF tests: buffers, base64, the GLB container, and the reference
//! scene of `gltf.rs`.
#![allow(dead_code, unreachable_pub)]

use std::path::PathBuf;

/// A fresh directory for one test's files.
pub fn dir(test: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("gltf")
        .join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Standard base64 (RFC 4648) with padding.
pub fn base64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in data.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A `data:` URI of `data`.
pub fn data_uri(data: &[u8]) -> String {
    format!("data:application/octet-stream;base64,{}", base64(data))
}

/// A GLB container: 12-byte header, JSON chunk (padded with spaces), BIN chunk (padded with
/// zeros) if `bin` is given.
pub fn glb(json: &str, bin: Option<&[u8]>) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut body = Vec::new();
    body.extend((j.len() as u32).to_le_bytes());
    body.extend(b"JSON");
    body.extend(&j);
    if let Some(bin) = bin {
        let mut b = bin.to_vec();
        while b.len() % 4 != 0 {
            b.push(0);
        }
        body.extend((b.len() as u32).to_le_bytes());
        body.extend(b"BIN\0");
        body.extend(&b);
    }
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend((12 + body.len() as u32).to_le_bytes());
    out.extend(body);
    out
}

/// Little-endian bytes of f32 triples.
pub fn floats(v: &[[f32; 3]]) -> Vec<u8> {
    v.iter().flatten().flat_map(|f| f.to_le_bytes()).collect()
}

/// The vertices of the reference scene: a triangle (indexed) and two triangles (not indexed).
pub const TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
/// Two triangles, drawn without indices.
pub const QUAD: [[f32; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
];

/// The reference buffer: TRI (36 bytes), u16 indices 0, 1, 2 (6 bytes, padded to 8), QUAD
/// (72 bytes): 116 bytes.
pub fn buffer() -> Vec<u8> {
    let mut b = floats(&TRI);
    for i in [0u16, 1, 2] {
        b.extend(i.to_le_bytes());
    }
    b.extend([0, 0]);
    b.extend(floats(&QUAD));
    assert_eq!(b.len(), 116);
    b
}

/// The views and accessors of [`buffer`] (accessor 0: TRI, 1: indices, 2: QUAD).
pub const VIEWS_AND_ACCESSORS: &str = r#"
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 36},
    {"buffer": 0, "byteOffset": 36, "byteLength": 6},
    {"buffer": 0, "byteOffset": 44, "byteLength": 72}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
    {"bufferView": 2, "componentType": 5126, "count": 6, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}
  ]"#;

/// The parent's rotation: 90° about +y, as the f32 quaternion written to the file.
pub fn parent_rotation() -> [f32; 4] {
    let h = std::f32::consts::FRAC_PI_4;
    [0.0, h.sin(), 0.0, h.cos()]
}

/// The camera's rotation: −0.2 rad about +x.
pub fn camera_rotation() -> [f32; 4] {
    [(-0.1f32).sin(), 0.0, 0.0, (-0.1f32).cos()]
}

/// The reference scene's JSON with `buffer` as the buffer object (with or without a URI).
pub fn scene_json(buffer: &str) -> String {
    let q = parent_rotation();
    let c = camera_rotation();
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_transmission"],
  "scene": 0,
  "scenes": [{{"nodes": [0, 3]}}],
  "nodes": [
    {{"name": "parent", "translation": [1, 2, 3], "rotation": [{}, {}, {}, {}], "scale": [2, 2, 2], "mesh": 0, "children": [1, 2]}},
    {{"name": "child", "translation": [0, 0, 1], "scale": [1, 3, 1], "mesh": 1}},
    {{"name": "lamp", "translation": [0, 5, 0], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "cam", "translation": [0, 1, 5], "rotation": [{}, {}, {}, {}], "camera": 0}}
  ],
  "meshes": [
    {{"name": "tri", "primitives": [
      {{"attributes": {{"POSITION": 0}}, "indices": 1, "material": 0}},
      {{"attributes": {{"POSITION": 2}}, "material": 1}}
    ]}},
    {{"name": "quad", "primitives": [
      {{"attributes": {{"POSITION": 2}}, "material": 2}},
      {{"attributes": {{"POSITION": 0}}, "indices": 1}}
    ]}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.8, "aspectRatio": 1.5, "znear": 0.1}}}}],
  "extensions": {{"KHR_lights_punctual": {{"lights": [{{"type": "point", "color": [1, 0.5, 0.25], "intensity": 100}}]}}}},
  "materials": [
    {{"name": "plastic", "pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.2, 0.1, 1], "metallicFactor": 0, "roughnessFactor": 0.5}}}},
    {{"name": "gold", "pbrMetallicRoughness": {{"baseColorFactor": [1, 0.8, 0.3, 1], "metallicFactor": 1, "roughnessFactor": 0}}}},
    {{"name": "glass", "pbrMetallicRoughness": {{"metallicFactor": 0, "roughnessFactor": 0}},
      "extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 0.9}}, "KHR_materials_ior": {{"ior": 1.33}}}}}},
    {{"name": "lamp", "emissiveFactor": [1, 0.5, 0.25], "pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0, "roughnessFactor": 1}},
      "extensions": {{"KHR_materials_emissive_strength": {{"emissiveStrength": 20}}}}}},
    {{"name": "white", "pbrMetallicRoughness": {{"metallicFactor": 0}}, "extensions": {{"KHR_materials_ior": {{"ior": 1.0}}}}}}
  ],
  "buffers": [{buffer}],
  {VIEWS_AND_ACCESSORS}
}}"#,
        q[0], q[1], q[2], q[3], c[0], c[1], c[2], c[3]
    )
}

/// A one-triangle file: `primitive` is the JSON of the primitive's extra fields (e.g.
/// `"mode": 0`), `extra` further top-level members (with a leading comma), `bytes` the buffer.
pub fn one_triangle(primitive: &str, extra: &str, buffer: &str) -> String {
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"name": "m", "primitives": [{{"attributes": {{"POSITION": 0}} {primitive}}}]}}],
  "buffers": [{buffer}],
  "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}}]
  {extra}
}}"#
    )
}

/// The buffer object of `data` embedded as a data URI.
pub fn embedded(data: &[u8]) -> String {
    format!(
        r#"{{"byteLength": {}, "uri": "{}"}}"#,
        data.len(),
        data_uri(data)
    )
}
