//! The Light Buffer: a direction cube around each point light whose cells list the
//! primitives that can block a shadow ray in that direction.
//!
//! Haines and Greenberg, "The Light Buffer: A Shadow-Testing Accelerator", IEEE CG&A 6(9),
//! 1986. Around a light at `L` the directions `ω = x − L` are split among the six faces of a
//! cube: face `(k, s)` (axis `k`, sign `s`) holds the `ω` with `|ω_k| = max |ωᵢ|` and
//! `s ω_k > 0`, and maps `ω` to the face coordinates `(u, v) = (ω_a, ω_b) / |ω_k|` ∈ [−1, 1]²,
//! `a = k + 1, b = k + 2 (mod 3)`; each face is a grid of `resolution²` cells. A shadow ray
//! toward the light reads one cell (the direction from `L` to the ray's origin) and tests only
//! the primitives listed there.
//!
//! - Lists are conservative. Each primitive is enclosed in a convex polytope (itself for
//!   triangles and parallelograms, the circumscribed octagon of a disk, the bounding cube of a
//!   sphere), clipped to the half-space `s ω_k ≥ ρ/4` (`ρ` the primitive's nearest distance
//!   from `L`; every direction of the face comes from there) and projected centrally onto the
//!   face plane; the projection of a convex set in front of `L` is the convex hull of the
//!   projected vertices. A cell is listed if that hull, grown by a margin `m`, overlaps it (a
//!   2-D separating-axis test over the hull's edges and the cell's axes); for spheres the
//!   cell's bounding cone must also meet the sphere's cone, `∠(axis, c − L) ≤ θ_cell +
//!   asin((r + ε) / |c − L|)`. The margin `m = 4 ε/ρ + 10⁻⁵` covers an angular error
//!   `asin(ε/ρ)` (the gnomonic map stretches angles by at most `sec²θ ≤ 3` on a face), where
//!   `ε = 2⁻¹⁶ · S`, `S` the largest coordinate or extent of scene and lights: how far a
//!   shadow ray's line may pass from `L` (f32 rounding of `L − o`, ≈ 10⁻⁷ S) plus how far
//!   outside a shape the f32 primitive tests may report a hit. A primitive within `20 ε` of
//!   the light (or containing it) is listed in every cell. All of this runs in f64.
//! - Lists are sorted by `ρ`. A shadow ray's segment `o + t d`, `t ∈ (t_min, t_max)`, lies on
//!   the half-line from `L` through `o`, at distances at most `|o + t_min d − L|` from `L`, so
//!   the scan stops at the first candidate with `ρ` beyond that (plus `ε`).
//!
//! The query's precondition: the ray's line passes within `ε/4` of the light (computed in
//! f64), the segment lies on the origin's side of it (`t_max ≤ s_L`, the parameter of the
//! point nearest `L`), `t_min ≥ 0`, and the origin is at least `20 ε` from `L`.
//! [`Ray::spawn_to`] toward the light satisfies it. A ray that violates it is answered by
//! testing every primitive (brute force), so the answer is always right; only its cost
//! differs.
//!
//! Static geometry only: primitives do not move (`ray.time` is ignored), and a light or a
//! primitive that moves needs a new Light Buffer.

use glam::{DVec2, DVec3, Vec3};
use strahl_geometry::{Primitive, Ray, TraversalStats, WatertightRay};

use crate::counter::{Counter, NoCount};

