//! `gbdem._gbdem`: the compiled part of the Python module `gbdem`.
//!
//! Every call goes through the same library functions as the CLI (the run layer,
//! `gbdem-run`, and the studies, `gbdem-studies`), so a Python run and a CLI run with the same
//! inputs write the same files. The engine runs with the GIL released, in a thread pool of the
//! asked size (results do not depend on it). Python's Ctrl-C is checked between blocks of
//! steps: the run saves its state and the call raises `KeyboardInterrupt`, and the same call
//! with `resume=True` continues it. The Python side (`python/gbdem/__init__.py`) reads the
//! run folders into dicts and numpy arrays.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use gbdem_config::{ConfigError as MaterialError, MaterialFile};
use gbdem_run::error::{is_input, is_interrupted};
use gbdem_run::folder::prepare_out;
use gbdem_run::observe::LabProgress;
use gbdem_run::{
    LabCommand, LabRequest, MaterialRef, Model, ModelSource, Observer, RunFolder, specimen,
};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};

pyo3::create_exception!(
    _gbdem,
    ConfigError,
    PyValueError,
    "A material file, an override or a study spec is invalid: `file`, `key` and `message` say \
     where and what was expected."
);

/// A Python `ConfigError` with `file`, `key` and `message` attributes.
fn config_error(py: Python<'_>, file: &str, key: &str, message: &str, text: String) -> PyErr {
    let err = ConfigError::new_err(text);
    let value = err.value(py);
    let _ = value.setattr("file", file);
    let _ = value.setattr("key", key);
    let _ = value.setattr("message", message);
    err
}

fn material_error(py: Python<'_>, e: &MaterialError) -> PyErr {
    config_error(
        py,
        &e.file.display().to_string(),
        &e.key,
        &e.message,
        e.to_string(),
    )
}

/// A library error as a Python exception: input errors (bad file, key, folder) as
/// `ConfigError`, a stop on request as `KeyboardInterrupt`, anything else as `RuntimeError`.
fn run_error(py: Python<'_>, e: anyhow::Error) -> PyErr {
    let text = format!("{e:#}");
    if is_interrupted(&e) {
        PyKeyboardInterrupt::new_err(text)
    } else if is_input(&e) {
        config_error(py, "", "", &text, text.clone())
    } else {
        PyRuntimeError::new_err(text)
    }
}

/// A value of `with_set` as the TOML text of an override.
fn toml_value(v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(list) = v.cast::<PyList>() {
        return list
            .iter()
            .map(|x| toml_value(&x))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    Err(PyTypeError::new_err(format!(
        "expected a bool, int, float, str or list, got {}",
        v.get_type().name()?
    )))
}

/// A material model: a preset or a material file, with `--set` style overrides.
#[pyclass(module = "gbdem", frozen)]
#[derive(Clone)]
struct Material {
    source: MaterialRef,
    overrides: Vec<String>,
    name: String,
}

impl Material {
    /// Load, override and validate (resolving it, as a run would).
    fn checked(py: Python<'_>, source: MaterialRef, overrides: Vec<String>) -> PyResult<Self> {
        let file = load_material(&source, &overrides).map_err(|e| material_error(py, &e))?;
        file.resolve().map_err(|e| material_error(py, &e))?;
        Ok(Material {
            source,
            overrides,
            name: file.name,
        })
    }

    fn model_source(&self, quick: bool, seed: Option<u64>) -> ModelSource {
        ModelSource {
            material: self.source.clone(),
            overrides: self.overrides.clone(),
            quick,
            seed,
        }
    }
}

fn load_material(
    source: &MaterialRef,
    overrides: &[String],
) -> Result<MaterialFile, MaterialError> {
    match source {
        MaterialRef::File(path) => MaterialFile::load_with_overrides(path, overrides),
        MaterialRef::Preset(name) => {
            MaterialFile::preset(name).and_then(|f| f.with_overrides(overrides))
        }
    }
}

#[pymethods]
impl Material {
    /// A built-in preset (`"mudstone"`, `"mudstone-lab"`).
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        Self::checked(py, MaterialRef::Preset(name.into()), Vec::new())
    }

    /// A material file (TOML, keys as in docs/material_file.md).
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::checked(py, MaterialRef::File(path), Vec::new())
    }

    /// This material with keys overridden: `{"genesis.install_gap_mm": 0.1,
    /// "grains.bond_model": "flat-joint"}`; checked at once (`ConfigError` names the key).
    fn with_set(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut overrides = self.overrides.clone();
        for (k, v) in values.iter() {
            let key: String = k.extract()?;
            overrides.push(format!("{key}={}", toml_value(&v)?));
        }
        Self::checked(py, self.source.clone(), overrides)
    }

    /// The material file text after the overrides, with every default written out (what a
    /// run folder's `material.toml` holds).
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        let file =
            load_material(&self.source, &self.overrides).map_err(|e| material_error(py, &e))?;
        file.to_toml_string().map_err(|e| material_error(py, &e))
    }

    /// The material's `name`.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// The overrides applied, as `KEY=VALUE` texts.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// `("preset", name)` or `("file", path)`.
    #[getter]
    fn source(&self) -> (String, String) {
        match &self.source {
            MaterialRef::Preset(n) => ("preset".into(), n.clone()),
            MaterialRef::File(p) => ("file".into(), p.display().to_string()),
        }
    }

    fn __repr__(&self) -> String {
        let base = match &self.source {
            MaterialRef::Preset(n) => format!("gbdem.preset({n:?})"),
            MaterialRef::File(p) => {
                format!("gbdem.Material.from_toml({:?})", p.display().to_string())
            }
        };
        if self.overrides.is_empty() {
            base
        } else {
            format!("{base}.with_set({:?})", self.overrides)
        }
    }
}

