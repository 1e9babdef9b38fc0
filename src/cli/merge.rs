//! `fluoray merge A.tally B.tally ... -o OUT.tally`: add shard tallies of one run. Every
//! header must agree (scene, grid, layout, seed, photon count, batch size, estimator,
//! engine); a shard given twice or overlapping batches are refused; missing batches are
//! reported. The sum is exact (fixed point), so merging in any order gives the same file
//! contents as a single run's tally. OUT is written atomically or not at all.

use crate::error::Error;
use crate::pipeline::driver::batch_count;
use crate::tally::file::TallyFile;
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct MergeArgs {
    /// Tally files to merge (shards or checkpoints of one run).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// The merged tally.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Merge tallies in memory; errors name the offending file.
pub fn merge_files(inputs: &[PathBuf]) -> Result<(TallyFile, Vec<(u64, u64)>), Error> {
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
            Some(m) => {
                if let Some(why) = m.header.incompatibility(h) {
                    return Err(Error::input(format!(
                        "{}: cannot merge with {}: it is of {why}",
                        p.display(),
                        inputs[0].display()
                    )));
                }
                m.tally.merge(&f.tally).map_err(|e| {
                    Error::input(format!(
                        "{}: cannot merge: {e} (a shard given twice?)",
                        p.display()
                    ))
                })?;
                m.header.photons_traced += h.photons_traced;
                m.header.wall_s += h.wall_s;
            }
        }
    }
    let mut m = merged.ok_or_else(|| Error::input("merge: no input tallies"))?;
    let total = batch_count(m.header.photons_total, m.header.batch_size);
    m.header.shard_index = 0;
    m.header.shard_count = 1;
    m.header.assigned_batches = (0, total);
    let mut missing = Vec::new();
    let mut at = 0;
    for r in &m.tally.batch_ranges {
        if r.0 > at {
            missing.push((at, r.0));
        }
        at = r.1;
    }
    if at < total {
        missing.push((at, total));
    }
    Ok((m, missing))
}

pub fn merge(a: &MergeArgs) -> Result<(), Error> {
    let t0 = Instant::now();
    let (m, missing) = merge_files(&a.inputs)?;
    m.write(&a.output)?;
    let size = std::fs::metadata(&a.output).map(|x| x.len()).unwrap_or(0);
    eprintln!(
        "merged {} tallies: {} of {} photons, {} bytes, in {:.3} s; tally digest {} -> {}",
        a.inputs.len(),
        m.tally.photons,
        m.header.photons_total,
        size,
        t0.elapsed().as_secs_f64(),
        crate::tally::tally_digest(&m.tally),
        a.output.display()
    );
    if !missing.is_empty() {
        let bs = m.header.batch_size as u64;
        let list: Vec<String> = missing
            .iter()
            .map(|(x, y)| {
                format!(
                    "batches {x}..{y} (photons {}..{})",
                    x * bs,
                    (y * bs).min(m.header.photons_total)
                )
            })
            .collect();
        eprintln!(
            "warning: the merged tally is incomplete; missing {}",
            list.join(", ")
        );
    }
    Ok(())
}
