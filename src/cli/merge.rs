//! `fluoray merge A.tally B.tally ... -o OUT.tally`: flags -> `tally::merge::merge` -> the
//! merged file (written atomically or not at all) and its account on stderr.

use crate::error::Error;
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

pub fn merge(a: &MergeArgs) -> Result<(), Error> {
    let t0 = Instant::now();
    crate::tally::merge::check_output(&a.inputs, &a.output)?;
    let merged = crate::tally::merge::merge(&a.inputs)?;
    let m = &merged.file;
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
    if !merged.missing.is_empty() {
        let bs = m.header.batch_size as u64;
        let list: Vec<String> = merged
            .missing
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
