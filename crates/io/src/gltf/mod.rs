//! glTF 2.0 scenes (`.gltf` with external or embedded buffers, and `.glb`), through the
//! [`gltf`](https://docs.rs/gltf/1.4) crate: [`load_gltf`] and [`load_gltf_with_report`].
//!
//! # What is read
//!
//! The default scene is walked (or scene 0, or, in a file without scenes, every node that is
//! no other node's child), depth first, composing each node's transform (`matrix`, or
//! `translation · rotation · scale` with the quaternion normalised) with its parent's. Nodes
//! must form trees: a node with two parents, a node that is its own ancestor, and a scene
//! that reaches a node twice are errors.
//!
//! | glTF | strahl |
//! | --- | --- |
//! | mesh primitive, mode `TRIANGLES` | an [`ObjectDesc::mesh`](strahl_scene::ObjectDesc::mesh) named `{node}/{mesh}/{k}`, its `POSITION`s placed by the node's world transform ([`ObjectDesc::transformed`](strahl_scene::ObjectDesc::transformed)); without `indices`, vertices `0, 1, 2, …` |
//! | mode `TRIANGLE_STRIP` / `TRIANGLE_FAN` | triangulated: triangle i of a strip is `(i, i+1, i+2)` for even i and `(i, i+2, i+1)` for odd i, of a fan `(i+1, i+2, 0)` (the specification's orders, which keep the winding) |
//! | mode `POINTS`, `LINES`, `LINE_LOOP`, `LINE_STRIP` | skipped (no area to render), listed in [`GltfReport::skipped`] |
//! | primitive under a singular world transform (scale 0: glTF's way to hide a node) | skipped, listed in [`GltfReport::skipped`] |
//! | the first node (in that walk) with a perspective camera | the [`Camera`]: position the node's world origin, view direction its −z axis, up its +y axis, `yfov` (radians) → `vertical_fov_degrees`, resolution `[round(512 · aspectRatio), 512]`, or `[512, 512]` without `aspectRatio` |
//! | further cameras, orthographic cameras | not used, listed in [`GltfReport::skipped`] |
//! | no perspective camera | [`Camera::framing`] of the scene's bounds at `[512, 512]` |
//! | `KHR_lights_punctual` point light | [`Light::point`](strahl_scene::Light::point) at the node's world origin with intensity `I = color × intensity` (`range` is ignored: strahl's point lights fall off as 1/r² without a cut-off) |
//! | `KHR_lights_punctual` spot and directional lights | skipped, listed in [`GltfReport::skipped`] |
//! | material (by index) | one strahl material per glTF material, named `name` or `#index` (see below) |
//! | primitive without a material | the material `#default`: glTF's default material (white, metallic 1, roughness 1) |
//! | `NORMAL` (`VEC3` of `FLOAT`) | the mesh's shading normals ([`Mesh::normals`](strahl_scene::Mesh::normals)), placed by the inverse transpose of the world transform; a NaN or zero normal is repaired by the scene (the face's normal is used there) and counted in [`Scene::repaired_normals`](strahl_scene::Scene::repaired_normals); without `NORMAL` the mesh is faceted |
//! | `TEXCOORD_0` (`VEC2` of `FLOAT`, or of normalized `UNSIGNED_BYTE` / `UNSIGNED_SHORT`: `c/255`, `c/65535`) | the mesh's texture coordinates ([`Mesh::uvs`](strahl_scene::Mesh::uvs)), as they are: glTF's v runs down the image, as strahl's does; further sets (`TEXCOORD_1`, …) are not read |
//! | `TANGENT` (`VEC4`: xyz, w = ±1 the handedness) | [`Mesh::tangents`](strahl_scene::Mesh::tangents), for normal maps |
//! | `COLOR_0` (`VEC3` or `VEC4`, `FLOAT` or normalized `UNSIGNED_BYTE` / `UNSIGNED_SHORT`) | the mesh's linear RGBA vertex colours ([`Mesh::colors`](strahl_scene::Mesh::colors); a `VEC3`'s alpha is 1), which multiply ρ; further sets are not read |
//! | no point light strahl reads and no object with an emitting material | a uniform white [`Environment`] of radiance 1 (what glTF viewers light such a file with), said in [`GltfReport::notes`] |
//!
//! Names: a node, mesh or material is called by its `name` when that name is unique among
//! its kind and does not start with `#`, as `{name}#{index}` when it is a duplicate (or starts
//! with `#`), and as `#{index}` when it has none; `{k}` is the primitive's index in its mesh.
//! An object name that still collides gets `~2`, `~3`, … appended.
//!
//! # Materials: metallic-roughness onto strahl
//!
//! With base colour c (`baseColorFactor`'s RGB), metallic m, perceptual roughness r, α = r²,
//! transmission t (`KHR_materials_transmission`, default 0), index of refraction η
//! (`KHR_materials_ior`, default 1.5) and its normal-incidence Fresnel reflectance
//! `F₀ = ((η − 1)/(η + 1))²` (0.04 for η = 1.5; 1 for the special value η = 0):
//!
//! | strahl [`Material`] field | value |
//! | --- | --- |
//! | `diffuse` ρ | `(1 − F₀)(1 − m)(1 − t) · c`, each channel at most 0.999 (strahl needs ρ < 1; only η ≈ 1 with c = 1 reaches it) |
//! | `specular` kₛ | `F₀ (1 − m) + m · c` (glTF's `mix(F₀, c, m)`) |
//! | `shininess` n | `2/α² − 2` (Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces": the Beckmann ↔ Blinn-Phong correspondence), clamped to [1, 10⁴] |
//! | `mirror` k_r | `m · c`: metals reflect their surroundings; a dielectric's Fresnel reflection appears only as the Phong highlight kₛ, so scenes without metals need no reflection rays |
//! | `transmission` k_t | `(1 − F₀)(1 − m) · t · c` |
//! | `ior` | η (1 for η = 0, where nothing is transmitted) |
//! | `gloss` | n, or 0 (ideal mirror and refraction) where `2/α² − 2 ≥ 10⁴`, i.e. r ≤ 0.119 |
//! | `emission` L_e | `emissiveFactor × emissiveStrength` (`KHR_materials_emissive_strength`, default 1) |
//!
//! The factors (1 − F₀) follow the glTF specification's `fresnel_mix` at normal incidence: the
//! light a dielectric does not reflect specularly is shared between its diffuse and its
//! transmitted layer. kₛ (direct light) and k_r (traced reflection) are two parts of the one
//! specular lobe, as in Whitted's model.
//!
//! `alphaMode: MASK` is an alpha cut-out ([`Material::with_cutout`](strahl_scene::Material::with_cutout)):
//! the coverage `baseColorFactor.a × baseColorTexture.a × COLOR_0.a` against `alphaCutoff`
//! (default 0.5); rays pass through where it is below. `BLEND` is drawn opaque and listed in
//! [`GltfReport::ignored`]. Not read: `doubleSided` (every surface is two-sided), skins, morph
//! targets and animations (the base positions are used).
//!
//! # Textures
//!
//! | glTF | strahl |
//! | --- | --- |
//! | `baseColorTexture` (sRGB) | [`Maps::diffuse`](strahl_scene::Maps::diffuse): ρ above stays the factor's, and the texture and `COLOR_0` multiply it at each point (`ρ(uv) = ρ ⊙ T(uv) ⊙ c`, the specification's `baseColorFactor × baseColorTexture × COLOR_0`); in a material with metallic m > 0 the metallic part (kₛ, k_r) keeps the factor alone, which is listed |
//! | `emissiveTexture` (sRGB) | [`Maps::emission`](strahl_scene::Maps::emission): `L_e(uv) = emissiveFactor × emissiveStrength × T(uv)` |
//! | `metallicRoughnessTexture` (linear) | its means over the image multiply the factors before the mapping above: `m = metallicFactor × mean(B)`, `r = roughnessFactor × mean(G)`; strahl's materials have one metallic and roughness, so the variation is lost and the texture is listed in [`GltfReport::ignored`] with the means |
//! | `normalTexture` (linear) with its `scale` | [`Material::with_normal_map`](strahl_scene::Material::with_normal_map): bends the shading normal in the tangent frame of `TANGENT`, or of tangents strahl makes where the file has none (MikkTSpace, [`Mesh::with_generated_tangents`](strahl_scene::Mesh::with_generated_tangents)) |
//! | `occlusionTexture`, `transmissionTexture` | not read, listed in [`GltfReport::ignored`] |
//! | a texture reference with `texCoord` ≠ 0 | not read (only `TEXCOORD_0` is), listed; the factor alone is used |
//! | image `uri`: a `data:` URI (base64), or a file relative to the glTF file's folder (percent-decoded) | the bytes, decoded as PNG or JPEG by their content ([`crate::texture`]; `mimeType` is not needed), at most [`strahl_scene::MAX_TEXELS`] texels |
//! | image `bufferView` (GLB, or any buffer) | the same, from the view's bytes |
//! | sampler `wrapS` `REPEAT`, `CLAMP_TO_EDGE`, `MIRRORED_REPEAT` | [`Wrap::Repeat`](strahl_scene::Wrap::Repeat), [`Wrap::Clamp`](strahl_scene::Wrap::Clamp), [`Wrap::Mirror`](strahl_scene::Wrap::Mirror); strahl has one wrap mode per texture, so a different `wrapT` is listed and `wrapS` used for both |
//! | `magFilter` and `minFilter` both `NEAREST` | [`Filter::Nearest`](strahl_scene::Filter::Nearest) |
//! | `minFilter` `NEAREST` or `LINEAR` (otherwise) | [`Filter::Bilinear`](strahl_scene::Filter::Bilinear) |
//! | `minFilter` `*_MIPMAP_*` or absent (no sampler) | [`Filter::Trilinear`](strahl_scene::Filter::Trilinear) (mip-mapped) |
//!
//! A glTF texture used by several materials is decoded once and is one scene texture, named by
//! the texture's `name`, else its image's `name`, else the image's file, else `#INDEX`.
//! `KHR_texture_transform` is not read.
//!
//! # Units
//!
//! glTF gives point-light intensity in candela (lm/sr), a photometric unit; strahl has one
//! arbitrary linear radiance unit (see `strahl_scene`). The photometric-to-radiometric factor
//! is taken as 1, for lights and emitters alike: `I = color × intensity` and
//! `L_e = emissiveFactor × emissiveStrength`. Dividing by 683 lm/W (the luminous efficacy of
//! 555 nm light, exact for that wavelength only) would scale every light and emitter of the
//! file by the same constant, changing nothing but the exposure; leaving it out keeps the
//! file's numbers readable in the scene.
//!
//! # Errors
//!
//! Every error names the file ([`LoadError::path`]) and, where it can, the node, mesh,
//! primitive, accessor or material: [`LoadError::Syntax`] for malformed JSON or a truncated
//! GLB; [`LoadError::Invalid`] for what `gltf`'s validation rejects (missing fields, indices
//! out of range), accessors that do not fit their buffers, out-of-range factors and NaN
//! transforms, an attribute (`NORMAL`, `TEXCOORD_0`, `COLOR_0`) whose count is not the
//! `POSITION` count, an image with neither or both of `uri` and `bufferView`;
//! [`LoadError::Io`] naming an external buffer or image file that cannot be read;
//! [`LoadError::Syntax`] naming an image file (or the glTF file and `images[N]`) that is not
//! a decodable PNG or JPEG, [`LoadError::Limits`] for one of more than
//! [`strahl_scene::MAX_TEXELS`] texels;
//! [`LoadError::Unsupported`] for unsupported required extensions, sparse or quantized
//! accessors (integer texture coordinates or colours that are not normalized), image formats
//! other than PNG and JPEG, and projective node matrices; [`LoadError::Limits`] beyond
//! [`strahl_scene::MAX_PRIMITIVES`] triangles in all; [`LoadError::Scene`] for what the
//! [`SceneBuilder`](strahl_scene::SceneBuilder) rejects, such as a NaN vertex, texture
//! coordinate or colour (naming the object) or a vertex index out of range.