/// A Light Buffer: one direction cube per point light, whose cells list the primitives that
/// can block a shadow ray in their directions, nearest first.
///
/// # Complexity
/// Build: O(lights · (n + listed cells)), each primitive clipped and projected onto six
/// faces. Memory: O(lights · 6 · resolution² + references). Query: O(1) to find the cell,
/// then one test per candidate nearer than the ray's origin, up to the first blocker.
///
/// ```
/// use strahl_bvh::LightBuffer;
/// use strahl_geometry::{Intersect, Primitive, PrimitiveList, Ray, Sphere};
/// use glam::Vec3;
///
/// let prims: Vec<Primitive> = vec![Sphere::new(Vec3::new(0.0, 2.0, 0.0), 0.5).into()];
/// let light = Vec3::new(0.0, 5.0, 0.0);
/// let lb = LightBuffer::new(prims.clone(), &[light], 8);
/// let brute = PrimitiveList::new(prims);
/// for p in [Vec3::ZERO, Vec3::new(3.0, 0.0, 0.0)] {
///     let shadow = Ray::spawn_to(p, Vec3::Y, light);
///     assert_eq!(lb.occluded(0, &shadow), brute.occluded(&shadow));
/// }
/// assert!(lb.occluded(0, &Ray::spawn_to(Vec3::ZERO, Vec3::Y, light)));
/// // Straight below the light the sphere is a candidate; sideways it is not.
/// assert_eq!(lb.candidates(0, -Vec3::Y), &[0]);
/// assert!(lb.candidates(0, Vec3::X).is_empty());
/// ```
#[derive(Clone, Debug)]
pub struct LightBuffer {
    primitives: Vec<Primitive>,
    lights: Vec<Vec3>,
    resolution: u32,
    /// Cell `c`'s candidates are `items[offsets[c] .. offsets[c + 1]]`.
    offsets: Vec<usize>,
    items: Vec<u32>,
    /// Lower bounds of the candidates' distances from the light, ascending within a cell.
    near: Vec<f32>,
    eps: f64,
}

impl LightBuffer {
    /// The Light Buffer of `primitives` for the point lights at `lights`, with
    /// `resolution × resolution` cells on each face of each light's direction cube.
    ///
    /// # Panics
    /// If `resolution` is 0, if there are more than `u32::MAX` primitives, or if the number of
    /// cells overflows `usize`.
    #[must_use]
    pub fn new(primitives: Vec<Primitive>, lights: &[Vec3], resolution: u32) -> Self {
        assert!(
            resolution > 0,
            "LightBuffer::new: resolution must be positive"
        );
        assert!(
            u32::try_from(primitives.len()).is_ok(),
            "at most u32::MAX primitives"
        );
        let res = resolution as usize;
        let per_light = res
            .checked_mul(res)
            .and_then(|r| r.checked_mul(6))
            .expect("LightBuffer::new: too many cells");
        per_light
            .checked_mul(lights.len())
            .expect("LightBuffer::new: too many cells");
        let ids: Vec<u32> = (0..primitives.len() as u32)
            .filter(|&i| !primitives[i as usize].is_degenerate())
            .collect();
        let scale = ids.iter().fold(0.0f64, |s, &i| {
            let b = primitives[i as usize].aabb();
            let e = (b.max - b.min).max_element();
            s.max(f64::from(b.min.abs().max(b.max.abs()).max_element().max(e)))
        });
        let scale = lights
            .iter()
            .fold(scale, |s, l| s.max(f64::from(l.abs().max_element())));
        let eps = scale * 2f64.powi(-16) + 1e-30;
        let mut offsets = vec![0];
        let (mut items, mut near) = (Vec::new(), Vec::new());
        for &light in lights {
            let mut cells: Vec<Vec<(f32, u32)>> = vec![Vec::new(); per_light];
            for &i in &ids {
                insert(
                    &primitives[i as usize],
                    i,
                    light.as_dvec3(),
                    res,
                    eps,
                    &mut cells,
                );
            }
            for mut cell in cells {
                cell.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                near.extend(cell.iter().map(|c| c.0));
                items.extend(cell.iter().map(|c| c.1));
                offsets.push(items.len());
            }
        }
        Self {
            primitives,
            lights: lights.to_vec(),
            resolution,
            offsets,
            items,
            near,
            eps,
        }
    }

    /// The primitives, in index order.
    #[inline]
    #[must_use]
    pub fn primitives(&self) -> &[Primitive] {
        &self.primitives
    }

    /// The light positions, in index order.
    #[inline]
    #[must_use]
    pub fn lights(&self) -> &[Vec3] {
        &self.lights
    }

    /// The number of cells along an edge of a cube face.
    #[inline]
    #[must_use]
    pub fn resolution(&self) -> u32 {
        self.resolution
    }

    /// The number of cells of all lights: `lights · 6 · resolution²`.
    #[inline]
    #[must_use]
    pub fn cell_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The total number of entries in all cells' lists.
    #[inline]
    #[must_use]
    pub fn references(&self) -> usize {
        self.items.len()
    }

