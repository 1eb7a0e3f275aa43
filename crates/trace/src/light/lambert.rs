//! Lambert's formula for the irradiance from a polygon, clipped to the receiver's horizon.

use glam::Vec3;
use strahl_sampling::warp::angle_between;

/// The irradiance per unit radiance at `p` (unit normal `n`) from the planar polygon `v`, the
/// part above the tangent plane only: the polygon clipped to n · (y − p) ≥ 0
/// (Sutherland–Hodgman), then Lambert's formula E/L = ½ |Σᵢ βᵢ n · (uᵢ × uᵢ₊₁)/|uᵢ × uᵢ₊₁||
/// with uᵢ the unit vectors to the vertices and βᵢ the angle between consecutive ones.
pub(crate) fn clipped_polygon_irradiance(p: Vec3, n: Vec3, v: &[Vec3]) -> f32 {
    let mut clipped = [Vec3::ZERO; 5];
    let mut k = 0;
    for i in 0..v.len() {
        let (a, b) = (v[i] - p, v[(i + 1) % v.len()] - p);
        let (ha, hb) = (n.dot(a), n.dot(b));
        if ha >= 0.0 {
            clipped[k] = a;
            k += 1;
        }
        if (ha >= 0.0) != (hb >= 0.0) {
            clipped[k] = a + (b - a) * (ha / (ha - hb));
            k += 1;
        }
    }
    let mut sum = 0.0f32;
    for i in 0..k {
        let (Some(a), Some(b)) = (
            clipped[i].try_normalize(),
            clipped[(i + 1) % k].try_normalize(),
        ) else {
            continue;
        };
        let c = a.cross(b);
        let len = c.length();
        if len > 0.0 {
            sum += angle_between(a, b) * n.dot(c) / len;
        }
    }
    0.5 * sum.abs()
}
