//! Changing a spec by key path: `with_values({"chassis.mass_kg": 2100})`,
//! for sweeps (the Python package) and for scenarios' `[vehicle_values]`.
//! The copy is validated as a loaded spec is, so a bad path or value is an
//! input error naming both.

use super::VehicleSpec;
use crate::error::{Error, Result};

impl VehicleSpec {
    /// A validated copy with each `path = value` set. Every key of a path
    /// must exist in the spec (an optional table the spec leaves out cannot
    /// be set this way).
    pub fn with_values<'a>(&self, values: impl IntoIterator<Item = (&'a str, serde_json::Value)>) -> Result<Self> {
        let mut tree =
            serde_json::to_value(self).map_err(|error| Error::invalid("spec", &self.name, error.to_string()))?;
        for (path, value) in values {
            set_path(&mut tree, path, value)?;
        }
        let spec: VehicleSpec = serde_json::from_value(tree)
            .map_err(|error| Error::invalid("values", &self.name, format!("does not make a spec: {error}")))?;
        spec.validate()?;
        Ok(spec)
    }
}

/// Sets `tree[a][b]… = value` for the path `a.b…`.
fn set_path(tree: &mut serde_json::Value, path: &str, value: serde_json::Value) -> Result<()> {
    let keys: Vec<&str> = path.split('.').collect();
    let mut node = tree;
    for (depth, key) in keys.iter().enumerate() {
        let known = node.as_object().map(|table| table.keys().cloned().collect::<Vec<_>>().join(", "));
        let Some(table) = node.as_object_mut() else {
            return Err(Error::invalid(path, &value, format!("`{}` is a value, not a table", keys[..depth].join("."))));
        };
        if depth + 1 == keys.len() {
            if !table.contains_key(*key) {
                return Err(Error::invalid(
                    path,
                    &value,
                    format!("no key `{key}` here (known: {})", known.unwrap_or_default()),
                ));
            }
            table.insert((*key).to_string(), value);
            return Ok(());
        }
        node = table.get_mut(*key).ok_or_else(|| {
            Error::invalid(path, "", format!("no table `{key}` here (known: {})", known.unwrap_or_default()))
        })?;
    }
    Err(Error::invalid(path, "", "an empty key path"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_set_by_path_are_validated_and_bad_paths_named() {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        let changed = spec
            .with_values([("chassis.mass_kg", 2100.0.into()), ("control.pps.strategy", "rule-table".into())])
            .expect("valid");
        assert_eq!(changed.chassis.mass_kg, 2100.0);
        assert_eq!(changed.control.pps.as_ref().map(|pps| pps.strategy), Some(super::super::PpsStrategy::RuleTable));
        let message = spec.with_values([("chassis.mas_kg", 1.0.into())]).unwrap_err().to_string();
        assert!(message.contains("chassis.mas_kg") && message.contains("no key `mas_kg`"), "{message}");
        let message = spec.with_values([("chassis.mass_kg", (-1.0).into())]).unwrap_err().to_string();
        assert!(message.contains("chassis.mass_kg = -1"), "{message}");
    }
}
