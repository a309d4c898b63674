//! Running a study's runs: validated first, then one per worker thread, each
//! result written atomically, the table assembled from the results.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use anyhow::Context;
use sinew_model::Model;
use sinew_scenario::Scenario;
use sinew_study::{COMPLETED, FAILED, ResolvedRun, RunResult, Study, Table};

use super::{Manifest, run_dir};

/// How to run a study.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// The study folder.
    pub out_dir: PathBuf,
    /// Worker threads (≥ 1).
    pub jobs: usize,
    /// Keep each run's output files in `runs/<hash>/out/` (default: deleted after the run).
    pub keep_outputs: bool,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
    /// Run only the runs whose index is `i` modulo `n` and write no table (`collect` does).
    pub shard: Option<(usize, usize)>,
}

/// What a sweep did.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    /// The study folder.
    pub out_dir: PathBuf,
    /// Runs in this sweep (the shard's, or all).
    pub selected: usize,
    /// Runs skipped because a completed result with their hash was there.
    pub reused: usize,
    /// Runs that completed now.
    pub completed: usize,
    /// Runs that failed now (rows with their error).
    pub failed: usize,
    /// The table (`None` for a shard).
    pub table: Option<Table>,
}

impl SweepOutcome {
    /// A few lines for the terminal.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "{} runs: {} completed, {} failed, {} already complete (skipped)\n",
            self.selected, self.completed, self.failed, self.reused
        );
        if let Some(t) = &self.table {
            s += &format!("table: {} rows × {} parameters, {} metrics in {}\n", t.rows.len(), t.parameters.len(), t.metrics.len(), self.out_dir.join(sinew_study::CSV_FILE).display());
        } else {
            s += &format!("results in {} (merge the shards with `sinew sweep collect {}`)\n", self.out_dir.join("runs").display(), self.out_dir.display());
        }
        s
    }
}

/// A run's scenario and model from its resolved YAML, with the scenario's
/// gravity and payloads applied and its names bound to the model (the checks
/// `sinew run` makes before integrating). Errors name the run and its values.
pub fn load_run(study: &Study, run: &ResolvedRun) -> anyhow::Result<(Scenario, Model)> {
    let what = || {
        let values: Vec<String> = study.parameters.iter().zip(&run.spec.values).map(|(p, v)| format!("{} = {v}", p.name)).collect();
        let lines: Vec<String> = study.parameters.iter().filter_map(|p| p.line).map(|l| l.to_string()).collect();
        format!(
            "{}:{}: run {} ({}) is refused (line numbers below are of its YAML with the values applied)",
            study.file.display(),
            lines.join(","),
            run.spec.index,
            values.join(", ")
        )
    };
    let dir = study.scenario_path.parent().unwrap_or(Path::new(""));
    let scenario = sinew_scenario::load_from_str(&run.scenario_yaml, &study.scenario_path, dir).map_err(anyhow::Error::from).with_context(what)?;
    let mut model = sinew_model::load_from_strs(&run.model_yaml, &study.model_path, &study.urdf_text, &study.urdf_path)
        .map_err(anyhow::Error::from)
        .with_context(what)?;
    crate::run::apply_scenario(&study.scenario_path, &scenario, &mut model).with_context(what)?;
    crate::run::initial_configuration(&study.scenario_path, &scenario, &model).with_context(what)?;
    Ok((scenario, model))
}

/// A completed result for `run` already in the folder, if there is one.
fn reusable(dir: &Path, run: &ResolvedRun) -> Option<RunResult> {
    let r = RunResult::read(&run_dir(dir, &run.hash).join("result.json"))?;
    (r.hash == run.hash && r.status == COMPLETED).then(|| RunResult { index: run.spec.index, values: run.spec.values.clone(), ..r })
}

