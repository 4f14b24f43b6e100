//! `mps._core`: the Python module of mps (PyO3, abi3). `run` runs a case as `mps run`
//! does and returns its tables and snapshots as plain columns; `Solver` steps a case and
//! hands out its particle fields. The Python package `mps` (pysrc/mps) wraps both with
//! NumPy arrays and pandas DataFrames. Errors are Python exceptions: `CaseError` (a
//! `ValueError`: bad input, the key named), `RunError` (the run failed), `OSError`.

use anyhow::Context;
use mps_host::case::Case;
use mps_host::output::csv::Table;
use mps_host::output::snapshot::Snapshot;
use mps_host::output::vtk;
use mps_host::run::{self, Arenas, RunOptions};
use mps_nostd::Solver as Core;
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

create_exception!(
    _core,
    CaseError,
    PyValueError,
    "Bad input: a case, key or file (named in the message)."
);
create_exception!(
    _core,
    RunError,
    PyRuntimeError,
    "The run failed: unstable, or the fluid left the tank."
);

/// The Python exception of an mps error, by its exit code.
fn py_err(e: anyhow::Error) -> PyErr {
    let msg = format!("{e:#}");
    match mps_host::exit::code(&e) {
        2 => CaseError::new_err(msg),
        3 => RunError::new_err(msg),
        4 => PyOSError::new_err(msg),
        _ => PyRuntimeError::new_err(msg),
    }
}

/// The case `spec` (a bundled name or a `.toml` path) at spacing `l0` with `sets`.
fn load(spec: &str, l0: Option<f64>, sets: &[String]) -> anyhow::Result<Case> {
    mps_host::exit::bad_input(Case::load_at(spec, sets, l0))
}

/// The columns of the CSV table at `path`, by header name.
fn columns<'py>(py: Python<'py>, path: &Path) -> anyhow::Result<Bound<'py, PyDict>> {
    let t = Table::read(path)?;
    let d = PyDict::new(py);
    for (k, name) in t.columns().iter().enumerate() {
        d.set_item(name, t.numbers(k)?)?;
    }
    Ok(d)
}

/// The fields of a snapshot as columns.
fn fields<'py>(py: Python<'py>, s: &Snapshot) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let kind: Vec<u32> = s.kind.iter().map(|&k| k as u32).collect();
    d.set_item("kind", kind)?;
    for (name, v) in [
        ("x", &s.x),
        ("y", &s.y),
        ("u", &s.u),
        ("v", &s.v),
        ("p", &s.p),
        ("n", &s.n),
    ] {
        d.set_item(name, v)?;
    }
    if !s.z.is_empty() {
        d.set_item("z", &s.z)?;
        d.set_item("w", &s.w)?;
    }
    d.set_item("surface", &s.surface)?;
    Ok(d)
}

/// Runs the case `case` (a bundled name or a `.toml` path) as `mps run` does, into
/// `out` (or a temporary folder removed afterwards), and returns a dict: `digest`,
/// `summary` (the JSON text of `summary.json`), `front` and `probes` (columns, `probes`
/// `None` without sensors), `snapshots` (a list of `(t, step, fields)`) and `out`.
#[pyfunction]
#[pyo3(signature = (case, l0=None, end_time=None, sets=Vec::new(), out=None, threads=None))]
fn run_case<'py>(
    py: Python<'py>,
    case: &str,
    l0: Option<f64>,
    end_time: Option<f64>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let c = load(case, l0, &sets).map_err(py_err)?;
    let temporary = out.is_none();
    let dir = out.unwrap_or_else(|| {
        std::env::temp_dir().join(format!("mps-py-{}-{}", std::process::id(), unique()))
    });
    let opts = RunOptions {
        out: Some(dir.clone()),
        quiet: true,
        end_time,
        threads,
        inputs: mps_host::provenance::case_input(case).into_iter().collect(),
        ..Default::default()
    };
    let outcome = py.allow_threads(|| run::run(&c, &opts)).map_err(py_err);
    let result = outcome.and_then(|o| {
        if let Some(e) = &o.error {
            return Err(RunError::new_err(format!(
                "{e} (output in {})",
                dir.display()
            )));
        }
        collect(py, &dir, &o.summary.digest).map_err(py_err)
    });
    if temporary {
        let _ = std::fs::remove_dir_all(&dir);
    } else if let Ok(d) = &result {
        d.set_item("out", dir.to_string_lossy().into_owned())?;
    }
    result
}

/// A number no other temporary folder of this process has.
fn unique() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// What a finished run left in `dir`, as the dict of [`run_case`].
fn collect<'py>(py: Python<'py>, dir: &Path, digest: &str) -> anyhow::Result<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("digest", digest)?;
    let summary = std::fs::read_to_string(dir.join("summary.json")).context("summary.json")?;
    d.set_item("summary", summary)?;
    d.set_item("front", columns(py, &dir.join("front.csv"))?)?;
    let probes = dir.join("probes.csv");
    if probes.is_file() {
        d.set_item("probes", columns(py, &probes)?)?;
    } else {
        d.set_item("probes", py.None())?;
    }
    let mut snaps = Vec::new();
    for p in vtk::snapshot_files(dir)? {
        let s = mps_host::output::read_snapshot(&p)?;
        let t = vtk::snapshot_time(&p).unwrap_or(f64::NAN);
        let step = vtk::snapshot_step(&p).unwrap_or(0);
        snaps.push((t, step, fields(py, &s)?));
    }
    d.set_item("snapshots", snaps)?;
    d.set_item("out", py.None())?;
    Ok(d)
}

