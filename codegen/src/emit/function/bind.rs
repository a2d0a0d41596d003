//! The text of a function's statements: each operation's `let` binding, written straight
//! into its body ([`super::super::body`]) as prettyplease prints it.

use std::fmt::Write as _;

use proc_macro2::Literal;

use crate::expr::{FastSet, Id, Node};

use super::super::body::Body;
use super::Emitter;

impl Emitter<'_> {
    /// Writes `id` as text to `out`: what [`Emitter::tok`] prints as.
    fn put(&self, out: &mut String, id: Id) {
        match self.g.node(id) {
            Node::Const(bits) => self.put_lit(out, f64::from_bits(bits)),
            Node::Var(v) => {
                let (arr, i) = &self.var_of[&v];
                let lane = if self.soa.is_some() { "[l]" } else { "" };
                let _ = write!(out, "{arr}[{i}]{lane}");
            }
            _ => out.push_str(&self.names[&id]),
        }
    }

    /// Writes a literal to `out`: itself in f64 code, `S::c(v)` in generic code.
    fn put_lit(&self, out: &mut String, v: f64) {
        let lit = Literal::f64_unsuffixed(v);
        if self.generic.is_some() {
            let _ = write!(out, "S::c({lit})");
        } else {
            let _ = write!(out, "{lit}");
        }
    }

    /// Appends the `let` binding of `id` to `out`; a sin/cos pair of one argument becomes a
    /// single `sin_cos` call (`pairs` records the arguments already done).
    pub(in crate::emit) fn bind(&self, id: Id, out: &mut Body, pairs: &mut FastSet<Id>) {
        let rt = &self.rt_text;
        let generic = self.generic.is_some();
        let lane = self.soa.map(|s| if s.single { "f32" } else { "f64" });
        let node = self.g.node(id);
        // The function a call binds (none for arithmetic), its argument, and whether the
        // binding is one half (`.0` sin, `.1` cos) of a `sin_cos` pair.
        let (call, arg, half): (String, Id, bool) = match node {
            Node::Const(_) | Node::Var(_) => return,
            Node::Add(..) | Node::Sub(..) | Node::Mul(..) | Node::Div(..) | Node::Neg(_) => {
                (String::new(), id, false)
            }
            Node::Sin(a) | Node::Cos(a) => {
                let sin_cos = match lane {
                    Some(p) => format!("{rt}::__sin_cos_{p}_lane"),
                    None if generic => format!("{rt}::Scalar::sin_cos"),
                    None => format!("{rt}::math::sin_cos"),
                };
                if let (Some(sn), Some(cn)) =
                    (self.name_of(Node::Sin(a)), self.name_of(Node::Cos(a)))
                {
                    if pairs.insert(a) {
                        out.push_with(|o| {
                            let _ = write!(o, "let ({sn}, {cn}) = {sin_cos}(");
                            self.put(o, a);
                            o.push_str(");");
                        });
                    }
                    return;
                }
                // A lone sin or cos (its sibling unused): the pair's half.
                let is_sin = matches!(node, Node::Sin(_));
                match () {
                    _ if lane.is_some() || generic => (sin_cos, a, true),
                    _ if is_sin => (format!("{rt}::math::sin"), a, false),
                    _ => (format!("{rt}::math::cos"), a, false),
                }
            }
            Node::Sign(a) if self.soa.as_ref().is_some_and(|s| s.single) => {
                (format!("{rt}::__sign_f32"), a, false)
            }
            Node::Sign(a) if generic => (format!("{rt}::Scalar::sign"), a, false),
            Node::Tanh(a) if generic => (format!("{rt}::Scalar::tanh"), a, false),
            Node::Sign(a) => (format!("{rt}::math::sign"), a, false),
            Node::Tanh(a) => (format!("{rt}::math::tanh"), a, false),
        };
        out.push_with(|o| {
            let _ = write!(o, "let {} = ", self.names[&id]);
            if call.is_empty() {
                self.put_op(o, node);
            } else {
                o.push_str(&call);
                o.push('(');
                self.put(o, arg);
                o.push(')');
                if half {
                    o.push_str(if matches!(node, Node::Sin(_)) {
                        ".0"
                    } else {
                        ".1"
                    });
                }
            }
            o.push(';');
        });
    }

    /// Writes an arithmetic operation; `a + b` is written `x - 0.5` rather than `x + -0.5`.
    fn put_op(&self, o: &mut String, node: Node) {
        let neg_lit = |x: Id| self.g.constant(x).filter(|v| *v < 0.0);
        let (a, op, b) = match node {
            Node::Add(a, b) => match (neg_lit(a), neg_lit(b)) {
                (None, Some(k)) | (Some(k), None) => {
                    let x = if neg_lit(b).is_some() { a } else { b };
                    self.put(o, x);
                    o.push_str(" - ");
                    self.put_lit(o, -k);
                    return;
                }
                _ => (a, " + ", b),
            },
            Node::Sub(a, b) => (a, " - ", b),
            Node::Mul(a, b) => (a, " * ", b),
            Node::Div(a, b) => (a, " / ", b),
            Node::Neg(a) => {
                o.push('-');
                self.put(o, a);
                return;
            }
            _ => unreachable!("an arithmetic operation"),
        };
        self.put(o, a);
        o.push_str(op);
        self.put(o, b);
    }

    /// The local bound to the node of this shape, if the function computes it. The graph is
    /// hash-consed, so the sibling exists iff some scheduled node has this shape.
    fn name_of(&self, node: Node) -> Option<&str> {
        self.g
            .find(node)
            .and_then(|id| self.names.get(&id))
            .map(String::as_str)
    }
}
