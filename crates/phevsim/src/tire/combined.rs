//! Combined slip: how one tire shares its grip between braking or driving
//! and cornering (docs/DECISIONS.md D36).
//!
//! Normalised slip (Bakker, Nyborg & Pacejka 1987, SAE 870421; Pacejka,
//! *Tire and Vehicle Dynamics*, 3rd ed., 2012, §4.3.2). The practical slips
//! become theoretical slips σ_x = κ/(1 + κ) and σ_y = tan α/(1 + κ); each is
//! divided by its value at the pure curve's peak (σ_x* = σ_x/σ_xm,
//! σ_y* = σ_y/σ_ym), and both pure curves are read at the resultant
//! σ* = √(σ_x*² + σ_y*²):
//!
//!   F_x = (|σ_x*|/σ*)·F_x0(κ_eq),   F_y = (|σ_y*|/σ*)·F_y0(α_eq),
//!
//! with κ_eq and α_eq the pure slips whose normalised slip is σ*. Pure slip
//! gives the pure curves exactly; a locked wheel (κ = −1) has σ* → ∞, both
//! curves read at full sliding, and its force points along the slip, almost
//! all of it longitudinal.

use super::{PeakTargets, Shape};

/// The peak's slip is taken below this, so that a braking tire's σ_xm =
/// κ_m/(1 − κ_m) stays finite.
const MAX_PEAK_SLIP_RATIO: f64 = 0.95;
/// The peak's slip angle is taken below this, rad (80°).
const MAX_PEAK_SLIP_ANGLE_RAD: f64 = 1.396;
/// κ_eq on the driving side when σ* asks for more than infinite slip.
const MAX_EQUIVALENT_SLIP_RATIO: f64 = 1.0e3;

/// Where a curve of shape factor C peaks: its arctangent reaches π/(2C)
/// there, so the argument B·x − E·(B·x − atan B·x) reaches
/// tan(π/(2C)) (held at the knee 0.45π where C ≤ 1). That tangent and its
/// arctangent depend on C alone: a tire works them out once
/// (`TireParams::peak_targets`), not at every peak solve (a tan and an atan
/// of the seven libm calls a solve made).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakTarget {
    shape: f64,
    tan: f64,
    atan_of_tan: f64,
}

impl PeakTarget {
    pub fn new(shape: f64) -> Self {
        let tan = (std::f64::consts::FRAC_PI_2 / shape.max(1.0)).min(0.45 * std::f64::consts::PI).tan();
        PeakTarget { shape, tan, atan_of_tan: tan.atan() }
    }

    /// This target where it was worked out for `shape` (to the bit), else
    /// the one for `shape`: a stale target costs time, never accuracy.
    pub fn for_shape(self, shape: f64) -> Self {
        if self.shape.to_bits() == shape.to_bits() {
            self
        } else {
            Self::new(shape)
        }
    }
}

/// Below this E the residual at the far end of the search, u = 10³, is
/// positive without working it out: (1 − E)·10³ ≥ 10 exceeds any target
/// (at most tan 0.45π ≈ 6.3), and E·atan 10³ ≥ 0 for E ≥ 0, while for
/// E < 0 the residual exceeds 10³ − 6.3.
const FAR_END_POSITIVE_CURVATURE: f64 = 0.99;

