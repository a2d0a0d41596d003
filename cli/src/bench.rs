//! `symdyn bench`: generated functions against the numeric reference, in the same run.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use symdyn_generated::Function;
use symdyn_model::numeric::{self, Workspace};

use crate::CliError;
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
}

/// `STATES` random states of `model` as consecutive `[q, qd, tau]` blocks: angles inside the
/// limits (and ±3 rad), speeds within ±1.5 rad/s, torques within ±10 N·m.
fn random_states(model: &symdyn_model::Model) -> Vec<f64> {
    let n = model.dof();
    // The controller's seeded generator, so runs are repeatable.
    let mut rng = symdyn_controller::rng::Rng::new(0x5eed);
    let mut uniform = |lo: f64, hi: f64| lo + (hi - lo) * rng.uniform();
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
                Function::All => numeric::mass_matrix(model, &mut ws, q, &mut m)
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

/// Prints the rows as JSON or as a table.
fn print_rows(model: &symdyn_model::Model, rows: &[Row], json: bool) -> Result<(), CliError> {
    if json {
        let list: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                if let Some(isa) = r.instruction_set {
                    serde_json::json!({"name": r.name, "generated_ns": r.generated_ns, "numeric_ns": r.numeric_ns, "instruction_set": isa})
                } else if r.extra.is_empty() {
                    serde_json::json!({"name": r.name, "generated_ns": r.generated_ns, "numeric_ns": r.numeric_ns})
                } else {
                    let mut o = serde_json::Map::new();
                    o.insert("name".into(), r.name.clone().into());
                    for (k, v) in &r.extra {
                        o.insert((*k).into(), (*v).into());
                    }
                    serde_json::Value::Object(o)
                }
            })
            .collect();
        let text =
            serde_json::to_string_pretty(&list).map_err(|e| CliError::Usage(e.to_string()))?;
        return crate::stdout::print(&(text + "\n"));
    }
    let mut o = format!(
        "robot {} ({} joints), ns per call, best of 5 rounds, {STATES} random states\n",
        model.name(),
        model.dof()
    );
    let _ = writeln!(
        o,
        "{:<30} {:>12} {:>12} {:>9}",
        "function", "generated", "numeric", "speed-up"
    );
    for r in rows {
        // Rows without a numeric counterpart (the latency percentiles) show none, not NaN.
        let (numeric, ratio) = if r.numeric_ns.is_finite() {
            (
                format!("{:.1}", r.numeric_ns),
                format!("{:.1}x", r.numeric_ns / r.generated_ns),
            )
        } else {
            ("-".to_string(), "-".to_string())
        };
        let name = match r.instruction_set {
            Some(isa) => format!("{} ({isa})", r.name),
            None => r.name.clone(),
        };
        let _ = writeln!(
            o,
            "{:<30} {:>12.1} {:>12} {:>9}",
            name, r.generated_ns, numeric, ratio
        );
    }
    crate::stdout::print(&o)
}

/// `symdyn bench`.
pub fn bench(robot: &str, json: bool, millis: u64) -> Result<(), CliError> {
    let sel = select(robot)?;
    let r = sel.compiled.ok_or_else(|| {
        CliError::Usage(format!("`{robot}` is not compiled in; `symdyn bench` times compiled-in robots (see `symdyn robots`)"))
    })?;
    let model = &sel.model;
    let budget = Duration::from_millis(millis.max(10));
    let states = random_states(model);
    let mut rows = Vec::new();
    for f in Function::ALL {
        // A singular robot has no M⁻¹ or forward dynamics to time.
        if f.needs_forward_dynamics() && !r.has_forward_dynamics() {
            continue;
        }
        let generated_ns = time_per_call(STATES, budget, || {
            r.run_states(f, &states).unwrap_or(f64::NAN)
        });
        rows.push(Row {
            name: f.name().to_string(),
            generated_ns,
            numeric_ns: numeric_ns(model, f, &states, budget),
            extra: Vec::new(),
            instruction_set: None,
        });
    }
    rows.extend(aba_rows(model, &states, budget));
    rows.extend(regressor_rows(r, &states, budget));
    rows.extend(crate::extra_bench_rows(robot, budget)?);
    print_rows(model, &rows, json)
}

/// The regressor and the base regressor through `AnyRobot` (the state's third block taken as
/// q̈). The numeric reference has no regressor: no numeric timing.
fn regressor_rows(r: &dyn AnyRobot, states: &[f64], budget: Duration) -> Vec<Row> {
    let n = r.dof();
    let b = r.inertial_parameters().base_count();
    let mut y = vec![0.0; 10 * n * n];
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
        });
    }
    rows
}
