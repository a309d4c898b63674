//! Slurm: a job array whose task i runs `sinew sweep <study> --shard i/N`,
//! and collecting the shards' results into the study's table.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::Context;
use serde::{Deserialize, Serialize};
use sinew_study::{COMPLETED, RunResult, Table};

use super::{Manifest, run_dir};

/// `slurm/job.json`: what was submitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Submission {
    /// The sbatch script.
    pub script: PathBuf,
    /// Number of array tasks (shards).
    pub array_size: usize,
    /// Job ids, the first submission first.
    pub job_ids: Vec<String>,
}

/// How to submit.
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` (Slurm's formats, e.g. `00:30:00`).
    pub time: Option<String>,
    /// Array tasks; default: one per run, at most 100.
    pub array_size: Option<usize>,
    /// Extra `#SBATCH` lines, each an sbatch option (`--mem=2G`).
    pub sbatch_args: Vec<String>,
    /// Worker threads per task (`--cpus-per-task`).
    pub jobs: usize,
    /// Keep the runs' output files.
    pub keep_outputs: bool,
}

/// Single-quoted for the shell.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The sbatch script of a study: the array 0…N−1, each task one shard.
pub fn script(study: &str, dir: &Path, n: usize, options: &SlurmOptions) -> anyhow::Result<String> {
    let exe = std::env::current_exe().context("locating the sinew executable")?;
    let cwd = std::env::current_dir().context("the current directory")?;
    let abs_dir = if dir.is_absolute() { dir.to_path_buf() } else { cwd.join(dir) };
    let mut s = String::from("#!/bin/bash\n# Written by `sinew sweep --slurm`: task i runs the study's shard i of N.\n");
    s += &format!("#SBATCH --job-name=sinew-sweep\n#SBATCH --array=0-{}\n", n - 1);
    s += &format!("#SBATCH --output={}\n", abs_dir.join("slurm").join("task-%a.log").display());
    s += &format!("#SBATCH --cpus-per-task={}\n", options.jobs.max(1));
    if let Some(p) = &options.partition {
        s += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = &options.time {
        s += &format!("#SBATCH --time={t}\n");
    }
    for a in &options.sbatch_args {
        s += &format!("#SBATCH {a}\n");
    }
    s += &format!("cd {}\n", quote(&cwd.display().to_string()));
    let keep = if options.keep_outputs { " --keep-outputs" } else { "" };
    s += &format!(
        "exec {} sweep {} --out {} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --jobs {} --quiet{keep}\n",
        quote(&exe.display().to_string()),
        quote(study),
        quote(&dir.display().to_string()),
        options.jobs.max(1)
    );
    Ok(s)
}

/// Runs `sbatch --parsable [extra] script`; the job id.
fn sbatch(script: &Path, extra: &[String]) -> anyhow::Result<String> {
    let out = Command::new("sbatch").arg("--parsable").args(extra).arg(script).output().context("running `sbatch` (is Slurm installed? tools/slurm_cluster.sh sets up a one-node cluster)")?;
    if !out.status.success() {
        anyhow::bail!("sbatch {} failed: {}", script.display(), String::from_utf8_lossy(&out.stderr).trim());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    Ok(text.trim().split(';').next().unwrap_or("").to_string())
}

fn submission_path(dir: &Path) -> PathBuf {
    dir.join("slurm").join("job.json")
}

/// Validates every run, writes the manifest and the sbatch script, submits it; the message names the job id.
pub fn submit(study_path: &Path, dir: &Path, options: &SlurmOptions) -> anyhow::Result<String> {
    let (_, manifest, _) = super::prepare(study_path)?;
    manifest.write(dir)?;
    let n = options.array_size.unwrap_or(manifest.runs.len().min(100)).clamp(1, manifest.runs.len().max(1));
    let sdir = dir.join("slurm");
    std::fs::create_dir_all(&sdir).with_context(|| format!("creating {}", sdir.display()))?;
    let path = std::path::absolute(sdir.join("sweep.sbatch")).context("the script's path")?;
    std::fs::write(&path, script(&study_path.display().to_string(), dir, n, options)?).with_context(|| format!("writing {}", path.display()))?;
    let id = sbatch(&path, &[])?;
    let sub = Submission { script: path.clone(), array_size: n, job_ids: vec![id.clone()] };
    sinew_study::write_atomic(&submission_path(dir), (serde_json::to_string_pretty(&sub)? + "\n").as_bytes())?;
    Ok(format!("submitted job {id}: {} runs in {n} array tasks ({}); when it ends: sinew sweep collect {}\n{id}\n", manifest.runs.len(), path.display(), dir.display()))
}

/// What `collect` found.
#[derive(Debug, Clone)]
pub struct Collected {
    /// The merged table (the runs with a result).
    pub table: Table,
    /// Indices of failed runs.
    pub failed: Vec<usize>,
    /// Indices of runs without a result.
    pub missing: Vec<usize>,
    /// Shards holding a failed or missing run (when the folder was submitted to Slurm).
    pub shards: Vec<usize>,
}

/// Merges the results in a study folder into `runs.csv`, `runs.parquet` and
/// `timing.csv` (the same table a local run writes) and lists the runs that
/// failed or never ran.
pub fn collect(dir: &Path) -> anyhow::Result<Collected> {
    let manifest = Manifest::read(dir)?;
    let mut results = Vec::new();
    let (mut failed, mut missing) = (Vec::new(), Vec::new());
    for run in &manifest.runs {
        match RunResult::read(&run_dir(dir, &run.hash).join("result.json")).filter(|r| r.hash == run.hash) {
            Some(r) => {
                if r.status != COMPLETED {
                    failed.push(run.index);
                }
                results.push(RunResult { index: run.index, values: run.values.clone(), ..r });
            }
            None => missing.push(run.index),
        }
    }
    let table = Table::from_results(&manifest.parameters, &results);
    table.write(dir)?;
    sinew_study::write_atomic(&dir.join(sinew_study::TIMING_FILE), sinew_study::timing_csv(&results).as_bytes())?;
    let n = read_submission(dir).map(|s| s.array_size);
    let mut shards: Vec<usize> = n.map(|n| failed.iter().chain(&missing).map(|i| i % n).collect()).unwrap_or_default();
    shards.sort_unstable();
    shards.dedup();
    Ok(Collected { table, failed, missing, shards })
}

fn read_submission(dir: &Path) -> Option<Submission> {
    serde_json::from_slice(&std::fs::read(submission_path(dir)).ok()?).ok()
}

/// Ranges for a message: `0-3,7`.
fn ranges(v: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        parts.push(if i == j { v[i].to_string() } else { format!("{}-{}", v[i], v[j]) });
        i = j + 1;
    }
    parts.join(",")
}

/// `sinew sweep collect`: the merge, what is missing, and with `resubmit` a
/// new array of only the shards holding failed or missing runs.
pub fn collect_command(dir: &Path, resubmit: bool) -> anyhow::Result<String> {
    let c = collect(dir)?;
    let mut s = format!("{} rows in {}\n", c.table.rows.len(), dir.join(sinew_study::CSV_FILE).display());
    if !c.failed.is_empty() {
        s += &format!("failed runs: {}\n", ranges(&c.failed));
    }
    if !c.missing.is_empty() {
        s += &format!("runs that never ran: {}\n", ranges(&c.missing));
    }
    if !c.shards.is_empty() {
        s += &format!("shards to redo: {}\n", ranges(&c.shards));
    }
    if c.failed.is_empty() && c.missing.is_empty() {
        s += "every run completed\n";
    }
    if resubmit {
        let Some(mut sub) = read_submission(dir) else {
            anyhow::bail!("{}: nothing was submitted to Slurm from this folder (no slurm/job.json)", dir.display());
        };
        if c.shards.is_empty() {
            s += "nothing to resubmit\n";
        } else {
            let id = sbatch(&sub.script, &[format!("--array={}", ranges(&c.shards))])?;
            s += &format!("resubmitted shards {} as job {id}\n", ranges(&c.shards));
            sub.job_ids.push(id);
            sinew_study::write_atomic(&submission_path(dir), (serde_json::to_string_pretty(&sub)? + "\n").as_bytes())?;
        }
    }
    Ok(s)
}