    /// The candidates of light `light` in the cell holding `direction` (from the light),
    /// nearest first.
    ///
    /// # Panics
    /// If `light` is out of range.
    #[must_use]
    pub fn candidates(&self, light: usize, direction: Vec3) -> &[u32] {
        assert!(light < self.lights.len(), "no light {light}");
        let c = self.cell(light, direction);
        &self.items[self.offsets[c]..self.offsets[c + 1]]
    }

    /// Whether anything blocks the shadow ray `ray` toward light `light` within the ray's
    /// interval, with the same primitive tests as brute force. See the module documentation
    /// for the precondition; a ray that violates it is answered by brute force.
    ///
    /// # Panics
    /// If `light` is out of range.
    #[must_use]
    pub fn occluded(&self, light: usize, ray: &Ray) -> bool {
        self.query(light, ray, &mut NoCount)
    }

    /// [`LightBuffer::occluded`], adding what it cost to `stats`: one shadow ray, one cell
    /// visit (none for brute force), the primitive tests, and an early exit when the answer
    /// came from an empty cell or from a blocker before the end of the list.
    ///
    /// # Panics
    /// If `light` is out of range.
    pub fn occluded_counted(&self, light: usize, ray: &Ray, stats: &mut TraversalStats) -> bool {
        stats.shadow_rays += 1;
        self.query(light, ray, stats)
    }

    /// The cell index of `direction` from light `light`.
    #[inline]
    fn cell(&self, light: usize, d: Vec3) -> usize {
        let res = self.resolution as usize;
        let a = d.abs();
        let k = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let face = 2 * k + usize::from(d[k] < 0.0);
        let cell = |x: f32| (((x / a[k] + 1.0) * 0.5 * res as f32) as usize).min(res - 1);
        let (i, j) = (cell(d[(k + 1) % 3]), cell(d[(k + 2) % 3]));
        ((light * 6 + face) * res + j) * res + i
    }

    #[inline]
    fn query<C: Counter>(&self, light: usize, ray: &Ray, c: &mut C) -> bool {
        let l = self.lights[light];
        let Some(far) = self.reach(l, ray) else {
            return self.brute(ray, c);
        };
        c.visit();
        let cell = self.cell(light, ray.origin - l);
        let (start, end) = (self.offsets[cell], self.offsets[cell + 1]);
        if start == end {
            c.early();
            return false;
        }
        let tri = WatertightRay::new(ray);
        let limit = far + self.eps;
        let mut tests = 0;
        for k in start..end {
            if f64::from(self.near[k]) > limit {
                break;
            }
            tests += 1;
            if self.primitives[self.items[k] as usize].occludes(ray, &tri) {
                c.tests(tests);
                if k + 1 < end {
                    c.early();
                }
                return true;
            }
        }
        c.tests(tests);
        false
    }

    /// If `ray` meets the precondition for the light at `l`, the farthest distance from `l`
    /// of its segment.
    #[inline]
    fn reach(&self, l: Vec3, ray: &Ray) -> Option<f64> {
        let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
        let w = l.as_dvec3() - o;
        let dd = d.length_squared();
        let s_l = w.dot(d) / dd;
        let off = (w - s_l * d).length_squared();
        let tol = 0.25 * self.eps;
        let ok = dd > 0.0
            && off <= tol * tol
            && ray.t_min >= 0.0
            && f64::from(ray.t_max) <= s_l
            && w.length_squared() >= (20.0 * self.eps).powi(2);
        let far = (o + f64::from(ray.t_min) * d - l.as_dvec3()).length();
        (ok && far.is_finite()).then_some(far)
    }

    fn brute<C: Counter>(&self, ray: &Ray, c: &mut C) -> bool {
        let tri = WatertightRay::new(ray);
        for (i, p) in self.primitives.iter().enumerate() {
            if p.occludes(ray, &tri) {
                c.tests(i as u64 + 1);
                if i + 1 < self.primitives.len() {
                    c.early();
                }
                return true;
            }
        }
        c.tests(self.primitives.len() as u64);
        false
    }
}