mod accessor;
mod file;
mod material;
mod texture;
mod walk;

use std::collections::HashSet;
use std::path::Path;

use glam::Vec3;
use strahl_scene::{Camera, Environment, Material, Scene};

use crate::error::LoadError;
use file::invalid;
use material::Pbr;
use texture::Images;
use walk::Walk;

/// The resolution's height (and the width without an aspect ratio) of a glTF camera and of
/// the framing camera.
pub const RESOLUTION: u32 = 512;

/// The name of the material of primitives without one.
pub const DEFAULT_MATERIAL: &str = "#default";

/// What [`load_gltf_with_report`] left out: the loaded scene is complete otherwise.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GltfReport {
    /// Parts not loaded at all: non-triangle primitives, primitives under a singular
    /// transform, spot and directional lights, orthographic and further cameras.
    pub skipped: Vec<String>,
    /// Properties loaded without some of their data: normal, occlusion and transmission
    /// textures, what the metallic-roughness texture varies, `alphaMode: BLEND`, skins
    /// and morph targets.
    pub ignored: Vec<String>,
    /// What strahl added or decided that the file does not say, e.g. the uniform white
    /// environment of a file without lights.
    pub notes: Vec<String>,
}

/// Loads a glTF 2.0 file (`.gltf` or `.glb`) as a scene, by the mapping of the
/// [module docs](self). What was skipped is dropped silently; use
/// [`load_gltf_with_report`] to see it.
///
/// # Errors
/// See the [module docs](self#errors).
pub fn load_gltf(path: impl AsRef<Path>) -> Result<Scene, LoadError> {
    let path = path.as_ref();
    load_gltf_with_report(path).map(|(scene, _)| scene)
}

