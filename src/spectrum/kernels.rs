//! Per-bin arithmetic of packets, written so the compiler vectorises it: fixed lanes of
//! partial sums, combined in a fixed order. The same code is compiled twice, for baseline
//! x86-64 and for AVX2, and chosen at run time; without FMA contraction (Rust never fuses
//! on its own) both give bit-identical results, so tallies do not depend on the machine.

pub use super::attenuate::attenuate;

pub(super) const LANES: usize = 8;

#[inline(always)]
pub(super) fn lanes(x: &[f64]) -> &[f64; LANES] {
    x.try_into().expect("chunks_exact gives LANES values")
}

#[inline(always)]
fn dot3_lanes(s: &[f64], a: &[f64], b: &[f64], c: &[f64]) -> (f64, f64, f64) {
    let n = s.len();
    let (a, b, c) = (&a[..n], &b[..n], &c[..n]);
    let (mut xa, mut xb, mut xc) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    let (cs, ca, cb, cc) = (
        s.chunks_exact(LANES),
        a.chunks_exact(LANES),
        b.chunks_exact(LANES),
        c.chunks_exact(LANES),
    );
    let full = n - cs.remainder().len();
    for (((vs, va), vb), vc) in cs.zip(ca).zip(cb).zip(cc) {
        let (vs, va, vb, vc) = (lanes(vs), lanes(va), lanes(vb), lanes(vc));
        for l in 0..LANES {
            xa[l] += vs[l] * va[l];
            xb[l] += vs[l] * vb[l];
            xc[l] += vs[l] * vc[l];
        }
    }
    let (mut ta, mut tb, mut tc) = (0.0, 0.0, 0.0);
    for k in full..n {
        ta += s[k] * a[k];
        tb += s[k] * b[k];
        tc += s[k] * c[k];
    }
    (reduce(xa, ta), reduce(xb, tb), reduce(xc, tc))
}

#[inline(always)]
pub(super) fn reduce(x: [f64; LANES], tail: f64) -> f64 {
    (((x[0] + x[4]) + (x[1] + x[5])) + ((x[2] + x[6]) + (x[3] + x[7]))) + tail
}

/// AVX lane sums: accumulators (lo, hi) hold lanes 0-3 and 4-7 of `dot3_lanes`, and every
/// lane does the same multiply then add, so the result is bit-identical to it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn dot3_avx2(s: &[f64], a: &[f64], b: &[f64], c: &[f64]) -> (f64, f64, f64) {
    use std::arch::x86_64::*;
    let n = s.len();
    let (a, b, c) = (&a[..n], &b[..n], &c[..n]);
    let full = n - n % LANES;
    let z = _mm256_setzero_pd();
    let (mut a0, mut a1, mut b0, mut b1, mut c0, mut c1) = (z, z, z, z, z, z);
    let mut k = 0;
    while k < full {
        // SAFETY: k + 8 <= full <= n, the length of every slice.
        unsafe {
            let s0 = _mm256_loadu_pd(s.as_ptr().add(k));
            let s1 = _mm256_loadu_pd(s.as_ptr().add(k + 4));
            a0 = _mm256_add_pd(a0, _mm256_mul_pd(s0, _mm256_loadu_pd(a.as_ptr().add(k))));
            a1 = _mm256_add_pd(
                a1,
                _mm256_mul_pd(s1, _mm256_loadu_pd(a.as_ptr().add(k + 4))),
            );
            b0 = _mm256_add_pd(b0, _mm256_mul_pd(s0, _mm256_loadu_pd(b.as_ptr().add(k))));
            b1 = _mm256_add_pd(
                b1,
                _mm256_mul_pd(s1, _mm256_loadu_pd(b.as_ptr().add(k + 4))),
            );
            c0 = _mm256_add_pd(c0, _mm256_mul_pd(s0, _mm256_loadu_pd(c.as_ptr().add(k))));
            c1 = _mm256_add_pd(
                c1,
                _mm256_mul_pd(s1, _mm256_loadu_pd(c.as_ptr().add(k + 4))),
            );
        }
        k += LANES;
    }
    let lanes8 = |lo: __m256d, hi: __m256d| {
        let mut x = [0.0; LANES];
        // SAFETY: x holds 8 f64.
        unsafe {
            _mm256_storeu_pd(x.as_mut_ptr(), lo);
            _mm256_storeu_pd(x.as_mut_ptr().add(4), hi);
        }
        x
    };
    let (mut ta, mut tb, mut tc) = (0.0, 0.0, 0.0);
    for k in full..n {
        ta += s[k] * a[k];
        tb += s[k] * b[k];
        tc += s[k] * c[k];
    }
    (
        reduce(lanes8(a0, a1), ta),
        reduce(lanes8(b0, b1), tb),
        reduce(lanes8(c0, c1), tc),
    )
}

