//! Excitation trajectories: a periodic finite Fourier series per joint, within the joint limits,
//! whose stacked base regressor is as well conditioned as the search can make it.
//!
//! The design is the standard one (Swevers, Ganseman, Tükel, De Schutter and Van Brussel,
//! "Optimal robot excitation and identification", IEEE T-RA 13(5), 1997; Gautier & Khalil's
//! condition-number criterion): the coefficients of a finite Fourier series per joint are chosen
//! to minimize the condition number of `W`, the base regressor `Y_b` stacked over one period and
//! column-scaled.
//!
//! How the search goes. Every candidate is a *shape* (2 n H numbers); each joint's shape is
//! scaled as far as its position range, speed (and optionally acceleration) allow, and centred
//! in its range ([`JointRange`]), so every candidate the search sees is feasible at every instant
//! and nothing is penalized. [`ExciteOptions::restarts`] seeded random shapes are each improved
//! by compass search (coordinate pattern search, see `search.rs`) on the condition number, with
//! an equal share of [`ExciteOptions::evaluations`]; the best wins. The search evaluates the
//! condition number on the Gram matrix `WᵀW` (Jacobi eigenvalues); the figures reported are
//! computed once from the singular values of `W` itself.

mod condition;
mod fourier;
mod limits;
mod search;

pub use fourier::FourierSeries;
pub use limits::JointRange;

use serde::Serialize;

use crate::BaseRegressor;
use crate::rng::Rng;
use condition::Gram;
use fourier::TrigTable;

/// Settings of [`design_excitation`]; [`ExciteOptions::new`] gives the defaults for a duration.
#[derive(Debug, Clone, PartialEq)]
pub struct ExciteOptions {
    /// Duration T of the sampled trajectory (s).
    pub duration: f64,
    /// Base angular frequency ω (rad/s); `None`: 2π/T, one period over the duration.
    pub base_frequency: Option<f64>,
    /// Harmonics H per joint (default 5).
    pub harmonics: usize,
    /// Equispaced samples over one period on which the condition number is computed
    /// (default 200).
    pub condition_samples: usize,
    /// Sampling rate of the returned trajectory (Hz, default 100).
    pub rate: f64,
    /// Seed of the random starting shapes.
    pub seed: u64,
    /// Random starting shapes, each improved by the local search (default 4).
    pub restarts: usize,
    /// Condition-number evaluations in all (default 2000).
    pub evaluations: usize,
    /// Safety margin: the fraction of each position range taken off each end, and of each
    /// speed limit (default 0.05).
    pub margin: f64,
    /// Half-width of the position range of a joint without position limits (default π: ±π
    /// about zero; rad, or m for a prismatic joint, so set it for those).
    pub default_range: f64,
    /// Speed of a joint without a velocity limit (default 2 rad/s).
    pub default_velocity: f64,
    /// Largest joint acceleration, for every joint (default none).
    pub acceleration_limit: Option<f64>,
}

/// Default harmonics per joint.
pub const DEFAULT_HARMONICS: usize = 5;
/// Default sampling rate of the trajectory (Hz).
pub const DEFAULT_RATE: f64 = 100.0;
/// Most harmonics accepted.
pub const MAX_HARMONICS: usize = 50;
/// Most samples of a trajectory or of the condition grid: beyond this a run takes minutes and
/// the trajectory file gigabytes.
pub const MAX_SAMPLES: usize = 10_000_000;

impl ExciteOptions {
    /// The defaults for a trajectory of `duration` seconds.
    pub fn new(duration: f64) -> ExciteOptions {
        ExciteOptions {
            duration,
            base_frequency: None,
            harmonics: DEFAULT_HARMONICS,
            condition_samples: 200,
            rate: DEFAULT_RATE,
            seed: 0,
            restarts: 4,
            evaluations: 2000,
            margin: 0.05,
            default_range: std::f64::consts::PI,
            default_velocity: 2.0,
            acceleration_limit: None,
        }
    }

    /// ω: the given base frequency or 2π/T.
    fn omega(&self) -> f64 {
        self.base_frequency
            .unwrap_or(std::f64::consts::TAU / self.duration)
    }
}

