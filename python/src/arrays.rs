//! numpy in, numpy out: reading an argument as float64 joint vectors (one state or a batch),
//! checking its shape and values, and building the result arrays.

use numpy::ndarray::{ArrayD, IxDyn};
use std::borrow::Cow;

use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{DTypeError, NonFiniteError, ShapeError, SymdynError};

/// One argument, opened: the float64 array (borrowed read-only, so numpy's buffer stays
/// valid) and its number of states.
pub struct Input<'py> {
    /// The argument's name.
    pub name: &'static str,
    array: PyReadonlyArrayDyn<'py, f64>,
    /// States in a batch `(k, n)`, `None` for one state `(n,)`.
    pub batch: Option<usize>,
    /// The shape given.
    pub shape: Vec<usize>,
}

/// One argument's values, state after state: numpy's own buffer when it is C-contiguous
/// (no copy), else a row-major copy; `Send`, so the GIL can be released while it is read.
pub struct Arg<'a> {
    /// The values, row-major.
    pub values: Cow<'a, [f64]>,
}

/// `obj` as float64: a float64 array as it is, an integer or unsigned array or a (nested) list
/// of numbers converted; anything else is a `DTypeError`.
fn as_float64<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let np = obj.py().import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .map_err(|e| DTypeError::new_err(format!("`{name}`: not an array of numbers ({e})")))?;
    let dtype = arr.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        return Err(DTypeError::new_err(format!(
            "`{name}`: expected real numbers (float64), found dtype {}",
            dtype.str()?
        )));
    }
    let converted = arr.call_method1("astype", ("float64",))?;
    Ok(converted.cast_into::<PyArrayDyn<f64>>()?)
}

/// Opens `obj` as the argument `name` of an `n`-joint robot: shape `(n,)` or `(k, n)`.
pub fn open<'py>(obj: &Bound<'py, PyAny>, name: &'static str, n: usize) -> PyResult<Input<'py>> {
    let array = as_float64(obj, name)?;
    let ro = array
        .try_readonly()
        .map_err(|e| SymdynError::new_err(format!("`{name}`: {e}")))?;
    let shape = ro.shape().to_vec();
    let batch = match shape.as_slice() {
        [m] if *m == n => None,
        [k, m] if *m == n => Some(*k),
        _ => {
            return Err(ShapeError::new_err(format!(
                "`{name}` has shape {}, the robot needs ({n},) or (k, {n})",
                shape_text(&shape)
            )));
        }
    };
    Ok(Input {
        name,
        array: ro,
        batch,
        shape,
    })
}

impl Input<'_> {
    /// The values, every one checked finite (the messages of `symdyn eval`'s states, with the
    /// index in the array).
    pub fn values(&self, n: usize) -> PyResult<Arg<'_>> {
        // `as_slice` also accepts Fortran order (memory order, not row-major): only C order is
        // used as it lies; anything else is copied element by element in logical order.
        let values: Cow<'_, [f64]> = match self.array.as_slice() {
            Ok(s) if self.array.is_c_contiguous() => Cow::Borrowed(s),
            _ => Cow::Owned(self.array.as_array().iter().copied().collect()),
        };
        if let Some(at) = values.iter().position(|x| !x.is_finite()) {
            let index = match self.batch {
                Some(_) => format!("[{}][{}]", at / n, at % n),
                None => format!("[{at}]"),
            };
            return Err(NonFiniteError::new_err(format!(
                "{}{index}: expected a finite number, found {}",
                self.name, values[at]
            )));
        }
        Ok(Arg { values })
    }
}

/// Checks that all arguments are one state each, or batches of the same length; returns the
/// batch length.
pub fn common_batch(args: &[Input]) -> PyResult<Option<usize>> {
    let first = &args[0];
    for a in &args[1..] {
        if a.batch != first.batch {
            return Err(ShapeError::new_err(match (first.batch, a.batch) {
                (Some(k), Some(found)) => format!(
                    "batch argument `{}` has {found} states, expected {k}",
                    a.name
                ),
                _ => format!(
                    "`{}` has shape {} but `{}` has shape {}: give every argument one state \
                     or the same number of states",
                    a.name,
                    shape_text(&a.shape),
                    first.name,
                    shape_text(&first.shape)
                ),
            }));
        }
    }
    Ok(first.batch)
}

/// `(7,)`, `(3, 7)`: a shape as numpy prints it.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A result array of shape `(k, *shape)` (a batch) or `shape`, taking ownership of `values`.
pub fn to_numpy<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    batch: Option<usize>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let dims: Vec<usize> = batch.into_iter().chain(shape.iter().copied()).collect();
    let a = ArrayD::from_shape_vec(IxDyn(&dims), values)
        .map_err(|e| SymdynError::new_err(format!("result shape: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}
