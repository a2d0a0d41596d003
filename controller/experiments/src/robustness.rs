//! Robustness of the predictor: model mismatch, delay mismatch and measurement noise.

use serde::Serialize;
use symdyn_runtime::Robot;

use symdyn_controller::Noise;
use symdyn_controller::{
    ControlError, ControllerConfig, Gains, InitialInput, SampledDelay, SimConfig, Summary,
    Trajectory, simulate,
};

/// One robustness run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessPoint {
    /// What was perturbed.
    pub label: String,
    /// `gravity-hold` or `zero+compensation`.
    pub initial_input: String,
    /// Plant mass scale relative to the model.
    pub mass_scale: f64,
    /// Plant delay (s); the controller compensates `Summary::delay`.
    pub plant_delay: f64,
    /// Result.
    pub summary: Summary,
    /// `(t, max_j |e₁,j|)` per sample, NaN once the run has become non-finite (not serialized;
    /// drawn as a figure).
    #[serde(skip)]
    pub error_curve: Vec<(f64, f64)>,
}

/// The name of an initial-input mode in reports.
pub fn initial_input_label(initial_input: InitialInput) -> &'static str {
    match initial_input {
        InitialInput::GravityHold => "gravity-hold",
        InitialInput::Zero => "zero+compensation",
        InitialInput::Hold => "hold+compensation",
    }
}

/// The predictor at delay `delay` with: the exact plant; plant masses ±10 %; plant delay ±5 %
/// (rounded to the plant's step, 1 ms at Ts = 0.01 s); measurement noise (0.5 mrad, 5 mrad/s, seeded). Errors
/// are taken over `window` (`None`: the last second).
///
/// With [`InitialInput::GravityHold`] the commanded torque carries the model's gravity term, so
/// a mass mismatch leaves ≈ 10 % of the gravity torque unbalanced (≈ 4 N·m on s1): the arm sags
/// during `[0, D)` and the anchored predictor, which does not model that disturbance, keeps
/// mispredicting. With [`InitialInput::Zero`] the plant compensates its own gravity (Baxter's
/// torque mode) and only the inertia mismatch remains.
pub fn robustness<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    delay: SampledDelay,
    gains: Gains<N>,
    duration: f64,
    window: Option<[f64; 2]>,
    initial_input: InitialInput,
) -> Result<Vec<RobustnessPoint>, ControlError> {
    let mut cc = ControllerConfig::new(delay, gains);
    cc.initial_input = initial_input;
    let d = delay.seconds();
    // The plant's delay must be a whole number of plant steps (1 ms at the paper's Ts).
    let steps_per_s = SimConfig::new(cc, duration).plant_substeps as f64 / delay.ts();
    let round_ms = |d: f64| (d * steps_per_s).round() / steps_per_s;
    let noise = Noise {
        q_std: 5e-4,
        qd_std: 5e-3,
        seed: 7,
    };
    let variants: [(&str, f64, f64, Option<Noise>); 6] = [
        ("exact", 1.0, d, None),
        ("mass -10%", 0.9, d, None),
        ("mass +10%", 1.1, d, None),
        ("delay -5%", 1.0, round_ms(0.95 * d), None),
        ("delay +5%", 1.0, round_ms(1.05 * d), None),
        ("noise", 1.0, d, Some(noise)),
    ];
    variants
        .into_iter()
        .map(|(label, k, dp, noise)| {
            let mut cfg = SimConfig::new(cc, duration);
            cfg.mass_scale = k;
            cfg.plant_delay = Some(dp);
            cfg.noise = noise;
            cfg.window = window;
            let run = simulate(robot, trajectory, &cfg)?;
            Ok(RobustnessPoint {
                label: label.to_string(),
                initial_input: initial_input_label(initial_input).into(),
                mass_scale: k,
                plant_delay: dp,
                summary: run.summary,
                error_curve: run.samples.iter().map(|s| (s.t, s.max_abs_e1())).collect(),
            })
        })
        .collect()
}
