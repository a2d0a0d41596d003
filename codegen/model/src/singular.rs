//! Structurally singular mass matrices: a joint (or a combination of joints) that moves no
//! inertia, whatever the configuration.
//!
//! Detected numerically, independently of the symbolic expansion: M(q) (armature included) by
//! the reference CRBA at [`SAMPLES`] pseudo-random configurations within the joint limits; the
//! model is singular when at every one of them the smallest eigenvalue of M is at most
//! [`RELATIVE_TOLERANCE`] times the largest (or not positive). A configuration-dependent
//! degeneracy (an arm stretched straight) is singular at isolated q only, so it passes at the
//! other samples; a joint that moves only a point mass on its axis, a massless wrist, two
//! coaxial joints with a massless body between them or a subnormal mass fail at every sample.

use nalgebra::{DMatrix, SymmetricEigen};

use crate::{Model, numeric};

/// Configurations sampled.
pub const SAMPLES: usize = 5;

/// `λ_min(M) ≤ RELATIVE_TOLERANCE · λ_max(M)` counts as singular: six orders of magnitude below
/// the ill-conditioning of any real arm (≈ 1e-6 for a 7-DOF wrist), and far above rounding in M
/// (≈ 1e-16 relative).
pub const RELATIVE_TOLERANCE: f64 = 1e-12;

/// Why a model has no forward dynamics: the joints its mass matrix does not move.
#[derive(Debug, Clone, PartialEq)]
pub struct Singularity {
    /// The joints with a significant share (≥ 10 %) of the null vector of M, largest first.
    pub joints: Vec<String>,
    /// Largest `λ_min / λ_max` over the samples.
    pub ratio: f64,
}

impl std::fmt::Display for Singularity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<String> = self.joints.iter().map(|j| format!("`{j}`")).collect();
        write!(
            f,
            "the mass matrix is singular at every configuration (λmin/λmax ≤ {:.1e}): joint(s) {} \
             move no inertia; no M⁻¹ or forward dynamics is generated. Armature on the joint \
             (robot-file key `armature`, or `drives`) makes M regular",
            self.ratio.max(0.0),
            names.join(", ")
        )
    }
}

/// `None` if M(q) is regular at some sampled configuration, else why it is singular.
pub(crate) fn detect(model: &Model) -> Option<Singularity> {
    let n = model.dof();
    let mut ws = numeric::Workspace::new(model);
    let mut m = vec![0.0; n * n];
    // The runtime's seeded generator, so that detection is reproducible.
    let mut rng = symdyn_runtime::rng::SplitMix64::new(0x5EED);
    let mut worst = f64::NEG_INFINITY;
    let mut null = vec![0.0; n];
    for _ in 0..SAMPLES {
        let q: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                let (lo, hi) = if lo < hi { (lo, hi) } else { (-3.0, 3.0) };
                rng.uniform(lo, hi)
            })
            .collect();
        numeric::mass_matrix(model, &mut ws, &q, &mut m).ok()?;
        let eig = SymmetricEigen::new(DMatrix::from_row_slice(n, n, &m));
        let (mut kmin, mut kmax) = (0, 0);
        for k in 0..n {
            if eig.eigenvalues[k] < eig.eigenvalues[kmin] {
                kmin = k;
            }
            if eig.eigenvalues[k] > eig.eigenvalues[kmax] {
                kmax = k;
            }
        }
        let (lmin, lmax) = (eig.eigenvalues[kmin], eig.eigenvalues[kmax]);
        if lmax.is_nan() || lmax <= 0.0 || !lmin.is_finite() {
            return None; // not finite: validation's business, not a structural singularity
        }
        let ratio = lmin / lmax;
        if ratio > RELATIVE_TOLERANCE {
            return None;
        }
        worst = worst.max(ratio);
        for (k, v) in null.iter_mut().enumerate() {
            *v = eig.eigenvectors[(k, kmin)];
        }
    }
    let mut order: Vec<usize> = (0..n).filter(|&k| null[k].abs() >= 0.1).collect();
    order.sort_by(|&a, &b| null[b].abs().total_cmp(&null[a].abs()));
    Some(Singularity {
        joints: order
            .iter()
            .map(|&k| model.joints()[k].name.clone())
            .collect(),
        ratio: worst,
    })
}
