//! The BVH against brute force: same closest hit (bit-equal t; the same primitive except for
//! exact ties) and the same occlusion answer, on random and degenerate scenes, at any scale,
//! with every build quality, and for moving primitives. The wide layout's kernels agree with
//! each other bit for bit on every ray of these tests (`isa_agree`).

use glam::Vec3;
use strahl_bvh::{Accelerator, BRUTE_FORCE_MAX_PRIMITIVES, Bvh, Isa, Layout, Quality};
use strahl_geometry::{
    Disk, Hit, Intersect, Primitive, PrimitiveList, Quad, Ray, Sphere, TraversalStats, Triangle,
};

/// SplitMix64: fixed-seed test input.
struct Rng(u64);
impl Rng {
    fn u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn f32(&mut self) -> f32 {
        (self.u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }
    fn below(&mut self, n: u64) -> u64 {
        self.u64() % n
    }
    fn cube(&mut self, s: f32) -> Vec3 {
        Vec3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }
    fn unit(&mut self) -> Vec3 {
        loop {
            let v = self.cube(1.0);
            if let Some(u) = v.try_normalize().filter(|_| v.length_squared() <= 1.0) {
                return u;
            }
        }
    }
}

/// A random scene in [-1, 1]³: triangles of varied size (some zero-area), spheres, quads,
/// disks, and now and then a huge or a tiny one.
fn scene(rng: &mut Rng, n: usize) -> Vec<Primitive> {
    (0..n)
        .map(|_| {
            let c = rng.cube(1.0);
            let s = match rng.below(20) {
                0 => 50.0,
                1 => 1e-4,
                _ => rng.range(0.01, 0.3),
            };
            match rng.below(10) {
                0 => Sphere::new(c, s * 0.5).into(),
                1 => Quad::new(c, rng.cube(s), rng.cube(s)).into(),
                2 => Disk::new(c, rng.unit(), s * 0.5).into(),
                3 => Triangle::new(c, c + Vec3::X * s, c + Vec3::X * 2.0 * s).into(),
                _ => Triangle::new(c + rng.cube(s), c + rng.cube(s), c + rng.cube(s)).into(),
            }
        })
        .collect()
}

fn ray(rng: &mut Rng) -> Ray {
    let origin = if rng.below(2) == 0 {
        rng.cube(1.0)
    } else {
        rng.unit() * 4.0
    };
    let target = rng.cube(1.0);
    let r = Ray::new(origin, target - origin);
    if rng.below(3) == 0 {
        r.with_range(0.0, rng.range(0.1, 1.5))
    } else {
        r
    }
}

/// Same hit, up to exact ties in t between different primitives.
fn same(a: Option<Hit>, b: Option<Hit>, prims: &[Primitive], r: &Ray) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) if a == b => true,
        (Some(a), Some(b)) => {
            a.t == b.t && {
                // An exact tie: each primitive reports the same t on its own.
                let t = |i: u32| prims[i as usize].intersect(r).map(|h| h.t);
                t(a.primitive) == Some(a.t) && t(b.primitive) == Some(b.t)
            }
        }
        _ => false,
    }
}

/// The wide layout's SIMD and scalar kernels give bit-identical hits (t, uv, primitive),
/// occlusion answers and counters on `rays`. On a CPU without AVX2 only the scalar kernels
/// exist, and this checks nothing beyond them.
fn isa_agree(bvh: &Bvh, rays: &[Ray], what: &str) {
    let scalar = bvh.clone().with_isa(Isa::Scalar);
    let simd = bvh.clone().with_isa(Isa::detect());
    assert_eq!(scalar.isa(), Isa::Scalar);
    let bits = |h: Option<Hit>| {
        h.map(|h| {
            (
                h.t.to_bits(),
                h.uv.x.to_bits(),
                h.uv.y.to_bits(),
                h.primitive,
            )
        })
    };
    let (mut a, mut b) = (TraversalStats::default(), TraversalStats::default());
    for r in rays {
        let (x, y) = (
            scalar.intersect_counted(r, &mut a),
            simd.intersect_counted(r, &mut b),
        );
        assert_eq!(bits(x), bits(y), "{what} {:?} vs Scalar: {r:?}", simd.isa());
        let (x, y) = (
            scalar.occluded_counted(r, &mut a),
            simd.occluded_counted(r, &mut b),
        );
        assert_eq!(x, y, "{what} {:?} vs Scalar: {r:?}", simd.isa());
    }
    assert_eq!(a, b, "{what}: the same traversal, node for node");
}

