//! A registry robot (`&dyn AnyRobot`, slices) seen as a typed `Robot<N>`, so that the controller
//! commands can run on any compiled-in N-joint arm chosen by name at run time.

use symdyn_generated::{AnyRobot, Dynamics, InverseDynamics, JointLimits, Robot};

use crate::Error;

/// `Robot<N>` over a registry entry. Slower than the robot's own type (every quantity goes
/// through `dynamics_into`), which is why `baxter_left` is dispatched to its own type.
pub struct Erased<const N: usize> {
    robot: &'static dyn AnyRobot,
    names: &'static [&'static str; N],
    limits: &'static [JointLimits; N],
}

impl<const N: usize> Erased<N> {
    /// Wraps `robot`, which must have N joints.
    pub fn new(robot: &'static dyn AnyRobot) -> Result<Self, Error> {
        let wrong = || {
            Error::Usage(format!(
                "robot `{}` has {} joints; the controller commands drive a {N}-joint arm (the task is Baxter's)",
                robot.name(),
                robot.dof()
            ))
        };
        let names = <&[&str; N]>::try_from(robot.joint_names()).map_err(|_| wrong())?;
        let limits = <&[JointLimits; N]>::try_from(robot.limits()).map_err(|_| wrong())?;
        Ok(Erased {
            robot,
            names,
            limits,
        })
    }
}

impl<const N: usize> InverseDynamics<N> for Erased<N> {
    fn name(&self) -> &'static str {
        self.robot.name()
    }
    fn joint_names(&self) -> &'static [&'static str; N] {
        self.names
    }
    fn limits(&self) -> &'static [JointLimits; N] {
        self.limits
    }
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.dynamics(q, &[0.0; N]).m
    }
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        self.dynamics(q, qd).c
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        self.dynamics(q, &[0.0; N]).g
    }
}

impl<const N: usize> Robot<N> for Erased<N> {
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.dynamics(q, &[0.0; N]).minv
    }
    // `bias`: the trait default, C q̇ + G.
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let mut qdd = [0.0; N];
        // Lengths are N by construction, so this cannot fail; NaN would flag it if it did.
        if self
            .robot
            .forward_dynamics_into(q, qd, tau, &mut qdd)
            .is_err()
        {
            qdd = [f64::NAN; N];
        }
        qdd
    }
    fn dynamics(&self, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        let mut d = Dynamics {
            m: [[0.0; N]; N],
            c: [[0.0; N]; N],
            g: [0.0; N],
            minv: [[0.0; N]; N],
        };
        let ok = self
            .robot
            .dynamics_into(
                q,
                qd,
                d.m.as_flattened_mut(),
                d.c.as_flattened_mut(),
                &mut d.g,
                d.minv.as_flattened_mut(),
            )
            .is_ok();
        if !ok {
            d = Dynamics {
                m: [[f64::NAN; N]; N],
                c: [[f64::NAN; N]; N],
                g: [f64::NAN; N],
                minv: [[f64::NAN; N]; N],
            };
        }
        d
    }
}
