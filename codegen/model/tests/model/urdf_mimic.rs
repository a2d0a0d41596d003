//! Mimic joints in the chain (`<mimic joint="J" multiplier="m" offset="o"/>`): the robot's
//! coordinates are the independent joints, and the numeric reference (the whole chain by RNEA
//! and CRBA at `q_chain = A q + b`, reduced by A) is held to a closed form (a planar arm whose
//! elbow mimics its shoulder) and to Pinocchio's figures on real chains cut from
//! example-robot-data (`tests/support/fixtures/mimic_pinocchio.json`, made by
//! `scripts/pinocchio_mimic.py` with `buildModelFromUrdf(…, mimic=True)`). Bad couplings are
//! errors naming the URDF and the joint.

use crate::common::load_urdf_str;
use serde_json::Value;
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Model, Reduction, load_robot_file};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/support/fixtures");
const FIGURES: &str = include_str!("../../../../tests/support/fixtures/mimic_pinocchio.json");

/// The planar arm of the closed form: lengths, centres of mass, masses, inertias about z.
const L1: f64 = 0.8;
const LC1: f64 = 0.35;
const LC2: f64 = 0.25;
const M1: f64 = 2.5;
const M2: f64 = 1.5;
const I1: f64 = 0.12;
const I2: f64 = 0.05;
const GRAV: f64 = 9.81;

/// base -> a (shoulder about z) -> b (elbow about z at x = L1, mimicking the shoulder with
/// `mimic`'s attributes) -> tip (fixed); gravity along −y, so q = 0 is horizontal.
fn planar(mimic: &str) -> String {
    let inertial = |lc: f64, m: f64, i: f64| {
        format!(
            "<inertial><origin xyz=\"{lc} 0 0\"/><mass value=\"{m}\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"{i}\" iyz=\"0\" izz=\"{i}\"/></inertial>"
        )
    };
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"planar\">\n<link name=\"base\"/>\n\
         <link name=\"a\">{}</link>\n<link name=\"b\">{}</link>\n<link name=\"tip\"/>\n\
         <joint name=\"shoulder\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"40\" velocity=\"2\"/></joint>\n\
         <joint name=\"elbow\" type=\"revolute\"><origin xyz=\"{L1} 0 0\"/><parent link=\"a\"/>\
         <child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-9\" upper=\"9\" effort=\"1\" velocity=\"1\"/>\
         {mimic}</joint>\n\
         <joint name=\"tool\" type=\"fixed\"><origin xyz=\"0.6 0 0\"/><parent link=\"b\"/>\
         <child link=\"tip\"/></joint>\n</robot>\n",
        inertial(LC1, M1, I1),
        inertial(LC2, M2, I2),
    )
}

fn coupled(tag: &str, m: f64, o: f64, extra: &str) -> Model {
    let mimic = format!("<mimic joint=\"shoulder\" multiplier=\"{m}\" offset=\"{o}\"/>");
    let top = format!("gravity = [0.0, -9.81, 0.0]\n{extra}");
    load_urdf_str(tag, &planar(&mimic), "base", "tip", &top).unwrap()
}

/// M_r(q) = M11 + 2m M12 + m² M22 of the full arm at θ2 = m q + o (by hand).
fn mass(m: f64, o: f64, q: f64) -> f64 {
    let c2 = (m * q + o).cos();
    let m11 = I1 + M1 * LC1 * LC1 + I2 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2);
    let m12 = I2 + M2 * (LC2 * LC2 + L1 * LC2 * c2);
    let m22 = I2 + M2 * LC2 * LC2;
    m11 + 2.0 * m * m12 + m * m * m22
}

/// G_r = dV/dq with V = g (M1 LC1 sin q + M2 (L1 sin q + LC2 sin((1 + m) q + o))).
fn gravity(m: f64, o: f64, q: f64) -> f64 {
    GRAV * (M1 * LC1 * q.cos() + M2 * (L1 * q.cos() + LC2 * (1.0 + m) * ((1.0 + m) * q + o).cos()))
}

/// C_r = ½ dM_r/dq q̇ = −(1 + m) m M2 L1 LC2 sin(m q + o) q̇.
fn coriolis(m: f64, o: f64, q: f64, qd: f64) -> f64 {
    -(1.0 + m) * m * M2 * L1 * LC2 * (m * q + o).sin() * qd
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol * want.abs().max(1.0),
        "{what}: got {got}, want {want}"
    );
}

