//! Analytic form factors from a differential area to a polygon, and their area average over a
//! receiving polygon.
//!
//! # The contour integral
//!
//! The form factor from a differential area `dA` at `p` with unit normal `n̂` to a surface `A` is
//! the projected solid angle of `A` over π (Nusselt's analogue):
//!
//! ```text
//! F_{dA→A} = (1/π) ∫_{A} cos θ₁ cos θ₂ / s² dA = (1/π) ∫_{Ω(A)} (n̂·ω) dω .
//! ```
//!
//! For a polygon with vertices `vᵢ` Stokes' theorem turns this into a sum over edges (Lambert,
//! *Photometria*, 1760; in graphics: D. R. Baum, H. E. Rushmeier and J. M. Winget, *Improving
//! radiosity solutions through the use of analytically determined form-factors*, SIGGRAPH '89,
//! Computer Graphics 23(3), 325–334):
//!
//! ```text
//! F_{dA→A} = (1/2π) Σᵢ γᵢ · n̂·(Rᵢ × Rᵢ₊₁)/|Rᵢ × Rᵢ₊₁|,      Rᵢ = vᵢ − p,
//! ```
//!
//! where `γᵢ` is the angle between `Rᵢ` and `Rᵢ₊₁` (the arc the edge subtends) and the unit
//! vector is the normal of the plane through `p` and the edge. `γᵢ` is computed as
//! `atan2(|Rᵢ × Rᵢ₊₁|, Rᵢ·Rᵢ₊₁)`, accurate for every angle, where `acos` of a normalised dot
//! product loses half its digits near 0 and π.
//!
//! The sum is the projected solid angle only for the part of the polygon *above* the tangent
//! plane of `dA` (`n̂·(x − p) ≥ 0`): below it `cos θ₁` would count negative. So the polygon is
//! first clipped to that half-space with one Sutherland–Hodgman stage (I. E. Sutherland and
//! G. W. Hodgman, *Reentrant polygon clipping*, CACM 17(1), 32–42, 1974). The sum's sign follows
//! the winding (positive when the polygon's right-hand normal points away from `p`);
//! [`point_to_polygon`] returns its absolute value, so the caller decides one-sidedness.
//!
//! Everything is computed in `f64` (`glam::DVec3`) from the `f32` inputs, which are exactly
//! representable; the results are rounded to `f32` once at the end.
//!
//! # Area-averaged factors
//!
//! [`polygon_to_polygon`] integrates the point factor over a receiving polygon with a product
//! Gauss–Legendre rule on each fan triangle, which is how Baum et al. use the analytic factor for
//! patch-to-patch coupling. (For an exact polygon-to-polygon closed form see P. Schröder and
//! P. Hanrahan, *On the form factor between two polygons*, SIGGRAPH '93; it needs the
//! dilogarithm and is not done here.)

use glam::{DVec3, Vec3};
use std::f64::consts::PI;

/// Default `points` for [`polygon_to_polygon`]: an 8 × 8 Gauss–Legendre rule per receiver
/// triangle, 128 point factors for a quad.
///
/// Measured against the closed forms (table at [`polygon_to_polygon`]): for unit squares facing
/// each other one unit apart the error is at the `f32` rounding of the result (4e-9); for unit
/// squares sharing an edge at 90° it is 7e-7, and 2e-5 for the unequal `2 × 1` floor and
/// `2 × 0.5` wall sharing their long edge — within 1e-4 in all tested configurations.
pub const DEFAULT_POINTS: u32 = 8;

/// Distances to a plane within this many `f32` epsilons of the largest input coordinate count as
/// "on the plane". The inputs are `f32`, so the position of a vertex or of `p` is only known to
/// about half an `f32` ulp of its magnitude; closer than a few ulps, the side of a plane a point
/// is on is an accident of rounding.
const ON_PLANE_EPSILONS: f64 = 4.0;

/// A polygon whose area vector is shorter than this fraction of the square of its extent is
/// degenerate (collinear or repeated vertices): its form factor is 0.
const DEGENERATE_AREA: f64 = 1e-12;

