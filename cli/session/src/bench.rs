//! `symdyn bench`: generated functions, the JIT and the interpreter against the numeric
//! reference, in the same run.

use std::time::{Duration, Instant};

use symdyn_experiments::StepMode;
use symdyn_generated::Function;
use symdyn_model::numeric::{self, Workspace};

use crate::Error;
use crate::evaluate::Evaluator;
use crate::source::select;
use symdyn_generated::AnyRobot;

mod aba;
mod batch;
pub use aba::BaxterAba;
use aba::aba_rows;
pub use batch::batch_rows;

/// States per timed batch; several, so that branch predictors cannot learn one input.
const STATES: usize = 16;

/// Outputs of the numeric kinematics and derivatives.
struct Buffers {
    jacobian: Vec<f64>,
    poses: Vec<symdyn_model::Frame>,
    six: Vec<f64>,
    tau: Vec<f64>,
    d: [Vec<f64>; 3],
}

impl Buffers {
    fn new(n: usize) -> Buffers {
        Buffers {
            jacobian: vec![0.0; 6 * n],
            poses: vec![symdyn_model::Frame::identity(); n],
            six: vec![0.0; 6],
            tau: vec![0.0; n],
            d: std::array::from_fn(|_| vec![0.0; n * n]),
        }
    }
}

/// One numeric call of a kinematics or derivative function (the third state block is τ for
/// forward dynamics and q̈ for inverse dynamics, as in the generated runner); returns an entry.
fn numeric_derived(
    f: Function,
    model: &symdyn_model::Model,
    ws: &mut Workspace,
    [q, qd, third]: [&[f64]; 3],
    b: &mut Buffers,
) -> f64 {
    let [d0, d1, d2] = &mut b.d;
    // Lengths were fixed by the caller, so these calls cannot fail.
    let _ = match f {
        Function::ToolPose => numeric::tool_pose(model, ws, q).map(|p| b.six[0] = p.translation[0]),
        Function::ToolJacobian => numeric::tool_jacobian(model, ws, q, &mut b.jacobian),
        Function::ToolPoseJacobian => numeric::tool_pose(model, ws, q)
            .map(|p| b.six[0] = p.translation[0])
            .and_then(|_| numeric::tool_jacobian(model, ws, q, &mut b.jacobian)),
        Function::LinkPoses => numeric::link_poses(model, ws, q, &mut b.poses),
        Function::ToolJacobianDotQd => numeric::tool_jacobian_dot_qd(model, ws, q, qd, &mut b.six),
        Function::InverseDynamics => numeric::rnea(model, ws, q, qd, third, &mut b.tau),
        Function::InverseDynamicsDerivatives => {
            numeric::inverse_dynamics_derivatives(model, ws, q, qd, third, d0, d1)
        }
        Function::ForwardDynamicsDerivatives => {
            numeric::forward_dynamics_derivatives(model, ws, q, qd, third, d0, d1, d2)
        }
        _ => Ok(()),
    };
    b.jacobian[0] + b.six[0] + b.tau[0] + d0[0] + d1[0] + d2[0]
}

/// Mean times per call of `a` and `b` (each making `per_batch` calls), measured in alternating
/// short rounds and taking each one's best: on a shared machine, interference then hits both
/// alike, which the separate rows' rounds (seconds apart) cannot promise.
fn time_pair(
    per_batch: usize,
    budget: Duration,
    mut a: impl FnMut() -> f64,
    mut b: impl FnMut() -> f64,
) -> (f64, f64) {
    const ROUNDS: usize = 40;
    let mut sink = 0.0;
    let t = Instant::now();
    let mut reps = 0usize;
    while t.elapsed() < budget / (4 * ROUNDS as u32) || reps < 3 {
        sink += a() + b();
        reps += 1;
    }
    let mut best = (f64::INFINITY, f64::INFINITY);
    let mut round = |f: &mut dyn FnMut() -> f64, best: &mut f64| {
        let t = Instant::now();
        for _ in 0..reps {
            sink += f();
        }
        *best = best.min(t.elapsed().as_secs_f64() / (reps * per_batch) as f64);
    };
    for _ in 0..ROUNDS {
        round(&mut a, &mut best.0);
        round(&mut b, &mut best.1);
    }
    std::hint::black_box(sink);
    (best.0 * 1e9, best.1 * 1e9)
}

