//! Photon storage: the same free-flight step over a batch of 1024 photons kept (a) as the
//! engine's SoA columns (a `PhotonBatch`-like struct of Vecs, spectra one flat row of 64
//! bins per photon) and (b) as hecs entities (spawned with `spawn_batch`, iterated with a
//! query). The step moves each photon by its flight length, attenuates each bin by
//! exp(-mu_k t) and sums the row into the weight. A second group times refilling a batch
//! (the engine refills a batch's photons as they escape or die).
//! `cargo bench --bench photon_layout -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use glam::DVec3;

const BATCH: usize = 1024;
const BINS: usize = 64;

/// Extinction per bin, 1/mm (a smooth non-grey curve, 0.5-2.5 1/mm).
fn mu_per_mm() -> [f64; BINS] {
    std::array::from_fn(|k| 1.5 + (k as f64 * 0.2).sin())
}

/// Photon `i`'s start: position, unit direction, flight length (mm).
fn photon(i: usize) -> (DVec3, DVec3, f64) {
    let a = i as f64 * 0.618_033_988_75;
    let dir = DVec3::new(a.cos() * 0.6, a.sin() * 0.6, 0.8);
    (
        DVec3::new(a.fract(), 0.5 * a.fract(), 0.0),
        dir,
        0.01 + 0.1 * a.fract(),
    )
}

/// (a) columns, as in `PhotonBatch`.
#[derive(Clone)]
struct Columns {
    pos: Vec<DVec3>,
    dir: Vec<DVec3>,
    weight: Vec<f64>,
    spectrum: Vec<f64>,
    flight_mm: Vec<f64>,
}

impl Columns {
    fn fill(&mut self, n: usize) {
        for v in [&mut self.weight, &mut self.spectrum, &mut self.flight_mm] {
            v.clear();
        }
        self.pos.clear();
        self.dir.clear();
        for i in 0..n {
            let (p, d, t) = photon(i);
            self.pos.push(p);
            self.dir.push(d);
            self.weight.push(1.0);
            self.flight_mm.push(t);
            self.spectrum
                .extend(std::iter::repeat_n(1.0 / BINS as f64, BINS));
        }
    }

    fn new(n: usize) -> Self {
        let mut c = Columns {
            pos: Vec::new(),
            dir: Vec::new(),
            weight: Vec::new(),
            spectrum: Vec::new(),
            flight_mm: Vec::new(),
        };
        c.fill(n);
        c
    }

    fn step(&mut self, mu: &[f64; BINS]) {
        let rows = self.spectrum.chunks_exact_mut(BINS);
        for (i, row) in rows.enumerate() {
            let t = self.flight_mm[i];
            self.pos[i] += self.dir[i] * t;
            let mut w = 0.0;
            for (s, m) in row.iter_mut().zip(mu) {
                *s *= (-m * t).exp();
                w += *s;
            }
            self.weight[i] = w;
        }
    }
}

/// (b) entities: one per photon.
struct Pos(DVec3);
struct Dir(DVec3);
struct Weight(f64);
struct Spectrum([f64; BINS]);
struct FlightMm(f64);

fn spawn(world: &mut hecs::World, n: usize) {
    world.spawn_batch((0..n).map(|i| {
        let (p, d, t) = photon(i);
        (
            Pos(p),
            Dir(d),
            Weight(1.0),
            Spectrum([1.0 / BINS as f64; BINS]),
            FlightMm(t),
        )
    }));
}

fn entities(n: usize) -> hecs::World {
    let mut world = hecs::World::new();
    spawn(&mut world, n);
    world
}

fn step_entities(world: &mut hecs::World, mu: &[f64; BINS]) {
    let q = world.query_mut::<(&mut Pos, &Dir, &mut Weight, &mut Spectrum, &FlightMm)>();
    for (pos, dir, weight, spectrum, t) in q {
        let t = t.0;
        pos.0 += dir.0 * t;
        let mut w = 0.0;
        for (s, m) in spectrum.0.iter_mut().zip(mu) {
            *s *= (-m * t).exp();
            w += *s;
        }
        weight.0 = w;
    }
}

fn free_flight(c: &mut Criterion) {
    let mu = mu_per_mm();
    let mut g = c.benchmark_group("free_flight_1024");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("soa_columns", |b| {
        b.iter_batched_ref(
            || Columns::new(BATCH),
            |cols| cols.step(&mu),
            BatchSize::SmallInput,
        )
    });
    g.bench_function("hecs_query", |b| {
        b.iter_batched_ref(
            || entities(BATCH),
            |world| step_entities(world, &mu),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

fn refill(c: &mut Criterion) {
    let mut g = c.benchmark_group("refill_1024");
    g.throughput(Throughput::Elements(BATCH as u64));
    let mut cols = Columns::new(BATCH);
    g.bench_function("soa_columns", |b| b.iter(|| cols.fill(BATCH)));
    let mut world = entities(BATCH);
    g.bench_function("hecs_clear_spawn_batch", |b| {
        b.iter(|| {
            world.clear();
            spawn(&mut world, BATCH);
        })
    });
    g.finish();
}

criterion_group!(benches, free_flight, refill);
criterion_main!(benches);
