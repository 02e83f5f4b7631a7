//! Audit printers: plain text and LaTeX, one equation per line, the shared
//! temporaries `t0, t1, ...` defined before their first use.

use crate::cse::Program;
use crate::ir::{Func, Op2, Sym};
use crate::render::{Piece, Prec, Style};

/// A number as text: shortest round-trip digits, scientific when very large or small.
fn number(c: f64) -> String {
    let a = c.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
        format!("{c:e}")
    } else {
        format!("{c}")
    }
}

fn wrap(p: Piece<String>, min: Prec, open: &str, close: &str) -> String {
    if p.prec >= min {
        p.out
    } else {
        format!("{open}{}{close}", p.out)
    }
}

fn sign_prec(c: f64) -> Prec {
    if c < 0.0 {
        Prec::Unary
    } else {
        Prec::Atom
    }
}

/// The plain-text style (also used by [`crate::listing`]).
pub(crate) struct Text<'a>(pub(crate) &'a Program);

impl Style for Text<'_> {
    type Out = String;
    fn constant(&self, c: f64) -> Piece<String> {
        Piece::new(number(c), sign_prec(c))
    }
    fn sym(&self, s: Sym) -> Piece<String> {
        Piece::new(self.0.sym_name(s).to_owned(), Prec::Atom)
    }
    fn temp(&self, k: usize) -> Piece<String> {
        Piece::new(format!("t{k}"), Prec::Atom)
    }
    fn neg(&self, a: Piece<String>) -> Piece<String> {
        Piece::new(format!("-{}", wrap(a, Prec::Power, "(", ")")), Prec::Unary)
    }
    fn powi(&self, a: Piece<String>, n: i32) -> Piece<String> {
        let a = wrap(a, Prec::Atom, "(", ")");
        let out = if n < 0 {
            format!("{a}^({n})")
        } else {
            format!("{a}^{n}")
        };
        Piece::new(out, Prec::Power)
    }
    fn call(&self, f: Func, a: Piece<String>) -> Piece<String> {
        let name = if f == Func::Sign { "sign" } else { f.name() };
        Piece::new(format!("{name}({})", a.out), Prec::Atom)
    }
    fn bin(&self, op: Op2, a: Piece<String>, b: Piece<String>) -> Piece<String> {
        let (sym, left, right) = match op {
            Op2::Add => (" + ", Prec::Sum, Prec::Product),
            Op2::Sub => (" - ", Prec::Sum, Prec::Product),
            Op2::Mul => ("*", Prec::Product, Prec::Unary),
            Op2::Div => ("/", Prec::Product, Prec::Unary),
            _ => {
                let name = match op {
                    Op2::Powf => "pow",
                    Op2::Atan2 => "atan2",
                    Op2::Min => "min",
                    _ => "max",
                };
                return Piece::new(format!("{name}({}, {})", a.out, b.out), Prec::Atom);
            }
        };
        let a = wrap(a, left, "(", ")");
        let b = wrap(b, right, "(", ")");
        Piece::new(format!("{a}{sym}{b}"), left)
    }
}

const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "varphi",
];

/// A Greek letter's LaTeX command, with the papers' `lam` for lambda.
fn greek(name: &str) -> Option<String> {
    let lower = name.to_lowercase();
    let full = if lower == "lam" {
        "lambda"
    } else {
        lower.as_str()
    };
    GREEK.contains(&full).then(|| format!("\\{full}"))
}

/// One subscript part: `theta` -> `\theta`, `r` -> `r`, `utheta` -> `u_{\theta}`
/// (the `u_theta` of `lambda_{u_theta}`), `orb` -> `\mathrm{orb}`.
fn subscript(part: &str) -> String {
    if let Some(g) = greek(part) {
        return g;
    }
    if part.chars().count() == 1 {
        return part.to_owned();
    }
    if let Some(rest) = part.strip_prefix('u') {
        if let Some(g) = greek(rest) {
            return format!("u_{{{g}}}");
        }
        if rest.chars().count() == 1 {
            return format!("u_{{{rest}}}");
        }
    }
    format!("\\mathrm{{{part}}}")
}

