use clap::Parser;

fn main() {
    // Output piped into `head` and closed early ends the program quietly, as
    // for other command-line tools, instead of a panic in `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread
    // or output exists has no other effect on the program.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = costate_models::cli::Cli::parse();
    if let Err(e) = costate_models::cli::run(cli) {
        eprintln!("costate: {e}");
        std::process::exit(e.code);
    }
}
