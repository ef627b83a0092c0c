//! Pacejka Magic Formula tires (the '89 form of Table 3.1) with slip
//! relaxation and a smooth low-speed damping.
//!
//! Pure slip (Table 3.1), with Fz in kN, longitudinal slip κ in percent and
//! slip angle α in degrees:
//!
//!   y(x) = D·sin(C·atan(B·x − E·(B·x − atan(B·x)))),  Y = y(x + S_h) + S_v
//!
//! Longitudinal: C = b0, D = (b1·Fz + b2)·Fz, BCD = (b3·Fz² + b4·Fz)·e^(−b5·Fz)
//! (the thesis prints b8 for b4: a typo), E = b6·Fz² + b7·Fz + b8 (b13 = 0,
//! missing from Table A.2), S_h = b9·Fz + b10, S_v = b11·Fz + b12.
//!
//! Lateral (Bakker, Nyborg & Pacejka 1987): C = a0, D = a1·Fz² + a2·Fz,
//! BCD = a3·sin(a4·atan(a5·Fz)), E = a6·Fz² + a7·Fz + a8. In ISO axes
//! (y to the left) F_y = −y(α) with α = atan(v_y / |v_x|).
//!
//! Combined slip (`CombinedSlip`): Bakker, Nyborg & Pacejka's normalised
//! slip (`combined`, the default), or the pure forces scaled back onto the
//! friction ellipse (F_x/D_x)² + (F_y/D_y)² ≤ 1 when they lie outside it.
//! Either way the result is held inside that ellipse.
//!
//! Sign conventions: slip ratio κ > 0 under traction; F_x > 0 drives the
//! vehicle forward; F_y > 0 pushes it to the left.

mod coefficients;
mod combined;
mod slip;

pub use coefficients::{lateral_set, longitudinal_set, BAKKER_1987_LATERAL, BAKKER_1987_LONGITUDINAL, THESIS_TABLE_A2};
pub use combined::{normalised_slip_forces, PeakTarget};
pub use slip::{low_speed_damping_force_n, slip_angle_state_rate, slip_ratio_rate};

/// Below this load (N) a tire carries no force: it has left the road.
const MIN_LOAD_N: f64 = 1.0;

/// The four Magic Formula factors and two shifts at one load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    pub stiffness: f64,
    pub shape: f64,
    pub peak: f64,
    pub curvature: f64,
    pub horizontal_shift: f64,
    pub vertical_shift: f64,
}

impl Shape {
    /// y(x + S_h) + S_v.
    pub fn evaluate(&self, x: f64) -> f64 {
        let bx = self.stiffness * (x + self.horizontal_shift);
        self.peak * (self.shape * (bx - self.curvature * (bx - bx.atan())).atan()).sin() + self.vertical_shift
    }
}

/// How longitudinal and lateral slip share the tire's grip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CombinedSlip {
    /// Normalised slip (Bakker, Nyborg & Pacejka 1987): a locked or spinning
    /// tire loses its cornering force.
    NormalisedSlip,
    /// Pure forces, scaled back only when outside the friction ellipse: a
    /// locked tire keeps its full cornering force (for comparison only).
    FrictionEllipse,
}

/// A tire's force model: coefficients, relaxation lengths and low-speed
/// damping.
#[derive(Debug, Clone, PartialEq)]
pub struct TireParams {
    /// Longitudinal coefficients b0…b13 (Table 3.1 form).
    pub longitudinal: [f64; 14],
    /// Lateral coefficients a0…a8 (Bakker 1987 form).
    pub lateral: [f64; 9],
    pub longitudinal_relaxation_length_m: f64,
    pub lateral_relaxation_length_m: f64,
    pub low_speed_damping_ratio: f64,
    pub low_speed_damping_speed_mps: f64,
    pub rolling_resistance_coefficient: f64,
    pub combined_slip: CombinedSlip,
    /// The road's friction over that of the surface the coefficients were
    /// measured on (the Magic Formula's λ_μ): it scales the peaks and keeps
    /// the slip stiffnesses.
    pub road_friction_scale: f64,
    /// The two curves' peak-solve constants, from b0 and a0
    /// ([`PeakTargets::of`]); one that no longer matches its shape factor
    /// is worked out again where it is read.
    pub peak_targets: PeakTargets,
}