fn check(prims: &[Primitive], rays: &[Ray], what: &str) {
    let list = PrimitiveList::new(prims.to_vec());
    for (quality, layout) in Quality::ALL.into_iter().flat_map(|q| {
        [
            (q, Layout::Wide),
            (q, Layout::Compressed),
            (q, Layout::Binary),
        ]
    }) {
        let bvh = Bvh::with_layout(prims, quality, layout);
        if layout == Layout::Wide {
            isa_agree(&bvh, rays, &format!("{what} {quality:?}"));
        }
        for r in rays {
            let (want, got) = (list.intersect(r), bvh.intersect(r));
            assert!(
                same(want, got, prims, r),
                "{what} {quality:?} {layout:?}: {r:?}: {want:?} vs {got:?}"
            );
            assert_eq!(
                list.occluded(r),
                bvh.occluded(r),
                "{what} {quality:?} {layout:?}: {r:?}"
            );
        }
    }
}

#[test]
fn bvh_matches_brute_force_on_random_scenes() {
    let mut rng = Rng(1);
    for n in [0, 1, 2, 10, 100, 2000] {
        let prims = scene(&mut rng, n);
        let rays: Vec<Ray> = (0..3000).map(|_| ray(&mut rng)).collect();
        check(&prims, &rays, &format!("{n} primitives"));
    }
}

/// The same scene scaled by 10⁻³ and 10⁴ and moved 10⁵ away: each structure still agrees with
/// brute force, and the hits name the same primitives as the original scene's (except within
/// rounding of an edge; counted and bounded).
#[test]
fn bvh_is_scale_and_translation_invariant() {
    let mut rng = Rng(2);
    let prims = scene(&mut rng, 500);
    let rays: Vec<Ray> = (0..4000).map(|_| ray(&mut rng)).collect();
    let base = Bvh::new(&prims);
    // Moved 10⁵ away at the size of the Cornell box (10³): 10⁵'s ulp is 8·10⁻³, 10⁻⁵ of that
    // size; a unit-size scene there would be quantised to a hundredth of its size.
    for (scale, shift) in [
        (1e-3, Vec3::ZERO),
        (1e4, Vec3::ZERO),
        (1e3, Vec3::splat(1e5)),
    ] {
        let map = |p: Vec3| p * scale + shift;
        let moved: Vec<Primitive> = prims
            .iter()
            .map(|p| match *p {
                Primitive::Triangle(t) => Triangle::new(map(t.v0), map(t.v1), map(t.v2)).into(),
                Primitive::Sphere(s) => Sphere::new(map(s.center), s.radius * scale).into(),
                Primitive::Quad(q) => {
                    Quad::new(map(q.origin), q.edge0 * scale, q.edge1 * scale).into()
                }
                Primitive::Disk(d) => Disk::new(map(d.center), d.normal, d.radius * scale).into(),
            })
            .collect();
        let moved_rays: Vec<Ray> = rays
            .iter()
            .map(|r| Ray {
                origin: map(r.origin),
                direction: r.direction * scale,
                ..*r
            })
            .collect();
        check(
            &moved,
            &moved_rays,
            &format!("scale {scale}, shift {shift}"),
        );
        let bvh = Bvh::new(&moved);
        let differ = rays
            .iter()
            .zip(&moved_rays)
            .filter(|(a, b)| {
                base.intersect(a).map(|h| h.primitive) != bvh.intersect(b).map(|h| h.primitive)
            })
            .count();
        eprintln!(
            "scale {scale}, shift {shift}: {differ} of {} rays name another primitive",
            rays.len()
        );
        // f32 rounding of the mapped coordinates moves edges by ~1 ulp relative: only rays
        // within that of an edge (or of a tiny primitive) can change their answer.
        assert!(
            differ * 1000 <= rays.len(),
            "scale {scale} shift {shift}: {differ} differ"
        );
    }
}

#[test]
fn degenerate_and_extreme_input() {
    // Only degenerate primitives; a single primitive; identical primitives; huge coordinates.
    // 10¹⁵: far, yet products of coordinates stay below f32's overflow.
    let p = Vec3::splat(1e15);
    let cases: Vec<Vec<Primitive>> = vec![
        vec![Triangle::new(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO).into(); 5],
        vec![Sphere::new(Vec3::ZERO, 0.5).into()],
        vec![Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).into(); 50],
        vec![
            Triangle::new(p, p + Vec3::X * 1e25, p + Vec3::Y * 1e25).into(),
            Sphere::new(-p, 1e29).into(),
        ],
        vec![
            Sphere::new(Vec3::ZERO, f32::NAN).into(),
            Sphere::new(Vec3::X, 0.25).into(),
        ],
    ];
    let mut rng = Rng(3);
    for prims in cases {
        let rays: Vec<Ray> = (0..500).map(|_| ray(&mut rng)).collect();
        check(&prims, &rays, "degenerate");
    }
    let far = vec![Triangle::new(p, p + Vec3::X * 1e12, p + Vec3::Y * 1e12).into()];
    let r = Ray::new(p + Vec3::new(1e11, 1e11, -1e13), Vec3::Z);
    assert_eq!(Bvh::new(&far).intersect(&r).map(|h| h.primitive), Some(0));
    assert!(Bvh::new(&[]).intersect(&r).is_none() && Bvh::new(&[]).is_empty());
}

