//! The FASTSim CSV cycle reader (see cycle_check.rs).
#![no_main]

#[path = "cycle_check.rs"]
mod cycle_check;

libfuzzer_sys::fuzz_target!(|data: &[u8]| cycle_check::check("cycSecs,cycMps,cycGrade\n", data));
