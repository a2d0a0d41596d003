//! Errors of the controller crate.

/// Everything that can be wrong with a controller, trajectory or simulation setting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A delay was negative, NaN or infinite.
    #[error("delay {0} s must be a finite, non-negative number of seconds")]
    InvalidDelay(f64),
    /// A delay was not a whole number of sampling periods.
    #[error(
        "delay {delay} s is not a whole number of samples of Ts = {ts} s (nearest multiples: {below} s and {above} s)"
    )]
    DelayNotMultiple {
        /// The delay asked for, in seconds.
        delay: f64,
        /// The sampling period, in seconds.
        ts: f64,
        /// The nearest multiple of `ts` not above `delay`.
        below: f64,
        /// The nearest multiple of `ts` not below `delay`.
        above: f64,
    },
    /// A sampling period or step was not positive and finite.
    #[error("{name} = {value} s must be positive and finite")]
    InvalidPeriod {
        /// Which period.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A gain was not positive and finite, so the gain matrix is not positive definite.
    #[error(
        "gain {name} of joint {} = {value:?} is not positive and finite: {name} must be a positive-definite (diagonal) matrix",
        .joint + 1
    )]
    InvalidGain {
        /// `alpha` or `beta`.
        name: &'static str,
        /// Joint index (0-based).
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// The desired trajectory leaves a joint's position or velocity limits.
    #[error(
        "desired trajectory violates the {quantity} limits of joint {} ({name}) at t = {t:?} s: {value:?} not in [{lower:?}, {upper:?}]",
        .joint + 1
    )]
    TrajectoryOutsideLimits {
        /// Joint index (0-based).
        joint: usize,
        /// Joint name.
        name: &'static str,
        /// `position` or `velocity`.
        quantity: &'static str,
        /// Time of the violation, in seconds.
        t: f64,
        /// The offending value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A plant's mass matrix is singular: it has no forward dynamics to simulate.
    #[error("model `{model}` cannot be simulated as a plant: {why}")]
    SingularPlant {
        /// The model's name.
        model: String,
        /// Which joints move no inertia (the model's own explanation).
        why: String,
    },
    /// Waypoints or knot times of a trajectory are malformed.
    #[error("invalid trajectory: {0}")]
    InvalidTrajectory(String),
    /// Any other invalid simulation or experiment setting.
    #[error("invalid setting: {0}")]
    InvalidConfig(String),
}