/// Lists primitive `p` (number `index`) in the cells of the light at `l` it may cover.
fn insert(
    p: &Primitive,
    index: u32,
    l: DVec3,
    res: usize,
    eps: f64,
    cells: &mut [Vec<(f32, u32)>],
) {
    let rho = distance(p, l);
    let near = ((rho - eps) * (1.0 - 1e-6)).max(0.0) as f32;
    if rho <= 20.0 * eps {
        for cell in cells.iter_mut() {
            cell.push((near, index));
        }
        return;
    }
    let (points, edges) = polytope(p, l);
    let margin = 4.0 * eps / rho + 1e-5;
    let sphere = match p {
        Primitive::Sphere(s) => {
            let c = s.center.as_dvec3() - l;
            let r = f64::from(s.radius) + eps;
            Some((c.normalize(), (r / c.length()).min(1.0).asin() + 2e-5))
        }
        _ => None,
    };
    let cell_size = 2.0 / res as f64;
    for face in 0..6 {
        let (k, s) = (face / 2, if face % 2 == 0 { 1.0 } else { -1.0 });
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        let h = 0.25 * rho;
        let project = |q: DVec3| DVec2::new(q[a], q[b]) / (s * q[k]);
        let mut proj: Vec<DVec2> = points
            .iter()
            .filter(|q| s * q[k] >= h)
            .map(|&q| project(q))
            .collect();
        for &(i, j) in &edges {
            let (p0, p1) = (points[i], points[j]);
            let (z0, z1) = (s * p0[k] - h, s * p1[k] - h);
            if (z0 < 0.0) != (z1 < 0.0) {
                let t = z0 / (z0 - z1);
                let mut q = p0 + t * (p1 - p0);
                q[k] = s * h;
                proj.push(project(q));
            }
        }
        if proj.is_empty() {
            continue;
        }
        let hull = convex_hull(proj);
        let (lo, hi) = hull.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), &q| (lo.min(q), hi.max(q)),
        );
        let (lo, hi) = (lo - margin, hi + margin);
        if lo.x > 1.0 || lo.y > 1.0 || hi.x < -1.0 || hi.y < -1.0 {
            continue;
        }
        let index_of = |x: f64| (((x + 1.0) / cell_size).floor().max(0.0) as usize).min(res - 1);
        for j in index_of(lo.y)..=index_of(hi.y) {
            for i in index_of(lo.x)..=index_of(hi.x) {
                let c0 = DVec2::new(-1.0 + i as f64 * cell_size, -1.0 + j as f64 * cell_size);
                let center = c0 + 0.5 * cell_size;
                if separated(&hull, center, 0.5 * cell_size + margin) {
                    continue;
                }
                let outside_cone = sphere.is_some_and(|(axis, angle)| {
                    !cone_meets(face_dir(k, s, center), cell_size, axis, angle)
                });
                if outside_cone {
                    continue;
                }
                cells[(face * res + j) * res + i].push((near, index));
            }
        }
    }
}

/// The unit direction of face point `(u, v)` on face `(k, s)`.
fn face_dir(k: usize, s: f64, uv: DVec2) -> DVec3 {
    let mut d = DVec3::ZERO;
    d[k] = s;
    d[(k + 1) % 3] = uv.x;
    d[(k + 2) % 3] = uv.y;
    d.normalize()
}

/// Whether the cone of directions of a cell (centre direction `dir`, edge `size` in face
/// coordinates) meets the cone `(axis, angle)`.
fn cone_meets(dir: DVec3, size: f64, axis: DVec3, angle: f64) -> bool {
    // The cell's corners are at most `size/√2` from its centre in face coordinates, and the
    // face map shrinks angles, so `size/√2` bounds the cell's half-angle.
    let half = size * std::f64::consts::FRAC_1_SQRT_2;
    dir.dot(axis).clamp(-1.0, 1.0).acos() <= half + angle
}

/// Whether the square of centre `c` and half-edge `h` lies outside one of the hull's edges.
fn separated(hull: &[DVec2], c: DVec2, h: f64) -> bool {
    if hull.len() < 3 {
        return false;
    }
    (0..hull.len()).any(|i| {
        let (p, q) = (hull[i], hull[(i + 1) % hull.len()]);
        let e = q - p;
        let n = DVec2::new(e.y, -e.x);
        n.dot(c - p) - (n.x.abs() + n.y.abs()) * h > 0.0
    })
}

