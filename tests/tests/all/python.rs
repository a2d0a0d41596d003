//! The Python package (`python/`): builds its wheel with maturin in a virtual environment kept
//! under the target dir (`CARGO_TARGET_TMPDIR/python`, reused between runs), installs it, and
//! runs its pytest suite, failing with pytest's output. The expected values are written here,
//! from the generated code (`AnyRobot`, scalar), so that pytest holds the package's results,
//! batched or not, to them bit for bit.
//!
//! Needs `python3` with `venv` and `pip`, and PyPI for maturin, numpy, pytest and mujoco (the
//! independent dynamics check and plant of `test_mujoco.py`; installed once into the virtual
//! environment). `SYMDYN_SKIP_PYTHON=1` skips it, saying so; without it a
//! missing interpreter is a failure, never a silent skip. `SYMDYN_PYTHON` names another
//! interpreter. The wheel is a debug build (f64 results are bit-identical to release: Rust
//! never contracts FMAs) in its own target dir: the outer `cargo test` holds the lock on the
//! main one.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{Map, Value, json};
use symdyn_generated::AnyRobot;
use symdyn_test_support::Rng;

/// States per robot in the expected-values file.
const STATES: usize = 12;

fn run(c: &mut Command, what: &str) -> String {
    let out = c
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run {:?}: {e}", c.get_program()));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{what} failed:\n{text}");
    text
}

/// The virtual environment's interpreter, created (and given maturin, numpy, pytest, mujoco) if
/// needed.
fn venv(work: &Path) -> PathBuf {
    let python = std::env::var("SYMDYN_PYTHON").unwrap_or_else(|_| "python3".into());
    let venv = work.join("venv");
    let bin = venv.join("bin/python");
    if !bin.is_file() {
        let probe = Command::new(&python).arg("--version").output();
        assert!(
            probe.as_ref().is_ok_and(|o| o.status.success()),
            "the Python package's tests need `{python}` (CPython ≥ 3.9 with venv and pip) and \
             PyPI; install it, point SYMDYN_PYTHON at one, or opt out with SYMDYN_SKIP_PYTHON=1"
        );
        run(
            Command::new(&python).args(["-m", "venv"]).arg(&venv),
            "python3 -m venv",
        );
    }
    // `mujoco.MjSpec`, not just `import mujoco`: a half-removed mujoco (its split packages
    // left behind) still imports as an empty namespace package.
    let ready = Command::new(&bin)
        .args(["-c", "import numpy, pytest, maturin, mujoco; mujoco.MjSpec"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ready {
        run(
            Command::new(&bin).args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "maturin>=1.16,<2",
                "numpy>=2",
                "pytest",
                "mujoco>=3.3,<5",
            ]),
            "pip install maturin numpy pytest mujoco (needs PyPI)",
        );
    }
    bin
}

fn flat(m: &[f64]) -> Value {
    json!(m)
}

/// One state of `r` and every result of the generated code at it.
fn expected_state(r: &dyn AnyRobot, rng: &mut Rng) -> Value {
    let n = r.dof();
    let b = r.inertial_parameters().base_count();
    let q = rng.vec(n, -2.0, 2.0);
    let qd = rng.vec(n, -2.0, 2.0);
    let qdd = rng.vec(n, -5.0, 5.0);
    let tau = rng.vec(n, -20.0, 20.0);
    let z = |k: usize| vec![0.0; k];
    let (mut m, mut c, mut g, mut minv) = (z(n * n), z(n * n), z(n), z(n * n));
    r.dynamics_into(&q, &qd, &mut m, &mut c, &mut g, &mut minv)
        .unwrap();
    let (mut bias, mut f, mut t, mut a) = (z(n), z(n), z(n), z(n));
    r.bias_into(&q, &qd, &mut bias).unwrap();
    r.friction_into(&qd, &mut f).unwrap();
    r.inverse_dynamics_into(&q, &qd, &qdd, &mut t).unwrap();
    r.forward_dynamics_into(&q, &qd, &tau, &mut a).unwrap();
    let (mut pose, mut jac, mut jdot) = (z(16), z(6 * n), z(6));
    r.tool_pose_into(&q, &mut pose).unwrap();
    r.tool_jacobian_into(&q, &mut jac).unwrap();
    r.tool_jacobian_dot_qd_into(&q, &qd, &mut jdot).unwrap();
    let (mut dq, mut dqd) = (z(n * n), z(n * n));
    r.inverse_dynamics_derivatives_into(&q, &qd, &qdd, &mut dq, &mut dqd)
        .unwrap();
    let (mut fq, mut fqd, mut ft) = (z(n * n), z(n * n), z(n * n));
    r.forward_dynamics_derivatives_into(&q, &qd, &tau, &mut fq, &mut fqd, &mut ft)
        .unwrap();
    let (mut y, mut yb) = (z(10 * n * n), z(n * b));
    r.regressor_into(&q, &qd, &qdd, &mut y).unwrap();
    r.base_regressor_into(&q, &qd, &qdd, &mut yb).unwrap();
    let mut s = Map::new();
    for (k, v) in [
        ("q", &q),
        ("qd", &qd),
        ("qdd", &qdd),
        ("tau_in", &tau),
        ("M", &m),
        ("C", &c),
        ("G", &g),
        ("Minv", &minv),
        ("bias", &bias),
        ("F", &f),
        ("tau", &t),
        ("qdd_out", &a),
        ("T_tip", &pose),
        ("J_tip", &jac),
        ("Jdot_qd", &jdot),
        ("dtau_dq", &dq),
        ("dtau_dqd", &dqd),
        ("dqdd_dq", &fq),
        ("dqdd_dqd", &fqd),
        ("dqdd_dtau", &ft),
        ("Y", &y),
        ("Yb", &yb),
    ] {
        s.insert(k.into(), flat(v));
    }
    Value::Object(s)
}

