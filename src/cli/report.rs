//! `fluoray report FILE.tally --out DIR`: flags -> `report::from_tally::report_tally` (the
//! outputs of `run` from any tally file) -> the account on stderr.

use crate::error::Error;
use crate::report::from_tally::report_tally;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct ReportArgs {
    /// A tally file.
    pub tally: PathBuf,
    /// Output directory (default out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn report(a: &ReportArgs) -> Result<(), Error> {
    let r = report_tally(&a.tally, a.out.as_deref())?;
    super::run::print_summary(&r.scene, &r.summary);
    eprintln!(
        "tally digest {}; outputs in {}",
        r.summary.tally_digest,
        r.out.display()
    );
    Ok(())
}
