//! The built-in cycles, embedded in the binary. UDDS, HWFET and US06 come
//! from the FASTSim 2.1.5 resources (Apache-2.0; EPA public-domain
//! schedules): see `data/cycles/README.md`.

use std::path::Path;

use super::{load, DriveCycle};
use crate::error::{Error, Result};

const BUILTINS: &[(&str, &str, &str)] = &[
    ("udds", "Urban Dynamometer Driving Schedule", include_str!("../../../../data/cycles/udds.csv")),
    ("hwfet", "EPA Highway Fuel Economy Test", include_str!("../../../../data/cycles/hwfet.csv")),
    ("us06", "US06 Supplemental FTP Driving Schedule", include_str!("../../../../data/cycles/us06.csv")),
];

/// The built-in names with their titles.
pub fn builtin_names() -> impl Iterator<Item = (&'static str, &'static str)> {
    BUILTINS.iter().map(|(name, title, _)| (*name, *title))
}

/// A built-in cycle by name (case-insensitive), or `None`.
pub fn builtin(name: &str) -> Option<Result<DriveCycle>> {
    BUILTINS
        .iter()
        .find(|(builtin_name, _, _)| builtin_name.eq_ignore_ascii_case(name))
        .map(|(builtin_name, _, text)| load::parse_text(builtin_name, builtin_name, text))
}

/// A built-in name or a path to a cycle file.
pub fn resolve(name_or_path: &str) -> Result<DriveCycle> {
    if let Some(cycle) = builtin(name_or_path) {
        return cycle;
    }
    let path = Path::new(name_or_path);
    if path.exists() {
        return load::load_path(path);
    }
    Err(Error::UnknownName {
        what: "cycle",
        name: name_or_path.to_string(),
        known: builtin_names().map(|(name, _)| name).collect::<Vec<_>>().join(", "),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_with_expected_sample_counts() {
        // Sample counts from ../shared/cycles/README.md.
        for (name, samples) in [("udds", 1370), ("hwfet", 766), ("us06", 601)] {
            let cycle = builtin(name).unwrap().unwrap();
            assert_eq!(cycle.len(), samples, "{name}");
        }
        assert!(builtin("UDDS").is_some());
        assert!(builtin("nope").is_none());
        assert!(matches!(resolve("no-such-cycle"), Err(Error::UnknownName { .. })));
    }
}