/// What the run layer reports, passed on to Python: progress to an optional callable
/// `progress(test, fraction, message)`, and Ctrl-C checked between blocks of steps.
struct PyObserver {
    progress: Option<Py<PyAny>>,
    error: Mutex<Option<PyErr>>,
}

impl PyObserver {
    fn new(progress: Option<Py<PyAny>>) -> Self {
        Self {
            progress,
            error: Mutex::new(None),
        }
    }

    /// The first Python error a callback or a signal handler raised, if any.
    fn take_error(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }

    fn keep(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(e);
        }
    }
}

struct PyLabProgress<'a> {
    observer: &'a PyObserver,
    test: String,
}

impl LabProgress for PyLabProgress<'_> {
    fn update(&self, fraction: f64, message: &str) {
        if let Some(cb) = &self.observer.progress {
            Python::attach(|py| {
                if let Err(e) = cb.call1(py, (self.test.as_str(), fraction, message)) {
                    self.observer.keep(e);
                }
            });
        }
    }
}

impl Observer for PyObserver {
    fn warning(&self, line: &str) {
        Python::attach(|py| {
            let warn = py
                .import("warnings")
                .and_then(|w| w.call_method1("warn", (line,)));
            if let Err(e) = warn {
                self.keep(e);
            }
        });
    }

    fn lab_progress(&self, test: &str) -> Box<dyn LabProgress + '_> {
        Box::new(PyLabProgress {
            observer: self,
            test: test.into(),
        })
    }

    /// Stop once Python raised (Ctrl-C, seen by [`in_pool`], or a failing callback).
    fn should_stop(&self, _step: u64) -> bool {
        self.error.lock().map(|e| e.is_some()).unwrap_or(true)
    }
}

/// Run `f` with the GIL released in a pool of `threads` threads (default: all cores), on a
/// thread of its own while this (Python's) thread checks for Ctrl-C every 50 ms: Python runs
/// signal handlers only on its main thread, so a raised `KeyboardInterrupt` is handed to the
/// run through `obs`, which then asks it to stop at its next check and save its state.
fn in_pool<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    obs: &PyObserver,
    f: impl FnOnce() -> anyhow::Result<T> + Send,
) -> PyResult<anyhow::Result<T>> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(PyValueError::new_err(
                "threads: expected a number ≥ 1, got 0",
            ));
        }
        b = b.num_threads(n);
    }
    let pool = b
        .build()
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start the thread pool: {e}")))?;
    Ok(std::thread::scope(|scope| {
        let work = scope.spawn(|| pool.install(f));
        while !work.is_finished() {
            py.detach(|| std::thread::sleep(std::time::Duration::from_millis(50)));
            if let Err(e) = py.check_signals() {
                obs.keep(e);
            }
        }
        py.detach(|| work.join())
            .unwrap_or_else(|_| Err(anyhow::anyhow!("the run panicked")))
    }))
}

