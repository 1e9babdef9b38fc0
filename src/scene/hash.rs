//! A digest of the built scene: everything that shapes the tallies (grid, media tables,
//! yield matrices, geometry, surfaces, sources, detector layout), but not the run's photon
//! count or seed. Tallies of different scenes must never be merged.

use super::Scene;

struct Fnv(crate::io::fnv::Fnv1a);

impl Fnv {
    fn bytes(&mut self, b: &[u8]) {
        self.0.write(b);
    }
    fn floats(&mut self, v: &[f64]) {
        for x in v {
            self.bytes(&x.to_bits().to_le_bytes());
        }
    }
    fn text(&mut self, s: &str) {
        self.bytes(&(s.len() as u64).to_le_bytes());
        self.bytes(s.as_bytes());
    }
}

pub fn scene_hash(scene: &Scene) -> String {
    let mut h = Fnv(crate::io::fnv::Fnv1a::new());
    h.floats(&[scene.grid.lo_nm, scene.grid.hi_nm, scene.grid.bins as f64]);
    if let Some(e) = &scene.grid.edges {
        h.floats(e);
    }
    for m in &scene.media {
        h.floats(&[m.refractive_index]);
        if m.dispersive {
            h.floats(&m.index_per_bin);
        }
        let g: Vec<f64> = (0..scene.grid.bins).map(|k| m.phase.mean_cos(k)).collect();
        h.floats(&g);
        h.text(match &m.phase {
            crate::medium::PhaseModel::Hg(_) => "hg",
            crate::medium::PhaseModel::HgPerBin(_) => "hg per bin",
            crate::medium::PhaseModel::Table(_) => "table",
        });
        h.floats(&m.mu_t_per_mm);
        h.floats(&m.scatter_albedo);
        h.floats(&m.phosphor_albedo);
        h.floats(&m.binder_albedo);
        if let Some(f) = &m.fluorescence {
            h.floats(&f.photon_yield);
        }
    }
    for b in &scene.bodies {
        h.text(&format!("{}{:?}", b.name, b.shape));
    }
    for s in &scene.surfaces {
        h.text(&format!(
            "{}{:?}{:?}{}",
            s.name, s.planar, s.reflection, s.priority
        ));
        h.floats(&s.reflectance);
        for b in s.bispectral.iter().chain(&s.bispectral_back) {
            h.floats(&b.reflected);
            h.floats(&b.transmitted);
        }
    }
    for s in &scene.sources {
        h.text(&format!("{}{:?}{}", s.name, s.shape, s.region));
        h.floats(&[s.power_w]);
        h.floats(&s.spectrum);
    }
    h.text(&layout_text(scene));
    h.text(&format!("{:?}", scene.run.estimator));
    // only named when not the default, so the hashes of existing runs stay as they were
    if scene.run.flight != crate::config::Flight::Exact {
        h.text(&format!("{:?}", scene.run.flight));
    }
    if scene.run.estimator == crate::config::Estimator::Hero {
        h.text(&format!("lanes {}", scene.run.hero_lanes));
    }
    format!("{:016x}", h.0.finish())
}

/// The detector layout as text (header field and digest input).
pub fn layout_text(scene: &Scene) -> String {
    let mut s = format!(
        "blocks {}; figures {:?};",
        scene.layout.blocks, scene.figures.names
    );
    for d in &scene.layout.detectors {
        s.push_str(&format!(
            " {}: {:?} at {}+{};",
            d.name, d.spec, d.first_block, d.blocks
        ));
    }
    s
}

pub fn layout_digest(scene: &Scene) -> String {
    let mut h = Fnv(crate::io::fnv::Fnv1a::new());
    h.text(&layout_text(scene));
    format!("{:016x}", h.0.finish())
}
