//! `costate map FROM TO --point FILE`: a point of model FROM (the `costate eval`
//! input format) carried through a declared transformation
//! (generated with the model declared as a transformation, [`crate::transform`]) to model TO, printed in the same format (`t` is TO's
//! independent variable), so that `costate eval TO` and `costate propagate TO`
//! can take it. Pairs without a declared transformation and points where the
//! map is singular are refused with the reason (exit 2).

use super::CliError;
use crate::transform::{self, ModelPoint};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model the point belongs to.
    pub from: String,
    /// The model to map it to.
    pub to: String,
    /// JSON file with the point (`t`, `state`, `costate`, `params`); `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    pub point: String,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let from = super::list::find(&args.from)?;
    let to = super::list::find(&args.to)?;
    if !transform::pairs().contains(&(from.name(), to.name())) {
        // Refused before the point is read: the pair itself is the mistake.
        return Err(CliError::new(
            transform::map(
                from,
                to,
                &ModelPoint {
                    t: 0.0,
                    y: vec![],
                    p: vec![],
                },
            )
            .expect_err("an undeclared pair is refused"),
        ));
    }
    let text = super::eval::read_point(&args.point)?;
    let point = super::eval::parse_point(&text)
        .map_err(|e| CliError::new(format!("malformed JSON in {}: {e}", args.point)))?;
    let (t, y, p) = super::eval::point_values(from, &point)?;
    let image = transform::map(from, to, &ModelPoint { t, y, p }).map_err(|e| {
        CliError::new(format!(
            "cannot map this point from {} to {}: {e}",
            from.name(),
            to.name()
        ))
    })?;
    println!(
        "{}",
        super::propagate::point_json(to, image.t, &image.y, &image.p)
    );
    Ok(())
}
