//! Python values to the library's and back: parameter sets from names, files and dicts (Moore form or
//! BicycleParameters' benchmark form), `name = value` lists, numbers, and numpy arrays.

use std::borrow::Cow;

use bicycle::params::{
    benchmark_to_moore, parse_benchmark_text, ParamError, ParamSpec, ParameterSet, BENCHMARK_NAMES,
    CONVERSION,
};
use bicycle::system::load_spec;
use kane_runtime::{DMatrix, ModelInfo, Var};
use numpy::ndarray::{Array2, ArrayD, IxDyn};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayLikeDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyMapping, PyString, PyTuple};

use crate::error::{bad, sentence, Outcome};

/// The parts of `params`: a string or path, a dict (Moore or benchmark form), an object with a
/// `parameters` dict (BicycleParameters' `Meijaard2007ParameterSet`), or a list or tuple of these
/// (combined in order, a later part winning, as `+` does).
pub(crate) fn parameter_parts(params: &Bound<'_, PyAny>) -> PyResult<Vec<ParamSpec>> {
    if let Ok(list) = params.cast::<PyList>() {
        return list.iter().map(|p| one_part(&p)).collect();
    }
    if let Ok(tuple) = params.cast::<PyTuple>() {
        return tuple.iter().map(|p| one_part(&p)).collect();
    }
    Ok(vec![one_part(params)?])
}

fn one_part(params: &Bound<'_, PyAny>) -> PyResult<ParamSpec> {
    if let Ok(s) = params.cast::<PyString>() {
        return Ok(ParamSpec::parse(&s.to_cow()?));
    }
    if let Ok(mapping) = params.cast::<PyMapping>() {
        return Ok(ParamSpec::Set(set_from_mapping(mapping)?));
    }
    if let Ok(path) = params.extract::<std::path::PathBuf>() {
        return Ok(ParamSpec::parse(&path.to_string_lossy()));
    }
    // BicycleParameters objects: a `Meijaard2007ParameterSet` has its dict in `parameters`, a
    // `Bicycle` its benchmark dict in `parameters["Benchmark"]`.
    if let Ok(inner) = params.getattr("parameters") {
        if let Ok(mapping) = inner.cast::<PyMapping>() {
            if let Ok(benchmark) = mapping.get_item("Benchmark") {
                if let Ok(benchmark) = benchmark.cast::<PyMapping>() {
                    return Ok(ParamSpec::Set(set_from_mapping(benchmark)?));
                }
            }
            return Ok(ParamSpec::Set(set_from_mapping(mapping)?));
        }
    }
    let kind = params.get_type().name()?.to_string();
    Err(PyTypeError::new_err(format!(
        "params must be a parameter set's name or file, a dict of parameters (Moore or benchmark form), \
         or a list of these, not {kind}"
    )))
}

/// The benchmark names that Moore form never uses: a dict with any of them is in benchmark form.
fn is_benchmark_name(name: &str) -> bool {
    name != "g" && name != "lam" && BENCHMARK_NAMES.contains(&name)
}

/// The origin named in errors about a benchmark dict.
const BENCHMARK_DICT: &str = "the benchmark parameter dict";

/// A set from a dict: BicycleParameters' benchmark form (`w, c, lam, g, rR, mR, IRxx, ...`, values
/// floats or `uncertainties` numbers, a speed `v` ignored, keys with a `.` passed on as component
/// parameters) converted to Moore form, or Moore form itself (`rf, rr, ...`, `lean.k9`).
fn set_from_mapping(mapping: &Bound<'_, PyMapping>) -> PyResult<ParameterSet> {
    let mut pairs = Vec::new();
    for item in mapping.items()?.iter() {
        let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
        let key: String = key.extract().map_err(|_| {
            PyTypeError::new_err(format!("a parameter dict's keys are names (strings), not {key}"))
        })?;
        let value = number(&value, &key)?;
        pairs.push((key, value));
    }
    if !pairs.iter().any(|(k, _)| is_benchmark_name(k)) {
        let mut set = ParameterSet::new("dict", "a Python dict of parameters in Moore form");
        for (k, v) in &pairs {
            set.set(k, *v);
        }
        return Ok(set);
    }
    // BicycleParameters' Meijaard2007ParameterSet carries the speed `v`; here speed is an argument.
    let (component, benchmark): (Vec<_>, Vec<_>) =
        pairs.into_iter().filter(|(k, _)| k != "v").partition(|(k, _)| k.contains('.'));
    let text: String = benchmark.iter().map(|(k, v)| format!("{k} = {v:?}\n")).collect();
    let bicycle = parse_benchmark_text(&text, BENCHMARK_DICT).map_err(|e| match e {
        ParamError::AtLine { problem, .. } | ParamError::InFile { problem, .. } => {
            bad(format!("{BENCHMARK_DICT}: {problem}"))
        }
        other => bad(other),
    })?;
    let mut set = benchmark_to_moore(&bicycle);
    set.name = "benchmark-dict".to_string();
    set.source = format!("a BicycleParameters benchmark dict from Python; {CONVERSION}");
    for (k, v) in &component {
        set.set(k, *v);
    }
    Ok(set)
}

/// A finite number from a float, an int, a numpy scalar or an `uncertainties` number (its nominal
/// value), named `name` in errors.
pub(crate) fn number(value: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    let x = match value.extract::<f64>() {
        Ok(x) => x,
        Err(_) => match value.getattr("nominal_value").and_then(|n| n.extract::<f64>()) {
            Ok(x) => x,
            Err(_) => {
                let shown = value.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
                return Err(bad(format!("the value of `{name}` is not a number: {shown}")));
            }
        },
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(format!("the value of `{name}` is not finite")))
    }
}

