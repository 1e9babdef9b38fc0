//! Serde types of the scene file. Named objects are tables keyed by their name
//! (`[body.cap]`, `[source.die]`), so a dotted path names every scalar. A name is a plain
//! identifier (`[A-Za-z_][A-Za-z0-9_-]*`): a detector's name is also the stem of its output
//! files; the scene build refuses any other (`scene::names`).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// What the scene should show (free text, copied into summary.json).
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub run: RunConfig,
    #[serde(default)]
    pub grid: Option<GridConfig>,
    #[serde(default)]
    pub world: WorldConfig,
    pub source: BTreeMap<String, SourceConfig>,
    #[serde(default)]
    pub body: BTreeMap<String, BodyConfig>,
    #[serde(default)]
    pub surface: BTreeMap<String, SurfaceConfig>,
    #[serde(default)]
    pub detector: BTreeMap<String, DetectorConfig>,
    #[serde(default)]
    pub colour: Option<ColourConfig>,
    /// Validation cases only (`configs/validation/`): how `fluoray validate` runs them.
    #[serde(default)]
    pub validation: Option<super::ValidationConfig>,
    /// Validation cases only: quantities with reference values and tolerance rules.
    #[serde(default)]
    pub expect: BTreeMap<String, super::ExpectConfig>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    #[serde(default = "default_photons")]
    pub photons: u64,
    /// Any u64; above i64::MAX written as a string of digits (TOML integers are i64).
    #[serde(default = "default_seed", with = "super::seed")]
    pub seed: u64,
    #[serde(default)]
    pub estimator: Estimator,
    /// Interaction events (collisions and surface hits) after which a path is cut and its
    /// weight counted as `lost_w`.
    #[serde(default = "default_max_bounces")]
    pub max_bounces: u32,
    /// Russian roulette starts below this fraction of a packet's initial weight.
    #[serde(default = "default_roulette_weight")]
    pub roulette_weight: f64,
    /// Survival probability of the roulette.
    #[serde(default = "default_roulette_survival")]
    pub roulette_survival: f64,
    /// Photons per batch (fixed: it is part of what makes a run reproducible).
    #[serde(default = "default_batch_size")]
    pub batch_size: u32,
    /// How polychromatic packets sample their free flights.
    #[serde(default)]
    pub flight: Flight,
    /// How a monochromatic photon's collision takes the medium's absorption.
    #[serde(default)]
    pub absorption: Absorption,
    /// Hero estimator only: wavelengths per packet (4 or 8).
    #[serde(default = "default_hero_lanes")]
    pub hero_lanes: u32,
}

fn default_photons() -> u64 {
    200_000
}
fn default_seed() -> u64 {
    1
}
fn default_max_bounces() -> u32 {
    100_000
}
fn default_roulette_weight() -> f64 {
    1e-3
}
fn default_roulette_survival() -> f64 {
    0.1
}
fn default_batch_size() -> u32 {
    1024
}
fn default_hero_lanes() -> u32 {
    4
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            photons: default_photons(),
            seed: default_seed(),
            estimator: Estimator::default(),
            max_bounces: default_max_bounces(),
            roulette_weight: default_roulette_weight(),
            roulette_survival: default_roulette_survival(),
            batch_size: default_batch_size(),
            flight: Flight::default(),
            absorption: Absorption::default(),
            hero_lanes: default_hero_lanes(),
        }
    }
}

/// The two spectral estimators of docs/model.md, "The two estimators".
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Estimator {
    /// Each packet carries a whole spectrum in the grid's bins.
    #[default]
    Polychromatic,
    /// Each photon carries one bin.
    Monochromatic,
    /// Each packet carries `run.hero_lanes` bins stratified over the source spectrum; the
    /// first (the hero) drives the path, all are weighted by spectral MIS.
    Hero,
}

/// Free-flight sampling of polychromatic packets (docs/model.md, "Spectral tracking"); the
/// monochromatic estimator's one-bin flights are the same under both.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Flight {
    /// Distance from the packet's mean extinction, every bin reweighted by its exponential.
    #[default]
    Exact,
    /// Distance from the medium's majorant, null collisions, bins reweighted by ratios.
    SpectralTracking,
}

