//! The pieces of a monochromatic event, each timed two ways over 1024 events: as one
//! photon's chain (each event needs the one before, as in the scalar engine, so every
//! logarithm, division and square root waits for the last) and across 1024 photons, one
//! event each on its own stream (independent, as a wavefront step or SIMD lanes would run
//! them). The ratio bounds what running photons side by side can win on each piece.
//! `cargo bench --bench mono_kernels -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use fluoray::medium::phase_hg::HenyeyGreenstein;
use fluoray::optics::fresnel::fresnel_unpolarised;
use fluoray::rng::BatchRng;
use glam::DVec3;
use std::hint::black_box;

const EVENTS: usize = 1024;
/// The MCML benchmark slab's extinction, 1/mm, and anisotropy.
const MU_T_PER_MM: f64 = 10.0;
const G: f64 = 0.75;

fn streams() -> Vec<BatchRng> {
    (0..EVENTS as u64)
        .map(|p| BatchRng::for_photon(3, p))
        .collect()
}

fn directions() -> Vec<DVec3> {
    (0..EVENTS)
        .map(|i| {
            let a = i as f64 * 0.618_033_988_75;
            DVec3::new(a.cos() * 0.6, a.sin() * 0.6, 0.8)
        })
        .collect()
}

/// Free path -ln(u) / mu_t and the move along z it makes.
fn free_path(c: &mut Criterion) {
    let mut g = c.benchmark_group("free_path");
    g.throughput(Throughput::Elements(EVENTS as u64));
    g.bench_function("chain", |b| {
        let mut rng = BatchRng::from_seed(1);
        b.iter(|| {
            let mut z = 0.0f64;
            for _ in 0..EVENTS {
                // the next flight starts where this one ended
                let t = -rng.uniform_open0().ln() / MU_T_PER_MM;
                z = (z + 0.6 * t).fract();
            }
            black_box(z)
        })
    });
    g.bench_function("across", |b| {
        let mut rngs = streams();
        let mut z = vec![0.0f64; EVENTS];
        b.iter(|| {
            for (z, r) in z.iter_mut().zip(rngs.iter_mut()) {
                let t = -r.uniform_open0().ln() / MU_T_PER_MM;
                *z = (*z + 0.6 * t).fract();
            }
            black_box(&z);
        })
    });
    g.finish();
}

/// A Henyey-Greenstein scattering: cosine, azimuth, rotation into the lab frame.
fn hg_direction(c: &mut Criterion) {
    let hg = HenyeyGreenstein::new(G).expect("valid g");
    let mut g = c.benchmark_group("hg_direction");
    g.throughput(Throughput::Elements(EVENTS as u64));
    g.bench_function("chain", |b| {
        let mut rng = BatchRng::from_seed(2);
        let mut d = DVec3::Z;
        b.iter(|| {
            for _ in 0..EVENTS {
                d = hg.sample_direction(d, &mut rng);
            }
            black_box(d)
        })
    });
    g.bench_function("across", |b| {
        let mut rngs = streams();
        let mut dirs = directions();
        b.iter(|| {
            for (d, r) in dirs.iter_mut().zip(rngs.iter_mut()) {
                *d = hg.sample_direction(*d, r);
            }
            black_box(&dirs);
        })
    });
    g.finish();
}

/// Fresnel's choice at an interface of 1.5 against air: reflectance, then one uniform.
fn fresnel(c: &mut Criterion) {
    let mut g = c.benchmark_group("fresnel_choice");
    g.throughput(Throughput::Elements(EVENTS as u64));
    g.bench_function("chain", |b| {
        let mut rng = BatchRng::from_seed(3);
        b.iter(|| {
            let mut cos_i = 0.7f64;
            for _ in 0..EVENTS {
                let r = fresnel_unpolarised(cos_i, 1.5, 1.0);
                // the next incidence depends on this choice
                cos_i = if rng.uniform() < r {
                    0.9 - 0.5 * r
                } else {
                    0.3 + r
                };
            }
            black_box(cos_i)
        })
    });
    g.bench_function("across", |b| {
        let mut rngs = streams();
        let mut cos = vec![0.7f64; EVENTS];
        b.iter(|| {
            for (c, rng) in cos.iter_mut().zip(rngs.iter_mut()) {
                let r = fresnel_unpolarised(*c, 1.5, 1.0);
                *c = if rng.uniform() < r {
                    0.9 - 0.5 * r
                } else {
                    0.3 + r
                };
            }
            black_box(&cos);
        })
    });
    g.finish();
}

/// Uniform draws: one stream, or four streams side by side (the state of four photons).
fn xoshiro(c: &mut Criterion) {
    let mut g = c.benchmark_group("xoshiro_uniform");
    g.throughput(Throughput::Elements(EVENTS as u64));
    g.bench_function("one_stream", |b| {
        let mut rng = BatchRng::from_seed(4);
        b.iter(|| {
            let mut s = 0.0;
            for _ in 0..EVENTS {
                s += rng.uniform();
            }
            black_box(s)
        })
    });
    g.bench_function("four_streams", |b| {
        let mut r: [BatchRng; 4] = std::array::from_fn(|k| BatchRng::for_photon(4, k as u64));
        b.iter(|| {
            let mut s = [0.0; 4];
            for _ in 0..EVENTS / 4 {
                for (s, r) in s.iter_mut().zip(r.iter_mut()) {
                    *s += r.uniform();
                }
            }
            black_box(s)
        })
    });
    g.bench_function("seed", |b| {
        let mut p = 0u64;
        b.iter(|| {
            for _ in 0..EVENTS {
                p += 1;
                black_box(BatchRng::for_photon(4, p));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, free_path, hg_direction, fresnel, xoshiro);
criterion_main!(benches);