/// The form factor `F_{dA→A}` from a differential area at `p` with normal `n` to the planar
/// polygon `polygon`, counting only the part of the polygon above the plane through `p`
/// perpendicular to `n`.
///
/// `n` need not be unit length. The polygon is a planar, simple polygon given by its vertices in
/// order, either winding, closing edge implied; it need not be convex. The result is the
/// *absolute value* of the contour sum, so it does not depend on the winding: it is the factor to
/// a two-sided polygon. The emitter's own one-sidedness (whether `p` is in front of the emitting
/// face) is the caller's to check, for example by `N·(p − v₀) > 0` for the emitter's normal `N`
/// (as [`polygon_to_polygon`] does).
///
/// Returns a value in `[0, 1]`:
/// - 0 for a polygon entirely below the tangent plane (or touching it only from below);
/// - 0 for fewer than three vertices or a zero-area (collinear) polygon;
/// - 0 when `p` lies in the polygon's plane — which includes every polygon that touches `p`,
///   at a vertex, on an edge or inside: the polygon is then seen edge-on. (The factor is
///   discontinuous there: as `p` approaches the inside of the polygon from its front it tends
///   to the factor of the polygon's whole plane, `(1 + cos θ)/2` for an angle `θ` between the
///   two normals, not to 0. "In the plane" means within a few `f32` ulps
///   of the largest coordinate, below which the side is decided by rounding. Callers that need
///   the limit at a shared vertex should evaluate slightly inside the receiver.)
/// - `NaN` if `n` is zero or any input is not finite.
///
/// A non-planar polygon is not rejected: the sum is then the factor to any surface above the
/// tangent plane bounded by the clipped contour, and the in-plane test above uses Newell's
/// average plane.
///
/// Cost: `O(m)` for `m` vertices, with two small allocations (the polygon relative to `p` and
/// its clipped part).
#[must_use]
pub fn point_to_polygon(p: Vec3, n: Vec3, polygon: &[Vec3]) -> f32 {
    if !p.is_finite() || !n.is_finite() || polygon.iter().any(|v| !v.is_finite()) {
        return f32::NAN;
    }
    let n = n.as_dvec3();
    let len = n.length();
    if len == 0.0 {
        return f32::NAN;
    }
    let n = n / len;
    let pd = p.as_dvec3();
    let rel: Vec<DVec3> = polygon.iter().map(|v| v.as_dvec3() - pd).collect();
    let Some((plane_normal, _)) = plane_of(&rel) else {
        return 0.0;
    };
    let tolerance = on_plane_tolerance(std::iter::once(p).chain(polygon.iter().copied()));
    if plane_normal.dot(centroid(&rel)).abs() <= tolerance {
        return 0.0;
    }
    let mut clipped = Vec::with_capacity(rel.len() + 1);
    contour_above(n, &rel, &mut clipped).abs() as f32
}