/// A ray lying in the face plane of a box (here the plane of an axis-aligned quad's edge) still
/// finds geometry the brute force finds: the conservative slab test.
#[test]
fn rays_in_box_face_planes_are_not_lost() {
    let mut prims: Vec<Primitive> = Vec::new();
    for i in 0..64 {
        let x = i as f32 * 0.25;
        // A tilted triangle whose lowest edge lies exactly in the plane y = 0.
        prims.push(
            Triangle::new(
                Vec3::new(x, 0.0, 0.0),
                Vec3::new(x, 0.0, 1.0),
                Vec3::new(x + 0.1, 1.0, 0.5),
            )
            .into(),
        );
    }
    let list = PrimitiveList::new(prims.clone());
    for layout in [Layout::Wide, Layout::Compressed, Layout::Binary] {
        let bvh = Bvh::with_layout(&prims, Quality::default(), layout);
        for z in [0.0, 0.25, 0.5, 1.0] {
            let r = Ray::new(Vec3::new(-1.0, 0.0, z), Vec3::X);
            assert!(list.intersect(&r).is_some());
            assert_eq!(list.intersect(&r), bvh.intersect(&r), "{layout:?} {r:?}");
            isa_agree(&bvh, &[r], "face planes");
        }
    }
}

#[test]
fn moving_primitives_are_hit_where_they_are_at_the_ray_time() {
    // A unit sphere moving from x = 0 to x = 10 over the shutter, among static clutter.
    let mut rng = Rng(4);
    // Clutter moved out of the sphere's way.
    let mut prims: Vec<Primitive> = scene(&mut rng, 200)
        .into_iter()
        .map(|p| p.translated(Vec3::Z * 200.0))
        .collect();
    prims.push(Sphere::new(Vec3::ZERO, 1.0).into());
    let mut motion = vec![Vec3::ZERO; prims.len()];
    motion[prims.len() - 1] = Vec3::new(10.0, 0.0, 0.0);
    let bvh = Bvh::with_motion(&prims, &motion, Quality::default());
    assert!(bvh.is_moving());
    let moving = prims.len() as u32 - 1;
    for (time, x, hit) in [
        (0.0, 0.0, true),
        (0.5, 5.0, true),
        (1.0, 10.0, true),
        (0.5, 0.0, false),
        (0.0, 5.0, false),
    ] {
        let r = Ray::new(Vec3::new(x, 0.0, -5.0), Vec3::Z).with_time(time);
        let h = bvh.intersect(&r).filter(|h| h.primitive == moving);
        assert_eq!(h.is_some(), hit, "time {time}, x {x}");
        if let Some(h) = h {
            assert_eq!(h.t, 4.0);
        }
        assert_eq!(bvh.occluded(&r.with_range(0.0, 4.5)), hit);
    }
    // Against brute force over the primitives placed at each ray's time.
    for _ in 0..2000 {
        let time = rng.f32();
        let placed: Vec<Primitive> = prims
            .iter()
            .zip(&motion)
            .map(|(p, m)| p.translated(time * *m))
            .collect();
        let list = PrimitiveList::new(placed.clone());
        let r = Ray::new(
            Vec3::new(rng.range(-2.0, 12.0), rng.range(-2.0, 2.0), -5.0),
            rng.cube(0.2) + Vec3::Z,
        )
        .with_time(time);
        let (want, got) = (list.intersect(&r), bvh.intersect(&r));
        assert!(same(want, got, &placed, &r), "{r:?}: {want:?} vs {got:?}");
        assert_eq!(list.occluded(&r), bvh.occluded(&r));
        isa_agree(&bvh, &[r], "moving");
    }
}

