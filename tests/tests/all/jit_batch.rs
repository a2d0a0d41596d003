//! The JIT's batches (`JitRobot::eval_batch`, the lane functions: `LANES` states per call in
//! vector registers, the rest one by one) against the scalar JIT, state by state and bit for
//! bit, on every robot file and every catalogue function, including a batch whose length is not
//! a multiple of the lane count and batches with a NaN in one state.

use symdyn_generated::{Argument, Function};
use symdyn_session::JitRobot;
use symdyn_test_support::{Rng, workspace_root};

/// Every robot file of `generated/robots/` and `tests/robots/`.
fn robot_files() -> Vec<std::path::PathBuf> {
    let mut files = Vec::new();
    for dir in ["generated/robots", "tests/robots"] {
        for e in std::fs::read_dir(workspace_root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|e| e == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 10, "{files:?}");
    files
}

/// `states` random states: q, q̇, τ, q̈ each `states · n` values.
fn batch(rng: &mut Rng, n: usize, states: usize) -> [Vec<f64>; 4] {
    [
        rng.vec(states * n, -3.0, 3.0),
        rng.vec(states * n, -2.0, 2.0),
        rng.vec(states * n, -20.0, 20.0),
        rng.vec(states * n, -3.0, 3.0),
    ]
}

fn arguments(f: Function, s: &[Vec<f64>; 4]) -> Vec<&[f64]> {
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

/// `f` of `jit` (`b` base parameters) over the batch `s` through `eval_batch`, and state by state through `eval`;
/// asserts the two bit for bit.
fn assert_batch_is_scalar(jit: &JitRobot, name: &str, f: Function, s: &[Vec<f64>; 4]) {
    let n = jit.dof();
    let args = arguments(f, s);
    let states = s[0].len() / n;
    let lens: Vec<usize> = f
        .outputs()
        .iter()
        .map(|o| o.shape.dims(jit.counts()).len())
        .collect();
    let mut batched: Vec<Vec<f64>> = lens.iter().map(|l| vec![0.5; l * states]).collect();
    let mut slices: Vec<&mut [f64]> = batched.iter_mut().map(|v| &mut v[..]).collect();
    jit.eval_batch(f, &args, &mut slices).unwrap();
    for i in 0..states {
        let state: Vec<&[f64]> = args.iter().map(|a| &a[i * n..(i + 1) * n]).collect();
        let mut one: Vec<Vec<f64>> = lens.iter().map(|&l| vec![0.25; l]).collect();
        let mut slices: Vec<&mut [f64]> = one.iter_mut().map(|v| &mut v[..]).collect();
        jit.eval(f, &state, &mut slices).unwrap();
        for (k, (b, o)) in batched.iter().zip(&one).enumerate() {
            let l = lens[k];
            let b = &b[i * l..(i + 1) * l];
            assert!(
                b.iter().zip(o).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{name} {} state {i} of {states}, result {k}:\n{b:?}\n{o:?}",
                f.name()
            );
        }
    }
}

#[test]
fn jit_batches_are_bit_identical_to_the_scalar_jit_on_every_robot_file() {
    let mut rng = Rng::new(23);
    for path in robot_files() {
        let model = symdyn_model::load_robot_file(&path).unwrap();
        let e = symdyn_codegen::dynamics::expand(&model);
        let name = path.file_name().unwrap().to_str().unwrap();
        let jit = JitRobot::new(&e, "robot").unwrap();
        let n = jit.dof();
        // 7 states: three lane pairs and a tail of one; 1 state: the tail alone.
        let s7 = batch(&mut rng, n, 7);
        let s1 = batch(&mut rng, n, 1);
        let mut nan = batch(&mut rng, n, 5);
        for (block, v) in nan.iter_mut().enumerate() {
            // A NaN in state 2 (a lane pair's first lane) of every argument block but q̈;
            // state 4 (the tail) gets one in q.
            if block < 3 {
                v[2 * n + n / 2] = f64::NAN;
            }
        }
        nan[0][4 * n] = f64::NAN;
        for (f, code) in jit.functions() {
            assert!(code.has_lanes(), "{name} {}", f.name());
            for s in [&s7, &s1, &nan] {
                assert_batch_is_scalar(&jit, name, f, s);
            }
        }
    }
}
