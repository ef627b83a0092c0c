//! Typed records: a run's recorded signals as a struct whose field names
//! are its columns, each ending in its unit ([`record!`]). A [`Recorder`]
//! keeps one row per output instant in storage sized before the run, and is
//! read back by field ([`Recorder::series`]) rather than by column name or
//! position, so a renamed signal is a compile error, not an empty column.

use std::io::Write;

use super::History;
use crate::error::{Error, Result};

/// A row of recorded signals.
pub trait Record: Copy + Default {
    /// Field names in declaration order: the columns after `time_s`.
    const COLUMNS: &'static [&'static str];
    /// The field values, in the order of [`Record::COLUMNS`].
    fn write_values(&self, out: &mut Vec<f64>);
    /// Set once this type's columns have passed `History`'s name check,
    /// so that a run does not check compile-time names again.
    fn names_checked() -> &'static std::sync::OnceLock<()>;
}

/// Declares a record struct of `f64` fields and its [`Record`] table.
#[macro_export]
macro_rules! record {
    ($(#[$meta:meta])* pub struct $name:ident { $($(#[$field_meta:meta])* pub $field:ident: f64,)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub struct $name { $($(#[$field_meta])* pub $field: f64,)* }

        impl $crate::results::Record for $name {
            const COLUMNS: &'static [&'static str] = &[$(stringify!($field)),*];
            fn write_values(&self, out: &mut Vec<f64>) {
                $(out.push(self.$field);)*
            }
            fn names_checked() -> &'static std::sync::OnceLock<()> {
                static CHECKED: std::sync::OnceLock<()> = std::sync::OnceLock::new();
                &CHECKED
            }
        }
    };
}

/// The largest number of rows a run may ask for (a day at 100 Hz).
pub const MAX_ROWS: usize = 8_640_000;

/// Rows of one record type with their times, preallocated for the run and
/// decimated to the output interval.
#[derive(Debug, Clone)]
pub struct Recorder<R: Record> {
    time_s: Vec<f64>,
    rows: Vec<R>,
    output_interval_s: f64,
    next_output_time_s: f64,
}

impl<R: Record> Recorder<R> {
    /// Room for a run of `duration_s` recorded every `output_interval_s`.
    /// `interval_key` names the option that set the interval, for errors.
    pub fn new(duration_s: f64, output_interval_s: f64, interval_key: &str) -> Result<Self> {
        // The names are checked as History checks them, once per type.
        if R::names_checked().get().is_none() {
            let names: Vec<&str> = std::iter::once("time_s").chain(R::COLUMNS.iter().copied()).collect();
            History::check_names(&names)?;
            // Another thread may have set it first: either way, checked.
            let _ = R::names_checked().set(());
        }
        if !(output_interval_s.is_finite() && output_interval_s > 0.0) {
            return Err(Error::invalid(interval_key, output_interval_s, "must be > 0"));
        }
        if !(duration_s.is_finite() && duration_s >= 0.0) {
            return Err(Error::invalid("duration_s", duration_s, "must be finite and >= 0"));
        }
        let rows = (duration_s / output_interval_s).ceil() + 2.0;
        if rows > MAX_ROWS as f64 {
            return Err(Error::invalid(
                interval_key,
                output_interval_s,
                format!("asks for {rows:.0} rows over {duration_s} s; at most {MAX_ROWS} are kept"),
            ));
        }
        let capacity = rows as usize;
        // Fallible: a reservation the machine cannot give is the request's
        // fault, an input error, never an abort.
        let refuse = |_| {
            Error::invalid(
                interval_key,
                output_interval_s,
                format!("asks for {capacity} rows of {} bytes, more memory than is free", std::mem::size_of::<R>()),
            )
        };
        let (mut time_s, mut rows) = (Vec::new(), Vec::new());
        time_s.try_reserve_exact(capacity).map_err(refuse)?;
        rows.try_reserve_exact(capacity).map_err(refuse)?;
        Ok(Recorder { time_s, rows, output_interval_s, next_output_time_s: f64::NEG_INFINITY })
    }

    /// A recorder that keeps no row: for a run whose totals alone are
    /// wanted (a sweep's summary rows), which then neither reserves nor
    /// writes its time series.
    pub fn none() -> Self {
        // Never due (without reaching for ∞ − ∞), and no room either way.
        Recorder {
            time_s: Vec::new(),
            rows: Vec::new(),
            output_interval_s: f64::MAX,
            next_output_time_s: f64::INFINITY,
        }
    }

