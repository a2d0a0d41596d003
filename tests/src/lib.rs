//! Shared helpers for the cross-crate tests.
//!
//! Everything here is independent of the code under test: a seeded PRNG, state sampling,
//! error norms, the Pinocchio fixture, and the closed-form dynamics of a planar two-link arm.

use std::path::{Path, PathBuf};

use symdyn_generated::AnyRobot;
use symdyn_model::{Model, load_robot_file};

pub mod lagrangian;

/// The robots compiled by `tests/build.rs` through `symdyn_codegen::Builder`: the planar
/// two-link arm and the point-mass UR5 fixtures.
///
/// The point-mass UR5 has a singular mass matrix: it implements `InverseDynamics<6>` but not
/// `Robot<6>`, so it cannot be given to anything that needs forward dynamics:
///
/// ```compile_fail
/// fn simulate<R: symdyn_runtime::Robot<6>>(_: &R) {}
/// simulate(&symdyn_tests::planar::ur5_point_mass::Ur5PointMass);
/// ```
///
/// while the same arm with armature can (and both have inverse dynamics):
///
/// ```
/// fn simulate<R: symdyn_runtime::Robot<6>>(_: &R) {}
/// fn control<R: symdyn_runtime::InverseDynamics<6>>(_: &R) {}
/// simulate(&symdyn_tests::planar::ur5_point_mass_armature::Ur5PointMassArmature);
/// control(&symdyn_tests::planar::ur5_point_mass_armature::Ur5PointMassArmature);
/// control(&symdyn_tests::planar::ur5_point_mass::Ur5PointMass);
/// ```
///
/// The planar two-link arm compiled by `tests/build.rs` through `symdyn_codegen::Builder`
/// (runtime `::symdyn_generated`): `planar::planar_two_link::mass_matrix`, `planar::ROBOTS`, ...
pub mod planar {
    include!(concat!(env!("OUT_DIR"), "/robots.rs"));
}

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The symdyn-generated crate folder (what `AnyRobot::source` is relative to).
pub fn generated_dir() -> PathBuf {
    workspace_root().join("generated")
}

/// Loads the robot file a compiled-in robot was generated from.
pub fn load_model(r: &dyn AnyRobot) -> Model {
    let path = generated_dir().join(r.source());
    load_robot_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every compiled-in robot with its model. Fails if the registry is empty (a test over no
/// robots would pass vacuously).
pub fn robots() -> Vec<(&'static dyn AnyRobot, Model)> {
    assert!(
        !symdyn_generated::ROBOTS.is_empty(),
        "symdyn_generated::ROBOTS is empty"
    );
    symdyn_generated::ROBOTS
        .iter()
        .map(|&r| {
            let m = load_model(r);
            assert_eq!(
                m.dof(),
                r.dof(),
                "{}: DOF of compiled code vs robot file",
                r.name()
            );
            assert_eq!(m.name(), r.name(), "{}: name vs robot file", r.name());
            (r, m)
        })
        .collect()
}

pub use symdyn_test_support::Rng;

/// Each state rounded to single precision (the inputs of the f32 functions and batches).
pub fn f32s<const N: usize>(x: &[[f64; N]]) -> Vec<[f32; N]> {
    x.iter().map(|s| s.map(|v| v as f32)).collect()
}

/// One random state.
#[derive(Debug, Clone)]
pub struct State {
    /// Positions, within the joint limits clipped to ±π.
    pub q: Vec<f64>,
    /// Velocities in [−2, 2].
    pub qd: Vec<f64>,
    /// Torques (or accelerations) in [−10, 10].
    pub tau: Vec<f64>,
}

/// A random state for a robot with these limits.
pub fn random_state(rng: &mut Rng, limits: &[symdyn_generated::JointLimits]) -> State {
    let q = limits
        .iter()
        .map(|l| {
            let lo = l.lower.max(-std::f64::consts::PI);
            let hi = l.upper.min(std::f64::consts::PI);
            rng.uniform(lo, hi)
        })
        .collect();
    let qd = limits.iter().map(|_| rng.uniform(-2.0, 2.0)).collect();
    let tau = limits.iter().map(|_| rng.uniform(-10.0, 10.0)).collect();
    State { q, qd, tau }
}

/// The batch instruction sets this CPU supports, narrowest first.
pub fn available_instruction_sets() -> Vec<symdyn_generated::batch::InstructionSet> {
    use symdyn_generated::batch::{self, InstructionSet};
    [
        InstructionSet::Sse2,
        InstructionSet::Avx2,
        InstructionSet::Avx512,
    ]
    .into_iter()
    .filter(|i| *i <= batch::supported())
    .collect()
}

/// Infinity norm.
pub fn inf_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// ‖got − want‖∞ / max(‖want‖∞, floor). NaN anywhere gives +∞, so NaN never passes.
pub fn rel_err(got: &[f64], want: &[f64], floor: f64) -> f64 {
    assert_eq!(got.len(), want.len(), "length mismatch");
    let mut d = 0.0f64;
    for (a, b) in got.iter().zip(want) {
        let e = (a - b).abs();
        if !e.is_finite() {
            return f64::INFINITY;
        }
        d = d.max(e);
    }
    d / inf_norm(want).max(floor)
}

/// Asserts `rel_err(got, want, floor) <= tol`, printing both on failure.
#[track_caller]
pub fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64, floor: f64) {
    let e = rel_err(got, want, floor);
    assert!(
        e <= tol,
        "{what}: relative error {e:.3e} > {tol:.0e}\n got:  {got:?}\n want: {want:?}"
    );
}

/// Flattens a row-major nested array.
pub fn flat<const N: usize>(m: &[[f64; N]; N]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// n×n row-major product.
pub fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            for j in 0..n {
                c[i * n + j] += aik * b[k * n + j];
            }
        }
    }
    c
}