/// The numeric reference of the planar arm whose elbow mimics the shoulder against the closed
/// form: M, C, G, τ and forward dynamics, for several multipliers and offsets.
#[test]
fn planar_mimic_numeric_matches_closed_form() {
    let mut rng = symdyn_test_support::Rng::new(4);
    for (m, o) in [(1.0, 0.0), (-0.5, 0.3), (2.0, -1.1), (-1.0, 0.0)] {
        let model = coupled("cf", m, o, "");
        assert_eq!(model.dof(), 1);
        assert_eq!(model.chain().dof(), 2);
        let mut ws = Workspace::new(&model);
        for _ in 0..50 {
            let (q, qd, qdd) = (
                rng.uniform(-3.0, 3.0),
                rng.uniform(-2.0, 2.0),
                rng.uniform(-2.0, 2.0),
            );
            let what = format!("m = {m}, o = {o}, q = {q}, qd = {qd}");
            let mut out = [0.0];
            numeric::mass_matrix(&model, &mut ws, &[q], &mut out).unwrap();
            close(&format!("{what}: M"), out[0], mass(m, o, q), 1e-13);
            numeric::gravity(&model, &mut ws, &[q], &mut out).unwrap();
            close(&format!("{what}: G"), out[0], gravity(m, o, q), 1e-13);
            numeric::coriolis_matrix(&model, &mut ws, &[q], &[qd], &mut out).unwrap();
            close(&format!("{what}: C"), out[0], coriolis(m, o, q, qd), 1e-12);
            let tau = mass(m, o, q) * qdd + coriolis(m, o, q, qd) * qd + gravity(m, o, q);
            numeric::rnea(&model, &mut ws, &[q], &[qd], &[qdd], &mut out).unwrap();
            close(&format!("{what}: tau"), out[0], tau, 1e-12);
            numeric::forward_dynamics(&model, &mut ws, &[q], &[qd], &[tau], &mut out).unwrap();
            close(&format!("{what}: qdd"), out[0], qdd, 1e-10);
        }
    }
}

/// The mimic joint's own armature and friction act on the coordinate it follows through A:
/// `m² armature` on M, `m F(m q̇)` on the friction.
#[test]
fn mimic_joint_drive_enters_through_the_coupling() {
    let (m, o) = (-0.5, 0.3);
    let drives = "[drives.elbow]\narmature = 0.2\nviscous = 0.7\ncoulomb = 0.4\n";
    let model = coupled("drive", m, o, drives);
    let mut ws = Workspace::new(&model);
    let (q, qd) = (0.4, -1.3);
    let mut out = [0.0];
    numeric::mass_matrix(&model, &mut ws, &[q], &mut out).unwrap();
    close(
        "M with armature",
        out[0],
        mass(m, o, q) + m * m * 0.2,
        1e-13,
    );
    numeric::friction(&model, &[qd], &mut out).unwrap();
    let want = m * (0.7 * m * qd + 0.4 * (m * qd).signum());
    close("friction", out[0], want, 1e-14);
    assert!(model.has_drive_terms());
}

/// The model lists the coupling; names and limits are the independent joints'.
#[test]
fn mimic_coupling_is_reported() {
    let model = coupled("report", -0.5, 0.3, "");
    let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["shoulder"]);
    assert_eq!(model.joints()[0].limits.upper, 3.0);
    let mimics = model.mimics();
    assert_eq!(mimics.len(), 1);
    assert_eq!(
        (mimics[0].joint.as_str(), mimics[0].mimicked.as_str()),
        ("elbow", "shoulder")
    );
    assert_eq!((mimics[0].multiplier, mimics[0].offset), (-0.5, 0.3));
    let step = model
        .provenance()
        .steps
        .iter()
        .find(|s| matches!(s, Reduction::Mimic { .. }))
        .expect("a mimic step");
    let text = step.to_string();
    assert!(
        text.contains("elbow mimics shoulder") && text.contains("-0.5") && text.contains("0.3"),
        "{text}"
    );
    // The chain itself is uncoupled and has both joints.
    assert!(model.chain().coupling().is_none());
    assert_eq!(model.chain().joints().len(), 2);
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        v => vec![v.as_f64().expect("a number")],
    }
}

/// Largest error of `got` against `want`, relative to max(‖want‖∞, 1).
fn relative(what: &str, got: &[f64], want: &[f64], tol: f64) -> f64 {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let err = got
        .iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale;
    assert!(
        err <= tol,
        "{what}: relative error {err:e}\n got {got:?}\nwant {want:?}"
    );
    err
}

