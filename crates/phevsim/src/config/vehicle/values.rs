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
        self.editor()?.with_values(values)
    }

    /// The spec as a tree to make many copies from, as a sweep does.
    pub fn editor(&self) -> Result<SpecEditor> {
        let tree = serde_json::to_value(self).map_err(|error| Error::invalid("spec", &self.name, error.to_string()))?;
        Ok(SpecEditor { tree, name: self.name.clone() })
    }
}

/// A spec as a tree, edited in place copy after copy: each copy's values
/// are put back as they were once it is read, so the tree is written and
/// dropped once, not once a copy (some 190 000 instructions a sweep's
/// design).
#[derive(Debug, Clone)]
pub struct SpecEditor {
    tree: serde_json::Value,
    name: String,
}

impl SpecEditor {
    /// `VehicleSpec::with_values` of the spec this editor was made from.
    pub fn with_values<'a>(
        &mut self,
        values: impl IntoIterator<Item = (&'a str, serde_json::Value)>,
    ) -> Result<VehicleSpec> {
        // What each path held before, to put back last first, whatever
        // became of the copy.
        let mut replaced: Vec<(&'a str, Option<serde_json::Value>)> = Vec::new();
        let spec = self.read_with(values, &mut replaced);
        for (path, old) in replaced.into_iter().rev() {
            put_back(&mut self.tree, path, old);
        }
        spec
    }

    fn read_with<'a>(
        &mut self,
        values: impl IntoIterator<Item = (&'a str, serde_json::Value)>,
        replaced: &mut Vec<(&'a str, Option<serde_json::Value>)>,
    ) -> Result<VehicleSpec> {
        let mut added = Vec::new();
        let mut given = Vec::new();
        for (path, value) in values {
            given.push((path, value.to_string()));
            let (unknown, old) = set_path(&mut self.tree, path, value)?;
            replaced.push((path, old));
            added.extend(unknown);
        }
        // Read straight from the tree; only a tree that does not make a spec
        // is read again by path, so that a value of the wrong kind is named
        // by its key (tracking the path costs as much as the reading).
        let spec = match <VehicleSpec as serde::Deserialize>::deserialize(&self.tree) {
            Ok(spec) => spec,
            Err(_) => return Err(refusal(&self.tree, added, &given, &self.name)),
        };
        spec.validate()?;
        Ok(spec)
    }
}

/// Why `tree`, which does not make a spec, is refused: the key path the
/// reading stopped at, with the value given there (`given`, in the order
/// set), or the first key `added` that the spec has no place for.
fn refusal(tree: &serde_json::Value, added: Vec<Error>, given: &[(&str, String)], name: &str) -> Error {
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

/// Sets `tree[a][b]… = value` for the path `a.b…`, returning the value it
/// replaced. A last key the tree lacks is added, and the error it is if the
/// spec has no such key is returned for the caller to raise then.
fn set_path(
    tree: &mut serde_json::Value,
    path: &str,
    value: serde_json::Value,
) -> Result<(Option<Error>, Option<serde_json::Value>)> {
    let keys: Vec<&str> = path.split('.').collect();
    let mut node = tree;
    for (depth, key) in keys.iter().enumerate() {
        let Some(table) = node.as_object_mut() else {
            return Err(Error::invalid(path, &value, format!("`{}` is a value, not a table", keys[..depth].join("."))));
        };
        if depth + 1 == keys.len() {
            let unknown = (!table.contains_key(*key))
                .then(|| Error::invalid(path, &value, format!("no key `{key}` here (known: {})", key_names(table))));
            let old = table.insert((*key).to_string(), value);
            return Ok((unknown, old));
        }
        if !table.contains_key(*key) {
            return Err(Error::invalid(path, &value, format!("no table `{key}` here (known: {})", key_names(table))));
        }
        node = &mut table[*key];
    }
    Err(Error::invalid(path, "", "an empty key path"))
}

/// Puts `old` back at `path`, where `set_path` replaced it (or removes the
/// key it added, for `None`).
fn put_back(tree: &mut serde_json::Value, path: &str, old: Option<serde_json::Value>) {
    let (tables, last) = path.rsplit_once('.').unwrap_or(("", path));
    let mut node = Some(tree);
    for key in tables.split('.').filter(|key| !key.is_empty()) {
        node = node.and_then(|node| node.get_mut(key));
    }
    if let Some(table) = node.and_then(serde_json::Value::as_object_mut) {
        match old {
            Some(old) => table.insert(last.to_string(), old),
            None => table.remove(last),
        };
    }
}

/// A table's keys, for an error only: written out for every level of every
/// path, they were a sixth of a sweep design's edit.
fn key_names(table: &serde_json::Map<String, serde_json::Value>) -> String {
    table.keys().map(String::as_str).collect::<Vec<_>>().join(", ")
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

    /// An editor puts every value back once a copy is read, refused or
    /// not: each copy is the spec changed by its own values alone.
    #[test]
    fn an_editor_puts_each_copys_values_back() {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        let mut editor = spec.editor().expect("a tree");
        let low_pass = [
            ("control.pps.strategy", "low-pass".into()),
            ("control.pps.low_pass_time_constant_s", 20.0.into()),
            ("chassis.mass_kg", 2100.0.into()),
            ("chassis.mass_kg", 2150.0.into()),
        ];
        let changed = editor.with_values(low_pass.clone()).expect("valid");
        assert_eq!(changed, spec.with_values(low_pass).expect("valid"));
        assert_eq!(changed.chassis.mass_kg, 2150.0);
        // Refused by validation, by its kind and by its path, after a
        // value that was set.
        for refused in [
            [("battery.capacity_ah", 30.0.into()), ("chassis.mass_kg", (-1.0).into())],
            [("battery.capacity_ah", 30.0.into()), ("chassis.mass_kg", "heavy".into())],
            [("battery.capacity_ah", 30.0.into()), ("tire.road_friction_scale", 0.5.into())],
        ] {
            editor.with_values(refused).unwrap_err();
        }
        assert_eq!(editor.with_values([]).expect("valid"), spec);
        let heavier = editor.with_values([("chassis.mass_kg", 2300.0.into())]).expect("valid");
        assert_eq!(heavier.control.pps, spec.control.pps);
        assert_eq!(heavier.battery, spec.battery);
        assert_eq!(heavier.chassis.mass_kg, 2300.0);
    }
}
