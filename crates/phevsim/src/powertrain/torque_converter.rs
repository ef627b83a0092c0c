//! The torque converter (thesis section 3.3.2, with the pump's capacity
//! from the EU generic converter, docs/DECISIONS.md D53).
//!
//! With the speed ratio SR = ω_t/ω_p (turbine over pump), the stall
//! capacity factor K₀ in (rad/s)/√(N·m), the pump-torque characteristic
//! λ(SR) (1 at stall, 0 at SR 1, a table) and the torque ratio
//! TR(SR) = Σ r_i·SR^i (held at 1 from the coupling point SR_c up):
//!
//!   T_p = (ω_p/K₀)²·λ(SR),   T_t = TR(SR)·T_p          for 0 ≤ SR ≤ 1;
//!   T_p = T_t = −(ω_t/K₀)²·λ(1/SR)                     for SR > 1,
//!
//! the second line being the converter run backwards (the wheels driving
//! the engine), with pump and turbine swapping roles. λ(1) = 0 makes the
//! capacity factor K = K₀/√λ infinite at SR 1, as a fluid coupling passes
//! no torque unslipped, so the torque is continuous from drive into
//! overrun. A lock-up clutch joins pump and turbine in the gears from
//! `lockup_min_gear` up.
//!
//! Signs: T_p is the torque the pump absorbs from the engine and T_t the
//! torque the turbine delivers to the gearbox, both positive driving.

use crate::table::Table1;

/// Validated torque-converter parameters, made by [`TorqueConverterParams::new`],
/// which derives the backward solve's constants from them: change them only
/// by making new ones.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueConverterParams {
    /// K₀, (rad/s)/√(N·m).
    pub stall_capacity_factor: f64,
    /// λ(SR) on SR from 0 to 1.
    pub pump_torque_fraction: Table1,
    pub torque_ratio_coefficients: [f64; 5],
    pub coupling_speed_ratio: f64,
    pub impeller_inertia_kgm2: f64,
    pub turbine_inertia_kgm2: f64,
    /// Lowest gear (1-based) in which the lock-up clutch engages; 0 never.
    pub lockup_min_gear: usize,
    /// The λ table's cells from SR 0 up, the one the coupling point falls
    /// inside split there.
    pieces: Vec<Piece>,
}

/// What the backward solve needs of a stretch of SR within one cell of the
/// λ table, on one side of the coupling point, worked out once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    lower_speed_ratio: f64,
    upper_speed_ratio: f64,
    /// TR·λ/(K₀·SR)² at the lower end, (N·m)/(rad/s)²: times ω_t², the
    /// turbine torque there (infinite at SR 0).
    lower_delivery: f64,
    /// The λ table's cell.
    cell: usize,
    /// The stretch's λ and TR lines, where both are straight across it.
    segment: Option<LinearSegment>,
}

/// Pump and turbine torques at one operating point, N·m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConverterTorques {
    pub pump_nm: f64,
    pub turbine_nm: f64,
}

impl TorqueConverterParams {
    /// From validated values (λ from 1 at SR 0 to 0 at SR 1, non-increasing;
    /// TR's coefficients from the constant term up).
    pub fn new(
        stall_capacity_factor: f64,
        pump_torque_fraction: Table1,
        torque_ratio_coefficients: [f64; 5],
        coupling_speed_ratio: f64,
        impeller_inertia_kgm2: f64,
        turbine_inertia_kgm2: f64,
        lockup_min_gear: usize,
    ) -> Self {
        let mut params = TorqueConverterParams {
            stall_capacity_factor,
            pump_torque_fraction,
            torque_ratio_coefficients,
            coupling_speed_ratio,
            impeller_inertia_kgm2,
            turbine_inertia_kgm2,
            lockup_min_gear,
            pieces: Vec::new(),
        };
        let ratios = &params.pump_torque_fraction.x;
        let coupling = params.coupling_speed_ratio;
        let mut pieces = Vec::with_capacity(ratios.len());
        for cell in 0..ratios.len().saturating_sub(1) {
            let (low, high) = (ratios[cell], ratios[cell + 1]);
            let ends: &[f64] = if low < coupling && coupling < high { &[low, coupling, high] } else { &[low, high] };
            for pair in ends.windows(2) {
                pieces.push(params.piece(cell, pair[0], pair[1]));
            }
        }
        params.pieces = pieces;
        params
    }

