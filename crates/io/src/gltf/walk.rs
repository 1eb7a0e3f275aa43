//! The walk over the node trees: transforms, primitives, cameras and lights (the mapping is
//! in the module docs of [`crate::gltf`]).

use std::collections::HashSet;
use std::path::Path;

use glam::{Affine3A, Mat4, Quat, Vec3};
use gltf::json::validation::Checked;
use gltf::mesh::Mode;
use strahl_scene::{Camera, Light, MAX_PRIMITIVES, Mesh, ObjectDesc};

use super::accessor::{self, Use};
use super::file::{invalid, unsupported};
use super::{DEFAULT_MATERIAL, GltfReport, RESOLUTION};
use crate::error::LoadError;

/// The state of the walk over the node trees.
pub(super) struct Walk<'a> {
    pub(super) path: &'a Path,
    pub(super) buffers: &'a [Vec<u8>],
    pub(super) json: &'a gltf::json::Root,
    pub(super) node_names: &'a [String],
    pub(super) mesh_names: &'a [String],
    pub(super) material_names: &'a [String],
    pub(super) report: &'a mut GltfReport,
    pub(super) objects: Vec<ObjectDesc>,
    pub(super) object_names: HashSet<String>,
    pub(super) lights: Vec<Light>,
    pub(super) camera: Option<Camera>,
    pub(super) uses_default: bool,
    pub(super) triangles: usize,
}

