//! The articulated-body forward dynamics (`Expansion::qdd_aba`, emitted as
//! `forward_dynamics_aba`) against the numeric reference (CRBA + Cholesky in
//! `symdyn_model::numeric`) on every compiled-in robot (armature, zero-mass links, prismatic
//! joints) and a planar arm with armature, viscous and Coulomb friction, and the identity
//! `M q̈ + C q̇ + G + F = τ` against the graph's own M, bias and friction.

use symdyn_codegen::dynamics::{Expansion, expand};
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{JointKind, Model, parse_robot_str};
use symdyn_tests::{PLANAR_TOML, Rng, assert_close, matvec, random_state, robots};

const STATES: usize = 200;

/// The planar two-link arm with armature and friction on both joints.
fn planar_with_drives() -> Model {
    let mut text = String::new();
    let mut k = 0;
    for line in PLANAR_TOML.lines() {
        text.push_str(line);
        text.push('\n');
        if line.starts_with("limits") {
            let (a, b, c) = [(0.3, 0.2, 0.5), (0.1, 0.05, 0.25)][k];
            text.push_str(&format!("armature = {a}\nviscous = {b}\ncoulomb = {c}\n"));
            k += 1;
        }
    }
    assert_eq!(k, 2, "the planar arm has two links");
    parse_robot_str("planar_drives.toml", std::path::Path::new("."), &text).unwrap()
}

/// Every robot to check: the compiled-in ones and the planar arm with drive terms.
fn models() -> Vec<Model> {
    let mut out: Vec<Model> = robots()
        .into_iter()
        .map(|(_, m)| m)
        .filter(Model::has_forward_dynamics)
        .collect();
    out.push(planar_with_drives());
    out
}

/// ABA's q̈ at a state, with the graph's M, bias and friction there.
struct At {
    aba: Vec<f64>,
    m: Vec<f64>,
    bias: Vec<f64>,
    friction: Vec<f64>,
}

fn at(e: &Expansion, q: &[f64], qd: &[f64], tau: &[f64]) -> At {
    let x: Vec<f64> = q.iter().chain(qd).chain(tau).copied().collect();
    At {
        aba: e.graph.eval(&e.qdd_aba, &x),
        m: e.graph.eval(&e.m, &x),
        bias: e.graph.eval(&e.bias, &x),
        friction: e.graph.eval(&e.friction, &x),
    }
}

/// The joint limits of a model, for random states.
fn limits(model: &Model) -> Vec<symdyn_generated::JointLimits> {
    model
        .joints()
        .iter()
        .map(|j| symdyn_generated::JointLimits {
            lower: j.limits.lower,
            upper: j.limits.upper,
            velocity: j.limits.velocity,
            effort: j.limits.effort,
        })
        .collect()
}

#[test]
fn the_models_cover_armature_friction_zero_mass_and_prismatic_joints() {
    let ms = models();
    let any =
        |f: &dyn Fn(&symdyn_model::Joint) -> bool| ms.iter().any(|m| m.joints().iter().any(f));
    assert!(any(&|j| j.drive.armature != 0.0), "no robot with armature");
    assert!(
        any(&|j| j.drive.viscous != 0.0),
        "no robot with viscous friction"
    );
    assert!(
        any(&|j| j.drive.coulomb != 0.0),
        "no robot with Coulomb friction"
    );
    assert!(
        any(&|j| j.body.mass == 0.0),
        "no robot with a zero-mass link"
    );
    assert!(
        any(&|j| j.kind == JointKind::Prismatic),
        "no prismatic joint"
    );
}

#[test]
fn articulated_body_matches_the_numeric_reference() {
    for model in models() {
        let e = expand(&model);
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let mut rng = Rng::new(0xab4);
        let mut want = vec![0.0; n];
        for _ in 0..STATES {
            let s = random_state(&mut rng, &limits(&model));
            numeric::forward_dynamics(&model, &mut ws, &s.q, &s.qd, &s.tau, &mut want).unwrap();
            let got = at(&e, &s.q, &s.qd, &s.tau).aba;
            assert_close(&format!("{} aba", model.name()), &got, &want, 1e-10, 1e-3);
        }
    }
}

#[test]
fn articulated_body_satisfies_the_equations_of_motion() {
    for model in models() {
        let e = expand(&model);
        let mut rng = Rng::new(0xe0e);
        for _ in 0..STATES {
            let s = random_state(&mut rng, &limits(&model));
            let a = at(&e, &s.q, &s.qd, &s.tau);
            // M q̈ + bias + F, from the graph's M (armature included) and bias.
            let lhs: Vec<f64> = matvec(&a.m, &a.aba)
                .iter()
                .zip(a.bias.iter().zip(&a.friction))
                .map(|(mq, (b, f))| mq + b + f)
                .collect();
            // Relative to the largest term: rounding scales with what cancels.
            let scale = [&matvec(&a.m, &a.aba), &a.bias, &s.tau]
                .iter()
                .map(|v| symdyn_tests::inf_norm(v))
                .fold(1.0, f64::max);
            let what = format!("{} M q̈ + b + F = τ", model.name());
            assert_close(&what, &lhs, &s.tau, 1e-12, scale);
        }
    }
}

#[test]
fn compiled_articulated_body_matches_its_graph() {
    use symdyn_generated::baxter_left as bl;
    let model = robots()
        .into_iter()
        .map(|(_, m)| m)
        .find(|m| m.name() == "baxter_left")
        .expect("baxter_left is compiled in");
    let e = expand(&model);
    let mut rng = Rng::new(0xba7);
    for _ in 0..STATES {
        let s = random_state(&mut rng, &limits(&model));
        let arr = |v: &[f64]| -> [f64; 7] { v.try_into().unwrap() };
        let got = bl::forward_dynamics_aba(&arr(&s.q), &arr(&s.qd), &arr(&s.tau));
        let ldl = bl::forward_dynamics(&arr(&s.q), &arr(&s.qd), &arr(&s.tau));
        let want = at(&e, &s.q, &s.qd, &s.tau).aba;
        assert_close("compiled aba vs graph", &got, &want, 1e-12, 1e-3);
        assert_close("compiled aba vs ldl", &got, &ldl, 1e-10, 1e-3);
    }
}
