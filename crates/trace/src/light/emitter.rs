//! One emitter and how points on it are sampled from a receiver; documented on the public
//! [`EmitterSampling`](crate::EmitterSampling).

use std::f32::consts::{FRAC_1_PI, PI};

use glam::{Vec2, Vec3};
use strahl_geometry::{Aabb, Frame, Ray, Sphere, SurfacePoint, Triangle};
use strahl_sampling::warp::{
    SphericalRectangle, SphericalTriangle, bilinear_pdf, sample_sphere_solid_angle,
    sphere_solid_angle_pdf, square_to_bilinear, square_to_cosine_hemisphere, square_to_triangle,
    triangle_solid_angle,
};

use super::EmitterSampling;
use super::lambert::clipped_polygon_irradiance;
use crate::stats::LightMethods;

/// The shape of an emitter, at shutter open.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Shape {
    Triangle(Triangle),
    /// `corner + s·edge0 + t·edge1`, s, t ∈ [0, 1], edges orthogonal, normal `edge0 × edge1`.
    Rectangle {
        corner: Vec3,
        edge0: Vec3,
        edge1: Vec3,
    },
    Sphere(Sphere),
}

/// How a light sample was drawn (for the statistics).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    SphericalTriangle,
    SphericalRectangle,
    SphereCone,
    Area,
    BilinearArea,
    Cosine,
}

impl Method {
    pub(crate) fn count(self, m: &mut LightMethods) {
        match self {
            Self::SphericalTriangle => m.spherical_triangle += 1,
            Self::SphericalRectangle => m.spherical_rectangle += 1,
            Self::SphereCone => m.sphere_cone += 1,
            Self::Area => m.area += 1,
            Self::BilinearArea => m.bilinear_area += 1,
            Self::Cosine => m.cosine += 1,
        }
    }
}

/// The shading point that receives the light: position, unit normal facing the viewer (the
/// side that is lit), and the ray's instant.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Receiver {
    pub(crate) point: Vec3,
    pub(crate) normal: Vec3,
    pub(crate) time: f32,
}

/// A point on an emitter seen from a receiver.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LightSample {
    /// The point on the light (where the shadow ray ends) with the light's normal.
    pub(crate) at: SurfacePoint,
    /// The unit direction from the receiver to it.
    pub(crate) direction: Vec3,
    /// The solid-angle density of the direction.
    pub(crate) pdf: f32,
    pub(crate) method: Method,
}

/// An emissive surface ready for sampling.
#[derive(Clone, Debug)]
pub(crate) struct Emitter {
    pub(crate) shape: Shape,
    /// The unit normal of a planar emitter (the side it emits to); zero for a sphere.
    pub(crate) normal: Vec3,
    pub(crate) area: f32,
    /// Emitted radiance L_e.
    pub(crate) radiance: Vec3,
    /// Its displacement over the shutter interval.
    pub(crate) motion: Vec3,
    /// The largest coordinate of the shape (for offsetting shadow rays).
    pub(crate) magnitude: f32,
    /// L̄_e A, the mean channel's power over π: the light tree's weight, on the scale of the
    /// irradiance it sends to a point at unit distance (a leaf's exact importance).
    pub(crate) power: f32,
    /// Its bounds over the shutter interval.
    pub(crate) bounds: Aabb,
}

/// Which map samples an emitter from a receiver, decided from (x, n) alone.
#[derive(Clone, Copy)]
enum Map {
    Triangle(SphericalTriangle),
    Rectangle(SphericalRectangle),
    Area,
    /// A rectangle by area, (s, t) warped by the bilinear interpolation of the geometry term
    /// at its corners (the weights in [`Prepared::weights`]).
    BilinearArea,
    Cosine,
    Cone,
}

/// An emitter as seen from one receiver: the map that samples it, with the cosine warp's
/// corner weights and the shift to the receiver's instant, computed once for all the
/// receiver's samples of it.
#[derive(Clone, Copy)]
pub(crate) struct Prepared {
    map: Map,
    /// The bilinear warp's corner weights (with [`EmitterSampling::Projected`]).
    weights: Option<[f32; 4]>,
    shift: Vec3,
}

/// The largest solid angle bound A/h² (h the distance to the light's plane) below which
/// [`EmitterSampling::Projected`] samples a rectangle by area, warped by the bilinear
/// interpolation of the geometry term cos θ_x cos θ_y / r² at its corners, instead of by the
/// spherical rectangle: the light is then small and far enough that the geometry term is
/// nearly bilinear over it, and the map costs a few multiplications instead of the spherical
/// rectangle's inverse trigonometry (measured by `cargo bench --bench distributed`).
/// On the Cornell box at 64 spp this takes 82 % of the light samples and left the RMSE
/// within 0.3 % of the spherical rectangle's everywhere (4.2864e-4 against 4.2975e-4).
pub(crate) const BILINEAR_AREA_MAX_SOLID_ANGLE: f32 = 1.0;

