//! The kinematics and derivative fields of `symdyn eval` (`T_tip`, `J_tip`, `dtau_*`,
//! `dqdd_*`), on the same three paths as M, C, G: compiled-in code, the interpreted symbolic
//! expansion, and the numeric reference.

use serde_json::{Map, Value};
use symdyn_model::numeric;

use crate::CliError;
use crate::eval::{Evaluated, Evaluator};
use crate::eval_regressor::REGRESSOR_FROM;

/// The index in [`FIELDS`] of the first field that needs kinematics or derivatives (which cost
/// more than M, C, G and are computed only when asked for).
pub const DERIVED_FROM: usize = 6;

/// Every field `eval` can write, in output order: the dynamics, then (from [`DERIVED_FROM`])
/// kinematics and derivatives, then (from
/// [`REGRESSOR_FROM`]) the identification fields.
pub const FIELDS: [&str; 17] = [
    "M",
    "C",
    "G",
    "Minv",
    "F",
    "tau",
    "T_tip",
    "J_tip",
    "dtau_dq",
    "dtau_dqd",
    "dqdd_dq",
    "dqdd_dqd",
    "dqdd_dtau",
    "Y",
    "pi",
    "Yb",
    "pib",
];

/// The fields of `--only a,b,...` (all when `None`), or a usage error naming the known ones.
pub fn parse_only(only: Option<&str>) -> Result<Vec<&'static str>, CliError> {
    let Some(list) = only else {
        return Ok(FIELDS.to_vec());
    };
    let mut out = Vec::new();
    for f in list.split(',').map(str::trim).filter(|f| !f.is_empty()) {
        match FIELDS.iter().find(|k| **k == f) {
            Some(k) if !out.contains(k) => out.push(*k),
            Some(_) => {}
            None => {
                return Err(CliError::Usage(format!(
                    "--only: unknown field `{f}`; known fields: {}",
                    FIELDS.join(", ")
                )));
            }
        }
    }
    if out.is_empty() {
        return Err(CliError::Usage(format!(
            "--only needs at least one field: {}",
            FIELDS.join(", ")
        )));
    }
    Ok(out)
}

/// Kinematics and derivatives at one state, flat row-major.
#[derive(Default)]
pub struct Derived {
    /// Tool pose, 4×4.
    pub t_tip: Vec<f64>,
    /// Tool Jacobian, 6×n.
    pub j_tip: Vec<f64>,
    /// ∂τ/∂q at (q, q̇, q̈).
    pub dtau_dq: Vec<f64>,
    /// ∂τ/∂q̇.
    pub dtau_dqd: Vec<f64>,
    /// ∂q̈/∂q at (q, q̇, τ(q, q̇, q̈)).
    pub dqdd_dq: Vec<f64>,
    /// ∂q̈/∂q̇.
    pub dqdd_dqd: Vec<f64>,
    /// ∂q̈/∂τ.
    pub dqdd_dtau: Vec<f64>,
}

impl Derived {
    /// Zero-filled fields for an `n`-joint robot.
    pub fn zeros(n: usize) -> Derived {
        Derived {
            t_tip: vec![0.0; 16],
            j_tip: vec![0.0; 6 * n],
            dtau_dq: vec![0.0; n * n],
            dtau_dqd: vec![0.0; n * n],
            dqdd_dq: vec![0.0; n * n],
            dqdd_dqd: vec![0.0; n * n],
            dqdd_dtau: vec![0.0; n * n],
        }
    }

