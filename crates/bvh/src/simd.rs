//! The AVX2 kernels of the wide traversal, the crate's only `unsafe`: loads of node and block
//! arrays, and calls of `#[target_feature]` functions once the CPU is known to have them.
#![allow(unsafe_code)]

use strahl_geometry::Ray;

use crate::traverse::Leaves;
use crate::wide::{Block, Kernel, LaneHits, LeafRay, Node, NodeRay, WIDTH, Wide};

/// Proof that this CPU runs AVX2: made only by [`Avx2::detect`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// The token, if the CPU has AVX2.
    pub(crate) fn detect() -> Option<Self> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Some(Self(()));
        }
        None
    }

    /// [`crate::traverse::traverse`] with the AVX2 kernels, compiled for AVX2.
    #[inline]
    pub(crate) fn traverse(self, wide: &Wide, ray: &Ray, leaves: &mut impl Leaves) -> u64 {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: `self` exists only if the CPU has AVX2 (`Avx2::detect`).
            unsafe { x86::traverse(self, wide, ray, leaves) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            crate::traverse::traverse(crate::wide::Scalar, wide, ray, leaves)
        }
    }
}

impl Kernel for Avx2 {
    #[inline(always)]
    fn prefetch(self, wide: &Wide, code: u32) {
        #[cfg(target_arch = "x86_64")]
        x86::prefetch(wide, code);
    }