impl Walk<'_> {
    /// Walks the trees below `roots` depth first, in the order of the file, with an explicit
    /// stack (a chain of a million nodes must not overflow the thread's stack).
    pub(super) fn run(&mut self, roots: Vec<gltf::Node<'_>>) -> Result<(), LoadError> {
        let mut visited = HashSet::new();
        let mut stack: Vec<(gltf::Node<'_>, Affine3A)> = roots
            .into_iter()
            .rev()
            .map(|n| (n, Affine3A::IDENTITY))
            .collect();
        while let Some((node, parent)) = stack.pop() {
            let label = &self.node_names[node.index()];
            if !visited.insert(node.index()) {
                return Err(invalid(
                    self.path,
                    format!("node \"{label}\""),
                    "children",
                    "the scene reaches the node twice (it lists the node twice, or the node and an ancestor)",
                ));
            }
            let world = parent * self.local(&node)?;
            self.visit(&node, &world)?;
            let children: Vec<_> = node.children().collect();
            stack.extend(children.into_iter().rev().map(|c| (c, world)));
        }
        Ok(())
    }

    /// The node's transform relative to its parent.
    fn local(&self, node: &gltf::Node<'_>) -> Result<Affine3A, LoadError> {
        let table = || format!("node \"{}\"", self.node_names[node.index()]);
        let finite = |key: &str, values: &[f32]| {
            if values.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(invalid(
                    self.path,
                    table(),
                    key,
                    format!("{values:?} is not finite"),
                ))
            }
        };
        match node.transform() {
            gltf::scene::Transform::Matrix { matrix } => {
                finite("matrix", matrix.as_flattened())?;
                let m = Mat4::from_cols_array_2d(&matrix);
                if m.row(3) != glam::Vec4::W {
                    return Err(unsupported(
                        self.path,
                        format!(
                            "{}: projective matrix (last row {:?})",
                            table(),
                            m.row(3).to_array()
                        ),
                    ));
                }
                Ok(Affine3A::from_mat4(m))
            }
            gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } => {
                finite("translation", &translation)?;
                finite("rotation", &rotation)?;
                finite("scale", &scale)?;
                let q = Quat::from_array(rotation);
                if q.length() < 1e-3 {
                    return Err(invalid(
                        self.path,
                        table(),
                        "rotation",
                        format!("{rotation:?} is not a unit quaternion"),
                    ));
                }
                Ok(Affine3A::from_scale_rotation_translation(
                    Vec3::from(scale),
                    q.normalize(),
                    Vec3::from(translation),
                ))
            }
        }
    }

    /// The node's mesh, camera and light.
    fn visit(&mut self, node: &gltf::Node<'_>, world: &Affine3A) -> Result<(), LoadError> {
        let label = self.node_names[node.index()].clone();
        if let Some(mesh) = node.mesh() {
            if node.skin().is_some() {
                self.report
                    .ignored
                    .push(format!("node \"{label}\": skin (the bind pose is used)"));
            }
            let mesh_label = &self.mesh_names[mesh.index()];
            for primitive in mesh.primitives() {
                let name = format!("{label}/{mesh_label}/{}", primitive.index());
                self.primitive(&name, &primitive, world)?;
            }
        }
        if let Some(camera) = node.camera() {
            self.camera(&label, &camera, world)?;
        }
        if let Some(light) = node.light() {
            let table = format!("node \"{label}\": light {}", light.index());
            match light.kind() {
                gltf::khr_lights_punctual::Kind::Point => {
                    let color = Vec3::from(light.color());
                    let intensity = light.intensity();
                    if !color.is_finite() || color.min_element() < 0.0 {
                        return Err(invalid(
                            self.path,
                            table,
                            "color",
                            format!("{color} is not ≥ 0 and finite"),
                        ));
                    }
                    if !(intensity.is_finite() && intensity >= 0.0) {
                        return Err(invalid(
                            self.path,
                            table,
                            "intensity",
                            format!("{intensity} is not ≥ 0 and finite"),
                        ));
                    }
                    self.lights.push(Light::point(
                        world.transform_point3(Vec3::ZERO),
                        color * intensity,
                    ));
                }
                gltf::khr_lights_punctual::Kind::Directional => {
                    self.report
                        .skipped
                        .push(format!("{table}: directional light (only point lights)"));
                }
                gltf::khr_lights_punctual::Kind::Spot { .. } => {
                    self.report
                        .skipped
                        .push(format!("{table}: spot light (only point lights)"));
                }
            }
        }
        Ok(())
    }

    fn primitive(
        &mut self,
        name: &str,
        primitive: &gltf::Primitive<'_>,
        world: &Affine3A,
    ) -> Result<(), LoadError> {
        let mode = primitive.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            self.report.skipped.push(format!(
                "primitive \"{name}\": mode {mode:?} (only triangles)"
            ));
            return Ok(());
        }
        if world.matrix3.determinant() == 0.0 {
            self.report
                .skipped
                .push(format!("primitive \"{name}\": singular world transform"));
            return Ok(());
        }
        if primitive.morph_targets().next().is_some() {
            self.report
                .ignored
                .push(format!("primitive \"{name}\": morph targets"));
        }
        let place = format!("primitive \"{name}\"");
        let at = |attribute| Use {
            path: self.path,
            place: &place,
            attribute,
        };
        let Some(positions) = primitive.get(&gltf::Semantic::Positions) else {
            return Err(invalid(self.path, place, "POSITION", "missing"));
        };
        let positions = accessor::read_vec3(&at("POSITION"), &positions, self.buffers)?;
        let count = positions.len();
        let check = |key: &str, n: usize| {
            if n == count {
                Ok(())
            } else {
                Err(invalid(
                    self.path,
                    place.clone(),
                    key,
                    format!(
                        "{n} values for {count} vertices (POSITION): glTF attributes have one value per vertex"
                    ),
                ))
            }
        };
        let mut mesh = Mesh::default();
        if let Some(a) = primitive.get(&gltf::Semantic::Normals) {
            mesh.normals = accessor::read_vec3(&at("NORMAL"), &a, self.buffers)?;
            check("NORMAL", mesh.normals.len())?;
        }
        if let Some(a) = primitive.get(&gltf::Semantic::TexCoords(0)) {
            mesh.uvs = accessor::read_vec2(&at("TEXCOORD_0"), &a, self.buffers)?;
            check("TEXCOORD_0", mesh.uvs.len())?;
        }
        if let Some(a) = primitive.get(&gltf::Semantic::Tangents) {
            // VEC4: xyz the tangent, w = ±1 the handedness (snapped to its sign).
            mesh.tangents = accessor::read_color(&at("TANGENT"), &a, self.buffers)?
                .into_iter()
                .map(|t| t.truncate().extend(if t.w < 0.0 { -1.0 } else { 1.0 }))
                .collect();
            check("TANGENT", mesh.tangents.len())?;
        }
        if let Some(a) = primitive.get(&gltf::Semantic::Colors(0)) {
            mesh.colors = accessor::read_color(&at("COLOR_0"), &a, self.buffers)?;
            check("COLOR_0", mesh.colors.len())?;
        }
        let indices = match primitive.indices() {
            Some(a) => accessor::read_indices(&at("indices"), &a, self.buffers)?,
            None => (0..positions.len() as u32).collect(),
        };
        let faces = triangles(&indices, mode).ok_or_else(|| {
            invalid(
                self.path,
                place.clone(),
                "indices",
                format!("{} indices do not make whole triangles", indices.len()),
            )
        })?;
        self.triangles += faces.len();
        if self.triangles > MAX_PRIMITIVES {
            return Err(LoadError::Limits {
                path: self.path.to_path_buf(),
                what: "triangles".into(),
                value: self.triangles as u64,
                limit: MAX_PRIMITIVES as u64,
            });
        }
        let material = match primitive.material().index() {
            Some(i) => self.material_names[i].clone(),
            None => {
                self.uses_default = true;
                DEFAULT_MATERIAL.to_string()
            }
        };
        let mut unique = name.to_string();
        let mut n = 1;
        while !self.object_names.insert(unique.clone()) {
            n += 1;
            unique = format!("{name}~{n}");
        }
        self.objects.push(
            ObjectDesc::mesh(
                unique,
                Mesh {
                    positions,
                    indices: faces,
                    ..mesh
                },
                material,
            )
            .transformed(*world),
        );
        Ok(())
    }

    fn camera(
        &mut self,
        node: &str,
        camera: &gltf::Camera<'_>,
        world: &Affine3A,
    ) -> Result<(), LoadError> {
        let table = format!("node \"{node}\": camera {}", camera.index());
        let json = &self.json.cameras[camera.index()];
        let perspective = match (&json.type_, &json.perspective) {
            (Checked::Valid(gltf::json::camera::Type::Perspective), Some(p)) => p,
            (Checked::Valid(gltf::json::camera::Type::Perspective), None) => {
                return Err(invalid(self.path, table, "perspective", "missing"));
            }
            _ => {
                self.report
                    .skipped
                    .push(format!("{table}: orthographic (only perspective cameras)"));
                return Ok(());
            }
        };
        if self.camera.is_some() {
            self.report
                .skipped
                .push(format!("{table}: not the first perspective camera"));
            return Ok(());
        }
        let yfov = perspective.yfov;
        if !(yfov.is_finite() && yfov > 0.0 && yfov < std::f32::consts::PI) {
            return Err(invalid(
                self.path,
                table,
                "yfov",
                format!("{yfov} is outside (0, π)"),
            ));
        }
        let resolution = match perspective.aspect_ratio {
            None => [RESOLUTION; 2],
            Some(a) if a.is_finite() && a > 0.0 => {
                [((RESOLUTION as f32 * a).round() as u32).max(1), RESOLUTION]
            }
            Some(a) => {
                return Err(invalid(
                    self.path,
                    table,
                    "aspectRatio",
                    format!("{a} is not positive and finite"),
                ));
            }
        };
        let position = world.transform_point3(Vec3::ZERO);
        let view = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
        let up = world.transform_vector3(Vec3::Y);
        if view == Vec3::ZERO || !position.is_finite() {
            return Err(invalid(
                self.path,
                table,
                "node transform",
                "the camera's frame is singular",
            ));
        }
        self.camera = Some(Camera::new(
            position,
            position + view,
            up,
            yfov.to_degrees(),
            resolution[0],
            resolution[1],
        ));
        Ok(())
    }
}

