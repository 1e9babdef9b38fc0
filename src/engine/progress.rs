//! A photon progress bar on stderr, shown only when stderr is a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A bar over `photons` packets with rate and ETA; hidden unless `show` and stderr is a
/// terminal (so logs and pipes stay clean).
pub fn photon_bar(photons: u64, show: bool) -> ProgressBar {
    if !(show && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(photons), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} photons  {per_sec}  ETA {eta}")
            .expect("valid template"),
    );
    b
}
