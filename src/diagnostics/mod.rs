//! Where a method is out of its depth: checks of the built scene (before tracing) and of a
//! run's tallies (after), each producing a `Warning` with a code, a message naming the
//! quantity and the threshold, and the safer method where one exists. `fluoray run` prints
//! them on stderr; summary.json lists them under `warnings`. Thresholds are constants here,
//! each with its reason, so that tests can build scenes on either side of them.

pub mod excitation;
pub mod extinction;
pub mod grain_size;
pub mod lines;
pub mod packing;
pub mod trapping;

use crate::scene::Scene;
use crate::tally::RunTally;
use serde::Serialize;

/// One diagnostic: what is wrong, how badly, and what to do instead.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Warning {
    /// Stable machine-readable code, e.g. `dense_packing`.
    pub code: &'static str,
    pub message: String,
    /// The method (or setting) that avoids the problem, where fluoray has one.
    pub safer_method: Option<String>,
}

impl Warning {
    pub fn new(code: &'static str, message: String, safer_method: Option<String>) -> Self {
        Self {
            code,
            message,
            safer_method,
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "warning [{}]: {}", self.code, self.message)?;
        if let Some(s) = &self.safer_method {
            write!(f, "; safer: {s}")?;
        }
        Ok(())
    }
}

/// Checks that need only the scene (its tables and the facts its build recorded).
pub fn scene_warnings(scene: &Scene) -> Vec<Warning> {
    let mut w = packing::check(scene);
    w.extend(lines::check(scene));
    w.extend(extinction::check_scene(scene));
    w.extend(excitation::check(scene));
    w.extend(grain_size::check(scene));
    w
}

/// Checks of a run's tally (cut weight, interactions per photon, reweighting spread).
pub fn run_warnings(scene: &Scene, tally: &RunTally) -> Vec<Warning> {
    let mut w = trapping::check(scene, tally);
    w.extend(extinction::check_run(scene, tally));
    w
}

/// Every warning of a scene and its run.
pub fn all(scene: &Scene, tally: &RunTally) -> Vec<Warning> {
    let mut w = scene_warnings(scene);
    w.extend(run_warnings(scene, tally));
    w
}
