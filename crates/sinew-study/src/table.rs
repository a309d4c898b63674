//! Run results (`runs/<hash>/result.json`) and the study's table of them
//! (`runs.csv`, `runs.parquet`; wall times apart in `timing.csv`).

use std::path::Path;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::error::StudyError;

/// Status of a run that finished its integration.
pub const COMPLETED: &str = "completed";
/// Status of a run that failed (its error says why).
pub const FAILED: &str = "failed";

/// One run's result, written atomically to `runs/<hash>/result.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Run index in the design.
    pub index: usize,
    /// The run's hash (`Study::resolve`).
    pub hash: String,
    /// Parameter values, in the study's order.
    pub values: Vec<f64>,
    /// [`COMPLETED`] or [`FAILED`].
    pub status: String,
    /// The failure, if any.
    pub error: Option<String>,
    /// Metrics from the run's summary (`metrics_from_summary`).
    pub metrics: Vec<(String, f64)>,
    /// Wall-clock time of the run [s] (not reproducible).
    pub wall_time: f64,
}

impl RunResult {
    /// Reads a `result.json`; `None` when it is missing, unreadable or not a result.
    pub fn read(path: &Path) -> Option<RunResult> {
        serde_json::from_slice(&std::fs::read(path).ok()?).ok()
    }

    /// Writes `path` atomically: to a temporary file beside it, then renamed over it.
    pub fn write_atomic(&self, path: &Path) -> Result<(), StudyError> {
        let text = serde_json::to_string_pretty(self).expect("results serialize") + "\n";
        write_atomic(path, text.as_bytes())
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename, so a
/// reader (or a run killed midway) sees the old file or the new, never part.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StudyError> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| StudyError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| StudyError::io(path, e))
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Run index.
    pub index: usize,
    /// Run hash.
    pub hash: String,
    /// `completed` or `failed`.
    pub status: String,
    /// Error message of a failed run.
    pub error: Option<String>,
    /// Parameter values.
    pub values: Vec<f64>,
    /// Metric values (`None`: the run has no such metric).
    pub metrics: Vec<Option<f64>>,
}

/// The results table: one row per run, sorted by run index. Every column is
/// reproducible (wall times are in [`Timing`], apart).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Parameter column names (the study's paths).
    pub parameters: Vec<String>,
    /// Metric column names.
    pub metrics: Vec<String>,
    /// Rows, by run index.
    pub rows: Vec<Row>,
}

/// Fixed leading columns of `runs.csv` and `runs.parquet`.
pub const ID_COLUMNS: [&str; 4] = ["run", "hash", "status", "error"];

impl Table {
    /// The table of `results` (any order; sorted here by index). Metric
    /// columns: every metric name, in order of first appearance going
    /// through the runs by index.
    pub fn from_results(parameters: &[String], results: &[RunResult]) -> Table {
        let mut sorted: Vec<&RunResult> = results.iter().collect();
        sorted.sort_by_key(|r| r.index);
        let mut metrics: Vec<String> = Vec::new();
        for r in &sorted {
            for (name, _) in &r.metrics {
                if !metrics.contains(name) {
                    metrics.push(name.clone());
                }
            }
        }
        let rows = sorted
            .iter()
            .map(|r| Row {
                index: r.index,
                hash: r.hash.clone(),
                status: r.status.clone(),
                error: r.error.clone(),
                values: r.values.clone(),
                metrics: metrics.iter().map(|m| r.metrics.iter().find(|(n, _)| n == m).map(|(_, v)| *v)).collect(),
            })
            .collect();
        Table { parameters: parameters.to_vec(), metrics, rows }
    }