/// How a monochromatic photon's collision takes the medium's absorption (docs/model.md,
/// "Absorption by weight"). Polychromatic packets always take it by weight.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Absorption {
    /// The analog game: scattered, re-emitted or absorbed with their probabilities.
    #[default]
    Analog,
    /// Survival weighting (implicit capture): the weight keeps the surviving albedo, the
    /// rest is heat, and the photon scatters or re-emits; roulette ends it.
    Weighted,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GridConfig {
    pub lo_nm: Option<f64>,
    pub hi_nm: Option<f64>,
    pub bins: Option<usize>,
    /// Where the bin edges go (default: uniform).
    #[serde(default)]
    pub placement: GridPlacement,
}

/// How the spectral grid's bins are placed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GridPlacement {
    /// Equal bins.
    #[default]
    Uniform,
    /// Narrow bins where the scene's spectra and the colour-matching functions change
    /// fastest (docs/model.md, "A grid placed for colour").
    Colour,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WorldConfig {
    /// The surrounding medium's index: a number, or n(lambda) (`RefractiveIndexConfig`).
    #[serde(default)]
    pub refractive_index: super::RefractiveIndexConfig,
}

fn one() -> f64 {
    1.0
}

impl Default for WorldConfig {
    fn default() -> Self {
        Self {
            refractive_index: super::RefractiveIndexConfig::Constant(1.0),
        }
    }
}

