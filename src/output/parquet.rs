//! The sweep as Parquet (`-o study.parquet`), with Apache Arrow's `parquet`
//! crate: the CSV's columns and rows ([`super::csv::case_cells`]), typed.
//!
//! - **Types.** A swept key's column is `INT64` when every grid value is an
//!   integer, else `DOUBLE` when every one is a number, `BOOLEAN` when every
//!   one is `true` or `false`, and a UTF-8 string otherwise (a TOML
//!   string's quotes dropped). `flights` is `INT64`, `contact_lost`
//!   `BOOLEAN`, `status` and `error` strings, and every other result a
//!   `DOUBLE`. Every column is optional: an empty CSV field is a null. The
//!   numbers are the CSV's, which print every `f64` in its shortest form
//!   that reads back exactly, so the two outputs hold the same values.
//! - **Layout.** Rows go out in row groups of [`ROW_GROUP`] rows, Snappy
//!   compressed: memory holds one row group, whatever the study's size, and
//!   the bytes depend only on the rows, so a merge of shards that rewrites
//!   the same rows writes the same file.
//! - **Manifest.** The file's key-value metadata holds the study's manifest
//!   ([`crate::shard::Manifest`]) under [`MANIFEST_KEY`], as JSON, with the
//!   row count and the SHA-256 of the rows' rendered cells
//!   ([`crate::shard::content::ContentHash`]) that the sink computed as it
//!   wrote them.

use crate::output::csv::Cell;
use crate::shard::Manifest;
use crate::shard::content::ContentHash;
use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::{ColumnPath, Type};
use std::io::Write;
use std::sync::Arc;

/// Rows per row group.
pub const ROW_GROUP: usize = 65_536;
/// The key-value metadata key of the manifest.
pub const MANIFEST_KEY: &str = "bridgedyn.manifest";

/// A column's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `INT64`.
    Int,
    /// `DOUBLE`.
    Double,
    /// `BOOLEAN`.
    Bool,
    /// A UTF-8 string.
    Text,
}

impl Kind {
    /// The type of a swept key with grid `values` (TOML text).
    pub fn of_grid(values: &[String]) -> Self {
        if values.iter().all(|v| v.parse::<i64>().is_ok()) {
            Kind::Int
        } else if values.iter().all(|v| v.parse::<f64>().is_ok()) {
            Kind::Double
        } else if values.iter().all(|v| v == "true" || v == "false") {
            Kind::Bool
        } else {
            Kind::Text
        }
    }

    /// The type of a result column.
    pub fn of_result(name: &str) -> Self {
        match name {
            "flights" | "refinements" => Kind::Int,
            "contact_lost" => Kind::Bool,
            "status" | "error" => Kind::Text,
            _ => Kind::Double,
        }
    }
}

/// One column's buffered values and definition levels.
#[derive(Default)]
struct Column {
    ints: Vec<i64>,
    doubles: Vec<f64>,
    bools: Vec<bool>,
    texts: Vec<ByteArray>,
    defined: Vec<i16>,
}

/// A Parquet writer of sweep rows.
pub struct ParquetSink<W: Write + Send> {
    writer: SerializedFileWriter<W>,
    kinds: Vec<Kind>,
    names: Vec<String>,
    columns: Vec<Column>,
    rows: usize,
    content: ContentHash,
}

fn failure(e: parquet::errors::ParquetError) -> std::io::Error {
    std::io::Error::other(e)
}