/// The real chains with mimic joints (PR2's finger tip, Romeo's phalanges, and the PR2 finger
/// with multiplier −0.7 and offset 0.2) load, with Pinocchio's independent joints in its order,
/// and the numeric reference matches Pinocchio's M, G, τ (so C q̇ too), tip placement and
/// Jacobian. (The fixture has no C: see scripts/pinocchio_mimic.py.)
#[test]
fn real_mimic_chains_match_pinocchio() {
    let doc: Value = serde_json::from_str(FIGURES).unwrap();
    let mut worst = 0.0f64;
    for chain in doc["chains"].as_array().unwrap() {
        let name = chain["name"].as_str().unwrap();
        let model = load_robot_file(format!("{FIXTURES}/{name}.toml").as_ref()).unwrap();
        let joints: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
        let want: Vec<&str> = chain["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        // Pinocchio lists the mimic joints too; its coordinates are the independent ones.
        let independent: Vec<&str> = want
            .iter()
            .copied()
            .filter(|n| model.mimics().iter().all(|m| m.joint != *n))
            .collect();
        assert_eq!(joints, independent, "{name}: joint order");
        assert!(!model.mimics().is_empty(), "{name}");
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        for (k, s) in chain["states"].as_array().unwrap().iter().enumerate() {
            let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
            let what = format!("{name} state {k}");
            let mut mm = vec![0.0; n * n];
            numeric::mass_matrix(&model, &mut ws, &q, &mut mm).unwrap();
            worst = worst.max(relative(
                &format!("{what}: M"),
                &mm,
                &numbers(&s["M"]),
                1e-12,
            ));
            let mut v = vec![0.0; n];
            numeric::gravity(&model, &mut ws, &q, &mut v).unwrap();
            worst = worst.max(relative(
                &format!("{what}: G"),
                &v,
                &numbers(&s["G"]),
                1e-12,
            ));
            numeric::rnea(&model, &mut ws, &q, &qd, &qdd, &mut v).unwrap();
            worst = worst.max(relative(
                &format!("{what}: tau"),
                &v,
                &numbers(&s["tau"]),
                1e-12,
            ));
            let pose = numeric::tool_pose(&model, &mut ws, &q).unwrap();
            let rot: Vec<f64> = pose.rotation.transpose().iter().copied().collect();
            worst = worst.max(relative(
                &format!("{what}: rotation"),
                &rot,
                &numbers(&s["rotation"]),
                1e-12,
            ));
            let t = numbers(&s["translation"]);
            worst = worst.max(relative(
                &format!("{what}: translation"),
                pose.translation.as_slice(),
                &t,
                1e-12,
            ));
            let mut jac = vec![0.0; 6 * n];
            numeric::tool_jacobian(&model, &mut ws, &q, &mut jac).unwrap();
            worst = worst.max(relative(
                &format!("{what}: jacobian"),
                &jac,
                &numbers(&s["jacobian"]),
                1e-12,
            ));
        }
    }
    eprintln!("mimic chains vs Pinocchio: worst relative error {worst:e}");
}

/// Loads the planar arm with `mimic` inside the elbow (and `extra` inside <robot>) and expects
/// an error naming the URDF, the joint and every needle.
#[track_caller]
fn refused(tag: &str, mimic: &str, extra: &str, needles: &[&str]) {
    let u = planar(mimic).replace("</robot>", &format!("{extra}</robot>"));
    let msg = load_urdf_str(tag, &u, "base", "tip", "")
        .expect_err("should be refused")
        .to_string();
    for n in ["robot.urdf", "joint \"elbow\""].iter().chain(needles) {
        assert!(msg.contains(n), "`{msg}` lacks `{n}`");
    }
}

/// Every bad coupling is an error naming the file and the joint.
#[test]
fn bad_mimic_couplings_are_refused_naming_file_and_joint() {
    refused(
        "missing",
        "<mimic joint=\"wrist\"/>",
        "",
        &["<mimic>", "`wrist`", "does not have"],
    );
    refused(
        "zero",
        "<mimic joint=\"shoulder\" multiplier=\"0\"/>",
        "",
        &["<mimic>", "multiplier 0"],
    );
    refused(
        "nan",
        "<mimic joint=\"shoulder\" multiplier=\"nan\"/>",
        "",
        &["<mimic>", "multiplier"],
    );
    refused(
        "inf",
        "<mimic joint=\"shoulder\" offset=\"inf\"/>",
        "",
        &["<mimic>", "offset"],
    );
    refused(
        "self",
        "<mimic joint=\"elbow\"/>",
        "",
        &["<mimic>", "itself a mimic joint"],
    );
    // Off the chain: a finger hanging off the base.
    let finger = "<link name=\"f\"/><joint name=\"finger\" type=\"revolute\"><parent link=\"base\"/>\
                  <child link=\"f\"/><axis xyz=\"0 0 1\"/></joint>\n";
    refused(
        "off",
        "<mimic joint=\"finger\"/>",
        finger,
        &["`finger`", "not a moving joint of the chain base -> tip"],
    );
    // A fixed joint of the chain has no coordinate either.
    refused(
        "fixed",
        "<mimic joint=\"tool\"/>",
        "",
        &["`tool`", "not a moving joint"],
    );
}

/// A mimic of a mimic joint (a chain of couplings) and a cycle are refused, naming the joint
/// first met.
#[test]
fn mimic_of_a_mimic_and_cycles_are_refused() {
    // A third revolute joint after the elbow that mimics the elbow, itself a mimic.
    let third = |elbow: &str, wrist: &str| {
        planar(elbow)
            .replace("<link name=\"tip\"/>", "<link name=\"c\"/><link name=\"tip\"/>")
            .replace(
                "<joint name=\"tool\" type=\"fixed\"><origin xyz=\"0.6 0 0\"/><parent link=\"b\"/>",
                &format!(
                    "<joint name=\"wrist\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/>\
                     <axis xyz=\"0 0 1\"/>{wrist}</joint>\n\
                     <joint name=\"tool\" type=\"fixed\"><origin xyz=\"0.6 0 0\"/><parent link=\"c\"/>"
                ),
            )
    };
    let u = third("<mimic joint=\"shoulder\"/>", "<mimic joint=\"elbow\"/>");
    let msg = load_urdf_str("chain2", &u, "base", "tip", "")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("robot.urdf")
            && msg.contains("joint \"wrist\" <mimic>")
            && msg.contains("`elbow`, which is itself a mimic joint (of `shoulder`)"),
        "{msg}"
    );
    let u = third("<mimic joint=\"wrist\"/>", "<mimic joint=\"elbow\"/>");
    let msg = load_urdf_str("cycle", &u, "base", "tip", "")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("robot.urdf")
            && msg.contains("joint \"elbow\" <mimic>")
            && msg.contains("itself a mimic joint (of `elbow`)"),
        "{msg}"
    );
}

