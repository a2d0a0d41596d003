//! An unrolled LDLᵀ factorization of the symbolic mass matrix, for M⁻¹ and forward dynamics
//! without ever forming a symbolic inverse.

use crate::expr::{Graph, Id};

/// `M = L D Lᵀ` with unit lower-triangular L, as expression handles.
#[derive(Debug, Clone)]
pub struct Ldl {
    n: usize,
    /// Strictly lower part of L, row-major n×n (upper entries unused).
    l: Vec<Id>,
    /// `1 / D_j`.
    dinv: Vec<Id>,
}

impl Ldl {
    /// Factors the row-major symmetric `m`.
    pub fn factor(g: &mut Graph, m: &[Id], n: usize) -> Ldl {
        let zero = g.zero();
        let mut l = vec![zero; n * n];
        // y[i][k] = L_ik · D_k, reused by every later row.
        let mut y = vec![zero; n * n];
        let mut d = vec![zero; n];
        let mut dinv = vec![zero; n];
        for j in 0..n {
            let terms: Vec<Id> = (0..j).map(|k| g.mul(y[j * n + k], l[j * n + k])).collect();
            let s = g.sum(&terms);
            d[j] = g.sub(m[j * n + j], s);
            let one = g.one();
            dinv[j] = g.div(one, d[j]);
            for i in j + 1..n {
                let terms: Vec<Id> = (0..j).map(|k| g.mul(y[i * n + k], l[j * n + k])).collect();
                let s = g.sum(&terms);
                let num = g.sub(m[i * n + j], s);
                y[i * n + j] = num;
                l[i * n + j] = g.mul(num, dinv[j]);
            }
        }
        Ldl { n, l, dinv }
    }

    /// The factors packed row-major n×n: `L_ij` below the diagonal, `1 / D_j` on it (what
    /// the run time's `ldl_solve` takes).
    pub fn packed(&self, g: &mut Graph) -> Vec<Id> {
        let n = self.n;
        let zero = g.zero();
        (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                match i.cmp(&j) {
                    std::cmp::Ordering::Greater => self.l[k],
                    std::cmp::Ordering::Equal => self.dinv[i],
                    std::cmp::Ordering::Less => zero,
                }
            })
            .collect()
    }

    /// `M⁻¹ = L⁻ᵀ D⁻¹ L⁻¹`, row-major, symmetric entries shared.
    pub fn inverse(&self, g: &mut Graph) -> Vec<Id> {
        let n = self.n;
        let zero = g.zero();
        let one = g.one();
        // X = L⁻¹ (unit lower triangular), by forward substitution on the identity.
        let mut x = vec![zero; n * n];
        for c in 0..n {
            x[c * n + c] = one;
            for r in c + 1..n {
                let terms: Vec<Id> = (c..r)
                    .map(|k| g.mul(self.l[r * n + k], x[k * n + c]))
                    .collect();
                let s = g.sum(&terms);
                x[r * n + c] = g.neg(s);
            }
        }
        let mut out = vec![zero; n * n];
        for i in 0..n {
            for j in i..n {
                // (Xᵀ D⁻¹ X)_ij = Σ_{k ≥ j} X_ki X_kj / D_k
                let terms: Vec<Id> = (j..n)
                    .map(|k| {
                        // X_ki / D_k is shared by the whole row i.
                        let t = g.mul(x[k * n + i], self.dinv[k]);
                        g.mul(t, x[k * n + j])
                    })
                    .collect();
                let e = g.sum(&terms);
                out[i * n + j] = e;
                out[j * n + i] = e;
            }
        }
        out
    }

    /// Solves `M x = b` by forward substitution, scaling and back substitution.
    pub fn solve(&self, g: &mut Graph, b: &[Id]) -> Vec<Id> {
        let n = self.n;
        let mut z = b.to_vec();
        for i in 0..n {
            let terms: Vec<Id> = (0..i).map(|k| g.mul(self.l[i * n + k], z[k])).collect();
            let s = g.sum(&terms);
            z[i] = g.sub(b[i], s);
        }
        for (zi, &di) in z.iter_mut().zip(&self.dinv) {
            *zi = g.mul(*zi, di);
        }
        for i in (0..n).rev() {
            let terms: Vec<Id> = (i + 1..n).map(|k| g.mul(self.l[k * n + i], z[k])).collect();
            let s = g.sum(&terms);
            z[i] = g.sub(z[i], s);
        }
        z
    }
}
