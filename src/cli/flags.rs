//! Flags shared by several commands, mapped onto library types.

use crate::engine::{default_threads, Engine};
use crate::error::Error;
use std::path::{Path, PathBuf};

/// `--engine`: clap's view of [`Engine`] (the library stays free of clap).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum EngineFlag {
    /// Emission, transport workers and detection as a pipeline over SoA batches.
    Pipeline,
    /// One photon at a time through the same physics, one loop per thread.
    Scalar,
}

impl From<EngineFlag> for Engine {
    fn from(f: EngineFlag) -> Engine {
        match f {
            EngineFlag::Pipeline => Engine::Pipeline,
            EngineFlag::Scalar => Engine::Scalar,
        }
    }
}

/// `--threads`: at least one; all cores when absent.
pub fn threads_of(t: Option<usize>) -> Result<usize, Error> {
    match t {
        Some(0) => Err(Error::input("--threads 0: need at least one thread")),
        Some(t) => Ok(t),
        None => Ok(default_threads()),
    }
}

/// The bundled scene of commands whose CONFIG is optional, relative to the source tree.
pub const BUNDLED_LED: &str = "configs/led_white.toml";

/// The CONFIG argument, or the bundled LED: under the source tree this binary was built from
/// (if it is still there), else under the current directory, so that the command works from
/// any directory of a checkout and from the repository root of a copied tree.
pub fn config_or_bundled(given: Option<&Path>) -> Result<PathBuf, Error> {
    if let Some(p) = given {
        return Ok(p.to_path_buf());
    }
    let roots = [
        PathBuf::from(env!("CARGO_MANIFEST_DIR")),
        std::env::current_dir().unwrap_or_default(),
    ];
    bundled_under(&roots, BUNDLED_LED).ok_or_else(|| {
        Error::input(format!(
            "CONFIG: no scene file given, and the default {BUNDLED_LED} is neither under the \
             source tree {} nor under the current directory: name the scene file",
            roots[0].display()
        ))
    })
}

/// `rel` under the first of `roots` that has it.
pub fn bundled_under(roots: &[PathBuf], rel: &str) -> Option<PathBuf> {
    roots.iter().map(|r| r.join(rel)).find(|p| p.is_file())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_config_is_found_under_the_first_root_that_has_it() {
        let empty = tempfile::tempdir().unwrap();
        let tree = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let found = bundled_under(&[empty.path().to_path_buf(), tree.clone()], BUNDLED_LED);
        assert_eq!(found, Some(tree.join(BUNDLED_LED)));
        assert_eq!(
            bundled_under(&[empty.path().to_path_buf()], BUNDLED_LED),
            None
        );
        let given = Path::new("elsewhere.toml");
        assert_eq!(config_or_bundled(Some(given)).unwrap(), given);
    }
}
