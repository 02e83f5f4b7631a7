//! Transcribed equations: the text a reviewer copies from a paper, in the
//! DSL's expression syntax, for `costate verify` to compare with a model.
//!
//! ```text
//! # TN D-5117 appendix B, phase 4
//! let f = unit(lambda);                              # (12)
//! (B1) v' = -gm*r/norm(r)^3 + a*f;
//! (B1) mu' = gm*lambda/norm(r)^3 - 3*gm*dot(lambda, r)*r/norm(r)^5;
//! H = dot(lambda, -gm*r/norm(r)^3 + a*f) + dot(mu, v);
//! ```
//!
//! One statement per `;`: `let NAME = EXPR` (a name for later statements),
//! `NAME' = EXPR` (the rate of a state or costate, vector names allowed),
//! `H = EXPR` (the Hamiltonian with the control law), `NAME = EXPR` (a control
//! law, or a boundary or switching function; `NAME' = ...` of a control or a
//! function is its rate along the flow), `dH/dNAME = ...` (a partial derivative
//! of the Hamiltonian), `at NAME = ...` (fixes a variable at every sample
//! point, for equations a paper writes under a condition such as `lam_t = 0`).
//! A statement may start with a label in parentheses, `(B1)`; `#` starts
//! a comment to the end of the line. Expressions are read by
//! [`super::parse::parse_expr_str`], and every error is located by line and
//! column in the file.

use super::parse::{parse_expr_str, TextError};
use super::spec::Expr;

/// What a statement defines.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// `let NAME = ...`
    Let(String),
    /// `NAME' = ...`: the rate of a state or costate.
    Rate(String),
    /// `H = ...`
    Hamiltonian,
    /// `NAME = ...`: a control law, or a boundary or switching function.
    Control(String),
    /// `dH/dNAME = ...`: the partial derivative of the Hamiltonian (control
    /// law substituted) with respect to a scalar name.
    Partial(String),
    /// `at NAME = ...`: every sample point gets this value of `NAME` (a
    /// paper's equation written for `lam_t = 0`).
    At(String),
}

/// One transcribed statement.
#[derive(Debug, Clone)]
pub struct Statement {
    /// `(B1)`, with its parentheses, when given.
    pub label: Option<String>,
    pub target: Target,
    pub value: Expr,
    /// Where the statement starts (1-based line, 0-based column).
    pub line: usize,
    pub column: usize,
    /// Where the expression after `=` starts: the spans inside `value` count
    /// lines and columns from there (see [`Statement::locate`]).
    pub value_line: usize,
    pub value_column: usize,
}

impl Statement {
    /// Line (1-based) and column (0-based) in the file of a span inside
    /// `value` (an error of [`super::namespace::Namespace::check`]).
    pub fn locate(&self, span: proc_macro2::Span) -> (usize, usize) {
        let (line, column) = super::parse::line_column(span);
        if line <= 1 {
            (self.value_line, self.value_column + column)
        } else {
            (self.value_line + line - 1, column)
        }
    }

    /// `(B1) mu'`, `H`, `let f`: how reports name the statement.
    pub fn title(&self) -> String {
        let lhs = match &self.target {
            Target::Let(n) => format!("let {n}"),
            Target::Rate(n) => format!("{n}'"),
            Target::Hamiltonian => "H".to_string(),
            Target::Control(n) => n.clone(),
            Target::Partial(n) => format!("dH/d{n}"),
            Target::At(n) => format!("at {n}"),
        };
        match &self.label {
            Some(l) => format!("{l} {lhs}"),
            None => lhs,
        }
    }
}

/// Largest transcription read (a paper's appendix is a few kilobytes).
pub const MAX_TRANSCRIPTION_BYTES: usize = 1 << 20;

/// A position in the text: character index, line (1-based), column (0-based).
#[derive(Debug, Clone, Copy)]
struct Pos {
    line: usize,
    column: usize,
}

fn error(p: Pos, message: impl Into<String>) -> TextError {
    TextError {
        line: p.line,
        column: p.column,
        message: message.into(),
    }
}

/// Reads a transcription; the first error ends the reading.
pub fn parse_transcription(text: &str) -> Result<Vec<Statement>, TextError> {
    if text.len() > MAX_TRANSCRIPTION_BYTES {
        return Err(error(
            Pos { line: 1, column: 0 },
            format!("the transcription is larger than {MAX_TRANSCRIPTION_BYTES} bytes"),
        ));
    }
    // Comments become spaces, so that positions in the expressions stay those
    // of the file.
    let mut chars: Vec<char> = Vec::with_capacity(text.len());
    let mut in_comment = false;
    for c in text.chars() {
        if c == '\n' {
            in_comment = false;
        } else if c == '#' {
            in_comment = true;
        }
        chars.push(if in_comment { ' ' } else { c });
    }
    let mut positions = Vec::with_capacity(chars.len() + 1);
    let mut pos = Pos { line: 1, column: 0 };
    for &c in &chars {
        positions.push(pos);
        if c == '\n' {
            pos = Pos {
                line: pos.line + 1,
                column: 0,
            };
        } else {
            pos.column += 1;
        }
    }
    positions.push(pos);

    let mut statements = Vec::new();
    let mut start = 0;
    while start < chars.len() {
        let end = chars[start..]
            .iter()
            .position(|&c| c == ';')
            .map(|k| start + k);
        let stop = end.unwrap_or(chars.len());
        let mut i = start;
        while i < stop && chars[i].is_whitespace() {
            i += 1;
        }
        if i < stop {
            if end.is_none() {
                return Err(error(positions[stop], "expected `;` to end the statement"));
            }
            statements.push(statement(&chars, &positions, i, stop)?);
        }
        start = stop + 1;
    }
    Ok(statements)
}

