//! A sweep's table as Parquet (feature `parquet`), for dataframe tools
//! (pandas, polars, Arrow) that read a column's type from the file rather
//! than guess it from text. The columns are the CSV's, in its order, typed:
//! `design` INT64; `cycle` a string; each swept key a DOUBLE where every
//! value it takes is a number, else a string; each metric a DOUBLE; `error`
//! a string. A value a row does not have (a key its design leaves alone, a
//! metric it does not report, every metric of a failed run, the error of a
//! run that succeeded) is null, where the CSV leaves its field empty.

use std::path::Path;
use std::sync::Arc;

use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::sweep::{field, metric_columns, SweepRow};
use crate::error::Result;
use crate::results::write_atomic;

/// One column's values, a row each (`None`: null).
enum Values {
    Integers(Vec<i64>),
    Numbers(Vec<Option<f64>>),
    Texts(Vec<Option<String>>),
}

/// Writes the rows to `path` as Parquet, whole or not at all, in one row
/// group, Snappy-compressed: the columns of [`super::write_sweep_csv`]
/// (see the module's doc).
pub fn write_sweep_parquet(path: &Path, keys: &[String], rows: &[SweepRow]) -> Result<()> {
    let mut columns = vec![
        ("design".to_string(), Values::Integers(rows.iter().map(|row| row.design_index as i64).collect())),
        ("cycle".to_string(), Values::Texts(rows.iter().map(|row| Some(row.cycle.clone())).collect())),
    ];
    columns.extend(keys.iter().map(|key| (key.clone(), swept_values(rows, key))));
    columns.extend(metric_columns(rows).into_iter().map(|name| {
        let values = Values::Numbers(rows.iter().map(|row| row.metric(&name)).collect());
        (name, values)
    }));
    let errors = rows.iter().map(|row| row.outcome.as_ref().err().map(|failure| failure.message.clone()));
    columns.push(("error".to_string(), Values::Texts(errors.collect())));
    write_atomic(path, |out| {
        let bytes = encode(&columns).map_err(std::io::Error::other)?;
        out.write_all(&bytes)
    })
}

/// A swept key's values: numbers where each row that sets it sets a
/// number, else each as its CSV field.
fn swept_values(rows: &[SweepRow], key: &str) -> Values {
    let values: Vec<Option<&serde_json::Value>> = rows.iter().map(|row| row.swept_value(key)).collect();
    if values.iter().flatten().all(|value| value.is_number()) {
        Values::Numbers(values.iter().map(|value| value.and_then(serde_json::Value::as_f64)).collect())
    } else {
        Values::Texts(values.iter().map(|value| value.map(field)).collect())
    }
}