/// Loads a glTF 2.0 file like [`load_gltf`], and reports what was skipped or ignored.
///
/// # Errors
/// See the [module docs](self#errors).
pub fn load_gltf_with_report(path: impl AsRef<Path>) -> Result<(Scene, GltfReport), LoadError> {
    let path = path.as_ref();
    let loaded = file::load(path)?;
    let doc = &loaded.document;
    let mut report = GltfReport::default();
    let labels = |names: Vec<Option<&str>>| labels(&names);
    let node_names = labels(doc.nodes().map(|n| n.name()).collect());
    let mesh_names = labels(doc.meshes().map(|m| m.name()).collect());
    let material_names = labels(doc.materials().map(|m| m.name()).collect());

    let mut builder = Scene::builder();
    let mut images = Images::new(path, doc, &loaded.buffers);
    let mut materials = Vec::with_capacity(material_names.len());
    for (material, name) in doc.materials().zip(&material_names) {
        let table = format!("material \"{name}\"");
        let (mut pbr, notes) = Pbr::read(path, &table, &material)?;
        report.ignored.extend(notes);
        let mut normal_scale = 1.0;
        let maps = images.maps(
            &mut builder,
            &table,
            &material,
            &mut pbr,
            &mut normal_scale,
            &mut report.ignored,
        )?;
        if !normal_scale.is_finite() {
            return Err(LoadError::Invalid {
                path: path.to_path_buf(),
                table,
                key: "normalTexture.scale".into(),
                message: format!("{normal_scale} is not finite"),
            });
        }
        let mut m = Material {
            maps,
            normal_scale,
            ..pbr.to_material()
        };
        if material.alpha_mode() == gltf::material::AlphaMode::Mask {
            // Coverage: baseColorFactor's alpha × the base colour texture's × COLOR_0's.
            let opacity = material.pbr_metallic_roughness().base_color_factor()[3];
            let cutoff = material.alpha_cutoff().unwrap_or(0.5);
            if !(opacity.is_finite() && (0.0..=1.0).contains(&opacity)) {
                return Err(LoadError::Invalid {
                    path: path.to_path_buf(),
                    table,
                    key: "baseColorFactor".into(),
                    message: format!("alpha {opacity} is outside [0, 1]"),
                });
            }
            if !(cutoff.is_finite() && (0.0..=1.0).contains(&cutoff)) {
                return Err(LoadError::Invalid {
                    path: path.to_path_buf(),
                    table,
                    key: "alphaCutoff".into(),
                    message: format!("{cutoff} is outside [0, 1]"),
                });
            }
            // A cutoff of 0 cuts nothing, as in strahl.
            m = m.with_cutout(opacity, maps.diffuse, cutoff);
        }
        materials.push(m);
        builder = builder.material(name.clone(), m);
    }

    let mut walk = Walk {
        path,
        buffers: &loaded.buffers,
        json: doc.as_json(),
        node_names: &node_names,
        mesh_names: &mesh_names,
        material_names: &material_names,
        report: &mut report,
        objects: Vec::new(),
        object_names: HashSet::new(),
        lights: Vec::new(),
        camera: None,
        uses_default: false,
        triangles: 0,
    };
    check_forest(path, doc, &node_names)?;
    let roots: Vec<gltf::Node<'_>> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let children: HashSet<usize> = doc
                .nodes()
                .flat_map(|n| n.children().map(|c| c.index()))
                .collect();
            doc.nodes()
                .filter(|n| !children.contains(&n.index()))
                .collect()
        }
    };
    walk.run(roots)?;
    let Walk {
        objects,
        lights,
        camera,
        uses_default,
        ..
    } = walk;

    if uses_default {
        builder = builder.material(DEFAULT_MATERIAL, Pbr::DEFAULT.to_material());
    }
    let emits = objects.iter().any(|o| {
        material_names
            .iter()
            .position(|n| *n == o.material)
            .is_some_and(|i| materials[i].is_emissive())
    });
    if lights.is_empty() && !emits {
        builder = builder.environment(Environment::uniform(Vec3::ONE));
        report.notes.push(format!(
            "the file has no light{}: it is lit by a uniform white environment of radiance 1 \
             (glTF viewers' default)",
            if report
                .skipped
                .iter()
                .any(|s| s.ends_with("light (only point lights)"))
            {
                " strahl reads (its spot and directional lights are skipped)"
            } else {
                ""
            }
        ));
    }
    for object in objects {
        builder = builder.object(object);
    }
    for light in lights {
        builder = builder.light(light);
    }
    let scene_error = |source| LoadError::Scene {
        path: path.to_path_buf(),
        source,
    };
    let scene = match camera {
        Some(camera) => builder.camera(camera).build().map_err(scene_error)?,
        None => {
            // A placeholder to build with; the framing camera needs the built scene's bounds
            // (transforms applied, degenerate faces dropped), which are never empty.
            let placeholder =
                Camera::new(Vec3::Z, Vec3::ZERO, Vec3::Y, 40.0, RESOLUTION, RESOLUTION);
            let scene = builder.camera(placeholder).build().map_err(scene_error)?;
            let framing = Camera::framing(scene.bounds(), RESOLUTION, RESOLUTION);
            scene.with_camera(framing).map_err(scene_error)?
        }
    };
    Ok((scene, report))
}

