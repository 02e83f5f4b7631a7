//! `costate list`: every registered model, one line each, and the name lookup
//! the other commands share (so that "unknown model" reads the same everywhere).

use costate_runtime::Model;

use super::CliError;
use crate::registry;

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> Result<(), CliError> {
    let models = registry::models();
    if models.is_empty() {
        return Err(CliError::new("no models are registered"));
    }
    for model in models {
        println!("{}", line(model));
    }
    Ok(())
}

/// One line of `costate list`: name, independent variable and size, and the
/// first sentence of the model's description.
pub fn line(model: &dyn Model) -> String {
    let size = format!(
        "{}: {} states + {} costates",
        model.independent(),
        model.n_states(),
        model.n_states()
    );
    let summary = summary(model.description());
    if summary.is_empty() {
        format!("{:<24} ({size})", model.name())
    } else {
        format!("{:<24} ({size}) {summary}", model.name())
    }
}

/// The first sentence (or first line) of a description, whitespace collapsed.
fn summary(description: &str) -> String {
    let first_paragraph = description.trim().split("\n\n").next().unwrap_or("");
    let flat = first_paragraph
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    match flat.find(". ") {
        Some(end) => flat[..=end].to_string(),
        None => flat,
    }
}

/// The registered model called `name`, or an error listing the known names.
pub fn find(name: &str) -> Result<&'static dyn Model, CliError> {
    registry::find(name).ok_or_else(|| {
        let known: Vec<&str> = registry::models().iter().map(|m| m.name()).collect();
        CliError::new(format!(
            "unknown model {} (known models: {}; see `costate list`)",
            super::eval::quoted(name),
            if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            }
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::summary;

    #[test]
    fn summary_keeps_the_first_sentence_of_the_first_paragraph() {
        assert_eq!(
            summary("Bryson-Ho maximum radius.  Thrust angle\n from (2.5). More.\n\nDetails."),
            "Bryson-Ho maximum radius."
        );
        assert_eq!(
            summary("One line without a stop"),
            "One line without a stop"
        );
        assert_eq!(summary("  "), "");
    }
}
