//! The Parquet files of a run (`output_format: parquet` or `both`):
//! `timeseries.parquet` and `strain_profiles.parquet`, the same columns (names,
//! order, units, values bit for bit) as the CSV files, as Apache Parquet
//! (Snappy-compressed, one row group per [`ROW_GROUP`] rows) that pandas
//! (`pd.read_parquet`) and polars (`pl.read_parquet`) read directly.
//!
//! Every number is a non-null `Float64` column; `strain_profiles.parquet`'s
//! `link` is a `Utf8` column. Each field carries its unit in the field
//! metadata (`"unit"`, as in `docs/outputs.md`).

use std::collections::HashMap;
use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use anyhow::Context;
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;

/// Rows buffered before a row group is written.
pub const ROW_GROUP: usize = 8192;

/// One column of a Parquet table: a number or a text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `Float64`.
    Number,
    /// `Utf8`.
    Text,
}

/// A Parquet table written row by row, in row groups.
pub struct ParquetOut {
    writer: ArrowWriter<File>,
    schema: SchemaRef,
    numbers: Vec<Vec<f64>>,
    texts: Vec<Vec<String>>,
    /// Per column: `(kind, index into numbers or texts)`.
    slots: Vec<(Kind, usize)>,
    rows: usize,
    path: String,
}

impl ParquetOut {
    /// Create `path` with the columns `(name, unit, kind)`.
    pub fn create(path: &Path, columns: &[(String, String, Kind)]) -> anyhow::Result<Self> {
        let fields: Vec<Field> = columns
            .iter()
            .map(|(name, unit, kind)| {
                let dt = if *kind == Kind::Number { DataType::Float64 } else { DataType::Utf8 };
                Field::new(name, dt, false).with_metadata(HashMap::from([("unit".to_string(), unit.clone())]))
            })
            .collect();
        let schema = Arc::new(Schema::new(fields));
        let file = File::create(path).with_context(|| format!("creating {}", path.display()))?;
        let props = WriterProperties::builder().set_compression(Compression::SNAPPY).set_max_row_group_row_count(Some(ROW_GROUP)).build();
        let writer = ArrowWriter::try_new(file, schema.clone(), Some(props)).with_context(|| format!("creating {}", path.display()))?;
        let (mut n, mut t) = (0, 0);
        let slots = columns
            .iter()
            .map(|(_, _, k)| {
                let i = if *k == Kind::Number { &mut n } else { &mut t };
                *i += 1;
                (*k, *i - 1)
            })
            .collect();
        Ok(ParquetOut {
            writer,
            schema,
            numbers: vec![Vec::with_capacity(ROW_GROUP); n],
            texts: vec![Vec::new(); t],
            slots,
            rows: 0,
            path: path.display().to_string(),
        })
    }

    /// Append one row of numbers (a table without text columns).
    pub fn numbers(&mut self, row: &[f64]) -> anyhow::Result<()> {
        for (c, v) in self.numbers.iter_mut().zip(row) {
            c.push(*v);
        }
        self.end_row()
    }

    /// Append one row whose text columns hold `text` and number columns `numbers`, in column order.
    pub fn mixed(&mut self, text: &str, numbers: impl IntoIterator<Item = f64>) -> anyhow::Result<()> {
        for c in &mut self.texts {
            c.push(text.to_string());
        }
        for (c, v) in self.numbers.iter_mut().zip(numbers) {
            c.push(v);
        }
        self.end_row()
    }

    fn end_row(&mut self) -> anyhow::Result<()> {
        self.rows += 1;
        if self.rows >= ROW_GROUP { self.write_group() } else { Ok(()) }
    }

    /// Write the buffered rows as a row group.
    fn write_group(&mut self) -> anyhow::Result<()> {
        if self.rows == 0 {
            return Ok(());
        }
        let arrays: Vec<ArrayRef> = self
            .slots
            .iter()
            .map(|&(k, i)| -> ArrayRef {
                match k {
                    Kind::Number => Arc::new(Float64Array::from(std::mem::take(&mut self.numbers[i]))),
                    Kind::Text => Arc::new(StringArray::from(std::mem::take(&mut self.texts[i]))),
                }
            })
            .collect();
        let batch = RecordBatch::try_new(self.schema.clone(), arrays).with_context(|| format!("writing {}", self.path))?;
        self.writer.write(&batch).with_context(|| format!("writing {}", self.path))?;
        self.writer.flush().with_context(|| format!("writing {}", self.path))?;
        for c in &mut self.numbers {
            c.reserve(ROW_GROUP);
        }
        self.rows = 0;
        Ok(())
    }

    /// Write what is buffered and the file footer; the file is complete after this.
    pub fn finish(mut self) -> anyhow::Result<()> {
        self.write_group()?;
        self.writer.close().with_context(|| format!("writing {}", self.path))?;
        Ok(())
    }
}
