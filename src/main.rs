//! The `walker-prove` command line: thin glue over the library.

mod cli;
mod cli_beyond;
mod cli_proof;

fn main() -> std::process::ExitCode {
    cli::run()
}
