//! Preallocated history columns, one per signal, each named with its unit.
//!
//! A [`History`] is sized once for the whole run; [`History::record`] then
//! copies one row of values per output instant and never allocates. Rows
//! are decimated to the chosen output interval: a row is kept when its time
//! reaches the next output instant.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Name endings of signals that carry no unit.
const DIMENSIONLESS_SUFFIXES: &[&str] = &["_ratio", "_fraction", "_soc", "_count", "_flag", "_index"];

/// One column per signal, preallocated for the whole run.
#[derive(Debug, Clone)]
pub struct History {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    output_interval_s: f64,
    next_output_time_s: f64,
}

impl History {
    /// Creates columns for `names` (the first must be `time_s`), with room
    /// for a run of `duration_s` recorded every `output_interval_s`.
    pub fn new(names: &[&str], duration_s: f64, output_interval_s: f64) -> Result<Self> {
        Self::check_names(names)?;
        if !(output_interval_s.is_finite() && output_interval_s > 0.0) {
            return Err(Error::invalid("outputs.output_interval_s", output_interval_s, "must be > 0"));
        }
        if !(duration_s.is_finite() && duration_s >= 0.0) {
            return Err(Error::invalid("history.duration_s", duration_s, "must be finite and >= 0"));
        }
        // One row per interval plus both ends, and a margin for rounding.
        let rows = (duration_s / output_interval_s).ceil() + 2.0;
        if rows > super::record::MAX_ROWS as f64 {
            return Err(Error::invalid(
                "outputs.output_interval_s",
                output_interval_s,
                format!("asks for {rows:.0} rows over {duration_s} s; at most {} are kept", super::record::MAX_ROWS),
            ));
        }
        let capacity = rows as usize;
        let mut columns = Vec::with_capacity(names.len());
        for _ in names {
            let mut column = Vec::new();
            column.try_reserve_exact(capacity).map_err(|_| {
                Error::invalid(
                    "outputs.output_interval_s",
                    output_interval_s,
                    format!("asks for {capacity} rows of {} columns, more memory than is free", names.len()),
                )
            })?;
            columns.push(column);
        }
        Ok(History {
            names: names.iter().map(|name| (*name).to_string()).collect(),
            columns,
            output_interval_s,
            next_output_time_s: f64::NEG_INFINITY,
        })
    }

    /// Checks signal names: `time_s` first, each ending in its unit or a
    /// dimensionless suffix, none twice.
    pub(crate) fn check_names(names: &[&str]) -> Result<()> {
        if names.first() != Some(&"time_s") {
            return Err(Error::invalid(
                "history.names[0]",
                format!("{:?}", names.first()),
                "the first column must be time_s",
            ));
        }
        for (index, name) in names.iter().enumerate() {
            let has_unit = crate::units::unit_of_name(name) != "1";
            let dimensionless = DIMENSIONLESS_SUFFIXES.iter().any(|suffix| name.ends_with(suffix));
            if !(has_unit || dimensionless) {
                return Err(Error::invalid(
                    format!("history.names[{index}]"),
                    name,
                    "a signal name must end in its unit (e.g. _mps) or a dimensionless suffix (_ratio, _fraction, _soc, ...)",
                ));
            }
            if names[..index].contains(name) {
                return Err(Error::invalid(format!("history.names[{index}]"), name, "duplicate signal name"));
            }
        }
        Ok(())
    }

    /// Appends a row whatever the output interval.
    pub(crate) fn push_row(&mut self, time_s: f64, values: &[f64]) {
        self.columns[0].push(time_s);
        for (column, value) in self.columns[1..].iter_mut().zip(values) {
            column.push(*value);
        }
    }