/// `{robot: {dof, base_count, joint_names, states: [...]}}` for every compiled-in robot.
fn expected() -> Value {
    let mut rng = Rng::new(20261216);
    let mut robots = Map::new();
    for r in symdyn_generated::ROBOTS {
        let states: Vec<Value> = (0..STATES).map(|_| expected_state(*r, &mut rng)).collect();
        let p = r.inertial_parameters();
        robots.insert(
            r.name().into(),
            json!({
                "dof": r.dof(),
                "base_count": p.base_count(),
                "joint_names": r.joint_names(),
                "parameters": p.standard,
                "base_parameters": p.base,
                // JSON has no infinity (a missing limit): "inf", which numpy parses.
                "effort": r.limits().iter().map(|l| if l.effort.is_finite() {
                    json!(l.effort)
                } else {
                    json!(l.effort.to_string())
                }).collect::<Vec<_>>(),
                "source": r.source(),
                "states": states,
            }),
        );
    }
    Value::Object(robots)
}

/// Builds the wheel (debug) into `work/wheels` and installs it into the environment.
fn build_and_install(root: &Path, work: &Path, python: &Path) {
    let wheels = work.join("wheels");
    let _ = std::fs::remove_dir_all(&wheels);
    let maturin = python.with_file_name("maturin");
    run(
        Command::new(&maturin)
            .current_dir(root)
            .env_remove("RUSTFLAGS")
            .env("CARGO_TARGET_DIR", work.join("target"))
            // No debug info: a third less to compile and link, and the tests need none.
            .env("CARGO_PROFILE_DEV_DEBUG", "0")
            .args([
                "build",
                "--quiet",
                "--locked",
                "-m",
                "python/Cargo.toml",
                "--out",
            ])
            .arg(&wheels)
            .args(["-i"])
            .arg(python),
        "maturin build -m python/Cargo.toml",
    );
    let wheel = std::fs::read_dir(&wheels)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "whl"))
        .expect("maturin wrote a wheel");
    run(
        Command::new(python)
            .args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "--force-reinstall",
                "--no-deps",
            ])
            .arg(&wheel),
        "pip install the wheel",
    );
}

#[test]
fn python_package_pytest_suite() {
    if std::env::var("SYMDYN_SKIP_PYTHON").is_ok_and(|v| v == "1") {
        eprintln!("SKIPPED: the Python package's tests (SYMDYN_SKIP_PYTHON=1)");
        return;
    }
    let root = symdyn_tests::workspace_root();
    let work = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("python");
    std::fs::create_dir_all(&work).unwrap();
    let python = venv(&work);
    let fixture = work.join("expected.json");
    std::fs::write(&fixture, expected().to_string()).unwrap();
    build_and_install(&root, &work, &python);
    let out = run(
        Command::new(&python)
            .current_dir(work.as_path())
            .env("SYMDYN_EXPECTED", &fixture)
            .env("SYMDYN_ROOT", &root)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(root.join("python/tests")),
        "pytest python/tests",
    );
    eprintln!("{out}");
}
