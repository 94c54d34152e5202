//! `System`: a model with its parameters, and every analysis of the library on it.

use std::sync::Mutex;

use bicycle::modes::{self, Sweep, Vectors};
use bicycle::simulate::SimulationConfig;
use bicycle::{linear, response, simulate, BicycleError as LibraryError};
use kane_runtime::{project, state_derivative, Model, ModelInfo, Workspace};
use numpy::ndarray::Array3;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayDyn, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::convert::{
    assignments, columns, load_set, matrix, named, parameter_parts, rows, states_array, table, values,
    vector, Rows,
};
use crate::error::{attached, bad, detached, sentence, Outcome};
use crate::functions::info_dict;

/// A model of the catalogue with its parameter values: the object every analysis starts from.
///
/// Parameters
/// ----------
/// model : str
///     A catalogue model (`bicycle_kane.models()`): `whipple` (default), `lateral`, `gyro`, `lean`,
///     `gyro+lean`, ...
/// params : str, path, dict or list
///     The parameter set: a built-in name (`benchmark`), a file (Moore-form TOML or a
///     BicycleParameters benchmark text file), `BICYCLE+RIDER` (`rigid+jason`), parts joined by
///     `+`; a dict in Moore form (`{"rf": 0.35, ...}`, as `parameter_set` returns) or in
///     BicycleParameters' benchmark form (`{"w": 1.02, "c": 0.08, "lam": ..., "rR": ...}`, values
///     floats or `uncertainties` numbers, converted to Moore form); a BicycleParameters
///     `Meijaard2007ParameterSet` or `Bicycle`; or a list of these, combined in order. A built-in
///     tyre or tyre file is a part too (`benchmark+schwalbe-400kpa`). Default: the set the model
///     is analysed with (`benchmark` for `whipple`).
/// set : dict, optional
///     Parameter overrides `{name: value}` (the command line's `--set`), e.g. `{"k9": 128}`.
/// nominal : dict, optional
///     Nominal speeds of the operating point besides the forward speed, e.g. a flywheel rate
///     `{"u9": -104.7}` [rad/s].
///
/// Raises
/// ------
/// BicycleError
///     (a `ValueError`) naming the unknown model, parameter, file or value, as the command line does.
#[pyclass(frozen, module = "bicycle_kane")]
pub struct System {
    /// The library's system: its parameter vector came through the library's checked door.
    system: bicycle::System,
    /// A workspace kept for the next call (one call at a time uses it; others make their own).
    workspace: Mutex<Option<Workspace>>,
    /// The constructor's arguments `(model, params, set, nominal)`, so a system pickles (to go to
    /// a Dask worker) as the call that rebuilds it.
    args: Py<pyo3::types::PyTuple>,
}

