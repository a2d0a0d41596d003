//! The signature and result of an emitted function: argument and result types (f64 or a
//! generic scalar), doc attributes, and the expression that shapes the results.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{FastMap, Graph, Id, Node, Var};

use super::spec::{FnSpec, Output};

/// The public signature: name, docs, arguments and result type.
pub(super) struct Signature {
    pub(super) name: Ident,
    pub(super) docs: Vec<TokenStream>,
    pub(super) args: Vec<TokenStream>,
    pub(super) arg_names: Vec<Ident>,
    pub(super) ret_ty: TokenStream,
}

impl Signature {
    pub(super) fn of(spec: &FnSpec, rt: &TokenStream, generic: bool) -> Signature {
        let scalar = if generic { quote!(S) } else { quote!(f64) };
        let args = spec
            .inputs
            .iter()
            .map(|inp| {
                let name = format_ident!("{}", inp.name);
                let len = Literal::usize_unsuffixed(inp.len);
                quote!(#name: &[#scalar; #len])
            })
            .collect();
        let arg_names = spec
            .inputs
            .iter()
            .map(|inp| format_ident!("{}", inp.name))
            .collect();
        let ret_ty = match spec.output {
            Output::Vector(n) => {
                let n = Literal::usize_unsuffixed(n);
                quote!([#scalar; #n])
            }
            Output::Matrix(n) => {
                let n = Literal::usize_unsuffixed(n);
                quote!([[#scalar; #n]; #n])
            }
            Output::Dynamics(n) => {
                let n = Literal::usize_unsuffixed(n);
                quote!(#rt::Dynamics<#n>)
            }
        };
        // A leading space, so that prettyplease prints `/// text`.
        let docs = spec
            .doc
            .iter()
            .map(|d| {
                let d = format!(" {d}");
                quote!(#[doc = #d])
            })
            .collect();
        Signature {
            name: format_ident!("{}", spec.name),
            docs,
            args,
            arg_names,
            ret_ty,
        }
    }
}

pub(super) fn uses_input(
    ids: &[Id],
    roots: &[Id],
    g: &Graph,
    var_of: &FastMap<Var, (Ident, usize)>,
    arg: &Ident,
) -> bool {
    let is_arg = |x: Id| matches!(g.node(x), Node::Var(v) if &var_of[&v].0 == arg);
    ids.iter().any(|&id| g.node(id).operands().any(is_arg)) || roots.iter().any(|&r| is_arg(r))
}

pub(super) fn shape_result(
    spec: &FnSpec,
    atom: &dyn Fn(Id) -> TokenStream,
    rt: &TokenStream,
) -> TokenStream {
    let vector = |ids: &[Id]| {
        let xs = ids.iter().map(|&i| atom(i));
        quote!([#(#xs),*])
    };
    let matrix = |ids: &[Id], n: usize| {
        let rows = ids.chunks(n).map(vector);
        quote!([#(#rows),*])
    };
    match spec.output {
        Output::Vector(_) => vector(&spec.roots),
        Output::Matrix(n) => matrix(&spec.roots, n),
        Output::Dynamics(n) => {
            let r = &spec.roots;
            let m = matrix(&r[..n * n], n);
            let c = matrix(&r[n * n..2 * n * n], n);
            let gv = vector(&r[2 * n * n..2 * n * n + n]);
            let minv = matrix(&r[2 * n * n + n..], n);
            quote!(#rt::Dynamics { m: #m, c: #c, g: #gv, minv: #minv })
        }
    }
}