/// The mean of the channels.
#[inline]
pub(crate) fn mean(c: Vec3) -> f32 {
    (c.x + c.y + c.z) / 3.0
}

impl Emitter {
    pub(crate) fn new(shape: Shape, radiance: Vec3, motion: Vec3) -> Self {
        let (normal, area, bounds) = match shape {
            Shape::Triangle(t) => (t.normal().unwrap_or(Vec3::ZERO), t.area(), t.aabb()),
            Shape::Rectangle {
                corner,
                edge0,
                edge1,
            } => (
                edge0.cross(edge1).normalize_or_zero(),
                edge0.cross(edge1).length(),
                Aabb::from_points([
                    corner,
                    corner + edge0,
                    corner + edge1,
                    corner + edge0 + edge1,
                ]),
            ),
            Shape::Sphere(s) => (Vec3::ZERO, s.area(), s.aabb()),
        };
        let moved = Aabb {
            min: bounds.min + motion,
            max: bounds.max + motion,
        };
        let magnitude = bounds.min.abs().max(bounds.max.abs()).max_element();
        Self {
            shape,
            normal,
            area,
            radiance,
            motion,
            magnitude: magnitude.max(moved.min.abs().max(moved.max.abs()).max_element()),
            power: mean(radiance) * area,
            bounds: bounds.union(moved),
        }
    }

    /// The vertices of a planar emitter (3 or 4, in order around it), shifted by `shift`.
    fn polygon(&self, shift: Vec3) -> ([Vec3; 4], usize) {
        match self.shape {
            Shape::Triangle(t) => ([t.v0 + shift, t.v1 + shift, t.v2 + shift, Vec3::ZERO], 3),
            Shape::Rectangle {
                corner,
                edge0,
                edge1,
            } => {
                let c = corner + shift;
                ([c, c + edge0, c + edge0 + edge1, c + edge1], 4)
            }
            Shape::Sphere(_) => ([Vec3::ZERO; 4], 0),
        }
    }

    /// Whether any of the light can reach the receiver's lit side, ignoring occlusion: the
    /// receiver is in front of a planar emitter and the emitter reaches above its horizon.
    pub(crate) fn can_light(&self, rx: &Receiver) -> bool {
        let shift = rx.time * self.motion;
        if let Shape::Sphere(s) = self.shape {
            let to = s.center + shift - rx.point;
            return rx.normal.dot(to) > -s.radius && to.length_squared() > s.radius * s.radius;
        }
        let (v, k) = self.polygon(shift);
        self.normal.dot(rx.point - v[0]) > 0.0
            && v[..k].iter().any(|q| rx.normal.dot(*q - rx.point) > 0.0)
    }

    /// The light's unoccluded irradiance at the receiver (mean channel), the selection's
    /// importance: Lambert's formula for a polygon clipped to the receiver's hemisphere, and an
    /// upper bound for a sphere. Positive wherever [`Emitter::can_light`] holds (floored at
    /// 10⁻⁴ of L̄_e times the solid angle bound, so that rounding never makes it 0).
    pub(crate) fn importance(&self, rx: &Receiver) -> f32 {
        if !self.can_light(rx) {
            return 0.0;
        }
        let shift = rx.time * self.motion;
        let le = mean(self.radiance);
        if let Shape::Sphere(s) = self.shape {
            let to = s.center + shift - rx.point;
            let d = to.length();
            let sin_max = (s.radius / d).min(1.0);
            let cos_max = (1.0 - sin_max * sin_max).max(0.0).sqrt();
            let omega = 2.0 * PI * sin_max * sin_max / (1.0 + cos_max);
            let theta_c = (rx.normal.dot(to) / d).clamp(-1.0, 1.0).acos();
            let cos = (theta_c - sin_max.asin()).max(0.0).cos().max(1e-4);
            return le * omega * cos;
        }
        let (v, k) = self.polygon(shift);
        let e = clipped_polygon_irradiance(rx.point, rx.normal, &v[..k]);
        let d2 = (v[0] - rx.point).length_squared().max(f32::MIN_POSITIVE);
        let bound = (self.area / d2).min(2.0 * PI);
        le * e.max(1e-4 * bound)
    }