#[cfg(target_arch = "x86_64")]
pub(super) fn has_avx2() -> bool {
    static AVX2: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    // FLUORAY_SIMD=baseline forces the baseline path (to measure what AVX2 buys)
    *AVX2.get_or_init(|| {
        std::arch::is_x86_feature_detected!("avx2")
            && std::env::var("FLUORAY_SIMD").map_or(true, |v| v != "baseline")
    })
}

/// The three sums (s . a, s . b, s . c) in one pass over s.
#[inline]
pub fn dot3(s: &[f64], a: &[f64], b: &[f64], c: &[f64]) -> (f64, f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU was checked for AVX2 just above.
        return unsafe { dot3_avx2(s, a, b, c) };
    }
    dot3_lanes(s, a, b, c)
}

#[inline(always)]
fn scale_lanes(s: &mut [f64], a: &[f64], f: f64) {
    let a = &a[..s.len()];
    for (x, y) in s.iter_mut().zip(a) {
        *x *= y * f;
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn scale_avx2(s: &mut [f64], a: &[f64], f: f64) {
    scale_lanes(s, a, f)
}

/// s_k <- s_k a_k f.
#[inline]
pub fn scale_by(s: &mut [f64], a: &[f64], f: f64) {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU was checked for AVX2 just above.
        return unsafe { scale_avx2(s, a, f) };
    }
    scale_lanes(s, a, f)
}

#[inline(always)]
fn dot_lanes(s: &[f64], a: &[f64]) -> f64 {
    let n = s.len();
    let a = &a[..n];
    let mut x = [0.0; LANES];
    let (cs, ca) = (s.chunks_exact(LANES), a.chunks_exact(LANES));
    let full = n - cs.remainder().len();
    for (vs, va) in cs.zip(ca) {
        let (vs, va) = (lanes(vs), lanes(va));
        for l in 0..LANES {
            x[l] += vs[l] * va[l];
        }
    }
    let mut t = 0.0;
    for k in full..n {
        t += s[k] * a[k];
    }
    reduce(x, t)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn dot_avx2(s: &[f64], a: &[f64]) -> f64 {
    use std::arch::x86_64::*;
    let n = s.len();
    let a = &a[..n];
    let full = n - n % LANES;
    let (mut x0, mut x1) = (_mm256_setzero_pd(), _mm256_setzero_pd());
    let mut k = 0;
    while k < full {
        // SAFETY: k + 8 <= full <= n, the length of both slices.
        unsafe {
            x0 = _mm256_add_pd(
                x0,
                _mm256_mul_pd(
                    _mm256_loadu_pd(s.as_ptr().add(k)),
                    _mm256_loadu_pd(a.as_ptr().add(k)),
                ),
            );
            x1 = _mm256_add_pd(
                x1,
                _mm256_mul_pd(
                    _mm256_loadu_pd(s.as_ptr().add(k + 4)),
                    _mm256_loadu_pd(a.as_ptr().add(k + 4)),
                ),
            );
        }
        k += LANES;
    }
    let mut x = [0.0; LANES];
    // SAFETY: x holds 8 f64.
    unsafe {
        _mm256_storeu_pd(x.as_mut_ptr(), x0);
        _mm256_storeu_pd(x.as_mut_ptr().add(4), x1);
    }
    let mut t = 0.0;
    for k in full..n {
        t += s[k] * a[k];
    }
    reduce(x, t)
}

/// Sum over k of a_k b_k.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU was checked for AVX2 just above.
        return unsafe { dot_avx2(a, b) };
    }
    dot_lanes(a, b)
}

#[inline(always)]
fn lanes_mut(x: &mut [f64]) -> &mut [f64; LANES] {
    x.try_into().expect("chunks_exact_mut gives LANES values")
}

#[inline(always)]
fn scale_sum_lanes(s: &mut [f64], a: &[f64], f: f64) -> f64 {
    let n = s.len();
    let a = &a[..n];
    let full = n - n % LANES;
    let (sh, st) = s.split_at_mut(full);
    let mut acc = [0.0; LANES];
    for (vs, va) in sh.chunks_exact_mut(LANES).zip(a.chunks_exact(LANES)) {
        let (vs, va) = (lanes_mut(vs), lanes(va));
        for l in 0..LANES {
            vs[l] *= va[l] * f;
            acc[l] += vs[l];
        }
    }
    let mut tail = 0.0;
    for (v, &x) in st.iter_mut().zip(&a[full..]) {
        *v *= x * f;
        tail += *v;
    }
    reduce(acc, tail)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn scale_sum_avx2(s: &mut [f64], a: &[f64], f: f64) -> f64 {
    scale_sum_lanes(s, a, f)
}

/// s_k <- s_k a_k f; returns the new sum of s (lane order, as `dot`).
#[inline]
pub fn scale_sum(s: &mut [f64], a: &[f64], f: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU was checked for AVX2 just above.
        return unsafe { scale_sum_avx2(s, a, f) };
    }
    scale_sum_lanes(s, a, f)
}