    /// The stretch [`lower`, `upper`] of SR within the λ table's `cell`.
    fn piece(&self, cell: usize, lower: f64, upper: f64) -> Piece {
        let lower_delivery = if lower > 0.0 {
            self.torque_ratio(lower) * self.pump_torque_fraction.lookup_in_cell(cell, lower)
                / (self.stall_capacity_factor * lower).powi(2)
        } else {
            f64::INFINITY
        };
        Piece {
            lower_speed_ratio: lower,
            upper_speed_ratio: upper,
            lower_delivery,
            cell,
            segment: self.linear_segment(cell, lower, upper),
        }
    }

    /// K(SR) = K₀/√λ(SR), (rad/s)/√(N·m), SR clamped to [0, 1]; infinite at 1.
    pub fn capacity_factor(&self, speed_ratio: f64) -> f64 {
        self.stall_capacity_factor / self.pump_torque_fraction.lookup(speed_ratio.clamp(0.0, 1.0)).sqrt()
    }

    /// TR(SR): the polynomial below the coupling point, 1 from it up.
    pub fn torque_ratio(&self, speed_ratio: f64) -> f64 {
        if speed_ratio >= self.coupling_speed_ratio {
            1.0
        } else {
            crate::table::polynomial(&self.torque_ratio_coefficients, speed_ratio.max(0.0)).max(1.0)
        }
    }

    /// Whether the lock-up clutch is engaged in `gear` (1-based).
    pub fn locked_in(&self, gear: usize) -> bool {
        self.lockup_min_gear > 0 && gear >= self.lockup_min_gear
    }

    /// Torques at pump speed `pump_radps` and turbine speed `turbine_radps`
    /// (both ≥ 0).
    pub fn torques(&self, pump_radps: f64, turbine_radps: f64) -> ConverterTorques {
        self.torques_by(pump_radps, turbine_radps, |speed_ratio| self.pump_torque_fraction.lookup(speed_ratio))
    }

    /// [`Self::torques`], bit for bit, reading λ in the table's cell `cell`
    /// first (`Table1::lookup_in_cell`): for a caller whose speed ratio
    /// stays near the one [`Self::cell_at`] placed.
    pub fn torques_near(&self, cell: usize, pump_radps: f64, turbine_radps: f64) -> ConverterTorques {
        let table = &self.pump_torque_fraction;
        self.torques_by(pump_radps, turbine_radps, |speed_ratio| table.lookup_in_cell(cell, speed_ratio))
    }

    /// The λ table's cell that [`Self::torques`] reads at these speeds.
    pub fn cell_at(&self, pump_radps: f64, turbine_radps: f64) -> usize {
        let ratio = Self::table_ratio(pump_radps, turbine_radps);
        // 0/0 at standstill: torques reads nothing there, and any cell is a hint.
        if ratio.is_nan() {
            0
        } else {
            self.pump_torque_fraction.cell_at(ratio)
        }
    }

    /// The speed ratio λ is read at: SR = ω_t/ω_p driving, ω_p/ω_t when
    /// the turbine overruns the pump.
    #[inline(always)]
    fn table_ratio(pump_radps: f64, turbine_radps: f64) -> f64 {
        if turbine_radps <= pump_radps {
            turbine_radps / pump_radps
        } else {
            pump_radps / turbine_radps
        }
    }

    /// [`Self::torques`] with λ read by `fraction`.
    fn torques_by(&self, pump_radps: f64, turbine_radps: f64, fraction: impl Fn(f64) -> f64) -> ConverterTorques {
        if pump_radps <= 0.0 && turbine_radps <= 0.0 {
            return ConverterTorques { pump_nm: 0.0, turbine_nm: 0.0 };
        }
        self.torques_at_ratio(pump_radps, turbine_radps, Self::table_ratio(pump_radps, turbine_radps), fraction)
    }

