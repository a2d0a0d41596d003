//! A robot whose joint count is known only at run time (an [`Evaluator`]: a compiled-in robot
//! through the registry, or a robot file through the JIT) seen as a typed `Robot<N>`, so that
//! the controller, which is written for `N` joints, runs on any of them.

use std::sync::Arc;

use symdyn_generated::{Dynamics, Function, InverseDynamics, JointLimits, Robot};

use crate::Error;
use crate::evaluate::{Backend, Evaluator};
use symdyn_model::interned::{interned, interned_str};

/// `Robot<N>` over an [`Evaluator`]. Every quantity is one catalogue call (no allocation on the
/// compiled and JIT backends); slower than a robot's own generated type by the call's checks,
/// which is why `baxter_left` is dispatched to its own type.
#[derive(Clone)]
pub struct Erased<const N: usize> {
    robot: Arc<Evaluator>,
    names: &'static [&'static str; N],
    limits: &'static [JointLimits; N],
}

impl<const N: usize> Erased<N> {
    /// Wraps `robot`, which must have N joints, a regular mass matrix (the controller inverts
    /// it) and a backend that evaluates without a workspace (compiled, JIT or interpreted; the
    /// controller's numeric plant is [`symdyn_controller::numeric::NumericRobot`]). A robot file's
    /// joint names and limits are kept for the life of the process (the trait hands out
    /// `'static` references; a few hundred bytes per robot).
    pub fn new(robot: Arc<Evaluator>) -> Result<Self, Error> {
        if robot.dof != N {
            return Err(Error::Usage(format!(
                "robot `{}` has {} joints; this command drives a {N}-joint arm",
                robot.name, robot.dof
            )));
        }
        if !robot.model.has_forward_dynamics() {
            return Err(Error::Usage(format!(
                "robot `{}` has a singular mass matrix (a joint moves no inertia): the controller \
                 and the simulated plant need M⁻¹ (armature on the joint, robot-file key \
                 `armature`, makes M regular)",
                robot.name
            )));
        }
        let (names, limits) = match &robot.backend {
            Backend::Compiled(r) => (
                <&[&str; N]>::try_from(r.joint_names()).ok(),
                <&[JointLimits; N]>::try_from(r.limits()).ok(),
            ),
            Backend::Jit(_) | Backend::Interpreted(_) => {
                let joints = robot.model.joints();
                let names: [&'static str; N] =
                    std::array::from_fn(|i| interned_str(&joints[i].name));
                let limits: [JointLimits; N] = std::array::from_fn(|i| {
                    let l = joints[i].limits;
                    JointLimits {
                        lower: l.lower,
                        upper: l.upper,
                        velocity: l.velocity,
                        effort: l.effort,
                    }
                });
                (Some(interned(names)), Some(interned(limits)))
            }
            Backend::Numeric => (None, None),
        };
        match (names, limits) {
            (Some(names), Some(limits)) => Ok(Erased {
                robot,
                names,
                limits,
            }),
            _ => Err(Error::Usage(format!(
                "robot `{}`: the controller runs on compiled, JIT or interpreted code, not on \
                 the `{}` backend",
                robot.name,
                robot.backend.name()
            ))),
        }
    }

    /// The evaluator behind the arm.
    pub fn evaluator(&self) -> &Evaluator {
        &self.robot
    }

    /// Evaluates `f` into `out`; NaN in every output if the call fails (the `Robot` interface
    /// has no error channel: the lengths are N by construction, and a NaN is how a diverging
    /// simulation is detected by its caller).
    fn call(&self, f: Function, args: &[&[f64]], out: &mut [&mut [f64]]) {
        if self.robot.evaluation().eval(f, args, out).is_err() {
            out.iter_mut().for_each(|o| o.fill(f64::NAN));
        }
    }
}

impl<const N: usize> InverseDynamics<N> for Erased<N> {
    fn name(&self) -> &'static str {
        self.robot.name
    }
    fn joint_names(&self) -> &'static [&'static str; N] {
        self.names
    }
    fn limits(&self) -> &'static [JointLimits; N] {
        self.limits
    }
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        let mut m = [[0.0; N]; N];
        self.call(Function::MassMatrix, &[q], &mut [m.as_flattened_mut()]);
        m
    }
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        let mut c = [[0.0; N]; N];
        self.call(
            Function::CoriolisMatrix,
            &[q, qd],
            &mut [c.as_flattened_mut()],
        );
        c
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        let mut g = [0.0; N];
        self.call(Function::Gravity, &[q], &mut [&mut g]);
        g
    }
    fn bias(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let mut b = [0.0; N];
        self.call(Function::Bias, &[q, qd], &mut [&mut b]);
        b
    }
    fn friction(&self, qd: &[f64; N]) -> [f64; N] {
        let mut f = [0.0; N];
        self.call(Function::Friction, &[qd], &mut [&mut f]);
        f
    }
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        let mut tau = [0.0; N];
        self.call(Function::InverseDynamics, &[q, qd, qdd], &mut [&mut tau]);
        tau
    }
}

impl<const N: usize> Robot<N> for Erased<N> {
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        let mut m = [[0.0; N]; N];
        self.call(
            Function::MassMatrixInverse,
            &[q],
            &mut [m.as_flattened_mut()],
        );
        m
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let mut qdd = [0.0; N];
        self.call(Function::ForwardDynamics, &[q, qd, tau], &mut [&mut qdd]);
        qdd
    }
    fn dynamics(&self, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let mut d = Dynamics {
            m: [[0.0; N]; N],
            c: [[0.0; N]; N],
            g: [0.0; N],
            minv: [[0.0; N]; N],
        };
        self.call(
            Function::Dynamics,
            &[q, qd],
            &mut [
                d.m.as_flattened_mut(),
                d.c.as_flattened_mut(),
                &mut d.g,
                d.minv.as_flattened_mut(),
            ],
        );
        d
    }
}
