//! Mimic joints in the generated code: the chain expanded at `q_chain = A q + b` and reduced
//! by A, against numbers it does not compute.
//!
//! `planar_mimic` (the two-link arm, `q_elbow = −0.5 q + 0.3`) against the two-link closed form
//! reduced by hand; `mimic_slider` (four moving joints, two coordinates, drives on the mimic
//! joints) and real chains cut from example-robot-data against the numeric reference (the whole
//! chain by RNEA and CRBA, reduced by A) and Pinocchio (`mimic_pinocchio.json`); Ṁ − 2C skew.

use symdyn_codegen::dynamics::{Expansion, GraphInputs, expand};
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Model, load_robot_file};
use symdyn_tests::planar::{mimic_slider as slider, planar_mimic as planar};
use symdyn_tests::two_link as cf;
use symdyn_tests::*;

/// The planar arm's coupling, as its URDF states it.
const MULT: f64 = -0.5;
const OFF: f64 = 0.3;
/// Hand to the tool frame (the fixed `hand_joint`).
const HAND: f64 = 0.6;
const TOL: f64 = 1e-12;

fn test_robot(name: &str) -> Model {
    load_robot_file(&workspace_root().join(format!("tests/robots/mimic/{name}.toml"))).unwrap()
}

/// The planar arm's closed form at coordinate q: M_r, C_r, G_r, the tool position and the
/// Jacobian column (vx, vy, ωz), by hand from the two-link arm at (q, m q + o).
struct Planar {
    m: f64,
    c: f64,
    g: f64,
    tip: [f64; 2],
    jac: [f64; 3],
}

fn planar_closed_form(q: f64, qd: f64) -> Planar {
    let full = [q, MULT * q + OFF];
    let m = cf::mass(&full);
    let g = cf::gravity(&full);
    // M_r(q) = const + 2 M2 L1 LC2 (1 + m) cos θ2, so C_r = ½ M_r' q̇.
    let c = -(1.0 + MULT) * MULT * cf::M2 * cf::L1 * cf::LC2 * full[1].sin() * qd;
    let abs2 = q + full[1];
    Planar {
        m: m[0] + 2.0 * MULT * m[1] + MULT * MULT * m[3],
        c,
        g: g[0] + MULT * g[1],
        tip: [
            cf::L1 * q.cos() + HAND * abs2.cos(),
            cf::L1 * q.sin() + HAND * abs2.sin(),
        ],
        jac: [
            -cf::L1 * q.sin() - HAND * abs2.sin() * (1.0 + MULT),
            cf::L1 * q.cos() + HAND * abs2.cos() * (1.0 + MULT),
            1.0 + MULT,
        ],
    }
}

fn one(what: &str, got: f64, want: f64, tol: f64) {
    assert_close(what, &[got], &[want], tol, 1e-3);
}

/// The compiled planar arm and its expansion against the closed form: M, C, G, M⁻¹, τ,
/// forward dynamics (both algorithms), tool position and Jacobian; one coordinate, named
/// after the independent joint, with its limits.
#[test]
fn planar_mimic_matches_closed_form() {
    assert_eq!(planar::JOINT_NAMES, ["shoulder"]);
    assert_eq!(planar::LIMITS[0].upper, 3.0);
    let e = expand(&test_robot("planar_mimic"));
    assert_eq!(e.n, 1);
    let mut rng = Rng::new(21);
    for _ in 0..200 {
        let (q, qd, qdd) = (
            rng.uniform(-3.0, 3.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
        );
        let cf = planar_closed_form(q, qd);
        let tau = cf.m * qdd + cf.c * qd + cf.g;
        let ctx = |f: &str| format!("{f} at q = {q}, qd = {qd}");
        one(&ctx("M"), planar::mass_matrix(&[q])[0][0], cf.m, TOL);
        one(
            &ctx("C"),
            planar::coriolis_matrix(&[q], &[qd])[0][0],
            cf.c,
            TOL,
        );
        one(&ctx("G"), planar::gravity(&[q])[0], cf.g, TOL);
        one(
            &ctx("Minv"),
            planar::mass_matrix_inverse(&[q])[0][0],
            1.0 / cf.m,
            TOL,
        );
        let id = planar::inverse_dynamics(&[q], &[qd], &[qdd])[0];
        one(&ctx("tau"), id, tau, TOL);
        one(
            &ctx("qdd"),
            planar::forward_dynamics(&[q], &[qd], &[tau])[0],
            qdd,
            1e-10,
        );
        let aba = planar::forward_dynamics_aba(&[q], &[qd], &[tau])[0];
        one(&ctx("qdd (aba)"), aba, qdd, 1e-10);
        let pose = planar::tool_pose(&[q]);
        assert_close(&ctx("tip"), &[pose[0][3], pose[1][3]], &cf.tip, TOL, 1.0);
        let j = planar::tool_jacobian(&[q]);
        assert_close(&ctx("J"), &[j[0][0], j[1][0], j[5][0]], &cf.jac, TOL, 1.0);
        let inputs = GraphInputs {
            q: &[q],
            qd: &[qd],
            tau: &[tau],
            qdd: &[qdd],
        };
        let ev = |roots: &[_]| e.evaluate(roots, &inputs).unwrap()[0];
        one(&ctx("expand: M"), ev(&e.m), cf.m, TOL);
        one(&ctx("expand: C"), ev(&e.c), cf.c, TOL);
        one(&ctx("expand: G"), ev(&e.g), cf.g, TOL);
        one(&ctx("expand: qdd"), ev(&e.qdd), qdd, 1e-10);
    }
}

/// A random state within the coordinates' limits (±π where a limit is missing).
fn state(model: &Model, rng: &mut Rng) -> State {
    let q = model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
            rng.uniform(lo, hi)
        })
        .collect();
    let n = model.dof();
    State {
        q,
        qd: rng.vec(n, -2.0, 2.0),
        tau: rng.vec(n, -10.0, 10.0),
    }
}

