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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_whole_run_and_a_shard_never_share_a_file() {
        let out = Path::new("o");
        assert_eq!(tally_path(out, "led", (0, 1)), out.join("led.tally"));
        assert_eq!(summary_path(out, "led", (0, 1)), out.join("summary.json"));
        assert_eq!(
            tally_path(out, "led", (2, 4)),
            out.join("led.shard-2-of-4.tally")
        );
        assert_eq!(
            summary_path(out, "led", (2, 4)),
            out.join("led.shard-2-of-4.summary.json")
        );
    }
}