/// A spectrum as written: a constant, a CSV path (relative to the config file), or a
/// Gaussian band.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(untagged)]
pub enum SpectrumConfig {
    Constant(f64),
    Csv(String),
    Gaussian { gaussian: GaussianBand },
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GaussianBand {
    pub peak_nm: f64,
    pub fwhm_nm: f64,
    /// Value at the peak (default 1).
    #[serde(default = "one")]
    pub peak: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SourceConfig {
    pub kind: SourceKind,
    /// Rectangle centre or beam/point position, mm.
    #[serde(default)]
    pub position_mm: [f64; 3],
    /// Rectangle side lengths along x and y, mm.
    #[serde(default)]
    pub size_mm: Option<[f64; 2]>,
    /// Rectangle normal: [0, 0, 1] (default, emits towards +z) or [0, 0, -1] (emits
    /// towards -z, e.g. diffuse illumination of a slab from above).
    #[serde(default)]
    pub normal: Option<[f64; 3]>,
    /// Pencil beam direction (normalised on load).
    #[serde(default)]
    pub direction: Option<[f64; 3]>,
    /// Radiant power, W. Give this or `luminous_flux_lm`.
    #[serde(default)]
    pub power_w: Option<f64>,
    /// Luminous flux, lm (683 lm/W weighted by V(lambda)).
    #[serde(default)]
    pub luminous_flux_lm: Option<f64>,
    /// Or a photon flux, photons/s (converted with lambda / (h c) over the spectrum).
    #[serde(default)]
    pub photon_flux_per_s: Option<f64>,
    /// Collimated source: radius of a disc, mm (instead of `size_mm`).
    #[serde(default)]
    pub radius_mm: Option<f64>,
    /// Collimated source: half-angle of a cone about `direction`, degrees, filled uniformly
    /// in solid angle (default 0: one direction).
    #[serde(default)]
    pub spread_deg: Option<f64>,
    /// Relative spectral power density (W/nm up to scale).
    pub spectrum: SpectrumConfig,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SourceKind {
    /// Lambertian emitter, rectangle in a plane z = const facing +z (or -z, see `normal`).
    Rectangle,
    /// Collimated beam from one point.
    Pencil,
    /// Isotropic point emitter.
    Point,
    /// Collimated light crossing a rectangle (`size_mm`) or disc (`radius_mm`) in the plane
    /// z = `position_mm[2]`, uniform over it, in one `direction` (or a cone of `spread_deg`).
    Collimated,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    pub shape: ShapeKind,
    /// Box: centre (x, y) mm; cylinder: axis position (x, y) mm.
    #[serde(default)]
    pub centre_mm: [f64; 2],
    /// Box sides along x and y, mm.
    #[serde(default)]
    pub size_mm: Option<[f64; 2]>,
    /// Cylinder radius, mm.
    #[serde(default)]
    pub radius_mm: Option<f64>,
    /// Bottom and top planes, mm (all shapes are z-aligned). A slab may be semi-infinite:
    /// `z_min_mm = -inf` or `z_max_mm = inf`; light reaching infinity escapes the scene.
    pub z_min_mm: f64,
    pub z_max_mm: f64,
    /// Binder (host) refractive index: a number, or n(lambda) (`RefractiveIndexConfig`).
    pub refractive_index: super::RefractiveIndexConfig,
    /// Binder absorption coefficient, 1/mm (to heat).
    #[serde(default = "zero_spectrum")]
    pub absorption_per_mm: SpectrumConfig,
    /// A particle suspension in the binder (phosphor grains or any scatterer).
    #[serde(default)]
    pub phosphor: Option<ParticlesConfig>,
    /// Or a scattering (and optionally fluorescent) medium given directly by its
    /// coefficients (the classic benchmark slabs); exclusive with `phosphor`.
    #[serde(default)]
    pub scattering: Option<ScatteringConfig>,
    /// Or a dye dissolved in the host (a luminescent solar concentrator's plate): no
    /// scattering; exclusive with `phosphor` and `scattering`.
    #[serde(default)]
    pub dye: Option<DyeConfig>,
}

/// A fluorescent dye dissolved in the host (docs/model.md, "Dissolved dyes"). Absorption:
/// `absorption_per_mm` (Napierian coefficient of the solution, 1/mm) or the decadic molar
/// absorptivity with the concentration. Emission: an emission spectrum (the same for every
/// excitation, Kasha's rule) or a full yield matrix, scaled by `quantum_yield`. The host's
/// own absorption is the body's `absorption_per_mm`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DyeConfig {
    /// Absorption coefficient of the dye in the solution, 1/mm (Napierian).
    #[serde(default)]
    pub absorption_per_mm: Option<SpectrumConfig>,
    /// Decadic molar absorptivity epsilon, L/(mol cm) (with `concentration_mol_per_l`).
    #[serde(default)]
    pub molar_absorptivity_l_per_mol_cm: Option<SpectrumConfig>,
    /// Dye concentration, mol/L.
    #[serde(default)]
    pub concentration_mol_per_l: Option<f64>,
    /// Relative emission spectrum (power per nm up to scale), whatever the excitation.
    #[serde(default)]
    pub emission: Option<SpectrumConfig>,
    /// Or an excitation-emission matrix (CSV or parametric, as a phosphor's).
    #[serde(default)]
    pub yield_matrix: Option<YieldConfig>,
    /// Photons emitted per photon absorbed, [0, 1].
    #[serde(default = "one")]
    pub quantum_yield: f64,
    /// Keep the emission's short-wavelength tail for excitation at longer wavelengths
    /// (thermally assisted anti-Stokes emission); by default each excitation emits only at
    /// its own and longer wavelengths, renormalised to the quantum yield.
    #[serde(default)]
    pub allow_anti_stokes: bool,
}

/// A medium given by its coefficients rather than by grains: scattering mu_s with a
/// Henyey-Greenstein phase function, plus absorption by a fluorophore that may re-emit.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScatteringConfig {
    /// Scattering coefficient, 1/mm.
    pub mu_s_per_mm: SpectrumConfig,
    /// Henyey-Greenstein asymmetry g.
    pub g: f64,
    /// Absorption by the fluorophore, 1/mm (excites `fluorescence`; heat without it).
    #[serde(default = "zero_spectrum")]
    pub fluorophore_absorption_per_mm: SpectrumConfig,
    #[serde(default)]
    pub fluorescence: Option<FluorescenceConfig>,
}

fn zero_spectrum() -> SpectrumConfig {
    SpectrumConfig::Constant(0.0)
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    Box,
    Cylinder,
    /// Infinite in x and y.
    Slab,
}

/// A grain suspension in the binder. Sizes: `diameter_um` (monodisperse, or the number
/// median of a log-normal with `geometric_std`), or a powder's volume-weighted `d50_um` and
/// `span` (log-normal). Loading: exactly one of `volume_fraction` and `weight_fraction` (the
/// latter with `density_g_per_cm3` and `binder_density_g_per_cm3`). Grain absorption, which
/// drives the phosphor's excitation: at most one of `absorption_per_mm` (the absorption
/// coefficient alpha of the grain material) and `extinction_index` (its imaginary index k);
/// they are the same physics, alpha = 4 pi k / lambda (lambda in vacuum).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesConfig {
    /// Grain diameter, um: monodisperse, or the number-median diameter of a log-normal.
    #[serde(default)]
    pub diameter_um: Option<f64>,
    /// Size distribution of the grains (default: log-normal if geometric_std, d50_um or
    /// span is given, else monodisperse).
    #[serde(default)]
    pub size_distribution: Option<SizeDistributionKind>,
    /// Geometric standard deviation sigma_g of a log-normal (with `diameter_um`).
    #[serde(default)]
    pub geometric_std: Option<f64>,
    /// Volume-weighted median diameter d50 of a powder, um (log-normal, with `span`).
    #[serde(default)]
    pub d50_um: Option<f64>,
    /// (d90 - d10) / d50 of a powder's volume distribution (with `d50_um`).
    #[serde(default)]
    pub span: Option<f64>,
    /// Real refractive index of the grain material.
    pub refractive_index: f64,
    /// Absorption coefficient of the grain material, 1/mm (drives excitation).
    #[serde(default)]
    pub absorption_per_mm: Option<SpectrumConfig>,
    /// Imaginary refractive index k of the grain material (alpha = 4 pi k / lambda).
    #[serde(default)]
    pub extinction_index: Option<SpectrumConfig>,
    /// Volume fraction of grains in the binder, [0, 0.74].
    #[serde(default)]
    pub volume_fraction: Option<f64>,
    /// Weight fraction of grains in the mixture, [0, 1] (needs both densities).
    #[serde(default)]
    pub weight_fraction: Option<f64>,
    /// Density of the grain material, g/cm^3 (YAG: 4.55).
    #[serde(default)]
    pub density_g_per_cm3: Option<f64>,
    /// Density of the binder, g/cm^3 (silicone: about 1.1).
    #[serde(default)]
    pub binder_density_g_per_cm3: Option<f64>,
    /// How the grains' optics are obtained.
    #[serde(default)]
    pub optics: ParticleOptics,
    /// Phase function: "table" (Mie tables per bin; the default with optics = "mie") or
    /// "hg" (Henyey-Greenstein; the only choice with optics = "geometric"; under Mie optics
    /// with Mie's g in each bin, or with the one `g` given).
    #[serde(default)]
    pub phase: Option<PhaseChoice>,
    /// Henyey-Greenstein asymmetry g: required with geometric optics; with Mie optics and
    /// phase = "hg" it replaces Mie's per-bin g by this one value.
    #[serde(default)]
    pub g: Option<f64>,
    #[serde(default)]
    pub fluorescence: Option<FluorescenceConfig>,
}

