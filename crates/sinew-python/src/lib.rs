//! `sinew._sinew`, the compiled part of the Python package `sinew`: loading a
//! model, running a scenario into NumPy arrays (the vectors the run filled
//! become the arrays' memory, not copied), and subscribing to a live run over the
//! iceoryx2 protocol of `sinew-live`. The pure-Python package
//! (`python/sinew/`) wraps these functions into `sinew.Model`, `sinew.run`,
//! `sinew.Result` and `sinew.live`.
//!
//! - [`overrides`] — dotted-path overrides of the scenario and model YAML;
//! - [`collect`] — the sample sink of a Python run (columns, profiles, Ctrl-C);
//! - [`model_info`] — the names and parameters `Model.load` shows;
//! - [`buffer`] — vectors handed to NumPy without a copy (buffer protocol).
//!
//! Errors are Python exceptions: `SinewError`, and its subclasses
//! `InputError` (a model, scenario or override that cannot be used; nothing
//! was run) and `IntegrationError` (the run failed; its files up to the
//! failure are written), with the message `sinew run` prints after `error: `.

#![warn(missing_docs)]

pub mod buffer;
pub mod collect;
pub mod model_info;
pub mod overrides;

use std::path::{Path, PathBuf};
use std::time::Duration;

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use buffer::F64Buffer;
use collect::{Collector, Forward};

pyo3::create_exception!(_sinew, SinewError, PyException, "Any error of sinew; the message is the one `sinew run` prints.");
pyo3::create_exception!(_sinew, InputError, SinewError, "A model, scenario or override that cannot be used (nothing was run).");
pyo3::create_exception!(
    _sinew,
    IntegrationError,
    SinewError,
    "The integration failed; the files up to the failure are written and `.result` holds the samples computed."
);

/// The error and its causes, skipping a cause whose text the message already
/// contains (the wording of `sinew run`'s `error: …` line).
pub fn chain(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let c = cause.to_string();
        if !text.contains(&c) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&c);
        }
    }
    text
}

fn input_error(e: anyhow::Error) -> PyErr {
    InputError::new_err(chain(&e))
}

/// Runs `f`, turning a panic into a `SinewError` (never an abort of Python).
fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match sinew::guard::run_guarded(f) {
        sinew::guard::Outcome::Returned(r) => r,
        sinew::guard::Outcome::Panicked(message) => Err(SinewError::new_err(message)),
    }
}

/// The model YAML at `path`: JSON of its joints, coordinates, muscles and
/// flexible links (bones) with their parameters.
#[pyfunction]
fn load_model(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    guarded(|| {
        py.detach(|| {
            let model = sinew_model::load(&path).map_err(anyhow::Error::from)?;
            model_info::describe(&path, &model)
        })
        .map_err(input_error)
    })
}

/// Parses `{"key": value}` JSON into override pairs, in the order given.
fn parse_overrides(json: &str) -> PyResult<Vec<(String, serde_yaml::Value)>> {
    let map: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(json).map_err(|e| InputError::new_err(format!("overrides: expected a dict of dotted path → value, found {e}")))?;
    map.into_iter()
        .map(|(k, v)| {
            let y = serde_yaml::to_value(v).map_err(|e| InputError::new_err(format!("override `{k}`: {e}")))?;
            Ok((k, y))
        })
        .collect()
}

/// The outcome of the Rust side of a run, handed back to Python.
struct Outcome {
    data: collect::Collected,
    out_dir: PathBuf,
    run_id: Option<String>,
    /// The integration failure's message, if the run failed.
    failure: Option<String>,
}