    /// `(name, values)` of every field, for the checks and the output.
    pub fn fields(&self) -> [(&'static str, &[f64]); 7] {
        [
            ("T_tip", &self.t_tip),
            ("J_tip", &self.j_tip),
            ("dtau_dq", &self.dtau_dq),
            ("dtau_dqd", &self.dtau_dqd),
            ("dqdd_dq", &self.dqdd_dq),
            ("dqdd_dqd", &self.dqdd_dqd),
            ("dqdd_dtau", &self.dqdd_dtau),
        ]
    }
}

impl Evaluator<'_> {
    /// Kinematics and derivatives at `(q, q̇, q̈)`, the forward-dynamics ones at `tau`
    /// (the state's own inverse dynamics, so that their q̈ is the state's).
    pub fn eval_derived(
        &mut self,
        n: usize,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &[f64],
    ) -> Result<Derived, CliError> {
        let mut d = Derived::zeros(n);
        let fail = |e: String| CliError::Usage(format!("evaluation failed: {e}"));
        match self {
            Evaluator::Compiled(r) => compiled(*r, q, qd, qdd, tau, &mut d)
                .map_err(|e: symdyn_generated::CallError| fail(e.to_string()))?,
            Evaluator::Interpreted(e) => interpreted(e, q, qd, qdd, tau, &mut d),
            Evaluator::Numeric(model, ws) => {
                let f = |e: numeric::NumericError| fail(e.to_string());
                let pose = numeric::tool_pose(model, ws, q).map_err(f)?;
                for r in 0..3 {
                    for c in 0..3 {
                        d.t_tip[r * 4 + c] = pose.rotation[(r, c)];
                    }
                    d.t_tip[r * 4 + 3] = pose.translation[r];
                }
                d.t_tip[15] = 1.0;
                numeric::tool_jacobian(model, ws, q, &mut d.j_tip).map_err(f)?;
                numeric::inverse_dynamics_derivatives(
                    model,
                    ws,
                    q,
                    qd,
                    qdd,
                    &mut d.dtau_dq,
                    &mut d.dtau_dqd,
                )
                .map_err(f)?;
                // Like M⁻¹: a factorization failure is reported by the checks on M.
                let fd = numeric::forward_dynamics_derivatives(
                    model,
                    ws,
                    q,
                    qd,
                    tau,
                    &mut d.dqdd_dq,
                    &mut d.dqdd_dqd,
                    &mut d.dqdd_dtau,
                );
                if fd.is_err() {
                    for v in [&mut d.dqdd_dq, &mut d.dqdd_dqd, &mut d.dqdd_dtau] {
                        v.fill(f64::NAN);
                    }
                }
            }
        }
        Ok(d)
    }
}

fn compiled(
    r: &dyn symdyn_generated::AnyRobot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &[f64],
    d: &mut Derived,
) -> Result<(), symdyn_generated::CallError> {
    r.tool_pose_into(q, &mut d.t_tip)?;
    r.tool_jacobian_into(q, &mut d.j_tip)?;
    r.inverse_dynamics_derivatives_into(q, qd, qdd, &mut d.dtau_dq, &mut d.dtau_dqd)?;
    r.forward_dynamics_derivatives_into(
        q,
        qd,
        tau,
        &mut d.dqdd_dq,
        &mut d.dqdd_dqd,
        &mut d.dqdd_dtau,
    )
}

/// The same expansion the generated code is emitted from, interpreted; the forward-dynamics
/// derivatives solve with its LDLᵀ factors exactly as the generated wrapper does.
pub fn interpreted(
    e: &symdyn_codegen::dynamics::Expansion,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &[f64],
    d: &mut Derived,
) {
    let n = e.n;
    let inputs = [q, qd, tau, qdd].concat();
    let (k, x) = (&e.kinematics, &e.derivatives);
    d.t_tip = e.graph.eval(&k.tool_pose, &inputs);
    d.j_tip = e.graph.eval(&k.tool_jacobian, &inputs);
    d.dtau_dq = e.graph.eval(&x.dtau_dq, &inputs);
    d.dtau_dqd = e.graph.eval(&x.dtau_dqd, &inputs);
    let factor = e.graph.eval(&x.ldl_factor, &inputs);
    d.dqdd_dq = e.graph.eval(&x.fd_dtau_dq, &inputs);
    d.dqdd_dqd = e.graph.eval(&x.fd_dtau_dqd, &inputs);
    d.dqdd_dtau = (0..n * n).map(|k| f64::from(k / n == k % n)).collect();
    for b in [&mut d.dqdd_dq, &mut d.dqdd_dqd] {
        symdyn_generated::ldl_solve_flat(n, &factor, b);
        b.iter_mut().for_each(|v| *v = -*v);
    }
    symdyn_generated::ldl_solve_flat(n, &factor, &mut d.dqdd_dtau);
}

