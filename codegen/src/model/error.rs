//! Errors in a model specification, located at the offending tokens.

use super::spec::Loc;

/// A mistake in the model text. The macro turns it into a `syn::Error` spanning
/// `loc` (plus one more error per note), so rustc underlines the offending token.
#[derive(Debug, Clone)]
pub struct ModelError {
    pub loc: Loc,
    pub message: String,
    /// Secondary locations ("first declared here").
    pub notes: Vec<(Loc, String)>,
}

impl ModelError {
    pub fn new(loc: Loc, message: impl Into<String>) -> Self {
        ModelError {
            loc,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    pub fn note(mut self, loc: Loc, message: impl Into<String>) -> Self {
        self.notes.push((loc, message.into()));
        self
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)?;
        for (_, note) in &self.notes {
            write!(f, "\n  note: {note}")?;
        }
        Ok(())
    }
}

/// Closest candidate within an edit distance of 2 (for "did you mean").
pub(crate) fn suggest<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    // One- and two-letter names are one edit away from every other short name:
    // a suggestion there is noise.
    if word.chars().count() <= 2 {
        return None;
    }
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = edit_distance(word, c);
        let limit = if word.len() <= 4 { 1 } else { 2 };
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        assert_eq!(suggest("lam_x", ["lam_r", "mu"]), Some("lam_r"));
        assert_eq!(suggest("thrsut", ["thrust", "gm"]), Some("thrust"));
        assert_eq!(suggest("zzz", ["thrust", "gm"]), None);
        assert_eq!(suggest("w", ["x", "t"]), None);
    }
}
