//! Which figures the study measures, chosen from the scene's own detectors: a scene with a
//! colour zone gives the central zone's xy and d and the total luminous flux; a scene with
//! escape hemispheres gives, per hemisphere, its share of the emitted power (the diffuse
//! reflectance Rd on the side the sources shine from, the total transmittance Tt on the
//! other, as MCML reports a slab) and, where a medium fluoresces on a grid of several bins,
//! the chromaticity of that light; any other scene the escaping share and colour.

use crate::scene::{Scene, SourceShape};
use crate::tally::layout::Hemisphere;
use crate::tally::DetectorSpec;
use serde::{Deserialize, Serialize};

/// What one figure is, as a function of a finished run.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Quantity {
    /// The colour zone's chromaticity xy.
    CentralXy,
    /// The colour zone's deviation from white d (the paper's eq. 7).
    CentralD,
    /// Luminous flux of all escaping light, lm; its error is taken relative to the reference.
    LuminousFlux,
    /// A tally figure's power over the sources' power (a reflectance, a transmittance).
    PowerFraction { figure: String },
    /// A tally figure's chromaticity xy.
    Chromaticity { figure: String },
}

/// One figure of the study: its short key (table columns, CSV fields), what it is (chart
/// panels) and how it is measured.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FigureSpec {
    pub key: String,
    pub title: String,
    pub quantity: Quantity,
}

impl FigureSpec {
    fn new(key: &str, title: String, quantity: Quantity) -> Self {
        Self {
            key: key.to_string(),
            title,
            quantity,
        }
    }

    /// Chromaticities have two components (x, y), every other figure one.
    pub fn is_chromaticity(&self) -> bool {
        matches!(
            self.quantity,
            Quantity::CentralXy | Quantity::Chromaticity { .. }
        )
    }

    /// Errors and spreads relative to the reference's value (a flux in lm has no natural
    /// scale; fractions and chromaticities are already dimensionless).
    pub fn relative(&self) -> bool {
        self.quantity == Quantity::LuminousFlux
    }

    /// Names of the components in CSV headers: `x`, `y` for `xy`, `x_r`, `y_r` for `xy_r`.
    pub fn components(&self) -> Vec<String> {
        if self.is_chromaticity() {
            let tail = self.key.strip_prefix("xy").unwrap_or(&self.key);
            vec![format!("x{tail}"), format!("y{tail}")]
        } else if self.quantity == Quantity::LuminousFlux {
            vec![format!("{}_lm", self.key)]
        } else {
            vec![self.key.clone()]
        }
    }
}

/// The figures of a scene and the reasons for what was left out (one log line each).
#[derive(Clone, Debug, Default)]
pub struct Selection {
    pub figures: Vec<FigureSpec>,
    pub notes: Vec<String>,
}

/// The hemisphere the sources' light comes from (power-weighted sign of their direction's z;
/// a Lambertian rectangle counts along its normal), `None` where it cancels (point sources).
pub fn source_side(scene: &Scene) -> Option<Hemisphere> {
    let z: f64 = (scene.sources.iter())
        .map(|s| {
            let dz = match &s.shape {
                SourceShape::Rectangle { normal, .. } => normal.z,
                SourceShape::Pencil { direction, .. } => direction.z,
                SourceShape::Collimated { direction, .. } => direction.z,
                SourceShape::Point { .. } => 0.0,
            };
            s.power_w * dz
        })
        .sum();
    // light going down comes from above
    (z != 0.0).then_some(if z < 0.0 {
        Hemisphere::Up
    } else {
        Hemisphere::Down
    })
}

/// Whether a medium re-emits (the colour of the escaping light then depends on the transport).
pub fn converts(scene: &Scene) -> bool {
    scene.media.iter().any(|m| m.fluorescence.is_some())
}

/// The study's figures of `scene`.
pub fn select(scene: &Scene) -> Selection {
    if scene.figures.index("central").is_some() {
        return Selection {
            figures: colour_zone_figures(),
            notes: vec!["figures: the colour zone's xy and d, the total luminous flux".into()],
        };
    }
    let mut s = Selection::default();
    s.notes
        .push("no [colour] zone: no central xy, d or luminous flux".into());
    let colour = converts(scene) && scene.grid.bins > 1;
    if !colour {
        s.notes.push(format!(
            "no chromaticity: {}",
            if scene.grid.bins > 1 {
                "no medium fluoresces (the colour is the sources' own, filtered)"
            } else {
                "a one-bin grid has no colour"
            }
        ));
    }
    let side = source_side(scene);
    for d in &scene.layout.detectors {
        if let DetectorSpec::EscapeHemisphere { hemisphere } = d.spec {
            hemisphere_figures(&mut s.figures, &d.name, Some(hemisphere) == side, colour);
        }
    }
    if s.figures.is_empty() {
        s.notes
            .push("no escape_hemisphere detector: the escaping share of the power".into());
        let title = "escaped power / emitted".to_string();
        let figure = "escaped".to_string();
        s.figures.push(FigureSpec::new(
            "escaped",
            title,
            Quantity::PowerFraction {
                figure: figure.clone(),
            },
        ));
        if colour {
            let title = "chromaticity of all escaping light".to_string();
            s.figures.push(FigureSpec::new(
                "xy",
                title,
                Quantity::Chromaticity { figure },
            ));
        }
    }
    dedup_keys(&mut s.figures);
    s
}

