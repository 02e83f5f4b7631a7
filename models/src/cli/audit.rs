//! `costate audit MODEL [--latex]`: the derived equations of a model (state and
//! costate equations, closed-loop Jacobian, named temporaries, operation counts),
//! as produced by `hamiltonian!` at expansion time, for checking against a paper.
//! `costate audit --mission NAME|FILE`: a mission's declaration and the
//! necessary conditions derived from its objective and targets.

use super::CliError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Registered model name (see `costate list`).
    #[arg(required_unless_present = "mission", conflicts_with = "mission")]
    pub model: Option<String>,
    /// Audit a mission instead: a shipped mission's name or a mission file.
    #[arg(long, value_name = "NAME|FILE")]
    pub mission: Option<String>,
    /// Print LaTeX instead of plain text.
    #[arg(long)]
    pub latex: bool,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if let Some(m) = &args.mission {
        let mission = if crate::missions::MISSIONS.contains(&m.as_str()) {
            crate::missions::load(m)
        } else {
            crate::missions::Mission::from_file(std::path::Path::new(m))
        }
        .map_err(CliError::new)?;
        let text = mission
            .mission
            .audit()
            .map_err(|e| CliError::new(e.to_string()))?;
        print!("{text}");
        return Ok(());
    }
    let name = args.model.as_deref().unwrap_or_default();
    let model = super::list::find(name)?;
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
