//! The JIT against the graph evaluated with the runtime's math, node by node: every catalogue
//! function of every robot file under `generated/robots/` and `tests/robots/`, bit for bit
//! (the values do not depend on the order of operations: each node is one IEEE operation on
//! its operands), split into parts or not; and a call allocates nothing.

use std::path::PathBuf;

use symdyn_codegen::dynamics::{Expansion, expand};
use symdyn_codegen::expr::{Graph, Id, Node};
use symdyn_jit::{Jit, JitRobot, OptLevel, Options, Spec, roots};
use symdyn_runtime::{Argument, Function};
use symdyn_test_support::{Rng, allocations, robots_dir, workspace_root};

#[global_allocator]
static GLOBAL: symdyn_test_support::CountingAlloc = symdyn_test_support::CountingAlloc;

/// `roots` at `vars`, each node computed as the generated code computes it (the runtime's
/// `sin_cos`, `sign`, `tanh`).
fn eval(g: &Graph, roots: &[Id], vars: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; g.len()];
    for id in g.reachable(roots) {
        let x = |i: Id| v[i.index()];
        v[id.index()] = match g.node(id) {
            Node::Const(b) => f64::from_bits(b),
            Node::Var(var) => vars[var.0 as usize],
            Node::Add(a, b) => x(a) + x(b),
            Node::Sub(a, b) => x(a) - x(b),
            Node::Mul(a, b) => x(a) * x(b),
            Node::Div(a, b) => x(a) / x(b),
            Node::Neg(a) => -x(a),
            Node::Sin(a) => symdyn_runtime::math::sin_cos(x(a)).0,
            Node::Cos(a) => symdyn_runtime::math::sin_cos(x(a)).1,
            Node::Sign(a) => symdyn_runtime::math::sign(x(a)),
            Node::Tanh(a) => symdyn_runtime::math::tanh(x(a)),
        };
    }
    roots.iter().map(|r| v[r.index()]).collect()
}

fn robot_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in [robots_dir(), workspace_root().join("tests/robots")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    files
}

