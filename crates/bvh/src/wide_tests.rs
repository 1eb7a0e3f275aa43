//! The SIMD kernels against their scalar twins, bit for bit, on random and adversarial input.

use glam::Vec3;
use strahl_geometry::{Ray, WatertightRay};

use super::{Block, Kernel, LANES, LaneHits, LeafRay, Node, NodeRay, Scalar, WIDTH};
use crate::simd::Avx2;

/// SplitMix64.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn f32(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    }
    /// A coordinate from a small set now and then (so that planes and origins coincide).
    fn coord(&mut self) -> f32 {
        match self.below(6) {
            0 => [0.0, -0.0, 0.5, -0.5, 1.0][self.below(5) as usize],
            _ => self.f32(),
        }
    }
    fn vec(&mut self) -> Vec3 {
        Vec3::new(self.coord(), self.coord(), self.coord())
    }
    /// A direction with zero, −0.0 and tiny components now and then.
    fn direction(&mut self) -> Vec3 {
        let mut d = Vec3::new(self.f32(), self.f32(), self.f32());
        for a in 0..3 {
            match self.below(8) {
                0 => d[a] = 0.0,
                1 => d[a] = -0.0,
                2 => d[a] *= 1e-30,
                _ => {}
            }
        }
        if d == Vec3::ZERO { Vec3::Z } else { d }
    }
}

fn kernels() -> Option<Avx2> {
    let k = Avx2::detect();
    if k.is_none() {
        eprintln!("no AVX2 on this CPU: only the scalar kernels exist");
    }
    k
}

#[test]
fn node_test_is_bit_identical() {
    let Some(avx2) = kernels() else { return };
    let mut rng = Rng(11);
    for _ in 0..20_000 {
        let mut node = Node::EMPTY;
        for lane in 0..WIDTH {
            if rng.below(8) == 0 {
                continue; // an empty lane
            }
            let (a, b) = (rng.vec(), rng.vec());
            for k in 0..3 {
                node.planes[k][0][lane] = a[k].min(b[k]);
                node.planes[k][1][lane] = a[k].max(b[k]);
            }
        }
        let mut ray = Ray::new(rng.vec() * 2.0, rng.direction());
        ray.t_min = [0.0, 0.0, 0.25][rng.below(3) as usize];
        let r = NodeRay::new(&ray);
        let t_max = [f32::INFINITY, 1.0, 0.0][rng.below(3) as usize];
        let (mut d0, mut d1) = ([0.0; WIDTH], [0.0; WIDTH]);
        let m0 = Scalar.node(&node, &r, t_max, &mut d0);
        let m1 = avx2.node(&node, &r, t_max, &mut d1);
        assert_eq!(m0, m1, "{ray:?} {node:?}");
        assert_eq!(
            d0.map(f32::to_bits),
            d1.map(f32::to_bits),
            "{ray:?} {node:?}"
        );
    }
}

#[test]
fn leaf_test_is_bit_identical() {
    let Some(avx2) = kernels() else { return };
    let mut rng = Rng(12);
    let mut hits = 0;
    let mut zeros = 0;
    for _ in 0..50_000 {
        let count = 1 + rng.below(LANES as u64) as usize;
        let mut block = Block {
            v: [[f32::NAN; LANES]; 9],
            id: [0; LANES],
            first: 0,
            count: count as u32,
            triangles: true,
        };
        // Triangles around the origin, sharing vertices now and then; rays aimed at a vertex,
        // an edge's midpoint or a random point, so that edge functions are exactly zero.
        let base = [rng.vec(), rng.vec(), rng.vec()];
        for lane in 0..count {
            for (k, &shared) in base.iter().enumerate() {
                let v = if rng.below(3) == 0 { shared } else { rng.vec() };
                for a in 0..3 {
                    block.v[3 * k + a][lane] = v[a];
                }
            }
        }
        let target = match rng.below(3) {
            0 => base[rng.below(3) as usize],
            1 => (base[0] + base[1]) * 0.5,
            _ => rng.vec(),
        };
        let origin = rng.vec() * 3.0;
        let mut ray = Ray::new(origin, target - origin + rng.direction() * 1e-7);
        if ray.direction == Vec3::ZERO {
            continue;
        }
        ray.t_min = [0.0, 1e-3][rng.below(2) as usize];
        let r = LeafRay::new(&ray, &WatertightRay::new(&ray));
        let t_max = [f32::INFINITY, 1.0, 0.999][rng.below(3) as usize];
        let (mut h0, mut h1) = (LaneHits::default(), LaneHits::default());
        let m0 = Scalar.block(&block, &r, t_max, &mut h0);
        let m1 = avx2.block(&block, &r, t_max, &mut h1);
        assert_eq!(m0, m1, "{ray:?} {block:?}");
        for i in (0..count).filter(|i| m0 >> i & 1 == 1) {
            hits += 1;
            let lane = |h: &LaneHits| {
                [h.t[i], h.t_signed[i], h.det_abs[i], h.b1[i], h.b2[i]].map(f32::to_bits)
            };
            assert_eq!(lane(&h0), lane(&h1), "lane {i}: {ray:?} {block:?}");
            zeros += usize::from(h0.b1[i] == 0.0 || h0.b2[i] == 0.0);
        }
    }
    eprintln!("{hits} hits compared, {zeros} on an edge or a vertex");
    assert!(
        hits > 10_000 && zeros > 100,
        "{hits} hits, {zeros} on edges"
    );
}
