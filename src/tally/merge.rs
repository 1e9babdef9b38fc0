//! Merging tally files of one run (shards, checkpoints). Every header must agree on the
//! run's identity (`TallyHeader::incompatibility`: scene, config, grid, layout, seed, photon
//! count, batch and block size, estimator, bounce limit, roulette, engine); a shard given twice or
//! overlapping batches are refused; missing batches are reported. The sum is exact (fixed
//! point), so merging in any order gives the same contents as a single run's tally.

use super::file::TallyFile;
use crate::error::Error;
use std::path::{Path, PathBuf};

/// Tally files added into one.
pub struct Merged {
    /// The sum, with a header for the whole run (shard 0 of 1, every batch assigned).
    pub file: TallyFile,
    /// Batch ranges `(first, end)` of the run that no input held.
    pub missing: Vec<(u64, u64)>,
}

/// Read and add `inputs` in memory; every refusal names the offending file.
pub fn merge(inputs: &[PathBuf]) -> Result<Merged, Error> {
    let mut merged: Option<TallyFile> = None;
    let mut seen: Vec<(PathBuf, u64, u64)> = Vec::new();
    for p in inputs {
        let f = TallyFile::read(p)?;
        let h = &f.header;
        if let Some((q, _, _)) = seen
            .iter()
            .find(|(_, i, n)| *i == h.shard_index && *n == h.shard_count && h.shard_count > 1)
        {
            return Err(Error::input(format!(
                "{}: shard {} of {} is given twice (also {})",
                p.display(),
                h.shard_index,
                h.shard_count,
                q.display()
            )));
        }
        seen.push((p.clone(), h.shard_index, h.shard_count));
        match &mut merged {
            None => merged = Some(f),
            Some(m) => add(m, f, p, &inputs[0])?,
        }
    }
    let mut m = merged.ok_or_else(|| Error::input("merge: no input tallies"))?;
    // batches of the run, as the engines count them (`pipeline::driver::batch_count`)
    let total = m.header.photons_total.div_ceil(m.header.batch_size as u64);
    m.header.shard_index = 0;
    m.header.shard_count = 1;
    m.header.assigned_batches = (0, total);
    let missing = gaps(&m.tally.batch_ranges, total);
    Ok(Merged { file: m, missing })
}

/// Add `f` (read from `p`) into `m` (first read from `first`).
fn add(m: &mut TallyFile, f: TallyFile, p: &Path, first: &Path) -> Result<(), Error> {
    let h = &f.header;
    if let Some(why) = h.incompatibility(&m.header) {
        return Err(Error::input(format!(
            "{}: cannot merge with {}: it is of {why}",
            p.display(),
            first.display()
        )));
    }
    m.tally.merge(&f.tally).map_err(|e| {
        Error::input(format!(
            "{}: cannot merge: {e} (a shard given twice?)",
            p.display()
        ))
    })?;
    m.header.photons_traced += h.photons_traced;
    // the parts may have run at once: the longest is the elapsed time, the parts keep each
    m.header.wall_s = m.header.wall_s.max(h.wall_s);
    m.header.parts.extend(f.header.parts.iter().cloned());
    Ok(())
}

/// Refuse an output that is one of the inputs (the same file by canonical path, or by
/// device and inode through another hard link): the merge would replace what it reads.
pub fn check_output(inputs: &[PathBuf], output: &Path) -> Result<(), Error> {
    let Ok(out) = std::fs::canonicalize(output) else {
        return Ok(()); // no such file yet: not an input, which must exist
    };
    for p in inputs {
        let same = std::fs::canonicalize(p).is_ok_and(|c| c == out) || same_inode(p, output);
        if same {
            return Err(Error::input(format!(
                "merge: the output {} is the input {}; write the merge to a new file",
                output.display(),
                p.display()
            )));
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_inode(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => (x.dev(), x.ino()) == (y.dev(), y.ino()),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_inode(_: &Path, _: &Path) -> bool {
    false
}

/// The ranges of `0..total` not covered by sorted, disjoint `ranges`.
fn gaps(ranges: &[(u64, u64)], total: u64) -> Vec<(u64, u64)> {
    let mut missing = Vec::new();
    let mut at = 0;
    for r in ranges {
        if r.0 > at {
            missing.push((at, r.0));
        }
        at = r.1;
    }
    if at < total {
        missing.push((at, total));
    }
    missing
}

#[cfg(test)]
mod tests {
    use super::gaps;

    #[test]
    fn gaps_between_and_after() {
        assert_eq!(gaps(&[(0, 3), (5, 7)], 10), vec![(3, 5), (7, 10)]);
        assert_eq!(gaps(&[(2, 10)], 10), vec![(0, 2)]);
        assert!(gaps(&[(0, 10)], 10).is_empty());
    }
}
