//! Continuing a run from a checkpoint tally.

use crate::error::Error;
use crate::tally::file::{TallyFile, TallyHeader};
use std::path::Path;

/// The batch where a resumed run continues, after checking that the checkpoint at `path`
/// belongs to the run `expect` describes (same scene, seed, engine, shard...).
pub fn resume_point(file: &TallyFile, expect: &TallyHeader, path: &Path) -> Result<u64, Error> {
    let h = &file.header;
    if let Some(why) = h.incompatibility(expect) {
        return Err(Error::input(format!(
            "{}: cannot resume: the checkpoint is of {why}",
            path.display()
        )));
    }
    if (h.shard_index, h.shard_count, h.assigned_batches)
        != (
            expect.shard_index,
            expect.shard_count,
            expect.assigned_batches,
        )
    {
        return Err(Error::input(format!(
            "{}: cannot resume: the checkpoint is shard {} of {}, this run is shard {} of {}",
            path.display(),
            h.shard_index,
            h.shard_count,
            expect.shard_index,
            expect.shard_count
        )));
    }
    match file.tally.batch_ranges.as_slice() {
        [] => Ok(expect.assigned_batches.0),
        [(a, b)] if *a == expect.assigned_batches.0 => Ok(*b),
        _ => Err(Error::input(format!(
            "{}: cannot resume: its batches are not a prefix of the run",
            path.display()
        ))),
    }
}
