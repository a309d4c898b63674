//! The arguments of `sinew sweep` and its subcommands.

use std::path::PathBuf;

use anyhow::Context;

/// `sinew sweep <study.yaml> …` or `sinew sweep report|collect|compare …`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// Report, collect or compare study folders instead of running a study.
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// Study YAML file (docs/studies.md).
    #[arg(required = true)]
    pub study: Option<PathBuf>,
    /// Study folder (default: `out/<study name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Runs at a time (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Keep each run's output files in `runs/<hash>/out/`.
    #[arg(long)]
    pub keep_outputs: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Run only shard I of N: the runs whose index is I modulo N (I from 0); no table.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Submit the study to Slurm as a job array (one shard per task) and print the job id.
    #[arg(long)]
    pub slurm: bool,
    /// With --slurm: the partition.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// With --slurm: the time limit per task (e.g. 00:30:00).
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// With --slurm: the number of array tasks (default: one per run, at most 100).
    #[arg(long, requires = "slurm")]
    pub array_size: Option<usize>,
    /// With --slurm: an extra sbatch option, written as an `#SBATCH` line (repeatable).
    #[arg(long = "sbatch-arg", requires = "slurm", allow_hyphen_values = true)]
    pub sbatch_args: Vec<String>,
}

/// Subcommands on a study folder.
#[derive(Debug, clap::Subcommand)]
pub enum SweepAction {
    /// Plots of every metric against every parameter, a ranked sensitivity chart and a Markdown summary.
    Report {
        /// Study folder.
        dir: PathBuf,
        /// Bootstrap resamples of the rank correlations.
        #[arg(long, default_value_t = 2000)]
        resamples: usize,
        /// Seed of the bootstrap.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
    /// Merge the shards' results into the table; list runs that failed or never ran.
    Collect {
        /// Study folder.
        dir: PathBuf,
        /// Resubmit the array tasks holding failed or missing runs.
        #[arg(long)]
        resubmit_failed: bool,
    },
    /// Whether two study folders hold the same table (exit status 1 if not).
    Compare {
        /// First study folder.
        a: PathBuf,
        /// Second study folder.
        b: PathBuf,
    },
}

/// `I/N` with 0 ≤ I < N.
fn parse_shard(s: &str) -> anyhow::Result<(usize, usize)> {
    let parsed = s.split_once('/').and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((i, n)) if n > 0 && i < n => Ok((i, n)),
        _ => anyhow::bail!("--shard: expected I/N with 0 ≤ I < N (e.g. 0/4), found `{s}`"),
    }
}

/// Runs `sinew sweep`; the text to print.
pub fn sweep_command(args: SweepArgs) -> anyhow::Result<String> {
    match args.action {
        Some(SweepAction::Report { dir, resamples, seed }) => super::report::report(&dir, resamples, seed),
        Some(SweepAction::Collect { dir, resubmit_failed }) => super::slurm::collect_command(&dir, resubmit_failed),
        Some(SweepAction::Compare { a, b }) => super::compare(&a, &b),
        None => {
            let study = args.study.context("a study file is required")?;
            let out = args.out.unwrap_or_else(|| super::default_out_dir(&study));
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            if args.slurm {
                let options = super::slurm::SlurmOptions {
                    partition: args.partition,
                    time: args.time,
                    array_size: args.array_size,
                    sbatch_args: args.sbatch_args,
                    jobs: args.jobs.unwrap_or(1),
                    keep_outputs: args.keep_outputs,
                };
                return super::slurm::submit(&study, &out, &options);
            }
            let options = super::SweepOptions {
                out_dir: out,
                jobs: args.jobs.unwrap_or(cores).max(1),
                keep_outputs: args.keep_outputs,
                progress: !args.quiet,
                shard: args.shard.as_deref().map(parse_shard).transpose()?,
            };
            super::run_study(&study, &options).map(|o| o.describe())
        }
    }
}
