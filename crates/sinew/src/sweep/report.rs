//! `sinew sweep report`: every metric against every parameter (PNG), the
//! parameters ranked by Spearman's ρ with bootstrap intervals (PNG and CSV)
//! and a Markdown summary, in `<study folder>/report/`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::Context;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use sinew_study::stats::{Correlation, spearman_bootstrap};
use sinew_study::{COMPLETED, Table};

/// Font family of the report's figures (the runner's embedded DejaVu Sans).
const FONT: &str = "sinew-report";
static FONT_DATA: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static FONT_INIT: Once = Once::new();

fn ensure_font() {
    FONT_INIT.call_once(|| {
        let _ = register_font(FONT, FontStyle::Normal, FONT_DATA);
    });
}

/// Confidence level of the intervals.
pub const LEVEL: f64 = 0.95;
/// Rows of the sensitivity chart.
const CHART_ROWS: usize = 20;

/// One parameter's rank correlation with one metric.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    /// Metric column.
    pub metric: String,
    /// Parameter column.
    pub parameter: String,
    /// ρ and its interval.
    pub correlation: Correlation,
}

/// Metrics worth a figure: not a time or a position of a peak, with at least
/// three distinct values among the completed runs.
pub fn report_metrics(table: &Table) -> Vec<String> {
    let done: Vec<usize> = (0..table.rows.len()).filter(|&i| table.rows[i].status == COMPLETED).collect();
    table
        .metrics
        .iter()
        .filter(|m| !m.ends_with(".time") && !m.ends_with(".x"))
        .filter(|m| {
            let col = table.column(m).unwrap_or_default();
            let mut v: Vec<f64> = done.iter().map(|&i| col[i]).filter(|x| x.is_finite()).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v.len() >= 3
        })
        .cloned()
        .collect()
}

/// The completed runs' (parameter, metric) pairs, both finite.
fn pairs(table: &Table, parameter: &str, metric: &str) -> (Vec<f64>, Vec<f64>) {
    let (x, y) = (table.column(parameter).unwrap_or_default(), table.column(metric).unwrap_or_default());
    table.rows.iter().enumerate().filter(|(i, r)| r.status == COMPLETED && x[*i].is_finite() && y[*i].is_finite()).map(|(i, _)| (x[i], y[i])).unzip()
}

/// Every (metric, parameter) correlation, ranked by |ρ| (largest first; ties
/// by metric, then parameter, so the order is reproducible). Pair k's
/// bootstrap uses seed `seed + k`.
pub fn sensitivities(table: &Table, metrics: &[String], resamples: usize, seed: u64) -> Vec<Sensitivity> {
    let mut out = Vec::new();
    for m in metrics {
        for p in &table.parameters {
            let (x, y) = pairs(table, p, m);
            let k = out.len() as u64;
            let c = spearman_bootstrap(&x, &y, resamples, LEVEL, seed.wrapping_add(k));
            if c.rho.is_finite() {
                out.push(Sensitivity { metric: m.clone(), parameter: p.clone(), correlation: c });
            }
        }
    }
    out.sort_by(|a, b| b.correlation.rho.abs().total_cmp(&a.correlation.rho.abs()).then_with(|| a.metric.cmp(&b.metric)).then_with(|| a.parameter.cmp(&b.parameter)));
    out
}

fn draw_err(file: &Path) -> impl Fn(String) -> anyhow::Error + '_ {
    move |e| anyhow::anyhow!("plot {}: {e}", file.display())
}

/// Range with a margin; a single value gets ±1 (or ±10 %).
fn padded(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else if lo != 0.0 { 0.1 * lo.abs() } else { 1.0 };
    (lo - pad, hi + pad)
}

/// A file name from a column name.
fn file_stem(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '_' || c == '-' { c } else { '_' }).collect()
}