impl<W: Write + Send> ParquetSink<W> {
    /// Columns `names` of `kinds`, written to `out`.
    pub fn new(out: W, names: Vec<String>, kinds: Vec<Kind>) -> std::io::Result<Self> {
        let fields = names
            .iter()
            .zip(&kinds)
            .map(|(name, kind)| field(name, *kind).map(Arc::new))
            .collect::<Result<Vec<_>, _>>()
            .map_err(failure)?;
        let schema = Type::group_type_builder("bridgedyn_sweep")
            .with_fields(fields)
            .build()
            .map_err(failure)?;
        // Dictionaries for the strings only: the numbers are mostly
        // distinct, and hashing each one cost more than the sweep's rows;
        // min/max statistics per column chunk, not per page.
        let mut properties = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_size(ROW_GROUP)
            .set_created_by(format!("bridgedyn {}", env!("CARGO_PKG_VERSION")))
            .set_dictionary_enabled(false)
            .set_statistics_enabled(EnabledStatistics::Chunk);
        for (name, kind) in names.iter().zip(&kinds) {
            if *kind == Kind::Text {
                properties = properties
                    .set_column_dictionary_enabled(ColumnPath::new(vec![name.clone()]), true);
            }
        }
        let properties = properties.build();
        let writer = SerializedFileWriter::new(out, Arc::new(schema), Arc::new(properties))
            .map_err(failure)?;
        let columns = kinds.iter().map(|_| Column::default()).collect();
        Ok(Self {
            writer,
            kinds,
            names,
            columns,
            rows: 0,
            content: ContentHash::default(),
        })
    }

    /// One row of fields as the CSV has them before quoting (empty: null),
    /// as [`ParquetPart::rows`] reads them back: hashed as they are given
    /// when each reads back as itself (numbers print in their shortest
    /// exact form), else as stored.
    pub fn push(&mut self, row: &[String]) -> std::io::Result<()> {
        let typed = typed_row(&self.kinds, &self.names, row)?;
        let as_given = typed.iter().zip(row).all(|(value, text)| match value {
            Value::Text(t) => t.data() == text.as_bytes(),
            _ => true,
        });
        if as_given {
            self.content.cells(row);
        } else {
            let cells: Vec<String> = typed.iter().map(rendered).collect();
            self.content.cells(&cells);
        }
        self.store(typed)
    }

    /// One row already typed ([`typed_row`]).
    pub fn push_typed(&mut self, row: Vec<Value>) -> std::io::Result<()> {
        let cells: Vec<String> = row.iter().map(rendered).collect();
        self.content.cells(&cells);
        self.store(row)
    }

