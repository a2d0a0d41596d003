//! [`BaseRegressor`] of a compiled-in robot: its generated `Y_b` and `INERTIAL_PARAMETERS`.

use symdyn_runtime::{AnyRobot, JointLimits};

use crate::BaseRegressor;

/// A compiled-in robot, identified through its generated base regressor.
#[derive(Clone, Copy)]
pub struct Compiled(pub &'static dyn AnyRobot);

impl BaseRegressor for Compiled {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn base_count(&self) -> usize {
        self.0.inertial_parameters().base_count()
    }
    fn base_name(&self, k: usize) -> String {
        self.0.inertial_parameters().base_names[k].to_string()
    }
    fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        // The trait's contract is that callers pass the right lengths; a wrong one is a bug of
        // the caller, and NaN makes it visible in every result instead of a partial write.
        if self.0.base_regressor_into(q, qd, qdd, out).is_err() {
            out.fill(f64::NAN);
        }
    }
    fn parameters(&self) -> &[f64] {
        self.0.inertial_parameters().standard
    }
    fn base_map(&self) -> &[f64] {
        self.0.inertial_parameters().base_map
    }
    fn limits(&self) -> &[JointLimits] {
        self.0.limits()
    }
}
