//! `costate missions`: the shipped missions, one line each.

use super::CliError;
use crate::missions;

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> Result<(), CliError> {
    for name in missions::MISSIONS {
        let m = missions::load(name).map_err(CliError::new)?;
        println!("{:<18} {}", name, m.mission.spec.title);
    }
    Ok(())
}
