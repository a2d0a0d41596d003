//! The JIT backend of the session's evaluator (a robot file's expansion compiled at run time
//! with Cranelift) against the compiled-in generated code, the interpreter and the numeric
//! reference, on every catalogue function.
//!
//! Against the generated code it is bit for bit: both compute every node of the same graph as
//! one IEEE operation on the same operand values, with the runtime's `sin_cos`, `sign` and
//! `tanh`, and the forward-dynamics derivatives are solved by the same LDLᵀ code. Against the
//! interpreter it is within 1e-12 (the interpreter takes sin and cos from the platform's libm,
//! 1–2 ulp away from the runtime's).

use symdyn_generated::{Argument, CallError, Function};
use symdyn_session::{BackendChoice, Evaluator, Failure};
use symdyn_test_support::{Rng, Scratch, workspace_root};
use symdyn_tests::rel_err;

/// Evaluates `f` at one state, one fresh buffer per result.
pub(crate) fn eval(
    robot: &Evaluator,
    f: Function,
    args: &[&[f64]],
) -> Result<Vec<Vec<f64>>, Failure> {
    let mut outs: Vec<Vec<f64>> = robot.output_lengths(f).map(|l| vec![f64::NAN; l]).collect();
    let mut slices: Vec<&mut [f64]> = outs.iter_mut().map(|v| &mut v[..]).collect();
    robot.evaluation().eval(f, args, &mut slices)?;
    Ok(outs)
}

/// A random state of `model`: angles inside the limits (and ±3 rad), speeds, torques and
/// accelerations.
pub(crate) fn state(rng: &mut Rng, model: &symdyn_model::Model) -> [Vec<f64>; 4] {
    let n = model.dof();
    let q = model
        .joints()
        .iter()
        .map(|j| rng.uniform(j.limits.lower.max(-3.0), j.limits.upper.min(3.0)))
        .collect();
    [
        q,
        rng.vec(n, -2.0, 2.0),
        rng.vec(n, -20.0, 20.0),
        rng.vec(n, -3.0, 3.0),
    ]
}

pub(crate) fn arguments(f: Function, s: &[Vec<f64>; 4]) -> Vec<&[f64]> {
    f.arguments()
        .iter()
        .map(|a| match a {
            Argument::Q => &s[0][..],
            Argument::Qd => &s[1][..],
            Argument::Tau => &s[2][..],
            Argument::Qdd => &s[3][..],
        })
        .collect()
}