/// The result of a run with an observer: the observer's Python error first (Ctrl-C, a failing
/// callback), then the library's.
fn finish<T>(py: Python<'_>, obs: &PyObserver, r: anyhow::Result<T>) -> PyResult<T> {
    if let Some(e) = obs.take_error() {
        return Err(e);
    }
    r.map_err(|e| run_error(py, e))
}

/// Run a lab command into its folder (or resume it); returns the folder.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (command, material, *, quick=false, seed=None, out=None, resume=false, threads=None, progress=None, confinement_mpa=None, specimen=None))]
fn run_lab(
    py: Python<'_>,
    command: &str,
    material: &Material,
    quick: bool,
    seed: Option<u64>,
    out: Option<PathBuf>,
    resume: bool,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    confinement_mpa: Option<Vec<f64>>,
    specimen: Option<PathBuf>,
) -> PyResult<String> {
    let command = match command {
        "ucs" => LabCommand::Ucs,
        "brazilian" => LabCommand::Brazilian,
        "triaxial" => LabCommand::Triaxial,
        other => {
            return Err(PyValueError::new_err(format!(
                "command: expected \"ucs\", \"brazilian\" or \"triaxial\", got {other:?}"
            )));
        }
    };
    let folder = if resume {
        let dir = out.ok_or_else(|| PyValueError::new_err("resume=True needs out=<run folder>"))?;
        RunFolder::resume(&dir, command)
    } else {
        RunFolder::create(&LabRequest {
            command,
            model: material.model_source(quick, seed),
            out,
            specimen,
            confinements_mpa: confinement_mpa,
        })
    }
    .map_err(|e| run_error(py, e))?;
    let obs = PyObserver::new(progress);
    let r = in_pool(py, threads, &obs, || folder.run(&obs).map(|_| ()))?;
    finish(py, &obs, r)?;
    Ok(folder.dir.display().to_string())
}

/// A generated specimen: particles, grains and minerals (read-only arrays).
#[pyclass(module = "gbdem", frozen)]
struct Specimen {
    inner: gbdem_specimen::Specimen,
    /// The material text it was made from (`material.toml`).
    material_text: String,
    quick: bool,
}

impl Specimen {
    fn model(&self) -> anyhow::Result<Model> {
        Model::from_text(
            &self.material_text,
            self.quick,
            self.inner.seed,
            Path::new("<specimen>"),
        )
    }
}

#[pymethods]
impl Specimen {
    /// Generate the specimen of `material` (packing, grains, bonds and joints): the full one,
    /// or the `--quick` one, or the Brazilian disc (`disc=True`).
    #[staticmethod]
    #[pyo3(signature = (material, *, quick=false, seed=None, threads=None, disc=false))]
    fn generate(
        py: Python<'_>,
        material: &Material,
        quick: bool,
        seed: Option<u64>,
        threads: Option<usize>,
        disc: bool,
    ) -> PyResult<Self> {
        let model =
            Model::load(&material.model_source(quick, seed)).map_err(|e| run_error(py, e))?;
        specimen::check(&model, disc).map_err(|e| run_error(py, e))?;
        let obs = PyObserver::new(None);
        let r = in_pool(py, threads, &obs, || specimen::build(&model, disc, &obs))?;
        let inner = finish(py, &obs, r)?;
        Ok(Specimen {
            inner,
            material_text: model.text,
            quick,
        })
    }

    /// Write the specimen folder (`specimen.gbdem`, `material.toml`, `summary.json`,
    /// `specimen.vtu`, `specimen.png`), as `gbdem specimen --out DIR` does; `dir` must not
    /// exist or be empty. Returns the folder.
    fn save(&self, py: Python<'_>, dir: PathBuf) -> PyResult<String> {
        let model = self.model().map_err(|e| run_error(py, e))?;
        let dir = prepare_out(&Some(dir), "specimen").map_err(|e| run_error(py, e))?;
        let t = Instant::now();
        specimen::write_folder(&dir, &self.inner, &model, t.elapsed().as_secs_f64())
            .map_err(|e| run_error(py, e))?;
        Ok(dir.display().to_string())
    }