    /// [`Self::torques_by`] at the ratio λ is read at, `ratio`, where the
    /// caller already has it rather than dividing the speeds again.
    fn torques_at_ratio(
        &self,
        pump_radps: f64,
        turbine_radps: f64,
        ratio: f64,
        fraction: impl Fn(f64) -> f64,
    ) -> ConverterTorques {
        let inverse_stall = 1.0 / self.stall_capacity_factor;
        if turbine_radps <= pump_radps {
            let pump = (pump_radps * inverse_stall).powi(2) * fraction(ratio);
            ConverterTorques { pump_nm: pump, turbine_nm: self.torque_ratio(ratio) * pump }
        } else {
            let torque = -(turbine_radps * inverse_stall).powi(2) * fraction(ratio);
            ConverterTorques { pump_nm: torque, turbine_nm: torque }
        }
    }

    /// The pump speed at which the turbine, turning at `turbine_radps`,
    /// delivers `turbine_nm` > 0, with the pump torque it then absorbs.
    /// `None` if that needs a pump speed above `max_pump_radps`.
    ///
    /// At a fixed turbine speed ω_t, T_t = TR(SR)·λ(SR)·(ω_t/(K₀·SR))²
    /// falls monotonically with SR = ω_t/ω_p. The λ table's nodes bracket
    /// the answer between two of its speed ratios. Where TR is straight
    /// across the bracket (1 above the coupling point; the 4L60E's line
    /// below it) and λ is, the equation is a quadratic in SR, solved in
    /// closed form (`LinearSegment`); elsewhere the Illinois method
    /// brackets the pump speed to 10⁻¹³ of the bracket. (Illinois over the
    /// whole pump range took 78 % of a backward run with bisection, then
    /// about 40 %.)
    pub fn pump_for_turbine_torque(
        &self,
        turbine_radps: f64,
        turbine_nm: f64,
        max_pump_radps: f64,
    ) -> Option<(f64, ConverterTorques)> {
        let turbine = turbine_radps.max(0.0);
        let at = |pump: f64| self.torques(pump, turbine);
        // Coupled (SR 1) the turbine delivers nothing, λ(1) being 0.
        if turbine_nm <= 0.0 {
            return Some((turbine, at(turbine)));
        }
        // The torque rises with the pump speed: the answer is past the
        // largest only if the largest falls short.
        let reachable = || at(max_pump_radps).turbine_nm >= turbine_nm;
        // The answer's piece of the λ table; a standing turbine has none,
        // and the iteration then searches from the turbine's speed up.
        let (low, high, cell, segment) = match self.bracket(turbine, turbine_nm) {
            Some(bracket) => {
                if bracket.high_pump_radps > max_pump_radps && !reachable() {
                    return None;
                }
                let piece = bracket.piece;
                (
                    bracket.low_pump_radps,
                    bracket.high_pump_radps.min(max_pump_radps),
                    piece.cell,
                    piece.segment.as_ref(),
                )
            }
            None if reachable() => (turbine, max_pump_radps, 0, None),
            None => return None,
        };
        // Read λ in the piece's cell first (the searched lookup elsewhere).
        let table = &self.pump_torque_fraction;
        let fraction = |speed_ratio: f64| table.lookup_in_cell(cell, speed_ratio);
        let in_cell = |pump: f64| self.torques_by(pump, turbine, fraction);
        if let Some(segment) = segment {
            if let Some((speed_ratio, pump_per_turbine)) =
                segment.speed_ratio(turbine, turbine_nm, self.stall_capacity_factor)
            {
                let pump = turbine * pump_per_turbine;
                // Inside the bracket λ and TR are the segment's own lines at
                // the solve's own ratio, the ones it solved with: no search
                // of the table, no polynomial, no ratio divided out again.
                // Held to the bracket by min and max, which, unlike clamp,
                // cannot panic on a bracket that rounding has closed.
                if low <= pump && pump <= high {
                    return Some((pump, segment.torques(pump * (1.0 / self.stall_capacity_factor), speed_ratio)));
                }
                let held = pump.min(high).max(low);
                return Some((held, self.torques_at_ratio(held, turbine, Self::table_ratio(held, turbine), fraction)));
            }
        }
        let excess = |pump: f64| in_cell(pump).turbine_nm - turbine_nm;
        let width = 1e-13 * high;
        let (_, high) = crate::root::illinois(excess, (low, excess(low)), (high, excess(high)), width);
        Some((high, in_cell(high)))
    }

