//! The two passes over the data, in parallel over chunks of samples: the streaming QR of the
//! stacked system (training data), and the torque residuals of the fit (both data sets).

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::BaseRegressor;
use crate::data::Sample;
use crate::report::Residuals;
use crate::solve::layout::Layout;
use crate::solve::tsqr::Tsqr;
use crate::solve::{DataSet, IdentifyError};

/// Samples per progress tick and per unit of parallel work.
const CHUNK: usize = 64;

/// Runs `work(offset, chunk, tick)` on up to `available_parallelism` contiguous chunks of
/// `samples`, the first on the calling thread (which reports progress), and returns the
/// results in chunk order. `tick(k)` records k more samples done.
pub(crate) fn parallel<T: Send>(
    samples: &[Sample],
    done: &AtomicUsize,
    progress: &mut dyn FnMut(usize),
    work: impl Fn(usize, &[Sample], &mut dyn FnMut(usize)) -> Result<T, IdentifyError> + Sync,
) -> Result<Vec<T>, IdentifyError> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .min(samples.len().div_ceil(4 * CHUNK))
        .max(1);
    let per = samples.len().div_ceil(threads).max(1);
    let chunks: Vec<(usize, &[Sample])> = samples
        .chunks(per)
        .enumerate()
        .map(|(i, c)| (i * per, c))
        .collect();
    let work = &work;
    std::thread::scope(|scope| {
        let handles: Vec<_> = chunks[1..]
            .iter()
            .map(|&(offset, chunk)| {
                scope.spawn(move || {
                    work(offset, chunk, &mut |k| {
                        done.fetch_add(k, Ordering::Relaxed);
                    })
                })
            })
            .collect();
        let (offset, chunk) = chunks[0];
        let first = work(offset, chunk, &mut |k| {
            let total = done.fetch_add(k, Ordering::Relaxed) + k;
            progress(total);
        });
        let mut out = vec![first];
        for h in handles {
            out.push(h.join().expect("identification worker panicked"));
        }
        progress(done.load(Ordering::Relaxed));
        out.into_iter().collect()
    })
}

/// The streaming QR of the rows of `chunk`.
pub(crate) fn accumulate(
    robot: &dyn BaseRegressor,
    layout: &Layout,
    offset: usize,
    chunk: &[Sample],
    tick: &mut dyn FnMut(usize),
) -> Result<Tsqr, IdentifyError> {
    let w = layout.unknowns() + 1;
    let mut acc = Tsqr::new(w);
    let mut yb = vec![0.0; layout.n * layout.b];
    let mut rows = vec![0.0; layout.n * w];
    for (i, s) in chunk.iter().enumerate() {
        if !layout.fill(robot, s, &mut yb, &mut rows) {
            return Err(IdentifyError::RegressorNotFinite {
                set: DataSet::Train,
                index: offset + i,
            });
        }
        for row in rows.chunks_exact(w) {
            acc.push(row);
        }
        if (i + 1) % CHUNK == 0 {
            tick(CHUNK);
        }
    }
    tick(chunk.len() % CHUNK);
    Ok(acc)
}

/// Per-joint RMS of `τ − A x` over `samples`.
pub(crate) fn residuals(
    robot: &dyn BaseRegressor,
    layout: &Layout,
    samples: &[Sample],
    x: &[f64],
    set: DataSet,
    done: &AtomicUsize,
    progress: &mut dyn FnMut(usize),
) -> Result<Residuals, IdentifyError> {
    let n = layout.n;
    let w = layout.unknowns() + 1;
    let sums = parallel(samples, done, progress, |offset, chunk, tick| {
        let mut yb = vec![0.0; n * layout.b];
        let mut rows = vec![0.0; n * w];
        let mut sum = vec![0.0; n];
        for (i, s) in chunk.iter().enumerate() {
            if !layout.fill(robot, s, &mut yb, &mut rows) {
                return Err(IdentifyError::RegressorNotFinite {
                    set,
                    index: offset + i,
                });
            }
            for (j, row) in rows.chunks_exact(w).enumerate() {
                let pred: f64 = row[..w - 1].iter().zip(x).map(|(a, b)| a * b).sum();
                sum[j] += (row[w - 1] - pred).powi(2);
            }
            if (i + 1) % CHUNK == 0 {
                tick(CHUNK);
            }
        }
        tick(chunk.len() % CHUNK);
        Ok(sum)
    })?;
    let mut per_joint = vec![0.0; n];
    for s in &sums {
        for (a, b) in per_joint.iter_mut().zip(s) {
            *a += b;
        }
    }
    let total: f64 = per_joint.iter().sum();
    let count = samples.len() as f64;
    let rms = (total / (count * n as f64)).sqrt();
    if !rms.is_finite() {
        return Err(IdentifyError::NotFinite);
    }
    Ok(Residuals {
        rms,
        per_joint: per_joint.iter().map(|s| (s / count).sqrt()).collect(),
    })
}
