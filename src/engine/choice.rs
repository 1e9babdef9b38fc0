//! Which engine traces the photons: the pipelined wavefront or the scalar reference. Both run
//! the same physics and give tallies that agree within their standard errors.

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// Which engine traces the photons.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// Emission, transport workers and detection as a pipeline over SoA batches.
    #[default]
    Pipeline,
    /// One photon at a time through the same physics, one loop per thread.
    Scalar,
}

impl Engine {
    /// Every engine, in the order benches and tables list them.
    pub const ALL: [Engine; 2] = [Engine::Pipeline, Engine::Scalar];

    /// The name tally headers and summaries use.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Pipeline => "pipeline",
            Engine::Scalar => "scalar",
        }
    }
}

impl std::fmt::Display for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Engine {
    type Err = Error;

    /// `pipeline` or `scalar`.
    fn from_str(s: &str) -> Result<Self, Error> {
        Engine::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| Error::input(format!("engine '{s}': expected pipeline or scalar")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for e in Engine::ALL {
            assert_eq!(e.name().parse::<Engine>().unwrap(), e);
            assert_eq!(serde_json::to_string(&e).unwrap(), format!("\"{e}\""));
        }
        assert!("gpu".parse::<Engine>().is_err());
    }
}