/// n×n row-major matrix times vector.
pub fn matvec(a: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
        .collect()
}

/// Row-major matrix (`a.len() / x.len()` rows) times vector.
pub fn rect_matvec(a: &[f64], x: &[f64]) -> Vec<f64> {
    assert_eq!(
        a.len() % x.len(),
        0,
        "matrix of {} entries times a {}-vector",
        a.len(),
        x.len()
    );
    a.chunks(x.len())
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

/// One state of the Pinocchio fixture.
#[derive(Debug, Clone, serde::Deserialize)]
pub struct FixtureState {
    /// Positions.
    #[serde(rename = "q")]
    pub q: Vec<f64>,
    /// Velocities.
    #[serde(rename = "qd")]
    pub qd: Vec<f64>,
    /// Accelerations.
    #[serde(rename = "qdd")]
    pub qdd: Vec<f64>,
    /// Mass matrix, row-major nested.
    #[serde(rename = "M")]
    pub m: Vec<Vec<f64>>,
    /// Coriolis matrix.
    #[serde(rename = "C")]
    pub c: Vec<Vec<f64>>,
    /// Gravity vector.
    #[serde(rename = "G")]
    pub g: Vec<f64>,
    /// Inverse mass matrix.
    #[serde(rename = "Minv")]
    pub minv: Vec<Vec<f64>>,
    /// Inverse dynamics.
    #[serde(rename = "tau")]
    pub tau: Vec<f64>,
}

#[derive(serde::Deserialize)]
struct FixtureFile {
    states: Vec<FixtureState>,
}

/// Path of the Baxter fixture (values from Pinocchio 4.1.0).
pub fn fixture_path() -> PathBuf {
    workspace_root().join("tests/support/fixtures/baxter_left_examples.json")
}

/// The 20 Baxter states of the Pinocchio fixture.
pub fn baxter_fixture() -> Vec<FixtureState> {
    let text = include_str!("../support/fixtures/baxter_left_examples.json");
    let f: FixtureFile = serde_json::from_str(text).expect("fixture parses");
    assert_eq!(f.states.len(), 20);
    f.states
}

/// Flattens nested rows.
pub fn flatten_rows(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// The planar two-link arm's robot file (also compiled by build.rs).
pub const PLANAR_TOML: &str = include_str!("../robots/planar_two_link.toml");

/// Hand-written closed-form dynamics of the planar arm in `robots/planar_two_link.toml`
/// (Spong, Hutchinson & Vidyasagar, §7.4.1), angles from the horizontal x axis, gravity −y.
pub mod two_link {
    /// Link 1 length.
    pub const L1: f64 = 0.8;
    /// Shoulder to centre of mass of link 1.
    pub const LC1: f64 = 0.35;
    /// Elbow to centre of mass of link 2.
    pub const LC2: f64 = 0.25;
    /// Masses.
    pub const M1: f64 = 2.5;
    /// Mass of link 2.
    pub const M2: f64 = 1.5;
    /// Inertia of link 1 about its centre of mass (z).
    pub const I1: f64 = 0.12;
    /// Inertia of link 2 about its centre of mass (z).
    pub const I2: f64 = 0.05;
    /// Gravity magnitude.
    pub const G: f64 = 9.81;

    /// M(q), row-major.
    pub fn mass(q: &[f64]) -> [f64; 4] {
        let c2 = q[1].cos();
        let m11 = M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + I1 + I2;
        let m12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + I2;
        let m22 = M2 * LC2 * LC2 + I2;
        [m11, m12, m12, m22]
    }

    /// Christoffel C(q, q̇), row-major.
    pub fn coriolis(q: &[f64], qd: &[f64]) -> [f64; 4] {
        let h = -M2 * L1 * LC2 * q[1].sin();
        [h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0]
    }

    /// G(q).
    pub fn gravity(q: &[f64]) -> [f64; 2] {
        let c1 = q[0].cos();
        let c12 = (q[0] + q[1]).cos();
        [
            (M1 * LC1 + M2 * L1) * G * c1 + M2 * LC2 * G * c12,
            M2 * LC2 * G * c12,
        ]
    }

    /// M⁻¹(q) by the 2×2 adjugate formula.
    pub fn mass_inverse(q: &[f64]) -> [f64; 4] {
        let [a, b, _, d] = mass(q);
        let det = a * d - b * b;
        [d / det, -b / det, -b / det, a / det]
    }

    /// Forward dynamics M⁻¹(τ − C q̇ − G).
    pub fn forward(q: &[f64], qd: &[f64], tau: &[f64]) -> [f64; 2] {
        let c = coriolis(q, qd);
        let g = gravity(q);
        let r = [
            tau[0] - c[0] * qd[0] - c[1] * qd[1] - g[0],
            tau[1] - c[2] * qd[0] - c[3] * qd[1] - g[1],
        ];
        let mi = mass_inverse(q);
        [mi[0] * r[0] + mi[1] * r[1], mi[2] * r[0] + mi[3] * r[1]]
    }
}

include!(concat!(env!("OUT_DIR"), "/for_each_robot.rs"));

/// Asserts that `for_each_robot!` visits exactly the robots of `symdyn_generated::ROBOTS`.
pub fn assert_for_each_robot_complete(visited: &[&str]) {
    let mut a: Vec<&str> = visited.to_vec();
    let mut b: Vec<&str> = symdyn_generated::ROBOTS.iter().map(|r| r.name()).collect();
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(
        a, b,
        "for_each_robot! and symdyn_generated::ROBOTS disagree"
    );
    assert_eq!(
        a.len(),
        FOR_EACH_ROBOT_COUNT,
        "a robot file did not load in tests/build.rs"
    );
    assert!(!a.is_empty());
}
