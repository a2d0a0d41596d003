//! Random valid robot files (DH chains of 1 to 4 joints, revolute or prismatic, with mass,
//! centre of mass, inertia, armature and friction drawn from the input) → the symbolic
//! expansion compiled by the JIT and interpreted: every catalogue function the robot has, at a
//! state drawn from the input, agrees between the two (the JIT is the interpreter's graph in
//! the emitter's schedule; the interpreter takes sin and cos from libm, so they agree to
//! rounding, not bit for bit); never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use symdyn_session::{Backend, Evaluator, Function};

/// Reads the input as a stream of numbers in given ranges (zeros once it runs out).
struct Draw<'a>(&'a [u8]);

impl Draw<'_> {
    fn byte(&mut self) -> u8 {
        let (b, rest) = self.0.split_first().map_or((0, &[][..]), |(b, r)| (*b, r));
        self.0 = rest;
        b
    }
    /// A number in `[lo, hi]`, 256 levels.
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * f64::from(self.byte()) / 255.0
    }
}

/// One link of the robot file: geometry, type and inertial figures from `d`.
fn link(d: &mut Draw, j: usize) -> String {
    let kind = if d.byte() % 4 == 0 { "prismatic" } else { "revolute" };
    let alpha = [0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2, d.range(-3.0, 3.0)]
        [usize::from(d.byte() % 4)];
    // Principal moments that satisfy the triangle inequality: sums of two positive parts.
    let (x, y, z) = (d.range(0.01, 0.5), d.range(0.01, 0.5), d.range(0.01, 0.5));
    let (ixx, iyy, izz) = (y + z, x + z, x + y);
    format!(
        "[[link]]\njoint = \"j{j}\"\ntype = \"{kind}\"\na = {a:?}\nd = {dd:?}\nalpha = {alpha:?}\n\
         theta_offset = {th:?}\nmass = {m:?}\ncom = [{cx:?}, {cy:?}, {cz:?}]\n\
         inertia = [[{ixx:?}, 0.0, 0.0], [0.0, {iyy:?}, 0.0], [0.0, 0.0, {izz:?}]]\n\
         armature = {arm:?}\nviscous = {v:?}\ncoulomb = {c:?}\n",
        a = d.range(-0.5, 0.5),
        dd = d.range(-0.5, 0.5),
        th = d.range(-3.0, 3.0),
        m = d.range(0.1, 5.0),
        cx = d.range(-0.2, 0.2),
        cy = d.range(-0.2, 0.2),
        cz = d.range(-0.2, 0.2),
        arm = d.range(0.0, 0.5),
        v = d.range(0.0, 2.0),
        c = d.range(0.0, 1.0),
    )
}

fuzz_target!(|data: &[u8]| {
    let mut d = Draw(data);
    let n = 1 + usize::from(d.byte() % 4);
    let mut text = String::from("name = \"fuzz\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n");
    for j in 0..n {
        text.push_str(&link(&mut d, j + 1));
    }
    let Ok(model) = symdyn_model::parse_robot_str("fuzz.toml", &std::env::temp_dir(), &text) else {
        return;
    };
    let jit = Evaluator::jit(model.clone(), "fuzz.toml".into());
    if !matches!(jit.backend, Backend::Jit(_)) {
        return; // a machine Cranelift does not support: nothing to compare
    }
    let interpreted = Evaluator::interpreted(model, "fuzz.toml".into());
    let state: [Vec<f64>; 4] = std::array::from_fn(|_| (0..n).map(|_| d.range(-3.0, 3.0)).collect());
    for f in Function::ALL {
        if !jit.has(f) {
            continue;
        }
        let args: Vec<&[f64]> = f.arguments().iter().map(|a| &state[*a as usize][..]).collect();
        let run = |e: &Evaluator| {
            let mut outs: Vec<Vec<f64>> = e.output_lengths(f).map(|l| vec![0.0; l]).collect();
            let mut slices: Vec<&mut [f64]> = outs.iter_mut().map(|v| &mut v[..]).collect();
            e.evaluation().eval(f, &args, &mut slices).map(|()| outs)
        };
        let (a, b) = (run(&jit), run(&interpreted));
        match (a, b) {
            (Ok(a), Ok(b)) => {
                for (x, y) in a.iter().zip(&b) {
                    let scale = y.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                    for (u, v) in x.iter().zip(y) {
                        assert!(
                            (u - v).abs() <= 1e-9 * scale || (u.is_nan() && v.is_nan()),
                            "{}: JIT {u} vs interpreter {v}\n{text}",
                            f.name()
                        );
                    }
                }
            }
            (Err(a), Err(b)) => assert_eq!(a, b, "{}", f.name()),
            (a, b) => panic!("{}: JIT {:?} vs interpreter {:?}\n{text}", f.name(), a.err(), b.err()),
        }
    }
});
