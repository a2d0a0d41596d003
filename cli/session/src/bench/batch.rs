//! The batched and single-precision rows of the robots generated with batches (Baxter and the
//! UR5), ns per state; the `_vs_soa` rows time the structure-of-arrays results against the
//! per-state ones, and the derivative batches (`*_derivatives_batch`) are timed against the
//! scalar function over the same states in alternating rounds. The other rows' baselines are
//! the scalar rows of the same run (`all`, `forward_dynamics`, `inverse_dynamics`, …).

use std::time::Duration;

use super::{Row, time_pair, time_per_call};

/// States per batch in the batched rows.
pub const BATCH: usize = 1024;

/// `BATCH` seeded states: angles and speeds within ±1.5, torques within ±15.
fn states<const N: usize>() -> [Vec<[f64; N]>; 3] {
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
    };
    let mut block = |scale: f64| -> Vec<[f64; N]> {
        (0..BATCH)
            .map(|_| std::array::from_fn(|_| scale * next()))
            .collect()
    };
    [block(1.0), block(1.0), block(10.0)]
}

fn row(name: &str, ns: f64, isa: Option<&'static str>) -> Row {
    Row {
        name: name.into(),
        generated_ns: ns,
        numeric_ns: f64::NAN,
        extra: Vec::new(),
        instruction_set: isa,
        ..Row::default()
    }
}

/// The rows of one batched robot module.
macro_rules! rows_of {
    ($m:ident, $budget:expr) => {{
        use symdyn_generated::$m as r;
        const N: usize = r::DOF;
        let budget: Duration = $budget;
        let [q, qd, tau] = states::<N>();
        let to32 = |x: &Vec<[f64; N]>| -> Vec<[f32; N]> {
            x.iter().map(|s| s.map(|v| v as f32)).collect()
        };
        let (q32, qd32, tau32) = (to32(&q), to32(&qd), to32(&tau));
        let mut all = vec![[0.0; r::DYNAMICS_LEN]; BATCH];
        let mut all32 = vec![[0.0f32; r::DYNAMICS_LEN]; BATCH];
        let mut v = vec![[0.0; N]; BATCH];
        let mut v32 = vec![[0.0f32; N]; BATCH];
        let mut m = vec![[0.0; r::MASS_MATRIX_LEN]; BATCH];
        let mut pose = vec![[0.0; r::TOOL_POSE_JACOBIAN_LEN]; BATCH];
        let mut yb = vec![[0.0; r::BASE_REGRESSOR_LEN]; BATCH];
        let isa = Some(symdyn_generated::batch::instruction_set().name());
        // A failed call (it cannot fail: the lengths agree) would show as NaN, not panic.
        let last = |done: Result<(), symdyn_generated::batch::BatchLengthError>, x: f64| {
            done.map_or(f64::NAN, |()| x)
        };
        let mut rows = soa_rows!(r, q, qd, q32, qd32, budget, isa);
        rows.extend(derivative_rows!(
            r, q, qd, tau, q32, qd32, tau32, budget, isa
        ));
        rows.extend([
            row(
                "all_batch",
                time_per_call(BATCH, budget, || {
                    last(r::dynamics_batch(&q, &qd, &mut all), all[BATCH - 1][3])
                }),
                isa,
            ),
            // The first 64 states: their 79 KB of results stay in L2 (1024 states' 1.3 MB
            // stream through it).
            row(
                "all_batch_64",
                time_per_call(64, budget, || {
                    last(
                        r::dynamics_batch(&q[..64], &qd[..64], &mut all[..64]),
                        all[63][3],
                    )
                }),
                isa,
            ),
            row(
                "all_f32",
                time_per_call(BATCH, budget, || {
                    // black_box: the whole result is computed, not just the entry summed.
                    q32.iter()
                        .zip(&qd32)
                        .map(|(a, b)| {
                            let all = std::hint::black_box(r::generic::dynamics_flat::<f32>(a, b));
                            f64::from(all[3])
                        })
                        .sum()
                }),
                None,
            ),
            row(
                "all_f32_batch",
                time_per_call(BATCH, budget, || {
                    let done = r::dynamics_batch_f32(&q32, &qd32, &mut all32);
                    last(done, f64::from(all32[BATCH - 1][3]))
                }),
                isa,
            ),
            row(
                "all_f32_batch_64",
                time_per_call(64, budget, || {
                    let done = r::dynamics_batch_f32(&q32[..64], &qd32[..64], &mut all32[..64]);
                    last(done, f64::from(all32[63][3]))
                }),
                isa,
            ),
            row(
                "forward_dynamics_batch",
                time_per_call(BATCH, budget, || {
                    last(
                        r::forward_dynamics_batch(&q, &qd, &tau, &mut v),
                        v[BATCH - 1][3],
                    )
                }),
                isa,
            ),
            row(
                "forward_dynamics_f32_batch",
                time_per_call(BATCH, budget, || {
                    let done = r::forward_dynamics_batch_f32(&q32, &qd32, &tau32, &mut v32);
                    last(done, f64::from(v32[BATCH - 1][3]))
                }),
                isa,
            ),
            row(
                "inverse_dynamics_batch",
                time_per_call(BATCH, budget, || {
                    last(
                        r::inverse_dynamics_batch(&q, &qd, &tau, &mut v),
                        v[BATCH - 1][3],
                    )
                }),
                isa,
            ),
            row(
                "bias_batch",
                time_per_call(BATCH, budget, || {
                    last(r::bias_batch(&q, &qd, &mut v), v[BATCH - 1][3])
                }),
                isa,
            ),
            row(
                "gravity_batch",
                time_per_call(BATCH, budget, || {
                    last(r::gravity_batch(&q, &mut v), v[BATCH - 1][3])
                }),
                isa,
            ),
            row(
                "mass_matrix_batch",
                time_per_call(BATCH, budget, || {
                    last(r::mass_matrix_batch(&q, &mut m), m[BATCH - 1][3])
                }),
                isa,
            ),
            row(
                "tool_pose_jacobian_batch",
                time_per_call(BATCH, budget, || {
                    last(
                        r::tool_pose_jacobian_batch(&q, &mut pose),
                        pose[BATCH - 1][3],
                    )
                }),
                isa,
            ),
            row(
                "base_regressor_batch",
                time_per_call(BATCH, budget, || {
                    last(
                        r::base_regressor_batch(&q, &qd, &tau, &mut yb),
                        yb[BATCH - 1][3],
                    )
                }),
                isa,
            ),
        ]);
        rows
    }};
}

