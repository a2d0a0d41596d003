//! Every generated function of every compiled-in robot against the numeric reference
//! (recursive Newton–Euler / CRBA / Cholesky in `symdyn_model::numeric`), on ≥ 1000 seeded
//! random states per robot: q within the limits clipped to ±π, q̇ ∈ [−2, 2], τ ∈ [−10, 10].
//! Relative error ‖got − ref‖∞ / max(‖ref‖∞, floor) ≤ 1e-10.

use symdyn_generated::{AnyRobot, Robot};
use symdyn_model::Model;
use symdyn_model::numeric::{self, Workspace};
use symdyn_tests::*;

const STATES: usize = 1000;
const TOL: f64 = 1e-10;
/// Below this reference norm the comparison is absolute (TOL · FLOOR).
const FLOOR: f64 = 1e-3;

struct Reference {
    m: Vec<f64>,
    c: Vec<f64>,
    g: Vec<f64>,
    minv: Vec<f64>,
    bias: Vec<f64>,
    qdd: Vec<f64>,
}

fn reference(model: &Model, ws: &mut Workspace, s: &State) -> Reference {
    let n = model.dof();
    let mut r = Reference {
        m: vec![0.0; n * n],
        c: vec![0.0; n * n],
        g: vec![0.0; n],
        minv: vec![0.0; n * n],
        bias: vec![0.0; n],
        qdd: vec![0.0; n],
    };
    numeric::mass_matrix(model, ws, &s.q, &mut r.m).unwrap();
    numeric::coriolis_matrix(model, ws, &s.q, &s.qd, &mut r.c).unwrap();
    numeric::gravity(model, ws, &s.q, &mut r.g).unwrap();
    numeric::mass_matrix_inverse(model, ws, &s.q, &mut r.minv).unwrap();
    numeric::bias(model, ws, &s.q, &s.qd, &mut r.bias).unwrap();
    numeric::forward_dynamics(model, ws, &s.q, &s.qd, &s.tau, &mut r.qdd).unwrap();
    r
}

fn check_typed<const N: usize, R: Robot<N>>(robot: &R, seed: u64) {
    let any: &dyn AnyRobot = symdyn_generated::ROBOTS
        .iter()
        .copied()
        .find(|r| r.name() == robot.name())
        .expect("robot in ROBOTS");
    let model = load_model(any);
    assert_eq!(model.dof(), N);
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(seed);
    let mut worst = [0.0f64; 7];
    let names = [
        "mass_matrix",
        "coriolis_matrix",
        "gravity",
        "mass_matrix_inverse",
        "bias",
        "forward_dynamics",
        "dynamics",
    ];
    for k in 0..STATES {
        let s = random_state(&mut rng, robot.limits());
        let q: [f64; N] = s.q.clone().try_into().unwrap();
        let qd: [f64; N] = s.qd.clone().try_into().unwrap();
        let tau: [f64; N] = s.tau.clone().try_into().unwrap();
        let r = reference(&model, &mut ws, &s);
        let ctx = |f: &str| {
            format!(
                "{} state {k} {f} (q = {:?}, qd = {:?}, tau = {:?})",
                robot.name(),
                s.q,
                s.qd,
                s.tau
            )
        };
        let errs = [
            (flat(&robot.mass_matrix(&q)), &r.m),
            (flat(&robot.coriolis_matrix(&q, &qd)), &r.c),
            (robot.gravity(&q).to_vec(), &r.g),
            (flat(&robot.mass_matrix_inverse(&q)), &r.minv),
            (robot.bias(&q, &qd).to_vec(), &r.bias),
            (robot.forward_dynamics(&q, &qd, &tau).to_vec(), &r.qdd),
        ];
        for (i, (got, want)) in errs.iter().enumerate() {
            assert_close(&ctx(names[i]), got, want, TOL, FLOOR);
            worst[i] = worst[i].max(rel_err(got, want, FLOOR));
        }
        // The combined function must agree on every part.
        let d = robot.dynamics(&q, &qd);
        for (part, got, want) in [
            ("m", flat(&d.m), &r.m),
            ("c", flat(&d.c), &r.c),
            ("g", d.g.to_vec(), &r.g),
            ("minv", flat(&d.minv), &r.minv),
        ] {
            assert_close(&ctx(&format!("dynamics.{part}")), &got, want, TOL, FLOOR);
            worst[6] = worst[6].max(rel_err(&got, want, FLOOR));
        }
        // Inverse dynamics (trait default: M q̈ + bias) against RNEA, with τ as q̈.
        let mut tau_ref = vec![0.0; N];
        numeric::rnea(&model, &mut ws, &s.q, &s.qd, &s.tau, &mut tau_ref).unwrap();
        assert_close(
            &ctx("inverse_dynamics"),
            &robot.inverse_dynamics(&q, &qd, &tau),
            &tau_ref,
            TOL,
            FLOOR,
        );
    }
    eprintln!(
        "{}: worst relative errors over {STATES} states:",
        robot.name()
    );
    for (n, w) in names.iter().zip(worst) {
        eprintln!("  {n:<20} {w:.2e}");
    }
}