/// The longitudinal and lateral curves' [`PeakTarget`]s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakTargets {
    pub longitudinal: PeakTarget,
    pub lateral: PeakTarget,
}

impl PeakTargets {
    /// For the shape factors b0 and a0 of these coefficients.
    pub fn of(longitudinal: &[f64; 14], lateral: &[f64; 9]) -> Self {
        PeakTargets { longitudinal: PeakTarget::new(longitudinal[0]), lateral: PeakTarget::new(lateral[0]) }
    }
}

/// Forces of one tire, N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TireForces {
    pub longitudinal_n: f64,
    pub lateral_n: f64,
    /// dF_x/dκ at zero slip for this load, N per unit slip (0 off the road).
    pub longitudinal_stiffness_n: f64,
    /// The largest |F_x| friction allows beside this lateral force: the
    /// friction ellipse's D_x·√(1 − (F_y/D_y)²), N (0 off the road). Bounds
    /// what the low-speed damping may add.
    pub longitudinal_limit_n: f64,
}

impl TireForces {
    /// The slip at which the tread's linear spring C_κ·κ reaches the
    /// friction limit: beyond it the tread slides (0 off the road).
    pub fn sliding_slip_ratio(&self) -> f64 {
        if self.longitudinal_stiffness_n > 0.0 {
            self.longitudinal_limit_n / self.longitudinal_stiffness_n
        } else {
            0.0
        }
    }
}

impl TireParams {
    /// The longitudinal shape at load `load_n` (x in percent slip).
    pub fn longitudinal_shape(&self, load_n: f64) -> Shape {
        let b = &self.longitudinal;
        let fz = load_n * 1e-3;
        let peak = (b[1] * fz + b[2]) * fz * self.road_friction_scale;
        let bcd = (b[3] * fz * fz + b[4] * fz) * (-b[5] * fz).exp();
        let horizontal_shift = b[9] * fz + b[10];
        // b13 multiplies sgn(κ + S_h); Table A.2 omits it and phevsim takes
        // it as 0, so E does not depend on the sign of the slip.
        Shape {
            stiffness: bcd / (b[0] * peak),
            shape: b[0],
            peak,
            curvature: b[6] * fz * fz + b[7] * fz + b[8],
            horizontal_shift,
            vertical_shift: (b[11] * fz + b[12]) * self.road_friction_scale,
        }
    }

    /// The lateral shape at load `load_n` (x in degrees of slip angle).
    pub fn lateral_shape(&self, load_n: f64) -> Shape {
        let a = &self.lateral;
        let fz = load_n * 1e-3;
        let peak = (a[1] * fz * fz + a[2] * fz) * self.road_friction_scale;
        let bcd = a[3] * (a[4] * (a[5] * fz).atan()).sin();
        Shape {
            stiffness: bcd / (a[0] * peak),
            shape: a[0],
            peak,
            curvature: a[6] * fz * fz + a[7] * fz + a[8],
            horizontal_shift: 0.0,
            vertical_shift: 0.0,
        }
    }

    /// Pure longitudinal force at a slip ratio, N.
    pub fn pure_longitudinal_force_n(&self, load_n: f64, slip_ratio: f64) -> f64 {
        if load_n < MIN_LOAD_N {
            return 0.0;
        }
        self.longitudinal_shape(load_n).evaluate(100.0 * slip_ratio)
    }

    /// Pure lateral force at a slip angle (ISO: F_y opposes α), N.
    pub fn pure_lateral_force_n(&self, load_n: f64, slip_angle_rad: f64) -> f64 {
        if load_n < MIN_LOAD_N {
            return 0.0;
        }
        -self.lateral_shape(load_n).evaluate(slip_angle_rad.to_degrees())
    }

    /// Longitudinal slip stiffness dF_x/dκ at zero slip, N per unit slip.
    /// It is B·C·D per percent of slip, which the load sets alone: the
    /// road's friction scales D and so B the other way.
    pub fn longitudinal_stiffness_n(&self, load_n: f64) -> f64 {
        let b = &self.longitudinal;
        let fz = load_n.max(MIN_LOAD_N) * 1e-3;
        100.0 * (b[3] * fz * fz + b[4] * fz) * (-b[5] * fz).exp()
    }

