//! The results table: CSV round trip, Parquet read back by the parquet
//! crate's own reader, metrics from a summary.

use sinew_study::{RunResult, Table, metrics_from_summary};

fn results() -> Vec<RunResult> {
    let r = |index: usize, status: &str, metrics: Vec<(&str, f64)>| RunResult {
        index,
        hash: format!("{index:064x}"),
        values: vec![index as f64 * 0.1, 1e10 + index as f64],
        status: status.into(),
        error: (status == "failed").then(|| "integration failed at t = 0.1 s: step size underflow, \"quoted\", comma".into()),
        metrics: metrics.into_iter().map(|(n, v)| (n.to_string(), v)).collect(),
        wall_time: 0.25,
    };
    vec![
        r(2, "completed", vec![("a", 1.0), ("b", 3.0e-7)]),
        r(0, "completed", vec![("a", 0.1 + 0.2), ("b", -2.5)]),
        r(1, "failed", vec![("a", f64::MAX)]),
    ]
}

#[test]
fn table_sorts_by_run_and_round_trips_through_csv() {
    let params = vec!["model.x".to_string(), "scenario.y".to_string()];
    let t = Table::from_results(&params, &results());
    assert_eq!(t.rows.iter().map(|r| r.index).collect::<Vec<_>>(), vec![0, 1, 2]);
    assert_eq!(t.metrics, vec!["a", "b"]);
    assert_eq!(t.rows[1].metrics, vec![Some(f64::MAX), None], "a failed run is a row, its missing metric empty");
    let csv = t.to_csv();
    let back = Table::from_csv(&csv, 2, std::path::Path::new("runs.csv")).unwrap();
    assert_eq!(back, t, "every number round-trips bit for bit:\n{csv}");
    assert!(csv.lines().next().unwrap() == "run,hash,status,error,model.x,scenario.y,a,b");
}

#[test]
fn parquet_reads_back_the_same_values() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let params = vec!["model.x".to_string(), "scenario.y".to_string()];
    let t = Table::from_results(&params, &results());
    let bytes = t.to_parquet().unwrap();
    assert_eq!(bytes, t.to_parquet().unwrap(), "deterministic bytes");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("runs.parquet");
    std::fs::write(&file, &bytes).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&file).unwrap()).unwrap().build().unwrap();
    let batches: Vec<_> = reader.map(Result::unwrap).collect();
    let b = &batches[0];
    assert_eq!(b.num_rows(), 3);
    let names: Vec<String> = b.schema().fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(names, ["run", "hash", "status", "error", "model.x", "scenario.y", "a", "b"]);
    use arrow_array::Array;
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float64Type, UInt64Type};
    assert_eq!(b.column(0).as_primitive::<UInt64Type>().values().to_vec(), vec![0, 1, 2]);
    let a = b.column(6).as_primitive::<Float64Type>();
    assert_eq!((a.value(0), a.value(1), a.value(2)), (0.1 + 0.2, f64::MAX, 1.0));
    let bcol = b.column(7).as_primitive::<Float64Type>();
    assert!(bcol.is_null(1) && bcol.value(2) == 3.0e-7);
    assert!(b.column(3).as_string::<i32>().is_null(0));
}

#[test]
fn metrics_from_a_summary() {
    let s: serde_json::Value = serde_json::from_str(
        r#"{"status":"completed","end_time":1.5,
        "peak_strain":[{"link":"forearm","max_principal_strain":{"value":0.0035,"time":0.824,"x":0.0,"angle":0.0},
          "min_principal_strain":{"value":-0.0035,"time":0.824,"x":0.0},"max_von_mises":{"value":6.0e7,"time":0.824,"x":0.0},
          "curvature_strain":{"value":0.0037,"time":0.827,"x":0.0},"yield_strain":0.008,"yield_exceeded":false}],
        "peak_tendon_strain":[{"muscle":"biceps","strain":{"value":0.031,"time":0.09},"force":570.2}],
        "energy_split":{"bone":0.03,"tendon":0.1},
        "contacts":[{"peak_normal_force":10.0,"peak_time":0.2,"impulse":1.0},{"peak_normal_force":30.0,"peak_time":0.3,"impulse":2.0}],
        "integrator":{"stats":{"accepted_steps":10,"rejected_steps":1,"rhs_evaluations":30}}}"#,
    )
    .unwrap();
    let m = metrics_from_summary(&s);
    let get = |n: &str| m.iter().find(|(k, _)| k == n).map(|(_, v)| *v);
    assert_eq!(get("forearm.max_principal_strain"), Some(0.0035));
    assert_eq!(get("forearm.max_von_mises.time"), Some(0.824));
    assert_eq!(get("forearm.yield_exceeded"), Some(0.0));
    assert_eq!(get("biceps.tendon_strain"), Some(0.031));
    assert_eq!(get("biceps.tendon_force"), Some(570.2));
    assert_eq!(get("energy.tendon"), Some(0.1));
    assert_eq!((get("contact.episodes"), get("contact.peak_normal_force"), get("contact.peak_normal_force.time"), get("contact.impulse")), (Some(2.0), Some(30.0), Some(0.3), Some(3.0)));
    assert_eq!(get("steps"), Some(10.0));
}