fn same_bits(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn the_jit_is_bit_identical_to_the_generated_code_on_every_compiled_in_robot() {
    for r in symdyn_generated::ROBOTS {
        let sel = symdyn_session::select(r.name()).unwrap();
        let model = sel.model.clone();
        let compiled = Evaluator::of(symdyn_session::select(r.name()).unwrap(), false).unwrap();
        assert_eq!(compiled.backend.name(), "compiled");
        let jit = Evaluator::with_backend(sel, BackendChoice::Jit).unwrap();
        assert_eq!(jit.backend.name(), "jit", "{}", r.name());
        assert_eq!(jit.base_parameters, compiled.base_parameters);
        let mut rng = Rng::new(11);
        for _ in 0..200 {
            let s = state(&mut rng, &model);
            for f in Function::ALL {
                let args = arguments(f, &s);
                match (eval(&compiled, f, &args), eval(&jit, f, &args)) {
                    (Ok(c), Ok(j)) => assert!(same_bits(&c, &j), "{} {}", r.name(), f.name()),
                    (Err(a), Err(b)) => assert_eq!(a, b, "{} {}", r.name(), f.name()),
                    (c, j) => panic!("{} {}: {c:?} vs {j:?}", r.name(), f.name()),
                }
            }
        }
    }
}

/// Every function of `path`'s robot: the JIT against the interpreter (≤ 1e-12) and, where it
/// has the function, the numeric reference.
fn against_interpreter_and_numeric(path: &std::path::Path) {
    let model = symdyn_model::load_robot_file(path).unwrap();
    let source = path.display().to_string();
    let jit = Evaluator::jit(model.clone(), source.clone());
    assert_eq!(jit.backend.name(), "jit");
    let interpreted = Evaluator::interpreted(model.clone(), source);
    let numeric = jit.numeric();
    let mut rng = Rng::new(5);
    for _ in 0..10 {
        let s = state(&mut rng, &model);
        for f in Function::ALL {
            let args = arguments(f, &s);
            let j = eval(&jit, f, &args);
            let i = eval(&interpreted, f, &args);
            let (j, i) = match (j, i) {
                (Ok(j), Ok(i)) => (j, i),
                (Err(a), Err(b)) => {
                    assert_eq!(a, b);
                    assert!(!jit.has(f));
                    continue;
                }
                (j, i) => panic!("{path:?} {}: {j:?} vs {i:?}", f.name()),
            };
            for (k, (a, b)) in j.iter().zip(&i).enumerate() {
                let e = rel_err(a, b, 1.0);
                assert!(
                    e < 1e-12,
                    "{path:?} {} result {k}: jit vs interpreted {e:e}",
                    f.name()
                );
            }
            if let Ok(r) = eval(&numeric, f, &args) {
                let derivative = matches!(
                    f,
                    Function::InverseDynamicsDerivatives | Function::ForwardDynamicsDerivatives
                );
                let tol = if derivative { 1e-5 } else { 1e-9 };
                for (k, (a, b)) in j.iter().zip(&r).enumerate() {
                    let e = rel_err(a, b, 1.0);
                    assert!(
                        e < tol,
                        "{path:?} {} result {k}: jit vs numeric {e:e}",
                        f.name()
                    );
                }
            }
        }
    }
}

#[test]
fn the_jit_agrees_with_the_interpreter_and_the_numeric_reference_on_the_test_robots() {
    let dir = workspace_root().join("tests/robots");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for p in files {
        against_interpreter_and_numeric(&p);
    }
}

#[test]
fn a_robot_file_that_is_not_compiled_in_gets_the_jit() {
    let dir = tempfile_dir();
    let path = workspace_root().join("generated/robots/ur5.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("mass = 3.7"));
    let edited = dir.join("ur5.toml");
    std::fs::write(&edited, text.replacen("mass = 3.7", "mass = 3.8", 1)).unwrap();
    let sel = symdyn_session::select(edited.to_str().unwrap()).unwrap();
    assert!(sel.compiled.is_none());
    let robot = Evaluator::of(sel, false).unwrap();
    assert_eq!(robot.backend.name(), "jit");
    against_interpreter_and_numeric(&edited);
    // Forcing the compiled code of a robot that is not compiled in is an error.
    let sel = symdyn_session::select(edited.to_str().unwrap()).unwrap();
    assert!(Evaluator::with_backend(sel, BackendChoice::Compiled).is_err());
}

fn tempfile_dir() -> Scratch {
    Scratch::new("jit-test")
}

#[test]
fn bad_states_give_the_errors_of_the_generated_code() {
    let r = symdyn_generated::robot("baxter_left").unwrap();
    let model = symdyn_session::select("baxter_left").unwrap().model;
    let e = symdyn_codegen::dynamics::expand(&model);
    let jit = symdyn_session::JitRobot::new(&e, "baxter_left").unwrap();
    let short = [0.0; 6];
    let mut m = vec![0.0; 49];
    let compiled: CallError = r.mass_matrix_into(&short, &mut m).unwrap_err();
    let got = jit
        .eval(Function::MassMatrix, &[&short], &mut [&mut m])
        .unwrap_err();
    assert_eq!(got, compiled);
    let q = [0.0; 7];
    let qd_short = [0.0; 8];
    let compiled = r.coriolis_matrix_into(&q, &qd_short, &mut m).unwrap_err();
    let got = jit
        .eval(Function::CoriolisMatrix, &[&q, &qd_short], &mut [&mut m])
        .unwrap_err();
    assert_eq!(got, compiled);
}
