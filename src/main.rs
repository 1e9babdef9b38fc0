//! Thin entry point: parse the command line, run, map errors to exit codes.

fn main() {
    std::process::exit(fluoray::cli::main_with_args(std::env::args_os()));
}
