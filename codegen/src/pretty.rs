//! A small, deterministic layout of emitted statements as Rust source text: one
//! statement per line, operators spaced. Used for checked-in generated files
//! (which must not depend on an external formatter's version) and for reading
//! what the macro emits; the result parses back to the same tokens.

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};

/// Statements (or any expression tokens) laid out one statement per line, each
/// line starting with `indent` levels of four spaces.
pub fn pretty(ts: &TokenStream, indent: usize) -> String {
    let mut p = Printer {
        out: String::new(),
        indent,
        prev: Prev::LineStart,
    };
    p.out.push_str(&"    ".repeat(indent));
    p.stream(ts.clone());
    p.out.trim_end().to_owned() + "\n"
}

#[derive(Clone, Copy, PartialEq)]
enum Prev {
    LineStart,
    /// An identifier, literal or closing delimiter: a following `-` is binary.
    Value,
    /// A keyword that takes a space before `(` (`let`, `if`, ...).
    Keyword,
    /// An operator or opening delimiter: a following `-` is unary.
    Operator,
    /// `.` or `::`: no space after.
    Glue,
}

struct Printer {
    out: String,
    indent: usize,
    prev: Prev,
}

impl Printer {
    fn newline(&mut self) {
        self.out.push('\n');
        self.out.push_str(&"    ".repeat(self.indent));
        self.prev = Prev::LineStart;
    }

    fn space_for_word(&mut self) {
        if matches!(self.prev, Prev::Value | Prev::Keyword) {
            self.out.push(' ');
        }
    }

    fn stream(&mut self, ts: TokenStream) {
        let mut iter = ts.into_iter().peekable();
        while let Some(tt) = iter.next() {
            match tt {
                TokenTree::Ident(i) => {
                    self.space_for_word();
                    let s = i.to_string();
                    self.out.push_str(&s);
                    self.prev =
                        if matches!(s.as_str(), "let" | "if" | "else" | "mut" | "in" | "return") {
                            Prev::Keyword
                        } else {
                            Prev::Value
                        };
                }
                TokenTree::Literal(l) => {
                    self.space_for_word();
                    self.out.push_str(&l.to_string());
                    self.prev = Prev::Value;
                }
                TokenTree::Punct(p) => {
                    let c = p.as_char();
                    let joint = p.spacing() == Spacing::Joint;
                    match c {
                        ';' => {
                            self.out.push(';');
                            self.newline();
                        }
                        ',' => {
                            self.out.push_str(", ");
                            self.prev = Prev::Operator;
                        }
                        '.' => {
                            self.out.push('.');
                            self.prev = Prev::Glue;
                        }
                        ':' => {
                            self.out.push(':');
                            self.prev = Prev::Glue;
                        }
                        _ => {
                            let unary = matches!(c, '-' | '&' | '!' | '*')
                                && !matches!(self.prev, Prev::Value);
                            if unary {
                                self.space_for_word();
                                self.out.push(c);
                                self.prev = Prev::Operator;
                                continue;
                            }
                            if !self.out.ends_with([' ', '(', '[']) && self.prev != Prev::LineStart
                            {
                                self.out.push(' ');
                            }
                            self.out.push(c);
                            // A multi-character operator (`->`, `<=`, `+=`) stays together.
                            let mut more = joint;
                            while more {
                                match iter.peek() {
                                    Some(TokenTree::Punct(q)) => {
                                        self.out.push(q.as_char());
                                        more = q.spacing() == Spacing::Joint;
                                        iter.next();
                                    }
                                    _ => break,
                                }
                            }
                            self.out.push(' ');
                            self.prev = Prev::Operator;
                        }
                    }
                }
                TokenTree::Group(g) => {
                    let (open, close) = match g.delimiter() {
                        Delimiter::Parenthesis => ("(", ")"),
                        Delimiter::Bracket => ("[", "]"),
                        Delimiter::Brace => ("{", "}"),
                        Delimiter::None => ("", ""),
                    };
                    if g.delimiter() == Delimiter::Brace {
                        if self.prev != Prev::LineStart && !self.out.ends_with(' ') {
                            self.out.push(' ');
                        }
                        self.out.push('{');
                        self.indent += 1;
                        self.newline();
                        self.stream(g.stream());
                        self.indent -= 1;
                        let trimmed = self.out.trim_end().len();
                        self.out.truncate(trimmed);
                        self.newline();
                        self.out.push('}');
                        self.prev = Prev::Value;
                    } else {
                        if self.prev == Prev::Keyword {
                            self.out.push(' ');
                        }
                        self.out.push_str(open);
                        self.prev = Prev::Operator;
                        self.stream(g.stream());
                        self.out.push_str(close);
                        self.prev = Prev::Value;
                    }
                }
            }
        }
    }
}