    /// Whether a row offered at `time_s` would be kept.
    pub fn is_due(&self, time_s: f64) -> bool {
        time_s >= self.next_output_time_s - 1e-9 * self.output_interval_s.max(time_s.abs())
    }

    /// Offers a row; it is kept if due. Never allocates within capacity.
    pub fn record(&mut self, time_s: f64, row: R) -> bool {
        if !self.is_due(time_s) || !self.has_room() {
            return false;
        }
        self.time_s.push(time_s);
        self.rows.push(row);
        let base = if self.next_output_time_s.is_finite() { self.next_output_time_s } else { time_s };
        self.next_output_time_s = base + self.output_interval_s;
        true
    }

    /// Keeps `row` if there is room, due or not: for a run that records
    /// each of its steps, none shorter than the output interval.
    pub fn record_step(&mut self, time_s: f64, row: R) -> bool {
        if !self.has_room() {
            return false;
        }
        self.time_s.push(time_s);
        self.rows.push(row);
        self.next_output_time_s = time_s + self.output_interval_s;
        true
    }

    /// Whether both vectors have room for a row. Both are asked, though they
    /// grow together, so that neither push keeps its path to grow: with the
    /// rows' alone, the time's push kept its check and call, and a stock
    /// car's backward run took some 5 % more instructions and time
    /// (docs/PERFORMANCE.md).
    fn has_room(&self) -> bool {
        self.rows.len() < self.rows.capacity() && self.time_s.len() < self.time_s.capacity()
    }

    /// Records `row` whatever the interval (a run's last instant).
    pub fn record_final(&mut self, time_s: f64, row: R) {
        if self.time_s.last() != Some(&time_s) {
            self.next_output_time_s = f64::NEG_INFINITY;
            self.record(time_s, row);
        }
    }

    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    pub fn rows(&self) -> &[R] {
        &self.rows
    }

    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    pub fn last(&self) -> Option<&R> {
        self.rows.last()
    }

    /// One signal over the run, by field.
    pub fn series(&self, field: impl Fn(&R) -> f64) -> Vec<f64> {
        self.rows.iter().map(field).collect()
    }

    /// As CSV with unit-suffixed headers.
    pub fn write_csv(&self, writer: &mut dyn Write) -> std::io::Result<()> {
        let mut csv_writer = csv::Writer::from_writer(writer);
        csv_writer.write_field("time_s")?;
        csv_writer.write_record(R::COLUMNS)?;
        let mut values = Vec::with_capacity(R::COLUMNS.len());
        for (time, row) in self.time_s.iter().zip(&self.rows) {
            values.clear();
            row.write_values(&mut values);
            csv_writer.write_field(time.to_string())?;
            csv_writer.write_record(values.iter().map(|value| value.to_string()))?;
        }
        csv_writer.flush()
    }

    /// The rows as a [`History`] of named columns (for the report's
    /// generic writers and figures).
    pub fn to_history(&self) -> Result<History> {
        let names: Vec<&str> = std::iter::once("time_s").chain(R::COLUMNS.iter().copied()).collect();
        let mut history = History::new(&names, self.len() as f64, 1.0)?;
        let mut values = Vec::with_capacity(R::COLUMNS.len());
        for (index, row) in self.rows.iter().enumerate() {
            values.clear();
            row.write_values(&mut values);
            history.push_row(self.time_s[index], &values);
        }
        Ok(history)
    }
}