impl Shape {
    /// The input x > 0 (from the shift) of the curve's first maximum on the
    /// side `side` (±1), as |x|. Where the curve has no maximum (C ≤ 1, or a
    /// double-humped E > 1 set whose first hump falls short of D), the first
    /// local maximum, or the knee at 0.45π of the arctangent's range.
    /// `target` is the tire's for this curve (worked out again if it is
    /// not for this shape factor).
    pub fn peak_input(&self, side: f64, target: &PeakTarget) -> f64 {
        let PeakTarget { tan: target, atan_of_tan: target_atan, .. } = target.for_shape(self.shape);
        let curvature = self.curvature;
        let residual_at = |u: f64, atan_u: f64| (1.0 - curvature) * u + curvature * atan_u - target;
        let residual = |u: f64| residual_at(u, u.atan());
        let slope = |u: f64| (1.0 - curvature) + curvature / (1.0 + u * u);
        // With E > 1 the argument B·x − E·(B·x − atan B·x) peaks at
        // u = 1/√(E − 1): the first hump lies at or before it.
        let mut high = if curvature > 1.0 { (curvature - 1.0).recip().sqrt() } else { 1.0e3 };
        let high_residual = (curvature > FAR_END_POSITIVE_CURVATURE).then(|| residual(high));
        let u = if high_residual.is_some_and(|value| value <= 0.0) {
            high
        } else {
            let (mut low, mut u) = (0.0, target.min(high));
            // The first iterate's residual is known already: at the target
            // by the tire's arctangent, at the far end just above.
            let mut value = match high_residual {
                Some(value) if u.to_bits() == high.to_bits() => value,
                _ => residual_at(u, target_atan),
            };
            for _ in 0..40 {
                if value > 0.0 {
                    high = u;
                } else {
                    low = u;
                }
                if value.abs() <= 1e-12 * target || high - low <= 1e-12 * high {
                    break;
                }
                // Newton, kept inside the bracket.
                let next = u - value / slope(u);
                u = if next > low && next < high { next } else { 0.5 * (low + high) };
                value = residual(u);
            }
            u
        };
        (side * u / self.stiffness - self.horizontal_shift).abs()
    }
}

/// Normalised combined slip: (F_x, F_y) from the two pure curves at one load
/// (x in percent and degrees, as `Shape` takes them), with the tire's peak
/// constants. ISO signs as in `tire`: F_x has the sign of κ, F_y the
/// opposite sign of α.
pub fn normalised_slip_forces(
    (longitudinal, lateral): (&Shape, &Shape),
    targets: &PeakTargets,
    slip_ratio: f64,
    slip_angle_rad: f64,
) -> (f64, f64) {
    let pure_longitudinal = |kappa: f64| longitudinal.evaluate(100.0 * kappa);
    let pure_lateral = |alpha_rad: f64| -lateral.evaluate(alpha_rad.to_degrees());
    if slip_angle_rad == 0.0 {
        return (pure_longitudinal(slip_ratio), 0.0);
    }
    if slip_ratio == 0.0 {
        return (longitudinal.vertical_shift, pure_lateral(slip_angle_rad));
    }
    let side = slip_ratio.signum();
    let peak_slip = (longitudinal.peak_input(side, &targets.longitudinal) / 100.0).min(MAX_PEAK_SLIP_RATIO);
    // σ at the pure peak on this side: κ_m/(1 + κ_m) driving, −κ_m/(1 − κ_m) braking.
    let peak_sigma_x = peak_slip / (1.0 + side * peak_slip);
    let peak_tan_alpha = lateral.peak_input(1.0, &targets.lateral).to_radians().min(MAX_PEAK_SLIP_ANGLE_RAD).tan();
    // 1 + κ is the wheel's rolling speed over the travel speed; at lock both
    // σ grow without bound and only their ratio is left.
    let rolling = (1.0 + slip_ratio).max(1e-9);
    let normalised_x = slip_ratio / (rolling * peak_sigma_x);
    let normalised_y = slip_angle_rad.tan() / (rolling * peak_tan_alpha);
    let resultant = normalised_x.hypot(normalised_y);
    let sigma_x = (side * resultant * peak_sigma_x).min(1.0 - 1.0 / MAX_EQUIVALENT_SLIP_RATIO);
    let equivalent_slip = sigma_x / (1.0 - sigma_x);
    let equivalent_angle = (resultant * peak_tan_alpha).atan().copysign(slip_angle_rad);
    let shift = longitudinal.vertical_shift;
    let longitudinal_n = normalised_x.abs() / resultant * (pure_longitudinal(equivalent_slip) - shift) + shift;
    let lateral_n = normalised_y.abs() / resultant * pure_lateral(equivalent_angle);
    (longitudinal_n, lateral_n)
}