    /// The piece of the λ table across which the turbine, at
    /// `turbine_radps` > 0, delivers `turbine_nm`, as pump speeds ω_t/SR;
    /// `None` at a standing turbine. Scans from SR 1 down, where cruising
    /// finds its answer first.
    fn bracket(&self, turbine_radps: f64, turbine_nm: f64) -> Option<PumpBracket<'_>> {
        if turbine_radps <= 0.0 {
            return None;
        }
        let turbine_squared = turbine_radps * turbine_radps;
        let piece = self.pieces.iter().rev().find(|piece| piece.lower_delivery * turbine_squared >= turbine_nm)?;
        let lower = piece.lower_speed_ratio;
        let high_pump_radps = if lower > 0.0 { turbine_radps * (1.0 / lower) } else { f64::INFINITY };
        Some(PumpBracket { low_pump_radps: turbine_radps * (1.0 / piece.upper_speed_ratio), high_pump_radps, piece })
    }

    /// The stretch [`low`, `high`] of the λ table's `cell` as a
    /// [`LinearSegment`], where TR is linear across it: 1 from the coupling
    /// point up; below, a polynomial of first degree that stays at or above
    /// 1 to `high`, itself at or below the coupling point (else TR has a
    /// kink there).
    fn linear_segment(&self, cell: usize, low: f64, high: f64) -> Option<LinearSegment> {
        let (ratios, fractions) = (&self.pump_torque_fraction.x, &self.pump_torque_fraction.y);
        let slope = (fractions[cell + 1] - fractions[cell]) / (ratios[cell + 1] - ratios[cell]);
        let intercept = fractions[cell] - slope * ratios[cell];
        let [constant, linear, rest @ ..] = self.torque_ratio_coefficients;
        let torque_ratio = if low >= self.coupling_speed_ratio {
            (1.0, 0.0)
        } else if rest == [0.0; 3]
            && high <= self.coupling_speed_ratio
            && constant + linear * low >= 1.0
            && constant + linear * high >= 1.0
        {
            (constant, linear)
        } else {
            return None;
        };
        let upper = (ratios[cell + 1], fractions[cell + 1]);
        let (constant_ratio, linear_ratio) = torque_ratio;
        Some(LinearSegment {
            slope,
            upper,
            torque_ratio,
            square_base: linear_ratio * slope,
            linear: constant_ratio * slope + linear_ratio * intercept,
            constant: constant_ratio * intercept,
        })
    }
}

/// Pump speeds at the two ends of a piece of the λ table.
#[derive(Debug, Clone, Copy)]
struct PumpBracket<'a> {
    low_pump_radps: f64,
    high_pump_radps: f64,
    piece: &'a Piece,
}

/// One cell of the λ table where λ(SR) = intercept + slope·SR and
/// TR(SR) = c₀ + c₁·SR (1 and 0 from the coupling point up).
#[derive(Debug, Clone, Copy, PartialEq)]
struct LinearSegment {
    slope: f64,
    /// The cell's upper node (SR, λ): λ read from it, λ₁ + slope·(SR − SR₁),
    /// has no cancellation where it falls to 0 at coupling, as the line's
    /// intercept form has.
    upper: (f64, f64),
    /// (c₀, c₁).
    torque_ratio: (f64, f64),
    /// The terms of h(SR) ([`Self::speed_ratio`]) that the turbine's speed
    /// and torque leave alone, worked out once: c₁·slope (less g, the
    /// square term), c₀·slope + c₁·intercept, c₀·intercept.
    square_base: f64,
    linear: f64,
    constant: f64,
}

impl LinearSegment {
    /// The SR at which TR(SR)·λ(SR)·(ω_t/(K₀·SR))² = T_t: with
    /// g = T_t·K₀²/ω_t², the root in the piece of
    /// h(SR) = (c₁·slope − g)·SR² + (c₀·slope + c₁·intercept)·SR + c₀·intercept,
    /// in the form without cancellation. h falls across the piece, where
    /// the delivered torque falls with SR, so the root there is the
    /// quadratic's only positive root when its square term is negative, and
    /// its smaller one when that term is positive (the piece lies before
    /// the parabola's vertex; below the coupling point TR's negative slope
    /// makes the term positive at light torque). `None` where neither
    /// holds (the iteration then takes over). With the SR its reciprocal,
    /// ω_p/ω_t, from the same root: the pump speed then waits on one
    /// division, not on two in a row.
    fn speed_ratio(&self, turbine_radps: f64, turbine_nm: f64, stall_capacity_factor: f64) -> Option<(f64, f64)> {
        let g = turbine_nm * (stall_capacity_factor / turbine_radps).powi(2);
        let (linear, constant) = (self.linear, self.constant);
        let quadratic = self.square_base - g;
        let discriminant = linear * linear - 4.0 * quadratic * constant;
        if !(constant > 0.0 && discriminant >= 0.0 && discriminant.is_finite()) {
            return None;
        }
        let root = discriminant.sqrt();
        let (numerator, denominator) = if linear <= 0.0 && root - linear > 0.0 {
            (2.0 * constant, root - linear)
        } else if quadratic < 0.0 {
            (-linear - root, 2.0 * quadratic)
        } else {
            return None;
        };
        Some((numerator / denominator, denominator / numerator))
    }

