//! Talus from Python: the extension module `talus._talus`, wrapped by the Python package
//! `talus` (`python/talus/__init__.py`). It adds no physics and no validation of its own: a
//! scene is read, validated, built and run by the host crate exactly as `talus run` does it
//! ([`talus_host::scene::Scene::build`], [`talus_host::simulate::simulate`]), and the results are
//! handed to Python as NumPy arrays and the summary as a dict.
//!
//! Errors keep the command line's classes: a bad scene (exit status 2 there) raises
//! `talus.InputError` (a `ValueError`) with the same one line naming the key, the value and the
//! valid range; a run with no solution (status 3) raises `talus.NoSolution` (a `RuntimeError`);
//! an I/O failure raises `OSError`.
//!
//! Sweeps (`talus.sweep`) use four entry points, so that the members and the reduction are the
//! host's ([`talus_host::sweep`]) and Python only schedules: `sweep_members` lists a plan's
//! members, `sweep_run_member` runs one (a pure function of its scene text and base directory,
//! safe to retry; what a Dask task calls), `sweep_failed_outcome` records a task that could not
//! run, and `SweepReducer` takes the outcomes in any order and writes the files `talus sweep`
//! writes.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::Path;
use talus_host::failure::Failure;
use talus_host::io::raster::Raster;
use talus_host::scene::{Scene, cases};
use talus_host::simulate::outputs::{peak_rasters, summary};
use talus_host::simulate::{Options, simulate};
use talus_host::sweep::plan::Plan;
use talus_host::sweep::reduce::Reducer;

create_exception!(
    _talus,
    InputError,
    PyValueError,
    "A bad scene: the message names the key, the value as written and the valid range."
);
create_exception!(
    _talus,
    NoSolution,
    PyRuntimeError,
    "A valid scene whose run has no solution (a step budget spent, a non-finite state)."
);

/// The Python exception of a failure, by the command line's exit status.
fn raise(f: Failure) -> PyErr {
    match f.code {
        2 => InputError::new_err(f.message),
        3 => NoSolution::new_err(f.message),
        _ => PyOSError::new_err(f.message),
    }
}

/// A raster as a (rows, columns) array with the north row first, as GDAL and rasterio read a
/// north-up raster; NaN where there is no data (wall cells, never reached).
fn array<'py>(py: Python<'py>, r: &Raster) -> PyResult<Bound<'py, PyAny>> {
    let mut data = Vec::with_capacity(r.data.len());
    for row in (0..r.nrows).rev() {
        data.extend_from_slice(&r.data[row * r.ncols..(row + 1) * r.ncols]);
    }
    Ok(PyArray1::from_vec(py, data)
        .reshape([r.nrows, r.ncols])?
        .into_any())
}

/// Runs a scene given as TOML (`format = "toml"`) or JSON (`"json"`, a dict serialised by the
/// wrapper) text, relative paths against `base`; returns a dict of the summary (as JSON text),
/// the fields (arrays, north row first) and the grid's geotransform.
#[pyfunction]
#[pyo3(signature = (text, format, base, threads = None))]
fn run<'py>(
    py: Python<'py>,
    text: &str,
    format: &str,
    base: &str,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let scene = match format {
        "toml" => Scene::from_toml(text, "scene"),
        "json" => {
            serde_json::from_str::<Scene>(text).map_err(|e| Failure::input(format!("scene: {e}")))
        }
        other => Err(Failure::input(format!(
            "invalid format: {other:?} (valid: \"toml\" or \"json\")"
        ))),
    }
    .map_err(raise)?;
    let base = Path::new(base).to_path_buf();
    let (built, result) = py
        .detach(move || -> Result<_, Failure> {
            let mut built = scene.build(&base)?;
            let opts = Options {
                threads,
                progress: false,
            };
            let r = simulate(&mut built, &opts)?;
            Ok((built, r))
        })
        .map_err(raise)?;
    let summary = serde_json::to_string(&summary(&built, &result).map_err(raise)?)
        .map_err(|e| PyOSError::new_err(format!("cannot render the summary: {e}")))?;
    let out = PyDict::new(py);
    out.set_item("summary_json", summary)?;
    let [depth, speed, pressure, basal, arrival] = peak_rasters(&built, &result);
    let final_depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
    let fields = PyDict::new(py);
    fields.set_item("peak_depth", array(py, &depth)?)?;
    fields.set_item("peak_speed", array(py, &speed)?)?;
    fields.set_item("peak_pressure", array(py, &pressure)?)?;
    fields.set_item("peak_basal_pressure", array(py, &basal)?)?;
    fields.set_item("arrival_time", array(py, &arrival)?)?;
    fields.set_item("final_depth", array(py, &built.depth_raster(&final_depth))?)?;
    fields.set_item("bed", array(py, &built.field_raster(built.grid.bed()))?)?;
    out.set_item("fields", fields)?;
    let g = &built.georef;
    let (nx, ny) = built.grid.size();
    // GDAL's geotransform of a north-up grid: x0, dx, 0, y_top, 0, −dy.
    out.set_item(
        "transform",
        (
            g.xll,
            g.cellsize,
            0.0,
            g.yll + ny as f64 * built.dy,
            0.0,
            -built.dy,
        ),
    )?;
    out.set_item("shape", (ny, nx))?;
    Ok(out)
}

