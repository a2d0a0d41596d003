//! Numeric reference dynamics (recursive Newton–Euler) on a validated model.
//!
//! This is the independent check on the symbolic pipeline: it shares nothing with
//! the symbolic expansion of `symdyn-codegen` but the [`Model`], and computes everything by the
//! textbook recursions, in floating point, at one configuration at a time:
//!
//! * inverse dynamics by the recursive Newton–Euler algorithm ([`rnea`]);
//! * the mass matrix by the composite-rigid-body algorithm ([`mass_matrix`]);
//! * the Christoffel Coriolis matrix exactly, by polarising the quadratic velocity term of
//!   RNEA ([`coriolis_matrix`]);
//! * M⁻¹ and forward dynamics through a Cholesky factorisation of M ([`mass_matrix_inverse`],
//!   [`forward_dynamics`]);
//! * the tool pose, its geometric Jacobian and J̇ q̇ from the chain ([`tool_pose`],
//!   [`tool_jacobian`], [`tool_jacobian_dot_qd`]);
//! * derivatives of inverse and forward dynamics by central differences
//!   ([`inverse_dynamics_derivatives`], [`forward_dynamics_derivatives`]);
//! * joint friction F(q̇) and its smooth variant ([`friction`], [`friction_smooth`]); the
//!   armature is part of M (CRBA) and of τ (RNEA);
//! * kinetic and potential energy from the link motion itself, not from M
//!   ([`kinetic_energy`], [`potential_energy`]), so that energy identities test M and G.
//!
//! A chain with mimic joints ([`Model::coupling`]) is computed whole, every moving joint a
//! coordinate, at `q_chain = A q + b` and reduced by A to the independent coordinates
//! (`coupled`): `M = Aᵀ M_chain A`, `τ = Aᵀ τ_chain`, `J = J_chain A`.
//!
//! # Layout
//!
//! In the style of Pinocchio, the constant [`Model`] is kept apart from a [`Workspace`] of
//! preallocated buffers, and every algorithm is a free function taking both:
//!
//! ```
//! # use symdyn_model as model;
//! # use symdyn_model::numeric;
//! # let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../generated/robots/baxter_left.toml");
//! let model = model::load_robot_file(path.as_ref()).unwrap();
//! let mut ws = numeric::Workspace::new(&model);
//! let (q, qd, qdd) = ([0.1; 7], [0.2; 7], [0.3; 7]);
//! let mut tau = [0.0; 7];
//! numeric::rnea(&model, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
//! let mut m = [0.0; 49]; // row-major: m[i * 7 + j] is row i, column j
//! numeric::mass_matrix(&model, &mut ws, &q, &mut m).unwrap();
//! ```
//!
//! The workspace holds only scratch space sized by the number of joints, never model
//! constants, so it cannot go stale: one workspace serves any model with the same number of
//! joints (a scaled or re-gravitated copy, say). After [`Workspace::new`] no function here
//! allocates; argument lengths are checked and reported as [`NumericError`] instead of
//! panicking.
//!
//! # Errors
//!
//! Every function returns [`NumericError::Workspace`] if the workspace was sized for another
//! number of joints and [`NumericError::Length`], naming the parameter, if a slice has the
//! wrong length; nothing is written in either case. The functions that factor M
//! ([`mass_matrix_inverse`], [`forward_dynamics`]) also return
//! [`NumericError::NotPositiveDefinite`], which a validated model can only reach through
//! non-finite inputs or a configuration where the chain degenerates.
//!
//! # Conventions
//!
//! Everything is computed in the base frame. Joint and slice order is the model's, base to tip.
//! Matrices are flat row-major slices of length n², `m[i * n + j]` being row i, column j.
//! Gravity is [`Model::gravity`]; the `*_without_gravity` variants drop it.

mod coupled;
mod derivatives;
mod drive;
mod energy;
mod frames;
mod kernels;
mod linalg;

pub use derivatives::{STEP, forward_dynamics_derivatives, inverse_dynamics_derivatives};
pub use drive::{friction, friction_smooth};
pub use energy::{com_positions, kinetic_energy, link_poses, potential_energy};
pub use frames::{tool_jacobian, tool_jacobian_dot_qd, tool_pose};
pub use linalg::cholesky_in_place;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::{Frame, JointKind, Model};

