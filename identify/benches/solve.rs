//! Identification of 10 000 states of a 7-joint arm with viscous and Coulomb friction, next to
//! the regressor evaluations alone: Baxter's generated base regressor, and a synthetic 7 × 50
//! one (inertial columns linear in q̈, centrifugal/Coriolis columns quadratic in q̇, gravity
//! columns in cos/sin of q) with more columns than Baxter's 43. Run: `cargo bench -p symdyn-identify --bench solve`.

use divan::Bencher;
use symdyn_identify::{BaseRegressor, Compiled, Friction, Options, Sample, identify};
use symdyn_runtime::JointLimits;
use symdyn_test_support::Rng;

fn main() {
    divan::main();
}

const N: usize = 7;
const B: usize = 50;
const STATES: usize = 10_000;

struct Synthetic {
    pi: Vec<f64>,
    k: Vec<f64>,
    limits: Vec<JointLimits>,
}

impl Synthetic {
    fn new() -> Synthetic {
        let mut k = vec![0.0; B * 10 * N];
        for i in 0..B {
            k[i * 10 * N + i] = 1.0;
        }
        let mut rng = Rng::new(1);
        Synthetic {
            pi: rng.vec(10 * N, 0.1, 2.0),
            k,
            limits: vec![
                JointLimits {
                    lower: -3.0,
                    upper: 3.0,
                    velocity: 2.0,
                    effort: 100.0
                };
                N
            ],
        }
    }
}

impl BaseRegressor for Synthetic {
    fn dof(&self) -> usize {
        N
    }
    fn base_count(&self) -> usize {
        B
    }
    fn base_name(&self, k: usize) -> String {
        format!("p{k}")
    }
    fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        let (s, c): (Vec<f64>, Vec<f64>) = q.iter().map(|x| x.sin_cos()).unzip();
        for i in 0..N {
            for k in 0..B {
                let a = k % N;
                let bj = (k / N + i) % N;
                out[i * B + k] = match k % 3 {
                    0 => qdd[a] * c[bj] + qdd[bj] * s[a],
                    1 => qd[a] * qd[bj] * s[(a + i) % N],
                    _ => 9.81 * (c[a] * s[bj] + 0.1 * (k as f64) * c[i]),
                };
            }
        }
    }
    fn parameters(&self) -> &[f64] {
        &self.pi
    }
    fn base_map(&self) -> &[f64] {
        &self.k
    }
    fn limits(&self) -> &[JointLimits] {
        &self.limits
    }
}

fn samples(robot: &Synthetic, count: usize) -> Vec<Sample> {
    let mut rng = Rng::new(2);
    let truth = rng.vec(B, -1.0, 1.0);
    let mut yb = vec![0.0; N * B];
    (0..count)
        .map(|_| {
            let q = rng.vec(N, -3.0, 3.0);
            let qd = rng.vec(N, -2.0, 2.0);
            let qdd = rng.vec(N, -5.0, 5.0);
            robot.base_regressor(&q, &qd, &qdd, &mut yb);
            let tau = (0..N)
                .map(|i| {
                    let r: f64 = (0..B).map(|k| yb[i * B + k] * truth[k]).sum();
                    r + 0.5 * qd[i] + 0.3 * qd[i].signum() + 1e-3 * rng.uniform(-1.0, 1.0)
                })
                .collect();
            Sample { q, qd, qdd, tau }
        })
        .collect()
}

const VALIDATE: usize = 2_000;

fn options() -> Options {
    Options {
        friction: Friction {
            viscous: true,
            coulomb: true,
            armature: false,
        },
        ..Options::default()
    }
}

fn report(label: &str, id: &symdyn_identify::Identification) {
    eprintln!(
        "{label}: rank {} of {}, condition {:?}, rms_validate {:?}",
        id.rank, id.n_base_parameters, id.condition_number, id.rms_validate
    );
}

/// 10 000 training states and 2 000 validation states, identified with friction.
#[divan::bench(sample_count = 5)]
fn synthetic_identify_10k(bencher: Bencher) {
    let robot = Synthetic::new();
    let data = samples(&robot, STATES + VALIDATE);
    let (train, validate) = data.split_at(STATES);
    report(
        "synthetic",
        &identify(&robot, train, validate, &options(), &mut |_| {}).unwrap(),
    );
    bencher.bench(|| identify(&robot, train, validate, &options(), &mut |_| {}).unwrap());
}

/// The 10 000 regressor evaluations alone (one thread).
#[divan::bench(sample_count = 5)]
fn synthetic_regressor_10k(bencher: Bencher) {
    let robot = Synthetic::new();
    regressor_only(bencher, &robot, &samples(&robot, STATES));
}

fn regressor_only(bencher: Bencher, robot: &dyn BaseRegressor, data: &[Sample]) {
    let mut yb = vec![0.0; robot.dof() * robot.base_count()];
    bencher.bench_local(|| {
        for s in data {
            robot.base_regressor(&s.q, &s.qd, &s.qdd, &mut yb);
            divan::black_box(&yb);
        }
    });
}

/// Baxter's states and torques from its generated inverse dynamics plus friction.
fn baxter_samples(count: usize) -> Vec<Sample> {
    let robot = symdyn_generated::robot("baxter_left").unwrap();
    let mut rng = Rng::new(3);
    (0..count)
        .map(|_| {
            let q: Vec<f64> = robot
                .limits()
                .iter()
                .map(|l| rng.uniform(l.lower, l.upper))
                .collect();
            let qd = rng.vec(N, -1.5, 1.5);
            let qdd = rng.vec(N, -4.0, 4.0);
            let mut tau = vec![0.0; N];
            robot
                .inverse_dynamics_into(&q, &qd, &qdd, &mut tau)
                .unwrap();
            for j in 0..N {
                tau[j] += 0.5 * qd[j] + 0.3 * qd[j].signum() + 1e-3 * rng.uniform(-1.0, 1.0);
            }
            Sample { q, qd, qdd, tau }
        })
        .collect()
}

/// Baxter (b = 43, plus 14 friction coefficients): 10 000 training and 2 000 validation
/// states.
#[divan::bench(sample_count = 5)]
fn baxter_identify_10k(bencher: Bencher) {
    let robot = Compiled(symdyn_generated::robot("baxter_left").unwrap());
    let data = baxter_samples(STATES + VALIDATE);
    let (train, validate) = data.split_at(STATES);
    report(
        "baxter_left",
        &identify(&robot, train, validate, &options(), &mut |_| {}).unwrap(),
    );
    bencher.bench(|| identify(&robot, train, validate, &options(), &mut |_| {}).unwrap());
}

/// Baxter's generated base regressor, 10 000 evaluations (one thread).
#[divan::bench(sample_count = 5)]
fn baxter_regressor_10k(bencher: Bencher) {
    let robot = Compiled(symdyn_generated::robot("baxter_left").unwrap());
    regressor_only(bencher, &robot, &baxter_samples(STATES));
}
