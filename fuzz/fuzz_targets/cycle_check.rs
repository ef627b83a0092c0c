//! What every cycle target checks: arbitrary bytes after one format's
//! header line give an error or a cycle that meets its invariants, never a
//! panic. The header steers the fuzzer into that format's reader.

pub fn check(header: &str, data: &[u8]) {
    let Ok(body) = std::str::from_utf8(data) else { return };
    if let Ok(cycle) = phevsim::cycle::parse_text("fuzz", "fuzz", &format!("{header}{body}")) {
        assert!(cycle.time_s().windows(2).all(|pair| pair[1] > pair[0]));
        assert!(cycle.speed_mps().iter().all(|speed| speed.is_finite() && *speed >= 0.0));
    }
}