use coupled::{crba, kinematics, newton_euler};

/// Why a numeric computation was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NumericError {
    /// A slice argument does not have the length the model's number of joints requires.
    #[error("argument `{argument}` has length {found}, expected {expected}")]
    Length {
        /// The parameter name, as in the function signature.
        argument: &'static str,
        /// n for vectors, n² for matrices.
        expected: usize,
        /// The length passed.
        found: usize,
    },
    /// The workspace was built for a model with a different number of joints.
    #[error("the workspace is sized for {workspace} joints but the model has {model}")]
    Workspace {
        /// Joints in the model.
        model: usize,
        /// Joints the workspace was built for.
        workspace: usize,
    },
    /// M(q) is not numerically positive definite (a Cholesky pivot was ≤ 0 or not finite),
    /// usually because q holds NaN or infinite values.
    #[error("the mass matrix is not positive definite (Cholesky pivot {pivot})")]
    NotPositiveDefinite {
        /// Index of the failing pivot.
        pivot: usize,
    },
}

/// Per-body kinematic and dynamic quantities in the base frame, refilled by each call.
///
/// Kept apart from the flat scratch vectors of [`Workspace`] so that the recursions can write
/// here while reading a velocity vector held there.
#[derive(Debug, Clone)]
struct Bodies {
    /// Rotation of body i's frame into the base frame.
    rot: Vec<Matrix3<f64>>,
    /// Origin of body i's frame (on the joint axis) in the base frame.
    pos: Vec<Vector3<f64>>,
    /// Unit joint axis in the base frame.
    axis: Vec<Vector3<f64>>,
    /// Centre of mass in the base frame.
    com: Vec<Vector3<f64>>,
    /// Rotational inertia about the centre of mass, base-frame axes.
    inertia: Vec<Matrix3<f64>>,
    /// Net force on body i (Newton), including the gravity term.
    force: Vec<Vector3<f64>>,
    /// Net moment on body i about its centre of mass (Euler).
    moment: Vec<Vector3<f64>>,
    /// The chain's arguments and results of a model with mimic joints (`coupled`).
    chain: ChainScratch,
}

/// Scratch of the whole chain of a model with mimic joints, sized by its joints (nc): the
/// chain's positions, rates, accelerations, joint forces (nc each), mass matrix (nc²) and a
/// tool Jacobian (6 nc).
#[derive(Debug, Clone)]
struct ChainScratch {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    m: Vec<f64>,
    jacobian: Vec<f64>,
}

/// Preallocated buffers for the algorithms of this module, sized for one number of joints.
///
/// Holds no model constants (see the [module documentation](self)), only scratch space, so its
/// contents between calls mean nothing.
#[derive(Debug, Clone)]
pub struct Workspace {
    n: usize,
    /// The joints of the whole chain (n without mimic joints).
    nc: usize,
    bodies: Bodies,
    /// M, then its Cholesky factor (lower triangle), n².
    m: Vec<f64>,
    /// L⁻¹ for the inverse, n².
    linv: Vec<f64>,
    /// Velocity arguments built for the polarisation in [`coriolis_matrix`], n.
    x: Vec<f64>,
    /// Three n-vectors of RNEA outputs.
    r0: Vec<f64>,
    r1: Vec<f64>,
    r2: Vec<f64>,
    /// Perturbed argument and the two results of a central difference, n each.
    dx: Vec<f64>,
    fplus: Vec<f64>,
    fminus: Vec<f64>,
    /// The differentiated point with revolute angles wrapped, and a torque argument adjusted
    /// for the Coulomb convention, n each (see `derivatives`).
    x0: Vec<f64>,
    tau_adj: Vec<f64>,
}

impl Workspace {
    /// Allocates every buffer the algorithms need for `model` (or any model with as many
    /// joints).
    #[must_use]
    pub fn new(model: &Model) -> Workspace {
        Workspace::sized(model.dof(), model.chain().dof())
    }