/// The area-averaged form factor `F_{r→e} = (1/A_r) ∫_{A_r} F_{dA→e} dA` from the planar convex
/// polygon `receiver` to the planar polygon `emitter`, both one-sided.
///
/// **Orientation.** Each polygon's front is given by its winding: counter-clockwise seen from the
/// front (right-hand rule; the normal is Newell's area vector). Only the part of the emitter in
/// front of the receiver counts (the receiver's tangent-plane clipping in
/// [`point_to_polygon`]'s sum), and only receiver points in front of the emitter receive
/// anything (the emitter radiates from its front face only). So a pair must be wound facing each
/// other; an emitter wound the other way gives 0. Treating both sides the same way makes the
/// result reciprocal, `A_r F_{r→e} = A_e F_{e→r}`, up to quadrature error. Occlusion by other
/// surfaces is not considered.
///
/// **Quadrature.** The receiver is first clipped to the emitter's front half-space, then fanned
/// into triangles `(v₀, vₖ, vₖ₊₁)` (an unclipped quad into two). Each triangle is the image of the
/// unit square under Duffy's collapse `x(u, v) = v₀ + u (vₖ − v₀) + u v (vₖ₊₁ − vₖ)`, Jacobian
/// `2Aₖ u` (M. G. Duffy, *Quadrature over a pyramid or cube of integrands with a singularity at
/// a vertex*, SIAM J. Numer. Anal. 19(6), 1982), and is integrated with the `points × points`
/// product Gauss–Legendre rule in `(u, v)`; the sum is divided by the full receiver's area.
/// `points = 0` is treated as 1. The rule is exact for polynomials of degree `2·points − 1` in
/// each of `u`, `v`, so for the analytic integrand of two polygons apart the error falls
/// geometrically with `points` (the parallel columns below). Where the
/// polygons share an edge the integrand is bounded but its derivatives are singular at the
/// edge's ends; the measured rate is then about `points⁻⁴`. All nodes are interior, so no point
/// factor is evaluated on a shared edge. Clipping the receiver first keeps the integrand
/// continuous where the emitter's plane cuts it (a point on that plane sees the emitter
/// edge-on). Measured errors of the `f32` result against the closed forms in
/// [`super::closed_form`] (below ~1e-8 the `f32` rounding of the result dominates):
///
/// | points | ∥ 1×1, 1 apart | ∥ 1×1.5, 0.5 apart | common edge, 1×1 and 1×1 | common edge, 2×1 and 2×0.5 |
/// |---:|---:|---:|---:|---:|
/// |  1 | +2.3e-2 | +9.9e-2 | +4.5e-2 | +3.2e-2 |
/// |  2 | −9.4e-4 | +3.6e-3 | −6.0e-6 | +5.3e-3 |
/// |  4 | +8.7e-7 | −8.0e-5 | +2.4e-5 | +2.2e-4 |
/// |  8 | +3.7e-9 | −9.5e-8 | +7.2e-7 | +1.9e-5 |
/// | 16 | +3.7e-9 | −6.0e-9 | +6.5e-9 | +1.4e-6 |
/// | 32 | +3.7e-9 | −6.0e-9 | +6.5e-9 | +8.9e-8 |
///
/// (A composite centroid rule on `points²` sub-triangles, tried first, converges only as
/// `points⁻²`: 7.9e-5 and 1.1e-4 at `points = 16` for the first and last columns.)
///
/// Cost: `k · points²` point factors for a receiver with `k` fan triangles (2 for a quad), each
/// `O(m)` in the emitter's vertex count `m`.
///
/// Returns `F ≥ 0` (`≤ 1` up to quadrature error); 0 for a degenerate (zero-area or fewer than
/// three vertices) receiver or emitter; `NaN` if any coordinate is not finite.
#[must_use]
pub fn polygon_to_polygon(receiver: &[Vec3], emitter: &[Vec3], points: u32) -> f32 {
    if receiver.iter().chain(emitter).any(|v| !v.is_finite()) {
        return f32::NAN;
    }
    let recv: Vec<DVec3> = receiver.iter().map(|v| v.as_dvec3()).collect();
    let emit: Vec<DVec3> = emitter.iter().map(|v| v.as_dvec3()).collect();
    let (Some((n_r, receiver_area)), Some((n_e, _))) = (plane_of(&recv), plane_of(&emit)) else {
        return 0.0;
    };
    let emitter_center = centroid(&emit);
    let tolerance = on_plane_tolerance(receiver.iter().chain(emitter).copied());
    // Only the receiver's part in front of the emitter's plane receives anything; integrating
    // over just that part keeps the integrand free of the jump (for convex polygons it is
    // continuous there, a point on the emitter's plane seeing it edge-on).
    let mut front = Vec::with_capacity(recv.len() + 1);
    clip_above(n_e, n_e.dot(emitter_center), &recv, &mut front);
    if front.len() < 3 {
        return 0.0;
    }

    let computed;
    let nodes: &[(f64, f64)] = match SMALL_RULES.get_or_init(small_rules).get(points as usize) {
        Some(rule) if points >= 1 => rule,
        _ => {
            computed = gauss_legendre(points.max(1));
            &computed
        }
    };
    let mut rel = Vec::with_capacity(emit.len());
    let mut clipped = Vec::with_capacity(emit.len() + 1);
    let mut point_factor = |p: DVec3| -> f64 {
        // Within rounding of the emitter's plane: edge-on, nothing (and no division by ~0).
        if n_e.dot(p - emitter_center) <= tolerance {
            return 0.0;
        }
        rel.clear();
        rel.extend(emit.iter().map(|&e| e - p));
        contour_above(n_r, &rel, &mut clipped).abs()
    };

    // Fan triangles (v₀, vₖ, vₖ₊₁), each mapped from the unit square by Duffy's collapse
    // x(u, v) = v₀ + u (vₖ − v₀) + u v (vₖ₊₁ − vₖ), whose Jacobian is 2Aₖ u.
    let mut integral = 0.0;
    for k in 1..front.len() - 1 {
        let (a, e1, e2) = (front[0], front[k] - front[0], front[k + 1] - front[k]);
        let twice_area = n_r.dot(e1.cross(e2));
        for &(u, wu) in nodes {
            for &(v, wv) in nodes {
                integral += wu * wv * u * twice_area * point_factor(a + e1 * u + e2 * (u * v));
            }
        }
    }
    (integral / receiver_area).max(0.0) as f32
}

