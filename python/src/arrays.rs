//! Arrays for NumPy, as little-endian bytes and a dtype (`np.frombuffer(data, dtype)`), and
//! the per-trial columns of a table.

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList};

/// Float64 values as little-endian bytes.
pub fn f64_bytes<'py>(
    py: Python<'py>,
    values: impl IntoIterator<Item = f64>,
) -> Bound<'py, PyBytes> {
    let bytes: Vec<u8> = values.into_iter().flat_map(f64::to_le_bytes).collect();
    PyBytes::new(py, &bytes)
}

/// A table's columns in order, each `(name, dtype, data)`: `data` is bytes for the dtypes
/// `"<f8"`, `"<i8"` and `"?"`, and a list of `str` for `"str"`.
pub struct Columns<'py> {
    py: Python<'py>,
    list: Bound<'py, PyList>,
}

impl<'py> Columns<'py> {
    /// No columns yet.
    pub fn new(py: Python<'py>) -> Self {
        Self {
            py,
            list: PyList::empty(py),
        }
    }

    fn push(&self, name: &str, dtype: &str, data: Bound<'py, PyAny>) -> PyResult<()> {
        self.list.append((name, dtype, data))
    }

    /// A column of numbers (NaN where there is none).
    pub fn float(&self, name: &str, values: impl IntoIterator<Item = f64>) -> PyResult<()> {
        self.push(name, "<f8", f64_bytes(self.py, values).into_any())
    }

    /// A column of whole numbers.
    pub fn int(&self, name: &str, values: impl IntoIterator<Item = i64>) -> PyResult<()> {
        let bytes: Vec<u8> = values.into_iter().flat_map(i64::to_le_bytes).collect();
        self.push(name, "<i8", PyBytes::new(self.py, &bytes).into_any())
    }

    /// A column of booleans.
    pub fn bool(&self, name: &str, values: impl IntoIterator<Item = bool>) -> PyResult<()> {
        let bytes: Vec<u8> = values.into_iter().map(u8::from).collect();
        self.push(name, "?", PyBytes::new(self.py, &bytes).into_any())
    }

    /// A column of text.
    pub fn text(&self, name: &str, values: impl IntoIterator<Item = String>) -> PyResult<()> {
        let values: Vec<String> = values.into_iter().collect();
        self.push(name, "str", PyList::new(self.py, values)?.into_any())
    }

    /// The columns, for Python.
    pub fn into_list(self) -> Bound<'py, PyList> {
        self.list
    }
}
