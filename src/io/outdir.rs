//! Claiming an output directory before any work: create it, prove it writable (a probe file
//! created and removed), and lock the outputs about to be written there, so that a bad
//! `--out` is refused before tracing and two runs never write the same files at once.
//!
//! The lock is an exclusive advisory lock (`File::try_lock`, flock on Unix) on a lock file
//! named after the outputs it guards (`.summary.json.lock` for a whole run or report,
//! `.<name>.shard-K-of-N.summary.json.lock` for a shard, so the shards of one run may share
//! a directory). The lock file stays: removing it would let a waiting run lock a file that
//! is no longer the one others open. The lock ends with the process.

use crate::error::Error;
use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

/// An output directory claimed by this process until dropped.
#[derive(Debug)]
pub struct OutputLock {
    _file: File,
    pub path: PathBuf,
}

/// Create `out` if needed, check that files can be written in it, and lock the outputs
/// whose main file is named `guarded` (e.g. `summary.json`). Every failure is the user's
/// input (exit 2) naming the directory.
pub fn claim(out: &Path, guarded: &str) -> Result<OutputLock, Error> {
    let bad = |why: String| Error::input(format!("--out {}: {why}", out.display()));
    std::fs::create_dir_all(out).map_err(|e| bad(format!("cannot create the directory: {e}")))?;
    let probe = out.join(format!(".fluoray-probe.{}", std::process::id()));
    File::create(&probe)
        .and_then(|f| f.sync_all())
        .map_err(|e| bad(format!("cannot write files in the directory: {e}")))?;
    std::fs::remove_file(&probe)
        .map_err(|e| bad(format!("cannot remove files in the directory: {e}")))?;
    let path = out.join(format!(".{guarded}.lock"));
    let file = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| {
            bad(format!(
                "cannot create the lock file {}: {e}",
                path.display()
            ))
        })?;
    match file.try_lock() {
        Ok(()) => Ok(OutputLock { _file: file, path }),
        Err(TryLockError::WouldBlock) => Err(bad(format!(
            "another fluoray run holds this directory's lock ({}) and is writing {guarded} \
             there; wait for it, or choose another --out",
            path.display()
        ))),
        Err(TryLockError::Error(e)) => Err(bad(format!("cannot lock {}: {e}", path.display()))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_claim_of_the_same_outputs_is_refused_and_others_are_not() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("o");
        let first = claim(&out, "summary.json").unwrap();
        let e = claim(&out, "summary.json").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("another fluoray run"), "{e}");
        assert!(e.to_string().contains(&out.display().to_string()), "{e}");
        let shard = claim(&out, "s.shard-0-of-2.summary.json").unwrap();
        drop(first);
        claim(&out, "summary.json").unwrap();
        drop(shard);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn an_unwritable_directory_is_refused_as_bad_input() {
        let e = claim(Path::new("/proc/self"), "summary.json").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("/proc/self"), "{e}");
    }
}