/// [`polygon_to_polygon`] in `f32`, for convex polygons of at most four vertices each in front
/// of the other's plane (no vertex behind it beyond the on-plane tolerance, not all on it): no
/// clipping is needed there, and the contour sums run without allocation. A quad receiver is
/// integrated by the `points × points` product rule over its bilinear map (half the points of
/// its two fan triangles). Anything else goes to [`polygon_to_polygon`]. The
/// contour sum's `f32` rounding costs about 10⁻⁶ of the factor.
pub(crate) fn polygon_to_polygon_f32(receiver: &[Vec3], emitter: &[Vec3], points: u32) -> f32 {
    let exact = || polygon_to_polygon(receiver, emitter, points);
    let (Some(nr), Some(ne)) = (newell(receiver), newell(emitter)) else {
        return exact();
    };
    let Some(rule) = SMALL_RULES.get_or_init(small_rules).get(points as usize) else {
        return exact();
    };
    let tolerance = on_plane_tolerance(receiver.iter().chain(emitter).copied()) as f32;
    let (r0, e0) = (receiver[0], emitter[0]);
    if rule.is_empty()
        || !(3..=4).contains(&receiver.len())
        || emitter.len() > 4
        || receiver.iter().any(|v| ne.dot(*v - e0) < -tolerance)
        || emitter.iter().any(|v| nr.dot(*v - r0) < -tolerance)
        || receiver.iter().all(|v| ne.dot(*v - e0) <= tolerance)
        || emitter.iter().all(|v| nr.dot(*v - r0) <= tolerance)
        || !receiver.iter().chain(emitter).all(|v| v.is_finite())
    {
        return exact();
    }
    let mut rel = [Vec3::ZERO; 4];
    let mut point_factor = |p: Vec3| -> f32 {
        for (r, e) in rel.iter_mut().zip(emitter) {
            *r = *e - p;
        }
        contour_f32(nr, &rel[..emitter.len()])
    };
    let (mut integral, mut area) = (0.0_f32, 0.0_f32);
    if let [a, b, c, d] = *receiver {
        // A quad: the product rule over its bilinear map, whose Jacobian is linear in u and v
        // (half the points of two fan triangles for the same order).
        for &(u, wu) in rule {
            let (u, wu) = (u as f32, wu as f32);
            for &(v, wv) in rule {
                let v = v as f32;
                let x = (a * (1.0 - u) + b * u) * (1.0 - v) + (d * (1.0 - u) + c * u) * v;
                let du = (b - a) * (1.0 - v) + (c - d) * v;
                let dv = (d - a) * (1.0 - u) + (c - b) * u;
                let jacobian = nr.dot(du.cross(dv));
                area += wu * wv as f32 * jacobian;
                integral += wu * wv as f32 * jacobian * point_factor(x);
            }
        }
    } else {
        let (e1, e2) = (receiver[1] - r0, receiver[2] - receiver[1]);
        let twice_area = nr.dot(e1.cross(e2));
        area = 0.5 * twice_area;
        for &(u, wu) in rule {
            let (u, wu) = (u as f32, wu as f32);
            for &(v, wv) in rule {
                let x = r0 + e1 * u + e2 * (u * v as f32);
                integral += wu * wv as f32 * u * twice_area * point_factor(x);
            }
        }
    }
    if area > 0.0 {
        (integral / area).max(0.0)
    } else {
        exact()
    }
}

