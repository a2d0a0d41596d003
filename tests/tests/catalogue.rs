//! The runtime's catalogue of functions ([`Function`]) is the one list: the emitter's
//! functions, the session's evaluator on every backend, `symdyn eval`'s fields and the Python
//! package's methods are all held to it here, so that a function added in one place only fails.

use std::collections::BTreeSet;

use symdyn_codegen::dynamics::expand;
use symdyn_codegen::emit::{UNCATALOGUED, catalogue_function, function_specs};
use symdyn_generated::{Availability, Function};
use symdyn_model::load_robot_file;
use symdyn_session::{Evaluator, Failure, NOT_FIELDS, fields};
use symdyn_test_support::Rng;
use symdyn_tests::{random_state, rel_err, workspace_root};

fn catalogue() -> BTreeSet<&'static str> {
    Function::ALL.iter().map(|f| f.name()).collect()
}

/// The catalogue functions `function_specs` emits for `model`, and the uncatalogued ones.
fn emitted(model: &symdyn_model::Model) -> (BTreeSet<&'static str>, BTreeSet<String>) {
    let mut cat = BTreeSet::new();
    let mut other = BTreeSet::new();
    for spec in function_specs(&expand(model)) {
        match catalogue_function(&spec.name) {
            Some(f) => {
                cat.insert(f.name());
            }
            None => {
                other.insert(spec.name.clone());
            }
        }
    }
    (cat, other)
}

fn singular_model() -> symdyn_model::Model {
    load_robot_file(&workspace_root().join("tests/robots/ur5_point_mass.toml")).unwrap()
}

#[test]
fn the_emitter_names_every_function_after_the_catalogue() {
    let uncatalogued: BTreeSet<String> = UNCATALOGUED.iter().map(|(n, _)| n.to_string()).collect();
    let baxter = symdyn_session::select("baxter_left").unwrap().model;
    let (cat, other) = emitted(&baxter);
    assert_eq!(
        cat,
        catalogue(),
        "a regular robot has every catalogue function"
    );
    assert_eq!(
        other, uncatalogued,
        "emitted functions outside the catalogue"
    );
    // A singular M: the functions every robot has, less inverse dynamics, which such a robot
    // gets from the runtime's `InverseDynamics` default (M q̈ + C q̇ + G of its generated parts).
    let (cat, other) = emitted(&singular_model());
    let every: BTreeSet<&str> = Function::ALL
        .iter()
        .filter(|f| f.availability() == Availability::Every)
        .map(|f| f.name())
        .collect();
    let missing: Vec<&str> = every.difference(&cat).copied().collect();
    assert_eq!(missing, ["inverse_dynamics"]);
    assert!(cat.is_subset(&every));
    assert!(other.is_subset(&uncatalogued));
}

#[test]
fn every_result_is_an_eval_field_or_says_why_not() {
    let in_fields: BTreeSet<&str> = fields().iter().map(|f| f.function().name()).collect();
    let not: BTreeSet<&str> = NOT_FIELDS.iter().map(|(f, _)| f.name()).collect();
    assert!(
        in_fields.is_disjoint(&not),
        "{:?}",
        in_fields.intersection(&not)
    );
    let both: BTreeSet<&str> = in_fields.union(&not).copied().collect();
    assert_eq!(both, catalogue());
    // The field names are the catalogue's result names (plus the parameters beside the
    // regressors), unique.
    let names: Vec<&str> = fields().iter().map(|f| f.name()).collect();
    let unique: BTreeSet<&str> = names.iter().copied().collect();
    assert_eq!(names.len(), unique.len());
    for f in fields() {
        if let symdyn_session::Field::Result(func, k) = f {
            assert_eq!(f.name(), func.outputs()[k].name);
        }
    }
}

#[test]
fn the_python_package_has_a_method_and_a_stub_per_function() {
    let root = workspace_root();
    let methods = std::fs::read_to_string(root.join("python/src/robot.rs")).unwrap();
    let stubs = std::fs::read_to_string(root.join("python/symdyn/_symdyn.pyi")).unwrap();
    for f in Function::ALL {
        let name = f.name();
        assert!(
            methods.contains(&format!("fn {name}<'py>(")),
            "python/src/robot.rs has no method `{name}`"
        );
        assert!(
            methods.contains(&format!("Function::{f:?}, &[")),
            "python method `{name}` does not call Function::{f:?}"
        );
        assert!(
            stubs.contains(&format!("    def {name}(")),
            "python/symdyn/_symdyn.pyi has no stub for `{name}`"
        );
    }
}