/// One PNG: the metric against each parameter, a panel each (completed runs).
fn metric_figure(table: &Table, metric: &str, file: &Path) -> anyhow::Result<()> {
    let err = draw_err(file);
    let n = table.parameters.len().max(1);
    let cols = n.min(3);
    let rows = n.div_ceil(cols);
    let root = BitMapBackend::new(file, (450 * cols as u32, 380 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    for (panel, p) in root.split_evenly((rows, cols)).iter().zip(&table.parameters) {
        let (x, y) = pairs(table, p, metric);
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .caption(metric, (FONT, 15))
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(padded(x.iter().copied()).0..padded(x.iter().copied()).1, padded(y.iter().copied()).0..padded(y.iter().copied()).1)
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(p.as_str())
            .x_labels(5)
            .y_labels(6)
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 12))
            .x_label_formatter(&|v| format!("{v:.3e}"))
            .y_label_formatter(&|v| format!("{v:.3e}"))
            .draw()
            .map_err(|e| err(e.to_string()))?;
        chart
            .draw_series(x.iter().zip(&y).map(|(&a, &b)| Circle::new((a, b), 3, RGBColor(31, 119, 180).filled())))
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// The ranked chart: ρ as bars, the interval as whiskers, the largest |ρ| on top.
fn sensitivity_figure(ranked: &[Sensitivity], file: &Path) -> anyhow::Result<()> {
    let err = draw_err(file);
    let shown = &ranked[..ranked.len().min(CHART_ROWS)];
    let n = shown.len().max(1);
    let root = BitMapBackend::new(file, (1100, 120 + 32 * n as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let (labels, plot) = root.split_horizontally(480);
    let mut chart = ChartBuilder::on(&plot)
        .margin(12)
        .caption(format!("Spearman rank correlation, {:.0} % bootstrap intervals", LEVEL * 100.0), (FONT, 16))
        .x_label_area_size(40)
        .build_cartesian_2d(-1.05f64..1.05f64, 0f64..n as f64)
        .map_err(|e| err(e.to_string()))?;
    chart.configure_mesh().disable_y_mesh().y_labels(0).x_labels(11).label_style((FONT, 12)).x_desc("ρ").axis_desc_style((FONT, 13)).draw().map_err(|e| err(e.to_string()))?;
    let row_y = |i: usize| (n - 1 - i) as f64;
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    chart
        .draw_series(shown.iter().enumerate().map(|(i, s)| {
            let y = row_y(i);
            let c = if s.correlation.rho >= 0.0 { blue } else { red };
            Rectangle::new([(0.0, y + 0.2), (s.correlation.rho, y + 0.8)], c.mix(0.7).filled())
        }))
        .map_err(|e| err(e.to_string()))?;
    chart
        .draw_series(shown.iter().enumerate().filter(|(_, s)| s.correlation.low.is_finite()).map(|(i, s)| {
            let y = row_y(i) + 0.5;
            PathElement::new(vec![(s.correlation.low, y), (s.correlation.high, y)], BLACK.stroke_width(2))
        }))
        .map_err(|e| err(e.to_string()))?;
    // Row labels beside the chart, aligned with the rows (same vertical margins).
    let (_, h) = labels.dim_in_pixel();
    let (top, bottom) = (12 + 30, 12 + 40);
    let step = (h as i32 - top - bottom) as f64 / n as f64;
    for (i, s) in shown.iter().enumerate() {
        let y = top + ((i as f64 + 0.5) * step) as i32 - 7;
        let text = format!("{} ← {}", s.metric, s.parameter);
        labels.draw(&Text::new(text, (8, y), (FONT, 13))).map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// Writes `report/`: `<metric>.png` per metric, `sensitivity.png`,
/// `sensitivity.csv` and `report.md`; returns a few lines for the terminal.
pub fn report(dir: &Path, resamples: usize, seed: u64) -> anyhow::Result<String> {
    ensure_font();
    let manifest = super::Manifest::read(dir)?;
    let table = super::read_table(dir)?;
    let out = dir.join("report");
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let metrics = report_metrics(&table);
    let mut figures: Vec<PathBuf> = Vec::new();
    for m in &metrics {
        let f = out.join(format!("{}.png", file_stem(m)));
        metric_figure(&table, m, &f)?;
        figures.push(f);
    }
    let ranked = sensitivities(&table, &metrics, resamples, seed);
    let chart = out.join("sensitivity.png");
    sensitivity_figure(&ranked, &chart)?;
    let mut csv = String::from("metric,parameter,rho,low,high,n\n");
    for s in &ranked {
        let c = &s.correlation;
        let _ = writeln!(csv, "{},{},{},{},{},{}", s.metric, s.parameter, sinew_study::number(c.rho), sinew_study::number(c.low), sinew_study::number(c.high), c.n);
    }
    std::fs::write(out.join("sensitivity.csv"), csv)?;
    let md = markdown(&manifest, &table, &ranked, &figures, resamples, seed);
    std::fs::write(out.join("report.md"), &md)?;
    Ok(format!("report: {} figures, {} correlations in {}\n", figures.len() + 1, ranked.len(), out.display()))
}

fn markdown(manifest: &super::Manifest, table: &Table, ranked: &[Sensitivity], figures: &[PathBuf], resamples: usize, seed: u64) -> String {
    let done = table.rows.iter().filter(|r| r.status == COMPLETED).count();
    let mut s = format!("# Study `{}`\n\nStudy file `{}`: {} runs in the table, {done} completed, {} failed.\n\n", manifest.name, manifest.study, table.rows.len(), table.rows.len() - done);
    s += "## Parameters\n\n| parameter | min | max |\n|---|---|---|\n";
    for p in &table.parameters {
        let v = table.column(p).unwrap_or_default();
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        let _ = writeln!(s, "| `{p}` | {} | {} |", sinew_study::number(lo), sinew_study::number(hi));
    }
    let _ = write!(
        s,
        "\n## Sensitivity\n\nSpearman's rank correlation ρ between each parameter and each metric over the completed runs, with {:.0} % percentile-bootstrap intervals ({resamples} resamples, seed {seed}); largest |ρ| first (all pairs in `sensitivity.csv`, chart `sensitivity.png`).\n\n| metric | parameter | ρ | {:.0} % interval | n |\n|---|---|---|---|---|\n",
        LEVEL * 100.0,
        LEVEL * 100.0
    );
    for x in ranked.iter().take(CHART_ROWS) {
        let c = &x.correlation;
        let _ = writeln!(s, "| `{}` | `{}` | {:.3} | [{:.3}, {:.3}] | {} |", x.metric, x.parameter, c.rho, c.low, c.high, c.n);
    }
    let failed: Vec<String> = table.rows.iter().filter(|r| r.status != COMPLETED).map(|r| format!("- run {}: {}", r.index, r.error.as_deref().unwrap_or("?"))).collect();
    if !failed.is_empty() {
        s += "\n## Failed runs\n\n";
        s += &failed.join("\n");
        s += "\n";
    }
    s += "\n## Figures\n\n";
    for f in figures {
        let name = f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let _ = writeln!(s, "- [{name}]({name})");
    }
    s
}
