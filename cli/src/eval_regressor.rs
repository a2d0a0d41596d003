//! The identification fields of `symdyn eval`: the regressor `Y` (n × 10n), the robot file's
//! parameters `pi` (10n), the base regressor `Yb` (n × b) and base parameters `pib` (b), so
//! that `Y·pi` and `Yb·pib` can be held against `tau` (less the armature's `armature ⊙ q̈`).
//! Compiled-in code or the interpreted expansion; the numeric reference has no regressor, so
//! `--numeric` leaves these fields out.

use symdyn_model::Model;

use crate::CliError;
use crate::eval::Evaluator;

/// The index in [`crate::eval_derived::FIELDS`] of the first identification field.
pub const REGRESSOR_FROM: usize = 13;

/// The regressors at one state and the robot's parameters.
pub struct Regressors {
    /// Y, row-major n × 10n.
    pub y: Vec<f64>,
    /// π of the robot file.
    pub pi: Vec<f64>,
    /// Y_b, row-major n × b.
    pub yb: Vec<f64>,
    /// π_b of the robot file.
    pub pib: Vec<f64>,
}

impl Regressors {
    /// `(name, values, columns)` of every field; `columns` is 0 for a vector.
    pub fn fields(&self, n: usize) -> [(&'static str, &[f64], usize); 4] {
        [
            ("Y", &self.y, 10 * n),
            ("pi", &self.pi, 0),
            ("Yb", &self.yb, self.pib.len()),
            ("pib", &self.pib, 0),
        ]
    }
}

impl Evaluator<'_> {
    /// The regressors at `(q, q̇, q̈)`; `None` for the numeric reference.
    pub fn eval_regressor(
        &self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<Option<Regressors>, CliError> {
        let n = model.dof();
        Ok(Some(match self {
            Evaluator::Compiled(r) => {
                let p = r.inertial_parameters();
                let mut out = Regressors {
                    y: vec![0.0; 10 * n * n],
                    pi: p.standard.to_vec(),
                    yb: vec![0.0; n * p.base_count()],
                    pib: p.base.to_vec(),
                };
                let fail = |e: symdyn_generated::CallError| {
                    CliError::Usage(format!("evaluation failed: {e}"))
                };
                r.regressor_into(q, qd, qdd, &mut out.y).map_err(fail)?;
                r.base_regressor_into(q, qd, qdd, &mut out.yb)
                    .map_err(fail)?;
                out
            }
            Evaluator::Interpreted(e) => {
                let inputs = [q, qd, &vec![0.0; n], qdd].concat();
                let base: Vec<_> = (0..n)
                    .flat_map(|j| {
                        e.base
                            .columns
                            .iter()
                            .map(move |&c| e.regressor[j * 10 * n + c])
                    })
                    .collect();
                let pi = model.standard_parameters();
                Regressors {
                    y: e.graph.eval(&e.regressor, &inputs),
                    yb: e.graph.eval(&base, &inputs),
                    pib: e.base.reduce(&pi),
                    pi,
                }
            }
            Evaluator::Numeric(..) => return Ok(None),
        }))
    }
}