/// The numeric reference's values of the quantities compared, in the expansion's layout.
fn reference(
    model: &Model,
    ws: &mut Workspace,
    s: &State,
    qdd: &[f64],
) -> Vec<(&'static str, Vec<f64>)> {
    let n = model.dof();
    let (q, qd, tau) = (&s.q[..], &s.qd[..], &s.tau[..]);
    let mut out = Vec::new();
    let mut put = |name, len: usize, f: &mut dyn FnMut(&mut [f64])| {
        let mut v = vec![0.0; len];
        f(&mut v);
        out.push((name, v));
    };
    put("M", n * n, &mut |v| {
        numeric::mass_matrix(model, ws, q, v).unwrap()
    });
    put("C", n * n, &mut |v| {
        numeric::coriolis_matrix(model, ws, q, qd, v).unwrap()
    });
    put("G", n, &mut |v| numeric::gravity(model, ws, q, v).unwrap());
    put("bias", n, &mut |v| {
        numeric::bias(model, ws, q, qd, v).unwrap()
    });
    put("Minv", n * n, &mut |v| {
        numeric::mass_matrix_inverse(model, ws, q, v).unwrap()
    });
    put("qdd", n, &mut |v| {
        numeric::forward_dynamics(model, ws, q, qd, tau, v).unwrap()
    });
    put("tau", n, &mut |v| {
        numeric::rnea(model, ws, q, qd, qdd, v).unwrap()
    });
    put("F", n, &mut |v| numeric::friction(model, qd, v).unwrap());
    put("F_smooth", n, &mut |v| {
        numeric::friction_smooth(model, qd, v).unwrap()
    });
    put("J", 6 * n, &mut |v| {
        numeric::tool_jacobian(model, ws, q, v).unwrap()
    });
    put("Jdot_qd", 6, &mut |v| {
        numeric::tool_jacobian_dot_qd(model, ws, q, qd, v).unwrap()
    });
    let pose = numeric::tool_pose(model, ws, q).unwrap();
    let mut t = vec![0.0; 16];
    for r in 0..3 {
        for c in 0..3 {
            t[4 * r + c] = pose.rotation[(r, c)];
        }
        t[4 * r + 3] = pose.translation[r];
    }
    t[15] = 1.0;
    out.push(("T_tip", t));
    out
}

/// The same quantities from the expansion (the graph every backend emits or runs).
fn expanded(e: &Expansion, s: &State, qdd: &[f64]) -> Vec<(&'static str, Vec<f64>)> {
    let inputs = GraphInputs {
        q: &s.q,
        qd: &s.qd,
        tau: &s.tau,
        qdd,
    };
    let k = &e.kinematics;
    let d = &e.derivatives;
    [
        ("M", &e.m),
        ("C", &e.c),
        ("G", &e.g),
        ("bias", &e.bias),
        ("Minv", &e.minv),
        ("qdd", &e.qdd),
        ("tau", &d.inverse_dynamics),
        ("F", &e.friction),
        ("F_smooth", &e.friction_smooth),
        ("J", &k.tool_jacobian),
        ("Jdot_qd", &k.tool_jacobian_dot_qd),
        ("T_tip", &k.tool_pose),
    ]
    .into_iter()
    .map(|(name, roots)| (name, e.evaluate(roots, &inputs).unwrap()))
    .collect()
}

