//! `costate audit MODEL [--latex]`: the derived equations of a model (state and
//! costate equations, closed-loop Jacobian, named temporaries, operation counts),
//! as produced by `hamiltonian!` at expansion time, for checking against a paper.

use super::CliError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Registered model name (see `costate list`).
    pub model: String,
    /// Print LaTeX instead of plain text.
    #[arg(long)]
    pub latex: bool,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = super::list::find(&args.model)?;
    let (text, what) = if args.latex {
        (model.audit_latex(), "LaTeX audit")
    } else {
        (model.audit_text(), "audit text")
    };
    let text = text.ok_or_else(|| {
        CliError::new(format!(
            "model {} has no {what}: only models written with hamiltonian! carry their derived equations",
            model.name()
        ))
    })?;
    print!("{text}");
    if !text.ends_with('\n') {
        println!();
    }
    Ok(())
}
