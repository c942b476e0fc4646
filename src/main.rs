//! The `walker-prove` command line: thin glue over the library.

#![allow(clippy::needless_range_loop)]

mod cli;

fn main() -> std::process::ExitCode {
    // A closed pipe (`walker-prove ... | head`) ends the process quietly, as for other Unix
    // tools, instead of making `println!` panic.
    #[cfg(unix)]
    // SAFETY: restoring the default action of one signal before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    cli::run()
}