/// Andrew's monotone chain: the convex hull, counter-clockwise, collinear points dropped.
fn convex_hull(mut pts: Vec<DVec2>) -> Vec<DVec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * pts.len());
    for &p in &pts {
        hull_push(&mut hull, 0, p);
    }
    hull.pop();
    let upper = hull.len();
    for &p in pts.iter().rev() {
        hull_push(&mut hull, upper, p);
    }
    hull.pop();
    hull
}

/// One step of the monotone chain: drop the points from `start` on that do not turn left.
fn hull_push(hull: &mut Vec<DVec2>, start: usize, p: DVec2) {
    while hull.len() >= start + 2 {
        let (o, a) = (hull[hull.len() - 2], hull[hull.len() - 1]);
        if (a - o).perp_dot(p - o) > 0.0 {
            break;
        }
        hull.pop();
    }
    hull.push(p);
}

/// A convex polytope enclosing `p`, relative to `l`: its vertices and edges.
fn polytope(p: &Primitive, l: DVec3) -> (Vec<DVec3>, Vec<(usize, usize)>) {
    let ring = |n: usize| (0..n).map(|i| (i, (i + 1) % n)).collect::<Vec<_>>();
    match p {
        Primitive::Triangle(t) => (
            vec![
                t.v0.as_dvec3() - l,
                t.v1.as_dvec3() - l,
                t.v2.as_dvec3() - l,
            ],
            ring(3),
        ),
        Primitive::Quad(q) => (q.corners().map(|v| v.as_dvec3() - l).to_vec(), ring(4)),
        Primitive::Disk(d) => {
            let n = d.normal.as_dvec3().normalize();
            let e1 = if n.x.abs() > 0.9 { DVec3::Y } else { DVec3::X }
                .cross(n)
                .normalize();
            let e2 = n.cross(e1);
            // The regular octagon circumscribing the disk, a hair larger.
            let r = f64::from(d.radius) / (std::f64::consts::PI / 8.0).cos() * (1.0 + 1e-9);
            let c = d.center.as_dvec3() - l;
            let pts = (0..8)
                .map(|i| {
                    let (s, co) = (i as f64 * std::f64::consts::FRAC_PI_4).sin_cos();
                    c + r * (co * e1 + s * e2)
                })
                .collect();
            (pts, ring(8))
        }
        Primitive::Sphere(s) => {
            let c = s.center.as_dvec3() - l;
            let r = f64::from(s.radius) * (1.0 + 1e-9);
            let pts = (0..8)
                .map(|j| {
                    let sign = |bit: usize| if j & bit != 0 { 1.0 } else { -1.0 };
                    c + r * DVec3::new(sign(1), sign(2), sign(4))
                })
                .collect();
            let edges = (0..8usize)
                .flat_map(|j| [1, 2, 4].map(move |bit| (j, j ^ bit)))
                .filter(|&(i, j)| i < j)
                .collect();
            (pts, edges)
        }
    }
}

/// The distance from `l` to the nearest point of `p` (0 inside a sphere).
fn distance(p: &Primitive, l: DVec3) -> f64 {
    match p {
        Primitive::Triangle(t) => {
            point_triangle(l, t.v0.as_dvec3(), t.v1.as_dvec3(), t.v2.as_dvec3())
        }
        Primitive::Quad(q) => {
            let [a, b, c, d] = q.corners().map(|v| v.as_dvec3());
            point_triangle(l, a, b, c).min(point_triangle(l, a, c, d))
        }
        Primitive::Sphere(s) => ((l - s.center.as_dvec3()).length() - f64::from(s.radius)).max(0.0),
        Primitive::Disk(d) => {
            let n = d.normal.as_dvec3().normalize();
            let c = d.center.as_dvec3();
            let w = l - c;
            let in_plane = w - n * n.dot(w);
            let r = f64::from(d.radius);
            let len = in_plane.length();
            let q = if len > r {
                in_plane * (r / len)
            } else {
                in_plane
            };
            (w - q).length()
        }
    }
}

/// The distance from `p` to the triangle `abc` (Ericson, Real-Time Collision Detection §5.1.5).
fn point_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ap.length();
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return bp.length();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (ap - ab * (d1 / (d1 - d3))).length();
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return cp.length();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (ap - ac * (d2 / (d2 - d6))).length();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (bp - (c - b) * w).length();
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (ap - ab * v - ac * w).length()
}
