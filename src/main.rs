//! Thin entry point: parse the command line, run, map errors to exit codes.

fn main() {
    end_quietly_on_closed_pipe();
    std::process::exit(fluoray::cli::main_with_args(std::env::args_os()));
}

/// Rust starts programs with SIGPIPE ignored, so printing into a closed pipe
/// (`fluoray colour x.csv | head -1`) panics. A command-line tool should stop quietly, as
/// `cat` does. Every output file is complete and renamed into place before the command
/// prints its figures, so being stopped while printing loses nothing.
#[cfg(unix)]
fn end_quietly_on_closed_pipe() {
    // SAFETY: setting a signal disposition to its default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn end_quietly_on_closed_pipe() {}
