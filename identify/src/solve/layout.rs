//! The unknowns' columns: the b base parameters, then the friction coefficients asked for.

use crate::BaseRegressor;
use crate::data::Sample;
use crate::solve::Friction;

/// Which columns the stacked system has, and how one sample fills its rows.
pub(crate) struct Layout {
    /// Degrees of freedom.
    pub n: usize,
    /// Base parameters.
    pub b: usize,
    /// Friction columns asked for.
    pub friction: Friction,
}

/// sign(x) with sign(0) = 0: a joint at rest carries no Coulomb torque in the model, so a joint
/// that never moves leaves its Coulomb column zero (undetermined) instead of a constant.
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Layout {
    /// Number of unknowns p.
    pub fn unknowns(&self) -> usize {
        self.b + self.n * (usize::from(self.friction.viscous) + usize::from(self.friction.coulomb))
    }

    /// Column of joint `j`'s viscous coefficient.
    pub fn viscous_column(&self, j: usize) -> Option<usize> {
        self.friction.viscous.then_some(self.b + j)
    }

    /// Column of joint `j`'s Coulomb coefficient.
    pub fn coulomb_column(&self, j: usize) -> Option<usize> {
        let offset = if self.friction.viscous { self.n } else { 0 };
        self.friction.coulomb.then_some(self.b + offset + j)
    }

    /// The name of unknown `k`: the robot's base-parameter name, or `fv3` / `fc3` for the
    /// viscous / Coulomb coefficient of joint 3.
    pub fn name(&self, robot: &dyn BaseRegressor, k: usize) -> String {
        if k < self.b {
            return robot.base_name(k);
        }
        let j = k - self.b;
        match self.friction.viscous {
            true if j < self.n => format!("fv{}", j + 1),
            true => format!("fc{}", j - self.n + 1),
            false => format!("fc{}", j + 1),
        }
    }

    /// Fills `rows` (n rows of p + 1 numbers, row-major: the unknowns' columns, then τ) for
    /// `sample`; `yb` is scratch of length n·b. Returns false if the regressor is not finite.
    pub fn fill(
        &self,
        robot: &dyn BaseRegressor,
        sample: &Sample,
        yb: &mut [f64],
        rows: &mut [f64],
    ) -> bool {
        let (n, b) = (self.n, self.b);
        let w = self.unknowns() + 1;
        robot.base_regressor(&sample.q, &sample.qd, &sample.qdd, yb);
        rows.fill(0.0);
        for i in 0..n {
            let row = &mut rows[i * w..(i + 1) * w];
            row[..b].copy_from_slice(&yb[i * b..(i + 1) * b]);
            if let Some(c) = self.viscous_column(i) {
                row[c] = sample.qd[i];
            }
            if let Some(c) = self.coulomb_column(i) {
                row[c] = sign(sample.qd[i]);
            }
            row[w - 1] = sample.tau[i];
        }
        yb.iter().all(|x| x.is_finite())
    }
}
