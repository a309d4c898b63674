//! The [`SampleSink`] of a run started from Python: keeps every output
//! sample in memory, column by column (the vectors become NumPy arrays
//! without a copy), forwards samples to the live publisher when publishing,
//! and checks for Ctrl-C.

use std::time::{Duration, Instant};

use pyo3::prelude::*;
use sinew::live::LiveSink;
use sinew::run::{SampleSink, Summary};
use sinew::sample::Layout;

/// How often a run looks for a pending Python signal (Ctrl-C) [wall time].
pub const SIGNAL_CHECK: Duration = Duration::from_millis(50);

/// The message a run interrupted by a signal fails with.
pub const INTERRUPTED: &str = "interrupted from Python (KeyboardInterrupt or another signal)";

/// A run's samples, as collected.
#[derive(Debug, Default)]
pub struct Collected {
    /// The layout (`started`).
    pub layout: Option<Layout>,
    /// One vector per column of `timeseries.csv`, `time` first.
    pub columns: Vec<Vec<f64>>,
    /// Times of the profile samples [s].
    pub profile_times: Vec<f64>,
    /// Per flexible link: its profiles one after the other (each
    /// `stations × profile_fields` values, station after station).
    pub profiles: Vec<Vec<f64>>,
}

/// Live forwarding at the scenario's own `publish_interval` (the collector
/// itself receives every sample).
pub struct Forward {
    sink: LiveSink,
    interval: f64,
    /// Forward every sample (`publish_interval` = `output_interval`, as `sinew run`).
    all: bool,
    next: f64,
    seq: u64,
    /// The last sample received if it was not forwarded (the final sample is always published).
    held: Option<(Vec<f64>, Option<Vec<Vec<f64>>>)>,
}

impl Forward {
    /// Forwards to `sink` every `publish_interval` of simulated time (every
    /// sample when it is not above `output_interval`, as `sinew run` does).
    pub fn new(sink: LiveSink, publish_interval: f64, output_interval: f64) -> Self {
        let all = publish_interval <= output_interval * (1.0 + 1e-9);
        Forward { sink, interval: publish_interval, all, next: 0.0, seq: 0, held: None }
    }

    /// The run id published.
    pub fn run_id(&self) -> String {
        self.sink.run_id().to_string()
    }

    fn sample(&mut self, row: &[f64], profiles: Option<&[Vec<f64>]>) -> anyhow::Result<()> {
        let t = row[0];
        // The rule of `sinew run`: a sample at or past the next publication time.
        if self.all || t >= self.next - 1e-9 * self.interval {
            self.sink.sample(self.seq, row, profiles)?;
            self.seq += 1;
            self.next = ((t / self.interval + 1e-9).floor() + 1.0) * self.interval;
            self.held = None;
        } else {
            self.held = Some((row.to_vec(), profiles.map(<[Vec<f64>]>::to_vec)));
        }
        Ok(())
    }

    fn finish(&mut self, summary: &Summary) -> anyhow::Result<()> {
        if let Some((row, profiles)) = self.held.take() {
            self.sink.sample(self.seq, &row, profiles.as_deref())?;
            self.seq += 1;
        }
        self.sink.finished(summary)
    }
}

/// The sink: see the module documentation.
pub struct Collector {
    /// What has been collected.
    pub data: Collected,
    /// Live forwarding, when publishing.
    pub forward: Option<Forward>,
    /// The pending signal's exception, once one interrupted the run.
    pub interrupted: Option<PyErr>,
    last_check: Instant,
}

impl Collector {
    /// A collector, forwarding to `forward` if given.
    pub fn new(forward: Option<Forward>) -> Self {
        Collector { data: Collected::default(), forward, interrupted: None, last_check: Instant::now() }
    }

    /// Every [`SIGNAL_CHECK`], take the GIL and run Python's signal handlers;
    /// an exception from them (KeyboardInterrupt) stops the run.
    fn check_signals(&mut self) -> anyhow::Result<()> {
        if self.last_check.elapsed() < SIGNAL_CHECK {
            return Ok(());
        }
        self.last_check = Instant::now();
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.interrupted = Some(e);
            anyhow::bail!(INTERRUPTED);
        }
        Ok(())
    }
}

impl SampleSink for Collector {
    fn started(&mut self, layout: &Layout) -> anyhow::Result<()> {
        self.data.columns = vec![Vec::new(); layout.header.len()];
        self.data.profiles = vec![Vec::new(); layout.links.len()];
        self.data.layout = Some(layout.clone());
        self.last_check = Instant::now();
        if let Some(f) = self.forward.as_mut() {
            f.sink.started(layout)?;
        }
        Ok(())
    }

    fn sample(&mut self, _seq: u64, row: &[f64], profiles: Option<&[Vec<f64>]>) -> anyhow::Result<()> {
        for (c, &v) in self.data.columns.iter_mut().zip(row) {
            c.push(v);
        }
        if let Some(p) = profiles {
            self.data.profile_times.push(row[0]);
            for (all, one) in self.data.profiles.iter_mut().zip(p) {
                all.extend_from_slice(one);
            }
        }
        if let Some(f) = self.forward.as_mut() {
            f.sample(row, profiles)?;
        }
        self.check_signals()
    }

    fn finished(&mut self, summary: &Summary) -> anyhow::Result<()> {
        match self.forward.as_mut() {
            Some(f) => f.finish(summary),
            None => Ok(()),
        }
    }
}