fn load(p: &PathBuf) -> (symdyn_model::Model, Expansion) {
    let model = symdyn_model::load_robot_file(p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    let e = expand(&model);
    (model, e)
}

/// A random state `[q | q̇ | τ | q̈]` inside the joint limits.
fn state(rng: &mut Rng, model: &symdyn_model::Model) -> Vec<f64> {
    let n = model.dof();
    let mut s = Vec::with_capacity(4 * n);
    for j in model.joints() {
        s.push(rng.uniform(j.limits.lower.max(-3.0), j.limits.upper.min(3.0)));
    }
    for _ in 0..3 * n {
        s.push(rng.uniform(-2.0, 2.0));
    }
    s
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn every_function_of_every_robot_file_is_bit_identical_to_the_graph() {
    for p in robot_files() {
        let (model, e) = load(&p);
        let jit = JitRobot::new(&e, "robot").unwrap();
        let n = e.n;
        let mut rng = Rng::new(7);
        for _ in 0..5 {
            let s = state(&mut rng, &model);
            for f in Function::ALL {
                if !jit.has(f) {
                    assert!(f.needs_forward_dynamics() && e.minv.is_empty());
                    continue;
                }
                let want = eval(&e.graph, &roots(&e, f), &s);
                let mut got = vec![f64::NAN; want.len()];
                jit.function(f).unwrap().call(&s, &mut got).unwrap();
                assert!(same_bits(&got, &want), "{p:?} {f:?}");
                // Through `eval`, one slice per result.
                let args: Vec<&[f64]> = f
                    .arguments()
                    .iter()
                    .map(|a| {
                        let k = match a {
                            Argument::Q => 0,
                            Argument::Qd => 1,
                            Argument::Tau => 2,
                            Argument::Qdd => 3,
                        };
                        &s[k * n..(k + 1) * n]
                    })
                    .collect();
                let mut bufs: Vec<Vec<f64>> = f
                    .outputs()
                    .iter()
                    .map(|o| vec![f64::NAN; o.shape.dims(jit.counts()).len()])
                    .collect();
                let mut out: Vec<&mut [f64]> = bufs.iter_mut().map(|b| &mut b[..]).collect();
                jit.eval(f, &args, &mut out).unwrap();
                if f != Function::ForwardDynamicsDerivatives {
                    assert!(same_bits(&bufs.concat(), &want), "{p:?} {f:?} eval");
                } else {
                    let nn = n * n;
                    let factor = &want[2 * nn..];
                    let mut dq = want[..nn].to_vec();
                    let mut dqd = want[nn..2 * nn].to_vec();
                    let mut dtau: Vec<f64> = (0..nn).map(|k| f64::from(k / n == k % n)).collect();
                    for b in [&mut dq, &mut dqd, &mut dtau] {
                        symdyn_runtime::ldl_solve_flat(n, factor, b);
                    }
                    dq.iter_mut().chain(dqd.iter_mut()).for_each(|v| *v = -*v);
                    assert!(
                        same_bits(&bufs.concat(), &[dq, dqd, dtau].concat()),
                        "{p:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn parts_and_optimization_levels_give_the_same_bits() {
    let (model, e) = load(&robots_dir().join("baxter_left.toml"));
    let specs: Vec<Spec> = Function::ALL
        .into_iter()
        .map(|f| Spec {
            name: f.name().into(),
            roots: roots(&e, f),
        })
        .collect();
    let whole = Jit::compile(
        &e.graph,
        4 * e.n,
        &specs,
        &Options {
            max_ops_per_part: usize::MAX,
            ..Options::default()
        },
    )
    .unwrap();
    let small = Jit::compile(
        &e.graph,
        4 * e.n,
        &specs,
        &Options {
            max_ops_per_part: 37,
            opt_level: OptLevel::None,
            verify: true,
            inline_sin_cos: false,
            lanes: true,
        },
    )
    .unwrap();
    assert!(small.functions().all(|f| f.parts() > 1 || f.ops() <= 37));
    assert!(whole.functions().all(|f| f.parts() == 1));
    let mut rng = Rng::new(3);
    let mut prev = state(&mut rng, &model);
    for _ in 0..10 {
        let s = state(&mut rng, &model);
        for (k, spec) in specs.iter().enumerate() {
            let want = eval(&e.graph, &spec.roots, &s);
            for jit in [&whole, &small] {
                let mut got = vec![f64::NAN; want.len()];
                jit.function(k).call(&s, &mut got).unwrap();
                assert!(same_bits(&got, &want), "{}", spec.name);
                // The lane function: this state in lane 1, beside the previous one.
                let two: Vec<f64> = prev.iter().chain(&s).copied().collect();
                let mut lanes = vec![f64::NAN; 2 * want.len()];
                jit.function(k).call_lanes(&two, &mut lanes).unwrap();
                let first = eval(&e.graph, &spec.roots, &prev);
                assert!(
                    same_bits(&lanes[..want.len()], &first),
                    "{} lane 0",
                    spec.name
                );
                assert!(
                    same_bits(&lanes[want.len()..], &want),
                    "{} lane 1",
                    spec.name
                );
            }
        }
        prev = s;
    }
}

#[test]
fn sign_and_tanh_are_the_runtimes() {
    let mut g = Graph::new();
    let x = g.var(symdyn_codegen::expr::Var(0));
    let s = g.sign(x);
    let t = g.tanh(x);
    let sn = g.sin(x);
    let specs = [Spec {
        name: "f".into(),
        roots: vec![s, t, sn, x],
    }];
    let jit = Jit::compile(&g, 1, &specs, &Options::default()).unwrap();
    for v in [
        0.0,
        -0.0,
        1e-300,
        -2.5,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        3e5,
    ] {
        let mut out = [0.0; 4];
        jit.function(0).call(&[v], &mut out).unwrap();
        let want = [
            symdyn_runtime::math::sign(v),
            symdyn_runtime::math::tanh(v),
            symdyn_runtime::math::sin(v),
            v,
        ];
        assert!(same_bits(&out, &want), "{v}: {out:?} {want:?}");
        // Beside every other value in the other lane, either way round.
        for w in [0.0, -0.0, 1e-300, -2.5, f64::NAN, f64::INFINITY, 3e5] {
            let mut other = [0.0; 4];
            jit.function(0).call(&[w], &mut other).unwrap();
            let mut lanes = [0.0; 8];
            jit.function(0).call_lanes(&[v, w], &mut lanes).unwrap();
            assert!(
                same_bits(&lanes[..4], &out) && same_bits(&lanes[4..], &other),
                "{v} {w}"
            );
            jit.function(0).call_lanes(&[w, v], &mut lanes).unwrap();
            assert!(
                same_bits(&lanes[..4], &other) && same_bits(&lanes[4..], &out),
                "{w} {v}"
            );
        }
    }
}

#[test]
fn sin_cos_written_out_is_the_runtimes_bit_for_bit() {
    let mut g = Graph::new();
    let x = g.var(symdyn_codegen::expr::Var(0));
    let specs = [Spec {
        name: "f".into(),
        roots: vec![g.sin(x), g.cos(x)],
    }];
    let jit = Jit::compile(&g, 1, &specs, &Options::default()).unwrap();
    let called = Jit::compile(
        &g,
        1,
        &specs,
        &Options {
            inline_sin_cos: false,
            ..Options::default()
        },
    )
    .unwrap();
    let mut values = vec![
        0.0,
        -0.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e5,
        -1e5,
        99_999.99,
        1e300,
        5e-324,
        f64::MIN_POSITIVE,
    ];
    for i in -100_000..=100_000 {
        values.push(i as f64 * 3.3e-4);
    }
    for k in -200..=200 {
        let b = k as f64 * std::f64::consts::FRAC_PI_4;
        for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
            values.push(b + d);
        }
    }
    let mut rng = Rng::new(2);
    for _ in 0..100_000 {
        values.push(rng.uniform(-1.2e5, 1.2e5));
    }
    for (k, &v) in values.iter().enumerate() {
        let (s, c) = symdyn_runtime::math::sin_cos(v);
        // The lane functions, beside the previous value (NaN, ±∞ and |x| ≥ 10⁵ beside
        // in-range values: the runtime's fallback for both lanes).
        let w = values[k.saturating_sub(1)];
        let (sw, cw) = symdyn_runtime::math::sin_cos(w);
        for j in [&jit, &called] {
            let mut out = [0.0; 2];
            j.function(0).call(&[v], &mut out).unwrap();
            assert!(same_bits(&out, &[s, c]), "{v:e}: {out:?} vs {:?}", (s, c));
            let mut lanes = [0.0; 4];
            j.function(0).call_lanes(&[w, v], &mut lanes).unwrap();
            assert!(same_bits(&lanes, &[sw, cw, s, c]), "{w:e} {v:e}: {lanes:?}");
        }
    }
}

#[test]
fn lengths_are_checked() {
    let (_, e) = load(&robots_dir().join("puma560.toml"));
    let jit = JitRobot::new(&e, "puma560").unwrap();
    let m = jit.function(Function::MassMatrix).unwrap();
    let mut out = vec![0.0; 36];
    assert!(m.call(&[0.0; 23], &mut out).is_err());
    assert!(m.call(&[0.0; 24], &mut out[..35]).is_err());
    m.call(&[0.0; 24], &mut out).unwrap();
    let q = [0.0; 5];
    let mut o = vec![0.0; 36];
    let err = jit.eval(Function::MassMatrix, &[&q], &mut [&mut o]);
    assert!(err.is_err());
}

#[test]
fn counter_counts() {
    let n = allocations(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(n >= 1);
}

#[test]
fn calls_do_not_allocate() {
    let (model, e) = load(&robots_dir().join("baxter_left.toml"));
    let jit = JitRobot::new(&e, "baxter_left").unwrap();
    let n = e.n;
    let s = state(&mut Rng::new(1), &model);
    let mut bufs: Vec<Vec<Vec<f64>>> = Function::ALL
        .iter()
        .map(|f| {
            f.outputs()
                .iter()
                .map(|o| vec![0.0; o.shape.dims(jit.counts()).len()])
                .collect()
        })
        .collect();
    let mut flat: Vec<Vec<f64>> = Function::ALL
        .iter()
        .map(|&f| vec![0.0; roots(&e, f).len()])
        .collect();
    let args: [&[f64]; 3] = [&s[..n], &s[n..2 * n], &s[2 * n..3 * n]];
    let count = allocations(|| {
        for _ in 0..3 {
            for (k, f) in Function::ALL.into_iter().enumerate() {
                let a = &args[..f.arguments().len()];
                let mut out: [&mut [f64]; 4] = Default::default();
                let outs = &mut bufs[k];
                for (slot, b) in out.iter_mut().zip(outs.iter_mut()) {
                    *slot = &mut b[..];
                }
                jit.eval(f, a, &mut out[..f.outputs().len()]).unwrap();
                jit.function(f).unwrap().call(&s, &mut flat[k]).unwrap();
            }
        }
    });
    assert_eq!(count, 0);
}

#[test]
fn batches_do_not_allocate() {
    let (_, e) = load(&robots_dir().join("baxter_left.toml"));
    let jit = JitRobot::new(&e, "baxter_left").unwrap();
    let (n, states) = (e.n, 5);
    let s = Rng::new(2).vec(3 * states * n, -1.0, 1.0);
    let mut bufs: Vec<Vec<Vec<f64>>> = Function::ALL
        .iter()
        .map(|f| {
            f.outputs()
                .iter()
                .map(|o| vec![0.0; states * o.shape.dims(jit.counts()).len()])
                .collect()
        })
        .collect();
    let k = states * n;
    let args: [&[f64]; 3] = [&s[..k], &s[k..2 * k], &s[2 * k..]];
    let count = allocations(|| {
        for (k, f) in Function::ALL.into_iter().enumerate() {
            let a = &args[..f.arguments().len()];
            let mut out: [&mut [f64]; 4] = Default::default();
            for (slot, b) in out.iter_mut().zip(bufs[k].iter_mut()) {
                *slot = &mut b[..];
            }
            jit.eval_batch(f, a, &mut out[..f.outputs().len()]).unwrap();
        }
    });
    assert_eq!(count, 0);
}

#[test]
fn dropping_frees_the_code() {
    // Compiling and dropping many times must not exhaust memory (the module is freed).
    let (_, e) = load(&workspace_root().join("tests/robots/planar_two_link.toml"));
    for _ in 0..50 {
        let j = JitRobot::new(&e, "planar").unwrap();
        assert!(j.has(Function::MassMatrix));
    }
}
