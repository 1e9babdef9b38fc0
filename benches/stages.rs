//! Criterion benchmarks: each stage on a fixed synthetic batch of the LED scene at volume
//! fraction 0.12, and the whole LED run for both engines. `cargo bench --bench stages`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use fluoray::engine::{self, Engine, TraceOptions};
use fluoray::photon::{ExitBatch, Fate, PhotonBatch};
use fluoray::scene::Scene;
use fluoray::systems::{
    detect::detect, emit::emit, interact::interact, refract::refract, transport::transport,
};
use fluoray::tally::{BatchSums, BatchTally};
use std::path::Path;

const BATCH: usize = 1024;

fn led(photons: u64) -> Scene {
    let cfg = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml");
    fluoray::scene::load(
        &cfg,
        &[
            format!("run.photons={photons}"),
            "cap.phosphor.volume_fraction=0.12".into(),
        ],
    )
    .expect("LED builds")
}

/// A freshly emitted batch, and the same batch after `steps` wavefront steps.
fn batches(scene: &Scene, steps: usize) -> (PhotonBatch, ExitBatch) {
    let nb = scene.grid.bins;
    let mut b = PhotonBatch::new(nb);
    let mut exits = fresh_exits(nb);
    let weight_w = scene.total_power_w / BATCH as f64;
    emit(&mut b, scene, 0..BATCH as u64, weight_w, &mut exits);
    let mut scratch = Vec::new();
    for _ in 0..steps {
        transport(&mut b, scene, &mut exits.ledgers);
        interact(&mut b, scene, &mut exits, &mut scratch);
        refract(&mut b, scene, &mut exits);
        b.compact();
    }
    (b, exits)
}

/// An empty exit batch for photons 0..BATCH.
fn fresh_exits(nb: usize) -> ExitBatch {
    let mut e = ExitBatch::default();
    e.reset(nb, 0, BATCH as u64, 256);
    e
}

fn stages(c: &mut Criterion) {
    let scene = led(BATCH as u64);
    let nb = scene.grid.bins;
    let mut g = c.benchmark_group("stage");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("emission", |bch| {
        let mut b = PhotonBatch::new(nb);
        let mut e = fresh_exits(nb);
        bch.iter(|| {
            b.clear();
            e.reset(nb, 0, BATCH as u64, 256);
            emit(&mut b, &scene, 0..BATCH as u64, 1e-6, &mut e);
        })
    });
    // photons in the bulk of the cap: after a few steps most are mid-flight or colliding
    let (mid, _) = batches(&scene, 3);
    g.bench_function("transport", |bch| {
        bch.iter_batched(
            || {
                let mut b = mid.clone();
                b.fate.iter_mut().for_each(|f| *f = Fate::Propagating);
                b
            },
            |mut b| transport(&mut b, &scene, &mut fresh_exits(nb).ledgers),
            BatchSize::LargeInput,
        )
    });
    let mut collided = mid.clone();
    collided
        .fate
        .iter_mut()
        .for_each(|f| *f = Fate::Propagating);
    transport(&mut collided, &scene, &mut fresh_exits(nb).ledgers);
    g.bench_function("particle_interaction", |bch| {
        let mut scratch = Vec::new();
        bch.iter_batched(
            || (collided.clone(), fresh_exits(nb)),
            |(mut b, mut e)| interact(&mut b, &scene, &mut e, &mut scratch),
            BatchSize::LargeInput,
        )
    });
    g.bench_function("interface_refraction", |bch| {
        bch.iter_batched(
            || (collided.clone(), fresh_exits(nb)),
            |(mut b, mut e)| refract(&mut b, &scene, &mut e),
            BatchSize::LargeInput,
        )
    });
    // detection of a whole traced batch's exits
    let (_, exits) = {
        let (mut b, mut e) = batches(&scene, 0);
        let mut scratch = Vec::new();
        let mut counters = Default::default();
        fluoray::pipeline::trace_batch(&mut b, &scene, &mut e, &mut scratch, &mut counters);
        (b, e)
    };
    g.bench_function("detection", |bch| {
        let mut t = BatchTally::new(nb, scene.layout.blocks, scene.figures.len());
        let mut sums = BatchSums::new(scene.fixed_scale());
        bch.iter(|| detect(&exits, &scene, &mut t, &mut sums))
    });
    g.finish();
}

fn whole_led(c: &mut Criterion) {
    let photons = 20_000u64;
    let scene = led(photons);
    let mut g = c.benchmark_group("led_0.12");
    g.sample_size(10);
    g.throughput(Throughput::Elements(photons));
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    for (name, engine) in [("pipeline", Engine::Pipeline), ("scalar", Engine::Scalar)] {
        for t in [1, threads] {
            g.bench_function(format!("{name}_{t}_threads"), |b| {
                b.iter(|| engine::trace(&scene, TraceOptions::new(engine, t)))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, stages, whole_led);
criterion_main!(benches);