/// Checks that the nodes form a forest (glTF's rule): no node has two parents, and every
/// node is reached from a node without a parent (else it lies on a cycle). O(nodes).
fn check_forest(path: &Path, doc: &gltf::Document, names: &[String]) -> Result<(), LoadError> {
    let n = doc.nodes().len();
    let mut parents = vec![0usize; n];
    for node in doc.nodes() {
        for c in node.children() {
            parents[c.index()] += 1;
            if parents[c.index()] > 1 {
                return Err(invalid(
                    path,
                    format!("node \"{}\"", names[c.index()]),
                    "children",
                    "the node has two parents: glTF nodes form trees",
                ));
            }
        }
    }
    let mut reached = vec![false; n];
    let mut stack: Vec<gltf::Node<'_>> = doc.nodes().filter(|c| parents[c.index()] == 0).collect();
    while let Some(node) = stack.pop() {
        reached[node.index()] = true;
        stack.extend(node.children());
    }
    match reached.iter().position(|r| !r) {
        Some(i) => Err(invalid(
            path,
            format!("node \"{}\"", names[i]),
            "children",
            "the node is its own ancestor: glTF nodes form trees",
        )),
        None => Ok(()),
    }
}

/// Unique labels for the objects of one kind (see the [module docs](self)).
fn labels(names: &[Option<&str>]) -> Vec<String> {
    let mut count = std::collections::HashMap::new();
    for name in names.iter().flatten() {
        *count.entry(*name).or_insert(0usize) += 1;
    }
    names
        .iter()
        .enumerate()
        .map(|(i, name)| match name {
            Some(n) if !n.is_empty() => {
                let unique = count[n] == 1;
                if unique && !n.starts_with('#') {
                    (*n).to_string()
                } else {
                    format!("{n}#{i}")
                }
            }
            _ => format!("#{i}"),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_unique() {
        let l = labels(&[Some("a"), None, Some("a"), Some("#1"), Some("b"), Some("")]);
        assert_eq!(l, ["a#0", "#1", "a#2", "#1#3", "b", "#5"]);
    }
}