/// A case stepped from Python. The solver's state lives in its own arenas between
/// calls as the checkpoint words of `mps resume` (restored and saved around each
/// `step`), so stepping in pieces gives the same bits as one run.
#[pyclass(module = "mps._core")]
struct Solver {
    case: Case,
    arenas: Arenas,
    state: Vec<u64>,
    snapshot: Snapshot,
    time: f64,
    steps: u64,
    digest: u64,
}

/// Restores `state` into a solver of `D` dimensions over `arenas`, runs `f` on it and
/// saves the state back with its fields.
fn with_solver<const D: usize, T>(
    case: &Case,
    arenas: &mut Arenas,
    state: &mut Vec<u64>,
    f: impl FnOnce(&mut Core<D>) -> anyhow::Result<T>,
) -> anyhow::Result<(T, Snapshot, f64, u64, u64)> {
    let capacity = arenas.capacity;
    let mut s = Core::<D>::new(case.params(), capacity, &mut arenas.f64s, &mut arenas.u32s)?;
    s.restore_state(&mut state.iter().copied())?;
    let r = f(&mut s)?;
    state.clear();
    s.save_state(&mut |w| state.push(w));
    Ok((
        r,
        Snapshot::from_solver(&s),
        s.time(),
        s.steps(),
        s.digest(),
    ))
}

#[pymethods]
impl Solver {
    /// The case `case` (a bundled name or a `.toml` path) at spacing `l0` with `sets`
    /// (`KEY=VALUE` as `mps run --set`), built and prepared as `mps run` starts it.
    #[new]
    #[pyo3(signature = (case, l0=None, sets=Vec::new()))]
    fn new(case: &str, l0: Option<f64>, sets: Vec<String>) -> PyResult<Self> {
        let c = load(case, l0, &sets).map_err(py_err)?;
        let mut arenas = mps_host::exit::bad_input(run::arenas_for(&c)).map_err(py_err)?;
        let mut state = Vec::new();
        let started = match c.dimension() {
            3 => start_saved::<3>(&c, &mut arenas, &mut state),
            _ => start_saved::<2>(&c, &mut arenas, &mut state),
        };
        let (snapshot, time, steps, digest) = started.map_err(py_err)?;
        Ok(Solver {
            case: c,
            arenas,
            state,
            snapshot,
            time,
            steps,
            digest,
        })
    }

    /// Takes `n` steps (each as long as the case's `dt`, or shorter with
    /// `time.adaptive_dt`); returns the CG iterations of each.
    #[pyo3(signature = (n=1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<Vec<usize>> {
        let (case, arenas, state) = (&self.case, &mut self.arenas, &mut self.state);
        let done = py.allow_threads(|| match case.dimension() {
            3 => with_solver::<3, _>(case, arenas, state, |s| take_steps(s, n)),
            _ => with_solver::<2, _>(case, arenas, state, |s| take_steps(s, n)),
        });
        let (iters, snap, time, k, digest) = done.map_err(py_err)?;
        (self.snapshot, self.time, self.steps, self.digest) = (snap, time, k, digest);
        Ok(iters)
    }

    /// The particle fields now: `kind` (0 fluid, 1 wall, 2 dummy, 3 retired), `x`,
    /// `y`, `u`, `v`, `p`, `n`, `surface` (and `z`, `w` in 3D).
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        fields(py, &self.snapshot)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.steps
    }

    /// The state digest as `mps run` prints it (16 hex digits).
    #[getter]
    fn digest(&self) -> String {
        format!("{:016x}", self.digest)
    }

    /// The case's name.
    #[getter]
    fn name(&self) -> String {
        self.case.name.clone()
    }

    /// The case's time step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.case.time.dt
    }
}

/// The solver `mps run` starts from, built in `arenas`, its state saved into `state`;
/// its fields, time, steps and digest.
fn start_saved<const D: usize>(
    case: &Case,
    arenas: &mut Arenas,
    state: &mut Vec<u64>,
) -> anyhow::Result<(Snapshot, f64, u64, u64)> {
    let s = mps_host::exit::bad_input(run::start::<D>(case, arenas))?;
    s.save_state(&mut |w| state.push(w));
    Ok((Snapshot::from_solver(&s), s.time(), s.steps(), s.digest()))
}

/// `n` steps of `s`: the CG iterations of each, or the failed run.
fn take_steps<const D: usize>(s: &mut Core<D>, n: u64) -> anyhow::Result<Vec<usize>> {
    (0..n)
        .map(|_| s.step().map(|st| st.cg_iterations))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| run_failed(e.into()))
}

/// A core error of a step, as a failed run.
fn run_failed(e: anyhow::Error) -> anyhow::Error {
    mps_host::exit::tag(mps_host::exit::Exit::RunFailed, e)
}

/// The module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_case, m)?)?;
    m.add_class::<Solver>()?;
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    m.add("RunError", m.py().get_type::<RunError>())?;
    m.add(
        "BUNDLED",
        mps_host::case::BUNDLED
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>(),
    )?;
    Ok(())
}