impl System {
    /// The generated model.
    fn generated(&self) -> &'static dyn Model {
        self.system.model()
    }

    /// The model's metadata.
    fn metadata(&self) -> &'static ModelInfo {
        self.generated().info()
    }

    /// The library's system.
    fn system(&self) -> &bicycle::System {
        &self.system
    }

    /// Runs `f` with the kept workspace, or a new one while another call uses it.
    fn with_workspace<T>(&self, f: impl FnOnce(&mut Workspace) -> T) -> T {
        match self.workspace.try_lock() {
            Ok(mut kept) => f(kept.get_or_insert_with(|| Workspace::new(self.generated()))),
            Err(_) => f(&mut Workspace::new(self.generated())),
        }
    }

    /// The eigenvector choice of `vectors` and `phase` at speed `v`.
    fn vectors(system: &bicycle::System, v: f64, vectors: bool, phase: Option<&str>) -> Outcome<Vectors> {
        if !vectors {
            if phase.is_some() {
                return Err("phase fixes the eigenvectors' phase, so it needs vectors=True".to_string());
            }
            return Ok(Vectors::None);
        }
        let k = phase.map(|s| modes::state_index(system, v, s)).transpose().map_err(sentence)?;
        Ok(Vectors::Phase(k))
    }

    /// Solves each state's dependent coordinates and speeds, and with `derivative` also takes its
    /// state derivative: row-major `[q, u]` (solved) or `[q', u']` per state.
    fn solve_states(
        &self,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        r_rows: bool,
        n: usize,
        derivative: bool,
    ) -> Outcome<Vec<f64>> {
        let (model, info) = (self.generated(), self.metadata());
        let (nq, nu, nr) = (info.nq(), info.nu(), info.nr());
        let mut out = vec![0.0; n * (nq + nu)];
        let mut x = vec![0.0; nq + nu];
        self.with_workspace(|ws| {
            for k in 0..n {
                x[..nq].copy_from_slice(&q[k * nq..(k + 1) * nq]);
                x[nq..].copy_from_slice(&u[k * nu..(k + 1) * nu]);
                let rk = if r_rows { &r[k * nr..(k + 1) * nr] } else { r };
                let row = &mut out[k * (nq + nu)..(k + 1) * (nq + nu)];
                let result = project(model, &mut x, self.system.p(), ws).and_then(|()| {
                    if derivative {
                        state_derivative(model, &x, rk, self.system.p(), ws, row)
                    } else {
                        row.copy_from_slice(&x);
                        Ok(())
                    }
                });
                if let Err(e) = result {
                    return Err(if n > 1 { format!("state {k}: {e}") } else { e.to_string() });
                }
            }
            Ok(out)
        })
    }

    /// Converts states `q`, `u` (and inputs `r`) and runs [`System::solve_states`], releasing the GIL for
    /// many states.
    fn states_py<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        u: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        r: Option<PyArrayLikeDyn<'py, f64, AllowTypeChange>>,
        derivative: bool,
    ) -> PyResult<(Vec<f64>, Option<usize>)> {
        let info = self.metadata();
        let q = rows(&q, info.nq(), "q", info.coordinates)?;
        let u = rows(&u, info.nu(), "u", info.speeds)?;
        if q.rows.is_some() != u.rows.is_some() {
            return Err(bad("q and u must both be one state (1-D) or both one state per row (2-D)"));
        }
        if q.rows != u.rows {
            return Err(bad(format!(
                "q and u must give the same number of states, not {} and {}",
                q.count(),
                u.count()
            )));
        }
        let zeros = vec![0.0; info.nr()];
        let r = match &r {
            Some(r) => rows(r, info.nr(), "r", info.inputs)?,
            None => Rows { data: std::borrow::Cow::Borrowed(&zeros), rows: None },
        };
        let r_rows = r.rows.is_some();
        if r_rows && r.rows != q.rows {
            return Err(bad(format!(
                "r must give one row of inputs per state ({}) or one row for all, not {}",
                q.count(),
                r.count()
            )));
        }
        let n = q.count();
        // A few states are quicker than releasing the GIL; many are copied (numpy's memory may
        // change while the GIL is released) and done without it.
        const DETACH_FROM: usize = 64;
        let data = if n < DETACH_FROM {
            attached(|| self.solve_states(&q.data, &u.data, &r.data, r_rows, n, derivative).map_err(bad))?
        } else {
            let (q, u, r) = (q.data.into_owned(), u.data.into_owned(), r.data.into_owned());
            detached(py, || self.solve_states(&q, &u, &r, r_rows, n, derivative))?
        };
        Ok((data, q.rows))
    }
}

/// Two arrays (coordinates and speeds).
type Pair<'py, T> = (Bound<'py, T>, Bound<'py, T>);

/// A complex array of one step's eigenvalues (1-D) or of every step's (2-D).
fn eigenvalue_array<'py>(py: Python<'py>, sweep: &Sweep, scalar: bool) -> Bound<'py, PyAny> {
    let n = sweep.eigenvalues.first().map_or(0, Vec::len);
    if scalar {
        PyArray1::from_slice(py, &sweep.eigenvalues[0]).into_any()
    } else {
        table(py, &sweep.eigenvalues, n).into_any()
    }
}

/// Eigenvectors as columns, numpy's convention: `[step, state, mode]` (or `[state, mode]`).
fn eigenvector_array<'py>(py: Python<'py>, sweep: &Sweep, scalar: bool) -> Bound<'py, PyAny> {
    let steps = sweep.eigenvectors.len();
    let modes = sweep.eigenvectors.first().map_or(0, Vec::len);
    let states = sweep.states.len();
    let a = Array3::from_shape_fn((steps, states, modes), |(s, i, j)| sweep.eigenvectors[s][j][i]);
    if scalar {
        a.index_axis_move(numpy::ndarray::Axis(0), 0).into_pyarray(py).into_any()
    } else {
        a.into_pyarray(py).into_any()
    }
}

/// The eigenvalues of a sweep, and its eigenvectors when asked for.
fn eig_result<'py>(
    py: Python<'py>,
    sweep: &Sweep,
    scalar: bool,
    vectors: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let values = eigenvalue_array(py, sweep, scalar);
    if vectors {
        Ok(PyTuple::new(py, [values, eigenvector_array(py, sweep, scalar)])?.into_any())
    } else {
        Ok(values)
    }
}

