//! Operation counts of three constructions of the Coriolis matrix C(q, q̇), measured on the same
//! expression graph (issue #25, item 3: "a different C construction").
//!
//! `cargo run --release -p symdyn-codegen --example coriolis_ops -- ROBOT.toml…` prints, per
//! robot, the operations of
//!
//! * C by Christoffel symbols from the symbolic M (`dynamics::coriolis`, what `generate`
//!   emits): `C = ½(Ṁ + A − Aᵀ)`, O(n³) partial derivatives of M;
//! * C as half the q̇-Jacobian of the Newton–Euler bias `h(q, q̇) = C(q, q̇) q̇ + G(q)`: h is
//!   quadratic in q̇ with the Christoffel symbols symmetric in their last two indices, so
//!   `∂h_i/∂q̇_j = 2 Σ_k Γ_ijk q̇_k = 2 C_ij`, the same matrix, from an O(n) recursion;
//! * C as half the q̇-Jacobian of τ by the analytic Newton–Euler derivatives
//!   (`Expansion::analytic_jacobians`, in body 1's frame, the cheaper for the 7-joint arms):
//!   an O(n²) construction, a few dot products per entry;
//!
//! alone and together with M, G and M⁻¹ (the `dynamics` function), each shared subexpression
//! counted once. It also checks that the other two are the Christoffel matrix at 100 random
//! states (their largest difference relative to the largest entry), and that they satisfy the
//! Christoffel identity `Ṁ − 2C` skew-symmetric, with Ṁ from the graph's own directional
//! derivative of M.

use std::path::PathBuf;

use symdyn_codegen::dynamics::{GraphInputs, expand, q_var, qd_var};
use symdyn_codegen::expr::{Derivatives, Graph, Id};
use symdyn_runtime::rng::SplitMix64;

/// `½ ∂h/∂q̇`, row-major.
fn half_bias_jacobian(g: &mut Graph, bias: &[Id], n: usize) -> Vec<Id> {
    let half = g.c(0.5);
    let mut c = vec![g.zero(); n * n];
    for j in 0..n {
        let mut d = Derivatives::partial(g, qd_var(n, j));
        for i in 0..n {
            let e = d.of(g, bias[i]);
            c[i * n + j] = g.mul(half, e);
        }
    }
    c
}

/// `Ṁ = Σ_l ∂M/∂q_l q̇_l`, row-major.
fn mass_matrix_rate(g: &mut Graph, m: &[Id], qd: &[Id], n: usize) -> Vec<Id> {
    let mut out = vec![g.zero(); n * n];
    for (l, &qdl) in qd.iter().enumerate() {
        let mut d = Derivatives::partial(g, q_var(l));
        for k in 0..n * n {
            let e = d.of(g, m[k]);
            let t = g.mul(e, qdl);
            out[k] = g.add(out[k], t);
        }
    }
    out
}

fn main() {
    let robots: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    println!(
        "| robot | n | C, Christoffel | C, ½ ∂h/∂q̇ | C, analytic ½ ∂τ/∂q̇ | M + C + G + M⁻¹, Christoffel | with ½ ∂h/∂q̇ | with the analytic C | max rel. difference | max rel. skew(Ṁ − 2C) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for path in &robots {
        let model = symdyn_codegen::model::load_robot_file(path).expect("robot file loads");
        let mut e = expand(&model);
        let n = e.n;
        let bias = e.bias.clone();
        let c_alt = half_bias_jacobian(&mut e.graph, &bias, n);
        let (_, dtau_dqd) = e.analytic_jacobians(&model, 1);
        let half = e.graph.c(0.5);
        let c_analytic: Vec<Id> = dtau_dqd.iter().map(|&d| e.graph.mul(half, d)).collect();
        let (m, qd) = (e.m.clone(), e.qd.clone());
        let mdot = mass_matrix_rate(&mut e.graph, &m, &qd, n);
        let g = &e.graph;
        let four = |c: &[Id]| {
            let roots: Vec<Id> = [&e.m[..], c, &e.g[..], &e.minv[..]].concat();
            g.count(&roots).total()
        };
        let (christoffel, alt) = (g.count(&e.c).total(), g.count(&c_alt).total());
        let analytic = g.count(&c_analytic).total();
        let (d1, s1) = check(&e, &c_alt, &mdot);
        let (d2, s2) = check(&e, &c_analytic, &mdot);
        let (difference, skew) = (d1.max(d2), s1.max(s2));
        let pct = |a: usize, b: usize| 100.0 * (a as f64 / b as f64 - 1.0);
        println!(
            "| {} | {n} | {christoffel} | {alt} ({:+.0} %) | {analytic} ({:+.0} %) | {} | {} ({:+.0} %) | {} ({:+.0} %) | {difference:.1e} | {skew:.1e} |",
            path.file_stem().unwrap_or_default().to_string_lossy(),
            pct(alt, christoffel),
            pct(analytic, christoffel),
            four(&e.c),
            four(&c_alt),
            pct(four(&c_alt), four(&e.c)),
            four(&c_analytic),
            pct(four(&c_analytic), four(&e.c)),
        );
    }
}

/// The largest difference between the Christoffel C and another construction `c_alt`, and the
/// largest entry of `Ṁ − 2C + (Ṁ − 2C)ᵀ` for the other, each relative to the largest |C| (resp. |Ṁ|) entry, over
/// 100 random states with |q| ≤ 3 rad and |q̇| ≤ 3 rad/s.
fn check(e: &symdyn_codegen::dynamics::Expansion, c_alt: &[Id], mdot: &[Id]) -> (f64, f64) {
    let n = e.n;
    let mut rng = SplitMix64::new(7);
    let (mut difference, mut skew) = (0.0f64, 0.0f64);
    for _ in 0..100 {
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let inputs = GraphInputs {
            q: &q,
            qd: &qd,
            ..GraphInputs::default()
        };
        let roots: Vec<Id> = [&e.c[..], c_alt, mdot].concat();
        let v = e.evaluate(&roots, &inputs).expect("one value per joint");
        let (c, alt, md) = (&v[..n * n], &v[n * n..2 * n * n], &v[2 * n * n..]);
        let scale = c.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
        let mscale = md.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
        for k in 0..n * n {
            difference = difference.max((c[k] - alt[k]).abs() / scale);
            let (i, j) = (k / n, k % n);
            let s = (md[k] - 2.0 * alt[k]) + (md[j * n + i] - 2.0 * alt[j * n + i]);
            skew = skew.max(s.abs() / mscale.max(scale));
        }
    }
    (difference, skew)
}