/// Evaluates `f` at one state, one fresh buffer per result.
fn eval(robot: &Evaluator, f: Function, args: &[&[f64]]) -> Result<Vec<Vec<f64>>, Failure> {
    let mut outs: Vec<Vec<f64>> = robot.output_lengths(f).map(|l| vec![0.0; l]).collect();
    let mut slices: Vec<&mut [f64]> = outs.iter_mut().map(|v| &mut v[..]).collect();
    robot.evaluation().eval(f, args, &mut slices)?;
    Ok(outs)
}

/// The arguments of `f` at a random state of `robot` (τ a plausible torque, q̈ random).
fn arguments(f: Function, s: &symdyn_tests::State) -> Vec<Vec<f64>> {
    use symdyn_generated::Argument;
    f.arguments()
        .iter()
        .map(|a| match a {
            Argument::Q => s.q.clone(),
            Argument::Qd => s.qd.clone(),
            // The torques double as accelerations, as in the other cross-checks.
            Argument::Qdd => s.tau.iter().map(|t| t / 10.0).collect(),
            Argument::Tau => s.tau.clone(),
        })
        .collect()
}

#[test]
fn every_function_agrees_on_the_three_backends() {
    let sel = symdyn_session::select("baxter_left").unwrap();
    let limits: Vec<_> = sel.compiled.unwrap().limits().to_vec();
    let compiled = Evaluator::of(sel, false).unwrap();
    let interpreted = Evaluator::interpreted((*compiled.model).clone(), "baxter_left".into());
    let numeric = compiled.numeric();
    let mut rng = Rng::new(7);
    for _ in 0..3 {
        let s = random_state(&mut rng, &limits);
        for f in Function::ALL {
            let args = arguments(f, &s);
            let args: Vec<&[f64]> = args.iter().map(|v| &v[..]).collect();
            let c = eval(&compiled, f, &args).unwrap();
            let i = eval(&interpreted, f, &args).unwrap();
            for (k, (a, b)) in c.iter().zip(&i).enumerate() {
                let e = rel_err(a, b, 1.0);
                assert!(
                    e < 1e-12,
                    "{} result {k}: compiled vs interpreted {e:e}",
                    f.name()
                );
            }
            match eval(&numeric, f, &args) {
                Ok(r) => {
                    // The numeric reference differentiates by central differences.
                    let derivative = matches!(
                        f,
                        Function::InverseDynamicsDerivatives | Function::ForwardDynamicsDerivatives
                    );
                    let tol = if derivative { 1e-5 } else { 1e-9 };
                    for (k, (a, b)) in c.iter().zip(&r).enumerate() {
                        let e = rel_err(a, b, 1.0);
                        assert!(
                            e < tol,
                            "{} result {k}: compiled vs numeric {e:e}",
                            f.name()
                        );
                    }
                }
                Err(Failure::NotAvailable(_)) => {
                    assert!(matches!(f, Function::Regressor | Function::BaseRegressor));
                }
                Err(e) => panic!("{}: {e}", f.name()),
            }
        }
    }
}

#[test]
fn a_singular_robot_has_exactly_the_functions_every_robot_has() {
    let model = singular_model();
    let n = model.dof();
    let robot = Evaluator::interpreted(model, "ur5_point_mass".into());
    let zeros = vec![0.1; n];
    for f in Function::ALL {
        let args: Vec<&[f64]> = f.arguments().iter().map(|_| &zeros[..]).collect();
        let r = eval(&robot, f, &args);
        match f.availability() {
            Availability::Every => assert!(r.is_ok(), "{}: {:?}", f.name(), r.err()),
            Availability::RegularMass => {
                assert!(matches!(r, Err(Failure::NotAvailable(_))), "{}", f.name())
            }
        }
        assert_eq!(robot.has(f), f.availability() == Availability::Every);
    }
}