    /// Offers one row; it is kept if `time_s` has reached the next output
    /// instant. `values` holds every signal after time, in column order.
    /// Returns whether the row was kept.
    pub fn record(&mut self, time_s: f64, values: &[f64]) -> bool {
        debug_assert_eq!(values.len() + 1, self.columns.len(), "one value per signal");
        if !self.is_due(time_s) {
            return false;
        }
        self.columns[0].push(time_s);
        for (column, value) in self.columns[1..].iter_mut().zip(values) {
            column.push(*value);
        }
        let base = if self.next_output_time_s.is_finite() { self.next_output_time_s } else { time_s };
        self.next_output_time_s = base + self.output_interval_s;
        true
    }

    /// Whether a row offered at `time_s` would be kept, so that callers can
    /// skip computing the values of rows that would not.
    pub fn is_due(&self, time_s: f64) -> bool {
        // A relative tolerance absorbs rounding in accumulated step times.
        time_s >= self.next_output_time_s - 1e-9 * self.output_interval_s.max(time_s.abs())
    }

    /// Signal names in column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Recorded rows.
    pub fn len(&self) -> usize {
        self.columns[0].len()
    }

    /// True before the first row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Rows the columns hold without reallocating.
    pub fn capacity(&self) -> usize {
        self.columns[0].capacity()
    }

    /// A column by signal name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|candidate| candidate == name).map(|index| self.columns[index].as_slice())
    }

    /// Writes the columns as CSV with unit-suffixed headers.
    pub fn write_csv(&self, writer: &mut dyn Write) -> std::io::Result<()> {
        let mut csv_writer = csv::Writer::from_writer(writer);
        csv_writer.write_record(&self.names)?;
        let mut row: Vec<String> = Vec::with_capacity(self.names.len());
        for index in 0..self.len() {
            row.clear();
            row.extend(self.columns.iter().map(|column| column[index].to_string()));
            csv_writer.write_record(&row)?;
        }
        csv_writer.flush()
    }

    /// Writes the CSV file atomically.
    pub fn save_csv(&self, path: &Path) -> Result<()> {
        super::write_atomic(path, |writer| self.write_csv(writer))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_must_carry_units() {
        assert!(History::new(&["time_s", "speed"], 10.0, 1.0).is_err());
        assert!(History::new(&["speed_mps"], 10.0, 1.0).is_err());
        assert!(History::new(&["time_s", "speed_mps", "speed_mps"], 10.0, 1.0).is_err());
        assert!(History::new(&["time_s", "speed_mps", "battery_soc", "gear_index"], 10.0, 1.0).is_ok());
        assert!(History::new(&["time_s", "speed_mps"], 10.0, 0.0).is_err());
    }

    #[test]
    fn decimates_to_the_output_interval_and_never_outgrows_its_capacity() {
        let mut history = History::new(&["time_s", "speed_mps"], 10.0, 0.5).unwrap();
        let capacity = history.capacity();
        // Offer rows every 0.01 s (a 10 ms control tick) for 10 s.
        for step in 0..=1000 {
            let time = f64::from(step) * 0.01;
            history.record(time, &[time * 2.0]);
        }
        assert_eq!(history.len(), 21, "0, 0.5, ..., 10 s");
        assert!(!history.is_due(10.2) && history.is_due(10.5));
        assert_eq!(history.capacity(), capacity, "no reallocation");
        let time = history.column("time_s").unwrap();
        assert!((time[20] - 10.0).abs() < 1e-9);
        assert!((history.column("speed_mps").unwrap()[1] - 1.0).abs() < 1e-9);
        assert!(history.column("nothing").is_none());
    }

    #[test]
    fn csv_has_headers_and_rows() {
        let mut history = History::new(&["time_s", "speed_mps"], 1.0, 1.0).unwrap();
        history.record(0.0, &[1.5]);
        history.record(1.0, &[2.5]);
        let mut buffer = Vec::new();
        history.write_csv(&mut buffer).unwrap();
        assert_eq!(String::from_utf8(buffer).unwrap(), "time_s,speed_mps\n0,1.5\n1,2.5\n");
    }
}
