//! Streaming (tall-skinny) QR: the triangular factor R of a tall matrix, folded block by block
//! so that the stacked regressor of many samples is never formed.
//!
//! For `A = Q R`, `Aᵀ A = Rᵀ R`, and the R of `[R₁; A₂]` is the R of `[A₁; A₂]`: each fold
//! factors the previous R stacked over a block of new rows (Householder QR, nalgebra). The
//! columns of A and of R have the same norms, which is what the column scaling needs.

use nalgebra::DMatrix;

/// Rows of new data per fold, as a multiple of the column count: large enough that the
/// re-factored R (the top `cols` rows) is a small part of each fold's work.
const BLOCK_FACTOR: usize = 6;

/// The running R of the rows pushed so far.
pub(crate) struct Tsqr {
    cols: usize,
    /// `cols + cap` rows: the current R on top, then up to `cap` new rows.
    stack: DMatrix<f64>,
    filled: usize,
    cap: usize,
}

impl Tsqr {
    /// An empty accumulator for rows of `cols` numbers.
    pub fn new(cols: usize) -> Tsqr {
        let cap = (BLOCK_FACTOR * cols).max(64);
        Tsqr {
            cols,
            stack: DMatrix::zeros(cols + cap, cols),
            filled: 0,
            cap,
        }
    }

    /// Appends one row.
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.cols);
        let r = self.cols + self.filled;
        for (c, &x) in row.iter().enumerate() {
            self.stack[(r, c)] = x;
        }
        self.filled += 1;
        if self.filled == self.cap {
            self.fold();
        }
    }

    /// Appends the rows of another accumulator (its R).
    pub fn merge(&mut self, other: Tsqr) {
        let r = other.finish();
        for i in 0..self.cols {
            self.push(r.row(i).iter().copied().collect::<Vec<_>>().as_slice());
        }
    }

    /// Factors the stacked rows, leaving R (upper triangular, `cols × cols`) on top.
    fn fold(&mut self) {
        if self.filled == 0 {
            return;
        }
        let rows = self.cols + self.filled;
        let qr = self.stack.rows(0, rows).into_owned().qr();
        let r = qr.r();
        self.stack.fill(0.0);
        let k = r.nrows().min(self.cols);
        self.stack
            .view_mut((0, 0), (k, self.cols))
            .copy_from(&r.rows(0, k));
        self.filled = 0;
    }

    /// The R of all rows pushed (`cols × cols`, upper triangular, zero rows where fewer rows
    /// than columns were pushed).
    pub fn finish(mut self) -> DMatrix<f64> {
        self.fold();
        self.stack.rows(0, self.cols).into_owned()
    }
}
