//! Shards (`--shard K/N`): which share of a run's batches this process traces. K may be `auto`, read
//! from the scheduler's index variable (SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX for
//! Kubernetes indexed jobs, or FLUORAY_SHARD_INDEX).

use crate::error::Error;

/// Index variables, in the order they are tried.
pub const INDEX_VARS: [&str; 3] = [
    "SLURM_ARRAY_TASK_ID",
    "JOB_COMPLETION_INDEX",
    "FLUORAY_SHARD_INDEX",
];

/// Parse `K/N` (or `auto/N` with `env` looking up variables) into (K, N).
pub fn parse_shard(spec: &str, env: impl Fn(&str) -> Option<String>) -> Result<(u64, u64), Error> {
    let bad = |why: &str| Error::input(format!("--shard {spec}: {why}"));
    let (k, n) = spec
        .split_once('/')
        .ok_or_else(|| bad("expected K/N, e.g. 2/8 or auto/8"))?;
    let n: u64 = n
        .trim()
        .parse()
        .map_err(|_| bad("N must be a positive integer"))?;
    if n == 0 {
        return Err(bad("N must be at least 1"));
    }
    let k: u64 = if k.trim() == "auto" {
        let (var, v) = INDEX_VARS
            .iter()
            .find_map(|v| env(v).map(|x| (*v, x)))
            .ok_or_else(|| {
                bad(&format!(
                    "auto needs one of {} in the environment",
                    INDEX_VARS.join(", ")
                ))
            })?;
        v.trim()
            .parse()
            .map_err(|_| bad(&format!("{var} = '{v}' is not an index")))?
    } else {
        k.trim()
            .parse()
            .map_err(|_| bad("K must be a non-negative integer or auto"))?
    };
    if k >= n {
        return Err(bad(&format!(
            "shard index {k} must be below the count {n} (indices start at 0)"
        )));
    }
    Ok((k, n))
}

/// The batches of shard K of N among `batches`: contiguous, as even as integers allow.
pub fn shard_batches(k: u64, n: u64, batches: u64) -> (u64, u64) {
    let at = |i: u64| ((i as u128 * batches as u128) / n as u128) as u64;
    (at(k), at(k + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_covers() {
        assert_eq!(parse_shard("2/4", |_| None).unwrap(), (2, 4));
        assert_eq!(
            parse_shard("auto/4", |v| (v == "JOB_COMPLETION_INDEX")
                .then(|| "3".into()))
            .unwrap(),
            (3, 4)
        );
        assert!(parse_shard("4/4", |_| None).is_err());
        assert!(parse_shard("auto/4", |_| None).is_err());
        assert!(parse_shard("x", |_| None).is_err());
        let mut next = 0;
        for k in 0..7 {
            let (a, b) = shard_batches(k, 7, 100);
            assert_eq!(a, next);
            next = b;
        }
        assert_eq!(next, 100);
    }
}