    fn store(&mut self, row: Vec<Value>) -> std::io::Result<()> {
        for (column, value) in self.columns.iter_mut().zip(row) {
            match value {
                Value::Null => {
                    column.defined.push(0);
                    continue;
                }
                Value::Int(i) => column.ints.push(i),
                Value::Double(x) => column.doubles.push(x),
                Value::Bool(b) => column.bools.push(b),
                Value::Text(t) => column.texts.push(t),
            }
            column.defined.push(1);
        }
        self.rows += 1;
        if self.rows == ROW_GROUP {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes the buffered rows as a row group.
    fn flush(&mut self) -> std::io::Result<()> {
        if self.rows == 0 {
            return Ok(());
        }
        let mut group = self.writer.next_row_group().map_err(failure)?;
        for (column, kind) in self.columns.iter_mut().zip(&self.kinds) {
            let mut writer = group
                .next_column()
                .map_err(failure)?
                .ok_or_else(|| std::io::Error::other("fewer columns than the schema"))?;
            let levels = Some(&column.defined[..]);
            match kind {
                Kind::Int => writer
                    .typed::<Int64Type>()
                    .write_batch(&column.ints, levels, None),
                Kind::Double => {
                    writer
                        .typed::<DoubleType>()
                        .write_batch(&column.doubles, levels, None)
                }
                Kind::Bool => writer
                    .typed::<BoolType>()
                    .write_batch(&column.bools, levels, None),
                Kind::Text => {
                    writer
                        .typed::<ByteArrayType>()
                        .write_batch(&column.texts, levels, None)
                }
            }
            .map_err(failure)?;
            writer.close().map_err(failure)?;
            *column = Column::default();
        }
        group.close().map_err(failure)?;
        self.rows = 0;
        Ok(())
    }

    /// Notes that the last `rows` rows were one case's.
    pub fn end_case(&mut self, rows: usize) {
        self.content.end_case(rows);
    }

    /// Notes the cases of a part copied whole, as its manifest codes them.
    pub fn add_case_runs(&mut self, runs: &[[usize; 2]]) {
        self.content.add_case_runs(runs);
    }

    /// Writes the last row group and the footer with `manifest` exactly as
    /// given, its content fields untouched: for the tests that pair rows
    /// with a manifest that is not theirs, as a damaged study would.
    #[doc(hidden)]
    pub fn finish_claiming(mut self, manifest: &Manifest) -> std::io::Result<()> {
        self.flush()?;
        let json = manifest.to_json().trim_end().to_string();
        self.writer
            .append_key_value_metadata(KeyValue::new(MANIFEST_KEY.to_string(), json));
        self.writer.close().map_err(failure)?;
        Ok(())
    }

    /// Writes the last row group and the footer, with `manifest` completed
    /// by the rows written, their cases and their hashes, which it returns.
    pub fn finish(mut self, manifest: &Manifest) -> std::io::Result<Manifest> {
        self.flush()?;
        let manifest = std::mem::take(&mut self.content)
            .finish()
            .into_manifest(manifest);
        let json = manifest.to_json().trim_end().to_string();
        self.writer
            .append_key_value_metadata(KeyValue::new(MANIFEST_KEY.to_string(), json));
        self.writer.close().map_err(failure)?;
        Ok(manifest)
    }
}

/// The schema field of a column.
fn field(name: &str, kind: Kind) -> parquet::errors::Result<Type> {
    let (physical, logical) = match kind {
        Kind::Int => (PhysicalType::INT64, None),
        Kind::Double => (PhysicalType::DOUBLE, None),
        Kind::Bool => (PhysicalType::BOOLEAN, None),
        Kind::Text => (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)),
    };
    Type::primitive_type_builder(name, physical)
        .with_repetition(Repetition::OPTIONAL)
        .with_logical_type(logical)
        .build()
}

/// One cell, typed.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Null (an empty CSV field).
    Null,
    /// `INT64`.
    Int(i64),
    /// `DOUBLE`.
    Double(f64),
    /// `BOOLEAN`.
    Bool(bool),
    /// A string.
    Text(ByteArray),
}

/// A row of CSV fields before quoting, typed by `kinds` (columns `names`,
/// for messages); an empty field is null, a TOML string loses its quotes.
pub fn typed_row(kinds: &[Kind], names: &[String], row: &[String]) -> std::io::Result<Vec<Value>> {
    kinds
        .iter()
        .zip(names)
        .zip(row)
        .map(|((kind, name), value)| typed(*kind, value, name))
        .collect()
}

/// A row of cells typed by `kinds`: numbers, flags and counts as they
/// are, grid values parsed as their column's kind (`names` for messages).
pub fn typed_cells(kinds: &[Kind], names: &[String], row: &[Cell]) -> std::io::Result<Vec<Value>> {
    kinds
        .iter()
        .zip(names)
        .zip(row)
        .map(|((kind, name), cell)| {
            Ok(match (cell, kind) {
                (Cell::Null, _) => Value::Null,
                (Cell::Number(x), Kind::Double) => Value::Double(*x),
                (Cell::Bool(b), Kind::Bool) => Value::Bool(*b),
                (Cell::Count(n), Kind::Int) => Value::Int(*n as i64),
                (Cell::Text(t), Kind::Text) => Value::Text(ByteArray::from(t.as_bytes().to_vec())),
                (other, _) => typed(*kind, &other.text(), name)?,
            })
        })
        .collect()
}

/// A cell's text as [`ParquetPart::rows`] reads it back: the CSV's field
/// before quoting, empty for a null.
pub fn rendered(value: &Value) -> String {
    match value {
        Value::Null => String::new(),
        Value::Int(i) => i.to_string(),
        Value::Double(x) => crate::config::display_number(*x),
        Value::Bool(b) => b.to_string(),
        Value::Text(t) => String::from_utf8_lossy(t.data()).into_owned(),
    }
}