    #[inline(always)]
    fn node(self, node: &Node, ray: &NodeRay, t_max: f32, dist: &mut [f32; WIDTH]) -> u32 {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: `self` exists only if the CPU has AVX2 (`Avx2::detect`).
            unsafe { x86::node(node, ray, t_max, dist) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        crate::wide::Scalar.node(node, ray, t_max, dist)
    }

    #[inline(always)]
    fn block(self, block: &Block, ray: &LeafRay, t_max: f32, out: &mut LaneHits) -> u32 {
        #[cfg(target_arch = "x86_64")]
        {
            x86::block(block, ray, t_max, out)
        }
        #[cfg(not(target_arch = "x86_64"))]
        crate::wide::Scalar.block(block, ray, t_max, out)
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    use strahl_geometry::Ray;

    use super::Avx2;
    use crate::traverse::Leaves;
    use crate::wide::{Block, LANES, LaneHits, LeafRay, Node, NodeRay, WIDTH, Wide, edges_f64};

    #[target_feature(enable = "avx2")]
    pub(super) fn traverse(k: Avx2, wide: &Wide, ray: &Ray, leaves: &mut impl Leaves) -> u64 {
        crate::traverse::traverse(k, wide, ray, leaves)
    }

    /// Prefetches the node or the first block a child code names.
    #[inline(always)]
    pub(super) fn prefetch(wide: &Wide, code: u32) {
        let (p, lines) = match wide.child(code) {
            Ok(node) => (std::ptr::from_ref(node).cast::<i8>(), 4),
            Err(block) => (std::ptr::from_ref(block).cast::<i8>(), 3),
        };
        for l in 0..lines {
            // SAFETY: prefetching has no effect on memory; SSE is in the x86-64 baseline.
            // `wrapping_add` keeps the address computation free of undefined behaviour.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(64 * l)) };
        }
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn load8(p: &[f32; 8]) -> __m256 {
        // SAFETY: `p` is 8 readable, initialised f32s.
        unsafe { _mm256_loadu_ps(p.as_ptr()) }
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    fn store8(p: &mut [f32; 8], v: __m256) {
        // SAFETY: `p` is 8 writable f32s.
        unsafe { _mm256_storeu_ps(p.as_mut_ptr(), v) }
    }

    #[inline(always)]
    fn load4(p: &[f32; 4]) -> __m128 {
        // SAFETY: `p` is 4 readable, initialised f32s.
        unsafe { _mm_loadu_ps(p.as_ptr()) }
    }

    #[inline(always)]
    fn store4(p: &mut [f32; 4], v: __m128) {
        // SAFETY: `p` is 4 writable f32s.
        unsafe { _mm_storeu_ps(p.as_mut_ptr(), v) }
    }

    /// `Scalar::node` on all eight lanes at once, operation for operation.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn node(node: &Node, r: &NodeRay, t_max: f32, dist: &mut [f32; WIDTH]) -> u32 {
        let mut near = _mm256_set1_ps(r.t_min);
        let mut far = _mm256_set1_ps(t_max);
        for a in 0..3 {
            let o = _mm256_set1_ps(r.origin[a]);
            let inv = _mm256_set1_ps(r.inv[a]);
            let inv_far = _mm256_set1_ps(r.inv_far[a]);
            let side = r.near[a] & 1;
            let tn = _mm256_mul_ps(_mm256_sub_ps(load8(&node.planes[a][side]), o), inv);
            let tf = _mm256_mul_ps(_mm256_sub_ps(load8(&node.planes[a][side ^ 1]), o), inv_far);
            near = _mm256_max_ps(tn, near);
            far = _mm256_min_ps(tf, far);
        }
        store8(dist, near);
        _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(near, far)) as u32
    }

    /// The edge functions of the lanes in `redo` recomputed in f64 (rare: out of line).
    #[cold]
    #[inline(never)]
    fn redo_f64(mut redo: u32, p: [__m128; 6], e: [__m128; 3]) -> [__m128; 3] {
        let mut pl = [[0.0f32; LANES]; 6];
        for (dst, src) in pl.iter_mut().zip(p) {
            store4(dst, src);
        }
        let mut el = [[0.0f32; LANES]; 3];
        for (dst, src) in el.iter_mut().zip(e) {
            store4(dst, src);
        }
        while redo != 0 {
            let i = redo.trailing_zeros() as usize;
            redo &= redo - 1;
            let [eu, ev, ew] = edges_f64(pl.map(|c| c[i]));
            (el[0][i], el[1][i], el[2][i]) = (eu, ev, ew);
        }
        el.map(|c| load4(&c))
    }

    /// `Scalar::block` on the four lanes at once, operation for operation. SSE only (the
    /// x86-64 baseline): inlined into the AVX2 traversal, it is VEX-encoded there.
    #[inline(always)]
    pub(super) fn block(b: &Block, r: &LeafRay, t_max: f32, out: &mut LaneHits) -> u32 {
        // SAFETY: SSE and SSE2 are part of the x86-64 baseline; the loads and stores are of
        // whole arrays (`load4`, `store4`).
        unsafe {
            let [kx, ky, kz] = r.k;
            let (sx, sy, sz) = (
                _mm_set1_ps(r.s[0]),
                _mm_set1_ps(r.s[1]),
                _mm_set1_ps(r.s[2]),
            );
            let o = r.origin.map(|c| _mm_set1_ps(c));
            let rel = |v: usize, k: usize| _mm_sub_ps(load4(&b.v[3 * v + k]), o[k]);
            let (az, bz, cz) = (rel(0, kz), rel(1, kz), rel(2, kz));
            let ax = _mm_sub_ps(rel(0, kx), _mm_mul_ps(sx, az));
            let ay = _mm_sub_ps(rel(0, ky), _mm_mul_ps(sy, az));
            let bx = _mm_sub_ps(rel(1, kx), _mm_mul_ps(sx, bz));
            let by = _mm_sub_ps(rel(1, ky), _mm_mul_ps(sy, bz));
            let cx = _mm_sub_ps(rel(2, kx), _mm_mul_ps(sx, cz));
            let cy = _mm_sub_ps(rel(2, ky), _mm_mul_ps(sy, cz));
            let (az, bz, cz) = (_mm_mul_ps(sz, az), _mm_mul_ps(sz, bz), _mm_mul_ps(sz, cz));
            let mut u = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
            let mut v = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
            let mut w = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
            let zero = _mm_setzero_ps();
            let lanes = (1u32 << b.count) - 1;
            let zeros = _mm_or_ps(
                _mm_or_ps(_mm_cmpeq_ps(u, zero), _mm_cmpeq_ps(v, zero)),
                _mm_cmpeq_ps(w, zero),
            );
            let redo = _mm_movemask_ps(zeros) as u32 & lanes;
            if redo != 0 {
                [u, v, w] = redo_f64(redo, [ax, ay, bx, by, cx, cy], [u, v, w]);
            }
            let neg = _mm_or_ps(
                _mm_or_ps(_mm_cmplt_ps(u, zero), _mm_cmplt_ps(v, zero)),
                _mm_cmplt_ps(w, zero),
            );
            let pos = _mm_or_ps(
                _mm_or_ps(_mm_cmpgt_ps(u, zero), _mm_cmpgt_ps(v, zero)),
                _mm_cmpgt_ps(w, zero),
            );
            let det = _mm_add_ps(_mm_add_ps(u, v), w);
            let sign_bit = _mm_set1_ps(-0.0);
            let det_abs = _mm_andnot_ps(sign_bit, det);
            let t_scaled = _mm_add_ps(
                _mm_add_ps(_mm_mul_ps(u, az), _mm_mul_ps(v, bz)),
                _mm_mul_ps(w, cz),
            );
            // signum: ±1 with det's sign (det is finite and non-zero where it matters).
            let one = _mm_set1_ps(1.0);
            let t_signed = _mm_mul_ps(t_scaled, _mm_or_ps(_mm_and_ps(det, sign_bit), one));
            let (t_min, t_max) = (_mm_set1_ps(r.t_min), _mm_set1_ps(t_max));
            let mut hit = _mm_andnot_ps(_mm_and_ps(neg, pos), _mm_cmpneq_ps(det, zero));
            hit = _mm_and_ps(hit, _mm_cmplt_ps(det_abs, _mm_set1_ps(f32::INFINITY)));
            hit = _mm_and_ps(hit, _mm_cmpgt_ps(t_signed, _mm_mul_ps(t_min, det_abs)));
            hit = _mm_and_ps(hit, _mm_cmplt_ps(t_signed, _mm_mul_ps(t_max, det_abs)));
            // Most blocks are missed: the division only for a block with a candidate.
            if _mm_movemask_ps(hit) as u32 & lanes == 0 {
                return 0;
            }
            let inv_det = _mm_div_ps(one, det);
            let t = _mm_mul_ps(t_scaled, inv_det);
            hit = _mm_and_ps(hit, _mm_cmpgt_ps(t, t_min));
            hit = _mm_and_ps(hit, _mm_cmplt_ps(t, t_max));
            store4(&mut out.t, t);
            store4(&mut out.t_signed, t_signed);
            store4(&mut out.det_abs, det_abs);
            store4(&mut out.b1, _mm_mul_ps(v, inv_det));
            store4(&mut out.b2, _mm_mul_ps(w, inv_det));
            _mm_movemask_ps(hit) as u32 & lanes
        }
    }
}
