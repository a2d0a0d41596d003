//! Base parameters: the linear combinations of the standard parameters π that the torques
//! determine, `τ = Y π = Y_b π_b` with `π_b = K π`.
//!
//! Found numerically, as SymPyBotics and Gautier's method do: the symbolic regressor is
//! evaluated at [`STATES`] pseudo-random states (a fixed seed, so generation is reproducible),
//! the stacked columns are scaled to unit norm, and a Gram–Schmidt pass in the natural order of
//! π (body 1 to n, `m, m·c, I` within a body) keeps each column whose component outside the span
//! of the columns kept so far exceeds [`TOLERANCE`]. Keeping the earliest independent columns
//! regroups each distal parameter into proximal ones (`Izz1 + Iyy2 + …`), the familiar form of
//! Khalil's closed-form rules. Each dropped column is then written in the kept ones by least
//! squares (a Householder QR of the kept columns); those coefficients are K.
//!
//! The base set depends on the geometry only (joint axes, offsets, gravity's direction), never
//! on the inertial figures, so the states need not be physical: positions uniform within the
//! limits (±π where a joint has none) and velocities and accelerations uniform in ±2.

use nalgebra::DMatrix;

use crate::expr::{Graph, Id};
use crate::model::Model;
use crate::model::parameters::parameter_name;

/// Number of states whose regressors are stacked.
pub const STATES: usize = 100;

/// Smallest relative norm of the new part of a column (unit-scaled) for it to count as
/// independent. Exact dependencies leave ~1e-15 (rounding, including that of `cos(π/2)` in a
/// DH table); the weakest genuine independence of a real arm is many orders above 1e-8.
pub const TOLERANCE: f64 = 1e-8;

/// Scaled coefficients of K below this are rounding and set to zero.
const NEGLIGIBLE: f64 = 1e-10;

/// The base parameters of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseParameters {
    /// Number of standard parameters (10n).
    pub standard: usize,
    /// The columns of Y that form Y_b, ascending (indices into π).
    pub columns: Vec<usize>,
    /// K, b × 10n row-major: `π_b = K π`. Row r has 1 at `columns[r]` and the regrouping
    /// coefficients of the dropped parameters.
    pub map: Vec<f64>,
    /// Each base parameter written out, e.g. `Izz1 + Iyy2 + 0.0324·m3`.
    pub names: Vec<String>,
}

impl BaseParameters {
    /// Number of base parameters b.
    pub fn count(&self) -> usize {
        self.columns.len()
    }

    /// `π_b = K π`.
    pub fn reduce(&self, pi: &[f64]) -> Vec<f64> {
        self.map
            .chunks(self.standard)
            .map(|row| row.iter().zip(pi).map(|(k, p)| k * p).sum())
            .collect()
    }
}

/// The regressor `y` (row-major n × 10n roots in `g`) stacked over [`STATES`] states.
fn stacked(g: &Graph, model: &Model, y: &[Id]) -> DMatrix<f64> {
    let n = model.dof();
    // Ten columns per body of the chain (a mimic joint's body has its own, its joint no row).
    let cols = y.len() / n;
    // The runtime's seeded generator: the base set must not depend on anything but the model.
    let mut rng = symdyn_runtime::rng::SplitMix64::new(0x005E_ED0F_BA5E);
    let mut w = DMatrix::zeros(n * STATES, cols);
    let mut states = vec![vec![0.0; 4 * n]; STATES];
    for inputs in &mut states {
        for (i, j) in model.joints().iter().enumerate() {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            let (lo, hi) = if lo.is_finite() && hi.is_finite() {
                (lo, hi)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            inputs[i] = rng.uniform(lo, hi);
            inputs[n + i] = rng.uniform(-2.0, 2.0);
            inputs[3 * n + i] = rng.uniform(-2.0, 2.0);
        }
    }
    for (s, values) in g.eval_many(y, &states).iter().enumerate() {
        for r in 0..n {
            for c in 0..cols {
                w[(s * n + r, c)] = values[r * cols + c];
            }
        }
    }
    w
}

/// The columns kept by the Gram–Schmidt pass over the unit-scaled columns of `w`.
fn independent_columns(w: &DMatrix<f64>) -> Vec<usize> {
    let largest = w.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
    let mut kept = Vec::new();
    for (c, col) in w.column_iter().enumerate() {
        let norm = col.norm();
        // A column that rounding alone made non-zero moves no torque at all.
        if norm <= NEGLIGIBLE * largest {
            continue;
        }
        let mut v = col / norm;
        // Twice: one pass of Gram–Schmidt loses orthogonality when columns are nearly parallel.
        for _ in 0..2 {
            for b in &basis {
                let d = b.dot(&v);
                v -= b * d;
            }
        }
        let rest = v.norm();
        if rest > TOLERANCE {
            basis.push(v / rest);
            kept.push(c);
        }
    }
    kept
}

/// `±k·name` in a sum, with k to six significant figures.
fn term(first: bool, k: f64, name: &str) -> String {
    let sign = match (first, k < 0.0) {
        (true, false) => "",
        (true, true) => "−",
        (false, false) => " + ",
        (false, true) => " − ",
    };
    let a = k.abs();
    if (a - 1.0).abs() < 1e-12 {
        return format!("{sign}{name}");
    }
    let decimals = (5 - a.log10().floor() as i32).clamp(0, 17) as usize;
    let text = format!("{a:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    format!("{sign}{text}·{name}")
}

/// The base parameters of `model`, from its symbolic regressor `y` (row-major n × 10n).
pub fn base_parameters(g: &Graph, model: &Model, y: &[Id]) -> BaseParameters {
    let w = stacked(g, model, y);
    let cols = w.ncols();
    let kept = independent_columns(&w);
    let dropped: Vec<usize> = (0..cols).filter(|c| !kept.contains(c)).collect();
    // Columns that rounding alone made non-zero (see `independent_columns`) count as zero.
    let largest = w.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    let scale: Vec<f64> = w
        .column_iter()
        .map(|c| c.norm())
        .map(|s| if s <= NEGLIGIBLE * largest { 0.0 } else { s })
        .collect();
    let unit = |idx: &[usize]| {
        DMatrix::from_fn(w.nrows(), idx.len(), |r, c| {
            let s = scale[idx[c]];
            if s > 0.0 { w[(r, idx[c])] / s } else { 0.0 }
        })
    };
    // Dropped columns in the kept ones: W_K β = W_D, solved through W_K = Q R.
    let qr = unit(&kept).qr();
    let rhs = qr.q().transpose() * unit(&dropped);
    let beta = qr
        .r()
        .solve_upper_triangular(&rhs)
        .unwrap_or_else(|| DMatrix::zeros(kept.len(), dropped.len()));
    let mut map = vec![0.0; kept.len() * cols];
    for (r, &k) in kept.iter().enumerate() {
        map[r * cols + k] = 1.0;
        for (d, &c) in dropped.iter().enumerate() {
            let b = beta[(r, d)];
            if b.abs() > NEGLIGIBLE && scale[c] > 0.0 {
                map[r * cols + c] = b * scale[c] / scale[k];
            }
        }
    }
    let names = map
        .chunks(cols)
        .map(|row| {
            let mut s = String::new();
            for (c, &k) in row.iter().enumerate().filter(|(_, k)| **k != 0.0) {
                s += &term(s.is_empty(), k, &parameter_name(c));
            }
            s
        })
        .collect();
    BaseParameters {
        standard: cols,
        columns: kept,
        map,
        names,
    }
}
