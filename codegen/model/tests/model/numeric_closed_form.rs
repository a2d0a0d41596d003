//! The numeric reference against hand-derived closed forms: a planar two-link arm (in both DH
//! conventions) and a planar revolute–prismatic (polar) arm.

use std::path::Path;

use symdyn_model::numeric::{self, NumericError, Workspace};
use symdyn_model::{Model, parse_robot_str};

const GRAV: f64 = 9.81;
const TOL: f64 = 1e-12;

/// Planar two-link arm parameters (Spong, Hutchinson & Vidyasagar §7.3): link lengths, distances
/// of the centres of mass from the joints, masses, inertias about the z axis through the COM.
const L1: f64 = 0.7;
const LC1: f64 = 0.31;
const LC2: f64 = 0.2;
const M1: f64 = 2.3;
const M2: f64 = 1.4;
const I1: f64 = 0.11;
const I2: f64 = 0.035;

fn parse(text: &str) -> Model {
    parse_robot_str("inline", Path::new("."), text).expect("robot file parses")
}

/// One `[[link]]` table; inertia is diagonal (ixx, iyy, izz).
#[allow(clippy::too_many_arguments)]
fn link(
    joint: &str,
    kind: &str,
    (a, d, alpha, theta_offset): (f64, f64, f64, f64),
    mass: f64,
    com: [f64; 3],
    [ixx, iyy, izz]: [f64; 3],
) -> String {
    format!(
        "[[link]]\njoint = \"{joint}\"\ntype = \"{kind}\"\na = {a:?}\nd = {d:?}\nalpha = {alpha:?}\n\
         theta_offset = {theta_offset:?}\nmass = {mass:?}\ncom = {com:?}\n\
         inertia = [[{ixx:?}, 0.0, 0.0], [0.0, {iyy:?}, 0.0], [0.0, 0.0, {izz:?}]]\n\
         limits = {{ position = [-3.0, 3.0], velocity = 5.0, effort = 100.0 }}\n"
    )
}

fn header(name: &str, convention: &str) -> String {
    format!(
        "name = \"{name}\"\nconvention = \"{convention}\"\ngravity = [0.0, {:?}, 0.0]\n",
        -GRAV
    )
}

/// The arm in the x–y plane with gravity along −y. Standard DH puts frame i at the distal end
/// of link i (COM at lc − l along x), modified DH at the joint (COM at lc along x).
fn planar_2r(convention: &str) -> Model {
    const L2: f64 = 0.45;
    // Thin-rod-like bodies: small inertia about the link, the given one about y and z.
    let (rows, coms) = match convention {
        "standard" => (
            [(L1, 0.0, 0.0, 0.0), (L2, 0.0, 0.0, 0.0)],
            [LC1 - L1, LC2 - L2],
        ),
        _ => ([(0.0, 0.0, 0.0, 0.0), (L1, 0.0, 0.0, 0.0)], [LC1, LC2]),
    };
    let mut text = header("planar_2r", convention);
    text += &link(
        "shoulder",
        "revolute",
        rows[0],
        M1,
        [coms[0], 0.0, 0.0],
        [0.01, I1, I1],
    );
    text += &link(
        "elbow",
        "revolute",
        rows[1],
        M2,
        [coms[1], 0.0, 0.0],
        [0.004, I2, I2],
    );
    parse(&text)
}

/// M, C, G of the planar two-link arm, row-major.
fn planar_2r_closed_form(q: [f64; 2], qd: [f64; 2]) -> ([f64; 4], [f64; 4], [f64; 2]) {
    let (c2, s2) = (q[1].cos(), q[1].sin());
    let m11 = M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + I1 + I2;
    let m12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + I2;
    let m22 = M2 * LC2 * LC2 + I2;
    let h = -M2 * L1 * LC2 * s2;
    let c = [h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0];
    let g12 = M2 * LC2 * GRAV * (q[0] + q[1]).cos();
    let g = [(M1 * LC1 + M2 * L1) * GRAV * q[0].cos() + g12, g12];
    ([m11, m12, m12, m22], c, g)
}

/// Joint 1 turns about z (θ offset π/2 and twist π/2 make z_1 the radial direction), joint 2
/// slides along z_1. Body 1's COM sits on z_1 at LC1; body 2's at LC2 past its frame, which is
/// D0 + q2 out. About the vertical axis (y of both DH frames) the inertias are IY1, IY2.
const D0: f64 = 0.3;
const IY1: f64 = 0.07;
const IY2: f64 = 0.02;

