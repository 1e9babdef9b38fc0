//! Progress lines for logs: when stderr is not a terminal (a SLURM job, a pipe) the bar is
//! hidden, so a line with photons done, rate and ETA goes to stderr every few seconds
//! instead. Timing only decides when a line is printed, never what is traced.

use std::time::Instant;

/// Prints `progress: ...` lines at most every `every_s` seconds.
pub struct ProgressLog {
    total: u64,
    done_before: u64,
    enabled: bool,
    every_s: f64,
    started: Instant,
    last: Instant,
}

impl ProgressLog {
    /// A log over a run of `total` photons of which `done_before` were traced before this
    /// process (a resume); silent unless `enabled` and `every_s` is positive and finite.
    pub fn new(total: u64, done_before: u64, enabled: bool, every_s: f64) -> Self {
        let now = Instant::now();
        Self {
            total,
            done_before,
            enabled: enabled && every_s > 0.0 && every_s.is_finite(),
            every_s,
            started: now,
            last: now,
        }
    }

    /// `done` photons of the run are traced: print a line if one is due.
    pub fn update(&mut self, done: u64) {
        if !self.enabled || self.last.elapsed().as_secs_f64() < self.every_s {
            return;
        }
        self.last = Instant::now();
        let elapsed = self.started.elapsed().as_secs_f64();
        eprintln!("{}", line(self.total, self.done_before, done, elapsed));
    }
}

/// `progress: 120000 of 200000 photons (60.0 %), 3.40e4 photons/s, ETA 2 s`
pub fn line(total: u64, done_before: u64, done: u64, elapsed_s: f64) -> String {
    let rate = done.saturating_sub(done_before) as f64 / elapsed_s.max(1e-9);
    let left = total.saturating_sub(done) as f64;
    let eta = if rate > 0.0 {
        eta_text(left / rate)
    } else {
        "unknown".to_string()
    };
    format!(
        "progress: {done} of {total} photons ({:.1} %), {rate:.3e} photons/s, ETA {eta}",
        100.0 * done as f64 / total.max(1) as f64
    )
}

/// `42 s`, `12 min 5 s`, `3 h 20 min`.
fn eta_text(s: f64) -> String {
    let s = s.round() as u64;
    match s {
        0..=59 => format!("{s} s"),
        60..=3599 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {} min", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_gives_share_rate_and_eta() {
        // 100000 photons in 2 s after a resume at 20000: 4e4/s, 80000 left: 2 s
        let l = line(200_000, 20_000, 100_000, 2.0);
        assert_eq!(
            l,
            "progress: 100000 of 200000 photons (50.0 %), 4.000e4 photons/s, ETA 3 s"
        );
        assert_eq!(eta_text(3725.0), "1 h 2 min");
        assert_eq!(eta_text(125.0), "2 min 5 s");
    }
}