/// Rays exactly through the shared vertices and edges of a closed grid of triangles (where
/// an edge function is exactly zero and the test falls back to f64) are never lost, agree
/// with brute force, and the kernels agree bit for bit.
#[test]
fn rays_through_shared_edges_and_vertices() {
    let n = 24;
    let p = |i: u32, j: u32| Vec3::new(i as f32 / 8.0, j as f32 / 8.0, 0.0);
    let mut prims: Vec<Primitive> = Vec::new();
    for i in 0..n {
        for j in 0..n {
            prims.push(Triangle::new(p(i, j), p(i + 1, j), p(i + 1, j + 1)).into());
            prims.push(Triangle::new(p(i, j), p(i + 1, j + 1), p(i, j + 1)).into());
        }
    }
    let list = PrimitiveList::new(prims.clone());
    let bvh = Bvh::new(&prims);
    let mut rays = Vec::new();
    for i in 1..n {
        for j in 1..n {
            // Through a vertex, the middle of an axis-aligned edge and of a diagonal, from
            // straight above and at a slant; with −0.0 in the direction now and then.
            for (dx, dy) in [(0.0, 0.0), (0.5, 0.0), (0.0, 0.5), (0.5, 0.5)] {
                let target = p(i, j) + Vec3::new(dx, dy, 0.0) / 8.0;
                for d in [Vec3::new(-0.0, 0.0, -1.0), Vec3::new(0.25, -0.125, -1.0)] {
                    rays.push(Ray::new(target - 2.0 * d, d));
                }
            }
        }
    }
    for r in &rays {
        let hit = bvh.intersect(r);
        assert!(hit.is_some(), "lost: {r:?}");
        assert!(same(list.intersect(r), hit, &prims, r), "{r:?}");
        assert!(bvh.occluded(r));
    }
    isa_agree(&bvh, &rays, "grid");
}

#[test]
fn counters_count_and_the_bvh_tests_few_primitives() {
    let mut rng = Rng(5);
    let prims = scene(&mut rng, 2000);
    let list = PrimitiveList::new(prims.clone());
    let bvh = Bvh::new(&prims);
    let (mut sl, mut sb) = (TraversalStats::default(), TraversalStats::default());
    let rays: Vec<Ray> = (0..1000).map(|_| ray(&mut rng)).collect();
    for r in &rays {
        list.intersect_counted(r, &mut sl);
        bvh.intersect_counted(r, &mut sb);
        list.occluded_counted(r, &mut sl);
        bvh.occluded_counted(r, &mut sb);
    }
    assert_eq!((sb.rays, sb.shadow_rays), (1000, 1000));
    assert!(sb.node_visits > 0 && sb.early_exits > 0);
    eprintln!(
        "primitive tests: brute force {}, BVH {}",
        sl.primitive_tests, sb.primitive_tests
    );
    // Measured here: 2.2·10⁶ against 1.0·10⁵ primitive tests, 1/22.
    assert!(
        sb.primitive_tests * 20 < sl.primitive_tests,
        "{sb:?} vs {sl:?}"
    );
}

#[test]
fn accelerator_picks_brute_force_below_the_crossover() {
    let mut rng = Rng(6);
    let few = scene(&mut rng, BRUTE_FORCE_MAX_PRIMITIVES);
    assert!(matches!(Accelerator::new(few), Accelerator::BruteForce(_)));
    let many = scene(&mut rng, BRUTE_FORCE_MAX_PRIMITIVES + 1);
    let acc = Accelerator::new(many.clone());
    assert!(matches!(acc, Accelerator::Bvh(_)));
    let list = PrimitiveList::new(many.clone());
    for _ in 0..1000 {
        let r = ray(&mut rng);
        assert!(same(list.intersect(&r), acc.intersect(&r), &many, &r));
    }
}

/// Axis-aligned rays whose zero components are −0.0 (e.g. `-normal` of an axis-aligned
/// normal) hit exactly what brute force hits, in every layout: obvhs reads the octant from
/// `d < 0` and the zero component's reciprocal from its sign bit, which disagree for −0.0.
#[test]
fn negative_zero_direction_components_are_not_lost() {
    let mut rng = Rng(7);
    let prims = scene(&mut rng, 500);
    let mut rays = Vec::new();
    for _ in 0..400 {
        let o = Vec3::new(
            rng.f32() * 2.0 - 1.0,
            rng.f32() * 2.0 - 1.0,
            rng.f32() * 2.0 - 1.0,
        ) * 3.0;
        for d in [
            Vec3::new(-0.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, -0.0),
            Vec3::new(-0.0, -0.0, 1.0),
            Vec3::new(-1.0, -0.0, -0.0),
        ] {
            rays.push(Ray::new(o, d));
        }
    }
    check(&prims, &rays, "−0.0 components");
}
