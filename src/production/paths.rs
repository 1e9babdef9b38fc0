//! Where a run's files go in its output directory.

use std::path::{Path, PathBuf};

/// The tally: `<name>.tally`, or `<name>.shard-K-of-N.tally` for shard (K, N).
pub fn tally_path(out: &Path, name: &str, shard: (u64, u64)) -> PathBuf {
    if shard.1 == 1 {
        out.join(format!("{name}.tally"))
    } else {
        out.join(format!("{name}.shard-{}-of-{}.tally", shard.0, shard.1))
    }
}

/// The summary: `summary.json`, or `<name>.shard-K-of-N.summary.json` for a shard (a shard
/// is not the run, so it never takes the run's name).
pub fn summary_path(out: &Path, name: &str, shard: (u64, u64)) -> PathBuf {
    if shard.1 == 1 {
        out.join("summary.json")
    } else {
        out.join(format!(
            "{name}.shard-{}-of-{}.summary.json",
            shard.0, shard.1
        ))
    }
}
