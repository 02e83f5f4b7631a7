//! `costate veubeke-domains --e E --out FILE.svg`: de Veubeke's figures 2
//! (`e = 0.64`) and 3 (`e = 0`), the departure conditions `(f(a), psi(a))` of
//! positive initial switching-function gradient, from the generated
//! `orbital_veubeke`, with the analytic boundaries (6.3) ([`crate::domains`]).

use std::path::PathBuf;

use super::CliError;
use crate::missions::output;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Initial eccentricity e(a), in [0, 1).
    #[arg(long, default_value_t = 0.64)]
    pub e: f64,
    /// The SVG file to write.
    #[arg(long, value_name = "FILE.svg")]
    pub out: PathBuf,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if !(args.e.is_finite() && (0.0..1.0).contains(&args.e)) {
        return Err(CliError::new(format!("--e {}: must be in [0, 1)", args.e)));
    }
    let m = super::list::find("orbital_veubeke")?;
    let mut p = vec![0.0; m.n_params()];
    // At Phi = 0 with lam_t = Lambda_theta = 0, ds/dPhi = -(z u_theta^2 / a) dLambda_theta/dPhi:
    // its sign, which is what the figure shows, does not depend on a > 0 or c > 0.
    p[m.param_slot("a").expect("declared")] = 1.0;
    p[m.param_slot("c").expect("declared")] = 1.0;
    output::write_atomic_with(&args.out, |tmp| {
        crate::domains::write_svg(m, &p, args.e, tmp)
    })
    .map_err(CliError::new)?;
    eprintln!("wrote {}", args.out.display());
    Ok(())
}