    /// Read a specimen folder written by `save` or `gbdem specimen`.
    #[staticmethod]
    fn load(py: Python<'_>, dir: PathBuf) -> PyResult<Self> {
        let inner = specimen::load(&dir).map_err(|e| run_error(py, e))?;
        let folder = if dir.is_dir() {
            dir.clone()
        } else {
            dir.parent().map(Path::to_path_buf).unwrap_or_default()
        };
        let material_text = std::fs::read_to_string(folder.join("material.toml")).map_err(|e| {
            config_error(
                py,
                &folder.display().to_string(),
                "",
                "no material.toml",
                format!("{}: cannot read material.toml: {e}", folder.display()),
            )
        })?;
        let summary = std::fs::read_to_string(folder.join("summary.json")).unwrap_or_default();
        let quick = serde_json::from_str::<serde_json::Value>(&summary)
            .ok()
            .and_then(|v| v.get("quick").and_then(serde_json::Value::as_bool))
            .unwrap_or(false);
        Ok(Specimen {
            inner,
            material_text,
            quick,
        })
    }

    /// Number of particles.
    fn __len__(&self) -> usize {
        self.inner.world.particles.len()
    }

    /// Particle centres (m), shape (N, 3), float64.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.inner.world.particles.pos;
        let flat: Vec<f64> = p.iter().flat_map(|v| [v.x, v.y, v.z]).collect();
        Array2::from_shape_vec((p.len(), 3), flat)
            .expect("N × 3 values")
            .into_pyarray(py)
    }

    /// Particle radii (m), shape (N,), float64.
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.world.particles.radius.clone().into_pyarray(py)
    }

    /// Mineral id of each particle (index into `mineral_names`), shape (N,), uint8.
    #[getter]
    fn minerals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        self.inner.world.particles.mineral.clone().into_pyarray(py)
    }

    /// Grain id of each particle, shape (N,), uint32.
    #[getter]
    fn grains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        self.inner.grains.particle_grain.clone().into_pyarray(py)
    }

    /// Mineral names, index = mineral id.
    #[getter]
    fn mineral_names(&self) -> Vec<String> {
        self.inner.grains.mineral_names.clone()
    }

    /// The genesis seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// Porosity of the packing (–).
    #[getter]
    fn porosity(&self) -> f64 {
        self.inner.packing.porosity
    }

    /// The material text it was made from.
    #[getter]
    fn material_toml(&self) -> String {
        self.material_text.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "<gbdem.Specimen: {} particles, {} grains, seed {}>",
            self.inner.world.particles.len(),
            self.inner.gbm.grains.grain_count,
            self.inner.seed
        )
    }
}

/// Run a study spec file (`kind`: `"sweep"` or `"calibration"`) into `out`, each case on
/// `threads_per_case` threads; returns the folder.
#[pyfunction]
#[pyo3(signature = (kind, spec, *, out=None, threads_per_case=1, threads=None, progress=None))]
fn run_study(
    py: Python<'_>,
    kind: &str,
    spec: PathBuf,
    out: Option<PathBuf>,
    threads_per_case: usize,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let per_case = threads_per_case.max(1);
    let obs = PyObserver::new(progress);
    let r = match kind {
        "sweep" => in_pool(py, threads, &obs, || {
            gbdem_studies::run::sweep::run_sweep(&spec, out, per_case, &obs).map(|(_, out, _)| out)
        })?,
        "calibration" => in_pool(py, threads, &obs, || {
            gbdem_studies::run::calibrate::run(&spec, out, per_case, &obs).map(|c| c.out)
        })?,
        other => {
            return Err(PyValueError::new_err(format!(
                "kind: expected \"sweep\" or \"calibration\", got {other:?}"
            )));
        }
    };
    Ok(finish(py, &obs, r)?.display().to_string())
}

/// The folder of the triaxial test at `c_mpa` (MPa) inside a series folder.
#[pyfunction]
fn confinement_dir(folder: PathBuf, c_mpa: f64) -> String {
    gbdem_run::lab::confinement_dir(&folder, c_mpa)
        .display()
        .to_string()
}

/// The gbdem version that writes the outputs.
#[pyfunction]
fn version() -> &'static str {
    gbdem_run::folder::version()
}

/// Names of the built-in presets.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    gbdem_config::PRESETS.iter().map(|(n, _)| *n).collect()
}

#[pymodule]
fn _gbdem(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add_class::<Material>()?;
    m.add_class::<Specimen>()?;
    m.add_function(wrap_pyfunction!(run_lab, m)?)?;
    m.add_function(wrap_pyfunction!(run_study, m)?)?;
    m.add_function(wrap_pyfunction!(confinement_dir, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    Ok(())
}