/// The faces of `indices` in `mode` (one of the three triangle modes); `None` if a triangle
/// list's length is not a multiple of 3.
fn triangles(indices: &[u32], mode: Mode) -> Option<Vec<[u32; 3]>> {
    let n = indices.len();
    match mode {
        Mode::Triangles if n.is_multiple_of(3) => Some(
            indices
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect(),
        ),
        Mode::TriangleStrip => Some(
            (0..n.saturating_sub(2))
                .map(|i| {
                    let odd = i % 2;
                    [indices[i], indices[i + 1 + odd], indices[i + 2 - odd]]
                })
                .collect(),
        ),
        Mode::TriangleFan => Some(
            (0..n.saturating_sub(2))
                .map(|i| [indices[i + 1], indices[i + 2], indices[0]])
                .collect(),
        ),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_keep_the_winding() {
        let strip = triangles(&[0, 1, 2, 3, 4], Mode::TriangleStrip).unwrap();
        assert_eq!(strip, vec![[0, 1, 2], [1, 3, 2], [2, 3, 4]]);
        let fan = triangles(&[0, 1, 2, 3], Mode::TriangleFan).unwrap();
        assert_eq!(fan, vec![[1, 2, 0], [2, 3, 0]]);
        assert!(triangles(&[0, 1], Mode::TriangleStrip).unwrap().is_empty());
        assert!(triangles(&[0, 1, 2, 3], Mode::Triangles).is_none());
    }
}