    /// Allocates buffers for `n` joints (of a model without mimic joints).
    #[must_use]
    pub fn with_dof(n: usize) -> Workspace {
        Workspace::sized(n, n)
    }

    /// Buffers for `n` coordinates of a chain of `nc` joints.
    fn sized(n: usize, nc: usize) -> Workspace {
        let v3 = vec![Vector3::zeros(); nc];
        let m3 = vec![Matrix3::zeros(); nc];
        // A chain without mimic joints never reads the chain scratch.
        let c = if nc == n { 0 } else { nc };
        Workspace {
            n,
            nc,
            bodies: Bodies {
                rot: m3.clone(),
                pos: v3.clone(),
                axis: v3.clone(),
                com: v3.clone(),
                inertia: m3,
                force: v3.clone(),
                moment: v3,
                chain: ChainScratch {
                    q: vec![0.0; c],
                    qd: vec![0.0; c],
                    qdd: vec![0.0; c],
                    tau: vec![0.0; c],
                    m: vec![0.0; c * c],
                    jacobian: vec![0.0; 6 * c],
                },
            },
            m: vec![0.0; n * n],
            linv: vec![0.0; n * n],
            x: vec![0.0; n],
            r0: vec![0.0; n],
            r1: vec![0.0; n],
            r2: vec![0.0; n],
            dx: vec![0.0; n],
            fplus: vec![0.0; n],
            fminus: vec![0.0; n],
            x0: vec![0.0; n],
            tau_adj: vec![0.0; n],
        }
    }

    /// The number of joints the workspace is sized for.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.n
    }
}

/// Checks that the workspace fits the model, returning n.
fn dof(model: &Model, ws: &Workspace) -> Result<usize, NumericError> {
    let nc = model.chain().dof();
    // A model with mimic joints needs the scratch of its whole chain too.
    let chain_fits = nc == ws.nc && (model.coupling().is_none() || ws.bodies.chain.q.len() == nc);
    if model.dof() == ws.n && chain_fits {
        Ok(ws.n)
    } else {
        Err(NumericError::Workspace {
            model: model.dof(),
            workspace: ws.n,
        })
    }
}

fn check_len(argument: &'static str, found: usize, expected: usize) -> Result<(), NumericError> {
    if found == expected {
        Ok(())
    } else {
        Err(NumericError::Length {
            argument,
            expected,
            found,
        })
    }
}

/// Inverse dynamics with the model's gravity: τ = M(q) q̈ + C(q, q̇) q̇ + G(q), written to `tau`.
pub fn rnea(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), NumericError> {
    rnea_with_gravity(model, ws, model.gravity(), q, qd, qdd, tau)
}

/// Inverse dynamics without gravity: τ = M(q) q̈ + C(q, q̇) q̇, written to `tau`.
pub fn rnea_without_gravity(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), NumericError> {
    rnea_with_gravity(model, ws, Vector3::zeros(), q, qd, qdd, tau)
}

