//! Bindings of `racingline::tspn`: `solve_tspn`, `verify_tour`, `algorithm_name`.
//!
//! A solve runs on a Rust thread with the GIL released ([`crate::interrupt`]); on Ctrl-C the solver's stop
//! flag is set and the best tour so far is returned with status `"interrupted"`.

use crate::conversions::{guard, points_to_rows, regions_from_py, rows_to_points};
use crate::errors::CoreError;
use crate::interrupt::run_interruptible;
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use racingline::geometry::{Region, Shape};
use racingline::tspn::{self, Algorithm, SolveSettings, TspnResult};

/// Largest dimension of the regions (2 for planar instances, 3 otherwise).
fn instance_dim(regions: &[Shape]) -> usize {
    regions.iter().map(|r| r.dim()).max().unwrap_or(2)
}

/// Runs `solve_with_stop` on a Rust thread without the GIL. Returns the result and whether it was
/// interrupted by Ctrl-C.
fn solve_interruptible(
    py: Python<'_>,
    regions: &[Shape],
    settings: &SolveSettings,
) -> PyResult<(TspnResult, bool)> {
    let (r, interrupted) = run_interruptible(
        py,
        |stop, _: &dyn Fn(())| tspn::solve_with_stop(regions, settings, Some(stop)),
        |_, ()| Ok(()),
    )?;
    Ok((r.map_err(CoreError::from)?, interrupted))
}

/// Solves a TSPN instance; see `racingline._core.solve_tspn` in `_core.pyi`.
#[pyfunction]
#[pyo3(signature = (regions, algorithm = tspn::DEFAULT_ALGORITHM, eps = None, mu = None, seed = 0,
                    time_limit = None, random_pick = None, trial_eps = None, work = None))]
#[allow(clippy::too_many_arguments)]
fn solve_tspn<'py>(
    py: Python<'py>,
    regions: &Bound<'py, PyAny>,
    algorithm: &str,
    eps: Option<f64>,
    mu: Option<f64>,
    seed: u64,
    time_limit: Option<f64>,
    random_pick: Option<bool>,
    trial_eps: Option<f64>,
    work: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let algorithm: Algorithm = algorithm.parse().map_err(CoreError::from)?;
        let shapes = regions_from_py(regions)?;
        let settings = SolveSettings {
            algorithm,
            eps,
            mu,
            seed,
            time_limit,
            random_pick,
            trial_eps,
            work,
            ..SolveSettings::default()
        };
        let (r, interrupted) = solve_interruptible(py, &shapes, &settings)?;
        let dim = instance_dim(&shapes);
        let flat: Vec<f64> = points_to_rows(&r.points, dim)
            .into_iter()
            .flatten()
            .collect();
        let points = Array2::from_shape_vec((r.points.len(), dim), flat)
            .expect("rows of dim coordinates")
            .into_pyarray(py);
        let status = if interrupted {
            tspn::Termination::Interrupted.name()
        } else {
            r.status.name()
        };
        let counts = PyDict::new(py);
        counts.set_item("constrictions", r.counts.constrictions)?;
        counts.set_item("rba_sweeps", r.counts.rba_sweeps)?;
        counts.set_item("candidates", r.counts.candidates)?;
        counts.set_item("improvements", r.counts.improvements)?;
        let d = PyDict::new(py);
        d.set_item("order", r.order)?;
        d.set_item("points", points)?;
        d.set_item("length", r.length)?;
        d.set_item("seconds", r.seconds)?;
        d.set_item("status", status)?;
        d.set_item("counts", counts)?;
        d.set_item("algorithm", r.algorithm.to_string())?;
        d.set_item("dim", dim)?;
        Ok(d)
    })
}

/// The independent feasibility check: `None` when the tour is feasible, else the first violation.
#[pyfunction]
fn verify_tour(
    regions: &Bound<'_, PyAny>,
    order: Vec<usize>,
    points: Vec<Vec<f64>>,
    length: f64,
) -> PyResult<Option<String>> {
    guard(|| {
        let shapes = regions_from_py(regions)?;
        let pts = rows_to_points(&points)?;
        Ok(tspn::verify_tour(&shapes, &order, &pts, length).err())
    })
}

/// The canonical name of an algorithm (`"CIH+C3Opt"` → `"cih+c3opt"`); raises for an unknown name.
#[pyfunction]
fn algorithm_name(name: &str) -> PyResult<String> {
    guard(|| {
        Ok(name
            .parse::<Algorithm>()
            .map_err(CoreError::from)?
            .to_string())
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(solve_tspn, m)?)?;
    m.add_function(wrap_pyfunction!(verify_tour, m)?)?;
    m.add_function(wrap_pyfunction!(algorithm_name, m)?)?;
    m.add("ALGORITHM_NAMES", tspn::ALGORITHM_NAMES.to_vec())?;
    m.add("DEFAULT_ALGORITHM", tspn::DEFAULT_ALGORITHM)?;
    m.add("FEASIBILITY_RTOL", racingline::geometry::FEASIBILITY_RTOL)?;
    Ok(())
}