/// `|Σ γᵢ n̂·ĝᵢ| / 2π` over the polygon `rel` (vertices relative to the receiving point), in
/// `f32` and unclipped: the point factor where no vertex lies behind the point's tangent plane.
pub(crate) fn contour_f32(n: Vec3, rel: &[Vec3]) -> f32 {
    let mut sum = 0.0_f32;
    for (i, &a) in rel.iter().enumerate() {
        let b = rel[(i + 1) % rel.len()];
        let c = a.cross(b);
        let len = c.length();
        if len > 0.0 {
            sum += angle(len, a.dot(b)) * n.dot(c) / len;
        }
    }
    (sum / std::f32::consts::TAU).abs()
}

/// `atan2(y, x)` for `y ≥ 0`, an angle in `[0, π]`, in `f32`: the arctangent of `t ∈ [0, 1]`
/// (the smaller of `y` and `|x|` over the larger) by the odd polynomial `t P(t²)` of degree
/// 15, fitted to the relative error (at most 1.0·10⁻⁷; about 2·10⁻⁷ rad in `f32` arithmetic),
/// then reflected into its octant. It replaces `f32::atan2` in the contour sums, where libm's
/// `atanf` had taken 16 % of the hierarchy bench's profile.
pub(crate) fn angle(y: f32, x: f32) -> f32 {
    const P: [f32; 8] = [
        9.999_999e-1,
        -3.333_199e-1,
        1.996_972_6e-1,
        -1.401_949_2e-1,
        9.914_328e-2,
        -5.948_696e-2,
        2.425_285e-2,
        -4.693_414e-3,
    ];
    let ax = x.abs();
    let (lo, hi) = if y <= ax { (y, ax) } else { (ax, y) };
    if hi <= 0.0 {
        return 0.0;
    }
    let t = lo / hi;
    let t2 = t * t;
    let mut p = P[7];
    for &c in P[..7].iter().rev() {
        p = p * t2 + c;
    }
    let mut a = t * p;
    if y > ax {
        a = std::f32::consts::FRAC_PI_2 - a;
    }
    if x < 0.0 { std::f32::consts::PI - a } else { a }
}

/// The unit normal of a planar polygon in `f32` (Newell's area vector); `None` if degenerate.
fn newell(poly: &[Vec3]) -> Option<Vec3> {
    if poly.len() < 3 {
        return None;
    }
    let o = poly[0];
    let twice: Vec3 = (1..poly.len() - 1)
        .map(|k| (poly[k] - o).cross(poly[k + 1] - o))
        .sum();
    let len = twice.length();
    (len > 0.0 && len.is_finite()).then(|| twice / len)
}

/// The rules of 0 to 16 points, computed once (the rule of 0 points is empty).
static SMALL_RULES: std::sync::OnceLock<Vec<Vec<(f64, f64)>>> = std::sync::OnceLock::new();

fn small_rules() -> Vec<Vec<(f64, f64)>> {
    (0..=16)
        .map(|n| {
            if n == 0 {
                Vec::new()
            } else {
                gauss_legendre(n)
            }
        })
        .collect()
}

