use clap::Parser;

fn main() {
    let cli = costate_models::cli::Cli::parse();
    if let Err(e) = costate_models::cli::run(cli) {
        eprintln!("costate: {e}");
        std::process::exit(e.code);
    }
}
