//! Physically consistent standard parameters for identified base parameters.
//!
//! Only π_b = K π is identified; a model needs a full π. This finds the π closest to the robot
//! file's nominal one that reproduces π_b *and* is physically consistent link by link: the
//! pseudo-inertia matrix (Wensing, Kim and Slotine, "Linear matrix inequalities for physically
//! consistent inertial parameter identification", IEEE RA-L 2017)
//!
//! `J = [[Σ, h], [hᵀ, m]]`, `Σ = ½ tr(I_o) 1 − I_o`,
//!
//! is positive semi-definite. J ⪰ 0 is exactly "some mass distribution has these moments": it
//! implies m ≥ 0, the inertia about the centre of mass positive semi-definite, and the triangle
//! inequality of its principal moments.
//!
//! Method. Distances are measured on J (the Frobenius norm of each link's J: kg, kg·m and kg·m²
//! mixed, which for arm-sized links weighs all three alike), so that the answer is the projection
//! of the nominal π onto `{K π = π_b} ∩ {every J ⪰ 0}` in one inner product:
//!
//! 1. the closed-form minimum-norm correction of the nominal π onto `{K π = π_b}` (the
//!    pseudo-inverse of K in these coordinates); if every link is consistent there, that is the
//!    projection ([`FitMethod::MinimumNorm`]);
//! 2. otherwise a log-det barrier method on the affine set's null space (`physical/barrier.rs`):
//!    phase I finds a strictly consistent point, phase II moves it to the projection along the
//!    central path; the result is on the affine set to rounding and strictly consistent
//!    ([`FitMethod::Barrier`]);
//! 3. if phase I shows that no strictly consistent π reproduces π_b (noisy identified π_b
//!    often are so), Dykstra's alternating projections between the affine set and the
//!    consistent set (aiming [`FLOOR`] inside it) give the best effort: the consistent point
//!    nearest the affine set, returned consistent, with the residual `|K π − π_b| / |π_b|`
//!    saying what consistency costs ([`FitMethod::Projections`]).
//!
//! Every path ends in finite numbers: the inputs are checked, the projections are clipped
//! eigen-decompositions, and the barrier method stays strictly inside the consistent set.

mod barrier;

use nalgebra::{DMatrix, DVector, Matrix4, SymmetricEigen};
use serde::Serialize;

use crate::BaseRegressor;

/// How far inside the consistent set the projections aim, relative to the largest link's
/// pseudo-inertia: the smallest eigenvalue of an adjusted link's J ends up between 0 and this.
pub(crate) const FLOOR: f64 = 1e-6;

/// Dykstra iterations between checks that the consistent iterate still moves.
const STALL_CHECK: usize = 1000;

/// Most Dykstra iterations.
pub(crate) const MAX_ITERATIONS: usize = 20_000;

/// A physically consistent π for identified base parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicalFit {
    /// The standard parameters (10 n, link by link: `m, m·c, I_o` in the crate's order).
    pub pi: Vec<f64>,
    /// `|K π − π_b| / |π_b|` (absolute when π_b = 0): 0 up to rounding when π_b is reproduced.
    pub residual: f64,
    /// How π was found.
    pub method: FitMethod,
    /// Newton steps of the barrier method, or iterations of the projections (0 for the
    /// minimum-norm correction).
    pub iterations: usize,
    /// Whether an exactly reproducing consistent π was found (else the best effort above).
    pub converged: bool,
    /// Per link, how far from consistent the nominal and the corrected parameters were.
    pub links: Vec<LinkFit>,
}

/// Which step of [`physical_parameters`] gave the answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum FitMethod {
    /// The minimum-norm correction of the nominal π was consistent.
    MinimumNorm,
    /// The barrier method found the consistent π nearest the nominal one.
    Barrier,
    /// No strictly consistent π reproduces π_b: Dykstra's projections' best effort.
    Projections,
}

/// One link's consistency before and after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkFit {
    /// Smallest eigenvalue of the nominal π's pseudo-inertia J (negative: inconsistent).
    pub nominal_min_eigenvalue: f64,
    /// The same after the minimum-norm correction to π_b.
    pub corrected_min_eigenvalue: f64,
    /// Whether the consistency projection changed this link (its corrected J was not PSD).
    pub adjusted: bool,
}

