//! `sinew`: run a scenario, check a model, list a model's natural frequencies.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Musculoskeletal forward simulation in which bones bend.
#[derive(Parser)]
#[command(name = "sinew", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write its results (CSV, JSON, PNG) into a directory.
    Run {
        /// Scenario YAML file.
        scenario: PathBuf,
        /// Output directory (default: `out/<scenario name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Do not write PNG plots.
        #[arg(long)]
        no_plots: bool,
        /// No progress bar even on a terminal.
        #[arg(long)]
        quiet: bool,
        /// Do not publish the run live over shared memory (docs/live.md).
        #[arg(long)]
        no_publish: bool,
        /// Run id for live publication: services `sinew/<ID>/…` (default: `<scenario>-<pid>-<clock>`).
        #[arg(long, value_name = "ID")]
        run_id: Option<String>,
        /// Before integrating, wait up to 10 s until N live consumers subscribed.
        #[arg(long, value_name = "N", default_value_t = 0)]
        wait_for_consumers: usize,
        /// Run even when the output is estimated above 1 GiB (docs/scenario-format.md, "Limits").
        #[arg(long)]
        force: bool,
    },
    /// Load and validate a model (URDF + YAML) and print what it contains.
    Check {
        /// Model YAML file.
        model: PathBuf,
    },
    /// Draw a model at a configuration (front and side views, PNG).
    Draw {
        /// Model YAML file.
        model: PathBuf,
        /// Coordinates to set, JOINT=VALUE [rad, or m for prismatic joints]; flex
        /// coordinates by output name (e.g. forearm.flex1 [m]). Default: all 0.
        #[arg(long = "q", value_name = "JOINT=VALUE", num_args = 1.., value_delimiter = ',')]
        q: Vec<String>,
        /// Output PNG (default: `<model file stem>.png` in the current directory).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Speed (real-time factor) and accuracy (joint error vs a rtol 1e-10 reference) of scenario runs.
    Bench {
        /// Scenario YAML files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
        /// Relative tolerances to try; default: each scenario's own tolerances.
        #[arg(long, value_delimiter = ',')]
        rtol: Vec<f64>,
        /// With --rtol: atol = rtol × this (atol is per unit of each state component's scale).
        #[arg(long, default_value_t = 0.1)]
        atol_ratio: f64,
        /// Timed repeats per configuration (the median is reported).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Also write the rows as JSON to this file.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Relative tolerance of the reference run (atol = rtol / 100); 0: no reference (error NaN).
        #[arg(long, default_value_t = 1e-10)]
        ref_rtol: f64,
        /// Also time this many rhs evaluations at the initial state (per batch, best of 7); 0: off.
        #[arg(long, default_value_t = 0)]
        rhs_cost: usize,
        /// Override the scenarios' method: bdf, esdirk34, trbdf2, tsit45 or radau5.
        #[arg(long)]
        method: Option<String>,
        /// Override the scenarios' Newton Jacobian: model or finite_difference.
        #[arg(long)]
        jacobian: Option<String>,
    },
    /// Natural frequencies, damping ratios and mode shapes of the linearized system (docs/modes.md).
    Modes {
        /// Model YAML file.
        model: PathBuf,
        /// Linearize about this scenario's initial state (t = 0) instead of the model's default configuration.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Joints free (the whole limb) instead of locked (the bones' elastic modes).
        #[arg(long)]
        free: bool,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Section properties along a bone from its surface mesh (area, I, J, principal axes, surface points).
    Section(sinew::section::SectionArgs),
    /// Translate an OpenSim model (.osim) into a sinew model directory (URDF, YAML, README).
    Import(sinew::import::ImportArgs),
    /// Parameter studies: run a study file on every core or on Slurm; report, collect, compare (docs/studies.md).
    Sweep(sinew::sweep::SweepArgs),
}

/// Print to stdout; a closed pipe (`sinew … | head`) is not an error worth a panic.
fn say(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().write_all(text.as_bytes());
}

/// The error and its causes, skipping a cause whose text the message already contains.
fn chain(e: &anyhow::Error) -> String {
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match sinew::guard::run_guarded(|| execute(cli)) {
        sinew::guard::Outcome::Returned(Ok(())) => ExitCode::SUCCESS,
        sinew::guard::Outcome::Returned(Err(e)) => {
            eprintln!("error: {}", chain(&e));
            ExitCode::FAILURE
        }
        sinew::guard::Outcome::Panicked(message) => {
            eprintln!("error: {message}");
            ExitCode::from(sinew::guard::PANIC_EXIT_CODE)
        }
    }
}

/// Runs one command.
fn execute(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run { scenario, out, no_plots, quiet, no_publish, run_id, wait_for_consumers, force } => {
            if !force {
                sinew::run::check_output_size(&scenario)?;
            }
            let out = out.unwrap_or_else(|| sinew::run::default_out_dir(&scenario));
            let options = sinew::run::RunOptions { out_dir: out, plots: !no_plots, progress: !quiet };
            if no_publish {
                sinew::run::run_scenario(&scenario, &options).map(|report| say(&report.describe()))
            } else {
                let live = sinew::live::LiveOptions {
                    run_id,
                    wait_for_consumers,
                    wait_timeout: std::time::Duration::from_secs(10),
                };
                sinew::live::run_scenario_published(&scenario, &options, live).map(|(report, _)| say(&report.describe()))
            }
        }
        Command::Bench { scenarios, rtol, atol_ratio, repeats, json, ref_rtol, rhs_cost, method, jacobian } => {
            let paths: Vec<&std::path::Path> = scenarios.iter().map(|p| p.as_path()).collect();
            let overrides = || -> anyhow::Result<sinew::bench::BenchOptions> {
                let method = method.map(|m| m.parse().map_err(|e| anyhow::anyhow!("--method: {e}"))).transpose()?;
                let jacobian = jacobian.map(|j| j.parse().map_err(|e| anyhow::anyhow!("--jacobian: {e}"))).transpose()?;
                Ok(sinew::bench::BenchOptions { ref_rtol: (ref_rtol > 0.0).then_some(ref_rtol), rhs_cost, method, jacobian })
            };
            overrides().and_then(|options| sinew::bench::bench(&paths, &rtol, atol_ratio, repeats, options)).and_then(|(table, rows)| {
                say(&table);
                if let Some(j) = json {
                    std::fs::write(&j, serde_json::to_string_pretty(&rows)? + "\n")?;
                }
                Ok(())
            })
        }
        Command::Check { model } => sinew::check::check_model(&model).map(|text| say(&text)),
        Command::Draw { model, q, out } => {
            let out = out.unwrap_or_else(|| sinew::draw::default_out(&model));
            sinew::draw::draw_model(&model, &q, &out).map(|text| say(&text))
        }
        Command::Modes { model, scenario, free, json } => {
            sinew::modes::modes_command(&model, scenario.as_deref(), free, json).map(|text| say(&text))
        }
        Command::Section(args) => sinew::section::section_command(&args).map(|text| say(&text)),
        Command::Import(args) => sinew::import::import_command(&args).map(|text| say(&text)),
        Command::Sweep(args) => sinew::sweep::sweep_command(args).map(|text| say(&text)),
    }
}