/// Mean time per call of `batch` (which makes `per_batch` calls), over about `budget`,
/// taking the best of five rounds to shed interference from other processes.
fn time_per_call(per_batch: usize, budget: Duration, mut batch: impl FnMut() -> f64) -> f64 {
    let mut sink = 0.0;
    // Calibrate the number of batches per round.
    let t = Instant::now();
    let mut reps = 0usize;
    while t.elapsed() < budget / 50 || reps < 3 {
        sink += batch();
        reps += 1;
    }
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..reps * 10 {
            sink += batch();
        }
        best = best.min(t.elapsed().as_secs_f64() / (reps * 10 * per_batch) as f64);
    }
    std::hint::black_box(sink);
    best * 1e9
}

/// One measured pair.
pub struct Row {
    /// Function name.
    pub name: String,
    /// Generated code, ns per call.
    pub generated_ns: f64,
    /// Numeric reference, ns per call.
    pub numeric_ns: f64,
    /// Other figures of the row, printed with `--json` instead of the two timings when not
    /// empty (e.g. `control_step_latency`: `p50_ns`, `p999_ns`, `max_ns`).
    pub extra: Vec<(&'static str, f64)>,
    /// The instruction set of a batched row (`sse2`, `avx2`, `avx512`).
    pub instruction_set: Option<&'static str>,
    /// The robot file's expansion compiled at run time (the JIT), ns per call (NaN: not
    /// measured; `generated_ns` is NaN for a robot that is not compiled in).
    pub jit_ns: f64,
    /// The robot file's expansion interpreted, ns per call (NaN: not measured).
    pub interpreted_ns: f64,
}

impl Default for Row {
    fn default() -> Self {
        Row {
            name: String::new(),
            generated_ns: f64::NAN,
            numeric_ns: f64::NAN,
            extra: Vec::new(),
            instruction_set: None,
            jit_ns: f64::NAN,
            interpreted_ns: f64::NAN,
        }
    }
}

/// `STATES` random states of `model` as consecutive `[q, qd, tau]` blocks: angles inside the
/// limits (and ±3 rad), speeds within ±1.5 rad/s, torques within ±10 N·m.
fn random_states(model: &symdyn_model::Model) -> Vec<f64> {
    let n = model.dof();
    // The runtime's seeded generator, so runs are repeatable.
    let mut rng = symdyn_runtime::rng::SplitMix64::new(0x5eed);
    let mut uniform = |lo: f64, hi: f64| lo + (hi - lo) * rng.unit_open();
    let mut states = Vec::with_capacity(STATES * 3 * n);
    for _ in 0..STATES {
        for j in model.joints() {
            let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
            states.push(uniform(lo, hi));
        }
        for _ in 0..n {
            states.push(uniform(-1.5, 1.5));
        }
        for _ in 0..n {
            states.push(uniform(-10.0, 10.0));
        }
    }
    states
}

/// Time per call of the numeric reference's `f` over `states`.
fn numeric_ns(model: &symdyn_model::Model, f: Function, states: &[f64], budget: Duration) -> f64 {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    let (mut m, mut c, mut g, mut minv, mut out) = (
        vec![0.0; n * n],
        vec![0.0; n * n],
        vec![0.0; n],
        vec![0.0; n * n],
        vec![0.0; n],
    );
    let mut bufs = Buffers::new(n);
    time_per_call(STATES, budget, || {
        let mut sum = 0.0;
        for s in states.chunks_exact(3 * n) {
            let (q, qd, tau) = (
                std::hint::black_box(&s[..n]),
                std::hint::black_box(&s[n..2 * n]),
                std::hint::black_box(&s[2 * n..]),
            );
            // Lengths were fixed above, so these calls cannot fail.
            let _ = match f {
                Function::MassMatrix => numeric::mass_matrix(model, &mut ws, q, &mut m),
                Function::CoriolisMatrix => numeric::coriolis_matrix(model, &mut ws, q, qd, &mut c),
                Function::Gravity => numeric::gravity(model, &mut ws, q, &mut g),
                Function::MassMatrixInverse => {
                    numeric::mass_matrix_inverse(model, &mut ws, q, &mut minv)
                }
                Function::Bias => numeric::bias(model, &mut ws, q, qd, &mut out),
                Function::ForwardDynamics => {
                    numeric::forward_dynamics(model, &mut ws, q, qd, tau, &mut out)
                }
                Function::Dynamics => numeric::mass_matrix(model, &mut ws, q, &mut m)
                    .and_then(|_| numeric::coriolis_matrix(model, &mut ws, q, qd, &mut c))
                    .and_then(|_| numeric::gravity(model, &mut ws, q, &mut g))
                    .and_then(|_| numeric::mass_matrix_inverse(model, &mut ws, q, &mut minv)),
                Function::Friction => numeric::friction(model, qd, &mut out),
                _ => {
                    sum += numeric_derived(f, model, &mut ws, [q, qd, tau], &mut bufs);
                    Ok(())
                }
            };
            sum += m[0] + c[0] + g[0] + minv[0] + out[0];
        }
        std::hint::black_box(sum)
    })
}

/// A `symdyn bench` run: the robot and one row per timed function.
pub struct Bench {
    /// The robot's name.
    pub robot: String,
    /// Its joint count.
    pub dof: usize,
    /// States per timed batch.
    pub states: usize,
    /// The backend of the `jit` column (`interpreted` where the JIT does not run).
    pub jit_backend: &'static str,
    /// The rows, in report order.
    pub rows: Vec<Row>,
}

/// Time per call of `f` through an evaluator (the JIT or the interpreter: the slice
/// interface, one output slice per result) over `states` (the third block is τ or q̈).
fn evaluator_ns(ev: &Evaluator, f: Function, states: &[f64], budget: Duration) -> f64 {
    let n = ev.dof;
    let mut bufs: Vec<Vec<f64>> = ev.output_lengths(f).map(|l| vec![0.0; l]).collect();
    let mut e = ev.evaluation();
    time_per_call(STATES, budget, || {
        let mut sum = 0.0;
        for s in states.chunks_exact(3 * n) {
            let args: [&[f64]; 3] = [&s[..n], &s[n..2 * n], &s[2 * n..]];
            let args = std::hint::black_box(&args[..f.arguments().len()]);
            let mut out: [&mut [f64]; 4] = Default::default();
            for (o, b) in out.iter_mut().zip(bufs.iter_mut()) {
                *o = &mut b[..];
            }
            let done = e.eval(f, args, &mut out[..f.outputs().len()]);
            sum += if done.is_ok() { out[0][0] } else { f64::NAN };
        }
        sum
    })
}

/// `symdyn bench`: every function of `robot` timed in the same run, about `millis` ms per
/// measurement: its generated code if it is compiled in, its robot file's expansion compiled
/// at run time (the JIT) and interpreted, and the numeric reference.
pub fn bench(robot: &str, millis: u64) -> Result<Bench, Error> {
    let sel = select(robot)?;
    let model = &sel.model;
    let budget = Duration::from_millis(millis.max(10));
    let states = random_states(model);
    let source = sel.path.display().to_string();
    let jit = Evaluator::jit(model.clone(), source.clone());
    let interpreted = Evaluator::interpreted(model.clone(), source);
    let mut rows = Vec::new();
    for f in Function::ALL.into_iter().filter(|f| f.is_timed()) {
        // A singular robot has no M⁻¹ or forward dynamics to time.
        if f.needs_forward_dynamics() && !model.has_forward_dynamics() {
            continue;
        }
        let generated_ns = match sel.compiled {
            Some(r) => time_per_call(STATES, budget, || {
                r.run_states(f, &states).unwrap_or(f64::NAN)
            }),
            None => f64::NAN,
        };
        rows.push(Row {
            name: f.bench_row().to_string(),
            generated_ns,
            numeric_ns: numeric_ns(model, f, &states, budget),
            jit_ns: evaluator_ns(&jit, f, &states, budget),
            interpreted_ns: evaluator_ns(&interpreted, f, &states, budget),
            ..Row::default()
        });
    }
    match sel.compiled {
        Some(r) => {
            rows.extend(aba_rows(model, &states, budget));
            rows.extend(regressor_rows(r, &states, budget));
            for (row, f) in rows
                .iter_mut()
                .rev()
                .take(2)
                .zip([Function::BaseRegressor, Function::Regressor])
            {
                row.jit_ns = evaluator_ns(&jit, f, &states, budget);
            }
            rows.extend(extra_rows(robot, budget)?);
        }
        None => {
            for f in [Function::Regressor, Function::BaseRegressor] {
                rows.push(Row {
                    name: f.name().into(),
                    jit_ns: evaluator_ns(&jit, f, &states, budget),
                    interpreted_ns: evaluator_ns(&interpreted, f, &states, budget),
                    ..Row::default()
                });
            }
        }
    }
    Ok(Bench {
        robot: model.name().to_string(),
        dof: model.dof(),
        states: STATES,
        jit_backend: jit.backend.name(),
        rows,
    })
}

/// The regressor and the base regressor through `AnyRobot` (the state's third block taken as
/// q̈). The numeric reference has no regressor: no numeric timing.
fn regressor_rows(r: &dyn AnyRobot, states: &[f64], budget: Duration) -> Vec<Row> {
    let n = r.dof();
    let b = r.inertial_parameters().base_count();
    let mut y = vec![0.0; n * r.inertial_parameters().standard.len()];
    let mut rows = Vec::new();
    for (name, base) in [("regressor", false), ("base_regressor", true)] {
        let generated_ns = time_per_call(STATES, budget, || {
            let mut sum = 0.0;
            for s in states.chunks_exact(3 * n) {
                let (q, qd, qdd) = (&s[..n], &s[n..2 * n], &s[2 * n..]);
                let done = if base {
                    r.base_regressor_into(q, qd, qdd, &mut y[..n * b])
                } else {
                    r.regressor_into(q, qd, qdd, &mut y)
                };
                sum += if done.is_ok() { y[n] } else { f64::NAN };
            }
            sum
        });
        rows.push(Row {
            name: name.into(),
            generated_ns,
            numeric_ns: f64::NAN,
            extra: Vec::new(),
            instruction_set: None,
            ..Row::default()
        });
    }
    rows
}

/// Benchmark rows beyond the dynamics functions: the batched rows of a robot generated with
/// batches (`batch_rows`), the controller's `control_step` (D = 1 s,
/// N = 100, RK4) for the Baxter arm, and `control_step_latency` (median, 99.9th percentile and
/// worst case of 100 000 single steps, next to the 10 ms period), in torque mode and, as
/// `control_step_latency_servo`, with the robot-side loop (inertia-shaped, its default); the
/// step with the articulated-body forward dynamics (`control_step_aba`) and with the model
/// compiled at run time by the JIT (`control_step_jit`).
fn extra_rows(robot: &str, budget: std::time::Duration) -> Result<Vec<Row>, Error> {
    use symdyn_generated::baxter_left::BaxterLeft;
    let sel = select(robot)?;
    if sel.model.name() != "baxter_left" {
        return Ok(batch_rows(sel.model.name(), budget));
    }
    // One step is ~0.2 ms: enough iterations for the budget, at least 20.
    let iters = ((budget.as_secs_f64() / 4e-4) as usize).max(20);
    let (generated_ns, numeric_ns) = control_step_ns(&BaxterLeft, &sel.model, iters)?;
    let traj = symdyn_experiments::baxter_pick_and_place(
        symdyn_generated::InverseDynamics::joint_names(&BaxterLeft),
        symdyn_generated::InverseDynamics::limits(&BaxterLeft),
    )
    .map_err(|e| Error::Usage(e.to_string()))?;
    let l = symdyn_experiments::control_step_latency(&BaxterLeft, &traj, 100_000);
    let servo = StepMode::RobotSide(symdyn_controller::RobotSideLoop::mhat());
    let ls = symdyn_experiments::control_step_latency_with(&BaxterLeft, &traj, 100_000, servo);
    // The same with the articulated-body forward dynamics, back to back.
    let aba_ns = symdyn_experiments::bench_baxter_control_step_ns(&BaxterAba, iters);
    let aba = symdyn_experiments::control_step_latency(&BaxterAba, &traj, 100_000);
    // The same step on the same model compiled at run time (a robot file's path through the
    // controller), back to back with the compiled-in code.
    let jit = crate::Erased::<7>::new(std::sync::Arc::new(crate::Evaluator::jit(
        sel.model.clone(),
        sel.path.display().to_string(),
    )))?;
    let jit_ns = symdyn_experiments::bench_baxter_control_step_ns(&jit, iters);
    let mut rows = batch_rows("baxter_left", budget);
    rows.extend([
        Row {
            name: "control_step".into(),
            generated_ns,
            numeric_ns,
            extra: Vec::new(),
            instruction_set: None,
            ..Row::default()
        },
        latency_row("control_step_latency", &l),
        latency_row("control_step_latency_servo", &ls),
    ]);
    rows.extend(other_mode_rows(&traj));
    rows.extend([
        Row {
            name: "control_step_aba".into(),
            generated_ns: aba_ns,
            numeric_ns: f64::NAN,
            extra: Vec::new(),
            instruction_set: None,
            ..Row::default()
        },
        latency_row("control_step_latency_aba", &aba),
        Row {
            name: "control_step_jit".into(),
            generated_ns: jit_ns,
            numeric_ns: f64::NAN,
            extra: Vec::new(),
            instruction_set: None,
            ..Row::default()
        },
    ]);
    Ok(rows)
}

/// `control_step_latency_<mode>` of every [`StepMode`] but the torque mode and the
/// inertia-shaped loop (timed over 100 000 steps above), over 10 000 steps each.
fn other_mode_rows(traj: &symdyn_controller::QuinticTrajectory<7>) -> Vec<Row> {
    use symdyn_generated::baxter_left::BaxterLeft;
    StepMode::ALL
        .iter()
        .filter(|m| {
            !matches!(
                m,
                StepMode::Torque | StepMode::RobotSide(symdyn_controller::RobotSideLoop::Mhat(_))
            )
        })
        .map(|&m| {
            let l = symdyn_experiments::control_step_latency_with(&BaxterLeft, traj, 10_000, m);
            latency_row(&format!("control_step_latency_{}", m.name()), &l)
        })
        .collect()
}

/// A bench row of control-step latency percentiles (no numeric counterpart).
fn latency_row(name: &str, l: &symdyn_experiments::Latency) -> Row {
    Row {
        name: name.into(),
        generated_ns: l.p50_ns,
        numeric_ns: f64::NAN,
        extra: vec![
            ("p50_ns", l.p50_ns),
            ("p999_ns", l.p999_ns),
            ("max_ns", l.max_ns),
            ("period_ns", l.period_ns),
        ],
        instruction_set: None,
        ..Row::default()
    }
}

/// The `control_step` row: mean time of one control step (D = 1 s, N = 100, RK4 at Ts) in ns,
/// with the generated `robot` and with the numeric reference on `model` (the same robot's
/// [`Model`](symdyn_model::Model)), as `(generated_ns, numeric_ns)`.
fn control_step_ns<R: symdyn_generated::Robot<7>>(
    robot: &R,
    model: &symdyn_model::Model,
    iters: usize,
) -> Result<(f64, f64), Error> {
    let numeric = symdyn_controller::numeric::NumericRobot::<7>::new(model.clone())?;
    let generated = symdyn_experiments::bench_baxter_control_step_ns(robot, iters);
    let numeric = symdyn_experiments::bench_baxter_control_step_ns(&numeric, iters);
    Ok((generated, numeric))
}