    /// Cornering stiffness −dF_y/dα at zero slip angle, N/rad.
    pub fn cornering_stiffness_n_per_rad(&self, load_n: f64) -> f64 {
        let shape = self.lateral_shape(load_n.max(MIN_LOAD_N));
        shape.stiffness * shape.shape * shape.peak * 180.0 / std::f64::consts::PI
    }

    /// Combined-slip forces by the tire's method, held inside the friction
    /// ellipse, with the load's slip stiffness.
    pub fn forces(&self, load_n: f64, slip_ratio: f64, slip_angle_rad: f64) -> TireForces {
        if load_n < MIN_LOAD_N {
            return TireForces::default();
        }
        let longitudinal_shape = self.longitudinal_shape(load_n);
        // Rolling straight (α = 0) there is no lateral force, by either
        // method, and the lateral curve (an arctangent and a sine at this
        // load) is not needed: most of a drive cycle's evaluations.
        let lateral_shape = (slip_angle_rad != 0.0).then(|| self.lateral_shape(load_n));
        let (longitudinal_n, lateral_n) = match (&lateral_shape, self.combined_slip) {
            (None, _) => (longitudinal_shape.evaluate(100.0 * slip_ratio), 0.0),
            (Some(lateral_shape), CombinedSlip::NormalisedSlip) => {
                let shapes = (&longitudinal_shape, lateral_shape);
                combined::normalised_slip_forces(shapes, &self.peak_targets, slip_ratio, slip_angle_rad)
            }
            (Some(lateral_shape), CombinedSlip::FrictionEllipse) => {
                (longitudinal_shape.evaluate(100.0 * slip_ratio), -lateral_shape.evaluate(slip_angle_rad.to_degrees()))
            }
        };
        // Computed here, from the shape already built, for the low-speed damping.
        let longitudinal_stiffness_n =
            100.0 * longitudinal_shape.stiffness * longitudinal_shape.shape * longitudinal_shape.peak;
        let Some(lateral_shape) = lateral_shape else {
            // Straight ahead the ellipse is the longitudinal peak alone: the
            // same forces as below (the usage (F/D)² exceeds 1 only where
            // |F| > |D|, and the limit is |D|·√1), without the division and
            // the square root in the way of the force.
            let peak = longitudinal_shape.peak;
            let scale = if longitudinal_n.abs() > peak.abs() {
                let usage = (longitudinal_n / peak).powi(2);
                if usage > 1.0 {
                    usage.sqrt().recip()
                } else {
                    1.0
                }
            } else {
                1.0
            };
            let longitudinal_n = longitudinal_n * scale;
            return TireForces {
                longitudinal_n,
                lateral_n: 0.0,
                longitudinal_stiffness_n,
                longitudinal_limit_n: peak.abs(),
            };
        };
        let lateral_usage_of = |force_n: f64| (force_n / lateral_shape.peak).powi(2);
        let usage = (longitudinal_n / longitudinal_shape.peak).powi(2) + lateral_usage_of(lateral_n);
        let scale = if usage > 1.0 { usage.sqrt().recip() } else { 1.0 };
        let lateral_n = lateral_n * scale;
        let lateral_usage = lateral_usage_of(lateral_n);
        let longitudinal_limit_n = longitudinal_shape.peak.abs() * (1.0 - lateral_usage).max(0.0).sqrt();
        TireForces { longitudinal_n: longitudinal_n * scale, lateral_n, longitudinal_stiffness_n, longitudinal_limit_n }
    }
}

