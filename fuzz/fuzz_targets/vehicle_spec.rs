//! The vehicle spec parser and validator on arbitrary text: an error or a
//! spec that builds into a vehicle, never a panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(spec) = phevsim::config::vehicle::VehicleSpec::from_toml("fuzz.toml", text) {
        let _ = phevsim::vehicle::Vehicle::from_spec(&spec);
    }
});
