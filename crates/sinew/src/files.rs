//! The files a run writes: `timeseries.csv` and `strain_profiles.csv`, row by
//! row and flushed at the end, so a failed run keeps what it computed. The
//! same writer serves `sinew run` and any process that receives the samples.
//!
//! Headers go through the `csv` crate (quoting names); numeric rows are
//! written directly (numbers never need quoting) with the shortest decimal that
//! round-trips exactly (Ryu), so values are bit-exact.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::Context;

use sinew_scenario::OutputFormat;

use crate::columnar::{Kind, ParquetOut};
use crate::sample::Layout;
use crate::stress;

/// Unit of a `strain_profiles` column (see `docs/outputs.md`).
pub fn profile_unit(name: &str) -> &'static str {
    match name {
        "time" => "s",
        "x" => "m",
        "curvature" => "1/m",
        "curvature_stress" | "von_mises_stress" => "Pa",
        "axial_force" | "shear_force_b" | "shear_force_n" => "N",
        "torque" | "bending_moment_b" | "bending_moment_n" => "N m",
        n if n.ends_with("_angle") => "rad",
        _ => "-",
    }
}

/// Header of `strain_profiles.csv`.
pub fn profile_header() -> Vec<&'static str> {
    let mut h = vec!["time", "link", "x", "curvature", "curvature_strain", "curvature_stress"];
    h.extend_from_slice(&stress::PROFILE_FIELDS[1..]);
    h
}

/// Writes the two files of a run: CSV, Parquet ([`crate::columnar`]) or both.
pub struct FileSink {
    ts: Option<CsvOut>,
    sp: Option<CsvOut>,
    ts_parquet: Option<ParquetOut>,
    sp_parquet: Option<ParquetOut>,
    link_names: Vec<String>,
    stations: Vec<Vec<f64>>,
    youngs: Vec<f64>,
    surface: Vec<f64>,
    dir: PathBuf,
}

impl FileSink {
    /// Create `dir` (if needed) and both CSV files, with their headers.
    pub fn create(dir: &Path, layout: &Layout) -> anyhow::Result<Self> {
        Self::create_as(dir, layout, OutputFormat::Csv)
    }