#[pymethods]
impl System {
    #[new]
    #[pyo3(signature = (model = "whipple", params = None, set = None, nominal = None))]
    fn new(
        py: Python<'_>,
        model: &str,
        params: Option<&Bound<'_, PyAny>>,
        set: Option<&Bound<'_, PyAny>>,
        nominal: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<System> {
        attached(|| {
            let args = (model, params, set, nominal).into_pyobject(py)?.unbind();
            let m = crate::functions::find(model)?;
            let parts = match params {
                Some(p) => parameter_parts(p)?,
                None => vec![bicycle::params::ParamSpec::parse(&bicycle::system::chapter_set(
                    m.info().components,
                ))],
            };
            let overrides = assignments(set, "set")?;
            let nominal = assignments(nominal, "nominal")?;
            let info = m.info();
            for (name, _) in &nominal {
                if info.speed(name).is_none() {
                    return Err(bad(LibraryError::UnknownVariable {
                        model: info.name.to_string(),
                        kind: "speed",
                        name: name.clone(),
                        known: info.speeds.iter().map(|v| v.name).collect::<Vec<_>>().join(", "),
                    }));
                }
            }
            let model = model.to_string();
            let (system, warnings) = detached(py, move || {
                let set = load_set(&parts, Some(info))?;
                let system = bicycle::System::from_set(&model, set, &overrides).map_err(sentence)?;
                let warnings = system.warnings();
                Ok((system.with_nominal(&nominal), warnings))
            })?;
            for warning in warnings {
                let message = std::ffi::CString::new(warning).unwrap_or_default();
                PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &message, 1)?;
            }
            Ok(System { system, workspace: Mutex::new(None), args })
        })
    }

