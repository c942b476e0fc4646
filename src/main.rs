//! The `walker-prove` command line: thin glue over the library.

#![allow(clippy::needless_range_loop)]

mod cli;
mod cli_beyond;
mod cli_continue;
mod cli_proof;

fn main() -> std::process::ExitCode {
    cli::run()
}
