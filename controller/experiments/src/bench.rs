//! Timing of one control step, for `symdyn bench`.

use std::time::Instant;

use symdyn_runtime::Robot;

use symdyn_controller::incremental::IncrementalSettings;
use symdyn_controller::integral::{IntegralAction, gain_for_delay};
use symdyn_controller::observer::filter_for_delay;
use symdyn_controller::{
    Controller, ControllerConfig, DEFAULT_FILTER, Gains, InitialInput, JointPd, RobotSideLoop,
    SampledDelay, Scheme, ServoSettings, SimConfig, Trajectory, simulate,
};

use crate::task::PAPER_TS;

/// The distribution of one control step's wall time (ns), for the real-time budget (Ts).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Latency {
    /// Steps timed.
    pub steps: usize,
    /// Median.
    pub p50_ns: f64,
    /// 99.9th percentile.
    pub p999_ns: f64,
    /// Worst case.
    pub max_ns: f64,
    /// The sampling period the step must fit in (ns).
    pub period_ns: f64,
}

/// What a timed control step computes: each of the controller's modes (the simulator's open
/// loop is not one: it feeds the same torque-mode step a simulated state instead of the measured
/// one, so its step costs what [`StepMode::Torque`]'s does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepMode {
    /// The paper's torque mode: κ at the start of the hold interval.
    Torque,
    /// Torque mode with the one-step disturbance estimate d̂ in the predictor and the law.
    OneStepEstimate,
    /// Torque mode with the prediction-error observer (filter 6D/π).
    PredictionObserver,
    /// Torque mode with integral action on the measured error.
    Integral,
    /// Set-points for a robot-side loop, the loop modelled in the predictor at every RK4 stage
    /// (the diagonal loops at the firmware's 1 ms step), κ at the middle of the hold interval.
    RobotSide(RobotSideLoop),
    /// Torque mode with the incremental predictor ([`Scheme::Incremental`], default
    /// settings), the measured states those of a closed-loop run on the exact plant
    /// ([`closed_loop_states`]): its cost depends on how far they are from its prediction.
    Incremental,
}

impl StepMode {
    /// Every mode, the robot-side loops with their default settings (the per-joint PD with
    /// 100 N·m/rad and 20 N·m·s/rad).
    pub const ALL: [StepMode; 8] = [
        StepMode::Torque,
        StepMode::Incremental,
        StepMode::OneStepEstimate,
        StepMode::PredictionObserver,
        StepMode::Integral,
        StepMode::RobotSide(RobotSideLoop::Mhat(ServoSettings::DEFAULT)),
        StepMode::RobotSide(RobotSideLoop::DiagonalInertia(ServoSettings::DEFAULT)),
        StepMode::RobotSide(RobotSideLoop::Diagonal(JointPd {
            kp: 100.0,
            kd: 20.0,
        })),
    ];

    /// A short name (the suffix of `symdyn bench`'s `control_step_latency_*` rows).
    pub fn name(&self) -> &'static str {
        match self {
            StepMode::Torque => "torque",
            StepMode::OneStepEstimate => "one_step_estimate",
            StepMode::PredictionObserver => "observer",
            StepMode::Integral => "integral",
            StepMode::RobotSide(RobotSideLoop::Mhat(_)) => "servo",
            StepMode::RobotSide(RobotSideLoop::DiagonalInertia(_)) => "diagonal_inertia",
            StepMode::RobotSide(RobotSideLoop::Diagonal(_)) => "diagonal",
            StepMode::Incremental => "incremental",
        }
    }

    /// Sets `cfg` up for this mode (from the torque-mode configuration of
    /// [`ControllerConfig::new`]).
    pub fn configure<const N: usize>(&self, cfg: &mut ControllerConfig<N>) {
        let delay = cfg.delay.seconds();
        match *self {
            StepMode::Torque => {}
            StepMode::OneStepEstimate => cfg.disturbance_filter = Some(DEFAULT_FILTER),
            StepMode::PredictionObserver => cfg.prediction_observer = Some(filter_for_delay(delay)),
            StepMode::Integral => {
                let k_i = gain_for_delay(&cfg.gains, delay);
                cfg.integral = Some(IntegralAction::new(k_i));
            }
            StepMode::RobotSide(l) => {
                cfg.predictor = Some(Scheme::default());
                cfg.initial_input = InitialInput::Hold;
                cfg.robot_side_loop = Some(l);
            }
            StepMode::Incremental => {
                let midpoint = matches!(
                    cfg.predictor,
                    Some(Scheme::Resimulation { midpoint: true, .. })
                );
                cfg.predictor = Some(Scheme::Incremental {
                    midpoint,
                    settings: IncrementalSettings::default(),
                });
            }
        }
    }

    /// The measured states a timed run of this mode under `config` feeds the controller: for
    /// [`StepMode::Incremental`] those of a closed loop on the exact plant
    /// ([`closed_loop_states`]), for the others the task's desired states (a loop that tracks
    /// well; their cost does not depend on the states).
    pub fn measured_states<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
        &self,
        robot: &R,
        trajectory: &T,
        config: &ControllerConfig<N>,
    ) -> Vec<State<N>> {
        match self {
            StepMode::Incremental => closed_loop_states(robot, trajectory, config, 1.0),
            _ => (0..500)
                .map(|k| {
                    let d = trajectory.sample(k as f64 * PAPER_TS);
                    (d.q, d.qd)
                })
                .collect(),
        }
    }
}