/// Loads (with overrides), checks the output size, runs; the GIL is released
/// by the caller. `Err`: an input error (nothing run) or another error.
#[allow(clippy::too_many_arguments)]
fn run_detached(
    scenario_path: &Path,
    overrides: &[(String, serde_yaml::Value)],
    out: Option<PathBuf>,
    publish: bool,
    run_id: Option<String>,
    wait_for_consumers: usize,
    plots: bool,
    force: bool,
) -> Result<Outcome, (bool, anyhow::Error, Option<PyErr>)> {
    let input = |e: anyhow::Error| (true, e, None);
    let (scenario, model) = overrides::load_with_overrides(scenario_path, overrides).map_err(input)?;
    if !force {
        let e = sinew::run::estimate_output(scenario_path, &scenario, &model).map_err(input)?;
        if e.bytes() > sinew::run::MAX_OUTPUT_BYTES {
            return Err(input(anyhow::anyhow!(
                "{}: the run would write about {} MB ({} rows × {} columns, {} profile rows), more than the {} MB limit; \
                 raise output_interval or strain_profile_interval, or pass force=True",
                scenario_path.display(),
                e.bytes() >> 20,
                e.rows,
                e.columns,
                e.profile_rows,
                sinew::run::MAX_OUTPUT_BYTES >> 20
            )));
        }
    }
    let forward = if publish {
        if let Some(id) = &run_id {
            sinew_live::protocol::validate_run_id(id).map_err(|e| input(anyhow::anyhow!("run_id: {e}")))?;
        }
        // As `sinew run --wait-for-consumers N`: at most 10 s.
        let live = sinew::live::LiveOptions { run_id, wait_for_consumers, wait_timeout: Duration::from_secs(10) };
        let sink = sinew::live::LiveSink::new(scenario_path, &scenario, &model, live);
        Some(Forward::new(sink, scenario.publish_interval, scenario.output_interval))
    } else {
        None
    };
    let run_id = forward.as_ref().map(Forward::run_id);
    // The collector gets every sample (the live forwarding keeps the
    // scenario's own publish_interval).
    let mut all = scenario.clone();
    all.publish_interval = all.output_interval;
    let out_dir = out.unwrap_or_else(|| sinew::run::default_out_dir(scenario_path));
    let options = sinew::run::RunOptions { out_dir: out_dir.clone(), plots, progress: false };
    let mut collector = Collector::new(forward);
    let result = sinew::run::run_with_sink(scenario_path, &all, &model, &options, Some(&mut collector));
    if let Some(interrupt) = collector.interrupted.take() {
        let e = result.err().unwrap_or_else(|| anyhow::anyhow!(collect::INTERRUPTED));
        return Err((false, e, Some(interrupt)));
    }
    let failure = match result {
        Ok(_) => None,
        Err(e) if e.downcast_ref::<sinew::run::IntegrationFailure>().is_some() => Some(chain(&e)),
        Err(e) => return Err((false, e, None)),
    };
    Ok(Outcome { data: collector.data, out_dir, run_id, failure })
}

/// Runs the scenario at `scenario` (with `overrides_json`, a JSON object of
/// dotted path → value) into `out`, and returns what it computed as a dict of
/// NumPy arrays and JSON texts (see `sinew.run` for the Python interface).
#[pyfunction]
#[pyo3(signature = (scenario, overrides_json = "{}", out = None, publish = false, run_id = None, wait_for_consumers = 0, plots = true, force = false))]
#[allow(clippy::too_many_arguments)]
fn run<'py>(
    py: Python<'py>,
    scenario: PathBuf,
    overrides_json: &str,
    out: Option<PathBuf>,
    publish: bool,
    run_id: Option<String>,
    wait_for_consumers: usize,
    plots: bool,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let overrides = parse_overrides(overrides_json)?;
    let outcome = guarded(|| {
        py.detach(|| run_detached(&scenario, &overrides, out, publish, run_id, wait_for_consumers, plots, force)).map_err(|(input, e, interrupt)| {
            match interrupt {
                Some(py_err) => py_err,
                None if input => InputError::new_err(chain(&e)),
                None => SinewError::new_err(chain(&e)),
            }
        })
    })?;
    to_python(py, outcome)
}

/// The dict handed to the Python side; every vector becomes an array without a copy.
fn to_python(py: Python<'_>, outcome: Outcome) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let data = outcome.data;
    let layout = data.layout.ok_or_else(|| SinewError::new_err("the run produced no samples"))?;
    d.set_item("header", &layout.header)?;
    d.set_item("units", &layout.units)?;
    let columns = PyList::empty(py);
    for c in data.columns {
        columns.append(F64Buffer::new(c))?;
    }
    d.set_item("columns", columns)?;
    let n_profiles = data.profile_times.len();
    d.set_item("profile_times", F64Buffer::new(data.profile_times))?;
    let links = PyList::empty(py);
    for (info, values) in layout.links.iter().zip(data.profiles) {
        let l = PyDict::new(py);
        l.set_item("name", &info.name)?;
        l.set_item("stations", F64Buffer::new(info.stations.clone()))?;
        let fields = if info.profile_fields.is_empty() { vec!["strain".to_string()] } else { info.profile_fields.clone() };
        l.set_item("fields", fields)?;
        l.set_item("count", n_profiles)?;
        l.set_item("values", F64Buffer::new(values))?;
        links.append(l)?;
    }
    d.set_item("links", links)?;
    let summary = std::fs::read_to_string(outcome.out_dir.join("summary.json")).unwrap_or_default();
    d.set_item("summary_json", summary)?;
    d.set_item("out_dir", outcome.out_dir)?;
    d.set_item("run_id", outcome.run_id)?;
    d.set_item("failure", outcome.failure)?;
    Ok(d)
}