fn is_name_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_'
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// One statement, `chars[from..to]` without its `;`.
fn statement(chars: &[char], at: &[Pos], from: usize, to: usize) -> Result<Statement, TextError> {
    let mut i = from;
    let skip = |i: &mut usize| {
        while *i < to && chars[*i].is_whitespace() {
            *i += 1;
        }
    };
    let mut label = None;
    if chars[i] == '(' {
        let mut depth = 0usize;
        let open = i;
        while i < to {
            match chars[i] {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                _ => {}
            }
            i += 1;
        }
        if i == to {
            return Err(error(
                at[open],
                "the label is not closed: write it as `(B1)`",
            ));
        }
        label = Some(chars[open..=i].iter().collect::<String>());
        i += 1;
        skip(&mut i);
    }
    let name_at = i;
    let name = |i: &mut usize| -> Result<String, TextError> {
        if *i >= to || !is_name_start(chars[*i]) {
            return Err(error(
                at[*i],
                "expected a statement: `let NAME = ...`, `NAME' = ...` (a state or costate), `H = ...` or `NAME = ...` (a control)",
            ));
        }
        let s = *i;
        while *i < to && is_name_char(chars[*i]) {
            *i += 1;
        }
        Ok(chars[s..*i].iter().collect())
    };
    let first = name(&mut i)?;
    let target = if first == "let" && i < to && chars[i].is_whitespace() {
        skip(&mut i);
        Target::Let(name(&mut i)?)
    } else if first == "at" && i < to && chars[i].is_whitespace() {
        skip(&mut i);
        Target::At(name(&mut i)?)
    } else if first == "dH" && i < to && chars[i] == '/' {
        i += 1;
        let wrt_at = i;
        let wrt = name(&mut i)?;
        match wrt.strip_prefix('d') {
            Some(n) if !n.is_empty() => Target::Partial(n.to_string()),
            _ => return Err(error(at[wrt_at], "expected `dH/dNAME`, e.g. `dH/dphi`")),
        }
    } else if i < to && chars[i] == '\'' {
        i += 1;
        Target::Rate(first)
    } else if first == "H" {
        Target::Hamiltonian
    } else {
        Target::Control(first)
    };
    skip(&mut i);
    if i >= to || chars[i] != '=' {
        return Err(error(at[i], "expected `=` after the left-hand side"));
    }
    i += 1;
    let body: String = chars[i..to].iter().collect();
    let origin = at[i];
    let value = parse_expr_str(&body).map_err(|e| {
        // Back from the expression's own coordinates to the file's.
        let (line, column) = if e.line <= 1 {
            (origin.line, origin.column + e.column)
        } else {
            (origin.line + e.line - 1, e.column)
        };
        TextError {
            line,
            column,
            message: e.message,
        }
    })?;
    let start = at[if label.is_some() { from } else { name_at }];
    Ok(Statement {
        label,
        target,
        value,
        line: start.line,
        column: start.column,
        value_line: origin.line,
        value_column: origin.column,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statements_labels_and_comments_are_read() {
        let text = "# a comment; with a semicolon\n\
                    let f = unit(lambda); # (12)\n\
                    (B1) v' = -gm*r/norm(r)^3\n    + a*f;\n\
                    H = dot(mu, v);\n\
                    (4.3) u_r = 2 * lam_r;\n\
                    at lam_t = 0; dH/dphi = s/c;\n";
        let s = parse_transcription(text).unwrap();
        assert_eq!(s.len(), 6);
        assert_eq!(s[4].target, Target::At("lam_t".into()));
        assert_eq!(s[5].title(), "dH/dphi");
        assert_eq!(s[0].target, Target::Let("f".into()));
        assert_eq!(s[1].label.as_deref(), Some("(B1)"));
        assert_eq!(s[1].target, Target::Rate("v".into()));
        assert_eq!((s[1].line, s[1].column), (3, 0));
        assert_eq!(s[1].value.to_string(), "-gm * r / norm(r)^3 + a * f");
        assert_eq!(s[2].target, Target::Hamiltonian);
        assert_eq!(s[3].title(), "(4.3) u_r");
    }

    #[test]
    fn errors_are_located_in_the_file() {
        let err = parse_transcription("let a = 1;\n(B2) x' = a +* 2;\n").unwrap_err();
        assert_eq!((err.line, err.column), (2, 13), "{err}");
        let err = parse_transcription("x' = 1;\ny' = 2 * (\n  a + );").unwrap_err();
        assert_eq!(err.line, 3, "{err}");
        let err = parse_transcription("x' = 1").unwrap_err();
        assert!(err.message.contains("expected `;`"), "{err}");
        let err = parse_transcription("x' 1;").unwrap_err();
        assert!(err.message.contains("expected `=`"), "{err}");
        assert_eq!((err.line, err.column), (1, 3));
        let err = parse_transcription("3 = x;").unwrap_err();
        assert!(err.message.contains("expected a statement"), "{err}");
        let err = parse_transcription("(B1 x' = 1;").unwrap_err();
        assert!(err.message.contains("label"), "{err}");
    }
}
