//! Generated derivatives of inverse and forward dynamics of every compiled-in robot against
//! central differences of the generated inverse and forward dynamics, and against the numeric
//! reference (central differences of numeric RNEA and forward dynamics).

use symdyn_generated::AnyRobot;
use symdyn_model::numeric::{self, Workspace};
use symdyn_tests::*;

/// Random states per robot.
const STATES: usize = 500;
/// Relative step of the extrapolated central differences here (as in `numeric::STEP`).
const H: f64 = 1e-3;
/// Richardson-extrapolated central differences carry about eleven digits, even on the
/// ill-conditioned wrists: relative to the matrix's size.
const TOL: f64 = 1e-7;
/// Against differences of the *numeric* forward dynamics: its Cholesky solve loses digits where
/// M is ill-conditioned (UR5 near its wrist singularity, cond(M) ~ 1e8), and the differences
/// of that solve carry the loss (seen: 1.5e-7 of the matrix's size).
const NUMERIC_FD_TOL: f64 = 1e-5;

type Vector = fn(&dyn AnyRobot, &[f64], &[f64], &[f64]) -> Vec<f64>;

fn id(r: &dyn AnyRobot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let mut tau = vec![0.0; r.dof()];
    r.inverse_dynamics_into(q, qd, qdd, &mut tau).unwrap();
    tau
}

fn fd(r: &dyn AnyRobot, q: &[f64], qd: &[f64], tau: &[f64]) -> Vec<f64> {
    let mut qdd = vec![0.0; r.dof()];
    r.forward_dynamics_into(q, qd, tau, &mut qdd).unwrap();
    qdd
}

/// Row-major n×n Jacobian of `f` in its argument `k` (0: q, 1: q̇, 2: third) by central
/// differences with steps h and h/2, Richardson-extrapolated (`(4 D_{h/2} − D_h) / 3`).
fn central(r: &dyn AnyRobot, f: Vector, args: [&[f64]; 3], k: usize) -> Vec<f64> {
    let n = r.dof();
    let mut out = vec![0.0; n * n];
    for j in 0..n {
        let h = H * args[k][j].abs().max(1.0);
        let diff = |step: f64| -> Vec<f64> {
            let at = |sign: f64| {
                let mut x = args[k].to_vec();
                x[j] += sign * step;
                let mut a = args;
                a[k] = &x;
                f(r, a[0], a[1], a[2])
            };
            let (p, m) = (at(1.0), at(-1.0));
            p.iter()
                .zip(&m)
                .map(|(p, m)| (p - m) / (2.0 * step))
                .collect()
        };
        let (coarse, fine) = (diff(h), diff(0.5 * h));
        for i in 0..n {
            out[i * n + j] = (4.0 * fine[i] - coarse[i]) / 3.0;
        }
    }
    out
}

#[test]
fn inverse_dynamics_derivatives_match_differences_and_numeric() {
    for (r, model) in robots() {
        let n = r.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(0xd1d);
        let (mut dq, mut dqd, mut ndq, mut ndqd) = (
            vec![0.0; n * n],
            vec![0.0; n * n],
            vec![0.0; n * n],
            vec![0.0; n * n],
        );
        let mut tau = vec![0.0; n];
        for _ in 0..STATES {
            // The third block is used as q̈.
            let s = random_state(&mut rng, r.limits());
            let ctx = |w: &str| format!("{}: {w} at q = {:?}, qd = {:?}", r.name(), s.q, s.qd);
            r.inverse_dynamics_derivatives_into(&s.q, &s.qd, &s.tau, &mut dq, &mut dqd)
                .unwrap();
            let args = [&s.q[..], &s.qd[..], &s.tau[..]];
            assert_close(
                &ctx("dtau/dq vs FD"),
                &dq,
                &central(r, id, args, 0),
                TOL,
                1.0,
            );
            assert_close(
                &ctx("dtau/dqd vs FD"),
                &dqd,
                &central(r, id, args, 1),
                TOL,
                1.0,
            );
            numeric::inverse_dynamics_derivatives(
                &model, &mut ws, &s.q, &s.qd, &s.tau, &mut ndq, &mut ndqd,
            )
            .unwrap();
            assert_close(&ctx("dtau/dq vs numeric"), &dq, &ndq, TOL, 1.0);
            assert_close(&ctx("dtau/dqd vs numeric"), &dqd, &ndqd, TOL, 1.0);
            numeric::rnea(&model, &mut ws, &s.q, &s.qd, &s.tau, &mut tau).unwrap();
            assert_close(
                &ctx("tau vs RNEA"),
                &id(r, &s.q, &s.qd, &s.tau),
                &tau,
                1e-11,
                1.0,
            );
        }
    }
}

