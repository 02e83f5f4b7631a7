//! Mistakes in a mission, each naming the file, the line and the item.

use std::fmt;

/// One mistake in a mission declaration (or in the settings given to it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissionError {
    /// The mission file (or the mission's name for a built-in one).
    pub file: String,
    /// 1-based line in the file; 0 when not known.
    pub line: usize,
    /// What the mistake is in: `target u(tf)`, `arc transfer`, `setting tf`.
    pub item: String,
    pub message: String,
}

impl MissionError {
    pub fn at(
        file: impl Into<String>,
        line: usize,
        item: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        MissionError {
            file: file.into(),
            line,
            item: item.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for MissionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(
                f,
                "{}:{}: {}: {}",
                self.file, self.line, self.item, self.message
            )
        } else {
            write!(f, "{}: {}: {}", self.file, self.item, self.message)
        }
    }
}

impl std::error::Error for MissionError {}

/// Every mistake found, reported together (like the macro's errors).
#[derive(Debug, Clone, Default)]
pub struct Errors(pub Vec<MissionError>);

impl Errors {
    pub fn push(&mut self, e: MissionError) {
        self.0.push(e);
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// `Ok(v)` when nothing was reported.
    pub fn finish<T>(self, v: T) -> Result<T, Errors> {
        if self.0.is_empty() {
            Ok(v)
        } else {
            Err(self)
        }
    }
}

impl fmt::Display for Errors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl From<MissionError> for Errors {
    fn from(e: MissionError) -> Self {
        Errors(vec![e])
    }
}

/// 1-based line of byte `offset` in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}