/// The papers' symbols for DSL names: `lambda[0]` -> `\lambda_{0}`, `lam_r` ->
/// `\lambda_{r}`, `lam_utheta` -> `\lambda_{u_{\theta}}`, `cap_lam_theta` ->
/// `\Lambda_{\theta}`, `sin_psi` -> `\sin\psi`, `lam_hat` -> `\hat{\lambda}`,
/// `omega_max` -> `\omega_{\mathrm{max}}`, `gm` -> `\mathrm{gm}`; a name of
/// several words (`flight_path_sine`) is set upright as it is written.
pub fn latex_name(name: &str) -> String {
    let (base, index) = match name.split_once('[') {
        Some((b, rest)) => (b, Some(rest.trim_end_matches(']'))),
        None => (name, None),
    };
    let mut parts: Vec<&str> = base.split('_').filter(|p| !p.is_empty()).collect();
    if parts.is_empty() {
        return format!("\\mathrm{{{}}}", name.replace('_', "\\_"));
    }
    let with_index = |s: String, subs: Vec<String>| {
        let subs: Vec<String> = subs.into_iter().chain(index.map(str::to_owned)).collect();
        if subs.is_empty() {
            s
        } else {
            format!("{s}_{{{}}}", subs.join(","))
        }
    };
    // `sin_psi`: a function of a symbol.
    if parts.len() > 1 && matches!(parts[0], "sin" | "cos" | "tan") {
        let arg = latex_name(&parts[1..].join("_"));
        return with_index(format!("\\{}{arg}", parts[0]), Vec::new());
    }
    let mut capital = false;
    if parts[0] == "cap" && parts.len() > 1 {
        capital = true;
        parts.remove(0);
    }
    let hat = parts.len() > 1 && parts.last() == Some(&"hat");
    if hat {
        parts.pop();
    }
    let head = match greek(parts[0]) {
        Some(g) if capital => {
            let mut c = g.chars();
            let slash = c.next().unwrap_or('\\');
            let first: String = c
                .next()
                .map(|x| x.to_uppercase().collect())
                .unwrap_or_default();
            format!("{slash}{first}{}", c.as_str())
        }
        Some(g) => g,
        None if parts[0].chars().count() == 1 => parts[0].to_owned(),
        None => {
            let words = parts[1..]
                .iter()
                .filter(|p| subscript(p).starts_with("\\mathrm"))
                .count();
            if words > 0 {
                return with_index(
                    format!("\\mathrm{{{}}}", base.replace('_', "\\_")),
                    Vec::new(),
                );
            }
            format!("\\mathrm{{{}}}", parts[0])
        }
    };
    let head = if hat {
        format!("\\hat{{{head}}}")
    } else {
        head
    };
    with_index(head, parts[1..].iter().map(|p| subscript(p)).collect())
}

fn latex_number(c: f64) -> String {
    let s = number(c);
    match s.split_once('e') {
        Some((m, e)) => format!("{m} \\times 10^{{{e}}}"),
        None => s,
    }
}

/// The LaTeX style (also used by [`crate::latex_listing`]).
pub(crate) struct Latex<'a>(pub(crate) &'a Program);