/// The set the parts make for `model` (any model's bicycle when `None`): one part as loaded, several
/// combined in order, as `--params` combines the parts of `a+b`, named after their sets.
pub(crate) fn load_set(parts: &[ParamSpec], model: Option<&ModelInfo>) -> Outcome<ParameterSet> {
    if parts.is_empty() {
        return Err("params is an empty list: give at least one parameter set".to_string());
    }
    let sets: Vec<ParameterSet> =
        parts.iter().map(|part| load_spec(part, model).map_err(sentence)).collect::<Outcome<_>>()?;
    let name = sets.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join("+");
    Ok(ParameterSet::combine(&name, &sets))
}

/// `name = value` pairs from a dict (`{"k9": 128}`) or the command line's text (`"k9=128,c9=50"`);
/// `what` names the argument in errors. `None` is no pairs.
pub(crate) fn assignments(values: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Vec<(String, f64)>> {
    let Some(values) = values else { return Ok(Vec::new()) };
    if values.is_none() {
        return Ok(Vec::new());
    }
    if let Ok(text) = values.cast::<PyString>() {
        return bicycle::parse_assignments(&text.to_cow()?).map_err(bad);
    }
    let mapping = values.cast::<PyMapping>().map_err(|_| {
        PyTypeError::new_err(format!("{what} must be a dict of name: value (or text `a=1,b=2`)"))
    })?;
    let mut pairs = Vec::new();
    for item in mapping.items()?.iter() {
        let (key, value): (String, Bound<'_, PyAny>) = item.extract()?;
        let x = number(&value, &key)?;
        pairs.push((key, x));
    }
    Ok(pairs)
}

/// Values of a scalar or a 1-D array-like, and whether it was a scalar.
pub(crate) fn values(values: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<f64>, bool)> {
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = values
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{what} must be a number or a 1-D array of numbers")))?;
    let view = array.as_array();
    match view.ndim() {
        0 => Ok((view.iter().copied().collect(), true)),
        1 => Ok((view.iter().copied().collect(), false)),
        n => Err(bad(format!("{what} must be a number or a 1-D array of numbers, not a {n}-D array"))),
    }
}

/// States given as one 1-D array of `width` entries or a 2-D array of rows of `width`: the values
/// row by row and the number of rows (`None` for one 1-D state).
pub(crate) struct Rows<'py> {
    /// The values, row-major (borrowed when the array is already C-contiguous).
    pub data: Cow<'py, [f64]>,
    /// Number of rows, `None` for a 1-D array.
    pub rows: Option<usize>,
}

impl Rows<'_> {
    /// Number of states.
    pub fn count(&self) -> usize {
        self.rows.unwrap_or(1)
    }
}

/// Reads `array` as states of `width` entries; `names` lists what the entries are, for errors.
pub(crate) fn rows<'a, 'py>(
    array: &'a PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    width: usize,
    what: &str,
    names: &[Var],
) -> PyResult<Rows<'a>> {
    let shape = array.shape().to_vec();
    let listed = || names.iter().map(|v| v.name).collect::<Vec<_>>().join(", ");
    let rows = match shape.as_slice() {
        [n] if *n == width => None,
        [r, n] if *n == width => Some(*r),
        _ => {
            return Err(bad(format!(
                "{what} must have {width} entries per state ({}), as a 1-D array or a 2-D array of one \
                 state per row, not shape {shape:?}",
                listed()
            )))
        }
    };
    // Borrowed when the memory is already row after row; otherwise copied in row-major order.
    let data = match array.as_slice() {
        Ok(slice) if array.is_c_contiguous() => Cow::Borrowed(slice),
        _ => Cow::Owned(array.as_array().iter().copied().collect()),
    };
    Ok(Rows { data, rows })
}

/// A numpy array of `rows` states of `width` (1-D when `rows` is `None`) from row-major `data`.
pub(crate) fn states_array(
    py: Python<'_>,
    data: Vec<f64>,
    rows: Option<usize>,
    width: usize,
) -> Bound<'_, PyArrayDyn<f64>> {
    let shape = match rows {
        None => vec![width],
        Some(r) => vec![r, width],
    };
    ArrayD::from_shape_vec(IxDyn(&shape), data).expect("the data has rows x width values").into_pyarray(py)
}

/// A nalgebra matrix as a 2-D numpy array.
pub(crate) fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Rows of equal length as a 2-D numpy array.
pub(crate) fn table<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    rows: &[Vec<T>],
    width: usize,
) -> Bound<'py, PyArray2<T>> {
    let data: Vec<T> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), width), data).expect("rows of equal length").into_pyarray(py)
}

/// A 1-D numpy array.
pub(crate) fn vector<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// `{name: value}` for named values.
pub(crate) fn named<'py>(py: Python<'py>, pairs: &[(String, f64)]) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (n, x) in pairs {
        dict.set_item(n, x)?;
    }
    Ok(dict)
}

/// `{name: column}`: column `i` of `rows` for the `i`-th name.
pub(crate) fn columns<'py, S: AsRef<str>>(
    py: Python<'py>,
    names: &[S],
    rows: &[Vec<f64>],
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (i, n) in names.iter().enumerate() {
        let column: Vec<f64> = rows.iter().map(|r| r[i]).collect();
        dict.set_item(n.as_ref(), PyArray1::from_vec(py, column))?;
    }
    Ok(dict)
}

/// One variable's description: `{"name", "doc", "unit", "component", "local"}`.
pub(crate) fn var<'py>(py: Python<'py>, v: &Var) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("name", v.name)?;
    dict.set_item("doc", v.doc)?;
    dict.set_item("unit", v.unit)?;
    dict.set_item("component", v.component)?;
    dict.set_item("local", v.local)?;
    Ok(dict)
}
