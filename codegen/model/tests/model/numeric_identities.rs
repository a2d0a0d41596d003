//! Physics identities the numeric reference must satisfy, on Baxter's arm and on a
//! deliberately irregular chain built directly with `Model::new` (skew axes, rotated origins,
//! full inertia tensors, prismatic joints, a massless link) that no DH file can express.
//!
//! Finite differences here only check identities; they never produce the values under test.

use nalgebra::{DMatrix, Matrix3, Vector3};
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Frame, Inertial, Joint, JointKind, Limits, Model, Provenance, load_robot_file};

fn baxter() -> Model {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../generated/robots/baxter_left.toml"
    );
    load_robot_file(path.as_ref()).unwrap()
}

/// A symmetric inertia with principal moments `moments` (triangle inequality respected by the
/// caller) about rotated axes.
fn inertia(moments: [f64; 3], rpy: [f64; 3]) -> Matrix3<f64> {
    let r = Frame::from_rpy_xyz(rpy, [0.0; 3]).rotation;
    r * Matrix3::from_diagonal(&Vector3::from(moments)) * r.transpose()
}

fn irregular() -> Model {
    let joint = |name: &str, kind, rpy, xyz, axis: [f64; 3], body| Joint {
        name: name.to_string(),
        kind,
        origin: Frame::from_rpy_xyz(rpy, xyz),
        axis: Vector3::from(axis).normalize(),
        body,
        limits: Limits::UNBOUNDED,
        drive: symdyn_model::Drive::NONE,
    };
    let joints = vec![
        joint(
            "r1",
            JointKind::Revolute,
            [0.1, -0.2, 0.3],
            [0.05, -0.02, 0.3],
            [0.2, -0.3, 1.0],
            Inertial {
                mass: 3.1,
                com: Vector3::new(0.04, 0.11, -0.07),
                inertia: inertia([0.03, 0.05, 0.06], [0.3, 0.2, -0.5]),
            },
        ),
        joint(
            "p2",
            JointKind::Prismatic,
            [-0.4, 0.6, 0.1],
            [0.2, 0.1, 0.05],
            [1.0, 0.5, -0.25],
            Inertial {
                mass: 1.7,
                com: Vector3::new(-0.05, 0.02, 0.13),
                inertia: inertia([0.02, 0.015, 0.025], [-0.1, 0.7, 0.2]),
            },
        ),
        // Massless: exercises bodies that only carry kinematics.
        joint(
            "r3",
            JointKind::Revolute,
            [1.2, 0.0, -0.7],
            [0.0, 0.25, -0.1],
            [0.0, 1.0, 0.1],
            Inertial::massless(),
        ),
        joint(
            "r4",
            JointKind::Revolute,
            [0.0, 0.5, 0.9],
            [0.15, 0.0, 0.2],
            [-0.6, 0.2, 0.7],
            Inertial {
                mass: 0.9,
                com: Vector3::new(0.08, -0.03, 0.02),
                inertia: inertia([0.004, 0.006, 0.009], [0.4, -0.3, 0.8]),
            },
        ),
        joint(
            "p5",
            JointKind::Prismatic,
            [0.3, 0.3, -0.3],
            [0.0, 0.07, 0.12],
            [0.1, 0.9, 0.3],
            Inertial {
                mass: 0.6,
                com: Vector3::new(0.01, 0.03, -0.04),
                inertia: inertia([0.002, 0.003, 0.0035], [0.0, 0.2, 0.1]),
            },
        ),
    ];
    let gravity = Vector3::new(0.3, -1.2, -9.7);
    Model::new(
        "irregular",
        "irregular",
        gravity,
        joints,
        Provenance::default(),
    )
    .unwrap()
}

/// Deterministic pseudo-random states (q, q̇, q̈), uniform in [-1.5, 1.5).
fn states(n: usize, count: usize) -> Vec<[Vec<f64>; 3]> {
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 3.0 - 1.5
    };
    (0..count)
        .map(|_| std::array::from_fn(|_| (0..n).map(|_| next()).collect()))
        .collect()
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

fn mat_vec(m: &[f64], v: &[f64]) -> Vec<f64> {
    let n = v.len();
    (0..n)
        .map(|i| (0..n).map(|j| m[i * n + j] * v[j]).sum())
        .collect()
}

fn assert_small(what: &str, err: f64, scale: f64, tol: f64) {
    assert!(
        err <= tol * scale.max(1e-300),
        "{what}: error {err:.3e} exceeds {tol:e} × {scale:.3e}"
    );
}