/// The first local maximum of a curve y(x) for x in (0, x_max], as
/// (x at peak, y at peak). A scan brackets it, golden-section refines it.
pub fn first_peak(curve: impl Fn(f64) -> f64, x_max: f64) -> (f64, f64) {
    const SCAN_STEPS: usize = 4000;
    let step = x_max / SCAN_STEPS as f64;
    let mut previous = curve(0.0);
    let mut bracket = (0.0, x_max);
    for index in 1..=SCAN_STEPS {
        let x = index as f64 * step;
        let y = curve(x);
        if y < previous {
            bracket = ((x - 2.0 * step).max(0.0), x);
            break;
        }
        previous = y;
    }
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut low, mut high) = bracket;
    for _ in 0..100 {
        let left = high - ratio * (high - low);
        let right = low + ratio * (high - low);
        if curve(left) < curve(right) {
            low = left;
        } else {
            high = right;
        }
    }
    let x = 0.5 * (low + high);
    (x, curve(x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn thesis_tire() -> TireParams {
        TireParams {
            longitudinal: THESIS_TABLE_A2,
            lateral: BAKKER_1987_LATERAL,
            longitudinal_relaxation_length_m: 0.3,
            lateral_relaxation_length_m: 0.6,
            low_speed_damping_ratio: 0.7,
            low_speed_damping_speed_mps: 1.0,
            rolling_resistance_coefficient: 0.009,
            combined_slip: CombinedSlip::NormalisedSlip,
            road_friction_scale: 1.0,
            peak_targets: PeakTargets::of(&THESIS_TABLE_A2, &BAKKER_1987_LATERAL),
        }
    }

    #[test]
    fn thesis_curves_match_the_guide_table() {
        // Table A.2 evaluated by hand (docs/DECISIONS.md D34 F6).
        let tire = thesis_tire();
        for (load_kn, peak_n, slip_percent) in
            [(2.0, 2510.0, 17.7), (4.0, 4640.0, 14.5), (6.0, 6390.0, 11.7), (8.0, 7750.0, 9.3)]
        {
            let (slip, force) = first_peak(|slip| tire.pure_longitudinal_force_n(load_kn * 1000.0, slip), 1.0);
            assert_relative_eq!(force, peak_n, max_relative = 0.01);
            assert_relative_eq!(slip * 100.0, slip_percent, max_relative = 0.01);
        }
    }

    #[test]
    fn straight_ahead_the_forces_are_the_pure_curve_held_to_its_peak() {
        let tire = thesis_tire();
        for load in [1500.0, 4000.0, 7500.0] {
            let peak = tire.longitudinal_shape(load).peak;
            for slip in [-1.0, -0.2, -0.01, 0.0, 0.003, 0.08, 0.15, 0.5, 1.0] {
                let forces = tire.forces(load, slip, 0.0);
                let pure = tire.pure_longitudinal_force_n(load, slip);
                let held = if pure.abs() > peak.abs() { pure * peak.abs() / pure.abs() } else { pure };
                assert_relative_eq!(forces.longitudinal_n, held, max_relative = 1e-15);
                assert_eq!(forces.lateral_n, 0.0);
                assert_eq!(forces.longitudinal_limit_n, peak.abs());
            }
        }
    }

    #[test]
    fn curve_shape_is_odd_zero_at_zero_and_saturates() {
        let tire = TireParams { longitudinal: BAKKER_1987_LONGITUDINAL, ..thesis_tire() };
        let load = 4000.0;
        assert_relative_eq!(tire.pure_longitudinal_force_n(load, 0.0), 0.0);
        assert_relative_eq!(
            tire.pure_longitudinal_force_n(load, 0.05),
            -tire.pure_longitudinal_force_n(load, -0.05),
            max_relative = 1e-12
        );
        // Slope at the origin is BCD: compare with a finite difference.
        let slope = tire.pure_longitudinal_force_n(load, 1e-6) / 1e-6;
        assert_relative_eq!(slope, tire.longitudinal_stiffness_n(load), max_relative = 1e-4);
        // The Bakker set is single-humped: past the peak it falls monotonically.
        let (slip_at_peak, peak) = first_peak(|slip| tire.pure_longitudinal_force_n(load, slip), 1.0);
        assert!(peak <= tire.longitudinal_shape(load).peak + 1e-9);
        assert!(tire.pure_longitudinal_force_n(load, 1.0) < peak);
        assert!(slip_at_peak > 0.05 && slip_at_peak < 0.2);
    }

    #[test]
    fn lateral_set_matches_bakker_cornering_stiffness() {
        // Bakker, Nyborg & Pacejka (1987): about 1030 N/deg at 4 kN and a peak μ near 0.92 (D34 F7).
        let tire = thesis_tire();
        let per_degree = tire.cornering_stiffness_n_per_rad(4000.0) * std::f64::consts::PI / 180.0;
        assert_relative_eq!(per_degree, 1030.0, max_relative = 0.01);
        let (_, peak) = first_peak(|angle| -tire.pure_lateral_force_n(4000.0, angle), 0.5);
        assert_relative_eq!(peak / 4000.0, 0.92, max_relative = 0.01);
        // ISO sign: a positive slip angle (wheel sliding left) pushes right.
        assert!(tire.pure_lateral_force_n(4000.0, 0.02) < 0.0);
    }

    #[test]
    fn combined_forces_stay_inside_the_friction_ellipse() {
        let tire = thesis_tire();
        let load = 5000.0;
        let (dx, dy) = (tire.longitudinal_shape(load).peak, tire.lateral_shape(load).peak);
        for slip in [-1.0, -0.2, 0.0, 0.1, 0.3] {
            for angle in [-0.3, -0.05, 0.0, 0.02, 0.2] {
                let forces = tire.forces(load, slip, angle);
                let usage = (forces.longitudinal_n / dx).powi(2) + (forces.lateral_n / dy).powi(2);
                assert!(usage <= 1.0 + 1e-9, "{slip} {angle}: {usage}");
            }
        }
        // The friction ellipse leaves small combined slips as the pure forces.
        let ellipse = TireParams { combined_slip: CombinedSlip::FrictionEllipse, ..thesis_tire() };
        let small = ellipse.forces(load, 0.01, 0.005);
        assert_relative_eq!(small.longitudinal_n, tire.pure_longitudinal_force_n(load, 0.01));
        assert_eq!(tire.forces(0.0, 0.1, 0.1), TireForces::default());
    }

    #[test]
    fn road_friction_scales_the_peaks_and_keeps_the_stiffness() {
        let dry = thesis_tire();
        let wet = TireParams { road_friction_scale: 0.5, ..thesis_tire() };
        let load = 4000.0;
        assert_relative_eq!(
            wet.longitudinal_stiffness_n(load),
            dry.longitudinal_stiffness_n(load),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            wet.cornering_stiffness_n_per_rad(load),
            dry.cornering_stiffness_n_per_rad(load),
            max_relative = 1e-12
        );
        // The stiffness is the wet curve's own slope at the origin too.
        let wet_slope = (wet.pure_longitudinal_force_n(load, 1e-6) - wet.pure_longitudinal_force_n(load, -1e-6)) / 2e-6;
        assert_relative_eq!(wet_slope, wet.longitudinal_stiffness_n(load), max_relative = 1e-4);
        let (_, dry_peak) = first_peak(|slip| dry.pure_longitudinal_force_n(load, slip), 1.0);
        let (_, wet_peak) = first_peak(|slip| wet.pure_longitudinal_force_n(load, slip), 1.0);
        assert_relative_eq!(wet_peak, 0.5 * dry_peak, max_relative = 0.01);
    }

    /// The peak solve as it was before its constants were cached and its
    /// far end's residual skipped where it is known to be positive.
    fn plain_peak_input(shape: &Shape, side: f64) -> f64 {
        let target = (std::f64::consts::FRAC_PI_2 / shape.shape.max(1.0)).min(0.45 * std::f64::consts::PI).tan();
        let curvature = shape.curvature;
        let residual = |u: f64| (1.0 - curvature) * u + curvature * u.atan() - target;
        let slope = |u: f64| (1.0 - curvature) + curvature / (1.0 + u * u);
        let mut high = if curvature > 1.0 { (curvature - 1.0).recip().sqrt() } else { 1.0e3 };
        let u = if residual(high) <= 0.0 {
            high
        } else {
            let (mut low, mut u) = (0.0, target.min(high));
            for _ in 0..40 {
                let value = residual(u);
                if value > 0.0 {
                    high = u;
                } else {
                    low = u;
                }
                if value.abs() <= 1e-12 * target || high - low <= 1e-12 * high {
                    break;
                }
                let next = u - value / slope(u);
                u = if next > low && next < high { next } else { 0.5 * (low + high) };
            }
            u
        };
        (side * u / shape.stiffness - shape.horizontal_shift).abs()
    }

    /// The cached constants and the skipped far-end residual change no
    /// bit: over both longitudinal sets (single- and double-humped), E
    /// around the skip's bound 0.99 and 1, shape factors below 1 (the knee)
    /// and a stale cache.
    #[test]
    fn the_peak_solve_is_the_plain_solve_to_the_bit() {
        let stale = thesis_tire();
        let mut checked = 0;
        for longitudinal in [THESIS_TABLE_A2, BAKKER_1987_LONGITUDINAL] {
            let fresh = TireParams {
                longitudinal,
                peak_targets: PeakTargets::of(&longitudinal, &BAKKER_1987_LATERAL),
                ..thesis_tire()
            };
            let stale = TireParams { longitudinal, ..stale.clone() };
            for load in (1..=120).map(|step| 100.0 * f64::from(step)) {
                for tire in [&fresh, &stale] {
                    let PeakTargets { longitudinal: along, lateral: across } = tire.peak_targets;
                    let (pure_along, pure_across) = (tire.longitudinal_shape(load), tire.lateral_shape(load));
                    let mut shapes = vec![(pure_along, along), (pure_across, across)];
                    for curvature in [-2.0, 0.5, 0.99, 0.990_000_1, 0.999, 1.0, 1.000_001, 1.2] {
                        shapes.push((Shape { curvature, ..pure_along }, along));
                        shapes.push((Shape { curvature, ..pure_across }, across));
                    }
                    shapes.push((Shape { shape: 0.8, ..pure_across }, across));
                    for (shape, target) in &shapes {
                        for side in [1.0, -1.0] {
                            let (ours, plain) = (shape.peak_input(side, target), plain_peak_input(shape, side));
                            assert_eq!(ours.to_bits(), plain.to_bits(), "{shape:?} side {side}: {ours} {plain}");
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(checked, 2 * 120 * 2 * 19 * 2);
        assert_eq!(PeakTarget::new(2.68).for_shape(1.3), PeakTarget::new(1.3));
    }

    #[test]
    fn peak_inputs_are_where_the_pure_curves_peak() {
        for longitudinal in [THESIS_TABLE_A2, BAKKER_1987_LONGITUDINAL] {
            let tire = TireParams { longitudinal, ..thesis_tire() };
            for load in [1500.0, 4000.0, 6000.0, 9000.0] {
                let (slip, _) = first_peak(|slip| tire.pure_longitudinal_force_n(load, slip), 1.0);
                let peak_percent = tire.longitudinal_shape(load).peak_input(1.0, &tire.peak_targets.longitudinal);
                assert_relative_eq!(peak_percent / 100.0, slip, max_relative = 1e-4);
                let (angle, _) = first_peak(|angle| -tire.pure_lateral_force_n(load, angle), 1.2);
                let peak_degrees = tire.lateral_shape(load).peak_input(1.0, &tire.peak_targets.lateral);
                assert_relative_eq!(peak_degrees, angle.to_degrees(), max_relative = 1e-4);
            }
        }
    }

    #[test]
    fn normalised_slip_reduces_to_the_pure_curves() {
        let tire = TireParams { longitudinal: BAKKER_1987_LONGITUDINAL, ..thesis_tire() };
        let load = 5000.0;
        for slip in [-1.0, -0.3, -0.05, 0.02, 0.1, 0.6] {
            assert_relative_eq!(
                tire.forces(load, slip, 0.0).longitudinal_n,
                tire.pure_longitudinal_force_n(load, slip),
                max_relative = 1e-12
            );
            // Continuous into a small slip angle.
            let nearly = tire.forces(load, slip, 1e-7).longitudinal_n;
            assert_relative_eq!(nearly, tire.pure_longitudinal_force_n(load, slip), max_relative = 1e-4);
        }
        for angle in [-0.3, -0.02, 0.01, 0.15] {
            assert_relative_eq!(
                tire.forces(load, 0.0, angle).lateral_n,
                tire.pure_lateral_force_n(load, angle),
                max_relative = 1e-12
            );
            let nearly = tire.forces(load, 1e-9, angle).lateral_n;
            assert_relative_eq!(nearly, tire.pure_lateral_force_n(load, angle), max_relative = 1e-4);
        }
    }

    /// Regression (issue "Fidelity", finding 6): the friction ellipse let a
    /// locked tire at 2° keep 2059 N of cornering force, so a rear lock
    /// could never spin the car.
    #[test]
    fn a_locked_tire_loses_its_cornering_force() {
        let angle = 2.0_f64.to_radians();
        let load = 5000.0;
        for longitudinal in [THESIS_TABLE_A2, BAKKER_1987_LONGITUDINAL] {
            let tire = TireParams { longitudinal, ..thesis_tire() };
            let free_rolling = tire.forces(load, 0.0, angle).lateral_n.abs();
            let locked = tire.forces(load, -1.0, angle);
            assert!(locked.lateral_n.abs() < 0.15 * free_rolling, "{} of {free_rolling} N", locked.lateral_n);
            assert!(locked.lateral_n < 0.0, "still opposes the slip angle");
            // Nearly all the sliding force is braking, the pure locked force.
            assert_relative_eq!(locked.longitudinal_n, tire.pure_longitudinal_force_n(load, -1.0), max_relative = 0.01);
            let ellipse = TireParams { combined_slip: CombinedSlip::FrictionEllipse, ..tire };
            assert!(ellipse.forces(load, -1.0, angle).lateral_n.abs() > 0.8 * free_rolling);
        }
        // Braking at the peak slip costs cornering force; a little costs little.
        let tire = thesis_tire();
        let free_rolling = tire.forces(load, 0.0, angle).lateral_n.abs();
        let at_peak = tire.forces(load, -0.15, angle).lateral_n.abs();
        let light = tire.forces(load, -0.01, angle).lateral_n.abs();
        assert!(at_peak < 0.6 * free_rolling && light > 0.9 * free_rolling, "{at_peak} {light} of {free_rolling}");
    }

    /// Rolling straight skips the lateral curve: the forces are those of
    /// the pure longitudinal curve, by either method, and a slip angle
    /// nearing zero approaches them.
    #[test]
    fn at_zero_slip_angle_the_forces_are_the_pure_longitudinal_ones_and_continuous() {
        for method in [CombinedSlip::NormalisedSlip, CombinedSlip::FrictionEllipse] {
            let tire = TireParams { combined_slip: method, ..thesis_tire() };
            for (load, slip) in [(2000.0, 0.0), (4500.0, 0.03), (4500.0, -0.2), (6000.0, -1.0), (3000.0, 0.5)] {
                let straight = tire.forces(load, slip, 0.0);
                let shape = tire.longitudinal_shape(load);
                let pure = shape.evaluate(100.0 * slip);
                let scale = ((pure / shape.peak).powi(2).sqrt()).max(1.0).recip();
                assert_eq!(straight.lateral_n, 0.0, "{method:?} {load} {slip}");
                assert_eq!(straight.longitudinal_n, pure * scale, "{method:?} {load} {slip}");
                assert_eq!(straight.longitudinal_limit_n, shape.peak.abs());
                let nearly = tire.forces(load, slip, 1e-9);
                assert_relative_eq!(
                    nearly.longitudinal_n,
                    straight.longitudinal_n,
                    max_relative = 1e-6,
                    epsilon = 1e-6
                );
                assert!(nearly.lateral_n.abs() < 1e-3, "{method:?} {load} {slip}: {nearly:?}");
            }
        }
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            /// For any load, slip ratio and slip angle (either set), the
            /// forces are finite, inside the friction ellipse, and oppose
            /// the slip direction laterally.
            #[test]
            fn forces_are_finite_bounded_and_signed(
                load in 0.0f64..12_000.0,
                slip in -1.0f64..1.0,
                angle in -1.2f64..1.2,
                default_set in any::<bool>(),
            ) {
                let tire = if default_set { TireParams { longitudinal: BAKKER_1987_LONGITUDINAL, ..thesis_tire() } } else { thesis_tire() };
                let forces = tire.forces(load, slip, angle);
                prop_assert!(forces.longitudinal_n.is_finite() && forces.lateral_n.is_finite());
                if load >= 1.0 {
                    let (dx, dy) = (tire.longitudinal_shape(load).peak, tire.lateral_shape(load).peak);
                    let usage = (forces.longitudinal_n / dx).powi(2) + (forces.lateral_n / dy).powi(2);
                    prop_assert!(usage <= 1.0 + 1e-9, "usage {}", usage);
                    if angle.abs() > 1e-6 {
                        prop_assert!(forces.lateral_n * angle <= 0.0);
                    }
                }
            }
        }
    }
}
