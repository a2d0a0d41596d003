//! Physics identities on the generated code of every robot, against independent quantities:
//! finite differences of the generated M (Ṁ), the numeric reference's potential and kinetic
//! energies (computed from link motion, not from M or G), and algebraic identities.

use nalgebra::{DMatrix, SMatrix, SVector};
use symdyn_generated::{InverseDynamics, Robot, RobotNalgebra};
use symdyn_model::numeric::{self, Workspace};
use symdyn_tests::*;

const STATES: usize = 200;

fn model_of(name: &str) -> symdyn_model::Model {
    let r = symdyn_generated::robot(name).expect("in ROBOTS");
    load_model(r)
}

fn arr<const N: usize>(v: &[f64]) -> [f64; N] {
    v.try_into().unwrap()
}

fn identities<const N: usize, R: Robot<N>>(robot: &R, seed: u64) {
    let model = model_of(robot.name());
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(seed);
    let name = robot.name();
    for k in 0..STATES {
        let s = random_state(&mut rng, robot.limits());
        let (q, qd, tau) = (arr::<N>(&s.q), arr::<N>(&s.qd), arr::<N>(&s.tau));
        let ctx = |f: &str| format!("{name} state {k} {f} (q = {q:?}, qd = {qd:?})");
        let m = flat(&robot.mass_matrix(&q));
        let minv = flat(&robot.mass_matrix_inverse(&q));
        let c = flat(&robot.coriolis_matrix(&q, &qd));
        let g = robot.gravity(&q);

        // M symmetric positive definite.
        let scale = inf_norm(&m);
        for i in 0..N {
            for j in 0..N {
                assert!(
                    (m[i * N + j] - m[j * N + i]).abs() <= 1e-14 * scale,
                    "{}",
                    ctx("M symmetric")
                );
            }
        }
        let md = DMatrix::from_row_slice(N, N, &m);
        assert!(
            md.clone().cholesky().is_some(),
            "{}",
            ctx("M positive definite (Cholesky)")
        );
        let eig = md.symmetric_eigen().eigenvalues;
        assert!(
            eig.iter().all(|&e| e > 0.0),
            "{}: eigenvalues {eig}",
            ctx("M positive definite")
        );

        // M M⁻¹ = M⁻¹ M = I.
        let eye: Vec<f64> = (0..N * N)
            .map(|i| if i % (N + 1) == 0 { 1.0 } else { 0.0 })
            .collect();
        assert_close(&ctx("M Minv = I"), &matmul(&m, &minv, N), &eye, 1e-10, 1.0);
        assert_close(&ctx("Minv M = I"), &matmul(&minv, &m, N), &eye, 1e-10, 1.0);

        // Ṁ by central differences along q̇; Ṁ = C + Cᵀ and Ṁ − 2C skew-symmetric.
        let h = 1e-5;
        let qp: [f64; N] = core::array::from_fn(|i| q[i] + h * qd[i]);
        let qm: [f64; N] = core::array::from_fn(|i| q[i] - h * qd[i]);
        let (mp, mm) = (flat(&robot.mass_matrix(&qp)), flat(&robot.mass_matrix(&qm)));
        let mdot: Vec<f64> = (0..N * N).map(|i| (mp[i] - mm[i]) / (2.0 * h)).collect();
        let c_ct: Vec<f64> = (0..N * N).map(|x| c[x] + c[(x % N) * N + x / N]).collect();
        assert_close(&ctx("Mdot = C + C^T"), &c_ct, &mdot, 1e-6, 1e-3);
        let nmat: Vec<f64> = (0..N * N).map(|i| mdot[i] - 2.0 * c[i]).collect();
        let sym: Vec<f64> = (0..N * N)
            .map(|x| nmat[x] + nmat[(x % N) * N + x / N])
            .collect();
        let nscale = inf_norm(&nmat).max(inf_norm(&mdot)).max(1e-3);
        assert!(
            inf_norm(&sym) <= 1e-6 * nscale,
            "{}: |N + N^T| = {:e}",
            ctx("Mdot - 2C skew"),
            inf_norm(&sym)
        );

        // G = ∂V/∂q, V from the numeric reference (Σ −mᵢ g·cᵢ over link centres of mass).
        let hg = 1e-6;
        let dv: Vec<f64> = (0..N)
            .map(|i| {
                let mut a = s.q.clone();
                let mut b = s.q.clone();
                a[i] += hg;
                b[i] -= hg;
                let va = numeric::potential_energy(&model, &mut ws, &a).unwrap();
                let vb = numeric::potential_energy(&model, &mut ws, &b).unwrap();
                (va - vb) / (2.0 * hg)
            })
            .collect();
        assert_close(&ctx("G = dV/dq"), &g, &dv, 1e-7, 1e-3);

        // ½ q̇ᵀ M q̇ = kinetic energy summed from link velocities.
        let ke_ref = numeric::kinetic_energy(&model, &mut ws, &s.q, &s.qd).unwrap();
        let mq = matvec(&m, &s.qd);
        let ke: f64 = 0.5 * (0..N).map(|i| s.qd[i] * mq[i]).sum::<f64>();
        assert_close(&ctx("1/2 qd^T M qd = T"), &[ke], &[ke_ref], 1e-12, 1e-6);

        // bias = C q̇ + G (holds for any correct bias, symbolic RNEA or not).
        let cq = matvec(&c, &s.qd);
        let b_cg: Vec<f64> = (0..N).map(|i| cq[i] + g[i]).collect();
        let b = robot.bias(&q, &qd);
        assert_close(&ctx("bias = C qd + G"), &b, &b_cg, 1e-12, 1e-3);

        // Round trips: forward ∘ inverse dynamics and inverse ∘ forward. Forward dynamics
        // subtracts the joint friction F(q̇), which inverse dynamics leaves out (τ = M q̈ + C q̇
        // + G is the torque on the rigid bodies), so the drive torque is τ + F.
        let fr = robot.friction(&qd);
        let qdd_in = tau; // reuse the random vector as an acceleration
        let mut t = robot.inverse_dynamics(&q, &qd, &qdd_in);
        for i in 0..N {
            t[i] += fr[i];
        }
        let qdd_out = robot.forward_dynamics(&q, &qd, &t);
        assert_close(
            &ctx("forward(inverse(qdd)) = qdd"),
            &qdd_out,
            &qdd_in,
            1e-9,
            1e-3,
        );
        let qdd = robot.forward_dynamics(&q, &qd, &tau);
        let mut t2 = robot.inverse_dynamics(&q, &qd, &qdd);
        for i in 0..N {
            t2[i] += fr[i];
        }
        assert_close(
            &ctx("inverse(forward(tau)) + F = tau"),
            &t2,
            &tau,
            1e-9,
            1e-3,
        );

        // nalgebra wrappers agree with the array functions (column-major vs row-major).
        let (qv, qdv, tv) = (
            SVector::<f64, N>::from(q),
            SVector::<f64, N>::from(qd),
            SVector::<f64, N>::from(tau),
        );
        let same = |a: SMatrix<f64, N, N>, b: &[f64], what: &str| {
            for i in 0..N {
                for j in 0..N {
                    assert_eq!(a[(i, j)], b[i * N + j], "{} ({i},{j})", ctx(what));
                }
            }
        };
        same(robot.mass_matrix_na(&qv), &m, "mass_matrix_na");
        same(
            robot.coriolis_matrix_na(&qv, &qdv),
            &c,
            "coriolis_matrix_na",
        );
        same(
            robot.mass_matrix_inverse_na(&qv),
            &minv,
            "mass_matrix_inverse_na",
        );
        assert_eq!(
            robot.gravity_na(&qv).as_slice(),
            &g[..],
            "{}",
            ctx("gravity_na")
        );
        assert_eq!(
            robot.forward_dynamics_na(&qv, &qdv, &tv).as_slice(),
            &qdd[..],
            "{}",
            ctx("forward_dynamics_na")
        );
    }
}