    /// The torques at speed ratio `speed_ratio` in the segment, driving,
    /// with the pump at `pump_per_stall` = ω_p/K₀: T_p = λ·(ω_p/K₀)² and
    /// T_t = TR·T_p, λ and TR on the segment's lines.
    fn torques(&self, pump_per_stall: f64, speed_ratio: f64) -> ConverterTorques {
        let (constant_ratio, linear_ratio) = self.torque_ratio;
        let (upper_ratio, upper_fraction) = self.upper;
        let fraction = upper_fraction + self.slope * (speed_ratio - upper_ratio);
        let pump_nm = pump_per_stall * pump_per_stall * fraction;
        ConverterTorques { pump_nm, turbine_nm: (constant_ratio + linear_ratio * speed_ratio) * pump_nm }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::units::radps_from_rpm;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn converter() -> TorqueConverterParams {
        let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        build::torque_converter(spec.torque_converter.as_ref().expect("a converter"))
    }

    #[test]
    fn at_stall_the_pump_absorbs_peak_engine_torque_near_2200_rpm_and_the_turbine_doubles_it() {
        // K(0) = 12.5 (rad/s)/√(N·m): T_p = (ω/12.5)², 339 N·m at 230 rad/s.
        let converter = converter();
        let stall = radps_from_rpm(2200.0);
        let torques = converter.torques(stall, 0.0);
        assert_relative_eq!(torques.pump_nm, (stall / 12.5).powi(2), max_relative = 1e-12);
        assert!((torques.pump_nm - 339.0).abs() < 15.0, "{}", torques.pump_nm);
        assert_relative_eq!(torques.turbine_nm, 2.0 * torques.pump_nm, max_relative = 1e-12);
    }

    #[test]
    fn torque_ratio_falls_to_one_at_the_coupling_point_and_stays_there() {
        let converter = converter();
        assert_relative_eq!(converter.torque_ratio(0.0), 2.0);
        assert_relative_eq!(converter.torque_ratio(0.9), 1.0, epsilon = 1e-4);
        assert_relative_eq!(converter.torque_ratio(0.95), 1.0);
        assert!(converter.torque_ratio(0.5) > 1.0 && converter.torque_ratio(0.5) < 2.0);
        // The converter never makes power: T_t·ω_t ≤ T_p·ω_p.
        for speed_ratio in [0.0, 0.2, 0.5, 0.8, 0.9, 1.0] {
            let torques = converter.torques(200.0, 200.0 * speed_ratio);
            assert!(torques.turbine_nm * 200.0 * speed_ratio <= torques.pump_nm * 200.0 + 1e-9);
        }
    }

    #[test]
    fn the_pump_torque_follows_the_measured_4l60e_and_the_capacity_factor_is_infinite_at_coupling() {
        let converter = converter();
        let pump = 400.0;
        let stall = converter.torques(pump, 0.0).pump_nm;
        for (speed_ratio, fraction) in [(0.6, 0.703), (0.9, 0.404), (0.975, 0.1125)] {
            let torques = converter.torques(pump, speed_ratio * pump);
            assert_relative_eq!(torques.pump_nm / stall, fraction, max_relative = 1e-12);
        }
        assert!(converter.capacity_factor(1.0).is_infinite());
        assert_relative_eq!(converter.capacity_factor(0.0), 12.5);
    }

    #[test]
    fn regression_the_torque_is_continuous_through_speed_ratio_one() {
        // The polynomial K(1) = 37.5 made the pump torque jump from
        // +(ω/K)² to −(ω/K)² at coupling: ±280 N·m at 6000 rpm.
        let converter = converter();
        let pump = radps_from_rpm(6000.0);
        for epsilon in [1e-2, 1e-4, 1e-6] {
            let below = converter.torques(pump, pump * (1.0 - epsilon));
            let above = converter.torques(pump, pump * (1.0 + epsilon));
            // Linear in the slip near coupling: 4.5·ε of the stall torque.
            let bound = 4.6 * epsilon * (pump / 12.5).powi(2);
            assert!(below.pump_nm > 0.0 && below.pump_nm < bound, "{epsilon}: {below:?}");
            assert!(above.pump_nm < 0.0 && above.pump_nm > -bound, "{epsilon}: {above:?}");
            assert_eq!(below.pump_nm, below.turbine_nm, "coupled: TR = 1");
        }
        assert_eq!(converter.torques(pump, pump).pump_nm, 0.0);
        // And monotone: the faster the turbine, the less the pump absorbs.
        let torques: Vec<f64> =
            (0..=300).map(|step| converter.torques(pump, pump * step as f64 / 150.0).pump_nm).collect();
        assert!(torques.windows(2).all(|pair| pair[1] <= pair[0]), "monotone in turbine speed");
    }

    /// The driveline's tick reads λ from the start's cell first: whatever
    /// the hint, and on either side of SR 1 and at standstill, the torques
    /// are `torques`' to the bit.
    #[test]
    fn torques_near_any_cell_are_the_searched_torques_to_the_bit() {
        let converter = converter();
        let cells = converter.pump_torque_fraction.x.len() - 1;
        let speeds = [0.0, 1.0, 40.0, 83.7, 150.0, 260.0, 400.0, 600.0];
        for pump in speeds {
            for turbine in speeds.iter().map(|speed| speed * 0.97) {
                let searched = converter.torques(pump, turbine);
                let own = converter.cell_at(pump, turbine);
                assert!(own < cells, "cell {own} at {pump}, {turbine}");
                for cell in 0..cells + 2 {
                    let near = converter.torques_near(cell, pump, turbine);
                    assert_eq!(near.pump_nm.to_bits(), searched.pump_nm.to_bits(), "{pump}, {turbine}, cell {cell}");
                    assert_eq!(near.turbine_nm.to_bits(), searched.turbine_nm.to_bits());
                }
            }
        }
    }

    #[test]
    fn driven_backwards_it_brakes_the_wheels_and_drives_the_engine() {
        let torques = converter().torques(80.0, 120.0);
        assert!(torques.pump_nm < 0.0);
        assert_eq!(torques.pump_nm, torques.turbine_nm);
    }

    #[test]
    fn the_pump_speed_for_a_turbine_torque_is_found_and_reproduces_it() {
        let converter = converter();
        let (pump, torques) = converter.pump_for_turbine_torque(100.0, 300.0, 700.0).expect("reachable");
        assert!(pump > 100.0);
        assert_relative_eq!(torques.turbine_nm, 300.0, max_relative = 1e-9);
        assert_relative_eq!(converter.torques(pump, 100.0).turbine_nm, 300.0, max_relative = 1e-9);
        assert!(converter.pump_for_turbine_torque(100.0, 1.0e5, 700.0).is_none());
        // Across the range: from a standing turbine, through every segment
        // of the λ table, to near coupling (closed form above SR_c).
        for turbine in [0.0, 30.0, 150.0, 400.0] {
            for torque in [0.5, 5.0, 40.0, 120.0, 300.0, 600.0] {
                let Some((pump, torques)) = converter.pump_for_turbine_torque(turbine, torque, 700.0) else {
                    continue;
                };
                assert!(pump >= turbine && pump <= 700.0, "{turbine} {torque}: {pump}");
                // A turning turbine's answer is the closed form's (TR is a
                // line below coupling here), whose torques are its own λ and
                // TR lines at its own speed ratio: they give back the torque
                // asked to the root's own rounding (4e-13 at worst here, at
                // SR 0.9999, where λ falls to 0). A standing turbine's is
                // iterated to 1e-13 of its bracket. The table's λ at
                // ω_t/ω_p, divided out again, differs by an ulp or so of the
                // ratio, which near coupling, where λ falls steeply to 0,
                // moves it by some 1e-13.
                let tolerance = if turbine > 0.0 { 1e-12 } else { 1e-11 };
                assert_relative_eq!(torques.turbine_nm, torque, max_relative = tolerance);
                let at_pump = converter.torques(pump, turbine);
                assert_relative_eq!(torques.pump_nm, at_pump.pump_nm, max_relative = 1e-11);
                assert_relative_eq!(torques.turbine_nm, at_pump.turbine_nm, max_relative = 1e-11);
            }
        }
        assert!(converter.locked_in(3) && converter.locked_in(4) && !converter.locked_in(2));
    }

    /// Below the coupling point, with TR linear, each λ cell's root is a
    /// quadratic's: the same pump speed as the iteration that a TR with a
    /// (vanishing) square term still takes.
    #[test]
    fn the_closed_form_below_coupling_is_the_iteration_s_root() {
        let linear = converter();
        let mut coefficients = linear.torque_ratio_coefficients;
        coefficients[2] = 1e-300;
        let curved = TorqueConverterParams::new(
            linear.stall_capacity_factor,
            linear.pump_torque_fraction.clone(),
            coefficients,
            linear.coupling_speed_ratio,
            linear.impeller_inertia_kgm2,
            linear.turbine_inertia_kgm2,
            linear.lockup_min_gear,
        );
        assert!(linear.pieces.iter().all(|piece| piece.segment.is_some()));
        assert!(curved
            .pieces
            .iter()
            .all(|piece| piece.segment.is_some() == (piece.lower_speed_ratio >= curved.coupling_speed_ratio)));
        let mut compared = 0;
        // Light torques at speed put the root where TR's slope makes the
        // quadratic's square term positive (its smaller root).
        let mut light = 0;
        for turbine in [20.0, 80.0, 150.0, 300.0, 450.0] {
            for torque in [2.0, 5.0, 10.0, 20.0, 60.0, 150.0, 250.0, 400.0, 550.0] {
                let (Some((closed, _)), Some((iterated, _))) = (
                    linear.pump_for_turbine_torque(turbine, torque, 700.0),
                    curved.pump_for_turbine_torque(turbine, torque, 700.0),
                ) else {
                    continue;
                };
                let speed_ratio = turbine / closed;
                if speed_ratio < linear.coupling_speed_ratio {
                    compared += 1;
                    let piece = linear.pieces.iter().rev().find(|piece| piece.lower_speed_ratio <= speed_ratio);
                    let segment = piece.and_then(|piece| piece.segment).expect("a straight piece");
                    let g = torque * (linear.stall_capacity_factor / turbine).powi(2);
                    if segment.torque_ratio.1 * segment.slope - g > 0.0 {
                        light += 1;
                    }
                    assert_relative_eq!(closed, iterated, max_relative = 1e-11);
                }
            }
        }
        assert!(compared >= 10 && light >= 2, "{compared} points below coupling, {light} of them light");
    }

    /// A coupling point inside a cell of the λ table splits it in two
    /// pieces, each solved in closed form, on either side of it.
    #[test]
    fn a_coupling_point_inside_a_cell_splits_it_and_both_sides_solve() {
        let stock = converter();
        let coupling = 0.87;
        let split = TorqueConverterParams::new(
            stock.stall_capacity_factor,
            stock.pump_torque_fraction.clone(),
            [2.0, -1.0 / coupling, 0.0, 0.0, 0.0],
            coupling,
            stock.impeller_inertia_kgm2,
            stock.turbine_inertia_kgm2,
            stock.lockup_min_gear,
        );
        assert_eq!(split.pieces.len(), stock.pieces.len() + 1);
        assert!(split.pieces.iter().all(|piece| piece.segment.is_some()));
        let (mut below, mut above) = (0, 0);
        for turbine in [100.0, 250.0, 400.0] {
            for speed_ratio in [0.851, 0.86, 0.869, 0.871, 0.88, 0.899] {
                let torque = split.torques(turbine / speed_ratio, turbine).turbine_nm;
                let (pump, torques) = split.pump_for_turbine_torque(turbine, torque, 1000.0).expect("reachable");
                assert_relative_eq!(pump, turbine / speed_ratio, max_relative = 1e-11);
                assert_relative_eq!(torques.turbine_nm, torque, max_relative = 1e-11);
                if speed_ratio < coupling {
                    below += 1;
                } else {
                    above += 1;
                }
            }
        }
        assert!(below == 9 && above == 9);
    }
}
