//! Changing a spec by key path: `with_values({"chassis.mass_kg": 2100})`,
//! for sweeps (the Python package) and for scenarios' `[vehicle_values]`.
//! The copy is validated as a loaded spec is, so a bad path or value is an
//! input error naming both.

use super::VehicleSpec;
use crate::error::{Error, Result};

impl VehicleSpec {
    /// A validated copy with each `path = value` set. Every table of a
    /// path must exist in the spec (an optional table the spec leaves out
    /// cannot be set this way); its last key may be an optional value the
    /// spec leaves out, and must otherwise exist.
    pub fn with_values<'a>(&self, values: impl IntoIterator<Item = (&'a str, serde_json::Value)>) -> Result<Self> {
        let mut tree =
            serde_json::to_value(self).map_err(|error| Error::invalid("spec", &self.name, error.to_string()))?;
        let mut added = Vec::new();
        let mut given = Vec::new();
        for (path, value) in values {
            given.push((path, value.to_string()));
            if let Some(unknown) = set_path(&mut tree, path, value)? {
                added.push(unknown);
            }
        }
        // Read straight from the tree; only a tree that does not make a spec
        // is read again by path, so that a value of the wrong kind is named
        // by its key (tracking the path costs as much as the reading).
        let spec = match <VehicleSpec as serde::Deserialize>::deserialize(&tree) {
            Ok(spec) => spec,
            Err(_) => return Err(refusal(tree, added, &given, &self.name)),
        };
        spec.validate()?;
        Ok(spec)
    }
}

/// Why `tree`, which does not make a spec, is refused: the key path the
/// reading stopped at, with the value given there (`given`, in the order
/// set), or the first key `added` that the spec has no place for.
fn refusal(tree: serde_json::Value, added: Vec<Error>, given: &[(&str, String)], name: &str) -> Error {
    let error = match serde_path_to_error::deserialize::<_, VehicleSpec>(tree) {
        // Both readings are serde's of the same tree: they agree.
        Ok(_) => return Error::invalid("spec", name, "was refused, then read by path"),
        Err(error) => error,
    };
    let key_path = error.path().to_string();
    let inner = error.into_inner();
    match added.into_iter().next().filter(|_| inner.to_string().contains("unknown field")) {
        Some(unknown) => unknown,
        None => {
            let value = given.iter().rev().find(|(path, _)| *path == key_path).map(|(_, value)| value.clone());
            let value = value.unwrap_or_else(|| format!("(set in {name})"));
            Error::invalid(key_path, value, inner.to_string())
        }
    }
}

/// Sets `tree[a][b]… = value` for the path `a.b…`. A last key the tree
/// lacks is added, and the error it is if the spec has no such key is
/// returned for the caller to raise then.
fn set_path(tree: &mut serde_json::Value, path: &str, value: serde_json::Value) -> Result<Option<Error>> {
    let keys: Vec<&str> = path.split('.').collect();
    let mut node = tree;
    for (depth, key) in keys.iter().enumerate() {
        let known = node.as_object().map(|table| table.keys().cloned().collect::<Vec<_>>().join(", "));
        let Some(table) = node.as_object_mut() else {
            return Err(Error::invalid(path, &value, format!("`{}` is a value, not a table", keys[..depth].join("."))));
        };
        if depth + 1 == keys.len() {
            let unknown = (!table.contains_key(*key)).then(|| {
                Error::invalid(path, &value, format!("no key `{key}` here (known: {})", known.unwrap_or_default()))
            });
            table.insert((*key).to_string(), value);
            return Ok(unknown);
        }
        node = table.get_mut(*key).ok_or_else(|| {
            Error::invalid(path, &value, format!("no table `{key}` here (known: {})", known.unwrap_or_default()))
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
        // An optional value the spec leaves out can be set.
        let low_pass = spec
            .with_values([
                ("control.pps.strategy", "low-pass".into()),
                ("control.pps.low_pass_time_constant_s", 20.0.into()),
            ])
            .expect("valid");
        assert_eq!(low_pass.control.pps.as_ref().and_then(|pps| pps.low_pass_time_constant_s), Some(20.0));
        let message = spec.with_values([("chassis.mass_kg", (-1.0).into())]).unwrap_err().to_string();
        assert!(message.contains("chassis.mass_kg = -1"), "{message}");
    }

    /// Regression: a value of the wrong kind was refused as
    /// `values = pacifica-phev: does not make a spec: invalid type: …`,
    /// naming neither the key nor the value, and a path through a table
    /// the spec lacks showed no value (`tire.road_friction_scale = : …`).
    #[test]
    fn a_value_of_the_wrong_kind_or_a_missing_table_is_named_with_its_key_and_value() {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        let message = spec.with_values([("chassis.mass_kg", "heavy".into())]).unwrap_err().to_string();
        assert!(message.starts_with("chassis.mass_kg = \"heavy\": invalid type: string"), "{message}");
        let message = spec.with_values([("battery.capacity_ah", serde_json::Value::Null)]).unwrap_err().to_string();
        assert!(message.starts_with("battery.capacity_ah = null: invalid type: null, expected f64"), "{message}");
        let message = spec.with_values([("tire.road_friction_scale", 0.5.into())]).unwrap_err().to_string();
        assert!(message.starts_with("tire.road_friction_scale = 0.5: no table `tire` here"), "{message}");
    }

    /// An element of a list or a table is named by its index, as its
    /// name was written out only once its value failed (validate::Section).
    #[test]
    fn a_bad_element_of_a_list_or_a_table_is_named_by_its_indices() {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        let message =
            spec.with_values([("transmission.gear_ratios", serde_json::json!([2.8, 1.6, 0.1, 0.7]))]).unwrap_err();
        assert!(
            message.to_string().starts_with("transmission.gear_ratios[2] = 0.1: must be within [0.2, 10]"),
            "{message}"
        );
        let mut resistances = spec.battery.as_ref().expect("a battery").tables.charge_resistance_ohm.clone();
        resistances[1][3] = -0.01;
        let message = spec
            .with_values([("battery.tables.charge_resistance_ohm", serde_json::json!(resistances))])
            .unwrap_err()
            .to_string();
        assert!(message.starts_with("battery.tables.charge_resistance_ohm[1][3] = -0.01: must be > 0"), "{message}");
    }
}
