//! `kind = "heat_map"` detectors: the (r, z) voxel grid of heat deposited in a body
//! (docs/model.md, "Heat deposition"), checked against the body it names.

use super::detectors::{body_of, refuse_set_fields, surface_fields};
use crate::config::{DetectorConfig, DetectorKind};
use crate::geometry::Shape;
use crate::scene::field::{fail, FieldError};
use crate::scene::Body;
use crate::tally::{DetectorSpec, HeatGrid};

/// Most rings and layers of a heat map.
const MAX_STEPS: usize = 1024;

/// A heat map on a cylinder (rings about its axis, out to its radius or `radius_mm`) or a
/// slab (rings about the z axis out to `radius_mm`, required), over the body's height. A
/// box is refused: its corners would cut the outer rings, so a ring's volume would not be
/// its annulus.
pub fn heat_map(p: &str, d: &DetectorConfig, bodies: &[Body]) -> Result<DetectorSpec, FieldError> {
    refuse_set_fields(
        p,
        &surface_fields(d),
        "does not apply to a heat_map detector (it maps a body's volume: nr, nz, radius_mm)",
    )?;
    let (bi, b) = body_of(p, d, bodies)?;
    let rf = format!("{p}.radius_mm");
    let (axis_mm, r_body, z0, z1) = match b.shape {
        Shape::Cylinder {
            cx,
            cy,
            radius,
            z0,
            z1,
        } => ([cx, cy], Some(radius), z0, z1),
        Shape::Slab { z0, z1 } => ([0.0, 0.0], None, z0, z1),
        Shape::Box { .. } => {
            return fail(
                format!("{p}.body"),
                format!(
                "= '{}': a heat map's rings need a cylinder or a slab (a box's corners cut them)",
                b.name
            ),
            )
        }
    };
    if !(z0.is_finite() && z1.is_finite()) {
        return fail(
            format!("{p}.body"),
            format!(
                "= '{}': a semi-infinite slab has no finite depth to map",
                b.name
            ),
        );
    }
    let r_max_mm = match (d.radius_mm, r_body) {
        (Some(r), Some(rb)) if !(r > 0.0 && r <= rb) => {
            return fail(
                rf,
                format!("= {r}: must be in (0, {rb}] (the cylinder's radius)"),
            );
        }
        (Some(r), None) if !(r > 0.0 && r.is_finite()) => {
            return fail(rf, format!("= {r}: must be a positive number of mm"));
        }
        (Some(r), _) => r,
        (None, Some(rb)) => rb,
        (None, None) => return fail(rf, "a heat map on a slab needs its outer radius (mm)"),
    };
    let nr = steps(format!("{p}.nr"), d.nr.unwrap_or(40))?;
    let nz = steps(format!("{p}.nz"), d.nz.unwrap_or(20))?;
    Ok(DetectorSpec::HeatMap {
        body: bi,
        grid: HeatGrid {
            nr,
            nz,
            axis_mm,
            r_max_mm,
            z0_mm: z0,
            z1_mm: z1,
        },
    })
}

fn steps(field: String, n: usize) -> Result<usize, FieldError> {
    if !(1..=MAX_STEPS).contains(&n) {
        return fail(field, format!("= {n}: must be in 1..={MAX_STEPS}"));
    }
    Ok(n)
}

/// Refuse the heat_map fields on other kinds, where they would be silently ignored.
pub fn heat_map_fields_only_there(p: &str, d: &DetectorConfig) -> Result<(), FieldError> {
    if d.kind == DetectorKind::HeatMap {
        return Ok(());
    }
    let fields = [
        ("nr", d.nr.is_some()),
        ("nz", d.nz.is_some()),
        ("radius_mm", d.radius_mm.is_some()),
    ];
    refuse_set_fields(p, &fields, "applies to heat_map detectors only")
}

#[cfg(test)]
mod tests {
    use crate::scene::test_support::scene_from_toml;
    use crate::tally::DetectorSpec;

    const SCENE: &str = r#"
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 8
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = { gaussian = { peak_nm = 450.0, fwhm_nm = 20.0 } }
[body.cap]
shape = "cylinder"
centre_mm = [0.5, -0.5]
radius_mm = 1.25
z_min_mm = 0.0
z_max_mm = 0.25
refractive_index = 1.5
absorption_per_mm = 1.0
[detector.heat]
kind = "heat_map"
body = "cap"
nr = 10
nz = 3
"#;

    #[test]
    fn a_cylinder_maps_about_its_axis_out_to_its_radius() {
        let scene = scene_from_toml(SCENE);
        let (_, d) = scene.layout.detector("heat").unwrap();
        let DetectorSpec::HeatMap { body, grid } = d.spec else {
            panic!("{:?}", d.spec)
        };
        assert_eq!((body, grid.nr, grid.nz), (0, 10, 3));
        assert_eq!((grid.axis_mm, grid.r_max_mm), ([0.5, -0.5], 1.25));
        assert_eq!((grid.z0_mm, grid.z1_mm), (0.0, 0.25));
        // 31 cells in blocks of 8 bins; no figure of its own
        assert_eq!(d.blocks, 4);
        assert!(scene.layout.records_heat);
        assert!(scene.figures.index("heat").is_none());
    }

    #[test]
    fn bad_heat_maps_are_refused_naming_the_field() {
        let cases = [
            ("nr = 10", "nr = 0", "detector.heat.nr"),
            (
                "nz = 3",
                "nz = 3\nradius_mm = 2.0",
                "detector.heat.radius_mm",
            ),
            ("nz = 3", "nz = 3\nface = \"top\"", "detector.heat.face"),
            (
                "shape = \"cylinder\"",
                "shape = \"box\"\nsize_mm = [1.0, 1.0]",
                "detector.heat.body",
            ),
        ];
        for (from, to, field) in cases {
            let text = SCENE.replace(from, to);
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("s.toml");
            std::fs::write(&path, text).unwrap();
            let err = crate::scene::load(&path, &[])
                .err()
                .expect("refused")
                .to_string();
            assert!(err.contains(field), "{field}: {err}");
        }
    }
}