/// `mimic_slider` and a real chain with a scaled mimic: the expansion against the numeric
/// reference on random states (relative error ≤ 1e-10), and the regressors: `Y π = τ −
/// armature q̈` with π of every chain body, `Y_b π_b = Y π`.
#[test]
fn mimic_expansion_matches_numeric_reference() {
    let fixtures = workspace_root().join("tests/support/fixtures");
    let models = [
        test_robot("mimic_slider"),
        load_robot_file(&fixtures.join("pr2_finger_scaled.toml")).unwrap(),
    ];
    for model in &models {
        let e = expand(model);
        let mut ws = Workspace::new(model);
        let mut rng = Rng::new(4);
        let mut worst = 0.0f64;
        let pi = model.standard_parameters();
        let rigid = model.without_drives();
        let mut rws = Workspace::new(&rigid);
        for k in 0..100 {
            let s = state(model, &mut rng);
            let qdd = rng.vec(model.dof(), -2.0, 2.0);
            let want = reference(model, &mut ws, &s, &qdd);
            for ((name, got), (_, want)) in expanded(&e, &s, &qdd).iter().zip(&want) {
                let what = format!("{}: state {k}: {name}", model.name());
                assert_close(&what, got, want, 1e-10, 1e-3);
                worst = worst.max(rel_err(got, want, 1e-3));
            }
            let inputs = GraphInputs {
                q: &s.q,
                qd: &s.qd,
                tau: &[],
                qdd: &qdd,
            };
            // ∂τ/∂q, ∂τ/∂q̇ against the reference's central differences.
            let n = model.dof();
            let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
            numeric::inverse_dynamics_derivatives(
                model, &mut ws, &s.q, &s.qd, &qdd, &mut dq, &mut dqd,
            )
            .unwrap();
            let d = &e.derivatives;
            let what = |f: &str| format!("{}: state {k}: {f}", model.name());
            assert_close(
                &what("dtau_dq"),
                &e.evaluate(&d.dtau_dq, &inputs).unwrap(),
                &dq,
                1e-6,
                1e-3,
            );
            assert_close(
                &what("dtau_dqd"),
                &e.evaluate(&d.dtau_dqd, &inputs).unwrap(),
                &dqd,
                1e-6,
                1e-3,
            );
            let y = e.evaluate(&e.regressor, &inputs).unwrap();
            let mut tau = vec![0.0; model.dof()];
            numeric::rnea(&rigid, &mut rws, &s.q, &s.qd, &qdd, &mut tau).unwrap();
            assert_close(
                &format!("{}: Y pi", model.name()),
                &rect_matvec(&y, &pi),
                &tau,
                1e-10,
                1e-3,
            );
            let yb: Vec<f64> = y
                .chunks(pi.len())
                .flat_map(|row| e.base.columns.iter().map(move |&c| row[c]))
                .collect();
            let yb_pib = rect_matvec(&yb, &e.base.reduce(&pi));
            assert_close(
                &format!("{}: Yb pib", model.name()),
                &yb_pib,
                &tau,
                1e-9,
                1e-3,
            );
        }
        eprintln!(
            "{}: expansion vs numeric reference: worst {worst:e}",
            model.name()
        );
    }
}