/// Grain size distributions.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SizeDistributionKind {
    /// All grains of `diameter_um`.
    Monodisperse,
    /// Log-normal: `diameter_um` + `geometric_std`, or `d50_um` + `span`.
    Lognormal,
}

/// Particle optics models.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ParticleOptics {
    /// Large-sphere limit (x >> 1): Q_ext = 2 (extinction paradox), Q_abs from the chord
    /// distribution of a sphere with bulk absorption alpha: Q_abs = 1 - 2(1-(1+k)e^-k)/k^2,
    /// k = 2 alpha a (van de Hulst 1957, sec. 11.22), Q_sca = Q_ext - Q_abs.
    #[default]
    Geometric,
    /// Lorenz-Mie theory per bin (src/mie), averaged over the size distribution.
    Mie,
}

/// Phase-function models of the grains.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PhaseChoice {
    /// Tabulated Mie phase function per bin, sampled by inverse CDF.
    Table,
    /// Henyey-Greenstein (with Mie's per-bin g under Mie optics unless `g` is given).
    Hg,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FluorescenceConfig {
    /// Photons emitted per photon absorbed (scales the yield matrix; 0..=1).
    #[serde(default = "one")]
    pub quantum_yield: f64,
    /// Excitation-emission matrix as CSV (see README), or a parametric generator.
    pub yield_matrix: YieldConfig,
    /// Allow emission at shorter wavelengths than excitation (not physical for phosphors).
    #[serde(default)]
    pub allow_anti_stokes: bool,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(untagged)]
