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
    /// Known drive terms per joint (empty: none), subtracted for the terms not identified.
    pub known: Vec<crate::solve::DriveTerms>,
}

/// A per-joint drive term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Term {
    /// f_v q̇.
    Viscous,
    /// f_c sign(q̇).
    Coulomb,
    /// I_a q̈.
    Armature,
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
        self.b + self.n * self.terms().count()
    }

    /// The drive terms asked for, in column order.
    fn terms(&self) -> impl Iterator<Item = Term> + '_ {
        let f = self.friction;
        [
            (Term::Viscous, f.viscous),
            (Term::Coulomb, f.coulomb),
            (Term::Armature, f.armature),
        ]
        .into_iter()
        .filter(|(_, on)| *on)
        .map(|(t, _)| t)
    }

    /// Column of joint `j`'s coefficient of `term` (its block of n columns after the base
    /// parameters), if asked for.
    pub fn column(&self, term: Term, j: usize) -> Option<usize> {
        self.terms()
            .position(|t| t == term)
            .map(|block| self.b + block * self.n + j)
    }

    /// The name of unknown `k`: the robot's base-parameter name, or `fv3` / `fc3` / `ia3`
    /// for the viscous / Coulomb / armature coefficient of joint 3.
    pub fn name(&self, robot: &dyn BaseRegressor, k: usize) -> String {
        if k < self.b {
            return robot.base_name(k);
        }
        let (block, j) = ((k - self.b) / self.n, (k - self.b) % self.n);
        let prefix = match self.terms().nth(block) {
            Some(Term::Viscous) => "fv",
            Some(Term::Coulomb) => "fc",
            _ => "ia",
        };
        format!("{prefix}{}", j + 1)
    }

    /// The known drive torque of joint `i` at `sample`: the terms of [`Layout::known`] that
    /// are not identified.
    fn known_torque(&self, i: usize, sample: &Sample) -> f64 {
        let Some(k) = self.known.get(i) else {
            return 0.0;
        };
        let f = self.friction;
        let mut t = 0.0;
        if !f.armature {
            t += k.armature * sample.qdd[i];
        }
        if !f.viscous {
            t += k.viscous * sample.qd[i];
        }
        if !f.coulomb {
            t += k.coulomb * sign(sample.qd[i]);
        }
        t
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
            if let Some(c) = self.column(Term::Viscous, i) {
                row[c] = sample.qd[i];
            }
            if let Some(c) = self.column(Term::Coulomb, i) {
                row[c] = sign(sample.qd[i]);
            }
            if let Some(c) = self.column(Term::Armature, i) {
                row[c] = sample.qdd[i];
            }
            row[w - 1] = sample.tau[i] - self.known_torque(i, sample);
        }
        yb.iter().all(|x| x.is_finite())
    }
}