    /// Pickling: the constructor and its arguments (a system is rebuilt, its files read again,
    /// where it is unpickled).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        Ok((slf.get_type().into_any(), slf.get().args.bind(slf.py()).clone()))
    }

    fn __repr__(&self) -> String {
        format!("System(model='{}', params='{}')", self.metadata().name, self.system.set().name)
    }

    /// The model's catalogue name.
    #[getter]
    fn model(&self) -> &'static str {
        self.metadata().name
    }

    /// The model's description (see `bicycle_kane.model_info`).
    #[getter]
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        attached(|| info_dict(py, self.metadata()))
    }

    /// The parameter values `{name: value}` by the model's names, in its order (SI units).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let names = self.metadata().parameters.iter().map(|v| v.name.to_string());
        named(py, &names.zip(self.system.p().iter().copied()).collect::<Vec<_>>())
    }

    /// The parameter set's name (`benchmark`, a file's stem, `benchmark-dict`, ...).
    #[getter]
    fn set_name(&self) -> &str {
        &self.system.set().name
    }

    /// Where the parameter set's numbers come from.
    #[getter]
    fn source(&self) -> &str {
        &self.system.set().source
    }

    /// The nominal speeds of the operating point besides the forward speed.
    #[getter]
    fn nominal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        named(py, self.system.nominal())
    }

    /// The names of the coordinates, in the order of `q`.
    #[getter]
    fn coordinates(&self) -> Vec<&'static str> {
        self.metadata().coordinates.iter().map(|v| v.name).collect()
    }

    /// The names of the speeds, in the order of `u`.
    #[getter]
    fn speeds(&self) -> Vec<&'static str> {
        self.metadata().speeds.iter().map(|v| v.name).collect()
    }

    /// The names of the inputs, in the order of `r`.
    #[getter]
    fn inputs(&self) -> Vec<&'static str> {
        self.metadata().inputs.iter().map(|v| v.name).collect()
    }

    /// The states of the reduced linear model (coordinates, then their speeds): the rows of `A`
    /// from `linearize` and the components of eigenvectors.
    #[getter]
    fn states(&self) -> Vec<String> {
        linear::reduced_variables(self.system()).0
    }

    /// The upright, straight-ahead steady motion at forward speed `speed` [m/s].
    ///
    /// Returns
    /// -------
    /// (q, u) : tuple of ndarray
    ///     Every coordinate and speed, dependent ones solved (the operating point of `linearize`).
    fn upright<'py>(&self, py: Python<'py>, speed: f64) -> PyResult<Pair<'py, PyArray1<f64>>> {
        let (q, u) = detached(py, || linear::upright(self.system(), speed).map_err(sentence))?;
        Ok((vector(py, &q), vector(py, &u)))
    }

    /// Solves the dependent coordinates and speeds of states, keeping the independent ones.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (nq,) or (n, nq)
    ///     Coordinates of one state or of one state per row; the dependent ones (the pitch `q5`) are
    ///     only starting guesses.
    /// u : array_like, shape (nu,) or (n, nu)
    ///     Speeds; the dependent ones are solved from the velocity constraints.
    ///
    /// Returns
    /// -------
    /// (q, u) : tuple of ndarray
    ///     The solved states, shaped as given.
    fn solve<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        u: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Pair<'py, PyArrayDyn<f64>>> {
        let (nq, nu) = (self.metadata().nq(), self.metadata().nu());
        let (x, n) = self.states_py(py, q, u, None, false)?;
        let (mut qs, mut us) = (Vec::with_capacity(x.len() / 2), Vec::with_capacity(x.len() / 2));
        for row in x.chunks(nq + nu) {
            qs.extend_from_slice(&row[..nq]);
            us.extend_from_slice(&row[nq..]);
        }
        Ok((states_array(py, qs, n, nq), states_array(py, us, n, nu)))
    }

    /// The state derivative `x' = [q', u']` at states `x = [q, u]`, dependent coordinates and
    /// speeds solved first (as `bicycle eval` does). Many states in one call loop in Rust, without
    /// the GIL.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (nq,) or (n, nq)
    ///     Coordinates (`System.coordinates` order); dependent ones are starting guesses.
    /// u : array_like, shape (nu,) or (n, nu)
    ///     Speeds (`System.speeds` order); dependent ones are solved.
    /// r : array_like, shape (nr,) or (n, nr), optional
    ///     Inputs (`System.inputs` order), one row for all states or one per state; zero if omitted.
    ///
    /// Returns
    /// -------
    /// ndarray, shape (nq + nu,) or (n, nq + nu)
    ///     `[q', u']` per state: the coordinate rates (the solved speeds) and the accelerations.
    #[pyo3(signature = (q, u, r = None))]
    fn state_derivative<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        u: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        r: Option<PyArrayLikeDyn<'py, f64, AllowTypeChange>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let width = self.metadata().nq() + self.metadata().nu();
        let (x, n) = self.states_py(py, q, u, r, true)?;
        Ok(states_array(py, x, n, width))
    }

    /// The state derivative at a state given by name, as `bicycle eval` prints it.
    ///
    /// Parameters
    /// ----------
    /// q, u, r : dict or str, optional
    ///     Coordinates, speeds and inputs by name (`{"q4": 0.1}` or `"q4=0.1,q7=0.05"`); missing ones
    ///     are zero (dependent ones start from the model's guesses and are solved).
    ///
    /// Returns
    /// -------
    /// dict
    ///     `{"q": {...}, "u": {...}, "udot": {...}, "residual": float}`: every coordinate and speed
    ///     (solved), every acceleration, and the holonomic residual.
    #[pyo3(signature = (q = None, u = None, r = None))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        q: Option<&Bound<'py, PyAny>>,
        u: Option<&Bound<'py, PyAny>>,
        r: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        attached(|| {
            let (q, u, r) = (assignments(q, "q")?, assignments(u, "u")?, assignments(r, "r")?);
            let e = detached(py, || bicycle::evaluate(self.system(), &q, &u, &r).map_err(sentence))?;
            let d = PyDict::new(py);
            d.set_item("q", named(py, &e.q)?)?;
            d.set_item("u", named(py, &e.u)?)?;
            d.set_item("udot", named(py, &e.udot)?)?;
            d.set_item("residual", e.residual)?;
            Ok(d)
        })
    }

    /// The linear model about the upright, straight-ahead motion at `speed` [m/s].
    ///
    /// Parameters
    /// ----------
    /// speed : float
    ///     Forward speed [m/s].
    /// full : bool
    ///     Keep every independent state (contact position, yaw, wheel angles, forward speed) instead
    ///     of the reduced model's (`System.states`).
    ///
    /// Returns
    /// -------
    /// (A, B, states, inputs)
    ///     `x' = A x + B r` with the state and input names of the rows and columns.
    #[pyo3(signature = (speed, full = false))]
    fn linearize<'py>(&self, py: Python<'py>, speed: f64, full: bool) -> PyResult<Bound<'py, PyTuple>> {
        let lin = detached(py, || {
            let system = self.system();
            if full {
                linear::linearize_full(system, speed)
            } else {
                linear::linearize_reduced(system, speed)
            }
            .map_err(sentence)
        })?;
        PyTuple::new(
            py,
            [
                matrix(py, &lin.a).into_any(),
                matrix(py, &lin.b).into_any(),
                lin.states.into_pyobject(py)?.into_any(),
                lin.inputs.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// The benchmark canonical matrices (Meijaard et al. 2007) `M q'' + v C1 q' + (g K0 + v^2 K2) q
    /// = f` over the reduced model's coordinates (`q = [roll, steer]` for the Whipple bicycle),
    /// from the exact linearisations at 0 and 1 m/s.
    ///
    /// Returns
    /// -------
    /// (M, C1, K0, K2) : tuple of ndarray, each (n, n), 2 x 2 for the Whipple bicycle
    fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let c = detached(py, || linear::canonical(self.system()).map_err(sentence))?;
        PyTuple::new(py, [matrix(py, &c.m), matrix(py, &c.c1), matrix(py, &c.k0), matrix(py, &c.k2)])
    }

    /// Eigenvalues of the reduced linear model against speed, each step's modes ordered to continue
    /// the previous step's (`bicycle eig`).
    ///
    /// Parameters
    /// ----------
    /// speeds : float or array_like
    ///     Forward speed(s) [m/s].
    /// vectors : bool
    ///     Also return the unit eigenvectors.
    /// phase : str, optional
    ///     The state whose eigenvector component is made real and positive (default: the largest).
    ///
    /// Returns
    /// -------
    /// ndarray of complex, shape (n_modes,) for one speed or (n_speeds, n_modes)
    ///     With `vectors=True`, `(values, vectors)`, `vectors[..., :, i]` the eigenvector of
    ///     `values[..., i]` over `System.states` (numpy's convention).
    #[pyo3(signature = (speeds, vectors = false, phase = None))]
    fn eig<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
        vectors: bool,
        phase: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (speeds, scalar) = values(speeds, "speeds")?;
        let sweep = detached(py, || {
            let system = self.system();
            let choice = Self::vectors(system, speeds.first().copied().unwrap_or(0.0), vectors, phase)?;
            modes::speed_sweep(system, &speeds, choice).map_err(sentence)
        })?;
        eig_result(py, &sweep, scalar, vectors)
    }

    /// Eigenvalues at one speed against a parameter or a nominal speed (`bicycle sweep`).
    ///
    /// Parameters
    /// ----------
    /// name : str
    ///     A parameter of the model (`k9`, `if22`) or a speed held nominal (a flywheel rate `u9`).
    /// values : float or array_like
    ///     Its values.
    /// speed : float
    ///     Forward speed [m/s].
    /// vectors, phase
    ///     As for `eig`.
    ///
    /// Returns
    /// -------
    /// ndarray of complex, shape (n_values, n_modes) (or `(values, vectors)`), as `eig`.
    #[pyo3(signature = (name, values, speed, vectors = false, phase = None))]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        values: &Bound<'py, PyAny>,
        speed: f64,
        vectors: bool,
        phase: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (values, scalar) = crate::convert::values(values, "values")?;
        let sweep = detached(py, || {
            let system = self.system();
            let choice = Self::vectors(system, speed, vectors, phase)?;
            modes::parameter_sweep(system, speed, name, &values, choice).map_err(sentence)
        })?;
        eig_result(py, &sweep, scalar, vectors)
    }

    /// The speeds where the bicycle's stability changes, searched on `[0, max_speed]` and refined to
    /// machine precision (`bicycle critical-speeds`).
    ///
    /// Parameters
    /// ----------
    /// max_speed : float
    ///     Highest speed searched [m/s].
    /// samples : int, optional
    ///     Also sample the parameters' uncertainties this many times (Monte Carlo, all cores).
    /// seed : int
    ///     Seed of the samples (the same seed, the same samples on any number of cores).
    ///
    /// Returns
    /// -------
    /// dict
    ///     `{"weave": v, "capsize": v, "bifurcation": v}` [m/s], `None` where there is none; where
    ///     the parameters carry uncertainties, `"std"` with each speed's first-order standard
    ///     deviation, and with `samples` `"monte_carlo"`: `{"samples", "seed", "failed", "mean",
    ///     "std", "count"}`, each of the last three a dict by speed.
    #[pyo3(signature = (max_speed = 10.0, samples = None, seed = 1))]
    fn critical_speeds<'py>(
        &self,
        py: Python<'py>,
        max_speed: f64,
        samples: Option<usize>,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let samples = samples.map(|count| bicycle::sensitivity::Samples { count, seed });
        let c = detached(py, || {
            bicycle::commands::critical_speeds(self.system(), max_speed, samples, &bicycle::progress::Silent)
                .map_err(sentence)
        })?;
        let speeds = |s: &bicycle::commands::Speeds| -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            d.set_item("weave", s.weave)?;
            d.set_item("capsize", s.capsize)?;
            d.set_item("bifurcation", s.bifurcation)?;
            Ok(d)
        };
        let d = speeds(&bicycle::commands::Speeds {
            weave: c.weave,
            capsize: c.capsize,
            bifurcation: c.bifurcation,
        })?;
        if let Some(std) = &c.std {
            d.set_item("std", speeds(std)?)?;
        }
        if let Some(mc) = &c.monte_carlo {
            let m = PyDict::new(py);
            m.set_item("samples", mc.samples)?;
            m.set_item("seed", mc.seed)?;
            m.set_item("failed", mc.failed)?;
            m.set_item("mean", speeds(&mc.mean)?)?;
            m.set_item("std", speeds(&mc.std)?)?;
            m.set_item("count", speeds(&mc.count)?)?;
            d.set_item("monte_carlo", m)?;
        }
        Ok(d)
    }

    /// Every body of the model at the nominal upright configuration (to draw the bicycle and its
    /// rider from the side, as the explorer does), in the benchmark frame: from the rear contact,
    /// x forward, y to the right, z down.
    ///
    /// Returns
    /// -------
    /// list of dict
    ///     `{"name", "component", "mass", "position", "inertia"}`: the mass [kg], the mass centre
    ///     (a numpy array of 3) [m] and the central inertia tensor (3 x 3) [kg m^2].
    fn body_poses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let poses = detached(py, || self.system().body_poses().map_err(sentence))?;
        let list = PyList::empty(py);
        for pose in poses {
            let d = PyDict::new(py);
            d.set_item("name", &pose.name)?;
            d.set_item("component", &pose.component)?;
            d.set_item("mass", pose.mass)?;
            d.set_item("position", PyArray1::from_slice(py, &pose.position))?;
            let inertia = numpy::ndarray::Array2::from_shape_fn((3, 3), |(i, j)| pose.inertia[i][j]);
            d.set_item("inertia", inertia.into_pyarray(py))?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// How the critical speeds (or, with `speed`, every eigenvalue at that speed) move with each
    /// parameter (`bicycle sensitivity`): exact derivatives and elasticities `(p / y) dy/dp`.
    ///
    /// Returns
    /// -------
    /// list of dict
    ///     One per free parameter, most influential (largest elasticity) first: `{"name", "value",
    ///     "unit", "derivative": {quantity: dy/dp}, "elasticity": {quantity: e}}`, the quantities
    ///     named `weave speed`, `capsize speed`, `bifurcation speed`, or `re weave (3)`, `im weave
    ///     (3)`, ... (an elasticity `None` where the quantity is zero). With `benchmark`, the bicycle's
    ///     parameters in benchmark form (`w`, `c`, `lam`, `rF`, ...).
    #[pyo3(signature = (speed = None, max_speed = 10.0, benchmark = false))]
    fn sensitivity<'py>(
        &self,
        py: Python<'py>,
        speed: Option<f64>,
        max_speed: f64,
        benchmark: bool,
    ) -> PyResult<Bound<'py, pyo3::types::PyList>> {
        let report = detached(py, || {
            bicycle::commands::sensitivity(self.system(), speed, max_speed, benchmark).map_err(sentence)
        })?;
        let rows = pyo3::types::PyList::empty(py);
        for p in &report.parameters {
            let row = PyDict::new(py);
            row.set_item("name", &p.name)?;
            row.set_item("value", p.value)?;
            row.set_item("unit", &p.unit)?;
            let (derivative, elasticity) = (PyDict::new(py), PyDict::new(py));
            for ((q, d), e) in report.quantities.iter().zip(&p.derivative).zip(&p.elasticity) {
                derivative.set_item(&q.name, d)?;
                elasticity.set_item(&q.name, e)?;
            }
            row.set_item("derivative", derivative)?;
            row.set_item("elasticity", elasticity)?;
            rows.append(row)?;
        }
        Ok(rows)
    }

    /// The bicycle with a rider in the loop, Hess, Moore and Hubbard's manual control model
    /// (`bicycle control`): the gains by the rules, each loop's crossover, the whole closed loop's
    /// eigenvalues, the handling quality metric, and the loops' transfer functions.
    ///
    /// Parameters
    /// ----------
    /// speed : float
    ///     Forward speed [m/s].
    /// input : str
    ///     `steer` (steer torque, the default) or `roll` (roll torque: the steer loop not fed back).
    /// rule : str
    ///     The inner loops' rule: `published` (a 10 dB resonant peak, the 2012 paper's and every
    ///     HumanControl gains file's) or `pole-placement` (HumanControl's code since 2016).
    /// gains : dict, optional
    ///     Gains given instead of found, e.g. `{"kDelta": 44.6, "kPhiDot": -0.053}`.
    /// frequencies : array_like, optional
    ///     Angular frequencies [rad/s] of the transfer functions (default: 301 from 0.1 to 100).
    ///
    /// Returns
    /// -------
    /// dict
    ///     `{"speed", "gains": {name: k}, "crossovers": {loop: rad/s or None}, "eigenvalues"
    ///     (complex array), "hqm_peak", "hqm_frequency", "frequencies", "open": {loop: complex
    ///     array}, "closed": {loop: complex array}, "hqm": complex array, "failure": None}`; where the
    ///     rules give no stable controller, `"failure"` says why and the rest is `None`.
    #[pyo3(signature = (speed, input = "steer", rule = "published", gains = None, frequencies = None))]
    fn control<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        input: &str,
        rule: &str,
        gains: Option<&Bound<'py, PyAny>>,
        frequencies: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let options = control_options(input, rule, gains)?;
        let frequencies = match frequencies {
            Some(f) => values(f, "frequencies")?.0,
            None => response::parse_log_range("0.1:100:301").map_err(bad)?,
        };
        let outcome = detached(py, || {
            let d = bicycle::control::design(self.system(), speed, &options).map_err(sentence)?;
            Ok(d.map(|d| {
                let r = d.responses(&frequencies);
                (d, r)
            }))
        })?;
        let d = PyDict::new(py);
        d.set_item("speed", speed)?;
        let keys =
            ["gains", "crossovers", "eigenvalues", "hqm_peak", "hqm_frequency", "open", "closed", "hqm"];
        match outcome {
            Err(failure) => {
                for key in keys {
                    d.set_item(key, py.None())?;
                }
                d.set_item("frequencies", vector(py, &frequencies))?;
                d.set_item("failure", failure.to_string())?;
            }
            Ok((design, r)) => {
                let gains: Vec<(String, f64)> = bicycle::control::Loop::ALL
                    .iter()
                    .map(|l| (l.gain().to_string(), design.operator.gains[l.index()]))
                    .collect();
                d.set_item("gains", named(py, &gains)?)?;
                let crossovers = PyDict::new(py);
                for l in &design.loops {
                    crossovers.set_item(l.lp.name(), l.crossover)?;
                }
                d.set_item("crossovers", crossovers)?;
                d.set_item("eigenvalues", PyArray1::from_slice(py, &design.eigenvalues))?;
                d.set_item("hqm_peak", design.hqm_peak.0)?;
                d.set_item("hqm_frequency", design.hqm_peak.1)?;
                d.set_item("frequencies", vector(py, &frequencies))?;
                for (key, loops) in [("open", &r.open), ("closed", &r.closed)] {
                    let m = PyDict::new(py);
                    for (l, h) in loops {
                        m.set_item(l.name(), PyArray1::from_slice(py, h))?;
                    }
                    d.set_item(key, m)?;
                }
                d.set_item("hqm", PyArray1::from_slice(py, &r.hqm))?;
                d.set_item("failure", py.None())?;
            }
        }
        Ok(d)
    }

    /// A lane change tracked by the bicycle with a rider in the loop (`bicycle control
    /// lane-change`): HumanControl's path (straight for 35 m, a 2 m change at slope 0.2, and for the
    /// double lane change back after 60 m), previewed 2.75 s ahead (3.5 s for a roll torque),
    /// tracked by the linear closed loop.
    ///
    /// Parameters
    /// ----------
    /// speed : float
    ///     Forward speed [m/s].
    /// lane : str
    ///     `double` (the default) or `single`.
    /// input, rule, gains
    ///     As `control`.
    ///
    /// Returns
    /// -------
    /// dict
    ///     `{"gains", "time", "distance", "front_ahead", "road", "command", "front", "rear", "yaw",
    ///     "roll", "steer", "torque"}`: arrays against time [s]: the front contact's distance [m],
    ///     the road under it and the previewed, filtered command [m], both contacts' lateral positions
    ///     [m], yaw, roll and steer [rad], the rider's torque [N m].
    ///
    /// Raises
    /// ------
    /// BicycleError
    ///     Where the rules give no stable controller at this speed.
    #[pyo3(signature = (speed, lane = "double", input = "steer", rule = "published", gains = None))]
    fn lane_change<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        lane: &str,
        input: &str,
        rule: &str,
        gains: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let options = control_options(input, rule, gains)?;
        let lane = match lane {
            "double" => bicycle::control::Lane::Double,
            "single" => bicycle::control::Lane::Single,
            other => return Err(bad(format!("`{other}` is not a lane change: use double or single"))),
        };
        let report = detached(py, || {
            bicycle::commands::lane_change_run(self.system(), &options, speed, lane).map_err(sentence)
        })?;
        let r = &report.run;
        let d = PyDict::new(py);
        d.set_item("gains", named(py, &report.gains.0)?)?;
        d.set_item("front_ahead", r.front_ahead)?;
        for (key, series) in [
            ("time", &r.time),
            ("distance", &r.distance),
            ("road", &r.road),
            ("command", &r.command),
            ("front", &r.front),
            ("rear", &r.rear),
            ("yaw", &r.yaw),
            ("roll", &r.roll),
            ("steer", &r.steer),
            ("torque", &r.torque),
        ] {
            d.set_item(key, vector(py, series))?;
        }
        Ok(d)
    }

    /// Impulse, step or frequency response of the reduced linear model to one input (`bicycle
    /// response`).
    ///
    /// Parameters
    /// ----------
    /// kind : str
    ///     `impulse`, `step` or `frequency`.
    /// input : str
    ///     The input (`T4`, `T7`, `Fcl`, ...).
    /// speed : float
    ///     Forward speed [m/s].
    /// t_end : float
    ///     Duration of an impulse or step response [s].
    /// outputs : int
    ///     Number of output times of an impulse or step response.
    /// frequencies : array_like, optional
    ///     Angular frequencies [rad/s] of a frequency response (default: 200 from 0.1 to 100,
    ///     logarithmically spaced).
    ///
    /// Returns
    /// -------
    /// dict
    ///     Impulse and step: `{"t", "states", "x", "response"}`, `x[time, state]` and `response`
    ///     `{state: array}`. Frequency: `{"frequencies", "states", "magnitude_db", "phase_deg"}`,
    ///     the last two `{state: array}`.
    #[pyo3(signature = (kind, input, speed, t_end = 5.0, outputs = 501, frequencies = None))]
    #[allow(clippy::too_many_arguments)]
    fn response<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        input: &str,
        speed: f64,
        t_end: f64,
        outputs: usize,
        frequencies: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match kind {
            "impulse" | "step" => {
                let step = kind == "step";
                let r = detached(py, || {
                    response::time_response(self.system(), speed, input, step, t_end, outputs)
                        .map_err(sentence)
                })?;
                d.set_item("t", vector(py, &r.t))?;
                d.set_item("states", r.states.clone())?;
                d.set_item("x", table(py, &r.x, r.states.len()))?;
                d.set_item("response", columns(py, &r.states, &r.x)?)?;
            }
            "frequency" => {
                let frequencies = match frequencies {
                    Some(f) => values(f, "frequencies")?.0,
                    None => response::parse_log_range("0.1:100:200").map_err(bad)?,
                };
                let f = detached(py, || {
                    response::bode(self.system(), speed, input, &frequencies).map_err(sentence)
                })?;
                d.set_item("frequencies", vector(py, &f.frequencies))?;
                d.set_item("states", f.states.clone())?;
                d.set_item("magnitude_db", columns(py, &f.states, &f.magnitude_db)?)?;
                d.set_item("phase_deg", columns(py, &f.states, &f.phase_deg)?)?;
            }
            other => return Err(bad(format!("`{other}` is not a response: use impulse, step or frequency"))),
        }
        Ok(d)
    }

    /// Nonlinear simulation from the upright motion at `speed` (`bicycle simulate`): adaptive
    /// Dormand-Prince, dependent coordinates and speeds re-solved at every step, stopping if the
    /// bicycle falls over.
    ///
    /// Parameters
    /// ----------
    /// speed : float
    ///     Forward speed of the initial upright motion [m/s].
    /// t_end : float
    ///     Duration [s].
    /// init : dict or str, optional
    ///     Changes to the initial state by name, e.g. `{"u4": 0.5}` (a roll-rate kick).
    /// outputs : int
    ///     Number of output times, evenly spaced from 0 to `t_end`.
    /// fall_angle : float
    ///     Stop when the roll angle reaches this magnitude [rad] (default pi/3, 60 degrees).
    /// rtol, atol : float
    ///     The integrator's relative and absolute tolerances.
    /// pulses : list of str, optional
    ///     Inputs held over intervals, `"INPUT=VALUE:START:END"` (`"Fyr=50:0.5:0.6"`: the kick
    ///     plate's 50 N push on the rear tyre from 0.5 to 0.6 s).
    /// linear_tyres : bool
    ///     With tyres named in the parameters, use the model's linear law instead of each tyre's
    ///     full law (the Magic Formula).
    ///
    /// Returns
    /// -------
    /// dict
    ///     `{"t", "q": {name: array}, "u": {name: array}, "energy", "residual", "fell", "lateral"}`:
    ///     times (up to a fall), every coordinate and speed, the total energy [J], the largest
    ///     constraint residual, the time of the fall or `None`, and the lateral coordinates' names.
    #[pyo3(signature = (speed, t_end, init = None, outputs = 101, fall_angle = 1.0471975511965976, rtol = 1e-10, atol = 1e-12, pulses = None, linear_tyres = false))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        t_end: f64,
        init: Option<&Bound<'py, PyAny>>,
        outputs: usize,
        fall_angle: f64,
        rtol: f64,
        atol: f64,
        pulses: Option<Vec<String>>,
        linear_tyres: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let pulses = pulses.unwrap_or_default().into_iter().map(|p| simulate::Pulse::parse(&p).map_err(bad));
        let config = SimulationConfig {
            speed,
            t_end,
            outputs,
            initial: assignments(init, "init")?,
            tolerance: (rtol, atol),
            fall_angle,
            pulses: pulses.collect::<PyResult<_>>()?,
            linear_tyres,
        };
        let sim = detached(py, || simulate::simulate(self.system(), &config).map_err(sentence))?;
        let info = self.metadata();
        let names = |vars: &[kane_runtime::Var]| vars.iter().map(|v| v.name).collect::<Vec<_>>();
        let d = PyDict::new(py);
        d.set_item("t", vector(py, &sim.t))?;
        d.set_item("q", columns(py, &names(info.coordinates), &sim.q)?)?;
        d.set_item("u", columns(py, &names(info.speeds), &sim.u)?)?;
        d.set_item("energy", vector(py, &sim.energy))?;
        d.set_item("residual", vector(py, &sim.residual))?;
        d.set_item("fell", sim.fell)?;
        d.set_item("lateral", sim.lateral.clone())?;
        Ok(d)
    }
}

/// The controller's options from Python's arguments.
fn control_options(
    input: &str,
    rule: &str,
    gains: Option<&Bound<'_, PyAny>>,
) -> PyResult<bicycle::control::Options> {
    use bicycle::control::{Input, Loop, Options, Rule};
    let input = Input::parse(input)
        .ok_or_else(|| bad(format!("`{input}` is not a rider's input: use steer or roll")))?;
    let rule = Rule::parse(rule)
        .ok_or_else(|| bad(format!("`{rule}` is not a gain rule: use published or pole-placement")))?;
    let mut options = Options { input, rule, ..Options::default() };
    for (name, value) in assignments(gains, "gains")? {
        options.fixed[Loop::by_gain(&name).map_err(|e| bad(e.to_string()))?.index()] = Some(value);
    }
    Ok(options)
}
