//! Mimic joints in the expansion: the chain ([`Model::chain`], every moving joint a coordinate)
//! is expanded at expressions of the robot's coordinates, `q_chain = A q + b`,
//! `q̇_chain = A q̇`, `q̈_chain = A q̈`, and its quantities are reduced by A: forces `Aᵀ f`,
//! the mass matrix `Aᵀ M A`, Jacobians `J A`. Everything the graph differentiates with respect
//! to q (G, C, ∂τ/∂q, J̇ q̇) then is the reduced system's by the chain rule through the
//! expressions.
//!
//! Without mimic joints every function here returns its argument unchanged (no node is
//! added), so the generated code of such a robot is what it was.

use crate::expr::{Graph, Id};
use crate::model::{Coupling, Model};

use super::rnea_derivatives::RneaDerivatives;

/// `A x + b` (or `A x` with `offset` false) as expressions of the coordinates' `x`: a chain
/// joint with multiplier 1 and no offset is the coordinate's own node, so the chain's
/// sin/cos of it are shared.
pub fn chain_values(g: &mut Graph, model: &Model, x: &[Id], offset: bool) -> Vec<Id> {
    let Some(a) = model.coupling() else {
        return x.to_vec();
    };
    a.rows()
        .iter()
        .map(|r| {
            let v = x[r.source];
            let scaled = if r.multiplier == 1.0 {
                v
            } else {
                let k = g.c(r.multiplier);
                g.mul(k, v)
            };
            if offset && r.offset != 0.0 {
                let o = g.c(r.offset);
                g.add(scaled, o)
            } else {
                scaled
            }
        })
        .collect()
}

/// `Σ_k A_k,source · x_k` over the chain joints `k` that follow each coordinate: the entries
/// `terms(k)` of chain joint k, gathered into one sum per coordinate.
fn gather(g: &mut Graph, a: &Coupling, terms: impl Fn(usize) -> Id) -> Vec<Id> {
    let mut sums: Vec<Vec<Id>> = vec![Vec::new(); a.dof()];
    for (k, r) in a.rows().iter().enumerate() {
        let t = terms(k);
        let t = if r.multiplier == 1.0 {
            t
        } else {
            let m = g.c(r.multiplier);
            g.mul(m, t)
        };
        sums[r.source].push(t);
    }
    sums.iter().map(|s| g.sum(s)).collect()
}

/// `Aᵀ f` of a chain vector `f` (generalized forces).
pub fn forces(g: &mut Graph, model: &Model, f: &[Id]) -> Vec<Id> {
    match model.coupling() {
        None => f.to_vec(),
        Some(a) => gather(g, a, |k| f[k]),
    }
}

/// `Aᵀ Y` of the row-major chain matrix `y` (one row per chain joint, `cols` columns): the
/// rows of a regressor in the coordinates.
pub fn rows(g: &mut Graph, model: &Model, y: &[Id], cols: usize) -> Vec<Id> {
    let Some(a) = model.coupling() else {
        return y.to_vec();
    };
    let per_col: Vec<Vec<Id>> = (0..cols)
        .map(|c| gather(g, a, |k| y[k * cols + c]))
        .collect();
    (0..a.dof())
        .flat_map(|i| per_col.iter().map(move |col| col[i]))
        .collect()
}

/// `Aᵀ M A` of the row-major chain matrix `m` (symmetric; the result's symmetric entries are
/// the same node).
pub fn congruence(g: &mut Graph, model: &Model, m: &[Id]) -> Vec<Id> {
    let Some(a) = model.coupling() else {
        return m.to_vec();
    };
    let nc = a.chain_len();
    // M A, column by column: (M A)_{k, j} = Σ_l M_kl A_lj.
    let ma: Vec<Vec<Id>> = (0..nc).map(|k| gather(g, a, |l| m[k * nc + l])).collect();
    let n = a.dof();
    let mut out = vec![g.zero(); n * n];
    for j in 0..n {
        let col = gather(g, a, |k| ma[k][j]);
        for i in j..n {
            out[i * n + j] = col[i];
            out[j * n + i] = col[i];
        }
    }
    out
}

/// `X A` of a row-major matrix with one column per chain joint (`rows` rows): a Jacobian in
/// the coordinates.
pub fn columns(g: &mut Graph, model: &Model, x: &[Id], rows: usize) -> Vec<Id> {
    let Some(a) = model.coupling() else {
        return x.to_vec();
    };
    let nc = a.chain_len();
    (0..rows)
        .flat_map(|r| gather(g, a, |k| x[r * nc + k]))
        .collect()
}

/// The viscous friction each coordinate feels per unit of its rate: `(Aᵀ diag(viscous) A)ᵢᵢ
/// = Σ m² viscous` over the chain joints that follow it (the product is diagonal, each chain
/// joint following one coordinate).
pub fn viscous(model: &Model) -> Vec<f64> {
    let chain = model.chain().joints();
    let Some(a) = model.coupling() else {
        return chain.iter().map(|j| j.drive.viscous).collect();
    };
    let mut v = vec![0.0; a.dof()];
    for (r, j) in a.rows().iter().zip(chain) {
        v[r.source] += r.multiplier * r.multiplier * j.drive.viscous;
    }
    v
}

/// `Aᵀ J A` of the chain's inverse-dynamics Jacobians: the coordinates' (q_chain = A q + b and
/// q̇_chain = A q̇, τ = Aᵀ τ_chain).
pub fn jacobians(g: &mut Graph, model: &Model, j: RneaDerivatives) -> RneaDerivatives {
    let Some(a) = model.coupling() else {
        return j;
    };
    let (nc, n) = (a.chain_len(), a.dof());
    let mut reduce = |m: &[Id]| {
        let left = rows(g, model, m, nc);
        columns(g, model, &left, n)
    };
    RneaDerivatives {
        dtau_dq: reduce(&j.dtau_dq),
        dtau_dqd: reduce(&j.dtau_dqd),
    }
}