pub enum YieldConfig {
    Csv(String),
    Parametric {
        parametric: ParametricYield,
    },
    /// One emission spectrum for every excitation (a dye's, by Kasha's rule).
    Emission {
        emission: SpectrumConfig,
    },
}

/// Ce:YAG-like excitation-dependent emission: a Gaussian band whose peak moves red with
/// longer excitation (the paper's Fig. 6), truncated to the Stokes side.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParametricYield {
    pub emission_peak_nm: f64,
    pub emission_fwhm_nm: f64,
    pub reference_excitation_nm: f64,
    /// nm of emission-peak shift per nm of excitation shift.
    #[serde(default)]
    pub peak_shift_per_nm: f64,
    /// Relative yield drop per nm of excitation beyond the reference (clamped at 0).
    #[serde(default)]
    pub yield_drop_per_nm: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceConfig {
    pub shape: SurfaceShape,
    /// Centre of the rectangle or disc, mm; the surface lies in z = `position_mm[2]`, facing +z.
    #[serde(default)]
    pub position_mm: [f64; 3],
    #[serde(default)]
    pub size_mm: Option<[f64; 2]>,
    #[serde(default)]
    pub radius_mm: Option<f64>,
    /// Reflectance per wavelength (an opaque reflector); exactly one of `reflectance` and
    /// `bispectral` is given.
    #[serde(default)]
    pub reflectance: Option<SpectrumConfig>,
    #[serde(default)]
    pub reflection: ReflectionKind,
    /// Where coplanar surfaces overlap, the higher priority is hit.
    #[serde(default)]
    pub priority: i32,
    /// A fluorescent surface: its bispectral reflectance (and, for a film, transmittance).
    #[serde(default)]
    pub bispectral: Option<BispectralConfig>,
}

/// The bispectral matrices of a fluorescent surface (docs/model.md, "Fluorescent surfaces").
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BispectralConfig {
    /// CSV of the reflected (`R`) and, for a film, transmitted (`T`) power fractions from
    /// each incident bin to each outgoing bin (relative to the config's directory); exactly
    /// one of `matrix` and `parametric` is given.
    #[serde(default)]
    pub matrix: Option<String>,
    /// The matrices from spectra (docs/model.md, "Parametric fluorescent surfaces").
    #[serde(default)]
    pub parametric: Option<ParametricBispectral>,
    /// Accept power sent to shorter wavelengths (refused by default).
    #[serde(default)]
    pub allow_anti_stokes: bool,
    /// The back side (light arriving travelling +z) of a surface whose sides differ, in the
    /// same form; without it both sides are the front's.
    #[serde(default)]
    pub back: Option<Box<BispectralConfig>>,
}