impl<R: Record> Recorder<R> {
    /// These rows with `other`'s columns after them, each row taking the
    /// last row of `other` recorded at or before its time (the powertrain's
    /// signals beside the plant's, which a run records at the same ticks).
    pub fn to_history_joined<S: Record>(&self, other: &Recorder<S>) -> Result<History> {
        let names: Vec<&str> =
            std::iter::once("time_s").chain(R::COLUMNS.iter().copied()).chain(S::COLUMNS.iter().copied()).collect();
        let mut history = History::new(&names, self.len() as f64, 1.0)?;
        let mut values = Vec::with_capacity(R::COLUMNS.len() + S::COLUMNS.len());
        let mut matched = 0;
        for (time, row) in self.time_s.iter().zip(&self.rows) {
            while matched + 1 < other.len() && other.time_s[matched + 1] <= *time + 1e-12 {
                matched += 1;
            }
            values.clear();
            row.write_values(&mut values);
            other.rows.get(matched).copied().unwrap_or_default().write_values(&mut values);
            history.push_row(*time, &values);
        }
        Ok(history)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::record! {
        /// A test row.
        pub struct Sample {
            pub speed_mps: f64,
            pub battery_soc: f64,
        }
    }

    #[test]
    fn columns_come_from_the_fields_and_rows_are_decimated() {
        assert_eq!(Sample::COLUMNS, &["speed_mps", "battery_soc"]);
        let mut recorder: Recorder<Sample> = Recorder::new(1.0, 0.1, "outputs.output_interval_s").expect("valid");
        for tick in 0..=100 {
            let time = f64::from(tick) * 0.01;
            recorder.record(time, Sample { speed_mps: time, battery_soc: 1.0 - time });
        }
        assert_eq!(recorder.len(), 11);
        assert_eq!(recorder.series(|row| row.speed_mps)[3], recorder.time_s()[3]);
        let mut text = Vec::new();
        recorder.write_csv(&mut text).expect("writes");
        let text = String::from_utf8(text).expect("utf-8");
        assert!(text.starts_with("time_s,speed_mps,battery_soc\n0,0,1\n"), "{text}");
    }

    crate::record! {
        /// A second test row.
        pub struct Other {
            pub gear_index: f64,
        }
    }

    #[test]
    fn a_joined_history_takes_the_other_rows_last_value_at_each_time() {
        let mut plant: Recorder<Sample> = Recorder::new(1.0, 0.1, "outputs.output_interval_s").expect("valid");
        let mut powertrain: Recorder<Other> = Recorder::new(1.0, 0.05, "outputs.output_interval_s").expect("valid");
        for tick in 0..=100 {
            let time = f64::from(tick) * 0.01;
            plant.record(time, Sample { speed_mps: time, battery_soc: 0.5 });
            powertrain.record(time, Other { gear_index: f64::from(tick / 30 + 1) });
        }
        let joined = plant.to_history_joined(&powertrain).expect("joins");
        assert_eq!(joined.names(), &["time_s", "speed_mps", "battery_soc", "gear_index"]);
        let gears = joined.column("gear_index").expect("joined");
        // At 0.3 s the gear is 2 (tick 30), at 0.2 s still 1.
        assert_eq!((gears[2], gears[3], gears[10]), (1.0, 2.0, 4.0));
    }

    /// A run that records each of its steps keeps a row that `record`
    /// would have decimated, and stops at the room it was given.
    #[test]
    fn a_recorded_step_is_kept_due_or_not_within_capacity() {
        let mut decimated: Recorder<Sample> = Recorder::new(1.0, 0.1, "outputs.output_interval_s").expect("valid");
        let mut every: Recorder<Sample> = Recorder::new(1.0, 0.1, "outputs.output_interval_s").expect("valid");
        let kept: Vec<bool> = (0..20)
            .map(|tick| {
                let time = f64::from(tick) * 0.01;
                decimated.record(time, Sample { speed_mps: time, battery_soc: 0.5 });
                every.record_step(time, Sample { speed_mps: time, battery_soc: 0.5 })
            })
            .collect();
        assert_eq!(decimated.len(), 2);
        // Room for ⌈1.0/0.1⌉ + 2 rows.
        assert_eq!(every.len(), 12);
        assert!(kept[..12].iter().all(|&kept| kept) && !kept[12..].iter().any(|&kept| kept));
        assert_eq!(every.time_s()[11], 0.11);
        // A recorder made to keep none keeps none, offered either way.
        let mut none: Recorder<Sample> = Recorder::none();
        for tick in 0..20 {
            let time = f64::from(tick);
            assert!(!none.is_due(time), "{time} s");
            assert!(!none.record(time, Sample::default()) && !none.record_step(time, Sample::default()));
        }
        assert!(none.is_empty() && none.time_s().is_empty() && none.to_history().expect("empty").is_empty());
    }

    #[test]
    fn an_impossible_row_count_is_an_input_error_naming_the_key() {
        let error = Recorder::<Sample>::new(1000.0, 1e-9, "outputs.output_interval_s").expect_err("refused");
        assert!(error.is_input_error());
        assert!(error.to_string().starts_with("outputs.output_interval_s = 0.000000001"), "{error}");
    }
}