/// The compiled `mimic_slider` (generated Rust) against the numeric reference: M, C, G, τ,
/// forward dynamics and the tool Jacobian; and Ṁ − 2C skew-symmetric, Ṁ by central
/// differences of the compiled M along q̇.
#[test]
fn compiled_mimic_slider_matches_numeric_and_is_skew() {
    let model = test_robot("mimic_slider");
    assert_eq!(slider::JOINT_NAMES, ["shoulder", "slide"]);
    let mut ws = Workspace::new(&model);
    let mut rng = Rng::new(7);
    for k in 0..300 {
        let s = state(&model, &mut rng);
        let qdd = rng.vec(2, -2.0, 2.0);
        let (q, qd, tau): ([f64; 2], [f64; 2], [f64; 2]) = (
            s.q[..].try_into().unwrap(),
            s.qd[..].try_into().unwrap(),
            s.tau[..].try_into().unwrap(),
        );
        let want = reference(&model, &mut ws, &s, &qdd);
        let get = |name: &str| &want.iter().find(|(n, _)| *n == name).unwrap().1;
        let what = |f: &str| format!("compiled mimic_slider: state {k}: {f}");
        assert_close(
            &what("M"),
            &flat(&slider::mass_matrix(&q)),
            get("M"),
            1e-10,
            1e-3,
        );
        assert_close(
            &what("C"),
            &flat(&slider::coriolis_matrix(&q, &qd)),
            get("C"),
            1e-10,
            1e-3,
        );
        assert_close(&what("G"), &slider::gravity(&q), get("G"), 1e-10, 1e-3);
        let id = slider::inverse_dynamics(&q, &qd, &qdd.clone().try_into().unwrap());
        assert_close(&what("tau"), &id, get("tau"), 1e-10, 1e-3);
        assert_close(
            &what("qdd"),
            &slider::forward_dynamics(&q, &qd, &tau),
            get("qdd"),
            1e-10,
            1e-3,
        );
        let j: Vec<f64> = slider::tool_jacobian(&q)
            .iter()
            .flatten()
            .copied()
            .collect();
        assert_close(&what("J"), &j, get("J"), 1e-10, 1e-3);
        // Ṁ − 2C + (Ṁ − 2C)ᵀ = 0.
        let h = 1e-6;
        let at = |t: f64| flat(&slider::mass_matrix(&[q[0] + t * qd[0], q[1] + t * qd[1]]));
        let (mp, mm) = (at(h), at(-h));
        let c = flat(&slider::coriolis_matrix(&q, &qd));
        let s_: Vec<f64> = (0..4)
            .map(|i| (mp[i] - mm[i]) / (2.0 * h) - 2.0 * c[i])
            .collect();
        let sym = [s_[0] + s_[0], s_[1] + s_[2], s_[2] + s_[1], s_[3] + s_[3]];
        assert_close(&what("Mdot - 2C skew"), &sym, &[0.0; 4], 1e-7, 1.0);
        // ½ q̇ᵀ M q̇ is the kinetic energy of the links' own motion (and the rotors').
        let energy = numeric::kinetic_energy(&model, &mut ws, &s.q, &s.qd).unwrap();
        let m = flat(&slider::mass_matrix(&q));
        let quad = 0.5
            * (0..2)
                .map(|i| (0..2).map(|j| qd[i] * m[2 * i + j] * qd[j]).sum::<f64>())
                .sum::<f64>();
        assert_close(&what("T"), &[quad], &[energy], 1e-12, 1e-3);
    }
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(a) => a.iter().flat_map(numbers).collect(),
        v => vec![v.as_f64().expect("a number")],
    }
}

/// The expansion of the real chains with mimic joints (PR2's finger tip, Romeo's phalanges)
/// against Pinocchio's M, G, τ, tip placement and Jacobian.
#[test]
fn mimic_expansion_matches_pinocchio() {
    let fixture = symdyn_test_support::fixture("mimic_pinocchio.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture).unwrap()).unwrap();
    for chain in doc["chains"].as_array().unwrap() {
        let name = chain["name"].as_str().unwrap();
        let model =
            load_robot_file(&symdyn_test_support::fixture(&format!("{name}.toml"))).unwrap();
        let e = expand(&model);
        for (k, s) in chain["states"].as_array().unwrap().iter().enumerate() {
            let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
            let inputs = GraphInputs {
                q: &q,
                qd: &qd,
                tau: &[],
                qdd: &qdd,
            };
            let ev = |roots: &[_]| e.evaluate(roots, &inputs).unwrap();
            let what = |f: &str| format!("{name} state {k}: {f}");
            assert_close(&what("M"), &ev(&e.m), &numbers(&s["M"]), 1e-12, 1.0);
            assert_close(&what("G"), &ev(&e.g), &numbers(&s["G"]), 1e-12, 1.0);
            let tau = ev(&e.derivatives.inverse_dynamics);
            assert_close(&what("tau"), &tau, &numbers(&s["tau"]), 1e-12, 1.0);
            let pose = ev(&e.kinematics.tool_pose);
            let t = numbers(&s["translation"]);
            assert_close(&what("tip"), &[pose[3], pose[7], pose[11]], &t, 1e-12, 1.0);
            let jac = ev(&e.kinematics.tool_jacobian);
            assert_close(&what("J"), &jac, &numbers(&s["jacobian"]), 1e-12, 1.0);
        }
    }
}

/// Through the session, the JIT of a robot file with mimic joints against the numeric
/// reference on every catalogue function; the regressors (n × 10·bodies: ten columns per chain
/// body, mimic joints' included) by `Y π = Y_b π_b = τ − (Aᵀ diag(armature) A) q̈`.
#[test]
fn the_jit_of_a_mimic_robot_matches_the_numeric_reference() {
    use crate::jit::{arguments, eval, state};
    use symdyn_generated::Function;
    use symdyn_session::Evaluator;
    for name in ["mimic_slider", "planar_mimic"] {
        let path = workspace_root().join(format!("tests/robots/mimic/{name}.toml"));
        let model = load_robot_file(&path).unwrap();
        let jit = Evaluator::jit(model.clone(), path.display().to_string());
        assert_eq!(jit.backend.name(), "jit");
        let numeric = jit.numeric();
        let mut rng = Rng::new(9);
        for _ in 0..20 {
            let s = state(&mut rng, &model);
            for f in Function::ALL {
                let args = arguments(f, &s);
                let got = eval(&jit, f, &args);
                let regressor = match f {
                    Function::Regressor => Some(&jit.parameters),
                    Function::BaseRegressor => Some(&jit.base_parameters),
                    _ => None,
                };
                if let Some(pi) = regressor {
                    // Y π = τ − (Aᵀ diag(armature) A) q̈, τ by the numeric reference.
                    let y = &got.expect("the regressor")[0];
                    assert_eq!(y.len(), model.dof() * pi.len(), "{name} {}", f.name());
                    let fb = rect_matvec(y, pi);
                    let id = Function::InverseDynamics;
                    let tau = &eval(&numeric, id, &arguments(id, &s)).unwrap()[0];
                    let arm = armature(&model);
                    let want: Vec<f64> = (0..model.dof())
                        .map(|i| tau[i] - arm[i] * s[3][i])
                        .collect();
                    assert_close(&format!("{name}: {} pi", f.name()), &fb, &want, 1e-9, 1.0);
                    continue;
                }
                let (Ok(got), Ok(want)) = (got, eval(&numeric, f, &args)) else {
                    continue;
                };
                let derivative = matches!(
                    f,
                    Function::InverseDynamicsDerivatives | Function::ForwardDynamicsDerivatives
                );
                let tol = if derivative { 1e-5 } else { 1e-9 };
                for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                    let e = rel_err(a, b, 1.0);
                    assert!(
                        e < tol,
                        "{name} {} result {k}: jit vs numeric {e:e}",
                        f.name()
                    );
                }
            }
        }
    }
}