#[inline(always)]
fn scale_const_lanes(s: &mut [f64], f: f64) {
    for x in s.iter_mut() {
        *x *= f;
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn scale_const_avx2(s: &mut [f64], f: f64) {
    scale_const_lanes(s, f)
}

/// s_k <- s_k f.
#[inline]
pub fn scale(s: &mut [f64], f: f64) {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU was checked for AVX2 just above.
        return unsafe { scale_const_avx2(s, f) };
    }
    scale_const_lanes(s, f)
}

#[inline(always)]
fn sum_dot_lanes(s: &[f64], a: &[f64]) -> (f64, f64) {
    let n = s.len();
    let a = &a[..n];
    let full = n - n % LANES;
    let (mut xs, mut xa) = ([0.0; LANES], [0.0; LANES]);
    for (vs, va) in s.chunks_exact(LANES).zip(a.chunks_exact(LANES)) {
        let (vs, va) = (lanes(vs), lanes(va));
        for l in 0..LANES {
            xs[l] += vs[l];
            xa[l] += vs[l] * va[l];
        }
    }
    let (mut ts, mut ta) = (0.0, 0.0);
    for k in full..n {
        ts += s[k];
        ta += s[k] * a[k];
    }
    (reduce(xs, ts), reduce(xa, ta))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sum_dot_avx2(s: &[f64], a: &[f64]) -> (f64, f64) {
    sum_dot_lanes(s, a)
}

/// (sum of s, s . a) in one pass, in lane order.
#[inline]
pub fn sum_dot(s: &[f64], a: &[f64]) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU was checked for AVX2 just above.
        return unsafe { sum_dot_avx2(s, a) };
    }
    sum_dot_lanes(s, a)
}

