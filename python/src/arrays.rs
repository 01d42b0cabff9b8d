//! All numpy conversion: series to arrays, and a link's state along `u` as a dict of arrays.

use gmsm_mechanism::link::{DE, DPSI, E, H, LinkProps, NU, PSI, X, Y};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A series as a 1-D float array.
pub(crate) fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// States along a link at `us` as `{"u", "x", "y", "psi", "psi_prime", "h", "nu", "moment"}`
/// (and `"e"`, `"e_prime"` for a stretching link).
pub(crate) fn profile_dict<'py>(
    py: Python<'py>,
    props: &LinkProps,
    us: Vec<f64>,
    states: &[Vec<f64>],
) -> PyResult<Bound<'py, PyDict>> {
    let col = |c: usize| states.iter().map(|q| q[c]).collect::<Vec<f64>>();
    let d = PyDict::new(py);
    d.set_item("u", array(py, us.clone()))?;
    for (name, c) in [("x", X), ("y", Y), ("psi", PSI), ("h", H), ("nu", NU)] {
        d.set_item(name, array(py, col(c)))?;
    }
    // A rigid link's slot holds its moment; it does not bend. A curved link's holds the elastic
    // part of its curvature: dψ/du adds the natural L κ₀(u).
    let psi_prime = if props.rigid {
        vec![0.0; states.len()]
    } else {
        states.iter().zip(&us).map(|(q, &u)| q[DPSI] + props.length * props.curvature.at(u)).collect()
    };
    d.set_item("psi_prime", array(py, psi_prime))?;
    let m: Vec<f64> = states.iter().map(|q| props.moment_factor() * q[DPSI]).collect();
    d.set_item("moment", array(py, m))?;
    if props.stretch {
        d.set_item("e", array(py, col(E)))?;
        d.set_item("e_prime", array(py, col(DE)))?;
    }
    Ok(d)
}
