//! Scale invariance: the same random scene scaled by 10⁻³ and 10⁴, or moved 10⁵ units away,
//! gives the same hit primitives for the correspondingly transformed rays, except where the f64
//! reference says the hit is within f32 rounding of its primitive's boundary, or of another
//! primitive's hit (a near tie).

mod common;

use common::{Rng, random_primitive, reference_hit, transform_all};
use glam::Vec3;
use strahl_bvh::Octree;
use strahl_geometry::{Intersect, Primitive, Ray};

#[test]
fn hits_are_invariant_under_scaling_and_translation() {
    let mut rng = Rng::new(2024);
    // Extent 1000, features 20–200: a translation by 10⁵ rounds coordinates to 2⁻⁷ ≈ 0.008.
    let base: Vec<Primitive> = (0..400)
        .map(|_| random_primitive(&mut rng, 500.0, 20.0, 200.0))
        .collect();
    let original = Octree::new(base.clone());
    let rays: Vec<Ray> = (0..20_000)
        .map(|_| common::random_ray(&mut rng, 500.0, false))
        .collect();
    let hits: Vec<_> = rays.iter().map(|r| original.intersect(r)).collect();
    let total_hits = hits.iter().filter(|h| h.is_some()).count();
    assert!(total_hits > 5000, "{total_hits} hits");
    for (s, t) in [
        (1e-3f32, Vec3::ZERO),
        (1e4, Vec3::ZERO),
        (1.0, Vec3::new(1e5, 0.0, 0.0)),
        (1.0, Vec3::splat(-1e5)),
        (1e-3, Vec3::splat(1e2)),
    ] {
        let moved = Octree::new(transform_all(&base, s, t));
        // The rounding of coordinates of magnitude |t| + 2500 s (rays start up to 2000 out), in
        // original units.
        let max_abs = t.abs().max_element() + 2500.0 * s;
        let band = 16.0 * f64::from(f32::EPSILON) * f64::from(max_abs / s) + 1e-6 * 1000.0;
        let (mut exceptions, mut t_err) = (0usize, 0f64);
        for (ray, &h0) in rays.iter().zip(&hits) {
            let r1 = Ray {
                origin: s * ray.origin + t,
                direction: s * ray.direction,
                ..*ray
            };
            let h1 = moved.intersect(&r1);
            let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
            match (h0, h1) {
                (Some(a), Some(b)) if a.primitive == b.primitive => {
                    // The hit point moves by the rounding, t by that over the cosine.
                    let p = &base[a.primitive as usize];
                    let cos = f64::from(p.normal(ray.at(a.t)).dot(ray.direction.normalize()).abs());
                    let err = f64::from((a.t - b.t).abs()) * d.length() * cos.max(1e-4);
                    t_err = t_err.max(err);
                    assert!(err <= band, "s {s} t {t}: t {} vs {} ({ray:?})", a.t, b.t);
                }
                (None, None) => {}
                _ => {
                    exceptions += 1;
                    // Each answer's f64 hit is near its boundary, or the two are near-ties.
                    let refs: Vec<_> = [h0, h1]
                        .iter()
                        .flatten()
                        .map(|h| reference_hit(&base[h.primitive as usize], o, d))
                        .collect();
                    let near_edge = refs.iter().any(|r| r.is_none_or(|(_, m)| m.abs() <= band));
                    let near_tie = match (refs.first(), refs.get(1)) {
                        (Some(Some((ta, _))), Some(Some((tb, _)))) => {
                            (ta - tb).abs() * d.length() <= band
                        }
                        _ => false,
                    };
                    assert!(
                        near_edge || near_tie,
                        "s {s} t {t}: {h0:?} vs {h1:?} {refs:?} band {band} ({ray:?})"
                    );
                }
            }
        }
        let rate = exceptions as f64 / rays.len() as f64;
        println!(
            "s {s:e}, t {t}: {exceptions} exceptions ({:.3} %), band {band:.2e}, max |Δt|·|d|·cos {t_err:.2e}",
            100.0 * rate
        );
        assert!(rate <= 1e-3, "{exceptions} exceptions");
    }
}