fn mass(model: &Model, ws: &mut Workspace, q: &[f64]) -> Vec<f64> {
    let n = model.dof();
    let mut m = vec![0.0; n * n];
    numeric::mass_matrix(model, ws, q, &mut m).unwrap();
    m
}

/// ∂M/∂q_l by central differences, each n² row-major.
fn mass_partials(model: &Model, ws: &mut Workspace, q: &[f64], h: f64) -> Vec<Vec<f64>> {
    (0..q.len())
        .map(|l| {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[l] += h;
            qm[l] -= h;
            let (mp, mm) = (mass(model, ws, &qp), mass(model, ws, &qm));
            mp.iter()
                .zip(&mm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect()
        })
        .collect()
}

fn check_identities(model: &Model) {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    for [q, qd, qdd] in states(n, 12) {
        let m = mass(model, &mut ws, &q);
        let mut c = vec![0.0; n * n];
        numeric::coriolis_matrix(model, &mut ws, &q, &qd, &mut c).unwrap();
        let mut g = vec![0.0; n];
        numeric::gravity(model, &mut ws, &q, &mut g).unwrap();
        let mut minv = vec![0.0; n * n];
        numeric::mass_matrix_inverse(model, &mut ws, &q, &mut minv).unwrap();

        // M is symmetric (exactly, by construction) and positive definite.
        for i in 0..n {
            for j in 0..n {
                assert_eq!(m[i * n + j], m[j * n + i], "M symmetric");
            }
        }
        let eig = DMatrix::from_row_slice(n, n, &m).symmetric_eigenvalues();
        assert!(eig.min() > 0.0, "M positive definite: {eig}");

        // M · M⁻¹ = I.
        let prod = DMatrix::from_row_slice(n, n, &m) * DMatrix::from_row_slice(n, n, &minv);
        let err = (prod - DMatrix::identity(n, n)).abs().max();
        assert_small("M M⁻¹ − I", err, 1.0, 1e-10);

        // Christoffel symbols from finite differences of M reproduce C entry by entry, and
        // Ṁ − 2C is skew with Ṁ = Σ_l ∂M/∂q_l q̇_l.
        let dm = mass_partials(model, &mut ws, &q, 1e-5);
        let mut c_fd = vec![0.0; n * n];
        let mut mdot = vec![0.0; n * n];
        for k in 0..n {
            for j in 0..n {
                for l in 0..n {
                    let gamma = 0.5 * (dm[l][k * n + j] + dm[j][k * n + l] - dm[k][l * n + j]);
                    c_fd[k * n + j] += gamma * qd[l];
                    mdot[k * n + j] += dm[l][k * n + j] * qd[l];
                }
            }
        }
        let diff: Vec<f64> = c.iter().zip(&c_fd).map(|(a, b)| a - b).collect();
        assert_small(
            "C vs Christoffel of M",
            norm_inf(&diff),
            norm_inf(&c_fd),
            1e-7,
        );
        let mut skew = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let s = mdot[i * n + j] - 2.0 * c[i * n + j];
                let t = mdot[j * n + i] - 2.0 * c[j * n + i];
                skew = skew.max((s + t).abs());
            }
        }
        assert_small("Ṁ − 2C skew", skew, norm_inf(&mdot) + norm_inf(&c), 1e-7);

        // G = ∂V/∂q.
        let h = 1e-6;
        let mut g_fd = vec![0.0; n];
        for (l, gl) in g_fd.iter_mut().enumerate() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[l] += h;
            qm[l] -= h;
            let vp = numeric::potential_energy(model, &mut ws, &qp).unwrap();
            let vm = numeric::potential_energy(model, &mut ws, &qm).unwrap();
            *gl = (vp - vm) / (2.0 * h);
        }
        let diff: Vec<f64> = g.iter().zip(&g_fd).map(|(a, b)| a - b).collect();
        assert_small("G vs ∂V/∂q", norm_inf(&diff), norm_inf(&g), 1e-7);

        // ½ q̇ᵀ M q̇ is the kinetic energy of the moving links.
        let t_m = 0.5
            * qd.iter()
                .zip(mat_vec(&m, &qd))
                .map(|(a, b)| a * b)
                .sum::<f64>();
        let t_links = numeric::kinetic_energy(model, &mut ws, &q, &qd).unwrap();
        assert_small(
            "½ q̇ᵀ M q̇ vs link energy",
            (t_m - t_links).abs(),
            t_links,
            1e-12,
        );

        // The separate paths agree: τ = M q̈ + C q̇ + G, bias = C q̇ + G,
        // RNEA without gravity at q̈ = 0 is C q̇.
        let mut tau = vec![0.0; n];
        numeric::rnea(model, &mut ws, &q, &qd, &qdd, &mut tau).unwrap();
        let (mq, cq) = (mat_vec(&m, &qdd), mat_vec(&c, &qd));
        let want: Vec<f64> = (0..n).map(|i| mq[i] + cq[i] + g[i]).collect();
        let diff: Vec<f64> = tau.iter().zip(&want).map(|(a, b)| a - b).collect();
        assert_small("τ = M q̈ + C q̇ + G", norm_inf(&diff), norm_inf(&tau), 1e-12);
        let mut b = vec![0.0; n];
        numeric::bias(model, &mut ws, &q, &qd, &mut b).unwrap();
        let diff: Vec<f64> = (0..n).map(|i| b[i] - cq[i] - g[i]).collect();
        assert_small("bias = C q̇ + G", norm_inf(&diff), norm_inf(&b), 1e-12);
        numeric::rnea_without_gravity(model, &mut ws, &q, &qd, &vec![0.0; n], &mut b).unwrap();
        let diff: Vec<f64> = (0..n).map(|i| b[i] - cq[i]).collect();
        assert_small(
            "RNEA without gravity = C q̇",
            norm_inf(&diff),
            norm_inf(&cq),
            1e-12,
        );

        // Forward dynamics undoes inverse dynamics.
        let mut back = vec![0.0; n];
        numeric::forward_dynamics(model, &mut ws, &q, &qd, &tau, &mut back).unwrap();
        let diff: Vec<f64> = back.iter().zip(&qdd).map(|(a, b)| a - b).collect();
        assert_small(
            "forward(inverse(q̈)) = q̈",
            norm_inf(&diff),
            norm_inf(&qdd),
            1e-9,
        );

        // Gravity only enters G: RNEA under reversed gravity changes τ by −2G.
        let mut flipped = vec![0.0; n];
        numeric::rnea_with_gravity(
            model,
            &mut ws,
            -model.gravity(),
            &q,
            &qd,
            &qdd,
            &mut flipped,
        )
        .unwrap();
        let diff: Vec<f64> = (0..n).map(|i| tau[i] - flipped[i] - 2.0 * g[i]).collect();
        assert_small("gravity reversal", norm_inf(&diff), norm_inf(&tau), 1e-12);

        // Power balance: d/dt (T + V) = q̇ᵀ τ along the motion, checked by central differences
        // of the energies along (q, q̇) → (q ± h q̇, q̇ ± h q̈).
        let h = 1e-6;
        let energy = |ws: &mut Workspace, s: f64| {
            let qs: Vec<f64> = (0..n)
                .map(|i| q[i] + s * qd[i] + 0.5 * s * s * qdd[i])
                .collect();
            let qds: Vec<f64> = (0..n).map(|i| qd[i] + s * qdd[i]).collect();
            numeric::kinetic_energy(model, ws, &qs, &qds).unwrap()
                + numeric::potential_energy(model, ws, &qs).unwrap()
        };
        let de = (energy(&mut ws, h) - energy(&mut ws, -h)) / (2.0 * h);
        let power: f64 = qd.iter().zip(&tau).map(|(a, b)| a * b).sum();
        let scale = qd.iter().zip(&tau).map(|(a, b)| (a * b).abs()).sum::<f64>();
        assert_small("d(T + V)/dt = q̇ᵀ τ", (de - power).abs(), scale, 1e-7);
    }
}

#[test]
fn identities_hold_on_baxter() {
    check_identities(&baxter());
}

#[test]
fn identities_hold_on_an_irregular_chain() {
    check_identities(&irregular());
}

/// M, C and G are linear in the inertial parameters, so τ scales with them.
#[test]
fn scaling_the_inertia_scales_the_dynamics() {
    let model = irregular();
    let scaled = model.scaled_inertia(2.5);
    let n = model.dof();
    let mut ws = Workspace::new(&model);
    for [q, qd, qdd] in states(n, 3) {
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        numeric::rnea(&model, &mut ws, &q, &qd, &qdd, &mut a).unwrap();
        numeric::rnea(&scaled, &mut ws, &q, &qd, &qdd, &mut b).unwrap();
        let diff: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 2.5 * x - y).collect();
        assert_small("scaled τ", norm_inf(&diff), norm_inf(&b), 1e-12);
    }
}