/// Why no excitation was designed. Each names the option or joint at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExciteError {
    /// A real-valued option is NaN or infinite.
    #[error("{field} = {value}: must be a finite number")]
    NotFinite {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A real-valued option that must be positive is not.
    #[error("{field} = {value}: must be positive")]
    NotPositive {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A count is outside what the design accepts.
    #[error("{field} = {value}: must be in {min}..={max}")]
    CountOutOfRange {
        /// The option.
        field: &'static str,
        /// Its value.
        value: usize,
        /// Smallest accepted.
        min: usize,
        /// Largest accepted.
        max: usize,
    },
    /// The margin is not in [0, 0.5).
    #[error("margin = {0}: must be in [0, 0.5)")]
    Margin(f64),
    /// The duration is shorter than the period of the base frequency, so the data would not
    /// cover the trajectory the condition number was computed on.
    #[error(
        "duration = {duration} s is shorter than the period 2π/ω = {period} s of the base frequency"
    )]
    ShorterThanPeriod {
        /// The duration.
        duration: f64,
        /// The period.
        period: f64,
    },
    /// Duration × rate is more samples than [`MAX_SAMPLES`].
    #[error("duration × rate = {samples} samples: at most {max}")]
    TooManySamples {
        /// The samples asked for.
        samples: f64,
        /// The limit.
        max: usize,
    },
    /// The condition grid has fewer rows than there are base parameters.
    #[error(
        "condition_samples = {samples}: {samples} samples × {dof} joints is fewer rows than the {base} base parameters"
    )]
    TooFewSamples {
        /// The condition samples.
        samples: usize,
        /// Joints.
        dof: usize,
        /// Base parameters.
        base: usize,
    },
    /// A joint's range is empty (or its speed limit is not positive).
    #[error(
        "joint {}: limits [{lower:?}, {upper:?}] with speed {velocity:?} leave nothing to move in",
        .joint + 1
    )]
    EmptyRange {
        /// The joint (0-based).
        joint: usize,
        /// Its lower position limit.
        lower: f64,
        /// Its upper position limit.
        upper: f64,
        /// Its speed limit.
        velocity: f64,
    },
    /// The robot has no joints or no base parameters, or its limits do not match its joints.
    #[error("the robot has {dof} joints, {base} base parameters and {limits} joint limits")]
    Robot {
        /// Joints.
        dof: usize,
        /// Base parameters.
        base: usize,
        /// Joint limits given.
        limits: usize,
    },
    /// No trajectory tried excites every base parameter (the stacked regressor stays rank
    /// deficient): the base parameters or the limits are wrong.
    #[error(
        "no trajectory found that excites every base parameter (the stacked base regressor stays rank deficient)"
    )]
    Unexcitable,
}

/// One sample of a trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryPoint {
    /// Time (s).
    pub t: f64,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
}

/// A designed excitation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Excitation {
    /// The trajectory's Fourier series (coefficients already fitted into the ranges).
    pub series: FourierSeries,
    /// The ranges each joint was kept in (limits or defaults, less the margin).
    pub ranges: Vec<JointRange>,
    /// Condition number of the column-scaled base regressor stacked over
    /// [`ExciteOptions::condition_samples`] samples of one period.
    pub condition: f64,
    /// The same for the best of the random starting shapes, before the local search.
    pub initial_condition: f64,
    /// Condition-number evaluations spent.
    pub evaluations: usize,
    /// The trajectory sampled at [`ExciteOptions::rate`] over `[0, T)`.
    pub trajectory: Vec<TrajectoryPoint>,
}

/// Designs an excitation trajectory for `robot` (see the module documentation).
pub fn design_excitation(
    robot: &dyn BaseRegressor,
    options: &ExciteOptions,
) -> Result<Excitation, ExciteError> {
    check_options(robot, options)?;
    let ranges = limits::joint_ranges(robot.limits(), options)?;
    let problem = Problem::new(robot, options, &ranges);
    let (best, initial, evaluations) = problem.search(options)?;
    let series = problem.series(&best);
    let initial_series = problem.series(&initial);
    let condition = problem.condition_svd(&series);
    let initial_condition = problem.condition_svd(&initial_series);
    if !condition.is_finite() {
        return Err(ExciteError::Unexcitable);
    }
    Ok(Excitation {
        trajectory: sample(&series, options),
        series,
        ranges,
        condition,
        initial_condition,
        evaluations,
    })
}