fn colour_zone_figures() -> Vec<FigureSpec> {
    vec![
        FigureSpec::new("xy", "central zone xy".into(), Quantity::CentralXy),
        FigureSpec::new("d", "central zone d".into(), Quantity::CentralD),
        FigureSpec::new("flux", "total flux".into(), Quantity::LuminousFlux),
    ]
}

/// The figures of escape hemisphere `name`: on the sources' side its diffuse part (the
/// specular reflection is Fresnel's, known without a simulation), else all of it.
fn hemisphere_figures(out: &mut Vec<FigureSpec>, name: &str, reflection: bool, colour: bool) {
    let (key, figure, title) = if reflection {
        let figure = format!("{name}.diffuse");
        let title = format!("diffuse reflectance Rd = {figure} / emitted");
        ("Rd", figure, title)
    } else {
        let title = format!("total transmittance Tt = {name} / emitted");
        ("Tt", name.to_string(), title)
    };
    out.push(FigureSpec::new(
        key,
        title,
        Quantity::PowerFraction {
            figure: figure.clone(),
        },
    ));
    if colour {
        let side = if reflection {
            "reflected"
        } else {
            "transmitted"
        };
        let key = format!("xy_{}", &key[..1].to_lowercase());
        let title = format!("xy of the {side} light ({figure})");
        out.push(FigureSpec::new(
            &key,
            title,
            Quantity::Chromaticity { figure },
        ));
    }
}

/// Keys that repeat (two reflection-side hemispheres) get their figure's name appended.
fn dedup_keys(figures: &mut [FigureSpec]) {
    let keys: Vec<String> = figures.iter().map(|f| f.key.clone()).collect();
    for f in figures.iter_mut() {
        if keys.iter().filter(|k| **k == f.key).count() > 1 {
            if let Quantity::PowerFraction { figure } | Quantity::Chromaticity { figure } =
                &f.quantity
            {
                f.key = format!("{}_{}", f.key, figure.replace('.', "_"));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::test_support::scene_from_toml;

    const SLAB: &str = r#"
[run]
photons = 100
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 1.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 0.2
refractive_index = 1.0
absorption_per_mm = 1.0
[body.slab.scattering]
mu_s_per_mm = 9.0
g = 0.75
[detector.back]
kind = "escape_hemisphere"
hemisphere = "up"
[detector.through]
kind = "escape_hemisphere"
hemisphere = "down"
"#;

    fn keys(s: &Selection) -> Vec<&str> {
        s.figures.iter().map(|f| f.key.as_str()).collect()
    }

    #[test]
    fn a_grey_slab_gives_diffuse_reflectance_and_total_transmittance() {
        let s = select(&scene_from_toml(SLAB));
        assert_eq!(keys(&s), ["Rd", "Tt"]);
        let fraction = |f: &str| Quantity::PowerFraction { figure: f.into() };
        assert_eq!(s.figures[0].quantity, fraction("back.diffuse"));
        assert_eq!(s.figures[1].quantity, fraction("through"));
        assert!(s.notes.iter().any(|n| n.contains("one-bin grid")));
        // the beam turned upwards: the lower hemisphere is now the reflection side
        let up = SLAB.replace("[0.0, 0.0, 1.0]", "[0.0, 0.0, -1.0]").replace(
            "direction = [0.0, 0.0, -1.0]",
            "direction = [0.0, 0.0, 1.0]",
        );
        let s = select(&scene_from_toml(&up));
        assert_eq!(s.figures[0].quantity, fraction("back"));
        assert_eq!(s.figures[1].quantity, fraction("through.diffuse"));
    }

    #[test]
    fn a_fluorescent_slab_adds_the_colour_of_each_hemisphere() {
        let text = SLAB.replace("bins = 1", "bins = 4").replace(
            "g = 0.75",
            "g = 0.75\nfluorophore_absorption_per_mm = 1.0\n\
             [body.slab.scattering.fluorescence]\nquantum_yield = 0.9\n\
             yield_matrix = { emission = 1.0 }\nallow_anti_stokes = true",
        );
        let scene = scene_from_toml(&text);
        assert!(converts(&scene));
        let s = select(&scene);
        assert_eq!(keys(&s), ["Rd", "xy_r", "Tt", "xy_t"]);
        assert_eq!(
            s.figures[1].quantity,
            Quantity::Chromaticity {
                figure: "back.diffuse".into()
            }
        );
        assert_eq!(s.figures[1].components(), ["x_r", "y_r"]);
        assert!(s.figures[1].is_chromaticity() && !s.figures[0].is_chromaticity());
    }

    #[test]
    fn a_colour_zone_gives_xy_d_and_flux_and_no_detector_the_escaping_share() {
        let led = crate::scene::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml"),
            &["run.photons=10".into(), "grid.bins=8".into()],
        )
        .unwrap();
        let s = select(&led);
        assert_eq!(keys(&s), ["xy", "d", "flux"]);
        assert!(s.figures[2].relative() && !s.figures[0].relative());
        assert_eq!(s.figures[2].components(), ["flux_lm"]);
        let bare: String = SLAB.split("[detector.back]").next().unwrap().into();
        let s = select(&scene_from_toml(&bare));
        assert_eq!(keys(&s), ["escaped"]);
    }

    #[test]
    fn repeated_keys_take_their_figure_name() {
        let text = SLAB.replace("[detector.through]", "[detector.also]\nkind = \"escape_hemisphere\"\nhemisphere = \"up\"\n[detector.through]");
        let s = select(&scene_from_toml(&text));
        // detectors in name order
        assert_eq!(keys(&s), ["Rd_also_diffuse", "Rd_back_diffuse", "Tt"]);
    }
}