/// The measured states of 500 samples of a closed loop: `robot`'s controller under `config`
/// with the full re-simulation (an incremental predictor replaced by it, the same `midpoint`)
/// tracking `trajectory` on `robot` itself with its masses scaled by `mass_scale` (1: the exact
/// plant). What the timing of the incremental predictor replays, with the same `config`: its
/// cost depends on the mismatch.
pub fn closed_loop_states<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    config: &ControllerConfig<N>,
    mass_scale: f64,
) -> Vec<State<N>> {
    let mut config = *config;
    if let Some(Scheme::Incremental { midpoint, .. }) = config.predictor {
        config.predictor = Some(Scheme::Resimulation {
            substeps: 1,
            midpoint,
        });
    }
    let ts = config.ts();
    let mut cfg = SimConfig::new(config, 500.0 * ts - 0.5 * ts);
    cfg.mass_scale = mass_scale;
    let r = simulate(robot, trajectory, &cfg).expect("a valid configuration");
    r.samples.iter().map(|s| (s.q, s.qd)).collect()
}

/// The configuration of the timed runs: D = 1 s at the paper's Ts, α = β = 5, the full
/// re-simulation at RK4 step Ts with κ at the start of the hold interval.
fn timed_config<const N: usize>() -> ControllerConfig<N> {
    let gains = Gains::uniform(5.0, 5.0).expect("constant gains are valid");
    let delay = SampledDelay::new(1.0, PAPER_TS).expect("1 s is 100 samples");
    let mut cfg = ControllerConfig::new(delay, gains);
    cfg.predictor = Some(Scheme::Resimulation {
        substeps: 1,
        midpoint: false,
    });
    cfg
}

/// A measured joint state `(q, q̇)`.
type State<const N: usize> = ([f64; N], [f64; N]);

fn benched_controller<'a, const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &'a R,
    trajectory: &'a T,
    mode: StepMode,
) -> (Controller<'a, N, R, T>, Vec<State<N>>) {
    let mut cfg = timed_config();
    mode.configure(&mut cfg);
    let q0 = trajectory.sample(0.0).q;
    let c = Controller::new(robot, trajectory, cfg, &q0).expect("one substep");
    // Cycling through the task so that the prediction never runs away from a frozen
    // measurement.
    (c, mode.measured_states(robot, trajectory, &cfg))
}

/// Times `steps` individual control steps (D = 1 s, N = 100, RK4 at Ts, after 100 warm-up
/// steps) on one thread: median, 99.9th percentile and worst case, next to Ts.
pub fn control_step_latency<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    steps: usize,
) -> Latency {
    control_step_latency_with(robot, trajectory, steps, StepMode::Torque)
}

/// [`control_step_latency`] in a given mode.
pub fn control_step_latency_with<
    const N: usize,
    R: Robot<N> + ?Sized,
    T: Trajectory<N> + ?Sized,
>(
    robot: &R,
    trajectory: &T,
    steps: usize,
    mode: StepMode,
) -> Latency {
    let (mut c, states) = benched_controller(robot, trajectory, mode);
    let mut times = Vec::with_capacity(steps.max(1));
    for k in 0..steps.max(1) + 100 {
        let i = k % states.len();
        if i == 0 {
            c.reset();
        }
        let (q, qd) = &states[i];
        let t0 = Instant::now();
        std::hint::black_box(c.step(i as f64 * PAPER_TS, q, qd));
        let dt = t0.elapsed().as_nanos() as f64;
        if k >= 100 {
            times.push(dt);
        }
    }
    times.sort_by(f64::total_cmp);
    let at = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    Latency {
        steps: times.len(),
        p50_ns: at(0.5),
        p999_ns: at(0.999),
        max_ns: *times.last().expect("at least one step"),
        period_ns: PAPER_TS * 1e9,
    }
}

/// Mean wall time of one re-simulation control step (D = 1.0 s, Ts = 0.01 s, so N = 100
/// buffered torques, RK4 at Ts) in nanoseconds, over `iters` steps (after 10 warm-up steps).
pub fn bench_control_step_ns<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    iters: usize,
) -> f64 {
    let (mut c, states) = benched_controller(robot, trajectory, StepMode::Torque);
    for (k, (q, qd)) in states.iter().take(10).enumerate() {
        std::hint::black_box(c.step(k as f64 * PAPER_TS, q, qd));
    }
    let iters = iters.max(1);
    let start = Instant::now();
    for k in 0..iters {
        let i = (10 + k) % states.len();
        if i == 0 {
            c.reset();
        }
        let (q, qd) = &states[i];
        let t = std::hint::black_box(i as f64 * PAPER_TS);
        std::hint::black_box(c.step(t, std::hint::black_box(q), std::hint::black_box(qd)));
    }
    start.elapsed().as_nanos() as f64 / iters as f64
}

/// [`bench_control_step_ns`] for a 7-joint arm on the Baxter pick-and-place trajectory (the
/// trajectory is built from the robot's names and limits; panics if the waypoints are outside
/// the limits).
pub fn bench_baxter_control_step_ns<R: Robot<7> + ?Sized>(robot: &R, iters: usize) -> f64 {
    let traj = crate::task::baxter_pick_and_place(robot.joint_names(), robot.limits())
        .expect("the Baxter task lies inside the robot's limits");
    bench_control_step_ns(robot, &traj, iters)
}
