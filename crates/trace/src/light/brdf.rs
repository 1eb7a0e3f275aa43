//! Sampling the local model's BRDF times the cosine; documented on the public
//! [`Strategy::Brdf`](crate::Strategy::Brdf).

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};
use strahl_geometry::Frame;
use strahl_sampling::warp::{phong_lobe_pdf, square_to_cosine_hemisphere, square_to_phong_lobe};
use strahl_scene::Material;

use super::emitter::mean;
use super::positive;
use crate::optics::reflect;

/// The lobes of a shading point's BRDF.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lobes {
    normal: Frame,
    mirror: Frame,
    /// The probability of the diffuse lobe.
    diffuse: f32,
    exponent: f32,
}

impl Lobes {
    /// The lobes at a point with unit normal `n` (facing the viewer) seen along the unit eye
    /// direction `d`; `None` if the material reflects nothing by its local model.
    pub(crate) fn new(material: &Material, n: Vec3, d: Vec3) -> Option<Self> {
        let (kd, ks) = (mean(material.diffuse), mean(material.specular));
        if !positive(kd + ks) {
            return None;
        }
        Some(Self {
            normal: Frame::from_z(n),
            mirror: Frame::from_z(reflect(d, n)),
            diffuse: kd / (kd + ks),
            exponent: material.shininess,
        })
    }

    /// Whether the diffuse lobe carries at least half the albedo.
    pub(crate) fn mostly_diffuse(&self) -> bool {
        self.diffuse >= 0.5
    }

    /// Whether both lobes are present (else [`Lobes::sample`] ignores its 1-D number).
    pub(crate) fn chooses(&self) -> bool {
        self.diffuse > 0.0 && self.diffuse < 1.0
    }

    /// A direction for the 1-D number `choice` (which lobe) and the 2-D number `u` (where in
    /// it); it may lie below the horizon (then it contributes nothing).
    pub(crate) fn sample(&self, choice: f32, u: Vec2) -> Vec3 {
        if choice < self.diffuse {
            self.normal.to_world(square_to_cosine_hemisphere(u))
        } else {
            self.mirror.to_world(square_to_phong_lobe(u, self.exponent))
        }
    }

    /// The mixture's density p_B(ω) for a unit direction ω (0 below the horizon).
    pub(crate) fn pdf(&self, w: Vec3) -> f32 {
        let cos = self.normal.to_local(w).z;
        if cos <= 0.0 {
            return 0.0;
        }
        let mut p = self.diffuse * cos * FRAC_1_PI;
        if self.diffuse < 1.0 {
            p += (1.0 - self.diffuse) * phong_lobe_pdf(self.mirror.to_local(w), self.exponent);
        }
        p
    }
}