/// The first k with `target` < q_0 + ... + q_k and q_k > 0: the sum runs over chunks of
/// LANES values (each summed as a tree, independent of the others), then serially inside
/// the chunk that crosses `target`, so a 64-bin row costs 8 dependent adds, not 64. `None`
/// if rounding leaves `target` at or above the total.
#[inline]
pub fn find_cumulative(q: &[f64], target: f64) -> Option<usize> {
    let mut acc = 0.0;
    for (c, chunk) in q.chunks(LANES).enumerate() {
        let cs = if let Ok(v) = <&[f64; LANES]>::try_from(chunk) {
            ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7]))
        } else {
            chunk.iter().sum()
        };
        if target < acc + cs {
            let mut a = acc;
            for (j, &v) in chunk.iter().enumerate() {
                a += v;
                if target < a && v > 0.0 {
                    return Some(c * LANES + j);
                }
            }
            // the serial sum fell short of the tree sum by rounding: the chunk's last
            // non-zero bin holds the rest
            if let Some(j) = chunk.iter().rposition(|&v| v > 0.0) {
                return Some(c * LANES + j);
            }
        }
        acc += cs;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_serial_sums_and_across_instruction_sets() {
        for n in [1, 3, 4, 7, 8, 64, 65] {
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.11).cos()).collect();
            let serial: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((dot(&a, &b) - serial).abs() < 1e-12);
            let (x, y, z) = dot3(&a, &b, &a, &b);
            assert!((x - serial).abs() < 1e-12 && (z - serial).abs() < 1e-12);
            assert!((y - a.iter().map(|v| v * v).sum::<f64>()).abs() < 1e-12);
            let base = dot3_lanes(&a, &b, &a, &b);
            assert_eq!(base, dot3(&a, &b, &a, &b), "bit-identical on every path");
            assert_eq!(
                dot_lanes(&a, &b),
                dot(&a, &b),
                "bit-identical on every path"
            );
        }
    }

    /// The summation order the tallies were made with (the hand-written AVX2 kernels this
    /// code replaced): element k of the full chunks into accumulator k mod 8, the tail
    /// serially, then ((x0 + x4) + (x1 + x5)) + ((x2 + x6) + (x3 + x7)) + tail.
    fn dot_in_reference_order(s: &[f64], a: &[f64]) -> f64 {
        let full = s.len() - s.len() % 8;
        let mut x = [0.0; 8];
        for k in 0..full {
            x[k % 8] += s[k] * a[k];
        }
        let mut t = 0.0;
        for k in full..s.len() {
            t += s[k] * a[k];
        }
        (((x[0] + x[4]) + (x[1] + x[5])) + ((x[2] + x[6]) + (x[3] + x[7]))) + t
    }

    #[test]
    fn bit_identical_to_the_reference_order_on_random_data() {
        let mut rng = crate::rng::BatchRng::from_seed(99);
        let mut serial_differs = 0;
        for n in [0, 1, 5, 8, 9, 31, 64, 100, 257] {
            for _ in 0..20 {
                // mixed signs and magnitudes, so a different order would round differently
                let mut v = || -> Vec<f64> {
                    (0..n)
                        .map(|_| (rng.uniform() - 0.5) * 10f64.powf(6.0 * rng.uniform() - 3.0))
                        .collect()
                };
                let (s, a, b, c) = (v(), v(), v(), v());
                let reference = (
                    dot_in_reference_order(&s, &a),
                    dot_in_reference_order(&s, &b),
                    dot_in_reference_order(&s, &c),
                );
                let bits = |t: (f64, f64, f64)| (t.0.to_bits(), t.1.to_bits(), t.2.to_bits());
                assert_eq!(bits(dot3(&s, &a, &b, &c)), bits(reference), "dot3, n = {n}");
                assert_eq!(bits(dot3_lanes(&s, &a, &b, &c)), bits(reference), "n = {n}");
                assert_eq!(dot(&s, &a).to_bits(), reference.0.to_bits(), "dot, n = {n}");
                assert_eq!(dot_lanes(&s, &a).to_bits(), reference.0.to_bits());
                let serial: f64 = s.iter().zip(&a).map(|(x, y)| x * y).sum();
                serial_differs += usize::from(serial.to_bits() != reference.0.to_bits());
            }
        }
        // the data tell summation orders apart: a plain serial sum rounds differently
        assert!(serial_differs > 20, "{serial_differs}");
    }

    #[test]
    fn row_kernels_agree_with_plain_loops_and_across_instruction_sets() {
        let mut rng = crate::rng::BatchRng::from_seed(5);
        for n in [0, 1, 7, 8, 9, 64, 67] {
            let s: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let a: Vec<f64> = (0..n).map(|_| 2.0 * rng.uniform()).collect();
            let (total, mix) = sum_dot(&s, &a);
            assert_eq!((total, mix), sum_dot_lanes(&s, &a), "n = {n}");
            assert_eq!(mix.to_bits(), dot(&s, &a).to_bits(), "lane order, n = {n}");
            assert!((total - s.iter().sum::<f64>()).abs() < 1e-13);
            let (mut x, mut y) = (s.clone(), s.clone());
            let sum = scale_sum(&mut x, &a, 0.7);
            assert_eq!(sum, scale_sum_lanes(&mut y, &a, 0.7));
            assert_eq!(x, y, "bit-identical on every path");
            for k in 0..n {
                assert_eq!(x[k], s[k] * (a[k] * 0.7), "same product as scale_by");
            }
            assert!((sum - x.iter().sum::<f64>()).abs() < 1e-13);
            scale(&mut x, 3.0);
            scale_const_lanes(&mut y, 3.0);
            assert_eq!(x, y);
        }
    }

    #[test]
    fn cumulative_search_finds_the_serial_scan_bin() {
        // away from a boundary (where summation order may round either way) the chunked
        // search picks the bin the plain serial scan picks, and never a zero bin
        let mut rng = crate::rng::BatchRng::from_seed(6);
        for n in [1, 5, 8, 13, 64, 70] {
            for _ in 0..200 {
                let mut q: Vec<f64> = (0..n)
                    .map(|_| {
                        if rng.uniform() < 0.3 {
                            0.0
                        } else {
                            rng.uniform()
                        }
                    })
                    .collect();
                let total: f64 = q.iter().sum();
                if total == 0.0 {
                    continue;
                }
                q.iter_mut().for_each(|v| *v /= total);
                let u = rng.uniform();
                let mut acc = 0.0;
                let mut serial = None;
                let mut near = false;
                for (j, &v) in q.iter().enumerate() {
                    acc += v;
                    near |= (acc - u).abs() < 1e-12;
                    if serial.is_none() && u < acc {
                        serial = Some(j);
                    }
                }
                let got = find_cumulative(&q, u);
                if let Some(j) = got {
                    assert!(q[j] > 0.0, "picked a zero bin");
                }
                if !near {
                    assert_eq!(got, serial, "n = {n}, u = {u}");
                }
            }
        }
        assert_eq!(find_cumulative(&[0.0, 0.5, 0.5], 1.0), None);
        assert_eq!(find_cumulative(&[0.0, 0.5, 0.5], 0.0), Some(1));
    }
}
