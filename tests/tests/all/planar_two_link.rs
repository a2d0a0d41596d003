//! A planar two-link arm (`tests/robots/planar_two_link.toml`) against its hand-written closed
//! form (`symdyn_tests::two_link`): through the symbolic expansion (`dynamics::expand` +
//! `Graph::eval`), through the code compiled by `tests/build.rs` with `Builder`, and through the
//! numeric reference. Plus a golden file of the generated code.
//!
//! Golden file: `tests/golden/planar_two_link.rs` holds `symdyn_codegen::generate` output for
//! this arm (runtime `::symdyn_generated`, source `robots/planar_two_link.toml`). When the
//! emitter changes on purpose, regenerate it with
//!
//! ```text
//! SYMDYN_BLESS=1 cargo test -p symdyn-tests --test all planar_two_link::
//! ```
//!
//! and review the diff before committing.

use std::path::{Path, PathBuf};

use symdyn_codegen::dynamics::expand;
use symdyn_codegen::emit::EmitOptions;
use symdyn_generated::InverseDynamics;
use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Model, parse_robot_str};
use symdyn_tests::planar::planar_two_link as compiled;
use symdyn_tests::two_link as cf;
use symdyn_tests::*;

const TOL: f64 = 1e-12;

fn model() -> Model {
    parse_robot_str("planar_two_link.toml", Path::new("."), PLANAR_TOML)
        .expect("planar arm is valid")
}

fn states() -> Vec<([f64; 2], [f64; 2], [f64; 2])> {
    let mut rng = Rng::new(22);
    let mut v = vec![
        ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]),
        ([std::f64::consts::FRAC_PI_2, 0.0], [1.0, -1.0], [0.0, 1.0]),
    ];
    for _ in 0..200 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-2.5, 2.5)];
        let qd = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let tau = [rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)];
        v.push((q, qd, tau));
    }
    v
}

#[test]
fn symbolic_expansion_matches_closed_form() {
    let e = expand(&model());
    assert_eq!(e.n, 2);
    for (q, qd, tau) in states() {
        let inputs = [q[0], q[1], qd[0], qd[1], tau[0], tau[1]];
        let ctx = |f: &str| format!("expand: {f} at q = {q:?}, qd = {qd:?}");
        assert_close(
            &ctx("M"),
            &e.graph.eval(&e.m, &inputs),
            &cf::mass(&q),
            TOL,
            1e-3,
        );
        assert_close(
            &ctx("C"),
            &e.graph.eval(&e.c, &inputs),
            &cf::coriolis(&q, &qd),
            TOL,
            1e-3,
        );
        assert_close(
            &ctx("G"),
            &e.graph.eval(&e.g, &inputs),
            &cf::gravity(&q),
            TOL,
            1e-3,
        );
        assert_close(
            &ctx("Minv"),
            &e.graph.eval(&e.minv, &inputs),
            &cf::mass_inverse(&q),
            1e-11,
            1e-3,
        );
        let c = cf::coriolis(&q, &qd);
        let g = cf::gravity(&q);
        let bias = [
            c[0] * qd[0] + c[1] * qd[1] + g[0],
            c[2] * qd[0] + c[3] * qd[1] + g[1],
        ];
        assert_close(
            &ctx("bias"),
            &e.graph.eval(&e.bias, &inputs),
            &bias,
            TOL,
            1e-3,
        );
        assert_close(
            &ctx("qdd"),
            &e.graph.eval(&e.qdd, &inputs),
            &cf::forward(&q, &qd, &tau),
            1e-11,
            1e-3,
        );
        // Potential energy up to a constant: V(q) − V(0) = g Σ mᵢ yᵢ.
        let y1 = cf::LC1 * q[0].sin();
        let y2 = cf::L1 * q[0].sin() + cf::LC2 * (q[0] + q[1]).sin();
        let v_cf = cf::G * (cf::M1 * y1 + cf::M2 * y2);
        let v0 = e.graph.eval(&[e.potential], &[0.0; 6])[0];
        let v = e.graph.eval(&[e.potential], &inputs)[0] - v0;
        assert!(
            (v - v_cf).abs() <= 1e-12 * 50.0,
            "{}: {v} vs {v_cf}",
            ctx("V")
        );
    }
}