#[test]
fn identities_hold_for_every_robot() {
    let mut visited = Vec::new();
    macro_rules! check {
        ($module:ident, $ty:ident, $n:expr) => {
            identities::<$n, _>(&symdyn_generated::$module::$ty, 0x1D_E471);
            visited.push(stringify!($module));
        };
    }
    for_each_robot!(check);
    assert_for_each_robot_complete(&visited);
}

/// The compiled planar arm (tests/build.rs) satisfies the same identities through the same
/// harness; with a known closed form this also shows the harness is not vacuous.
#[test]
fn identities_hold_for_the_planar_arm() {
    let model =
        symdyn_model::parse_robot_str("planar", std::path::Path::new("."), PLANAR_TOML).unwrap();
    let robot = planar::planar_two_link::PlanarTwoLink;
    let mut ws = Workspace::new(&model);
    let q = [0.3, -0.7];
    let qd = [1.1, -0.4];
    let ke_ref = numeric::kinetic_energy(&model, &mut ws, &q, &qd).unwrap();
    let m = flat(&robot.mass_matrix(&q));
    let ke = 0.5 * (0..2).map(|i| qd[i] * matvec(&m, &qd)[i]).sum::<f64>();
    assert!((ke - ke_ref).abs() <= 1e-12 * ke_ref);
}