    /// The solid angle the emitter subtends from the receiver (sr; 0 from behind a planar one
    /// or inside a sphere).
    pub(crate) fn solid_angle(&self, rx: &Receiver) -> f32 {
        let shift = rx.time * self.motion;
        let p = rx.point;
        match self.shape {
            Shape::Sphere(s) => {
                let d2 = (s.center + shift - p).length_squared();
                let sin2 = s.radius * s.radius / d2;
                if sin2 >= 1.0 {
                    return 0.0;
                }
                2.0 * PI * sin2 / (1.0 + (1.0 - sin2).sqrt())
            }
            _ => {
                let (v, k) = self.polygon(shift);
                let tri = triangle_solid_angle(p, v[0], v[1], v[2]);
                if k == 4 {
                    tri + triangle_solid_angle(p, v[0], v[2], v[3])
                } else {
                    tri
                }
            }
        }
    }

    /// A cheap upper bound of [`Emitter::solid_angle`]: min(2π, A/h²) with h the distance to
    /// a planar emitter's plane (0 from behind it), the exact cone for a sphere.
    pub(crate) fn solid_angle_upper(&self, rx: &Receiver) -> f32 {
        if let Shape::Sphere(_) = self.shape {
            return self.solid_angle(rx);
        }
        let (v, _) = self.polygon(rx.time * self.motion);
        let h = self.normal.dot(rx.point - v[0]);
        if h > 0.0 {
            (self.area / (h * h)).min(2.0 * PI)
        } else {
            0.0
        }
    }

    /// Which map applies at the receiver, with the emitter shifted to the receiver's instant.
    fn map(&self, rx: &Receiver, mode: EmitterSampling, shift: Vec3) -> Map {
        let p = rx.point;
        if let Shape::Sphere(_) = self.shape {
            return Map::Cone;
        }
        if mode == EmitterSampling::Area {
            return Map::Area;
        }
        let (min, max) = match self.shape {
            Shape::Triangle(_) => (
                SphericalTriangle::MIN_SOLID_ANGLE,
                SphericalTriangle::MAX_SOLID_ANGLE,
            ),
            _ => (
                SphericalRectangle::MIN_SOLID_ANGLE,
                SphericalRectangle::MAX_SOLID_ANGLE,
            ),
        };
        // Bounds first: with h the distance to the plane and r the farthest vertex,
        // A h/r³ ≤ Ω ≤ A/h², which settle most points without the exact Ω.
        let (v, k) = self.polygon(shift);
        let h = self.normal.dot(p - v[0]);
        let r2 = v[..k]
            .iter()
            .map(|q| (*q - p).length_squared())
            .fold(0.0, f32::max);
        let (lower, upper) = (self.area * h / (r2 * r2.sqrt()), self.area / (h * h));
        if mode == EmitterSampling::Projected
            && matches!(self.shape, Shape::Rectangle { .. })
            && upper <= BILINEAR_AREA_MAX_SOLID_ANGLE
        {
            return Map::BilinearArea;
        }
        let spherical = if lower >= min && upper <= max {
            true
        } else {
            let omega = self.solid_angle(rx);
            if omega > max {
                return Map::Cosine;
            }
            omega >= min
        };
        if !spherical {
            return Map::Area;
        }
        match self.shape {
            Shape::Triangle(_) => {
                SphericalTriangle::new(p, v[0], v[1], v[2]).map_or(Map::Area, Map::Triangle)
            }
            Shape::Rectangle { edge0, edge1, .. } => {
                SphericalRectangle::new(p, v[0], edge0, edge1).map_or(Map::Area, Map::Rectangle)
            }
            Shape::Sphere(_) => unreachable!("spheres take the cone"),
        }
    }

    /// The bilinear warp's corner weights: the receiver's cosines toward the points that the
    /// square's corners (0, 0), (1, 0), (0, 1), (1, 1) map to, floored at 0.01 (pbrt-v4).
    fn weights(n: Vec3, corners: [Vec3; 4]) -> [f32; 4] {
        corners.map(|w| n.dot(w).max(0.01))
    }

    /// The geometry term G = cos θ_x cos θ_y / r² at a rectangle's corners (0, 0), (1, 0),
    /// (0, 1), (1, 1) in (s, t) order, floored at 1 % of the largest (and at the smallest
    /// positive float), the weights of [`Map::BilinearArea`].
    fn geometry_weights(&self, rx: &Receiver, shift: Vec3) -> [f32; 4] {
        let (v, _) = self.polygon(shift);
        let g = [v[0], v[1], v[3], v[2]].map(|q| {
            let d = q - rx.point;
            let r2 = d.length_squared();
            (rx.normal.dot(d) * -self.normal.dot(d)).max(0.0) / (r2 * r2)
        });
        let floor = (0.01 * g.iter().fold(0.0f32, |a, &b| a.max(b))).max(f32::MIN_POSITIVE);
        g.map(|x| x.max(floor))
    }