#[test]
fn forward_dynamics_derivatives_match_differences_and_numeric() {
    for (r, model) in robots() {
        let n = r.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(0xfd);
        let z = || vec![0.0; n * n];
        let (mut d, mut nd) = ([z(), z(), z()], [z(), z(), z()]);
        let (mut m, mut c, mut g, mut minv) = (z(), z(), vec![0.0; n], z());
        for _ in 0..STATES {
            let s = away_from_rest(random_state(&mut rng, r.limits()));
            let ctx = |w: &str| format!("{}: {w} at q = {:?}, qd = {:?}", r.name(), s.q, s.qd);
            let [a, b, e] = &mut d;
            r.forward_dynamics_derivatives_into(&s.q, &s.qd, &s.tau, a, b, e)
                .unwrap();
            let [na, nb, ne] = &mut nd;
            numeric::forward_dynamics_derivatives(&model, &mut ws, &s.q, &s.qd, &s.tau, na, nb, ne)
                .unwrap();
            let args = [&s.q[..], &s.qd[..], &s.tau[..]];
            for (k, name) in ["dqdd/dq", "dqdd/dqd", "dqdd/dtau"].iter().enumerate() {
                let want = central(r, fd, args, k);
                assert_close(&ctx(&format!("{name} vs FD")), &d[k], &want, TOL, 1.0);
                let what = ctx(&format!("{name} vs numeric"));
                assert_close(&what, &d[k], &nd[k], NUMERIC_FD_TOL, 1.0);
            }
            r.dynamics_into(&s.q, &s.qd, &mut m, &mut c, &mut g, &mut minv)
                .unwrap();
            assert_close(&ctx("dqdd/dtau vs Minv"), &d[2], &minv, 1e-10, 1.0);
        }
    }
}

/// `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = FD(q, q̇, τ)`: the two generated derivatives agree.
#[test]
fn forward_derivatives_are_minus_minv_times_inverse_derivatives() {
    for (r, model) in robots() {
        let n = r.dof();
        let mut rng = Rng::new(0x31);
        // Forward dynamics sees τ − F: ∂q̈/∂q̇ = −M⁻¹ (∂τ/∂q̇ + diag(viscous)).
        let viscous: Vec<f64> = model.joints().iter().map(|j| j.drive.viscous).collect();
        let z = || vec![0.0; n * n];
        let (mut dq, mut dqd, mut fq, mut fqd, mut ft) = (z(), z(), z(), z(), z());
        for _ in 0..STATES {
            let s = random_state(&mut rng, r.limits());
            let qdd = fd(r, &s.q, &s.qd, &s.tau);
            r.inverse_dynamics_derivatives_into(&s.q, &s.qd, &qdd, &mut dq, &mut dqd)
                .unwrap();
            for (i, b) in viscous.iter().enumerate() {
                dqd[i * n + i] += b;
            }
            r.forward_dynamics_derivatives_into(&s.q, &s.qd, &s.tau, &mut fq, &mut fqd, &mut ft)
                .unwrap();
            for (inv, fwd) in [(&dq, &fq), (&dqd, &fqd)] {
                let want: Vec<f64> = matmul(&ft, inv, n).iter().map(|x| -x).collect();
                assert_close(
                    &format!("{}: -Minv dtau/dx", r.name()),
                    fwd,
                    &want,
                    1e-9,
                    1.0,
                );
            }
        }
    }
}

/// A state whose joint speeds are at least 0.05 rad/s in magnitude: central differences in q̇
/// must not straddle Coulomb friction's jump at q̇ = 0 (its derivative there is not defined).
fn away_from_rest(mut s: symdyn_tests::State) -> symdyn_tests::State {
    for v in &mut s.qd {
        if v.abs() < 0.05 {
            *v = 0.05f64.copysign(*v);
        }
    }
    s
}
