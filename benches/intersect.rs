//! Ray–shape tests per second: the watertight triangle test and the stable sphere test.
//!
//! `cargo bench --bench intersect`. Each iteration tests 4096 random rays against 4096 random
//! shapes (one each, aimed so that about half hit); the throughput is in tests per second.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use strahl::geometry::{Quad, Ray, Sphere, Triangle, WatertightRay};
use strahl::glam::Vec3;
use strahl::sampling::Pcg32;

const N: usize = 4096;

fn random_vec(rng: &mut Pcg32) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0
}

fn rays(rng: &mut Pcg32) -> Vec<Ray> {
    (0..N)
        .map(|_| {
            let origin = random_vec(rng) * 10.0;
            let target = random_vec(rng) * 0.6;
            Ray::new(origin, target - origin)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut rng = Pcg32::new(7, 0);
    let rays = rays(&mut rng);
    let triangles: Vec<Triangle> = (0..N)
        .map(|_| {
            Triangle::new(
                random_vec(&mut rng),
                random_vec(&mut rng),
                random_vec(&mut rng),
            )
        })
        .collect();
    let spheres: Vec<Sphere> = (0..N)
        .map(|_| Sphere::new(random_vec(&mut rng) * 0.5, 0.3 + 0.4 * rng.next_f32()))
        .collect();
    let quads: Vec<Quad> = (0..N)
        .map(|_| {
            Quad::new(
                random_vec(&mut rng) * 0.5,
                random_vec(&mut rng),
                random_vec(&mut rng),
            )
        })
        .collect();

    let mut group = c.benchmark_group("ray-shape");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("triangle (watertight, shear per test)", |b| {
        b.iter(|| {
            rays.iter()
                .zip(&triangles)
                .filter(|(r, t)| t.intersect(r).is_some())
                .count()
        })
    });
    group.bench_function("triangle (watertight, shear precomputed)", |b| {
        let prepared: Vec<WatertightRay> = rays.iter().map(WatertightRay::new).collect();
        b.iter(|| {
            prepared
                .iter()
                .zip(&triangles)
                .filter(|(r, t)| r.intersect(t).is_some())
                .count()
        })
    });
    group.bench_function("sphere (stable quadratic)", |b| {
        b.iter(|| {
            rays.iter()
                .zip(&spheres)
                .filter(|(r, s)| s.intersect(r).is_some())
                .count()
        })
    });
    group.bench_function("sphere roots only", |b| {
        b.iter(|| {
            rays.iter()
                .zip(&spheres)
                .filter(|(r, s)| s.intersect_roots(r).is_some())
                .count()
        })
    });
    group.bench_function("quad", |b| {
        b.iter(|| {
            rays.iter()
                .zip(&quads)
                .filter(|(r, q)| q.intersect(r).is_some())
                .count()
        })
    });
    group.finish();
    black_box(&rays);
}

criterion_group!(benches, bench);
criterion_main!(benches);