    /// The emitter as seen from the receiver, ready for [`Emitter::sample_prepared`] and
    /// [`Emitter::pdf_prepared`].
    pub(crate) fn prepare(&self, rx: &Receiver, mode: EmitterSampling) -> Prepared {
        let shift = rx.time * self.motion;
        let map = self.map(rx, mode, shift);
        let corners = match &map {
            Map::Triangle(st) => {
                let [a, b, c] = st.vertices();
                Some([b, b, a, c])
            }
            Map::Rectangle(_) => {
                let (v, _) = self.polygon(shift);
                Some([v[0], v[1], v[3], v[2]].map(|q| (q - rx.point).normalize_or_zero()))
            }
            _ => None,
        };
        let weights = match map {
            Map::BilinearArea => Some(self.geometry_weights(rx, shift)),
            _ => corners
                .filter(|_| mode == EmitterSampling::Projected)
                .map(|c| Self::weights(rx.normal, c)),
        };
        Prepared {
            map,
            weights,
            shift,
        }
    }

    /// A point on the emitter seen from the receiver, for the 2-D number `u`; `None` if the
    /// sample cannot light the receiver (a cosine sample that missed, the back of the light,
    /// a degenerate direction).
    #[cfg(test)]
    pub(crate) fn sample(
        &self,
        rx: &Receiver,
        u: Vec2,
        mode: EmitterSampling,
    ) -> Option<LightSample> {
        self.sample_prepared(rx, &self.prepare(rx, mode), u)
    }

    /// A point on the emitter seen from the receiver, for the 2-D number `u`, the emitter
    /// prepared for it; `None` if the sample cannot light the receiver (a cosine sample that
    /// missed, the back of the light, a degenerate direction).
    pub(crate) fn sample_prepared(
        &self,
        rx: &Receiver,
        prep: &Prepared,
        u: Vec2,
    ) -> Option<LightSample> {
        let (p, shift) = (rx.point, prep.shift);
        // u warped by the bilinear interpolation of the receiver's cosines toward the corners,
        // and the warp's density.
        let warp = |u: Vec2| match prep.weights {
            Some(w) => {
                let uw = square_to_bilinear(u, w);
                (uw, bilinear_pdf(uw, w))
            }
            None => (u, 1.0),
        };
        let (y, ny, pdf, method) = match &prep.map {
            Map::Triangle(st) => {
                let (u, pu) = warp(u);
                let y = self.hit_plane(p, st.sample(u), shift)?;
                (y, self.normal, pu * st.pdf(), Method::SphericalTriangle)
            }
            Map::Rectangle(r) => {
                let (u, pu) = warp(u);
                (
                    r.sample(u),
                    self.normal,
                    pu * r.pdf(),
                    Method::SphericalRectangle,
                )
            }
            Map::Area => {
                let y = self.area_point(u, shift);
                let to = y - p;
                let r2 = to.length_squared();
                let cos_y = self.normal.dot(to).abs() / r2.sqrt();
                (y, self.normal, r2 / (self.area * cos_y), Method::Area)
            }
            Map::BilinearArea => {
                let (st, pu) = warp(u);
                let y = self.area_point(st, shift);
                let to = y - p;
                let r2 = to.length_squared();
                let cos_y = self.normal.dot(to).abs() / r2.sqrt();
                (
                    y,
                    self.normal,
                    pu * r2 / (self.area * cos_y),
                    Method::BilinearArea,
                )
            }
            Map::Cosine => {
                let w = Frame::from_z(rx.normal).to_world(square_to_cosine_hemisphere(u));
                let (_, y, _) = self.intersect(&Ray::new(p, w).with_time(rx.time))?;
                (y, self.normal, rx.normal.dot(w) * FRAC_1_PI, Method::Cosine)
            }
            Map::Cone => {
                let Shape::Sphere(s) = self.shape else {
                    unreachable!("a sphere's map")
                };
                let s = Sphere::new(s.center + shift, s.radius);
                let w = sample_sphere_solid_angle(u, p, s.center, s.radius)?;
                let (t0, t1) = s.intersect_roots(&Ray::new(p, w))?;
                let y = s.project(p + w * if t0 > 0.0 { t0 } else { t1 });
                (
                    y,
                    s.normal(y),
                    sphere_solid_angle_pdf(p, s.center, s.radius),
                    Method::SphereCone,
                )
            }
        };
        let direction = (y - p).try_normalize()?;
        // One-sided: the light leaves on its normal's side (a sphere: outward).
        if !(pdf.is_finite() && pdf > 0.0) || ny.dot(direction) >= 0.0 {
            return None;
        }
        Some(LightSample {
            at: SurfacePoint {
                point: y,
                normal: ny,
                magnitude: self.magnitude,
            },
            direction,
            pdf,
            method,
        })
    }