/// Why no fit was attempted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhysicalError {
    /// π_b's length is not the robot's base-parameter count.
    #[error("{found} base parameters given, the robot has {expected}")]
    Length {
        /// Given.
        found: usize,
        /// Expected.
        expected: usize,
    },
    /// A base parameter is NaN or infinite.
    #[error("base parameter {} is not finite ({value:?})", .index + 1)]
    NotFinite {
        /// Its index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The robot's nominal π or K has the wrong length or a non-finite value.
    #[error("the robot's parameters or base map are malformed: {0}")]
    Robot(&'static str),
}

/// Finds a physically consistent π with K π = π_b closest to the robot's nominal π (see the
/// module documentation).
pub fn physical_parameters(
    robot: &dyn BaseRegressor,
    pi_b: &[f64],
) -> Result<PhysicalFit, PhysicalError> {
    let geometry = Geometry::new(robot, pi_b)?;
    let n = robot.dof();
    let nominal = to_j(robot.parameters());
    let target = DVector::from_column_slice(pi_b);
    let corrected = geometry.onto_affine(&nominal);
    let scale = (0..n)
        .map(|i| link_matrix(&nominal, i).norm())
        .fold(1e-300, f64::max);
    let floor = FLOOR * scale;
    let links: Vec<LinkFit> = (0..n)
        .map(|i| {
            let c = min_eigenvalue(&link_matrix(&corrected, i));
            LinkFit {
                nominal_min_eigenvalue: min_eigenvalue(&link_matrix(&nominal, i)),
                corrected_min_eigenvalue: c,
                adjusted: c < 0.0,
            }
        })
        .collect();
    let (j, method, iterations, converged) = if !links.iter().any(|l| l.adjusted) {
        (corrected, FitMethod::MinimumNorm, 0, true)
    } else if let Some((j, steps)) =
        barrier::interior_projection(&corrected, &geometry.null, n, scale)
    {
        (j, FitMethod::Barrier, steps, true)
    } else {
        let (j, it, ok) = dykstra(&geometry, &nominal, n, floor);
        (j, FitMethod::Projections, it, ok)
    };
    let pi = from_j(&j, n);
    let k = &geometry.k;
    let resid = (k * DVector::from_column_slice(&pi) - &target).norm();
    let norm = target.norm();
    let residual = if norm > 0.0 { resid / norm } else { resid };
    Ok(PhysicalFit {
        pi,
        residual,
        method,
        iterations,
        converged,
        links,
    })
}

/// Dykstra's alternating projections from `start` between the affine set and the links'
/// `J ⪰ floor·1`; returns the point, the iterations and whether the affine iterate became
/// consistent (J ⪰ 0). Aiming a hair inside the consistent set (`floor` > 0) is what makes the
/// affine iterate, which approaches from outside, land inside it after finitely many steps.
fn dykstra(
    g: &Geometry,
    start: &DVector<f64>,
    n: usize,
    floor: f64,
) -> (DVector<f64>, usize, bool) {
    let mut y = start.clone();
    let mut p = DVector::zeros(start.len());
    let mut q = DVector::zeros(start.len());
    let mut last_gap = f64::INFINITY;
    for it in 1..=MAX_ITERATIONS {
        let a = g.onto_affine(&(&y + &p));
        if (0..n).all(|i| min_eigenvalue(&link_matrix(&a, i)) >= 0.0) {
            return (a, it, true);
        }
        p = &y + &p - &a;
        let next = onto_consistent(&(&a + &q), n, floor);
        q = &a + &q - &next;
        y = next;
        // When the sets do not meet, the consistent iterate's distance to the affine set
        // settles while the corrections grow without bound: stop once the gap has settled.
        if it % STALL_CHECK == 0 {
            let gap = g.gap(&y);
            if (last_gap - gap).abs() <= 1e-6 * gap {
                return (onto_consistent(&y, n, 0.0), it, false);
            }
            last_gap = gap;
        }
    }
    (onto_consistent(&y, n, 0.0), MAX_ITERATIONS, false)
}

/// K in J coordinates and the projection onto `{K π = π_b}` there.
struct Geometry {
    /// K in π coordinates (for the residual).
    k: DMatrix<f64>,
    /// K in J coordinates.
    kj: DMatrix<f64>,
    /// Its pseudo-inverse.
    kj_pinv: DMatrix<f64>,
    /// An orthonormal basis of its null space (columns).
    null: DMatrix<f64>,
    target: DVector<f64>,
}

impl Geometry {
    fn new(robot: &dyn BaseRegressor, pi_b: &[f64]) -> Result<Geometry, PhysicalError> {
        let (n, b) = (robot.dof(), robot.base_count());
        if pi_b.len() != b {
            return Err(PhysicalError::Length {
                found: pi_b.len(),
                expected: b,
            });
        }
        if let Some(index) = pi_b.iter().position(|v| !v.is_finite()) {
            return Err(PhysicalError::NotFinite {
                index,
                value: pi_b[index],
            });
        }
        let (pi, km) = (robot.parameters(), robot.base_map());
        if pi.len() != 10 * n || km.len() != b * 10 * n {
            return Err(PhysicalError::Robot("lengths are not 10 n and b × 10 n"));
        }
        if pi.iter().chain(km).any(|v| !v.is_finite()) {
            return Err(PhysicalError::Robot("a value is not finite"));
        }
        let k = DMatrix::from_row_slice(b, 10 * n, km);
        // π = T j per link: the columns of T are the π of each unit J coordinate.
        let t = DMatrix::from_fn(10, 10, |r, c| {
            let mut e = [0.0; 10];
            e[c] = 1.0;
            link_from_j(&e)[r]
        });
        let mut kj = DMatrix::zeros(b, 10 * n);
        for i in 0..n {
            let block = k.columns(10 * i, 10) * &t;
            kj.columns_mut(10 * i, 10).copy_from(&block);
        }
        let smax = kj.singular_values().max();
        let kj_pinv = kj
            .clone()
            .pseudo_inverse(1e-12 * smax.max(1e-300))
            .map_err(|_| PhysicalError::Robot("K has no pseudo-inverse"))?;
        let null = null_space(&kj);
        Ok(Geometry {
            k,
            kj,
            kj_pinv,
            null,
            target: DVector::from_column_slice(pi_b),
        })
    }

    /// `|K π − π_b|` in J coordinates.
    fn gap(&self, x: &DVector<f64>) -> f64 {
        (&self.kj * x - &self.target).norm()
    }

    fn onto_affine(&self, x: &DVector<f64>) -> DVector<f64> {
        x + &self.kj_pinv * (&self.target - &self.kj * x)
    }
}

/// The eigenvectors of `KᵀK` whose eigenvalues vanish (at most 1e-12 of the largest): the
/// directions that leave π_b unchanged.
fn null_space(k: &DMatrix<f64>) -> DMatrix<f64> {
    let e = SymmetricEigen::new(k.transpose() * k);
    let top = e.eigenvalues.max().max(1e-300);
    let keep: Vec<usize> = (0..e.eigenvalues.len())
        .filter(|&i| e.eigenvalues[i] <= 1e-12 * top)
        .collect();
    DMatrix::from_fn(k.ncols(), keep.len(), |r, c| e.eigenvectors[(r, keep[c])])
}

/// The J coordinates of one link, scaled so that their Euclidean norm is J's Frobenius norm:
/// `[Σxx, Σyy, Σzz, m, √2 Σxy, √2 Σxz, √2 Σyz, √2 hx, √2 hy, √2 hz]`.
fn link_to_j(p: &[f64]) -> [f64; 10] {
    let [m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz] =
        [p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9]];
    let half = 0.5 * (ixx + iyy + izz);
    let r2 = std::f64::consts::SQRT_2;
    [
        half - ixx,
        half - iyy,
        half - izz,
        m,
        -r2 * ixy,
        -r2 * ixz,
        -r2 * iyz,
        r2 * hx,
        r2 * hy,
        r2 * hz,
    ]
}

