//! `sinew-record`: subscribe to a running `sinew run` and write what it
//! receives to the same files `sinew run --out` writes (`timeseries.csv`,
//! `strain_profiles.csv`, `summary.json`, `contacts.csv` for a run with an environment,
//! the PNGs), byte for byte when every
//! output sample is published and received (`docs/live.md`).
//!
//! Exit status: 0 when the run finished and every sample arrived; 2 when
//! samples were missed (the files then differ from the runner's); 3 when the
//! runner died (the rows received so far are kept, no `summary.json`); 1 for
//! other errors.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use clap::Parser;
use sinew::events::{write_csv, ContactEvent};
use sinew::files::FileSink;
use sinew::sample::RunData;
use sinew_live::{Event, Outcome, Run};

/// Record a live sinew run into files.
#[derive(Parser)]
#[command(name = "sinew-record", version, about)]
struct Cli {
    /// Run id (default: the only running simulation).
    run_id: Option<String>,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Do not write PNG plots.
    #[arg(long)]
    no_plots: bool,
    /// Wait up to this many seconds for the run to appear.
    #[arg(long, default_value_t = 10.0)]
    wait: f64,
}

fn main() -> ExitCode {
    match record(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}


fn record(cli: Cli) -> anyhow::Result<ExitCode> {
    let id = sinew::live::pick_run(cli.run_id, Duration::from_secs_f64(cli.wait.max(0.0)))?;
    let mut run = Run::open_wait(&id, Duration::from_secs_f64(cli.wait.max(0.0)))?;
    let desc = run.description().clone();
    if desc.publish_interval > desc.output_interval * (1.0 + 1e-9) {
        eprintln!(
            "warning: run `{id}` publishes every {} s, its rows are {} s apart: the files hold the published samples only",
            desc.publish_interval, desc.output_interval
        );
    }
    let layout = desc.layout.clone();
    let mut files = FileSink::create(&cli.out, &layout)?;
    let mut data = RunData::new(layout.clone());
    let outcome = loop {
        match run.next_event(Duration::from_millis(200))? {
            Event::Sample(s) => {
                if run.received() == 1 && s.seq() > 0 {
                    eprintln!("warning: joined run `{id}` at sample {} (t = {} s): earlier samples are not in the files", s.seq(), s.time());
                }
                files.row(s.row())?;
                data.push_row(s.row());
                for f in 0..layout.links.len() {
                    if let Some(p) = s.profile(f) {
                        files.profile(s.time(), f, p)?;
                        data.push_profile(s.time(), f, p);
                    }
                }
            }
            Event::Ended(o) => break o,
            Event::Timeout => {}
        }
    };
    files.flush()?;
    let n = run.received();
    match outcome {
        Outcome::Finished { status, summary_json, .. } => {
            std::fs::write(cli.out.join("summary.json"), summary_json.as_bytes())?;
            // The runner writes `contacts.csv` exactly when its summary lists contact episodes
            // (a run with an environment, even one nothing touched): rebuild it from that list.
            let summary: serde_json::Value =
                serde_json::from_str(&summary_json).context("the run's summary is not valid JSON")?;
            if let Some(list) = summary.get("contacts") {
                let events: Vec<ContactEvent> =
                    serde_json::from_value(list.clone()).context("the run's summary: field `contacts`")?;
                write_csv(&cli.out.join("contacts.csv"), &events)?;
            }
            if !cli.no_plots {
                sinew::figures::write_figures(&cli.out, &data)?;
            }
            println!("recorded run `{id}` ({status}): {n} samples, {} missed, into {}", run.missed(), cli.out.display());
            if run.missed() > 0 || run.first_seq().unwrap_or(0) > 0 {
                eprintln!("warning: {} sample(s) missed: the files are incomplete", run.missed());
                return Ok(ExitCode::from(2));
            }
            Ok(ExitCode::SUCCESS)
        }
        Outcome::RunnerDied => {
            if !cli.no_plots && n > 0 {
                let _ = sinew::figures::write_figures(&cli.out, &data);
            }
            eprintln!(
                "error: the runner of run `{id}` died before finishing; kept the {n} samples received (up to t = {} s) in {}",
                data.t.last().copied().unwrap_or(0.0),
                cli.out.display()
            );
            Ok(ExitCode::from(3))
        }
    }
}