fn polar_rp() -> Model {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let mut text = header("polar_rp", "standard");
    text += &link(
        "turn",
        "revolute",
        (0.0, 0.0, half_pi, half_pi),
        M1,
        [0.0, 0.0, LC1],
        [0.05, IY1, 0.04],
    );
    text += &link(
        "slide",
        "prismatic",
        (0.0, D0, 0.0, 0.0),
        M2,
        [0.0, 0.0, LC2],
        [0.015, IY2, 0.01],
    );
    parse(&text)
}

/// M, C, G of the polar arm: ρ = D0 + q2 + LC2 is body 2's COM radius.
fn polar_rp_closed_form(q: [f64; 2], qd: [f64; 2]) -> ([f64; 4], [f64; 4], [f64; 2]) {
    let rho = D0 + q[1] + LC2;
    let m11 = IY1 + M1 * LC1 * LC1 + IY2 + M2 * rho * rho;
    let c = [M2 * rho * qd[1], M2 * rho * qd[0], -M2 * rho * qd[0], 0.0];
    let g = [
        GRAV * q[0].cos() * (M1 * LC1 + M2 * rho),
        GRAV * M2 * q[0].sin(),
    ];
    ([m11, 0.0, 0.0, M2], c, g)
}

fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    let scale = want.iter().map(|v| v.abs()).fold(1.0, f64::max);
    for (a, b) in got.iter().zip(want) {
        assert!(
            (a - b).abs() <= TOL * scale,
            "{what}: got {got:?}, want {want:?}"
        );
    }
}

type ClosedForm = fn([f64; 2], [f64; 2]) -> ([f64; 4], [f64; 4], [f64; 2]);

/// Compares every numeric output with the closed form at a spread of states.
fn check_against(model: &Model, closed: ClosedForm) {
    let mut ws = Workspace::new(model);
    let states = [
        ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]),
        ([0.3, -0.8], [1.1, -0.4], [0.5, 2.0]),
        ([-1.9, 2.4], [-2.0, 1.5], [-1.0, 0.3]),
        ([2.8, 0.05], [0.7, 3.0], [1.7, -2.2]),
    ];
    for (q, qd, qdd) in states {
        let (m, c, g) = closed(q, qd);
        let mut out = [0.0; 4];
        numeric::mass_matrix(model, &mut ws, &q, &mut out).unwrap();
        assert_close("M", &out, &m);
        numeric::coriolis_matrix(model, &mut ws, &q, &qd, &mut out).unwrap();
        assert_close("C", &out, &c);
        let mut v = [0.0; 2];
        numeric::gravity(model, &mut ws, &q, &mut v).unwrap();
        assert_close("G", &v, &g);
        let tau: Vec<f64> = (0..2)
            .map(|i| {
                (0..2)
                    .map(|j| m[i * 2 + j] * qdd[j] + c[i * 2 + j] * qd[j])
                    .sum::<f64>()
                    + g[i]
            })
            .collect();
        numeric::rnea(model, &mut ws, &q, &qd, &qdd, &mut v).unwrap();
        assert_close("tau", &v, &tau);
        let det = m[0] * m[3] - m[1] * m[2];
        let inv = [m[3] / det, -m[1] / det, -m[2] / det, m[0] / det];
        numeric::mass_matrix_inverse(model, &mut ws, &q, &mut out).unwrap();
        assert_close("Minv", &out, &inv);
        numeric::forward_dynamics(model, &mut ws, &q, &qd, &tau, &mut v).unwrap();
        assert_close("forward dynamics", &v, &qdd);
        let t = 0.5 * (m[0] * qd[0] * qd[0] + 2.0 * m[1] * qd[0] * qd[1] + m[3] * qd[1] * qd[1]);
        let ke = numeric::kinetic_energy(model, &mut ws, &q, &qd).unwrap();
        assert!(
            (ke - t).abs() <= TOL * t.max(1.0),
            "kinetic energy {ke} vs {t}"
        );
    }
}

#[test]
fn planar_2r_standard_dh_matches_closed_form() {
    check_against(&planar_2r("standard"), planar_2r_closed_form);
}

#[test]
fn planar_2r_modified_dh_matches_closed_form() {
    check_against(&planar_2r("modified"), planar_2r_closed_form);
}

#[test]
fn polar_rp_matches_closed_form() {
    check_against(&polar_rp(), polar_rp_closed_form);
}