/// Samples `series` at `options.rate` over `[0, T)`.
pub(crate) fn sample(series: &FourierSeries, options: &ExciteOptions) -> Vec<TrajectoryPoint> {
    let n = series.dof();
    let count = (options.duration * options.rate - 1e-9).ceil().max(1.0) as usize;
    (0..count)
        .map(|k| {
            let t = k as f64 / options.rate;
            let mut p = TrajectoryPoint {
                t,
                q: vec![0.0; n],
                qd: vec![0.0; n],
                qdd: vec![0.0; n],
            };
            series.state_into(t, &mut p.q, &mut p.qd, &mut p.qdd);
            p
        })
        .collect()
}

fn check_options(robot: &dyn BaseRegressor, o: &ExciteOptions) -> Result<(), ExciteError> {
    let (n, b) = (robot.dof(), robot.base_count());
    if n == 0 || b == 0 || robot.limits().len() != n {
        return Err(ExciteError::Robot {
            dof: n,
            base: b,
            limits: robot.limits().len(),
        });
    }
    let reals = [
        ("duration", Some(o.duration)),
        ("base_frequency", o.base_frequency),
        ("rate", Some(o.rate)),
        ("default_range", Some(o.default_range)),
        ("default_velocity", Some(o.default_velocity)),
        ("acceleration_limit", o.acceleration_limit),
    ];
    for (field, value) in reals.iter().filter_map(|(f, v)| v.map(|v| (*f, v))) {
        if !value.is_finite() {
            return Err(ExciteError::NotFinite { field, value });
        }
        if value <= 0.0 {
            return Err(ExciteError::NotPositive { field, value });
        }
    }
    if !(0.0..0.5).contains(&o.margin) {
        return Err(ExciteError::Margin(o.margin));
    }
    let counts = [
        ("harmonics", o.harmonics, 1, MAX_HARMONICS),
        (
            "condition_samples",
            o.condition_samples,
            2 * o.harmonics + 1,
            MAX_SAMPLES,
        ),
        ("restarts", o.restarts, 1, 1000),
        ("evaluations", o.evaluations, o.restarts.max(1), MAX_SAMPLES),
    ];
    for (field, value, min, max) in counts {
        if !(min..=max).contains(&value) {
            return Err(ExciteError::CountOutOfRange {
                field,
                value,
                min,
                max,
            });
        }
    }
    if o.condition_samples * n < b {
        return Err(ExciteError::TooFewSamples {
            samples: o.condition_samples,
            dof: n,
            base: b,
        });
    }
    let period = std::f64::consts::TAU / o.omega();
    if o.duration < period * (1.0 - 1e-9) {
        return Err(ExciteError::ShorterThanPeriod {
            duration: o.duration,
            period,
        });
    }
    let samples = o.duration * o.rate;
    if samples.is_nan() || samples > MAX_SAMPLES as f64 {
        return Err(ExciteError::TooManySamples {
            samples,
            max: MAX_SAMPLES,
        });
    }
    Ok(())
}

/// The fixed parts of one design: the robot, the ranges and the tabulated phases.
struct Problem<'a> {
    robot: &'a dyn BaseRegressor,
    ranges: &'a [JointRange],
    omega: f64,
    harmonics: usize,
    grid: TrigTable,
    dense: TrigTable,
}

impl<'a> Problem<'a> {
    fn new(robot: &'a dyn BaseRegressor, o: &ExciteOptions, ranges: &'a [JointRange]) -> Self {
        Problem {
            robot,
            ranges,
            omega: o.omega(),
            harmonics: o.harmonics,
            grid: TrigTable::new(o.condition_samples, o.harmonics),
            dense: TrigTable::new((64 * o.harmonics).max(256), o.harmonics),
        }
    }