/// Runs the parameter study at `study` (`docs/studies.md`, as `sinew sweep`)
/// into `out` with `jobs` worker threads; returns the study folder and the
/// summary `sinew sweep` prints. The GIL is released; the runs cannot be
/// interrupted from Python (a second `sweep` resumes: completed runs are reused).
#[pyfunction]
#[pyo3(signature = (study, out = None, jobs = None, keep_outputs = false))]
fn sweep(py: Python<'_>, study: PathBuf, out: Option<PathBuf>, jobs: Option<usize>, keep_outputs: bool) -> PyResult<(PathBuf, String)> {
    guarded(|| {
        py.detach(|| {
            let out = out.unwrap_or_else(|| sinew::sweep::default_out_dir(&study));
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            let options = sinew::sweep::SweepOptions { out_dir: out.clone(), jobs: jobs.unwrap_or(cores).max(1), keep_outputs, progress: false, shard: None };
            sinew::sweep::run_study(&study, &options).map(|o| (out, o.describe()))
        })
        .map_err(|e| SinewError::new_err(chain(&e)))
    })
}

/// Checks the table of the study folder `dir` (`runs.csv`, with its
/// manifest `study.json`) and returns its path and the number of rows.
#[pyfunction]
fn study_table(py: Python<'_>, dir: PathBuf) -> PyResult<(PathBuf, usize)> {
    guarded(|| {
        py.detach(|| sinew::sweep::read_table(&dir).map(|t| (dir.join(sinew_study::CSV_FILE), t.rows.len())))
            .map_err(|e| InputError::new_err(chain(&e)))
    })
}

/// A subscription to a live run (`sinew-live`'s client), polled from Python.
#[pyclass(unsendable)]
struct Subscription {
    run: sinew_live::Run,
}

#[pymethods]
impl Subscription {
    /// Opens run `run_id`, waiting up to `wait` seconds for it to appear.
    #[new]
    #[pyo3(signature = (run_id, wait = 10.0))]
    fn new(py: Python<'_>, run_id: String, wait: f64) -> PyResult<Self> {
        sinew_live::protocol::validate_run_id(&run_id).map_err(InputError::new_err)?;
        // Wait for the run without the GIL (a `Run` cannot leave this thread,
        // so only the waiting is detached), then open it.
        let deadline = std::time::Instant::now() + Duration::from_secs_f64(wait.max(0.0));
        loop {
            let listed = py.detach(|| sinew_live::list_runs().map(|runs| runs.iter().any(|r| r.run_id == run_id && r.alive)));
            if listed.map_err(|e| SinewError::new_err(e.to_string()))? || std::time::Instant::now() >= deadline {
                break;
            }
            py.check_signals()?;
            py.detach(|| std::thread::sleep(Duration::from_millis(10)));
        }
        let run = sinew_live::Run::open(&run_id).map_err(|e| InputError::new_err(e.to_string()))?;
        Ok(Subscription { run })
    }

    /// The run's self-description (JSON text, `docs/live.md`).
    fn description_json(&self) -> PyResult<String> {
        serde_json::to_string(self.run.description()).map_err(|e| SinewError::new_err(e.to_string()))
    }

    /// The next sample `(seq, time, has_profiles, values)` (the row, then on
    /// profile samples the profiles), or `None` once the run has ended.
    /// Polls every millisecond, with the GIL released between polls (a run
    /// in this process needs it to check for Ctrl-C) and Python's signal
    /// handlers run between them.
    fn next_sample(&mut self, py: Python<'_>) -> PyResult<Option<(u64, f64, bool, F64Buffer)>> {
        loop {
            match self.run.next_event(Duration::ZERO).map_err(|e| SinewError::new_err(e.to_string()))? {
                sinew_live::Event::Sample(s) => {
                    let (seq, t, profiles) = (s.seq(), s.time(), s.has_profiles());
                    return Ok(Some((seq, t, profiles, F64Buffer::new(s.values().to_vec()))));
                }
                sinew_live::Event::Ended(_) => return Ok(None),
                sinew_live::Event::Timeout if self.run.outcome().is_some() => return Ok(None),
                sinew_live::Event::Timeout => {
                    py.check_signals()?;
                    py.detach(|| std::thread::sleep(Duration::from_millis(1)));
                }
            }
        }
    }

    /// How the run ended, once it has: `(status, error, samples, summary_json)`;
    /// status `runner_died` if its process died without finishing.
    fn outcome(&self) -> Option<(String, Option<String>, u64, String)> {
        self.run.outcome().map(|o| match o {
            sinew_live::Outcome::Finished { status, error, samples, summary_json } => {
                (status.clone(), error.clone(), *samples, summary_json.clone())
            }
            sinew_live::Outcome::RunnerDied => ("runner_died".into(), None, self.run.received(), String::new()),
        })
    }

    /// Samples received and missed so far.
    fn counts(&self) -> (u64, u64) {
        (self.run.received(), self.run.missed())
    }
}

/// The module `sinew._sinew`.
#[pymodule]
fn _sinew(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SinewError", m.py().get_type::<SinewError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("IntegrationError", m.py().get_type::<IntegrationError>())?;
    m.add_function(wrap_pyfunction!(load_model, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(study_table, m)?)?;
    m.add_class::<Subscription>()?;
    m.add_class::<F64Buffer>()?;
    Ok(())
}
