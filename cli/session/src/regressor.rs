//! The [`BaseRegressor`] of a selected robot: the generated code of a compiled-in robot, or
//! the symbolic expansion of a robot file that is not compiled in, compiled at run time by the
//! JIT (interpreted where the JIT does not run): the same regressor and base parameters.

use symdyn_codegen::dynamics::{Expansion, GraphInputs, expand};
use symdyn_codegen::expr::Id;
use symdyn_identify::{BaseRegressor, Compiled};
use symdyn_jit::{Jit, Options, Spec};
use symdyn_runtime::JointLimits;

use crate::Error;
use crate::source::Selected;

/// A robot file's base regressor from its symbolic expansion: compiled by the JIT, or
/// interpreted where the JIT does not run.
pub struct Interpreted {
    expansion: Expansion,
    /// Y_b compiled (`None`: interpreted).
    jit: Option<Jit>,
    /// Y_b's roots, row-major n × b.
    roots: Vec<Id>,
    standard: Vec<f64>,
    limits: Vec<JointLimits>,
}

impl Interpreted {
    /// Expands `sel`'s model.
    pub fn new(sel: &Selected) -> Interpreted {
        let expansion = expand(&sel.model);
        let n = expansion.n;
        // Ten columns per chain body: more than 10n with mimic joints.
        let cols = expansion.regressor.len() / n;
        let roots: Vec<Id> = (0..n)
            .flat_map(|j| {
                let e = &expansion;
                e.base
                    .columns
                    .iter()
                    .map(move |&c| e.regressor[j * cols + c])
            })
            .collect();
        let limits = sel
            .model
            .joints()
            .iter()
            .map(|j| JointLimits {
                lower: j.limits.lower,
                upper: j.limits.upper,
                velocity: j.limits.velocity,
                effort: j.limits.effort,
            })
            .collect();
        let spec = Spec {
            name: "base_regressor".into(),
            roots: roots.clone(),
        };
        let jit = Jit::compile(&expansion.graph, 4 * n, &[spec], &Options::default()).ok();
        Interpreted {
            jit,
            roots,
            standard: sel.model.standard_parameters(),
            limits,
            expansion,
        }
    }
}

impl BaseRegressor for Interpreted {
    fn dof(&self) -> usize {
        self.expansion.n
    }
    fn base_count(&self) -> usize {
        self.expansion.base.count()
    }
    fn base_name(&self, k: usize) -> String {
        self.expansion.base.names[k].clone()
    }
    fn base_regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        if let Some(jit) = &self.jit {
            let n = self.expansion.n;
            let mut vars = vec![0.0; 4 * n];
            let lengths_fit = q.len() == n && qd.len() == n && qdd.len() == n;
            if lengths_fit {
                vars[..n].copy_from_slice(q);
                vars[n..2 * n].copy_from_slice(qd);
                vars[3 * n..].copy_from_slice(qdd);
            }
            if !lengths_fit || jit.function(0).call(&vars, out).is_err() {
                out.fill(f64::NAN);
            }
            return;
        }
        let inputs = GraphInputs {
            q,
            qd,
            qdd,
            ..GraphInputs::default()
        };
        match self.expansion.evaluate(&self.roots, &inputs) {
            Ok(v) => out.copy_from_slice(&v),
            // The identification calls with one joint vector each; a length error would be a
            // bug there, and NaN makes the fit fail loudly instead of silently.
            Err(_) => out.fill(f64::NAN),
        }
    }
    fn parameters(&self) -> &[f64] {
        &self.standard
    }
    fn base_map(&self) -> &[f64] {
        &self.expansion.base.map
    }
    fn limits(&self) -> &[JointLimits] {
        &self.limits
    }
}

/// The base regressor of `sel`: generated code if it is compiled in, else interpreted.
pub fn select_regressor(sel: &Selected) -> Result<Box<dyn BaseRegressor>, Error> {
    Ok(match sel.compiled {
        Some(r) => Box::new(Compiled(r)),
        None => Box::new(Interpreted::new(sel)),
    })
}
