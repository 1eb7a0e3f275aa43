//! Embree 3 through the `embree` crate (Debian's `libembree-dev`), same triangles and rays.

use embree::{Device, Geometry, IntersectContext, RayHit, TriangleMesh};
use strahl::geometry::{Ray, Triangle};

pub(crate) struct Peer {
    // Field order: the committed scene borrows the scene, which borrows the device.
    scene: embree::CommittedScene<'static>,
}

impl Peer {
    /// Builds a scene (default, medium quality). The device and scene are leaked: they live
    /// for the benchmark run.
    pub(crate) fn new(tris: &[Triangle]) -> Self {
        let device: &'static Device = Box::leak(Box::new(Device::new()));
        let mut mesh = TriangleMesh::unanimated(device, tris.len(), tris.len() * 3);
        {
            let mut verts = mesh.vertex_buffer.map();
            for (i, t) in tris.iter().enumerate() {
                for (k, v) in [t.v0, t.v1, t.v2].into_iter().enumerate() {
                    verts[3 * i + k] = cgmath_vec4(v);
                }
            }
        }
        {
            let mut idx = mesh.index_buffer.map();
            for i in 0..tris.len() {
                let b = 3 * i as u32;
                idx[i] = embree_index(b);
            }
        }
        let mut geom = Geometry::Triangle(mesh);
        geom.commit();
        let scene: &'static mut embree::Scene<'static> =
            Box::leak(Box::new(embree::Scene::new(device)));
        scene.attach_geometry(geom);
        let scene: &'static embree::Scene<'static> = scene;
        Self {
            scene: scene.commit(),
        }
    }

    fn ray(r: &Ray) -> embree::Ray {
        embree::Ray::segment(
            embree_vec3(r.origin),
            embree_vec3(r.direction),
            r.t_min,
            r.t_max,
        )
    }

    pub(crate) fn closest(&self, r: &Ray, coherent: bool) -> bool {
        let mut ctx = if coherent {
            IntersectContext::coherent()
        } else {
            IntersectContext::incoherent()
        };
        let mut rh = RayHit::new(Self::ray(r));
        self.scene.intersect(&mut ctx, &mut rh);
        rh.hit.hit()
    }

    pub(crate) fn occluded(&self, r: &Ray, coherent: bool) -> bool {
        let mut ctx = if coherent {
            IntersectContext::coherent()
        } else {
            IntersectContext::incoherent()
        };
        let mut ray = Self::ray(r);
        self.scene.occluded(&mut ctx, &mut ray);
        ray.tfar < 0.0 // Embree sets tfar to −∞ for an occluded ray
    }
}

fn cgmath_vec4(v: strahl::glam::Vec3) -> cgmath::Vector4<f32> {
    cgmath::Vector4::new(v.x, v.y, v.z, 0.0)
}

fn embree_vec3(v: strahl::glam::Vec3) -> cgmath::Vector3<f32> {
    cgmath::Vector3::new(v.x, v.y, v.z)
}

fn embree_index(b: u32) -> cgmath::Vector3<u32> {
    cgmath::Vector3::new(b, b + 1, b + 2)
}
