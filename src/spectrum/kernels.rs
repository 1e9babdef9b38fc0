//! Per-bin arithmetic of packets, written so the compiler vectorises it: fixed lanes of
//! partial sums, combined in a fixed order. The same code is compiled twice, for baseline
//! x86-64 and for AVX2, and chosen at run time; without FMA contraction (Rust never fuses
//! on its own) both give bit-identical results, so tallies do not depend on the machine.

const LANES: usize = 8;

#[inline(always)]
fn lanes(x: &[f64]) -> &[f64; LANES] {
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
fn reduce(x: [f64; LANES], tail: f64) -> f64 {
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
fn has_avx2() -> bool {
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
}
