//! Live publication of a run over iceoryx2 shared memory (`docs/live.md`):
//! the [`SampleSink`] that hands every published sample to a
//! [`sinew_live::Publisher`].
//!
//! Publishing is best effort: the files are the primary output. If shared
//! memory cannot be used (no `/dev/shm`, limits, a run id in use), or a
//! publish fails mid-run, one warning goes to stderr and the run continues
//! unpublished; the output files never depend on publishing.

use std::path::Path;
use std::time::Duration;

use sha2::{Digest, Sha256};
use sinew_live::{Description, Publisher};
use sinew_model::Model;
use sinew_scenario::Scenario;

use crate::run::{RunOptions, RunReport, SampleSink, Summary};
use crate::sample::Layout;

/// How to publish.
#[derive(Debug, Clone, Default)]
pub struct LiveOptions {
    /// Run id (default: [`default_run_id`]).
    pub run_id: Option<String>,
    /// Before the first sample, wait (up to [`LiveOptions::wait_timeout`])
    /// until this many consumers subscribed (0: do not wait).
    pub wait_for_consumers: usize,
    /// Longest wait for the consumers.
    pub wait_timeout: Duration,
}

/// `<scenario stem>-<pid>-<ms clock>`: unique per process and start.
pub fn default_run_id(scenario: &Path) -> String {
    let stem: String = scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into())
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') { c } else { '_' })
        .take(24)
        .collect();
    let ms = sinew_live::protocol::now_ns() / 1_000_000 % 1_000_000_000;
    format!("{stem}-{}-{ms}", std::process::id())
}

/// Publishes a run's samples; see the module documentation.
pub struct LiveSink {
    description: Description,
    options: LiveOptions,
    publisher: Option<Publisher>,
    disabled: bool,
    /// Warnings printed (at most one per failure kind).
    pub warnings: Vec<String>,
}

impl LiveSink {
    /// A sink for `scenario` (loaded from `path`) on `model`.
    pub fn new(path: &Path, scenario: &Scenario, model: &Model, options: LiveOptions) -> Self {
        let run_id = options.run_id.clone().unwrap_or_else(|| default_run_id(path));
        let scenario_hash = std::fs::read(path).map(|b| hex(&Sha256::digest(&b))).unwrap_or_default();
        let description = Description {
            protocol: sinew_live::protocol::PROTOCOL_VERSION,
            run_id,
            pid: std::process::id(),
            started_at: sinew_live::protocol::now_ns() as f64 * 1e-9,
            scenario: path.display().to_string(),
            scenario_hash,
            model: model.source.yaml.display().to_string(),
            model_hash: model.source.content_hash.clone(),
            duration: scenario.duration,
            output_interval: scenario.output_interval,
            publish_interval: scenario.publish_interval,
            strain_profile_interval: scenario.strain_profile_interval,
            channels: Vec::new(),
            layout: Layout { header: vec![], units: vec![], links: vec![], muscles: vec![], joints: vec![] },
            subscriber_buffer: sinew_live::protocol::SUBSCRIBER_BUFFER,
        };
        LiveSink { description, options, publisher: None, disabled: false, warnings: Vec::new() }
    }

    /// The run id.
    pub fn run_id(&self) -> &str {
        &self.description.run_id
    }

    /// Samples published.
    pub fn published(&self) -> u64 {
        self.publisher.as_ref().map_or(0, |p| p.published())
    }

    /// Whether publishing is on (it started and nothing failed).
    pub fn active(&self) -> bool {
        self.publisher.is_some() && !self.disabled
    }

    fn warn(&mut self, what: String) {
        eprintln!("warning: live publishing off: {what}; the run goes on (its files are unaffected)");
        self.warnings.push(what);
        self.disabled = true;
        self.publisher = None;
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl SampleSink for LiveSink {
    fn started(&mut self, layout: &Layout) -> anyhow::Result<()> {
        self.description.layout = layout.clone();
        self.description.channels = Description::channels_of(layout);
        match Publisher::create(&self.description) {
            Ok(p) => self.publisher = Some(p),
            Err(e) => {
                self.warn(e.to_string());
                return Ok(());
            }
        }
        if self.options.wait_for_consumers > 0 {
            let n = self.options.wait_for_consumers;
            let ok = self.publisher.as_mut().is_some_and(|p| p.wait_for_subscribers(n, self.options.wait_timeout));
            if !ok {
                eprintln!(
                    "warning: fewer than {n} live consumer(s) subscribed within {:.1} s; running anyway",
                    self.options.wait_timeout.as_secs_f64()
                );
            }
        }
        Ok(())
    }

    fn sample(&mut self, seq: u64, row: &[f64], profiles: Option<&[Vec<f64>]>) -> anyhow::Result<()> {
        if let Some(p) = self.publisher.as_mut()
            && let Err(e) = p.publish(seq, row, profiles) {
                self.warn(e.to_string());
            }
        Ok(())
    }

    fn finished(&mut self, summary: &Summary) -> anyhow::Result<()> {
        // The exact text `run_with_sink` writes to summary.json.
        let text = serde_json::to_string_pretty(summary)? + "\n";
        if let Some(p) = self.publisher.as_mut()
            && let Err(e) = p.finish(&summary.status, summary.error.clone(), &text) {
                self.warn(e.to_string());
            }
        Ok(())
    }
}

/// [`crate::run::run_scenario`] with live publication (`sinew run` without
/// `--no-publish`). Returns the report and the run id that was published.
pub fn run_scenario_published(path: &Path, options: &RunOptions, live: LiveOptions) -> anyhow::Result<(RunReport, String)> {
    let (scenario, model) = crate::run::load(path)?;
    if let Some(id) = &live.run_id {
        sinew_live::protocol::validate_run_id(id).map_err(|e| anyhow::anyhow!("--run-id: {e}"))?;
    }
    let mut sink = LiveSink::new(path, &scenario, &model, live);
    let id = sink.run_id().to_string();
    {
        use std::io::IsTerminal;
        if options.progress && std::io::stderr().is_terminal() {
            eprintln!("publishing live as run `{id}`");
        }
    }
    let report = crate::run::run_with_sink(path, &scenario, &model, options, Some(&mut sink))?;
    Ok((report, id))
}

/// The run id given, or the only live run (for consumers started without one).
pub fn pick_run(id: Option<String>, wait: std::time::Duration) -> anyhow::Result<String> {
    if let Some(id) = id {
        return Ok(id);
    }
    // No id: wait up to `wait` for a run to appear (a consumer started first).
    let deadline = std::time::Instant::now() + wait;
    let alive = loop {
        let alive: Vec<_> = sinew_live::list_runs()?.into_iter().filter(|r| r.alive).collect();
        if !alive.is_empty() || std::time::Instant::now() >= deadline {
            break alive;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    match alive.as_slice() {
        [one] => Ok(one.run_id.clone()),
        [] => anyhow::bail!("no running simulation appeared within {:.1} s; give a run id", wait.as_secs_f64()),
        many => anyhow::bail!(
            "{} running simulations ({}); give a run id",
            many.len(),
            many.iter().map(|r| r.run_id.as_str()).collect::<Vec<_>>().join(", ")
        ),
    }
}
