//! `output_format: parquet | both`: the Parquet files hold the CSV files' columns
//! and values bit for bit, read back with the `parquet` crate's own Arrow reader
//! (the reader pandas and polars share the format with), independent of the writer's
//! buffering and row groups.

use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::{Array, Float64Array, RecordBatch, StringArray};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenarios/<name>.yaml` shortened to `duration`, with `output_format: <format>`, in `dir`.
fn scenario(dir: &Path, name: &str, duration: f64, format: &str) -> PathBuf {
    let text = std::fs::read_to_string(repo().join(format!("scenarios/{name}.yaml"))).unwrap();
    let models = repo().join("models").canonicalize().unwrap();
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with("duration:") {
            out += &format!("duration: {duration}\noutput_format: {format}\n");
        } else {
            out += &line.replace("../models", &models.display().to_string());
            out.push('\n');
        }
    }
    let p = dir.join(format!("{name}.yaml"));
    std::fs::write(&p, out).unwrap();
    p
}

fn run(path: &Path, out: &Path) {
    let options = sinew::run::RunOptions { out_dir: out.to_path_buf(), plots: false, progress: false };
    sinew::run::run_scenario(path, &options).expect("runs");
}

/// The CSV file as header and rows of fields.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|rec| rec.unwrap().iter().map(String::from).collect()).collect();
    (header, rows)
}

/// The Parquet file's batches, through the Arrow reader.
fn read_parquet(path: &Path) -> Vec<RecordBatch> {
    let reader = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap().build().unwrap();
    reader.map(|b| b.unwrap()).collect()
}

/// Every Parquet column equals the CSV column of the same name and position:
/// numbers bit for bit (the CSV's shortest round-trip decimals parse to the run's
/// exact `f64`), text exactly; same row count; every field has a unit.
fn assert_same(csv: &Path, parquet: &Path) {
    let (header, rows) = read_csv(csv);
    let batches = read_parquet(parquet);
    let schema = batches[0].schema();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(names, header, "{}: column names", parquet.display());
    for f in schema.fields() {
        assert!(f.metadata().contains_key("unit"), "{}: no unit", f.name());
    }
    let n_rows: usize = batches.iter().map(|b| b.num_rows()).sum();
    assert_eq!(n_rows, rows.len(), "{}: rows", parquet.display());
    let mut r = 0;
    for b in &batches {
        for i in 0..b.num_rows() {
            for (c, col) in b.columns().iter().enumerate() {
                let text = &rows[r][c];
                if let Some(a) = col.as_any().downcast_ref::<Float64Array>() {
                    let want: f64 = text.parse().unwrap();
                    assert_eq!(a.value(i).to_bits(), want.to_bits(), "{}: row {r}, column {}: {} vs CSV {text}", parquet.display(), header[c], a.value(i));
                } else {
                    let a = col.as_any().downcast_ref::<StringArray>().expect("Float64 or Utf8");
                    assert_eq!(a.value(i), text, "{}: row {r}, column {}", parquet.display(), header[c]);
                }
            }
            r += 1;
        }
    }
}

#[test]
fn parquet_holds_the_csv_values_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    // Two flexible links (the `link` text column takes both names), drives, contacts off;
    // 0.3 s at 2 ms: 151 rows, 7 profile times of 69 + 29 stations.
    let both = dir.path().join("both");
    run(&scenario(dir.path(), "arm_reach_load", 0.3, "both"), &both);
    for stem in ["timeseries", "strain_profiles"] {
        assert_same(&both.join(format!("{stem}.csv")), &both.join(format!("{stem}.parquet")));
    }
    // Parquet alone: no CSV, the same Parquet bytes as beside the CSV.
    let parquet = dir.path().join("parquet");
    run(&scenario(dir.path(), "arm_reach_load", 0.3, "parquet"), &parquet);
    assert!(!parquet.join("timeseries.csv").exists() && !parquet.join("strain_profiles.csv").exists());
    for stem in ["timeseries", "strain_profiles"] {
        let f = format!("{stem}.parquet");
        assert!(std::fs::read(both.join(&f)).unwrap() == std::fs::read(parquet.join(&f)).unwrap(), "{f} differs");
    }
}

#[test]
fn parquet_spans_several_row_groups() {
    // 9 s at 1 ms: 9001 rows, more than one row group (`sinew::columnar::ROW_GROUP`, 8192).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    run(&scenario(dir.path(), "forearm_ballistic", 9.0, "both"), &out);
    let batches = read_parquet(&out.join("timeseries.parquet"));
    let meta = ParquetRecordBatchReaderBuilder::try_new(File::open(out.join("timeseries.parquet")).unwrap()).unwrap().metadata().clone();
    assert!(meta.num_row_groups() >= 2, "{} row groups", meta.num_row_groups());
    assert!(!batches.is_empty());
    assert_same(&out.join("timeseries.csv"), &out.join("timeseries.parquet"));
}
