//! The audit listing in LaTeX: the program of the text listing
//! ([`crate::listing`]) over the same outputs, its temporaries written the way
//! the text writes them (`t_{3}` for `t3`, `\lvert r\rvert` for `|r|`,
//! `\hat{\lambda}_{0}` for `lam_hat[0]`, a short one in place, a sign twin as
//! `-t_{3}`), each defined once for the whole document, so that the text and
//! the LaTeX audit can be read side by side.

use crate::cse::Program;
use crate::ir::{ExprId, Func, Graph, Op2, Sym};
use crate::listing::TempName;
use crate::print::{latex_name, latex_output_name, Latex};
use crate::render::{Piece, Prec, Style};

/// The LaTeX style, with each temporary written as the listing names it.
struct Named<'a> {
    latex: Latex<'a>,
    /// How each temporary is written and how it binds.
    temps: &'a [(String, Prec)],
}

impl Style for Named<'_> {
    type Out = String;
    fn constant(&self, c: f64) -> Piece<String> {
        self.latex.constant(c)
    }
    fn sym(&self, s: Sym) -> Piece<String> {
        self.latex.sym(s)
    }
    fn temp(&self, k: usize) -> Piece<String> {
        match self.temps.get(k) {
            Some((s, p)) => Piece::new(s.clone(), *p),
            None => self.latex.temp(k),
        }
    }
    fn neg(&self, a: Piece<String>) -> Piece<String> {
        if a.prec == Prec::Unary {
            // -(-x): keep the parentheses rather than print `--x`.
            return Piece::new(format!("-\\left({}\\right)", a.out), Prec::Unary);
        }
        self.latex.neg(a)
    }
    fn powi(&self, a: Piece<String>, n: i32) -> Piece<String> {
        self.latex.powi(a, n)
    }
    fn call(&self, f: Func, a: Piece<String>) -> Piece<String> {
        self.latex.call(f, a)
    }
    fn bin(&self, op: Op2, a: Piece<String>, b: Piece<String>) -> Piece<String> {
        self.latex.bin(op, a, b)
    }
}

/// The LaTeX of a temporary the text listing defines under `name`.
fn tex_name(name: &str) -> (String, Prec) {
    if let Some(n) = name
        .strip_prefix('t')
        .filter(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
    {
        return (format!("t_{{{n}}}"), Prec::Atom);
    }
    if let Some((v, after)) = name.strip_prefix('|').and_then(|r| r.split_once('|')) {
        let norm = format!("\\lvert {}\\rvert", latex_name(v));
        return match after.strip_prefix('^') {
            Some(m) => (format!("{{{norm}}}^{{{m}}}"), Prec::Power),
            None => (norm, Prec::Atom),
        };
    }
    (latex_name(name), Prec::Atom)
}

/// The temporaries as one `aligned` block (empty if none is defined), then one
/// block per section of consecutive `outputs` (`sections[j]` names the outputs
/// of section j, in LaTeX). `names` is [`crate::listing::Listing::temp_names`]
/// of a listing over the same outputs; without it (another length) the
/// temporaries are numbered `t_{k}`.
pub fn latex_listing(
    g: &Graph,
    outputs: &[ExprId],
    sections: &[Vec<String>],
    names: &[TempName],
) -> (String, Vec<String>) {
    let p = Program::new(g, outputs);
    let same = names.len() == p.len_temps();
    let mut temps: Vec<(String, Prec)> = (0..p.len_temps())
        .map(|k| (format!("t_{{{k}}}"), Prec::Atom))
        .collect();
    let mut defs = String::new();
    for (k, e) in p.temps() {
        let written = {
            let style = Named {
                latex: Latex(&p),
                temps: &temps,
            };
            let def = p.render(&style, e, true);
            match names.get(k).filter(|_| same) {
                Some(TempName::Defined(n)) => {
                    let (tn, prec) = tex_name(n);
                    defs += &format!("{tn} &= {} \\\\\n", def.out);
                    (tn, prec)
                }
                Some(TempName::InPlace) => (def.out, def.prec),
                Some(TempName::Twin(j)) => {
                    let (s, prec) = temps[*j].clone();
                    let neg = style.neg(Piece::new(s, prec));
                    (neg.out, neg.prec)
                }
                None => {
                    defs += &format!("t_{{{k}}} &= {} \\\\\n", def.out);
                    (format!("t_{{{k}}}"), Prec::Atom)
                }
            }
        };
        temps[k] = written;
    }
    let style = Named {
        latex: Latex(&p),
        temps: &temps,
    };
    let mut rendered = p.outputs.iter().map(|&e| {
        let out = p.render(&style, e, false).out;
        (out, e)
    });
    let blocks = sections
        .iter()
        .map(|names| {
            if names.is_empty() {
                return String::new();
            }
            let mut s = String::from("\\begin{aligned}\n");
            for i in 0..names.len() {
                let Some((mut out, e)) = rendered.next() else {
                    break;
                };
                let name = latex_output_name(names, i);
                // A control law named after its control: show the law itself.
                if out == name {
                    out = p.render(&style, e, true).out;
                }
                s += &format!("{name} &= {out} \\\\\n");
            }
            s + "\\end{aligned}\n"
        })
        .collect();
    let temps_block = if defs.is_empty() {
        String::new()
    } else {
        format!("\\begin{{aligned}}\n{defs}\\end{{aligned}}\n")
    };
    (temps_block, blocks)
}