/// Inverse dynamics under an arbitrary gravity vector `gravity` (base frame, m/s²) instead of
/// the model's.
pub fn rnea_with_gravity(
    model: &Model,
    ws: &mut Workspace,
    gravity: Vector3<f64>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("qd", qd.len(), n)?;
    check_len("qdd", qdd.len(), n)?;
    check_len("tau", tau.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    newton_euler(model, &mut ws.bodies, Some(qd), Some(qdd), gravity, tau);
    Ok(())
}

/// The gravity vector G(q) = RNEA(q, 0, 0), written to `g`.
pub fn gravity(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    g: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("g", g.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    newton_euler(model, &mut ws.bodies, None, None, model.gravity(), g);
    Ok(())
}

/// The bias vector C(q, q̇) q̇ + G(q) = RNEA(q, q̇, 0), written to `out`.
pub fn bias(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    out: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("qd", qd.len(), n)?;
    check_len("out", out.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    newton_euler(model, &mut ws.bodies, Some(qd), None, model.gravity(), out);
    Ok(())
}

/// The joint-space mass matrix M(q) by the composite-rigid-body algorithm, row-major into `m`
/// (n², exactly symmetric).
pub fn mass_matrix(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    m: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("m", m.len(), n * n)?;
    kinematics(model, &mut ws.bodies, q);
    crba(model, &mut ws.bodies, m);
    Ok(())
}

/// The Coriolis matrix C(q, q̇) built from Christoffel symbols of the first kind (the one for
/// which Ṁ − 2C is skew-symmetric), row-major into `c` (n²).
///
/// The velocity term c(x) = RNEA(q, x, 0) without gravity is the quadratic form x ↦ C(q, x) x,
/// and the Christoffel C(q, q̇) v is its symmetric bilinear form, so polarisation recovers
/// column j exactly (up to rounding, no finite differences):
/// `C e_j = ½ [c(q̇ + α e_j) − c(q̇) − c(α e_j)] / α`, for any α ≠ 0. That costs 2n + 1
/// velocity passes on one set of kinematics.
pub fn coriolis_matrix(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    c: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("qd", qd.len(), n)?;
    check_len("c", c.len(), n * n)?;
    let alpha = polarisation_step(qd);
    let zero = Vector3::zeros();
    kinematics(model, &mut ws.bodies, q);
    newton_euler(model, &mut ws.bodies, Some(qd), None, zero, &mut ws.r0);
    for j in 0..n {
        ws.x.copy_from_slice(qd);
        ws.x[j] += alpha;
        newton_euler(model, &mut ws.bodies, Some(&ws.x), None, zero, &mut ws.r1);
        ws.x.fill(0.0);
        ws.x[j] = alpha;
        newton_euler(model, &mut ws.bodies, Some(&ws.x), None, zero, &mut ws.r2);
        for i in 0..n {
            c[i * n + j] = 0.5 * (ws.r1[i] - ws.r0[i] - ws.r2[i]) / alpha;
        }
    }
    Ok(())
}

/// The α of the polarisation in [`coriolis_matrix`]: the power of two nearest ‖q̇‖∞.
///
/// With α = 1 the three terms are of size max(|q̇|, 1)² while the result is of size |q̇|, so
/// slow or fast motion would lose relative accuracy to cancellation; with α ~ |q̇| all terms
/// are of the result's size. A power of two keeps the scaling by α itself exact.
fn polarisation_step(qd: &[f64]) -> f64 {
    let size = qd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if size > 0.0 && size.is_finite() {
        // Clamped so that α² neither overflows nor underflows.
        let exponent = size.log2().round().clamp(-400.0, 400.0);
        2f64.powi(exponent as i32)
    } else {
        1.0
    }
}

/// M(q)⁻¹, row-major into `minv` (n², exactly symmetric), through the Cholesky factor L of M:
/// M⁻¹ = L⁻ᵀ L⁻¹.
pub fn mass_matrix_inverse(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    minv: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("minv", minv.len(), n * n)?;
    kinematics(model, &mut ws.bodies, q);
    crba(model, &mut ws.bodies, &mut ws.m);
    linalg::cholesky_in_place(&mut ws.m, n)?;
    linalg::inverse_from_cholesky(&ws.m, n, &mut ws.linv, minv);
    Ok(())
}

/// Forward dynamics with the model's gravity and joint friction F(q̇) ([`friction`]):
/// q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − G(q) − F(q̇)), written to
/// `qdd` (solved by Cholesky, not by forming M⁻¹).
pub fn forward_dynamics(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("qd", qd.len(), n)?;
    check_len("tau", tau.len(), n)?;
    check_len("qdd", qdd.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    newton_euler(
        model,
        &mut ws.bodies,
        Some(qd),
        None,
        model.gravity(),
        &mut ws.r0,
    );
    crba(model, &mut ws.bodies, &mut ws.m);
    linalg::cholesky_in_place(&mut ws.m, n)?;
    drive::friction_into(model, qd, &mut ws.r1);
    for (((a, t), b), fr) in qdd.iter_mut().zip(tau).zip(&ws.r0).zip(&ws.r1) {
        *a = t - b - fr;
    }
    linalg::solve_cholesky_in_place(&ws.m, n, qdd);
    Ok(())
}
