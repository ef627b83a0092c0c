//! Small helpers for parameter validation. Each returns an [`Error::Invalid`]
//! naming the full key path, the value and the rule it broke.

use std::fmt::Display;

use crate::error::{Error, Result};

/// A number as a message shows it: as written for everyday magnitudes
/// (2100, 0.35, -5), in exponent form from a million up and below
/// 0.00001, where Rust's plain form spells 1e300 out in 301 digits.
pub(crate) fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && value != 0.0 && !(1e-5..1e6).contains(&magnitude) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// Builds key paths below a prefix, such as `chassis.mass_kg`. A name is
/// anything displayed, so that an element's, such as
/// `format_args!("{key}[{row}][{column}]")`, is written out only when its
/// value fails: a vehicle's tables hold some thousand numbers, and their
/// names, formatted whatever the check found, were most of the cost of
/// building a vehicle in a sweep (docs/PERFORMANCE.md).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Section<'a> {
    prefix: &'a str,
}

impl<'a> Section<'a> {
    pub(crate) fn new(prefix: &'a str) -> Self {
        Section { prefix }
    }

    pub(crate) fn key(&self, name: impl Display) -> String {
        if self.prefix.is_empty() {
            name.to_string()
        } else {
            format!("{}.{}", self.prefix, name)
        }
    }

    pub(crate) fn fail(&self, name: impl Display, value: impl ToString, rule: &str) -> Error {
        Error::invalid(self.key(name), value, rule)
    }

    pub(crate) fn finite(&self, name: impl Display + Copy, value: f64) -> Result<()> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(self.fail(name, number(value), "must be a finite number"))
        }
    }

    pub(crate) fn positive(&self, name: impl Display + Copy, value: f64) -> Result<()> {
        self.finite(name, value)?;
        if value > 0.0 {
            Ok(())
        } else {
            Err(self.fail(name, number(value), "must be > 0"))
        }
    }

    pub(crate) fn non_negative(&self, name: impl Display + Copy, value: f64) -> Result<()> {
        self.finite(name, value)?;
        if value >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(name, number(value), "must be >= 0"))
        }
    }

    /// `low <= value <= high`.
    pub(crate) fn within(&self, name: impl Display + Copy, value: f64, low: f64, high: f64) -> Result<()> {
        self.finite(name, value)?;
        if (low..=high).contains(&value) {
            Ok(())
        } else {
            Err(self.fail(name, number(value), &format!("must be within [{}, {}]", number(low), number(high))))
        }
    }

    /// A physical parameter within the range that encloses road vehicles
    /// from a city car to a light truck (docs/DECISIONS.md D40): a typo of
    /// a few orders of magnitude is refused here, not found by the solver.
    pub(crate) fn plausible(&self, name: impl Display + Copy, value: f64, low: f64, high: f64) -> Result<()> {
        self.within(name, value, low, high).map_err(|_| {
            let rule =
                format!("must be within [{}, {}], the plausible range for a road vehicle", number(low), number(high));
            self.fail(name, number(value), &rule)
        })
    }

    /// `0 < value <= 1`, such as an efficiency.
    pub(crate) fn efficiency(&self, name: impl Display + Copy, value: f64) -> Result<()> {
        self.finite(name, value)?;
        if value > 0.0 && value <= 1.0 {
            Ok(())
        } else {
            Err(self.fail(name, number(value), "must be within (0, 1]"))
        }
    }

    /// `a < b` for two keys of this section.
    pub(crate) fn less(&self, name_a: impl Display, a: f64, name_b: impl Display, b: f64) -> Result<()> {
        if a < b {
            Ok(())
        } else {
            Err(self.fail(name_a, number(a), &format!("must be < {} = {}", self.key(name_b), number(b))))
        }
    }

    /// Every element finite, with at least `min_len` elements.
    pub(crate) fn finite_list(&self, name: impl Display, values: &[f64], min_len: usize) -> Result<()> {
        if values.len() < min_len {
            return Err(self.fail(name, format!("{values:?}"), &format!("needs at least {min_len} values")));
        }
        for (index, value) in values.iter().enumerate() {
            self.finite(format_args!("{name}[{index}]"), *value)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_key_value_and_rule() {
        let section = Section::new("chassis");
        let message = section.positive("mass_kg", -5.0).unwrap_err().to_string();
        assert_eq!(message, "chassis.mass_kg = -5: must be > 0");
        let message = section.efficiency("efficiency", 1.2).unwrap_err().to_string();
        assert_eq!(message, "chassis.efficiency = 1.2: must be within (0, 1]");
        assert!(section.finite("x", f64::NAN).is_err());
        assert!(section.within("x", 0.5, 0.0, 1.0).is_ok());
        assert!(section.less("a", 2.0, "b", 1.0).is_err());
        let message = section.finite_list("list", &[1.0, f64::INFINITY], 1).unwrap_err().to_string();
        assert_eq!(message, "chassis.list[1] = inf: must be a finite number");
        let (row, column) = (2, 5);
        let message = section.positive(format_args!("table[{row}][{column}]"), 0.0).unwrap_err().to_string();
        assert_eq!(message, "chassis.table[2][5] = 0: must be > 0");
    }

    /// Regression: a swept `battery.capacity_ah = 1e300` was refused with
    /// the value spelt out in 301 digits.
    #[test]
    fn far_off_values_are_shown_in_exponent_form() {
        let section = Section::new("battery");
        let message = section.plausible("capacity_ah", 1e300, 0.1, 1000.0).unwrap_err().to_string();
        assert_eq!(
            message,
            "battery.capacity_ah = 1e300: must be within [0.1, 1000], the plausible range for a road vehicle"
        );
        assert_eq!(number(2.5e-9), "2.5e-9");
        assert_eq!(
            (number(2100.0), number(-0.35), number(0.0), number(f64::NAN)),
            ("2100".into(), "-0.35".into(), "0".into(), "NaN".into())
        );
        assert_eq!(
            (number(-1e15), number(1.2e6), number(999_999.0)),
            ("-1e15".into(), "1.2e6".into(), "999999".into())
        );
    }
}
