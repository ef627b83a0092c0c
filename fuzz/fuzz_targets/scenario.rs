//! The scenario parser and validator on arbitrary text: an error or a
//! valid scenario, never a panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let _ = phevsim::config::scenario::ScenarioSpec::from_toml("fuzz.toml", text);
});
