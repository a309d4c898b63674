//! [`F64Buffer`]: a `Vec<f64>` handed to Python without a copy, through the
//! buffer protocol (PEP 3118): `numpy.frombuffer(buf)` makes an array whose
//! memory is the vector's, kept alive by the array.
//!
//! Hand-written rather than through the `numpy` crate: that crate enables
//! `std` features of `num-complex` and `matrixmultiply`, which would rebuild
//! `nalgebra`, `faer` and every physics crate above them in a second variant
//! for the Python build.

#![allow(unsafe_code)]

use std::ffi::{c_int, c_void};

use pyo3::exceptions::PyBufferError;
use pyo3::ffi;
use pyo3::prelude::*;

/// Read-only, one-dimensional, C-contiguous `float64` data.
#[pyclass(frozen, module = "sinew._sinew")]
pub struct F64Buffer {
    data: Box<[f64]>,
    /// `[len]`: the shape the buffer reports (lives as long as the object).
    shape: [ffi::Py_ssize_t; 1],
    /// `[8]`: the stride the buffer reports.
    strides: [ffi::Py_ssize_t; 1],
}

impl F64Buffer {
    /// Takes ownership of `data`.
    pub fn new(data: Vec<f64>) -> Self {
        let data = data.into_boxed_slice();
        let n = data.len() as ffi::Py_ssize_t;
        F64Buffer { data, shape: [n], strides: [std::mem::size_of::<f64>() as ffi::Py_ssize_t] }
    }
}

#[pymethods]
impl F64Buffer {
    /// The buffer protocol: a read-only view of the data.
    ///
    /// # Safety
    /// Called by Python with a valid `view`. The data is never mutated or
    /// moved after construction (the class is frozen and the slice boxed),
    /// and `view.obj` holds a reference to the object, so the pointers stay
    /// valid for the life of the view.
    unsafe fn __getbuffer__(slf: Bound<'_, Self>, view: *mut ffi::Py_buffer, flags: c_int) -> PyResult<()> {
        if view.is_null() {
            return Err(PyBufferError::new_err("no view to fill"));
        }
        if (flags & ffi::PyBUF_WRITABLE) == ffi::PyBUF_WRITABLE {
            return Err(PyBufferError::new_err("sinew result arrays are read-only (copy one to modify it)"));
        }
        let me = slf.get();
        // SAFETY: `view` is valid (checked non-null; Python passes a Py_buffer to fill).
        unsafe {
            (*view).obj = slf.clone().into_any().into_ptr();
            (*view).buf = me.data.as_ptr() as *mut c_void;
            (*view).len = (me.data.len() * std::mem::size_of::<f64>()) as ffi::Py_ssize_t;
            (*view).readonly = 1;
            (*view).itemsize = std::mem::size_of::<f64>() as ffi::Py_ssize_t;
            (*view).format = if (flags & ffi::PyBUF_FORMAT) == ffi::PyBUF_FORMAT { c"d".as_ptr() as *mut _ } else { std::ptr::null_mut() };
            (*view).ndim = 1;
            (*view).shape = if (flags & ffi::PyBUF_ND) == ffi::PyBUF_ND { me.shape.as_ptr() as *mut _ } else { std::ptr::null_mut() };
            (*view).strides =
                if (flags & ffi::PyBUF_STRIDES) == ffi::PyBUF_STRIDES { me.strides.as_ptr() as *mut _ } else { std::ptr::null_mut() };
            (*view).suboffsets = std::ptr::null_mut();
            (*view).internal = std::ptr::null_mut();
        }
        Ok(())
    }

    /// Number of values.
    fn __len__(&self) -> usize {
        self.data.len()
    }
}
