//! CPU time of the whole process (every thread, user and system), for `fluoray bench`: wall
//! time alone flatters an engine that runs work on an extra thread (the scalar engine's
//! collector), and a shared machine's load shows in wall time more than in CPU time.

/// Seconds of CPU the process has used so far, all threads together.
pub fn process_cpu_s() -> f64 {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: getrusage fills the struct it is given and only reads RUSAGE_SELF's counters
    let ok = unsafe { libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr()) } == 0;
    if !ok {
        return f64::NAN;
    }
    // SAFETY: a zero return means the struct was written
    let u = unsafe { usage.assume_init() };
    let secs = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    secs(u.ru_utime) + secs(u.ru_stime)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn work_shows_as_cpu_time() {
        // spins of a few million operations take CPU time (the counter ticks in at most
        // 10 ms on Linux; a thousand spins are seconds), and it never goes back
        let before = process_cpu_s();
        let mut x = 1u64;
        let mut spent = 0.0;
        for _ in 0..1000 {
            if spent > 0.0 {
                break;
            }
            for i in 0..5_000_000u64 {
                x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(i));
            }
            spent = process_cpu_s() - before;
        }
        assert!(spent > 0.0 && spent.is_finite(), "{spent}");
    }
}