#[test]
fn typed_functions_match_numeric_reference_for_every_robot() {
    let mut visited = Vec::new();
    macro_rules! check {
        ($module:ident, $ty:ident, $n:expr) => {
            check_typed::<$n, _>(&symdyn_generated::$module::$ty, 0x5EED_0001);
            visited.push(stringify!($module));
        };
    }
    for_each_robot!(check);
    assert_for_each_robot_complete(&visited);
}

/// The object-safe slice interface (`AnyRobot`) of every robot in the registry.
#[test]
fn any_robot_interface_matches_numeric_reference() {
    for (r, model) in robots() {
        let n = r.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(0x5EED_0002);
        let (mut m, mut c, mut g, mut minv, mut qdd) = (
            vec![0.0; n * n],
            vec![0.0; n * n],
            vec![0.0; n],
            vec![0.0; n * n],
            vec![0.0; n],
        );
        for k in 0..STATES {
            let s = random_state(&mut rng, r.limits());
            let want = reference(&model, &mut ws, &s);
            r.dynamics_into(&s.q, &s.qd, &mut m, &mut c, &mut g, &mut minv)
                .unwrap();
            r.forward_dynamics_into(&s.q, &s.qd, &s.tau, &mut qdd)
                .unwrap();
            let ctx = |f: &str| {
                format!(
                    "{} state {k} {f} (q = {:?}, qd = {:?})",
                    r.name(),
                    s.q,
                    s.qd
                )
            };
            assert_close(&ctx("dynamics_into.m"), &m, &want.m, TOL, FLOOR);
            assert_close(&ctx("dynamics_into.c"), &c, &want.c, TOL, FLOOR);
            assert_close(&ctx("dynamics_into.g"), &g, &want.g, TOL, FLOOR);
            assert_close(&ctx("dynamics_into.minv"), &minv, &want.minv, TOL, FLOOR);
            assert_close(&ctx("forward_dynamics_into"), &qdd, &want.qdd, TOL, FLOOR);
        }
    }
}

/// Wrong slice lengths are reported, not panicked on, and name the argument.
#[test]
fn any_robot_rejects_wrong_lengths() {
    for r in symdyn_generated::ROBOTS {
        let n = r.dof();
        let ok = vec![0.1; n];
        let short = vec![0.1; n - 1];
        let (mut m, mut c, mut g, mut minv) = (
            vec![0.0; n * n],
            vec![0.0; n * n],
            vec![0.0; n],
            vec![0.0; n * n],
        );
        let e = r
            .dynamics_into(&short, &ok, &mut m, &mut c, &mut g, &mut minv)
            .unwrap_err()
            .dimension()
            .expect("a length error");
        assert_eq!((e.argument, e.expected, e.found), ("q", n, n - 1));
        let e = r
            .dynamics_into(&ok, &ok, &mut m, &mut c, &mut g, &mut vec![0.0; n])
            .unwrap_err()
            .dimension()
            .expect("a length error");
        assert_eq!((e.argument, e.expected, e.found), ("minv", n * n, n));
        let mut qdd = vec![0.0; n + 1];
        let e = r
            .forward_dynamics_into(&ok, &ok, &ok, &mut qdd)
            .unwrap_err()
            .dimension()
            .expect("a length error");
        assert_eq!((e.argument, e.expected, e.found), ("qdd", n, n + 1));
        assert!(qdd.iter().all(|&x| x == 0.0), "nothing written on error");
    }
}

/// The comparison above can fail: a perturbed model's reference differs from the generated
/// code by far more than the tolerance (guards against a vacuous harness).
#[test]
fn harness_detects_a_wrong_model() {
    let (r, model) = robots().into_iter().next().unwrap();
    let wrong = model.scaled_inertia(1.0 + 1e-6);
    let n = r.dof();
    let mut ws = Workspace::new(&wrong);
    let s = random_state(&mut Rng::new(3), r.limits());
    let mut want = vec![0.0; n * n];
    numeric::mass_matrix(&wrong, &mut ws, &s.q, &mut want).unwrap();
    let (mut m, mut c, mut g, mut minv) = (
        vec![0.0; n * n],
        vec![0.0; n * n],
        vec![0.0; n],
        vec![0.0; n * n],
    );
    r.dynamics_into(&s.q, &s.qd, &mut m, &mut c, &mut g, &mut minv)
        .unwrap();
    assert!(rel_err(&m, &want, FLOOR) > 10.0 * TOL);
}
