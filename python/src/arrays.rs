//! Columns of fixed-size rows as 2-D numpy arrays.

use numpy::ndarray::Array2;
use numpy::{Element, IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

/// A (T, N) array of `rows`.
pub fn rows<'py, T: Element + Copy, const N: usize>(py: Python<'py>, rows: &[[T; N]]) -> Bound<'py, PyArray2<T>> {
    let flat: Vec<T> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), N), flat).expect("T × N values").into_pyarray(py)
}

/// A (T,) array.
pub fn column<'py, T: Element + Copy>(py: Python<'py>, values: &[T]) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_vec(py, values.to_vec())
}
