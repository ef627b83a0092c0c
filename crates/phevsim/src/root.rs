//! Bracketed root finding for the monotonic one-dimensional solves of the
//! hot loops (the converter's pump speed, the motor's bus-limited torque):
//! the Illinois variant of regula falsi, which keeps the bracket of
//! bisection but converges superlinearly, a handful of evaluations where
//! bisection takes 50-60. Hand-written because it is a dozen lines whose
//! every evaluation is on the hot path; no crate's generic solver is
//! allocation-free and branch-light in the same way.

/// The bracket [low, high] around the root of `excess`, with
/// `excess(low) = low_excess ≤ 0 < high_excess = excess(high)`, narrowed
/// until it is at most `width` wide (or after 100 evaluations). Returns the
/// final (low, high): `low` never passes the root, `high` never falls short.
pub fn illinois(
    mut excess: impl FnMut(f64) -> f64,
    (mut low, mut low_excess): (f64, f64),
    (mut high, mut high_excess): (f64, f64),
    width: f64,
) -> (f64, f64) {
    let mut side = 0;
    let mut previous = f64::NAN;
    for _ in 0..100 {
        if high - low <= width {
            break;
        }
        let secant = high - high_excess * (high - low) / (high_excess - low_excess);
        // Bisect where the secant leaves the bracket's interior; once the
        // estimate has settled within the width, probe just past it, so
        // that the far end, which regula falsi moves slowly, closes in.
        let mut middle = if secant > low && secant < high { secant } else { 0.5 * (low + high) };
        if (middle - previous).abs() <= width {
            let step = if side == -1 { width } else { -width };
            middle = (middle + step).clamp(low + 0.25 * width, high - 0.25 * width);
        }
        previous = middle;
        let value = excess(middle);
        if value == 0.0 {
            // On the root itself: a bracket of no width.
            return (middle, middle);
        }
        if value < 0.0 {
            (low, low_excess) = (middle, value);
            if side == -1 {
                high_excess *= 0.5;
            }
            side = -1;
        } else {
            (high, high_excess) = (middle, value);
            if side == 1 {
                low_excess *= 0.5;
            }
            side = 1;
        }
    }
    (low, high)
}

#[cfg(test)]
mod tests {
    use super::illinois;

    /// Counts the evaluations to bracket `function = target` on [0, 10].
    fn solve(function: impl Fn(f64) -> f64, target: f64) -> (f64, f64, usize) {
        let mut calls = 0;
        let (low, high) = illinois(
            |x| {
                calls += 1;
                function(x) - target
            },
            (0.0, function(0.0) - target),
            (10.0, function(10.0) - target),
            1e-12,
        );
        (low, high, calls)
    }

    #[test]
    fn a_smooth_root_takes_a_handful_of_evaluations_and_a_kinked_one_stays_bracketed() {
        // x³ + x = 10 at x = 2: about a third of bisection's 43 steps.
        let (low, high, calls) = solve(|x| x * x * x + x, 10.0);
        assert!(low <= 2.0 && high >= 2.0 && high - low <= 1e-12, "{low} {high}");
        assert!(calls <= 15, "{calls} evaluations");
        // A kink beside the root (x³ below 1, then a steep line): never
        // worse than bisection, and the root stays inside.
        let (low, high, calls) = solve(|x| if x < 1.0 { x * x * x } else { 1.0 + 10.0 * (x - 1.0) }, 2.5);
        assert!(low <= 1.15 && high >= 1.15 && high - low <= 1e-12, "{low} {high}");
        assert!(calls <= 60, "{calls} evaluations");
    }
}