/// The file's bytes.
fn encode(columns: &[(String, Values)]) -> std::result::Result<Vec<u8>, ParquetError> {
    let fields = columns
        .iter()
        .map(|(name, values)| {
            let (physical, repetition, logical) = match values {
                Values::Integers(_) => (PhysicalType::INT64, Repetition::REQUIRED, None),
                Values::Numbers(_) => (PhysicalType::DOUBLE, Repetition::OPTIONAL, None),
                Values::Texts(_) => (PhysicalType::BYTE_ARRAY, Repetition::OPTIONAL, Some(LogicalType::String)),
            };
            let field = Type::primitive_type_builder(name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()?;
            Ok(Arc::new(field))
        })
        .collect::<std::result::Result<Vec<_>, ParquetError>>()?;
    let schema = Arc::new(Type::group_type_builder("sweep").with_fields(fields).build()?);
    let properties = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by(format!("phevsim {}", env!("CARGO_PKG_VERSION")))
        .build();
    let mut writer = SerializedFileWriter::new(Vec::new(), schema, Arc::new(properties))?;
    let mut group = writer.next_row_group()?;
    for (_, values) in columns {
        let Some(mut column) = group.next_column()? else {
            return Err(ParquetError::General("the schema has fewer columns than the table".into()));
        };
        match values {
            Values::Integers(integers) => {
                column.typed::<Int64Type>().write_batch(integers, None, None)?;
            }
            Values::Numbers(numbers) => {
                let (present, levels) = present_and_levels(numbers);
                column.typed::<DoubleType>().write_batch(&present, Some(&levels), None)?;
            }
            Values::Texts(texts) => {
                let (present, levels) = present_and_levels(texts);
                let bytes: Vec<ByteArray> = present.into_iter().map(|text| ByteArray::from(text.as_str())).collect();
                column.typed::<ByteArrayType>().write_batch(&bytes, Some(&levels), None)?;
            }
        }
        column.close()?;
    }
    group.close()?;
    writer.into_inner()
}

/// An optional column's values that are present, and each row's
/// definition level (1 present, 0 null).
fn present_and_levels<T: Clone>(values: &[Option<T>]) -> (Vec<T>, Vec<i16>) {
    let present = values.iter().flatten().cloned().collect();
    let levels = values.iter().map(|value| i16::from(value.is_some())).collect();
    (present, levels)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::sweep::Sweep;
    use crate::study::run_sweep;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    /// Every cell read back is the row's value to the bit, or null where
    /// the CSV leaves its field empty; a key swept over text is a string.
    #[test]
    fn the_table_reads_back_typed_with_nulls_where_the_csv_is_empty() {
        let folder = tempfile::tempdir().expect("temp dir");
        let sweep_path = folder.path().join("s.toml");
        let text = "vehicle = \"pacifica-phev\"\ncycles = [\"udds\", \"hwfet\"]\n[grid]\n\
                    \"chassis.mass_kg\" = [2100.0, -1.0]\n\"control.hybrid.mode\" = [\"blend\", \"ev\"]\n";
        std::fs::write(&sweep_path, text).expect("writes");
        let sweep = Sweep::load(&sweep_path).expect("valid");
        let rows = run_sweep(&sweep, Some(2), &|| {}).expect("runs");
        assert_eq!(rows.iter().filter(|row| row.outcome.is_err()).count(), 4, "the mass of -1 kg");
        let path = folder.path().join("sweep.parquet");
        write_sweep_parquet(&path, &sweep.keys, &rows).expect("writes");

        let reader = SerializedFileReader::new(std::fs::File::open(&path).expect("opens")).expect("a Parquet file");
        let schema = reader.metadata().file_metadata().schema_descr_ptr();
        let names: Vec<&str> = schema.columns().iter().map(|column| column.name()).collect();
        let metrics = metric_columns(&rows);
        assert_eq!(&names[..4], ["design", "cycle", "chassis.mass_kg", "control.hybrid.mode"]);
        assert_eq!(names[4..names.len() - 1], metrics.iter().map(String::as_str).collect::<Vec<_>>()[..]);
        assert_eq!(names.last(), Some(&"error"));
        assert_eq!(schema.column(2).physical_type(), PhysicalType::DOUBLE);
        assert_eq!(schema.column(3).physical_type(), PhysicalType::BYTE_ARRAY);

        let read: Vec<parquet::record::Row> =
            reader.get_row_iter(None).expect("rows").map(|row| row.expect("a row")).collect();
        assert_eq!(read.len(), rows.len());
        for (row, cells) in rows.iter().zip(&read) {
            let cells: Vec<&Field> = cells.get_column_iter().map(|(_, cell)| cell).collect();
            assert_eq!(cells[0], &Field::Long(row.design_index as i64));
            assert_eq!(cells[1], &Field::Str(row.cycle.clone()));
            let mass = row.swept_value("chassis.mass_kg").and_then(serde_json::Value::as_f64).expect("swept");
            assert_eq!(cells[2], &Field::Double(mass));
            let mode = row.swept_value("control.hybrid.mode").expect("swept").as_str().expect("text");
            assert_eq!(cells[3], &Field::Str(mode.to_string()));
            for (index, name) in metrics.iter().enumerate() {
                let expected = row.metric(name).map_or(Field::Null, Field::Double);
                assert_eq!(cells[4 + index], &expected, "design {} {name}", row.design_index);
            }
            let error = row.outcome.as_ref().err().map_or(Field::Null, |failure| Field::Str(failure.message.clone()));
            assert_eq!(cells.last(), Some(&&error));
        }
    }
}