/// The armature each coordinate feels, `(Aᵀ diag(armature) A)ᵢᵢ = Σ m² armature` (diagonal:
/// each chain joint follows one coordinate).
fn armature(model: &Model) -> Vec<f64> {
    let chain = model.chain().joints();
    let Some(a) = model.coupling() else {
        return chain.iter().map(|j| j.drive.armature).collect();
    };
    let mut out = vec![0.0; model.dof()];
    for (r, j) in a.rows().iter().zip(chain) {
        out[r.source] += r.multiplier * r.multiplier * j.drive.armature;
    }
    out
}

/// The base regressor `symdyn identify` fits a mimic robot file with (the session's
/// interpreted/JIT regressor, ten columns per chain body): `Y_b (map π) = τ − (Aᵀ diag(armature)
/// A) q̈`, τ by the numeric reference.
#[test]
fn the_identification_regressor_of_a_mimic_robot_file_gives_its_torques() {
    use crate::jit::{arguments, eval, state};
    use symdyn_generated::Function;
    use symdyn_session::{Evaluator, select, select_regressor};
    for name in ["mimic_slider", "planar_mimic"] {
        let path = workspace_root().join(format!("tests/robots/mimic/{name}.toml"));
        let sel = select(path.to_str().unwrap()).unwrap();
        let model = sel.model.clone();
        let reg = select_regressor(&sel).unwrap();
        let (n, b) = (reg.dof(), reg.base_count());
        let pi = reg.parameters();
        assert_eq!(pi.len() % 10, 0);
        assert!(
            pi.len() > 10 * n,
            "{name}: a mimic joint's body has parameters of its own"
        );
        let pib = rect_matvec(reg.base_map(), pi);
        assert_eq!(pib.len(), b);
        let numeric = Evaluator::interpreted(model.clone(), name.into()).numeric();
        let mut rng = Rng::new(11);
        for _ in 0..10 {
            let s = state(&mut rng, &model);
            let mut yb = vec![f64::NAN; n * b];
            reg.base_regressor(&s[0], &s[1], &s[3], &mut yb);
            let id = Function::InverseDynamics;
            let tau = &eval(&numeric, id, &arguments(id, &s)).unwrap()[0];
            let arm = armature(&model);
            let want: Vec<f64> = (0..n).map(|i| tau[i] - arm[i] * s[3][i]).collect();
            assert_close(
                &format!("{name}: Yb pib"),
                &rect_matvec(&yb, &pib),
                &want,
                1e-9,
                1.0,
            );
        }
    }
}