    /// The column `name` (parameter or metric) as numbers, NaN where absent.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        if let Some(k) = self.parameters.iter().position(|p| p == name) {
            return Some(self.rows.iter().map(|r| r.values[k]).collect());
        }
        let k = self.metrics.iter().position(|m| m == name)?;
        Some(self.rows.iter().map(|r| r.metrics[k].unwrap_or(f64::NAN)).collect())
    }

    /// The CSV text: header, then one line per row; numbers in shortest
    /// round-trip form, an absent metric as an empty field.
    pub fn to_csv(&self) -> String {
        let mut w = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
        let header: Vec<&str> = ID_COLUMNS.iter().copied().chain(self.parameters.iter().map(String::as_str)).chain(self.metrics.iter().map(String::as_str)).collect();
        w.write_record(&header).expect("in memory");
        for r in &self.rows {
            let mut rec = vec![r.index.to_string(), r.hash.clone(), r.status.clone(), r.error.clone().unwrap_or_default()];
            rec.extend(r.values.iter().map(|&v| number(v)));
            rec.extend(r.metrics.iter().map(|m| m.map(number).unwrap_or_default()));
            w.write_record(&rec).expect("in memory");
        }
        String::from_utf8(w.into_inner().expect("in memory")).expect("UTF-8 in, UTF-8 out")
    }

    /// Parses what [`Table::to_csv`] writes; `parameters` says how many
    /// columns after the fixed ones are parameters.
    pub fn from_csv(text: &str, parameters: usize, file: &Path) -> Result<Table, StudyError> {
        let bad = |m: String| StudyError::Table { file: file.to_path_buf(), message: m };
        let mut rd = csv::ReaderBuilder::new().from_reader(text.as_bytes());
        let header: Vec<String> = rd.headers().map_err(|e| bad(e.to_string()))?.iter().map(str::to_string).collect();
        if header.len() < ID_COLUMNS.len() + parameters || header[..4] != ID_COLUMNS {
            return Err(bad(format!("expected columns {} and {parameters} parameters, found {}", ID_COLUMNS.join(", "), header.join(", "))));
        }
        let p_names = header[4..4 + parameters].to_vec();
        let m_names = header[4 + parameters..].to_vec();
        let mut rows = Vec::new();
        for (line, rec) in rd.records().enumerate() {
            let rec = rec.map_err(|e| bad(e.to_string()))?;
            let num = |s: &str| s.parse::<f64>().map_err(|_| bad(format!("row {}: expected a number, found `{s}`", line + 1)));
            let index = rec[0].parse().map_err(|_| bad(format!("row {}: expected a run index, found `{}`", line + 1, &rec[0])))?;
            let values = (4..4 + parameters).map(|k| num(&rec[k])).collect::<Result<_, _>>()?;
            let metrics = (4 + parameters..rec.len()).map(|k| if rec[k].is_empty() { Ok(None) } else { num(&rec[k]).map(Some) }).collect::<Result<_, _>>()?;
            rows.push(Row { index, hash: rec[1].to_string(), status: rec[2].to_string(), error: Some(rec[3].to_string()).filter(|e| !e.is_empty()), values, metrics });
        }
        Ok(Table { parameters: p_names, metrics: m_names, rows })
    }

    /// The Parquet file: `run` (UInt64), `hash`, `status` (Utf8), `error`
    /// (Utf8, null when none), each parameter and metric (Float64, a metric
    /// null when absent). Snappy-compressed, one row group.
    pub fn to_parquet(&self) -> Result<Vec<u8>, String> {
        use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
        use arrow_schema::{DataType, Field, Schema};
        let mut fields = vec![
            Field::new("run", DataType::UInt64, false),
            Field::new("hash", DataType::Utf8, false),
            Field::new("status", DataType::Utf8, false),
            Field::new("error", DataType::Utf8, true),
        ];
        let mut columns: Vec<ArrayRef> = vec![
            Arc::new(UInt64Array::from_iter_values(self.rows.iter().map(|r| r.index as u64))),
            Arc::new(StringArray::from_iter_values(self.rows.iter().map(|r| r.hash.as_str()))),
            Arc::new(StringArray::from_iter_values(self.rows.iter().map(|r| r.status.as_str()))),
            Arc::new(StringArray::from_iter(self.rows.iter().map(|r| r.error.as_deref()))),
        ];
        for (k, p) in self.parameters.iter().enumerate() {
            fields.push(Field::new(p, DataType::Float64, false));
            columns.push(Arc::new(Float64Array::from_iter_values(self.rows.iter().map(|r| r.values[k]))));
        }
        for (k, m) in self.metrics.iter().enumerate() {
            fields.push(Field::new(m, DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from_iter(self.rows.iter().map(|r| r.metrics[k]))));
        }
        let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), columns).map_err(|e| e.to_string())?;
        let props = parquet::file::properties::WriterProperties::builder().set_compression(parquet::basic::Compression::SNAPPY).build();
        let mut out = Vec::new();
        let mut w = parquet::arrow::ArrowWriter::try_new(&mut out, batch.schema(), Some(props)).map_err(|e| e.to_string())?;
        w.write(&batch).map_err(|e| e.to_string())?;
        w.close().map_err(|e| e.to_string())?;
        Ok(out)
    }

    /// Writes `runs.csv` and `runs.parquet` into `dir`, each atomically.
    pub fn write(&self, dir: &Path) -> Result<(), StudyError> {
        write_atomic(&dir.join(CSV_FILE), self.to_csv().as_bytes())?;
        let pq = self.to_parquet().map_err(|m| StudyError::Table { file: dir.join(PARQUET_FILE), message: m })?;
        write_atomic(&dir.join(PARQUET_FILE), &pq)
    }
}

/// The table's CSV file in a study folder.
pub const CSV_FILE: &str = "runs.csv";
/// The table's Parquet file in a study folder.
pub const PARQUET_FILE: &str = "runs.parquet";
/// The wall times' file in a study folder.
pub const TIMING_FILE: &str = "timing.csv";

/// Wall times per run (`timing.csv`: `run,hash,wall_time`), the one
/// non-reproducible output, kept out of the table so the table is bitwise
/// the same whatever the number of workers or machines.
pub fn timing_csv(results: &[RunResult]) -> String {
    let mut sorted: Vec<&RunResult> = results.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let mut s = String::from("run,hash,wall_time\n");
    for r in sorted {
        s += &format!("{},{},{}\n", r.index, r.hash, number(r.wall_time));
    }
    s
}

/// A number in shortest round-trip form (exponent form when very small or large).
pub fn number(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) { format!("{x:e}") } else { format!("{x}") }
}