/// Everything `eval` computed at one state.
#[derive(Clone, Copy)]
pub struct StateResults<'a> {
    /// M, C, G, M⁻¹, F.
    pub evaluated: &'a Evaluated,
    /// τ = M q̈ + C q̇ + G.
    pub tau: &'a [f64],
    /// Kinematics and derivatives, when asked for.
    pub derived: Option<&'a Derived>,
    /// Regressors and parameters, when asked for (and not `--numeric`).
    pub regressors: Option<&'a crate::eval_regressor::Regressors>,
}

/// Writes one state's JSON object to `out`: its own fields (less those `only` recomputes),
/// then the fields of `only`, straight from the numbers (no `serde_json::Value` per entry:
/// `eval` of a million states spends its time here).
pub fn write_state(
    out: &mut dyn std::io::Write,
    obj: &Map<String, Value>,
    only: &[&str],
    r: &StateResults,
    n: usize,
) -> std::io::Result<()> {
    let StateResults {
        evaluated: e,
        tau,
        derived: d,
        regressors: reg,
    } = *r;
    // The state is formatted into one buffer and written at once; numbers go through `ryu`
    // exactly as serde_json formats them (results were checked finite; `null` otherwise).
    fn numbers(buf: &mut Vec<u8>, v: &[f64]) {
        buf.push(b'[');
        let mut r = ryu::Buffer::new();
        for (i, x) in v.iter().enumerate() {
            if i > 0 {
                buf.push(b',');
            }
            if x.is_finite() {
                buf.extend_from_slice(r.format_finite(*x).as_bytes());
            } else {
                buf.extend_from_slice(b"null");
            }
        }
        buf.push(b']');
    }
    fn matrix(buf: &mut Vec<u8>, flat: &[f64], cols: usize) {
        buf.push(b'[');
        for (i, row) in flat.chunks(cols).enumerate() {
            if i > 0 {
                buf.push(b',');
            }
            numbers(buf, row);
        }
        buf.push(b']');
    }
    let mut buf: Vec<u8> = Vec::with_capacity(4096);
    let mut first = true;
    let mut key = |buf: &mut Vec<u8>, k: &str| -> std::io::Result<()> {
        if !first {
            buf.push(b',');
        }
        first = false;
        serde_json::to_writer(&mut *buf, k).map_err(std::io::Error::from)?;
        buf.push(b':');
        Ok(())
    };
    buf.push(b'{');
    for (k, v) in obj.iter().filter(|(k, _)| !only.contains(&k.as_str())) {
        key(&mut buf, k)?;
        serde_json::to_writer(&mut buf, v).map_err(std::io::Error::from)?;
    }
    for &f in only {
        let derived = d.and_then(|d| d.fields().into_iter().find(|(k, _)| *k == f));
        if FIELDS[DERIVED_FROM..REGRESSOR_FROM].contains(&f) && derived.is_none() {
            continue;
        }
        if FIELDS[REGRESSOR_FROM..].contains(&f) {
            // Absent (the numeric reference has no regressor): the field is left out.
            if let Some((_, v, cols)) = reg.and_then(|r| r.fields(n).into_iter().find(|x| x.0 == f))
            {
                key(&mut buf, f)?;
                if cols == 0 {
                    numbers(&mut buf, v);
                } else {
                    matrix(&mut buf, v, cols);
                }
            }
            continue;
        }
        key(&mut buf, f)?;
        match f {
            "M" => matrix(&mut buf, &e.m, n),
            "C" => matrix(&mut buf, &e.c, n),
            "G" => numbers(&mut buf, &e.g),
            // A structurally singular robot has no M⁻¹.
            "Minv" => match &e.minv {
                Some(m) => matrix(&mut buf, m, n),
                None => buf.extend_from_slice(b"null"),
            },
            "F" => numbers(&mut buf, &e.f),
            "tau" => numbers(&mut buf, tau),
            _ => match derived {
                Some(("T_tip", v)) => matrix(&mut buf, v, 4),
                Some((_, v)) => matrix(&mut buf, v, n),
                None => {}
            },
        }
    }
    buf.push(b'}');
    out.write_all(&buf)
}