#[test]
fn planar_2r_potential_energy_and_coms() {
    let model = planar_2r("standard");
    let mut ws = Workspace::new(&model);
    let q: [f64; 2] = [0.4, -1.3];
    // COM heights (y) above the base: the link directions are at angles q1 and q1 + q2.
    let y1 = LC1 * q[0].sin();
    let y2 = L1 * q[0].sin() + LC2 * (q[0] + q[1]).sin();
    let v = numeric::potential_energy(&model, &mut ws, &q).unwrap();
    assert!((v - GRAV * (M1 * y1 + M2 * y2)).abs() < TOL);
    let mut coms = [nalgebra::Vector3::zeros(); 2];
    numeric::com_positions(&model, &mut ws, &q, &mut coms).unwrap();
    let x2 = L1 * q[0].cos() + LC2 * (q[0] + q[1]).cos();
    assert!((coms[1] - nalgebra::Vector3::new(x2, y2, 0.0)).norm() < TOL);
}

#[test]
fn polar_rp_link_poses() {
    let model = polar_rp();
    let mut ws = Workspace::new(&model);
    let q: [f64; 2] = [0.9, 0.25];
    let mut poses = [symdyn_model::Frame::identity(); 2];
    numeric::link_poses(&model, &mut ws, &q, &mut poses).unwrap();
    // Body 2's origin is D0 + q2 out along the radial direction (cos q1, sin q1, 0).
    let r = D0 + q[1];
    let want = nalgebra::Vector3::new(r * q[0].cos(), r * q[0].sin(), 0.0);
    assert!((poses[1].translation - want).norm() < TOL);
    // Body frames sit just after each joint's motion: body 1 is Rz(q1 + π/2) (its DH twist
    // belongs to joint 2's origin), body 2 is DH frame 1, whose z axis is the radial slide.
    let (s, c) = (q[0] + std::f64::consts::FRAC_PI_2).sin_cos();
    let rz = nalgebra::Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    assert!((poses[0].rotation - rz).abs().max() < TOL);
    assert!(poses[0].translation.norm() < TOL);
    let radial = nalgebra::Vector3::new(q[0].cos(), q[0].sin(), 0.0);
    assert!((poses[1].rotation.column(2) - radial).norm() < TOL);
}

#[test]
fn length_and_workspace_errors() {
    let model = planar_2r("standard");
    let mut ws = Workspace::new(&model);
    let mut tau = [0.0; 2];
    assert_eq!(
        numeric::rnea(&model, &mut ws, &[0.0; 2], &[0.0; 3], &[0.0; 2], &mut tau),
        Err(NumericError::Length {
            argument: "qd",
            expected: 2,
            found: 3
        })
    );
    let mut m = [0.0; 3];
    assert_eq!(
        numeric::mass_matrix(&model, &mut ws, &[0.0; 2], &mut m),
        Err(NumericError::Length {
            argument: "m",
            expected: 4,
            found: 3
        })
    );
    assert_eq!(
        numeric::coriolis_matrix(&model, &mut ws, &[0.0; 2], &[0.0; 2], &mut m),
        Err(NumericError::Length {
            argument: "c",
            expected: 4,
            found: 3
        })
    );
    let mut small = Workspace::with_dof(1);
    assert_eq!(
        numeric::gravity(&model, &mut small, &[0.0; 2], &mut tau),
        Err(NumericError::Workspace {
            model: 2,
            workspace: 1
        })
    );
    let mut minv = [0.0; 4];
    assert!(matches!(
        numeric::mass_matrix_inverse(&model, &mut ws, &[f64::NAN, 0.0], &mut minv),
        Err(NumericError::NotPositiveDefinite { .. })
    ));
    // The messages name the argument.
    let e = numeric::bias(&model, &mut ws, &[0.0; 2], &[0.0; 2], &mut [0.0; 5]).unwrap_err();
    assert_eq!(e.to_string(), "argument `out` has length 5, expected 2");
}

/// C is linear in q̇, so its relative accuracy must not depend on how fast the arm moves.
#[test]
fn coriolis_relative_accuracy_is_independent_of_speed() {
    let model = planar_2r("standard");
    let mut ws = Workspace::new(&model);
    let q = [0.6, 1.1];
    for scale in [1e-9, 1e-3, 1.0, 1e3, 1e6] {
        let qd = [0.7 * scale, -1.3 * scale];
        let (_, want, _) = planar_2r_closed_form(q, qd);
        let mut got = [0.0; 4];
        numeric::coriolis_matrix(&model, &mut ws, &q, &qd, &mut got).unwrap();
        let norm = want.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let err = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            err <= 1e-12 * norm,
            "|q̇| ~ {scale:e}: relative error {:.3e}",
            err / norm
        );
    }
}
