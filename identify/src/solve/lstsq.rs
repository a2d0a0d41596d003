//! The column-scaled least-squares solution from the R of `[A | τ]`, by a truncated SVD that
//! leaves the directions the data do not determine at the robot file's values.

use nalgebra::{DMatrix, DVector, SVD};

use crate::solve::IdentifyError;

/// A parameter counts as identified when the squared norm of its components along the
/// undetermined directions (unit right singular vectors, scaled coordinates) is below this:
/// its value then owes at most ~0.1 % (√1e-6) of its scaled magnitude to the nominal value.
const NULL_LEAK: f64 = 1e-6;

/// The solution and the figures derived from the SVD.
pub(crate) struct Solution {
    /// The unknowns.
    pub x: Vec<f64>,
    /// Standard deviations (`None`: not identified, or no residual degrees of freedom).
    pub std_dev: Vec<Option<f64>>,
    /// Whether each unknown is determined by the data.
    pub identified: Vec<bool>,
    /// Number of singular values kept.
    pub rank: usize,
    /// Condition number over all directions (`None` when rank-deficient).
    pub condition: Option<f64>,
    /// Condition number over the kept directions.
    pub condition_determined: Option<f64>,
    /// σ̂.
    pub sigma: Option<f64>,
    /// The right singular vector of the smallest kept singular value (scaled coordinates).
    pub least_excited: Vec<f64>,
}

/// Solves `min |A x − τ|` given the R (`(p+1) × (p+1)`) of `[A | τ]` over `m` rows, with the
/// columns of A scaled to unit norm, singular values below `rank_tolerance · s_max` treated
/// as zero, and the undetermined directions at `nominal`.
pub(crate) fn solve(
    r: &DMatrix<f64>,
    m: usize,
    nominal: &[f64],
    rank_tolerance: f64,
) -> Result<Solution, IdentifyError> {
    let p = nominal.len();
    // Column norms of A (= those of R). A column that is zero over the data keeps scale 1:
    // it stays zero, gets a zero singular value and is reported as not identified.
    let d: Vec<f64> = (0..p)
        .map(|j| r.view((0, j), (p, 1)).norm())
        .map(|n| if n > 0.0 { n } else { 1.0 })
        .collect();
    let mut rs = r.view((0, 0), (p, p)).into_owned();
    for (j, dj) in d.iter().enumerate() {
        rs.column_mut(j).unscale_mut(*dj);
    }
    let z = DVector::from_iterator(p, (0..p).map(|i| r[(i, p)]));
    let rho = r[(p, p)];

    let svd = SVD::try_new(rs.clone(), true, true, f64::EPSILON, 0)
        .ok_or(IdentifyError::SvdNotConverged)?;
    let (u, vt) = (svd.u.as_ref(), svd.v_t.as_ref());
    let (Some(u), Some(vt)) = (u, vt) else {
        return Err(IdentifyError::SvdNotConverged);
    };
    let s = &svd.singular_values;
    // nalgebra does not promise an order: sort the directions by decreasing singular value.
    let mut order: Vec<usize> = (0..p).collect();
    order.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    let s_max = order.first().map_or(0.0, |&i| s[i]);
    let kept: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&i| s_max > 0.0 && s[i] > rank_tolerance * s_max)
        .collect();
    let rank = kept.len();

    // y = D x; start from the nominal and add the determined directions' correction.
    let y0 = DVector::from_iterator(p, (0..p).map(|k| nominal[k] * d[k]));
    let w = &z - &rs * &y0;
    let mut y = y0.clone();
    for &i in &kept {
        let coef = u.column(i).dot(&w) / s[i];
        y += vt.row(i).transpose() * coef;
    }
    let fit = &z - &rs * &y;
    let residual2 = fit.norm_squared() + rho * rho;
    let sigma = (m > rank).then(|| (residual2 / (m - rank) as f64).sqrt());

    let identified: Vec<bool> = (0..p)
        .map(|k| {
            let leak: f64 = order[rank..].iter().map(|&i| vt[(i, k)].powi(2)).sum();
            leak < NULL_LEAK
        })
        .collect();
    let std_dev = (0..p)
        .map(|k| {
            let sg = sigma?;
            identified[k].then(|| {
                let var: f64 = kept.iter().map(|&i| (vt[(i, k)] / s[i]).powi(2)).sum();
                sg * var.sqrt() / d[k]
            })
        })
        .collect();
    let s_min_kept = kept.last().map(|&i| s[i]);
    Ok(Solution {
        x: (0..p).map(|k| y[k] / d[k]).collect(),
        std_dev,
        identified,
        rank,
        condition: (rank == p && p > 0).then(|| s_max / s_min_kept.unwrap_or(s_max)),
        condition_determined: s_min_kept.map(|sm| s_max / sm),
        sigma,
        least_excited: kept
            .last()
            .map(|&i| vt.row(i).iter().copied().collect())
            .unwrap_or_default(),
    })
}