/// The inverse of [`link_to_j`]: `I_o = tr(Σ) 1 − Σ`.
fn link_from_j(j: &[f64]) -> [f64; 10] {
    let r2 = std::f64::consts::SQRT_2;
    let tr = j[0] + j[1] + j[2];
    [
        j[3],
        j[7] / r2,
        j[8] / r2,
        j[9] / r2,
        tr - j[0],
        -j[4] / r2,
        tr - j[1],
        -j[5] / r2,
        -j[6] / r2,
        tr - j[2],
    ]
}

fn to_j(pi: &[f64]) -> DVector<f64> {
    DVector::from_iterator(pi.len(), pi.chunks(10).flat_map(link_to_j))
}

fn from_j(j: &DVector<f64>, n: usize) -> Vec<f64> {
    (0..n)
        .flat_map(|i| link_from_j(&j.as_slice()[10 * i..10 * i + 10]))
        .collect()
}

/// Link `i`'s pseudo-inertia matrix from the J coordinates.
fn link_matrix(j: &DVector<f64>, i: usize) -> Matrix4<f64> {
    let v = &j.as_slice()[10 * i..10 * i + 10];
    let r2 = std::f64::consts::SQRT_2;
    let (sxy, sxz, syz) = (v[4] / r2, v[5] / r2, v[6] / r2);
    let (hx, hy, hz) = (v[7] / r2, v[8] / r2, v[9] / r2);
    Matrix4::new(
        v[0], sxy, sxz, hx, //
        sxy, v[1], syz, hy, //
        sxz, syz, v[2], hz, //
        hx, hy, hz, v[3],
    )
}

fn min_eigenvalue(m: &Matrix4<f64>) -> f64 {
    SymmetricEigen::new(*m).eigenvalues.min()
}

/// Each link's J with its eigenvalues below `floor` raised to it (the Frobenius-nearest matrix
/// with `J ⪰ floor·1`).
fn onto_consistent(j: &DVector<f64>, n: usize, floor: f64) -> DVector<f64> {
    let mut out = j.clone();
    let r2 = std::f64::consts::SQRT_2;
    for i in 0..n {
        let e = SymmetricEigen::new(link_matrix(j, i));
        if e.eigenvalues.min() >= floor {
            continue;
        }
        let d = Matrix4::from_diagonal(&e.eigenvalues.map(|x| x.max(floor)));
        let m = e.eigenvectors * d * e.eigenvectors.transpose();
        let v = &mut out.as_mut_slice()[10 * i..10 * i + 10];
        v.copy_from_slice(&[
            m[(0, 0)],
            m[(1, 1)],
            m[(2, 2)],
            m[(3, 3)],
            r2 * m[(0, 1)],
            r2 * m[(0, 2)],
            r2 * m[(1, 2)],
            r2 * m[(0, 3)],
            r2 * m[(1, 3)],
            r2 * m[(2, 3)],
        ]);
    }
    out
}
