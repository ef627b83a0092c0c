//! Named Magic Formula coefficient sets.

/// Table A.2 of the thesis, b0…b13, with b13 = 0 (missing from the table).
/// With these, E > 1 above about 3.4 kN: the curves are double-humped near
/// the static wheel loads. They are the thesis's data, reproduced as given.
pub const THESIS_TABLE_A2: [f64; 14] =
    [2.68, -47.6118, 1350.0, -0.0736, 124.82, -0.076614, -0.00386, 0.085055, 0.75719, 0.0, 0.0, 0.005, 0.0, 0.0];

/// Bakker, Nyborg & Pacejka (1987), SAE 870421, passenger-car longitudinal
/// set b0…b8 (shifts zero): single-humped, the well-behaved default.
pub const BAKKER_1987_LONGITUDINAL: [f64; 14] =
    [1.65, -21.3, 1144.0, 49.6, 226.0, 0.069, -0.006, 0.056, 0.486, 0.0, 0.0, 0.0, 0.0, 0.0];

/// Bakker, Nyborg & Pacejka (1987) passenger-car lateral set a0…a8, camber
/// terms omitted.
pub const BAKKER_1987_LATERAL: [f64; 9] = [1.30, -22.1, 1011.0, 1078.0, 1.82, 0.208, 0.0, -0.354, 0.707];

/// A longitudinal set by its spec name.
pub fn longitudinal_set(name: &str) -> Option<[f64; 14]> {
    match name {
        "thesis-table-a2" => Some(THESIS_TABLE_A2),
        "phevsim-default" => Some(BAKKER_1987_LONGITUDINAL),
        _ => None,
    }
}

/// A lateral set by its spec name.
pub fn lateral_set(name: &str) -> Option<[f64; 9]> {
    match name {
        "bakker-1987" => Some(BAKKER_1987_LATERAL),
        _ => None,
    }
}
