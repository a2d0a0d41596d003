//! [`NumericRobot`]: the numeric reference dynamics of `symdyn_model::numeric` (RNEA, CRBA,
//! Cholesky) behind the [`Robot`] trait, to compare the controller's cost with generated code.

use std::sync::Mutex;

use symdyn_model::Model;
use symdyn_model::interned::{interned, interned_str};
use symdyn_model::numeric::{self, Workspace};
use symdyn_runtime::{InverseDynamics, JointLimits, Robot};

use crate::ControlError;

/// A [`Model`] evaluated numerically. Holds its scratch space behind a mutex (the trait takes
/// `&self`), uncontended in single-threaded use.
#[derive(Debug)]
pub struct NumericRobot<const N: usize> {
    model: Model,
    ws: Mutex<Workspace>,
    name: &'static str,
    names: &'static [&'static str; N],
    limits: &'static [JointLimits; N],
}

impl<const N: usize> NumericRobot<N> {
    /// Wraps `model`; error unless it has exactly N joints and a regular mass matrix (a
    /// plant is simulated through its forward dynamics, which a singular M does not have: it
    /// would give huge or non-finite accelerations and a run reported unstable for a reason
    /// that is the model's, not the loop's). The model's name, joint names and limits are
    /// interned (the trait hands out `'static` references): one copy per distinct value, however
    /// many robots are made.
    pub fn new(model: Model) -> Result<Self, ControlError> {
        if model.dof() != N {
            return Err(ControlError::InvalidConfig(format!(
                "model `{}` has {} joints, expected {N}",
                model.name(),
                model.dof()
            )));
        }
        if let Some(why) = model.singularity() {
            return Err(ControlError::SingularPlant {
                model: model.name().to_string(),
                why: why.to_string(),
            });
        }
        let name = interned_str(model.name());
        let names: [&'static str; N] =
            core::array::from_fn(|i| interned_str(&model.joints()[i].name));
        let limits: [JointLimits; N] = core::array::from_fn(|i| {
            let l = model.joints()[i].limits;
            JointLimits {
                lower: l.lower,
                upper: l.upper,
                velocity: l.velocity,
                effort: l.effort,
            }
        });
        Ok(Self {
            ws: Mutex::new(Workspace::new(&model)),
            model,
            name,
            names: interned(names),
            limits: interned(limits),
        })
    }

    /// The wrapped model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    fn with_ws<T>(&self, f: impl FnOnce(&Model, &mut Workspace) -> T) -> T {
        let mut ws = self.ws.lock().unwrap_or_else(|e| e.into_inner());
        f(&self.model, &mut ws)
    }
}

/// What the `Robot` interface (which has no error channel) returns when the numeric reference
/// refuses a state (a non-finite state makes M's factorization fail): NaN, like the generated
/// code, so that a diverging simulation is detected by its caller instead of panicking.
fn nan_on_error<T>(r: Result<(), numeric::NumericError>, out: &mut [T], nan: T)
where
    T: Copy,
{
    if r.is_err() {
        out.fill(nan);
    }
}

impl<const N: usize> InverseDynamics<N> for NumericRobot<N> {
    fn name(&self) -> &'static str {
        self.name
    }
    fn joint_names(&self) -> &'static [&'static str; N] {
        self.names
    }
    fn limits(&self) -> &'static [JointLimits; N] {
        self.limits
    }
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        let mut m = [[0.0; N]; N];
        let r = self.with_ws(|model, ws| numeric::mass_matrix(model, ws, q, m.as_flattened_mut()));
        nan_on_error(r, m.as_flattened_mut(), f64::NAN);
        m
    }
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        let mut c = [[0.0; N]; N];
        let r = self
            .with_ws(|model, ws| numeric::coriolis_matrix(model, ws, q, qd, c.as_flattened_mut()));
        nan_on_error(r, c.as_flattened_mut(), f64::NAN);
        c
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        let mut g = [0.0; N];
        let r = self.with_ws(|model, ws| numeric::gravity(model, ws, q, &mut g));
        nan_on_error(r, &mut g, f64::NAN);
        g
    }
    fn bias(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let mut b = [0.0; N];
        let r = self.with_ws(|model, ws| numeric::bias(model, ws, q, qd, &mut b));
        nan_on_error(r, &mut b, f64::NAN);
        b
    }
    // `dynamics`: the trait default (M, C, G and M⁻¹ from the four functions above).
}

impl<const N: usize> Robot<N> for NumericRobot<N> {
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        let mut m = [[0.0; N]; N];
        let r = self
            .with_ws(|model, ws| numeric::mass_matrix_inverse(model, ws, q, m.as_flattened_mut()));
        nan_on_error(r, m.as_flattened_mut(), f64::NAN);
        m
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let mut a = [0.0; N];
        let r = self.with_ws(|model, ws| numeric::forward_dynamics(model, ws, q, qd, tau, &mut a));
        nan_on_error(r, &mut a, f64::NAN);
        a
    }
}
