//! Specs: the vehicle (TOML) and the scenario (TOML), parsed with serde
//! (`deny_unknown_fields`) and validated once on load. Parse errors name the
//! file, the line and the key path; validation errors name the key path,
//! the value and the rule.

pub mod scenario;
pub mod sweep;
pub mod vehicle;

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// Parses TOML text into `T`, naming `label`, the line and the key path on
/// failure.
pub(crate) fn parse_toml<T: DeserializeOwned>(label: &str, text: &str) -> Result<T> {
    let deserializer = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(deserializer).map_err(|error| {
        let key_path = error.path().to_string();
        let inner = error.into_inner();
        let line = inner.span().map_or(1, |span| text[..span.start.min(text.len())].matches('\n').count() + 1);
        let message = inner.message().trim().to_string();
        let message = if key_path.is_empty() || key_path == "." { message } else { format!("{key_path}: {message}") };
        Error::Parse { path: label.to_string(), line, message }
    })
}

/// A TOML value as JSON, the form `with_values` takes. TOML's nan and
/// inf are refused here: JSON has no such numbers, and they became null
/// (`invalid type: null` from the run, naming no key).
pub(crate) fn json_value(key: &str, value: &toml::Value) -> Result<serde_json::Value> {
    match value {
        toml::Value::Float(number) if !number.is_finite() => {
            return Err(Error::invalid(key, crate::validate::number(*number), "must be a finite number"))
        }
        toml::Value::Array(items) => {
            for (index, item) in items.iter().enumerate() {
                json_value(&format!("{key}[{index}]"), item)?;
            }
        }
        toml::Value::Table(table) => {
            for (name, item) in table {
                json_value(&format!("{key}.{name}"), item)?;
            }
        }
        _ => {}
    }
    serde_json::to_value(value).map_err(|error| Error::invalid(key, value, error.to_string()))
}

/// Reads a UTF-8 text file.
pub(crate) fn read_text(path: &Path) -> Result<String> {
    let bytes = crate::input::read_limited(path, crate::input::MAX_SPEC_BYTES)?;
    let text = String::from_utf8(bytes).map_err(|error| Error::Format {
        path: path.display().to_string(),
        message: format!("not UTF-8 text ({error})"),
    })?;
    // Editors on Windows may write a byte-order mark; it is not TOML.
    Ok(text.strip_prefix('\u{feff}').map(str::to_string).unwrap_or(text))
}