/// The structure-of-arrays batches of M, C, G, M⁻¹ against the per-state ones, timed in
/// alternating rounds (`all_batch_vs_soa*`: `per_state_ns`, `soa_ns`, `ratio` = soa / per
/// state) at 1024 states (1.3 MB of results, a power-of-two stride between the result runs),
/// 1000 and 64 (in L2), and in f32.
macro_rules! soa_rows {
    ($r:ident, $q:expr, $qd:expr, $q32:expr, $qd32:expr, $budget:expr, $isa:expr) => {{
        use $r as r;
        let (q, qd, q32, qd32) = (&$q, &$qd, &$q32, &$qd32);
        let mut per_state = vec![[0.0; r::DYNAMICS_LEN]; BATCH];
        let mut soa = vec![0.0; r::DYNAMICS_LEN * BATCH];
        let mut per_state32 = vec![[0.0f32; r::DYNAMICS_LEN]; BATCH];
        let mut soa32 = vec![0.0f32; r::DYNAMICS_LEN * BATCH];
        let mut pairs = Vec::new();
        for (name, len) in [("", BATCH), ("_1000", 1000), ("_64", 64)] {
            let (a, b) = time_pair(
                len,
                $budget,
                || {
                    let done = r::dynamics_batch(&q[..len], &qd[..len], &mut per_state[..len]);
                    done.map_or(f64::NAN, |()| per_state[len - 1][3])
                },
                || {
                    let out = &mut soa[..len * r::DYNAMICS_LEN];
                    let done = r::dynamics_batch_soa(&q[..len], &qd[..len], out);
                    done.map_or(f64::NAN, |()| soa[4 * len - 1])
                },
            );
            pairs.push((format!("all_batch_vs_soa{name}"), a, b));
        }
        let (a, b) = time_pair(
            BATCH,
            $budget,
            || {
                let done = r::dynamics_batch_f32(q32, qd32, &mut per_state32);
                done.map_or(f64::NAN, |()| f64::from(per_state32[BATCH - 1][3]))
            },
            || {
                let done = r::dynamics_batch_soa_f32(q32, qd32, &mut soa32);
                done.map_or(f64::NAN, |()| f64::from(soa32[4 * BATCH - 1]))
            },
        );
        pairs.push(("all_batch_vs_soa_f32".to_string(), a, b));
        pairs
            .into_iter()
            .map(|(name, a, b)| Row {
                extra: vec![("per_state_ns", a), ("soa_ns", b), ("ratio", b / a)],
                ..row(&name, b, $isa)
            })
            .collect::<Vec<Row>>()
    }};
}

