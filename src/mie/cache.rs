//! Process-wide cache of grain optics, keyed by everything they depend on (size
//! distribution, indices per bin, spectral grid, angle-grid version) and by nothing they do
//! not (the volume fraction): a sweep over concentration builds its scenes in one process
//! and computes the Mie tables once.

use super::grains::{build, GrainOptics, GrainSpec};
use super::MieError;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Entries kept before the cache starts over (a sweep over grain size or index would
/// otherwise grow it without bound; one LED entry is about 0.5 MB).
const MAX_ENTRIES: usize = 64;

type Map = HashMap<Vec<u64>, Arc<GrainOptics>>;

fn cache() -> &'static Mutex<Map> {
    static CACHE: OnceLock<Mutex<Map>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The grain optics of `spec`, computed at most once per process (per distinct `spec`).
/// Two threads asking for the same new spec at once may both compute it; the first result
/// stored is the one every later caller gets.
pub fn grain_optics(spec: &GrainSpec) -> Result<Arc<GrainOptics>, MieError> {
    let key = spec.key();
    if let Some(hit) = cache().lock().expect("cache lock").get(&key) {
        return Ok(hit.clone());
    }
    let fresh = Arc::new(build(spec)?);
    let mut map = cache().lock().expect("cache lock");
    if map.len() >= MAX_ENTRIES && !map.contains_key(&key) {
        map.clear();
    }
    Ok(map.entry(key).or_insert(fresh).clone())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mie::SizeDistribution;

    fn spec(d_um: f64) -> GrainSpec {
        GrainSpec {
            distribution: SizeDistribution::monodisperse(d_um).unwrap(),
            n_particle: 2.0,
            k_particle: vec![1e-3, 5e-4, 0.0],
            n_host: 1.5,
            lambda_nm: vec![450.0, 500.0, 560.0],
            phase_tables: true,
        }
    }

    #[test]
    fn same_spec_is_computed_once() {
        let a = grain_optics(&spec(7.25)).unwrap();
        let b = grain_optics(&spec(7.25)).unwrap();
        assert!(
            Arc::ptr_eq(&a, &b),
            "second call must reuse the first tables"
        );
        // any input that changes the optics changes the key
        let c = grain_optics(&spec(7.5)).unwrap();
        assert!(!Arc::ptr_eq(&a, &c));
        let mut s = spec(7.25);
        s.k_particle[2] = 1e-6;
        assert!(!Arc::ptr_eq(&a, &grain_optics(&s).unwrap()));
        let mut s = spec(7.25);
        s.phase_tables = false;
        let no_tables = grain_optics(&s).unwrap();
        assert!(no_tables.phase.is_none() && a.phase.is_some());
    }
}
