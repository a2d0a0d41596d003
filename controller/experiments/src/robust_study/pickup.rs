//! [`Pickup`]: a plant that becomes another at a given time (a payload picked up mid-run).

use std::sync::atomic::{AtomicUsize, Ordering};

use symdyn_runtime::{Dynamics, InverseDynamics, JointLimits, Robot};

/// A plant that becomes another at a given time (a payload picked up). The simulator integrates
/// its plant by RK4 only (four forward-dynamics calls per plant step, nothing else calls the
/// plant), so the time is counted in forward-dynamics calls: a new `Pickup` per run.
pub struct Pickup<'a, const N: usize> {
    before: &'a dyn Robot<N>,
    after: &'a dyn Robot<N>,
    calls: AtomicUsize,
    switch_at: usize,
}

impl<'a, const N: usize> Pickup<'a, N> {
    /// `before` until `at` s, then `after`, for a plant integrated at step `h` s.
    pub fn new(before: &'a dyn Robot<N>, after: &'a dyn Robot<N>, at: f64, h: f64) -> Self {
        Self {
            before,
            after,
            calls: AtomicUsize::new(0),
            switch_at: 4 * (at / h).round() as usize,
        }
    }

    fn now(&self) -> &'a dyn Robot<N> {
        if self.calls.load(Ordering::Relaxed) < self.switch_at {
            self.before
        } else {
            self.after
        }
    }
}

impl<const N: usize> InverseDynamics<N> for Pickup<'_, N> {
    fn name(&self) -> &'static str {
        self.before.name()
    }
    fn joint_names(&self) -> &'static [&'static str; N] {
        self.before.joint_names()
    }
    fn limits(&self) -> &'static [JointLimits; N] {
        self.before.limits()
    }
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.now().mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        self.now().coriolis_matrix(q, qd)
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        self.now().gravity(q)
    }
    fn bias(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self.now().bias(q, qd)
    }
}

impl<const N: usize> Robot<N> for Pickup<'_, N> {
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.now().mass_matrix_inverse(q)
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let r = self.now().forward_dynamics(q, qd, tau);
        self.calls.fetch_add(1, Ordering::Relaxed);
        r
    }
    fn dynamics(&self, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        self.now().dynamics(q, qd)
    }
}