/// The derivative batches against the scalar functions over the same 1024 states, in
/// alternating rounds (`scalar_ns`, `batch_ns`, `ratio` = scalar / batch, the speed-up;
/// `lanes`: whether this build has their lane copies, the `batch-derivatives` feature), and
/// the f32 batch of the forward-dynamics derivatives on its own.
macro_rules! derivative_rows {
    ($r:ident, $q:expr, $qd:expr, $x:expr, $q32:expr, $qd32:expr, $x32:expr, $budget:expr, $isa:expr) => {{
        use $r as r;
        let (q, qd, x) = (&$q, &$qd, &$x);
        let mut id = vec![[0.0; r::INVERSE_DYNAMICS_DERIVATIVES_LEN]; BATCH];
        let mut fd = vec![[0.0; r::FORWARD_DYNAMICS_DERIVATIVES_LEN]; BATCH];
        let mut fd32 = vec![[0.0f32; r::FORWARD_DYNAMICS_DERIVATIVES_LEN]; BATCH];
        let inverse = time_pair(
            BATCH,
            $budget,
            || {
                let states = q.iter().zip(qd.iter()).zip(x.iter());
                states
                    .map(|((a, b), c)| {
                        std::hint::black_box(r::inverse_dynamics_derivatives_flat(a, b, c))[3]
                    })
                    .sum()
            },
            || {
                let done = r::inverse_dynamics_derivatives_batch(q, qd, x, &mut id);
                done.map_or(f64::NAN, |()| id[BATCH - 1][3])
            },
        );
        let forward = time_pair(
            BATCH,
            $budget,
            || {
                let states = q.iter().zip(qd.iter()).zip(x.iter());
                states
                    .map(|((a, b), c)| {
                        std::hint::black_box(r::forward_dynamics_derivatives(a, b, c)).dqdd_dq[0][3]
                    })
                    .sum()
            },
            || {
                let done = r::forward_dynamics_derivatives_batch(q, qd, x, &mut fd);
                done.map_or(f64::NAN, |()| fd[BATCH - 1][3])
            },
        );
        // `lanes` 0: a build without the `batch-derivatives` feature, whose batches run the
        // scalar code (a ratio near 1 is then the expected one).
        let lanes = f64::from(u8::from(symdyn_generated::BATCH_DERIVATIVE_LANES));
        let pair = |name: &str, (a, b): (f64, f64)| Row {
            extra: vec![
                ("scalar_ns", a),
                ("batch_ns", b),
                ("ratio", a / b),
                ("lanes", lanes),
            ],
            ..row(name, b, $isa)
        };
        let f32_ns = time_per_call(BATCH, $budget, || {
            let done = r::forward_dynamics_derivatives_batch_f32(&$q32, &$qd32, &$x32, &mut fd32);
            done.map_or(f64::NAN, |()| f64::from(fd32[BATCH - 1][3]))
        });
        vec![
            pair("inverse_dynamics_derivatives_batch", inverse),
            pair("forward_dynamics_derivatives_batch", forward),
            row("forward_dynamics_derivatives_f32_batch", f32_ns, $isa),
        ]
    }};
}

/// The batched rows of `robot` (a compiled-in robot's name), or none if it has no batches.
pub fn batch_rows(robot: &str, budget: Duration) -> Vec<Row> {
    match robot {
        "baxter_left" => rows_of!(baxter_left, budget),
        "ur5" => rows_of!(ur5, budget),
        _ => Vec::new(),
    }
}