/// A fluorescent surface by its spectra: the unconverted light reflected (and, for a film,
/// transmitted) in its own wavelength, and a fluorophore absorbing `absorptance` of the
/// incident power and re-emitting `quantum_yield` photons per photon with one `emission`
/// spectrum; the rest of each wavelength is absorbed.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParametricBispectral {
    pub reflectance: SpectrumConfig,
    /// Given: a film; absent: an opaque surface.
    #[serde(default)]
    pub transmittance: Option<SpectrumConfig>,
    pub absorptance: SpectrumConfig,
    /// Emission spectrum, power per nm (any scale).
    pub emission: SpectrumConfig,
    pub quantum_yield: f64,
    /// A film's share of the re-emitted power leaving on the side the light came from
    /// (default 0.5: a thin film emits alike both ways); an opaque surface reflects it all.
    #[serde(default)]
    pub emitted_reflected_fraction: Option<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceShape {
    Rectangle,
    Disc,
    Plane,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ReflectionKind {
    #[default]
    Diffuse,
    Specular,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DetectorConfig {
    pub kind: DetectorKind,
    /// Body and face watched by surface detectors.
    #[serde(default)]
    pub body: Option<String>,
    #[serde(default)]
    pub face: Option<FaceName>,
    /// Map pixels.
    #[serde(default)]
    pub nx: Option<usize>,
    #[serde(default)]
    pub ny: Option<usize>,
    /// Polar-angle bins of escape detectors (0-180 degrees from +z).
    #[serde(default)]
    pub bins: Option<usize>,
    /// escape_hemisphere: which way the escaping light travels.
    #[serde(default)]
    pub hemisphere: Option<Hemisphere>,
    /// far_field: step between vertical (polar) angles, 0-180 degrees from +z (default 5).
    #[serde(default)]
    pub polar_step_deg: Option<f64>,
    /// far_field: step between horizontal (azimuth) angles from +x (default 15; 360: one
    /// rotationally averaged plane).
    #[serde(default)]
    pub azimuth_step_deg: Option<f64>,
    /// far_field: also write NAME.ies (IES LM-63-2019).
    #[serde(default)]
    pub ies: Option<bool>,
    /// far_field: also write NAME.ldt (EULUMDAT).
    #[serde(default)]
    pub ldt: Option<bool>,
    /// heat_map: rings (radial bins) from the axis to `radius_mm`, and depth bins over the
    /// body's height.
    #[serde(default)]
    pub nr: Option<usize>,
    #[serde(default)]
    pub nz: Option<usize>,
    /// heat_map: outer radius of the map, mm (a cylinder: at most, and by default, its
    /// radius; a slab: required, about the z axis).
    #[serde(default)]
    pub radius_mm: Option<f64>,
}

/// The half-space of directions an escape_hemisphere detector collects (as written; the
/// build converts it to the tally's `tally::layout::Hemisphere`).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Hemisphere {
    /// Travelling towards +z (d.z >= 0).
    Up,
    /// Travelling towards -z.
    Down,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DetectorKind {
    /// Spectral map of light leaving a body's top or bottom face.
    SurfaceMap,
    /// Spectrum leaving one face of a body.
    SurfaceSpectrum,
    /// Spectrum of light leaving the scene, by polar angle.
    EscapeAngle,
    /// Spectrum of light leaving the scene into one hemisphere (up or down), its direct
    /// part (never scattered: specular reflection, unscattered transmission) and its
    /// diffuse part separately.
    EscapeHemisphere,
    /// Spectra, power and photon counts leaving each face of a box (+x, -x, +y, -y, top,
    /// bottom), direct and diffuse apart.
    BoxFaces,
    /// Luminous intensity and colour of light leaving the scene, by vertical and horizontal
    /// angle (a goniophotometer at infinity).
    FarField,
    /// Heat deposited in a body's volume (W/mm^3), on an (r, z) grid about its axis,
    /// averaged over azimuth.
    HeatMap,
}

/// A body face as written; the build converts it to `geometry::Face`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum FaceName {
    Top,
    Bottom,
    Side,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ColourConfig {
    /// The surface_map detector whose central zone is judged.
    pub map: String,
    /// Central zone rectangle: centre and size, mm (the paper: the area above the die).
    pub zone_centre_mm: [f64; 2],
    pub zone_size_mm: [f64; 2],
}
