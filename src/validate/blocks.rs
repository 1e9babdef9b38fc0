//! Enough statistical blocks for a standard error. Tallies block photons by index
//! (`tally::moments::block_photons`), and every standard error a check judges is estimated
//! from the spread of the B blocks, so z is Student-t with B - 1 degrees of freedom, not
//! normal. With one block there is no error at all (NaN); with a handful the |z| <= 4 rule
//! and the chi-square of a spectrum fail far more often than their stated false-alarm rate
//! (4 blocks: P(|t_3| > 4) = 0.028 against 6.3e-5 for a normal z). At 32 blocks
//! P(|t_31| > 4) = 3.7e-4 and the error estimate is good to 1 / sqrt(2 (B - 1)) = 13 %,
//! which the suite's checks tolerate; fewer is refused before anything is traced.

use crate::config::RunConfig;
use crate::error::Error;
use crate::tally::moments::block_photons;

/// Fewest statistical blocks a validation case may trace.
pub const MIN_BLOCKS: u64 = 32;

/// Fewest photons that give `MIN_BLOCKS` full blocks at `batch_size`.
pub fn min_photons(batch_size: u32) -> u64 {
    MIN_BLOCKS * block_photons(batch_size.max(1))
}

/// Refuse a case whose run would have fewer than `MIN_BLOCKS` blocks. `from_flag`: the photon
/// count came from `--photons` (else from the file's `run.photons`).
pub fn check(file: &str, run: &RunConfig, from_flag: bool) -> Result<(), Error> {
    if run.batch_size == 0 {
        return Err(Error::input(format!(
            "{file}: run.batch_size: a batch holds at least one photon"
        )));
    }
    let k = block_photons(run.batch_size);
    let need = min_photons(run.batch_size);
    if run.photons >= need {
        return Ok(());
    }
    let blocks = run.photons.div_ceil(k);
    let what = if from_flag {
        format!("--photons {}", run.photons)
    } else {
        format!("{file}: run.photons = {}", run.photons)
    };
    Err(Error::input(format!(
        "{what}: too few photons for a standard error in {file}: its tallies block photons \
         {k} at a time (run.batch_size = {}), so {} photons make {blocks} statistical \
         block(s), and an error estimate needs at least {MIN_BLOCKS}: use --photons {need} \
         or more",
        run.batch_size, run.photons
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(photons: u64, batch_size: u32) -> RunConfig {
        RunConfig {
            photons,
            batch_size,
            ..RunConfig::default()
        }
    }

    #[test]
    fn the_minimum_is_32_blocks_of_the_batch_block_size() {
        assert_eq!(min_photons(1024), 32 * 256);
        assert_eq!(min_photons(4096), 32 * 256);
        // 96 = 32 x 3: blocks of 32 photons
        assert_eq!(min_photons(96), 32 * 32);
        assert!(check("c.toml", &run(8192, 1024), true).is_ok());
        assert!(check("c.toml", &run(1024, 96), true).is_ok());
    }

    #[test]
    fn too_few_blocks_are_refused_naming_the_flag_and_the_minimum() {
        let e = check("c.toml", &run(1000, 4096), true).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let m = e.to_string();
        for n in ["--photons 1000", "c.toml", "4 statistical", "32", "8192"] {
            assert!(m.contains(n), "'{n}' not in: {m}");
        }
        let e = check("c.toml", &run(8191, 1024), false).unwrap_err();
        assert!(e.to_string().contains("c.toml: run.photons = 8191"), "{e}");
    }
}
