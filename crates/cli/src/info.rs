//! `strahl info`: what a scene holds and what it needs from a renderer.

use std::fmt::Write as _;

use strahl::scene::{LightUse, Scene, Shape};

use crate::args::InfoArgs;
use crate::{Failure, load_scene};

/// The description `strahl info` prints.
fn describe(scene: &Scene, name: &str) -> String {
    let mut s = String::new();
    let c = scene.camera();
    let _ = writeln!(s, "scene: {name}");
    let _ = writeln!(
        s,
        "camera: {}×{} px, at {} looking at {}, vertical field of view {}°{}",
        c.width(),
        c.height(),
        c.position,
        c.look_at,
        c.vertical_fov_degrees,
        if c.is_thin_lens() {
            format!(
                ", thin lens of radius {} focused at {}",
                c.aperture_radius, c.focus_distance
            )
        } else {
            String::new()
        }
    );
    let b = scene.bounds();
    let _ = writeln!(s, "bounds: {} to {}", b.min, b.max);
    let _ = writeln!(
        s,
        "objects: {}, primitives: {}{}",
        scene.objects().len(),
        scene.primitive_count(),
        match scene.dropped_triangles() {
            0 => String::new(),
            n => format!(" ({n} zero-area triangles dropped)"),
        }
    );
    for o in scene.objects() {
        let shape = match &o.shape {
            Shape::Mesh(m) => {
                let has: Vec<&str> = [
                    (m.has_normals(), "normals"),
                    (m.has_uvs(), "texture coordinates"),
                    (m.has_colors(), "vertex colours"),
                ]
                .into_iter()
                .filter_map(|(b, n)| b.then_some(n))
                .collect();
                format!(
                    "mesh of {} triangles, {}",
                    m.len(),
                    if has.is_empty() {
                        "faceted (no normals, texture coordinates or colours)".to_owned()
                    } else {
                        format!("with {}", has.join(", "))
                    }
                )
            }
            Shape::Sphere(sp) => format!("sphere of radius {}", sp.radius),
        };
        let _ = writeln!(
            s,
            "  {}: {shape}, material {}{}",
            o.name,
            scene.materials()[o.material].0,
            if o.motion == strahl::glam::Vec3::ZERO {
                String::new()
            } else {
                format!(", moving by {}", o.motion)
            }
        );
    }
    let _ = writeln!(s, "materials: {}", scene.materials().len());
    for (name, m) in scene.materials() {
        let maps: Vec<String> = [
            ("diffuse", m.maps.diffuse),
            ("specular", m.maps.specular),
            ("emission", m.maps.emission),
            ("alpha cut-out", m.maps.alpha),
            ("normal map", m.maps.normal),
        ]
        .into_iter()
        .filter_map(|(what, id)| {
            id.map(|id| format!("{what} × {}", scene.textures()[id.0 as usize].0))
        })
        .collect();
        if !maps.is_empty() {
            let _ = writeln!(s, "  {name}: textured ({})", maps.join(", "));
        }
    }
    let _ = writeln!(s, "textures: {}", scene.textures().len());
    for (name, t) in scene.textures() {
        let [w, h] = t.resolution();
        let _ = writeln!(
            s,
            "  {name}: {w}×{h}, {} mip levels, {:?} wrap, {:?} filter",
            t.levels(),
            t.wrap(),
            t.filter()
        );
    }
    if scene.repaired_normals() > 0 {
        let _ = writeln!(
            s,
            "{} shading normals were not finite or of zero length: the faces' normals are used there",
            scene.repaired_normals()
        );
    }
    if let Some(e) = scene.environment() {
        match e.texture() {
            Some(t) => {
                let [w, h] = t.resolution();
                let _ = writeln!(s, "environment: a {w}×{h} image × {}", e.scale());
            }
            None => {
                let _ = writeln!(s, "environment: uniform {}", e.scale());
            }
        }
    }
    let area = scene.area_lights();
    let _ = writeln!(
        s,
        "lights: {} point, {} area ({})",
        scene.lights().len(),
        area.len(),
        area.iter()
            .map(|&i| scene.objects()[i].name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (who, uses) in [
        ("the tracers and the rasterizer", LightUse::All),
        ("radiosity", LightUse::Emitters),
    ] {
        if let Some(u) = scene.unlit(uses) {
            let _ = writeln!(s, "warning for {who}: {u}");
        }
    }
    let f = scene.features();
    let on: Vec<&str> = [
        ("transparency", f.transparency),
        ("gloss", f.gloss),
        ("area lights", f.area_lights),
        ("aperture", f.aperture),
        ("motion", f.motion),
        ("textures", f.textures),
        ("shading normals", f.shading_normals),
        ("environment", scene.environment().is_some()),
    ]
    .into_iter()
    .filter_map(|(n, v)| v.then_some(n))
    .collect();
    let _ = writeln!(
        s,
        "features: {}",
        if on.is_empty() {
            "none".into()
        } else {
            on.join(", ")
        }
    );
    s
}

/// `strahl info`.
pub(crate) fn run(a: &InfoArgs) -> Result<(), Failure> {
    let (scene, name) = load_scene(a.scene.as_deref())?;
    print!("{}", describe(&scene, &name));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::describe;

    #[test]
    fn the_cornell_box_is_described() {
        let s = describe(&strahl::scene::presets::cornell_box(), "box");
        assert!(s.contains("camera: 256×256 px"));
        assert!(s.contains("primitives: 38"));
        assert!(s.contains("lights: 0 point, 1 area"));
        assert!(s.contains("features: area lights"));
        assert!(!s.contains("warning"));
        let dark = strahl::scene::presets::cornell_box()
            .to_builder()
            .retain_objects(|o| o.name != "light")
            .build()
            .unwrap();
        let s = describe(&dark, "dark");
        assert!(s.contains("warning for the tracers and the rasterizer: the scene has no light"));
        assert!(s.contains("warning for radiosity: the scene has no light"));
    }
}