    /// The solid-angle density with which [`Emitter::sample`] draws the direction `w` from the
    /// receiver toward the point `y` on the emitter (0 if it never would).
    #[cfg(test)]
    pub(crate) fn pdf(&self, rx: &Receiver, w: Vec3, y: Vec3, mode: EmitterSampling) -> f32 {
        self.pdf_prepared(rx, &self.prepare(rx, mode), w, y)
    }

    /// The solid-angle density with which [`Emitter::sample_prepared`] draws the direction
    /// `w` from the receiver toward the point `y` on the emitter (0 if it never would).
    pub(crate) fn pdf_prepared(&self, rx: &Receiver, prep: &Prepared, w: Vec3, y: Vec3) -> f32 {
        let p = rx.point;
        match &prep.map {
            Map::Triangle(st) => {
                prep.weights
                    .map_or(1.0, |weights| bilinear_pdf(st.invert(w), weights))
                    * st.pdf()
            }
            Map::Rectangle(r) => {
                prep.weights
                    .map_or(1.0, |weights| bilinear_pdf(r.invert(y), weights))
                    * r.pdf()
            }
            Map::Area => {
                let to = y - p;
                let r2 = to.length_squared();
                r2 / (self.area * (self.normal.dot(to).abs() / r2.sqrt()))
            }
            Map::BilinearArea => {
                let Shape::Rectangle {
                    corner,
                    edge0,
                    edge1,
                } = self.shape
                else {
                    unreachable!("a rectangle's map")
                };
                let q = y - corner - prep.shift;
                let st = Vec2::new(
                    q.dot(edge0) / edge0.length_squared(),
                    q.dot(edge1) / edge1.length_squared(),
                );
                let to = y - p;
                let r2 = to.length_squared();
                let pu = prep
                    .weights
                    .map_or(1.0, |w| bilinear_pdf(st.clamp(Vec2::ZERO, Vec2::ONE), w));
                pu * r2 / (self.area * (self.normal.dot(to).abs() / r2.sqrt()))
            }
            Map::Cosine => rx.normal.dot(w).max(0.0) * FRAC_1_PI,
            Map::Cone => {
                let Shape::Sphere(s) = self.shape else {
                    unreachable!("a sphere's map")
                };
                sphere_solid_angle_pdf(p, s.center + prep.shift, s.radius)
            }
        }
    }

    /// Where the unit direction `w` from `p` meets the emitter's plane, if ahead.
    fn hit_plane(&self, p: Vec3, w: Vec3, shift: Vec3) -> Option<Vec3> {
        let (v, _) = self.polygon(shift);
        let t = self.normal.dot(v[0] - p) / self.normal.dot(w);
        (t.is_finite() && t > 0.0).then(|| p + t * w)
    }

    /// A point uniform in area (the 2-D number `u`), at shift.
    fn area_point(&self, u: Vec2, shift: Vec3) -> Vec3 {
        match self.shape {
            Shape::Triangle(t) => t.point(square_to_triangle(u)) + shift,
            Shape::Rectangle {
                corner,
                edge0,
                edge1,
            } => corner + shift + u.x * edge0 + u.y * edge1,
            Shape::Sphere(s) => s.center + shift,
        }
    }

    /// The nearest hit of `ray` (any direction length) with the emitter at the ray's time:
    /// the parameter, the point and the emitter's normal there.
    pub(crate) fn intersect(&self, ray: &Ray) -> Option<(f32, Vec3, Vec3)> {
        let shift = ray.time * self.motion;
        match self.shape {
            Shape::Triangle(t) => {
                let t = Triangle::new(t.v0 + shift, t.v1 + shift, t.v2 + shift);
                let hit = t.intersect(ray)?;
                Some((hit.t, t.point(hit.barycentrics()), self.normal))
            }
            Shape::Rectangle {
                corner,
                edge0,
                edge1,
            } => {
                let q = strahl_geometry::Quad::new(corner + shift, edge0, edge1);
                let hit = q.intersect(ray)?;
                Some((hit.t, q.point(hit.uv), self.normal))
            }
            Shape::Sphere(s) => {
                let s = Sphere::new(s.center + shift, s.radius);
                let hit = s.intersect(ray)?;
                let y = s.project(ray.at(hit.t));
                Some((hit.t, y, s.normal(y)))
            }
        }
    }
}
