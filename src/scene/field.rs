//! Field checks of the scene build: a refusal names the dotted config field and the reason.
//! A leaf module: it imports nothing of `scene`, so every build room can use it.

use glam::DVec3;

/// Densest packing of equal spheres (Kepler; Hales 2005): no suspension can exceed it.
pub const MAX_VOLUME_FRACTION: f64 = 0.74;

/// Why a config field was refused. An empty `field` is a scene-wide refusal.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldError {
    /// Dotted path of the field, e.g. `body.cap.size_mm`.
    pub field: String,
    pub message: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }

    /// A closure that turns a bare error message into a refusal of `field`.
    pub fn at(field: impl Into<String>) -> impl FnOnce(String) -> Self {
        let field = field.into();
        move |message| Self { field, message }
    }
}

/// Refuse `field` with `message`.
pub fn fail<T>(field: impl Into<String>, message: impl Into<String>) -> Result<T, FieldError> {
    Err(FieldError::new(field, message))
}

/// `v` if it is finite and positive.
pub fn positive(field: &str, v: f64) -> Result<f64, FieldError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        fail(field, format!("= {v}: must be a positive length or value"))
    }
}

/// Refuse `v` above `max` (in `unit`): the bound where the tallies' squared sums
/// would overflow, far above any physical scene.
pub fn at_most(field: &str, v: f64, max: f64, unit: &str) -> Result<(), FieldError> {
    if v > max {
        return fail(
            field,
            format!("= {v:e}: at most {max:e} {unit} (the tallies' squared sums would overflow)"),
        );
    }
    Ok(())
}

/// A position or direction whose components are all finite.
pub fn finite3(field: &str, v: [f64; 3]) -> Result<DVec3, FieldError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(DVec3::from_array(v))
    } else {
        fail(field, format!("= {v:?}: must be finite"))
    }
}

/// A 2-vector (a centre or position) whose components are all finite.
pub fn finite2(field: &str, v: [f64; 2]) -> Result<[f64; 2], FieldError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        fail(field, format!("= {v:?}: must be finite"))
    }
}

/// A 2-vector of sizes whose components are all finite and positive (NaN fails: the check
/// is per component, not of their minimum, which `f64::min` would take past a NaN).
pub fn positive2(field: &str, v: [f64; 2]) -> Result<[f64; 2], FieldError> {
    if v.iter().all(|x| x.is_finite() && *x > 0.0) {
        Ok(v)
    } else {
        fail(
            field,
            format!("= {v:?}: each side must be a positive, finite length"),
        )
    }
}

/// A refractive index (finite, at least 1).
pub fn refractive_index(field: &str, n: f64) -> Result<f64, FieldError> {
    if n.is_finite() && n >= 1.0 {
        Ok(n)
    } else {
        fail(field, format!("= {n}: a refractive index must be >= 1"))
    }
}

/// The value of an optional field that this case requires.
pub fn required<T>(field: &str, v: Option<T>, message: &str) -> Result<T, FieldError> {
    v.ok_or_else(|| FieldError::new(field, message))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_refuse_with_the_field() {
        assert_eq!(positive("a", 2.0), Ok(2.0));
        let e = positive("a.b", 0.0).unwrap_err();
        assert_eq!(e.field, "a.b");
        assert_eq!(e.message, "= 0: must be a positive length or value");
        assert!(positive("a", f64::INFINITY).is_err());
        assert!(finite3("p", [0.0, f64::NAN, 1.0]).is_err());
        assert_eq!(finite2("c", [1.0, -2.0]), Ok([1.0, -2.0]));
        assert!(finite2("c", [f64::INFINITY, 0.0]).is_err());
        assert_eq!(positive2("s", [1.0, 2.0]), Ok([1.0, 2.0]));
        for bad in [
            [f64::NAN, 1.0],
            [1.0, f64::NAN],
            [f64::INFINITY, 1.0],
            [1.0, 0.0],
        ] {
            let e = positive2("s.size_mm", bad).unwrap_err();
            assert_eq!(e.field, "s.size_mm", "{bad:?}");
        }
        assert_eq!(refractive_index("n", 1.0), Ok(1.0));
        assert_eq!(
            refractive_index("n", 0.9).unwrap_err().message,
            "= 0.9: a refractive index must be >= 1"
        );
        assert_eq!(required("f", Some(3), "m"), Ok(3));
        assert_eq!(required::<i32>("f", None, "m"), fail("f", "m"));
    }
}