/// The canonical scenes: (name, description) pairs.
#[pyfunction]
fn case_names() -> Vec<(&'static str, &'static str)> {
    cases::CASES
        .iter()
        .map(|c| (c.name, c.description))
        .collect()
}

/// A canonical scene as commented TOML.
#[pyfunction]
fn case(name: &str) -> PyResult<&'static str> {
    cases::case(name).map(|c| c.toml).ok_or_else(|| {
        let names: Vec<&str> = cases::CASES.iter().map(|c| c.name).collect();
        InputError::new_err(format!(
            "invalid case: {name} (valid: {})",
            names.join(", ")
        ))
    })
}

/// The members of the sweep plan at `plan`: (id, scene text, base directory) of each, in id
/// order. A bad plan raises `InputError`.
#[pyfunction]
fn sweep_members(plan: &str) -> PyResult<Vec<(String, String, String)>> {
    let plan = Plan::read(Path::new(plan)).map_err(raise)?;
    let base = plan.base_dir.display().to_string();
    Ok(plan
        .members
        .into_iter()
        .map(|m| (m.id, m.text, base.clone()))
        .collect())
}

/// Runs one member (its scene text, relative paths against `base`) on one thread, without the
/// GIL; returns its outcome as bytes for `SweepReducer.add`. A member that fails is an outcome
/// too (its message), not an exception.
#[pyfunction]
fn sweep_run_member<'py>(py: Python<'py>, text: &str, base: &str) -> PyResult<Bound<'py, PyBytes>> {
    let (text, base) = (text.to_string(), Path::new(base).to_path_buf());
    let bytes = py
        .detach(move || talus_host::sweep::encode(&talus_host::sweep::run_member(&text, &base)))
        .map_err(raise)?;
    Ok(PyBytes::new(py, &bytes))
}

/// The outcome of a member that could not be run (its task failed): `message` in members.csv.
#[pyfunction]
fn sweep_failed_outcome<'py>(py: Python<'py>, message: &str) -> PyResult<Bound<'py, PyBytes>> {
    let bytes = talus_host::sweep::encode(&Err(message.replace('\n', " "))).map_err(raise)?;
    Ok(PyBytes::new(py, &bytes))
}

/// The reduction of a sweep: made from the plan's path, fed each member's outcome in any order
/// (`add(id, outcome)`; a second outcome of a member is ignored), finished by writing the files
/// into a directory (`finish(out_dir)`).
#[pyclass]
struct SweepReducer {
    inner: Reducer,
}

#[pymethods]
impl SweepReducer {
    #[new]
    fn new(plan: &str) -> PyResult<Self> {
        let plan = Plan::read(Path::new(plan)).map_err(raise)?;
        Ok(SweepReducer {
            inner: Reducer::new(plan).map_err(raise)?,
        })
    }

    /// Takes in the outcome (bytes of `sweep_run_member`) of the member `id`.
    fn add(&mut self, id: &str, outcome: &[u8]) -> PyResult<()> {
        let outcome = talus_host::sweep::decode(outcome).map_err(raise)?;
        self.inner.add(id, outcome).map_err(raise)
    }

    /// Whether the member `id` is in.
    fn has(&self, id: &str) -> bool {
        self.inner.has(id)
    }

    /// Writes the files into `out_dir`; returns a dict: members, failed, files.
    fn finish<'py>(&self, py: Python<'py>, out_dir: &str) -> PyResult<Bound<'py, PyDict>> {
        let f = self.inner.finish(Path::new(out_dir)).map_err(raise)?;
        let out = PyDict::new(py);
        out.set_item("members", f.members)?;
        out.set_item("failed", f.failed)?;
        out.set_item("files", f.files)?;
        Ok(out)
    }
}

/// The module `talus._talus`.
#[pymodule]
fn _talus(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(case, m)?)?;
    m.add_function(wrap_pyfunction!(case_names, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_members, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_run_member, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_failed_outcome, m)?)?;
    m.add_class::<SweepReducer>()?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("NoSolution", m.py().get_type::<NoSolution>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