/// A locked finger off the chain that mimics a chain joint is still locked (its mimic is
/// ignored, as before) and does not make the chain coupled.
#[test]
fn locked_mimic_joint_off_the_chain_still_loads() {
    let finger = "<link name=\"f\"><inertial><mass value=\"0.1\"/>\
                  <inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.001\"/></inertial></link>\
                  <joint name=\"finger\" type=\"revolute\"><parent link=\"b\"/><child link=\"f\"/>\
                  <axis xyz=\"0 0 1\"/><mimic joint=\"shoulder\"/></joint>\n";
    let u = planar("").replace("</robot>", &format!("{finger}</robot>"));
    let m = load_urdf_str(
        "lockedmimic",
        &u,
        "base",
        "tip",
        "locked = { finger = 0.0 }",
    )
    .unwrap();
    assert_eq!(m.dof(), 2);
    assert!(m.coupling().is_none() && m.mimics().is_empty());
    let text: Vec<String> = m
        .provenance()
        .steps
        .iter()
        .map(ToString::to_string)
        .collect();
    assert!(
        text.iter()
            .any(|t| t.contains("its mimic of shoulder is ignored")),
        "{text:?}"
    );
}

/// The reduction takes the chain's scratch from the workspace: a coupled model's hot paths
/// allocate nothing either, and a workspace of an uncoupled model with as many coordinates is
/// refused (its chain scratch is missing).
#[test]
fn coupled_hot_paths_do_not_allocate() {
    use symdyn_test_support::allocations;
    let model = load_robot_file(format!("{FIXTURES}/pr2_finger_scaled.toml").as_ref()).unwrap();
    let n = model.dof();
    let mut ws = Workspace::new(&model);
    let (q, qd) = (vec![0.3; n], vec![-0.4; n]);
    let (mut v, mut w, mut m, mut jac) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n * n],
        vec![0.0; 6 * n],
    );
    let mut six = [0.0; 6];
    let count = allocations(|| {
        numeric::rnea(&model, &mut ws, &q, &qd, &qd, &mut v).unwrap();
        numeric::mass_matrix(&model, &mut ws, &q, &mut m).unwrap();
        numeric::coriolis_matrix(&model, &mut ws, &q, &qd, &mut m).unwrap();
        numeric::forward_dynamics(&model, &mut ws, &q, &qd, &v, &mut w).unwrap();
        numeric::friction(&model, &qd, &mut w).unwrap();
        numeric::tool_jacobian(&model, &mut ws, &q, &mut jac).unwrap();
        numeric::tool_jacobian_dot_qd(&model, &mut ws, &q, &qd, &mut six).unwrap();
        numeric::kinetic_energy(&model, &mut ws, &q, &qd).unwrap();
    });
    assert_eq!(count, 0, "coupled hot paths allocated {count} times");
    let mut other = Workspace::with_dof(n);
    assert!(numeric::mass_matrix(&model, &mut other, &q, &mut m).is_err());
}
