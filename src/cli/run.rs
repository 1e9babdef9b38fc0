//! `fluoray run CONFIG`: flags -> `production::run` -> the account on stderr.

use super::flags::{threads_of, EngineFlag};
use crate::error::Error;
use crate::production::{self, RunRequest};
use crate::scene::Scene;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// Photon packets to trace (overrides run.photons).
    #[arg(long)]
    pub photons: Option<u64>,
    /// Random seed (overrides run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Transport worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Override any scalar by its dotted path, e.g. cap.phosphor.volume_fraction=0.12.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Estimator: polychromatic, monochromatic or hero (overrides run.estimator).
    #[arg(long)]
    pub estimator: Option<String>,
    /// Output directory (default out/<config name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary JSON to stdout as well.
    #[arg(long)]
    pub json: bool,
    /// Engine: the pipelined wavefront (default) or the scalar one-photon reference.
    #[arg(long, value_enum, default_value_t = EngineFlag::Pipeline)]
    pub engine: EngineFlag,
    /// Print the per-stage profile table.
    #[arg(long)]
    pub profile: bool,
    /// Trace shard K of N of the run's batches (K may be `auto`: SLURM_ARRAY_TASK_ID,
    /// JOB_COMPLETION_INDEX or FLUORAY_SHARD_INDEX).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Write a checkpoint tally every SECONDS of tracing.
    #[arg(long, value_name = "SECONDS")]
    pub checkpoint_every: Option<f64>,
    /// Continue from a checkpoint tally of the same run.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Stop when a figure's standard error is reached: xy=1e-4, d=0.005 or flux=0.1%
    /// (repeat for several; all must be met). The photon count is then the cap.
    #[arg(long, value_name = "FIGURE=ERROR")]
    pub until: Vec<String>,
    /// Seconds between progress lines when stderr is not a terminal (a log); 0: none.
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0)]
    pub progress_every: f64,
}

/// Collect `--photons`, `--seed`, `--estimator` as overrides so they are validated like the
/// file's own values.
pub fn overrides(a: &RunArgs) -> Vec<String> {
    use crate::config::overrides::flag_override;
    let mut o = a.set.clone();
    if let Some(p) = a.photons {
        o.push(flag_override("--photons", p));
    }
    if let Some(s) = a.seed {
        o.push(flag_override("--seed", s));
    }
    if let Some(e) = &a.estimator {
        o.push(flag_override("--estimator", e));
    }
    o
}

pub fn run(a: &RunArgs) -> Result<(), Error> {
    let threads = threads_of(a.threads)?;
    let until = crate::report::precision::parse_targets(&a.until)?;
    if !(a.progress_every >= 0.0 && a.progress_every.is_finite()) {
        return Err(Error::input(format!(
            "--progress-every {}: must be a number of seconds, 0 or more",
            a.progress_every
        )));
    }
    let done = production::run(&RunRequest {
        config: a.config.clone(),
        overrides: overrides(a),
        out: a.out.clone(),
        engine: a.engine.into(),
        threads,
        shard: a.shard.clone(),
        checkpoint_every_s: a.checkpoint_every,
        resume: a.resume.clone(),
        progress: true,
        progress_every_s: a.progress_every,
        until,
    })?;
    let summary = &done.summary;
    print_summary(&done.scene, summary);
    if a.profile {
        eprint!("{}", crate::report::profile::table(summary));
    }
    eprintln!(
        "tally digest {}; tally {}; outputs in {}",
        summary.tally_digest,
        done.tally_path.display(),
        done.out.display()
    );
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(summary).map_err(|e| Error::runtime(e.to_string()))?
        );
    }
    Ok(())
}

/// The short account of a run (or of a tally file) on stderr.
pub fn print_summary(scene: &Scene, summary: &crate::report::Summary) {
    let l = &summary.ledger;
    eprintln!(
        "{}: {} photons ({:?}) in {} = {:.3e} photons/s",
        scene.name,
        summary.photons,
        scene.run.estimator,
        timing(summary),
        summary.photons_per_s
    );
    eprintln!(
        "ledger: emitted {:.6e} W = escaped {:.6e} + absorbed {:.6e} + heat {:.6e} + roulette {:.3e} - {:.3e} + lost {:.3e}; imbalance {:.2e}",
        l["emitted_w"], l["escaped_w"], l["absorbed_w"], l["heat_w"], l["roulette_killed_w"], l["roulette_gained_w"], l["lost_w"], l["relative_imbalance"]
    );
    if let Some(c) = &summary.colour.central {
        eprintln!(
            "central zone: xy = ({:.4} +- {:.4}, {:.4} +- {:.4}), d = {:.4} +- {:.4}",
            c.xy[0], c.xy_std_error[0], c.xy[1], c.xy_std_error[1], c.d, c.d_std_error
        );
    }
    if let Some(c) = &summary.colour.total {
        eprintln!(
            "all escaping light: {:.4e} W, {:.4} lm, xy = ({:.4}, {:.4})",
            c.power_w, c.flux_lm, c.xy[0], c.xy[1]
        );
    }
    if let Some(u) = &summary.until {
        eprintln!(
            "until: {} after {} photons ({})",
            if u.met {
                "targets met"
            } else {
                "targets NOT met"
            },
            u.photons,
            crate::production::run::reached_text(&u.reached, &u.targets)
        );
    }
    for (name, l) in &summary.lsc {
        for line in crate::report::lsc::describe(name, l) {
            eprintln!("{line}");
        }
    }
    for (name, f) in &summary.far_field {
        let c = &f.colour_over_angle;
        eprintln!(
            "far field {name}: {:.4} lm from the intensities, peak {:.4} +- {:.4} cd at {} deg / C{}; largest ring Delta u'v' {} (limit {})",
            f.flux_lm,
            f.peak.candela,
            f.peak.candela_std_error,
            f.peak.vertical_deg,
            f.peak.horizontal_deg,
            c.max_delta_u_prime_v_prime.zip(c.max_delta_u_prime_v_prime_std_error).map_or("-".into(), |(d, e)| format!("{d:.4} +- {e:.4}")),
            c.energy_star_limit
        );
    }
    for w in &summary.warnings {
        eprintln!("{w}");
    }
    if !summary.complete {
        let [k, n] = summary.shard;
        let share = if n > 1 {
            format!(
                "of its {} (shard {k} of {n} of a run of {})",
                summary.photons_assigned, summary.photons_total
            )
        } else {
            format!("of {}", summary.photons_total)
        };
        eprintln!(
            "partial: {} {share} photons; figures are scaled to the whole run",
            summary.photons
        );
    }
}

/// "1.20 s on 4 threads", or for a merge "3.10 s (the longest of 4 shards, 2 threads each;
/// 11.80 s of shard wall time in all)".
fn timing(s: &crate::report::Summary) -> String {
    let threads = if s.threads_min == s.threads {
        format!("{}", s.threads)
    } else {
        format!("{} to {}", s.threads_min, s.threads)
    };
    if s.shards <= 1 {
        return format!("{:.2} s on {threads} threads", s.wall_s);
    }
    format!(
        "{:.2} s (the longest of {} shards, {threads} threads each; {:.2} s of shard wall time in all)",
        s.wall_s, s.shards, s.shard_wall_total_s
    )
}
