//! Studies for Python (`bicycle_kane.study`): the spec built by the command line's own parsers, and
//! any range of its rows computed where they are asked for (a Dask worker, or here).

use crate::convert::assignments;
use crate::error::{detached, sentence};
use bicycle::study::{self, Study, StudySpec, Value};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// A study's spec as JSON, from the command line's options (`bicycle study`): `vary` as
/// `NAME=START:STOP:COUNT`, `sample` as `NAME=normal:MEAN:STD`, `sets` a list or `builtin-pairs`,
/// `results` as `--results`.
#[pyfunction]
#[pyo3(signature = (model, params, set, vary, samples, seed, sample, sets, results, max_speed))]
#[allow(clippy::too_many_arguments)]
pub fn study_spec(
    model: String,
    params: String,
    set: Option<&Bound<'_, PyAny>>,
    vary: Vec<String>,
    samples: Option<usize>,
    seed: u64,
    sample: Vec<String>,
    sets: Option<String>,
    results: String,
    max_speed: f64,
) -> PyResult<String> {
    let set = assignments(set, "set")?;
    let spec = (|| -> Result<StudySpec, bicycle::BicycleError> {
        let design = study::design_from(&vary, samples.map(|n| (n, seed)), &sample, sets.as_deref())?;
        Ok(StudySpec { model, params, set, design, results: study::parse_results(&results)?, max_speed })
    })()
    .map_err(|e| crate::error::bad(sentence(e)))?;
    Ok(serde_json::to_string(&spec).expect("a spec serialises"))
}

/// The study's number of rows and its columns.
#[pyfunction]
pub fn study_shape(py: Python<'_>, spec: String) -> PyResult<(usize, Vec<String>)> {
    detached(py, move || {
        let study = open(&spec)?;
        Ok((study.len(), study.columns().to_vec()))
    })
}

/// Rows `start..stop` of the study as columns, by name: `row` an int64 array, `set` and `error`
/// lists of `str` (`None` where a row has no error), every other column a float64 array (NaN where
/// a result is missing). On one thread (`parallel=False`, for a Dask task: the cluster spreads the
/// tasks) or all cores. Arrays, not lists of cells: they cross between processes as buffers.
#[pyfunction]
#[pyo3(signature = (spec, start, stop, parallel = true))]
pub fn study_rows<'py>(
    py: Python<'py>,
    spec: String,
    start: usize,
    stop: usize,
    parallel: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (columns, rows) = detached(py, move || {
        let study = open(&spec)?;
        let stop = stop.min(study.len());
        let start = start.min(stop);
        let rows = if parallel {
            study.rows(start..stop, &bicycle::progress::Silent)
        } else {
            (start..stop).map(|i| study.row(i)).collect()
        };
        Ok((study.columns().to_vec(), rows))
    })?;
    let out = PyDict::new(py);
    for (k, name) in columns.iter().enumerate() {
        let cells = rows.iter().map(|r| &r[k]);
        match name.as_str() {
            "row" => {
                let index: Vec<i64> =
                    cells.map(|v| if let Value::Number(x) = v { *x as i64 } else { -1 }).collect();
                out.set_item(name, PyArray1::from_vec(py, index))?;
            }
            "set" | "error" => {
                let text = PyList::empty(py);
                for v in cells {
                    match v {
                        Value::Text(t) => text.append(t)?,
                        _ => text.append(py.None())?,
                    }
                }
                out.set_item(name, text)?;
            }
            _ => {
                let numbers: Vec<f64> =
                    cells.map(|v| if let Value::Number(x) = v { *x } else { f64::NAN }).collect();
                out.set_item(name, PyArray1::from_vec(py, numbers))?;
            }
        }
    }
    Ok(out)
}

/// The study of a spec, or the sentence saying why not.
fn open(spec: &str) -> Result<Study, String> {
    let spec: StudySpec = serde_json::from_str(spec).map_err(|e| format!("not a study spec: {e}"))?;
    Study::new(spec).map_err(sentence)
}