/// How the grid value `value` of a `kind` column reads back.
pub fn rendered_grid_value(kind: Kind, value: &str) -> String {
    typed(kind, value, "").map_or_else(|_| value.to_string(), |v| rendered(&v))
}

fn typed(kind: Kind, value: &str, name: &str) -> std::io::Result<Value> {
    if value.is_empty() {
        return Ok(Value::Null);
    }
    let invalid = || std::io::Error::other(format!("column {name}: `{value}` is not a {kind:?}"));
    Ok(match kind {
        Kind::Int => Value::Int(value.parse().map_err(|_| invalid())?),
        Kind::Double => Value::Double(value.parse().map_err(|_| invalid())?),
        Kind::Bool => Value::Bool(match value {
            "true" => true,
            "false" => false,
            _ => return Err(invalid()),
        }),
        Kind::Text => Value::Text(ByteArray::from(value.trim_matches('"').as_bytes().to_vec())),
    })
}

/// A written sweep read back: its columns' names and kinds, its manifest,
/// and its rows as CSV fields (for merging shards).
pub struct ParquetPart {
    reader: parquet::file::serialized_reader::SerializedFileReader<std::fs::File>,
    /// The columns.
    pub names: Vec<String>,
    /// Their kinds.
    pub kinds: Vec<Kind>,
    /// The manifest in its metadata.
    pub manifest: Manifest,
}

impl ParquetPart {
    /// Opens `path`; the message says what is wrong when it is not a sweep
    /// bridgedyn wrote.
    pub fn open(path: &std::path::Path) -> Result<Self, String> {
        use parquet::file::reader::FileReader;
        let file = std::fs::File::open(path).map_err(|e| format!("cannot be read ({e})"))?;
        let reader = parquet::file::serialized_reader::SerializedFileReader::new(file)
            .map_err(|e| format!("is not a Parquet file ({e})"))?;
        let metadata = reader.metadata().file_metadata();
        let json = metadata
            .key_value_metadata()
            .and_then(|kv| kv.iter().find(|k| k.key == MANIFEST_KEY))
            .and_then(|k| k.value.clone())
            .ok_or_else(|| {
                format!("has no {MANIFEST_KEY} in its metadata: bridgedyn did not write it")
            })?;
        let manifest: Manifest = serde_json::from_str(&json)
            .map_err(|e| format!("has a manifest that does not read ({e})"))?;
        let schema = metadata.schema_descr();
        let mut names = Vec::new();
        let mut kinds = Vec::new();
        for column in schema.columns() {
            names.push(column.name().to_string());
            kinds.push(match column.physical_type() {
                PhysicalType::INT64 => Kind::Int,
                PhysicalType::DOUBLE => Kind::Double,
                PhysicalType::BOOLEAN => Kind::Bool,
                _ => Kind::Text,
            });
        }
        Ok(Self {
            reader,
            names,
            kinds,
            manifest,
        })
    }

    /// Calls `each` with every row, as the CSV fields it was made from,
    /// stopping at its first error; a row that does not read is
    /// `unreadable`'s error.
    pub fn rows<E>(
        &self,
        each: &mut dyn FnMut(&[String]) -> Result<(), E>,
        unreadable: &dyn Fn(String) -> E,
    ) -> Result<(), E> {
        use parquet::file::reader::FileReader;
        use parquet::record::Field;
        let rows = self
            .reader
            .get_row_iter(None)
            .map_err(|e| unreadable(e.to_string()))?;
        let mut fields = Vec::with_capacity(self.names.len());
        for row in rows {
            let row = row.map_err(|e| unreadable(e.to_string()))?;
            fields.clear();
            for (_, value) in row.get_column_iter() {
                fields.push(match value {
                    Field::Null => String::new(),
                    Field::Bool(b) => b.to_string(),
                    Field::Long(i) => i.to_string(),
                    Field::Double(x) => crate::config::display_number(*x),
                    Field::Str(s) => s.clone(),
                    other => return Err(unreadable(format!("an unexpected value {other:?}"))),
                });
            }
            each(&fields)?;
        }
        Ok(())
    }
}