/// Runs one run and writes its `result.json`; a failure (or a panic) is a result too.
fn execute_one(study: &Study, run: &ResolvedRun, dir: &Path, keep: bool) -> RunResult {
    let start = Instant::now();
    let rdir = run_dir(dir, &run.hash);
    let out = rdir.join("out");
    let _ = std::fs::remove_dir_all(&out);
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| -> anyhow::Result<serde_json::Value> {
        let (scenario, model) = load_run(study, run)?;
        let options = crate::run::RunOptions { out_dir: out.clone(), plots: false, progress: false };
        let report = crate::run::run_loaded(&study.scenario_path, &scenario, &model, &options)?;
        Ok(serde_json::to_value(&report.summary)?)
    }));
    let (summary, error) = match outcome {
        Ok(Ok(s)) => (Some(s), None),
        Ok(Err(e)) => {
            // A failed integration still wrote its summary (peaks up to the failure).
            let partial = std::fs::read(out.join("summary.json")).ok().and_then(|b| serde_json::from_slice(&b).ok());
            // The run's own folder stands for its path, so messages are the same in every study folder.
            let text = format!("{e:#}").replace(&out.display().to_string(), &format!("runs/{}/out", run.hash));
            (partial, Some(text))
        }
        Err(p) => {
            let text = p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned()).unwrap_or_default();
            (None, Some(format!("internal error (a panic, please report it): {text}")))
        }
    };
    let metrics = summary.as_ref().map(sinew_study::metrics_from_summary).unwrap_or_default();
    if !keep {
        let _ = std::fs::remove_dir_all(&out);
    }
    let result = RunResult {
        index: run.spec.index,
        hash: run.hash.clone(),
        values: run.spec.values.clone(),
        status: if error.is_none() { COMPLETED } else { FAILED }.to_string(),
        error,
        metrics,
        wall_time: start.elapsed().as_secs_f64(),
    };
    let written = std::fs::create_dir_all(&rdir).map_err(|e| sinew_study::StudyError::io(&rdir, e)).and_then(|()| result.write_atomic(&rdir.join("result.json")));
    if let Err(e) = written {
        return RunResult { status: FAILED.into(), error: Some(format!("writing the result: {e}")), ..result };
    }
    result
}

/// The progress bar of a sweep (hidden when not wanted or not on a terminal).
fn progress_bar(n: usize, show: bool) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(Some(n as u64), indicatif::ProgressDrawTarget::stderr());
    if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta} {msg}") {
        bar.set_style(style);
    }
    bar
}

/// Loads, checks and runs a study (or one shard of it) into `options.out_dir`;
/// runs with a completed result of the same hash there are skipped.
pub fn run_study(study_path: &Path, options: &SweepOptions) -> anyhow::Result<SweepOutcome> {
    let (study, manifest, resolved) = super::prepare(study_path)?;
    run_prepared(&study, &manifest, &resolved, options)
}

/// [`run_study`] on a prepared study.
pub fn run_prepared(study: &Study, manifest: &Manifest, resolved: &[ResolvedRun], options: &SweepOptions) -> anyhow::Result<SweepOutcome> {
    let dir = &options.out_dir;
    manifest.write(dir)?;
    let selected: Vec<&ResolvedRun> = match options.shard {
        Some((i, n)) => resolved.iter().filter(|r| r.spec.index % n == i).collect(),
        None => resolved.iter().collect(),
    };
    let mut results: Vec<RunResult> = Vec::with_capacity(selected.len());
    let mut todo: Vec<&ResolvedRun> = Vec::new();
    for r in &selected {
        match reusable(dir, r) {
            Some(done) => results.push(done),
            None => todo.push(r),
        }
    }
    let reused = results.len();
    let bar = progress_bar(todo.len(), options.progress);
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<RunResult>();
    let workers = options.jobs.max(1).min(todo.len().max(1));
    std::thread::scope(|scope| {
        for _ in 0..workers {
            let (tx, next, todo) = (tx.clone(), &next, &todo);
            scope.spawn(move || {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(run) = todo.get(k) else { break };
                    if tx.send(execute_one(study, run, dir, options.keep_outputs)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        for r in rx {
            bar.inc(1);
            if r.status != COMPLETED {
                bar.set_message(format!("(run {} failed)", r.index));
            }
            results.push(r);
        }
    });
    bar.finish_and_clear();
    let failed = results[reused..].iter().filter(|r| r.status != COMPLETED).count();
    let completed = results.len() - reused - failed;
    let table = if options.shard.is_none() {
        let table = Table::from_results(&manifest.parameters, &results);
        table.write(dir)?;
        sinew_study::write_atomic(&dir.join(sinew_study::TIMING_FILE), sinew_study::timing_csv(&results).as_bytes())?;
        Some(table)
    } else {
        None
    };
    Ok(SweepOutcome { out_dir: dir.clone(), selected: selected.len(), reused, completed, failed, table })
}