impl Style for Latex<'_> {
    type Out = String;
    fn constant(&self, c: f64) -> Piece<String> {
        let prec = if number(c).contains('e') {
            Prec::Product
        } else {
            sign_prec(c)
        };
        Piece::new(latex_number(c), prec)
    }
    fn sym(&self, s: Sym) -> Piece<String> {
        Piece::new(latex_name(self.0.sym_name(s)), Prec::Atom)
    }
    fn temp(&self, k: usize) -> Piece<String> {
        Piece::new(format!("t_{{{k}}}"), Prec::Atom)
    }
    fn neg(&self, a: Piece<String>) -> Piece<String> {
        let a = wrap(a, Prec::Product, "\\left(", "\\right)");
        Piece::new(format!("-{a}"), Prec::Unary)
    }
    fn powi(&self, a: Piece<String>, n: i32) -> Piece<String> {
        let a = wrap(a, Prec::Atom, "\\left(", "\\right)");
        Piece::new(format!("{{{a}}}^{{{n}}}"), Prec::Power)
    }
    fn call(&self, f: Func, a: Piece<String>) -> Piece<String> {
        let x = a.out;
        let out = match f {
            Func::Sqrt => format!("\\sqrt{{{x}}}"),
            Func::Abs => format!("\\left|{x}\\right|"),
            Func::Sign => format!("\\operatorname{{sign}}\\left({x}\\right)"),
            Func::Asin | Func::Acos | Func::Atan => {
                format!("\\arc{}\\left({x}\\right)", &f.name()[1..])
            }
            _ => format!("\\{}\\left({x}\\right)", f.name()),
        };
        Piece::new(out, Prec::Atom)
    }
    fn bin(&self, op: Op2, a: Piece<String>, b: Piece<String>) -> Piece<String> {
        let paren = |p, min| wrap(p, min, "\\left(", "\\right)");
        let out = match op {
            Op2::Add | Op2::Sub => {
                let s = if op == Op2::Add { "+" } else { "-" };
                let (a, b) = (paren(a, Prec::Sum), paren(b, Prec::Product));
                return Piece::new(format!("{a} {s} {b}"), Prec::Sum);
            }
            Op2::Mul => {
                let (a, b) = (paren(a, Prec::Product), paren(b, Prec::Power));
                return Piece::new(format!("{a} \\cdot {b}"), Prec::Product);
            }
            Op2::Div => format!("\\frac{{{}}}{{{}}}", a.out, b.out),
            Op2::Powf => {
                let a = paren(a, Prec::Atom);
                return Piece::new(format!("{{{a}}}^{{{}}}", b.out), Prec::Power);
            }
            Op2::Atan2 => format!("\\operatorname{{atan2}}\\left({}, {}\\right)", a.out, b.out),
            Op2::Min => format!("\\min\\left({}, {}\\right)", a.out, b.out),
            Op2::Max => format!("\\max\\left({}, {}\\right)", a.out, b.out),
        };
        Piece::new(out, Prec::Atom)
    }
}

impl Program {
    /// Plain text: `tK = ...` for every temporary, then `name = ...` for every
    /// output (`out[i]` where `output_names` has no entry).
    pub fn to_text(&self, output_names: &[String]) -> String {
        let st = self.statements(&Text(self));
        let mut s = String::new();
        for (k, e) in st.temps {
            s += &format!("t{k} = {e}\n");
        }
        for (i, e) in st.outputs.into_iter().enumerate() {
            let name = output_names.get(i).cloned().unwrap_or(format!("out[{i}]"));
            s += &format!("{name} = {e}\n");
        }
        s
    }

    /// LaTeX `aligned` block, one equation per line. Output names that look like
    /// symbol names (`v[0]`, `lam_r`) are typeset like symbols, others verbatim.
    pub fn to_latex(&self, output_names: &[String]) -> String {
        let st = self.statements(&Latex(self));
        let mut s = String::from("\\begin{aligned}\n");
        for (k, e) in st.temps {
            s += &format!("t_{{{k}}} &= {e} \\\\\n");
        }
        for (i, e) in st.outputs.into_iter().enumerate() {
            s += &format!("{} &= {e} \\\\\n", latex_output_name(output_names, i));
        }
        s + "\\end{aligned}\n"
    }
}

/// Output names that look like symbol names (`v[0]`, `lam_r`) are typeset like
/// symbols, others verbatim.
pub(crate) fn latex_output_name(output_names: &[String], i: usize) -> String {
    match output_names.get(i) {
        Some(n) if n.chars().all(|c| c.is_alphanumeric() || "_[]".contains(c)) => latex_name(n),
        Some(n) => n.clone(),
        None => format!("\\mathrm{{out}}_{{{i}}}"),
    }
}