    /// The fitted series of a shape (`x[(2 i) H ..]` = aᵢ, `x[(2 i + 1) H ..]` = bᵢ).
    fn series(&self, x: &[f64]) -> FourierSeries {
        let h = self.harmonics;
        let n = self.ranges.len();
        let mut s = FourierSeries {
            omega: self.omega,
            harmonics: h,
            q0: vec![0.0; n],
            a: Vec::with_capacity(n),
            b: Vec::with_capacity(n),
        };
        for (i, r) in self.ranges.iter().enumerate() {
            let (a, b) = (
                &x[2 * i * h..(2 * i + 1) * h],
                &x[(2 * i + 1) * h..(2 * i + 2) * h],
            );
            let f = limits::fit(&self.dense, self.omega, a, b, r);
            s.q0[i] = f.q0;
            s.a.push(a.iter().map(|v| v * f.scale).collect());
            s.b.push(b.iter().map(|v| v * f.scale).collect());
        }
        s
    }

    /// The states of `series` on the condition grid.
    fn grid_states(
        &self,
        s: &'a FourierSeries,
    ) -> impl Iterator<Item = (Vec<f64>, Vec<f64>, Vec<f64>)> + 'a {
        let n = s.dof();
        let omega = self.omega;
        let samples = self.grid.samples();
        (0..samples).map(move |k| {
            let t = k as f64 / samples as f64 * std::f64::consts::TAU / omega;
            let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            s.state_into(t, &mut q, &mut qd, &mut qdd);
            (q, qd, qdd)
        })
    }

    fn condition_svd(&self, s: &FourierSeries) -> f64 {
        condition::condition_svd(self.robot, self.grid_states(s))
    }

    /// The search's objective: the condition number of a shape, on the Gram matrix.
    fn objective(&self, x: &[f64], gram: &mut Gram, state: &mut [Vec<f64>; 3]) -> f64 {
        let s = self.series(x);
        gram.clear();
        for k in 0..self.grid.samples() {
            let [q, qd, qdd] = state;
            for (i, ((q, qd), qdd)) in q
                .iter_mut()
                .zip(qd.iter_mut())
                .zip(qdd.iter_mut())
                .enumerate()
            {
                let (p, v, a) = self.grid.joint(k, self.omega, &s.a[i], &s.b[i]);
                *q = s.q0[i] + p;
                *qd = v;
                *qdd = a;
            }
            gram.add(self.robot, &state[0], &state[1], &state[2]);
        }
        gram.condition()
    }

    /// Random starts, each improved by compass search; returns the best shape, the best random
    /// start and the evaluations spent.
    fn search(&self, o: &ExciteOptions) -> Result<(Vec<f64>, Vec<f64>, usize), ExciteError> {
        let n = self.ranges.len();
        let dim = 2 * n * self.harmonics;
        let mut gram = Gram::new(n, self.robot.base_count());
        let mut state = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let mut rng = Rng::new(o.seed);
        let starts: Vec<Vec<f64>> = (0..o.restarts)
            .map(|_| (0..dim).map(|_| rng.uniform(-1.0, 1.0)).collect())
            .collect();
        let values: Vec<f64> = starts
            .iter()
            .map(|x| self.objective(x, &mut gram, &mut state))
            .collect();
        let mut used = starts.len();
        let first_best = argmin(&values);
        let share = (o.evaluations - used) / o.restarts;
        let (mut best, mut best_value) = (starts[first_best].clone(), values[first_best]);
        for (x0, &v0) in starts.iter().zip(&values) {
            let mut x = x0.clone();
            let mut f = |x: &[f64]| self.objective(x, &mut gram, &mut state);
            let (v, spent) = search::compass(&mut f, &mut x, v0, 0.25, 1e-3, share);
            used += spent;
            if v < best_value {
                best_value = v;
                best = x;
            }
        }
        if !best_value.is_finite() {
            return Err(ExciteError::Unexcitable);
        }
        Ok((best, starts[first_best].clone(), used))
    }
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len())
        .min_by(|&i, &j| v[i].total_cmp(&v[j]))
        .unwrap_or(0)
}