    /// Create `dir` (if needed) and the files of `format`, with their headers.
    pub fn create_as(dir: &Path, layout: &Layout, format: OutputFormat) -> anyhow::Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating output directory {}", dir.display()))?;
        let (mut ts, mut sp) = (None, None);
        if format.csv() {
            let mut t = CsvOut::create(&dir.join("timeseries.csv"))?;
            let mut p = CsvOut::create(&dir.join("strain_profiles.csv"))?;
            t.header(&layout.header)?;
            p.header(profile_header())?;
            (ts, sp) = (Some(t), Some(p));
        }
        let (mut ts_parquet, mut sp_parquet) = (None, None);
        if format.parquet() {
            let number = |(h, u): (&String, &String)| (h.clone(), u.clone(), Kind::Number);
            let columns: Vec<_> = layout.header.iter().zip(&layout.units).map(number).collect();
            ts_parquet = Some(ParquetOut::create(&dir.join("timeseries.parquet"), &columns)?);
            let profile: Vec<_> = profile_header()
                .into_iter()
                .map(|h| (h.to_string(), profile_unit(h).to_string(), if h == "link" { Kind::Text } else { Kind::Number }))
                .collect();
            sp_parquet = Some(ParquetOut::create(&dir.join("strain_profiles.parquet"), &profile)?);
        }
        Ok(FileSink {
            ts,
            sp,
            ts_parquet,
            sp_parquet,
            link_names: layout.links.iter().map(|l| l.name.clone()).collect(),
            stations: layout.links.iter().map(|l| l.stations.clone()).collect(),
            youngs: layout.links.iter().map(|l| l.youngs_modulus).collect(),
            surface: layout.links.iter().map(|l| l.surface_distance).collect(),
            dir: dir.to_path_buf(),
        })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// One row of `timeseries.csv`.
    pub fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        if let Some(ts) = &mut self.ts {
            for v in row {
                ts.number(*v);
            }
            ts.end_row()?;
        }
        if let Some(p) = &mut self.ts_parquet {
            p.numbers(row)?;
        }
        Ok(())
    }

    /// The profile record of link `f` at time `t` ([`stress::PROFILE_FIELDS`]
    /// per station), one row per station: `x`, the curvature `−ε_c / c` and
    /// the stress `E ε_c` of the displacement-based strain `ε_c`, then the record.
    pub fn profile(&mut self, t: f64, f: usize, record: &[f64]) -> anyhow::Result<()> {
        let surface_distance = self.surface[f];
        let k = stress::PROFILE_FIELDS.len();
        for (x, r) in self.stations[f].iter().zip(record.chunks_exact(k)) {
            let e = r[0];
            let kappa = if surface_distance > 0.0 { -e / surface_distance } else { 0.0 };
            let numbers = [*x, kappa, e, e * self.youngs[f]];
            if let Some(sp) = &mut self.sp {
                sp.number(t);
                sp.text(&self.link_names[f]);
                for v in numbers.iter().chain(&r[1..]) {
                    sp.number(*v);
                }
                sp.end_row()?;
            }
            if let Some(p) = &mut self.sp_parquet {
                p.mixed(&self.link_names[f], std::iter::once(t).chain(numbers).chain(r[1..].iter().copied()))?;
            }
        }
        Ok(())
    }

    /// Flush the CSV files and complete the Parquet files (their footers: no
    /// rows can follow).
    pub fn flush(&mut self) -> anyhow::Result<()> {
        for csv in [&mut self.ts, &mut self.sp].into_iter().flatten() {
            csv.flush()?;
        }
        for p in [self.ts_parquet.take(), self.sp_parquet.take()].into_iter().flatten() {
            p.finish()?;
        }
        Ok(())
    }

    /// The files this sink writes, in `dir`.
    pub fn paths(&self) -> Vec<PathBuf> {
        let mut v = Vec::new();
        if self.ts.is_some() {
            v.extend([self.dir.join("timeseries.csv"), self.dir.join("strain_profiles.csv")]);
        }
        if self.ts_parquet.is_some() {
            v.extend([self.dir.join("timeseries.parquet"), self.dir.join("strain_profiles.parquet")]);
        }
        v
    }
}

struct CsvOut {
    out: BufWriter<File>,
    line: Vec<u8>,
    num: ryu::Buffer,
}

impl CsvOut {
    fn create(path: &Path) -> anyhow::Result<Self> {
        let f = File::create(path).with_context(|| format!("creating {}", path.display()))?;
        Ok(CsvOut { out: BufWriter::new(f), line: Vec::with_capacity(1024), num: ryu::Buffer::new() })
    }
    fn header<I: IntoIterator<Item = S>, S: AsRef<[u8]>>(&mut self, names: I) -> anyhow::Result<()> {
        let mut w = csv::Writer::from_writer(&mut self.out);
        w.write_record(names)?;
        w.flush()?;
        Ok(())
    }
    fn number(&mut self, v: f64) {
        if !self.line.is_empty() {
            self.line.push(b',');
        }
        self.line.extend_from_slice(self.num.format(v).as_bytes());
    }
    fn text(&mut self, v: &str) {
        if !self.line.is_empty() {
            self.line.push(b',');
        }
        if v.bytes().any(|b| matches!(b, b',' | b'"' | b'\n' | b'\r')) {
            self.line.push(b'"');
            self.line.extend_from_slice(v.replace('"', "\"\"").as_bytes());
            self.line.push(b'"');
        } else {
            self.line.extend_from_slice(v.as_bytes());
        }
    }
    fn end_row(&mut self) -> std::io::Result<()> {
        self.line.push(b'\n');
        self.out.write_all(&self.line)?;
        self.line.clear();
        Ok(())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}
