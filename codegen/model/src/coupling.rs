//! Mimic joints: chain joints whose coordinate follows another chain joint's.
//!
//! A URDF `<mimic joint="J" multiplier="m" offset="o"/>` makes a joint's position `m · q_J + o`.
//! The robot's coordinates are then the independent joints only, and the chain's positions are
//! the affine map `q_chain = A q + b` (A constant: one entry `m` per row, in the column of the
//! mimicked joint; a 1 for an independent joint). Velocities and accelerations follow with A
//! alone, and the dynamics in the independent coordinates is the chain's reduced by A:
//! `M_r = Aᵀ M A`, `C_r = Aᵀ C(A q + b, A q̇) A`, `G_r = Aᵀ G`, `τ_r = Aᵀ τ`, `J_r = J A`.
//!
//! [`Coupling`] holds the map and applies it to numbers (the numeric reference's side); the
//! symbolic expansion applies the same map to expressions on its own.

/// How one joint of the chain moves with the robot's coordinates:
/// `q_chain = multiplier · q[source] + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coordinate {
    /// The robot coordinate (index of the independent joint, 0-based) the joint follows.
    pub source: usize,
    /// The factor on that coordinate (1 for an independent joint; never 0).
    pub multiplier: f64,
    /// The constant added (0 for an independent joint).
    pub offset: f64,
}

/// One mimic coupling as the robot description states it (for reports such as `symdyn stats`).
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The mimicking joint (a chain joint without a coordinate of its own).
    pub joint: String,
    /// The joint it follows (an independent chain joint).
    pub mimicked: String,
    /// `q_joint = multiplier · q_mimicked + offset`.
    pub multiplier: f64,
    /// See `multiplier`.
    pub offset: f64,
}

/// The affine map `q_chain = A q + b` from the robot's coordinates to the chain's joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// One row per chain joint, base first.
    rows: Vec<Coordinate>,
    /// The chain joint of each robot coordinate (the independent joints, base first).
    independent: Vec<usize>,
}

impl Coupling {
    /// The map of `rows` (one per chain joint) onto the coordinates of the chain joints
    /// `independent` (base first). Every `source` indexes `independent`, and an independent
    /// joint's row is its own coordinate with multiplier 1 and offset 0 (the reader guarantees
    /// both).
    pub(crate) fn new(rows: Vec<Coordinate>, independent: Vec<usize>) -> Coupling {
        debug_assert!(rows.iter().all(|r| r.source < independent.len()));
        Coupling { rows, independent }
    }

    /// The chain joint (0-based index in the chain) of each robot coordinate.
    pub fn independent(&self) -> &[usize] {
        &self.independent
    }

    /// One row per chain joint, base first.
    pub fn rows(&self) -> &[Coordinate] {
        &self.rows
    }

    /// The number of chain joints (rows of A).
    pub fn chain_len(&self) -> usize {
        self.rows.len()
    }

    /// The number of robot coordinates (columns of A).
    pub fn dof(&self) -> usize {
        self.independent.len()
    }

    /// The chain's positions `A q + b` of the coordinates `q`, into `out` (one per chain joint).
    pub fn positions(&self, q: &[f64], out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.rows) {
            *o = r.multiplier * q[r.source] + r.offset;
        }
    }

    /// The chain's rates `A v` of coordinate rates `v` (velocities or accelerations).
    pub fn rates(&self, v: &[f64], out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.rows) {
            *o = r.multiplier * v[r.source];
        }
    }

    /// `Aᵀ f` of a chain vector `f` (generalized forces), into `out` (one per coordinate).
    pub fn forces(&self, f: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (r, v) in self.rows.iter().zip(f) {
            out[r.source] += r.multiplier * v;
        }
    }

    /// `Aᵀ X A` of a row-major chain matrix `x` (nc × nc), into row-major `out` (n × n).
    pub fn congruence(&self, x: &[f64], out: &mut [f64]) {
        let (nc, n) = (self.rows.len(), self.dof());
        out.fill(0.0);
        for (a, ra) in self.rows.iter().enumerate() {
            for (b, rb) in self.rows.iter().enumerate() {
                out[ra.source * n + rb.source] += ra.multiplier * x[a * nc + b] * rb.multiplier;
            }
        }
    }

    /// `X A` of a row-major matrix `x` with one column per chain joint (`rows` rows), into
    /// row-major `out` (`rows` × n): a Jacobian in the robot's coordinates.
    pub fn columns(&self, x: &[f64], rows: usize, out: &mut [f64]) {
        let (nc, n) = (self.rows.len(), self.dof());
        out.fill(0.0);
        for i in 0..rows {
            for (b, rb) in self.rows.iter().enumerate() {
                out[i * n + rb.source] += x[i * nc + b] * rb.multiplier;
            }
        }
    }
}
