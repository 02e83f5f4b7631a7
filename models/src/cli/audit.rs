//! `costate audit MODEL [--latex | --markdown]`: the derived equations of a
//! model (state and costate equations, closed-loop Jacobian, named temporaries,
//! operation counts), as produced by `hamiltonian!` at expansion time, for
//! checking against a paper. `--latex` prints a complete LaTeX document,
//! `--markdown` a report for a browser or a code-hosting site (the plain text,
//! one heading and one block per section).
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
    /// Print a LaTeX document instead of plain text.
    #[arg(long, conflicts_with = "markdown")]
    pub latex: bool,
    /// Print a Markdown report instead of plain text.
    #[arg(long)]
    pub markdown: bool,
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
    let model = super::list::find(args.model.as_deref().unwrap_or_default())?;
    let (text, what) = if args.latex {
        (model.audit_latex(), "LaTeX audit")
    } else {
        (model.audit_text(), "audit text")
    };
    let markdown;
    let text = match text {
        Some(t) if args.markdown => {
            markdown = to_markdown(model.name(), t);
            Some(markdown.as_str())
        }
        other => other,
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

/// The plain-text audit as Markdown: a title, the header as a list, and each
/// section (a line ending in `:` followed by its equations) as a heading with
/// its lines in a code block, so that nothing in an equation is read as
/// Markdown.
pub fn to_markdown(model: &str, text: &str) -> String {
    let mut out = format!("# Audit of model `{model}`\n\n");
    let mut lines = text.lines().peekable();
    // The header: up to the first blank line.
    for line in lines.by_ref() {
        if line.is_empty() {
            break;
        }
        out += &format!("- `{line}`\n");
    }
    while let Some(line) = lines.next() {
        if line.is_empty() {
            continue;
        }
        let title = line.strip_suffix(':').unwrap_or(line);
        out += &format!("\n## {title}\n\n```text\n");
        while let Some(next) = lines.peek() {
            if next.is_empty() {
                break;
            }
            out += next.trim_start();
            out.push('\n');
            lines.next();
        }
        out += "```\n";
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn markdown_has_one_heading_and_block_per_section() {
        let model = crate::registry::find("launch_singular_free").unwrap();
        let md = super::to_markdown(model.name(), model.audit_text().unwrap());
        assert!(md.starts_with("# Audit of model `launch_singular_free`"));
        for heading in [
            "## As declared",
            "## Temporaries (defined once, used by the sections below)",
            "## Closed-loop Jacobian d rhs / d y (nonzero entries)",
            "## Operation counts",
        ] {
            assert!(md.contains(heading), "{heading} in {md}");
        }
        assert_eq!(md.matches("```text").count(), md.matches("\n## ").count());
        assert_eq!(md.matches("```").count() % 2, 0);
        assert!(md.contains("mu[0]' = "), "{md}");
    }
}