#[test]
fn compiled_builder_output_matches_closed_form() {
    let r = compiled::PlanarTwoLink;
    assert_eq!(r.name(), "planar_two_link");
    assert_eq!(r.joint_names(), &["shoulder", "elbow"]);
    assert_eq!(r.limits()[1].lower, -2.5);
    assert_eq!(r.limits()[0].effort, 40.0);
    // tests/build.rs also compiles the point-mass UR5 fixtures, after the arm.
    assert_eq!(planar::ROBOTS.len(), 3);
    assert_eq!(planar::ROBOTS[0].source(), "robots/planar_two_link.toml");
    for (q, qd, tau) in states() {
        let ctx = |f: &str| format!("compiled: {f} at q = {q:?}, qd = {qd:?}");
        assert_close(
            &ctx("M"),
            &flat(&compiled::mass_matrix(&q)),
            &cf::mass(&q),
            TOL,
            1e-3,
        );
        assert_close(
            &ctx("C"),
            &flat(&compiled::coriolis_matrix(&q, &qd)),
            &cf::coriolis(&q, &qd),
            TOL,
            1e-3,
        );
        assert_close(
            &ctx("G"),
            &compiled::gravity(&q),
            &cf::gravity(&q),
            TOL,
            1e-3,
        );
        assert_close(
            &ctx("Minv"),
            &flat(&compiled::mass_matrix_inverse(&q)),
            &cf::mass_inverse(&q),
            1e-11,
            1e-3,
        );
        assert_close(
            &ctx("qdd"),
            &compiled::forward_dynamics(&q, &qd, &tau),
            &cf::forward(&q, &qd, &tau),
            1e-11,
            1e-3,
        );
        let d = compiled::dynamics(&q, &qd);
        assert_close(&ctx("dynamics.m"), &flat(&d.m), &cf::mass(&q), TOL, 1e-3);
        assert_close(
            &ctx("dynamics.c"),
            &flat(&d.c),
            &cf::coriolis(&q, &qd),
            TOL,
            1e-3,
        );
        assert_close(&ctx("dynamics.g"), &d.g, &cf::gravity(&q), TOL, 1e-3);
        assert_close(
            &ctx("dynamics.minv"),
            &flat(&d.minv),
            &cf::mass_inverse(&q),
            1e-11,
            1e-3,
        );
        let c = cf::coriolis(&q, &qd);
        let g = cf::gravity(&q);
        let bias = [
            c[0] * qd[0] + c[1] * qd[1] + g[0],
            c[2] * qd[0] + c[3] * qd[1] + g[1],
        ];
        assert_close(&ctx("bias"), &compiled::bias(&q, &qd), &bias, TOL, 1e-3);
    }
}

/// The numeric reference agrees with the closed form too (so the cross-checks in
/// generated_vs_numeric.rs rest on a validated reference).
#[test]
fn numeric_reference_matches_closed_form() {
    let m = model();
    let mut ws = Workspace::new(&m);
    for (q, qd, _) in states() {
        let mut out = [0.0; 4];
        numeric::mass_matrix(&m, &mut ws, &q, &mut out).unwrap();
        assert_close("numeric M", &out, &cf::mass(&q), TOL, 1e-3);
        numeric::coriolis_matrix(&m, &mut ws, &q, &qd, &mut out).unwrap();
        assert_close("numeric C", &out, &cf::coriolis(&q, &qd), 1e-11, 1e-3);
        let mut g = [0.0; 2];
        numeric::gravity(&m, &mut ws, &q, &mut g).unwrap();
        assert_close("numeric G", &g, &cf::gravity(&q), TOL, 1e-3);
    }
}

fn golden_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("golden/planar_two_link.rs")
}

fn current_output() -> String {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/planar_two_link.toml");
    let opts = EmitOptions {
        runtime: "::symdyn_runtime".into(),
        source: "robots/planar_two_link.toml".into(),
        ..EmitOptions::default()
    };
    // generate_file, as Builder does: it also embeds the robot file as SOURCE_FILES.
    symdyn_codegen::generate_file(&file, &opts).unwrap().code
}

/// `generate` output is unchanged from the reviewed golden file (set SYMDYN_BLESS=1 to
/// rewrite it, see the module documentation).
#[test]
fn golden_file_is_current() {
    let now = current_output();
    let path = golden_path();
    if std::env::var("SYMDYN_BLESS").as_deref() == Ok("1") {
        std::fs::write(&path, &now).unwrap();
        eprintln!("blessed {}", path.display());
        return;
    }
    let golden = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run with SYMDYN_BLESS=1 to create it",
            path.display()
        )
    });
    if golden != now {
        let line = golden
            .lines()
            .zip(now.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(golden.lines().count().min(now.lines().count()));
        panic!(
            "generated code for planar_two_link differs from {} (first at line {}):\n golden: {:?}\n now:    {:?}\n\
             If the change is intended, rerun with SYMDYN_BLESS=1 and review the diff.",
            path.display(),
            line + 1,
            golden.lines().nth(line),
            now.lines().nth(line)
        );
    }
}

/// The code compiled into this crate by `Builder` (tests/build.rs) is the golden code: so the
/// golden file is exactly what the closed-form test above ran, and `Builder` writes the same
/// text as `generate`.
#[test]
fn compiled_code_is_the_golden_code() {
    let built =
        std::fs::read_to_string(Path::new(env!("OUT_DIR")).join("planar_two_link.rs")).unwrap();
    assert!(
        built == current_output(),
        "Builder output differs from generate() with the same options"
    );
    if std::env::var("SYMDYN_BLESS").as_deref() != Ok("1") {
        let golden = std::fs::read_to_string(golden_path()).unwrap();
        assert!(
            built == golden,
            "compiled planar_two_link.rs differs from tests/golden/planar_two_link.rs"
        );
    }
}

/// The golden file's text holds the arm's constants and functions (a sanity check that the
/// blessed file is not empty or for another robot).
#[test]
fn golden_file_describes_the_arm() {
    let golden = std::fs::read_to_string(golden_path()).unwrap();
    assert!(golden.starts_with("// @generated by symdyn-codegen"));
    for needle in [
        "pub const DOF: usize = 2;",
        "pub fn mass_matrix(q: &[f64; 2]) -> [[f64; 2]; 2]",
        "\"shoulder\"",
        "\"elbow\"",
        "pub struct PlanarTwoLink;",
        "::symdyn_runtime::Robot<2> for PlanarTwoLink",
    ] {
        assert!(golden.contains(needle), "golden file lacks `{needle}`");
    }
}