/// The `n`-point Gauss–Legendre rule mapped to `[0, 1]`: `(node, weight)` pairs, nodes
/// ascending, weights summing to 1. Exact for polynomials of degree `2n − 1`.
///
/// Nodes are the roots of the Legendre polynomial `Pₙ`, found by Newton's method from the
/// asymptotic guesses `cos(π(i + ¾)/(n + ½))`, with `Pₙ` and `Pₙ′` from the three-term recurrence
/// `k Pₖ = (2k − 1) x Pₖ₋₁ − (k − 1) Pₖ₋₂`; the weights on `[−1, 1]` are
/// `2 / ((1 − x²) Pₙ′(x)²)` (G. H. Golub and J. H. Welsch, *Calculation of Gauss quadrature
/// rules*, Math. Comp. 23, 1969, give the background and an eigenvalue alternative).
fn gauss_legendre(n: u32) -> Vec<(f64, f64)> {
    let size = n as usize;
    let nf = f64::from(n);
    let mut rule = vec![(0.0, 0.0); size];
    for i in 0..size.div_ceil(2) {
        let mut x = (PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut derivative = 1.0;
        for _ in 0..100 {
            let (mut p_prev, mut p) = (1.0, x);
            for k in 2..=n {
                let kf = f64::from(k);
                (p_prev, p) = (p, ((2.0 * kf - 1.0) * x * p - (kf - 1.0) * p_prev) / kf);
            }
            derivative = nf * (x * p - p_prev) / (x * x - 1.0);
            let step = p / derivative;
            x -= step;
            if step.abs() <= 1e-15 {
                break;
            }
        }
        let w = 1.0 / ((1.0 - x * x) * derivative * derivative);
        rule[i] = ((1.0 - x) / 2.0, w);
        rule[size - 1 - i] = ((1.0 + x) / 2.0, w);
    }
    rule
}

/// The signed contour sum `(1/2π) Σ γᵢ n̂·ĝᵢ` over the part of the polygon `rel` (vertices
/// relative to the receiving point, so the point is the origin) on or above the plane `n̂·x = 0`.
/// Positive when the polygon's right-hand normal points away from the origin.
///
/// The caller guarantees that the origin is not in the polygon's plane, so no clipped vertex is
/// at the origin and no edge passes through it: `|Rᵢ × Rᵢ₊₁| = 0` then only for a repeated vertex
/// or an edge pointing straight away from the origin, where `γᵢ = 0` and the term is skipped.
fn contour_above(n: DVec3, rel: &[DVec3], clipped: &mut Vec<DVec3>) -> f64 {
    clip_above(n, 0.0, rel, clipped);
    if clipped.len() < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    for (i, &a) in clipped.iter().enumerate() {
        let b = clipped[(i + 1) % clipped.len()];
        let c = a.cross(b);
        let sin_len = c.length();
        if sin_len > 0.0 {
            let gamma = sin_len.atan2(a.dot(b));
            sum += gamma * n.dot(c) / sin_len;
        }
    }
    sum / (2.0 * PI)
}

/// Sutherland–Hodgman against one plane: writes into `out` the part of `poly` where
/// `n̂·x ≥ offset`. Vertices on the plane are kept; an edge that strictly crosses it gets the
/// crossing point, so no vertex is emitted twice. A convex polygon stays convex.
fn clip_above(n: DVec3, offset: f64, poly: &[DVec3], out: &mut Vec<DVec3>) {
    out.clear();
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let (da, db) = (n.dot(a) - offset, n.dot(b) - offset);
        if da >= 0.0 {
            out.push(a);
        }
        if (da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
}

/// The unit normal by the right-hand rule and the area of a planar polygon, from Newell's area
/// vector `½ Σ (vᵢ − v₀) × (vᵢ₊₁ − v₀)`; `None` for fewer than three vertices or a (nearly)
/// zero area.
fn plane_of(poly: &[DVec3]) -> Option<(DVec3, f64)> {
    if poly.len() < 3 {
        return None;
    }
    let origin = poly[0];
    let mut twice_area = DVec3::ZERO;
    let mut extent2: f64 = 0.0;
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        twice_area += (a - origin).cross(b - origin);
        extent2 = extent2.max((a - origin).length_squared());
    }
    let len = twice_area.length();
    (len > DEGENERATE_AREA * extent2).then(|| (twice_area / len, 0.5 * len))
}

/// The vertex average, a point in a planar polygon's plane.
fn centroid(poly: &[DVec3]) -> DVec3 {
    poly.iter().sum::<DVec3>() / poly.len() as f64
}

/// [`ON_PLANE_EPSILONS`] `f32` epsilons of the largest coordinate magnitude among `coords`.
fn on_plane_tolerance(coords: impl Iterator<Item = Vec3>) -> f64 {
    let largest = coords.fold(0.0_f32, |m, v| m.max(v.abs().max_element()));
    ON_PLANE_EPSILONS * f64::from(f32::EPSILON) * f64::from(largest)
}

#[cfg(test)]
#[path = "analytic_tests.rs"]
mod tests;
