//! A reference path y(x) for the path follower, sampled on a uniform grid.
//!
//! Between samples y is interpolated linearly; the curvature
//! κ = y'' / (1 + y'²)^1.5 (1/m, positive turning left) is taken from
//! central differences at the samples and interpolated linearly too.
//! Beyond the grid the path continues straight at its end values.

use super::course::DoubleLaneChange;

#[derive(Debug, Clone, PartialEq)]
pub struct ReferencePath {
    start_m: f64,
    step_m: f64,
    y_m: Vec<f64>,
    curvature_per_m: Vec<f64>,
}

impl ReferencePath {
    /// A path through `y_m`, sampled every `step_m` from `start_m`.
    /// `step_m` must be positive and there must be at least three samples.
    pub fn from_samples(start_m: f64, step_m: f64, y_m: Vec<f64>) -> Self {
        debug_assert!(step_m > 0.0 && y_m.len() >= 3);
        let mut curvature_per_m = vec![0.0; y_m.len()];
        for index in 1..y_m.len() - 1 {
            let slope = (y_m[index + 1] - y_m[index - 1]) / (2.0 * step_m);
            let second = (y_m[index + 1] - 2.0 * y_m[index] + y_m[index - 1]) / (step_m * step_m);
            curvature_per_m[index] = second / (1.0 + slope * slope).powf(1.5);
        }
        ReferencePath { start_m, step_m, y_m, curvature_per_m }
    }

    /// The lane centres joined by half-cosine transitions, the path most
    /// implementations use.
    pub fn lane_centres(course: &DoubleLaneChange, start_m: f64, end_m: f64, step_m: f64) -> Self {
        let [a, b, c] = course.lanes;
        let centre_y = |x_m: f64| {
            let blend = |from: f64, to: f64, start: f64, end: f64| {
                let s = ((x_m - start) / (end - start)).clamp(0.0, 1.0);
                from + (to - from) * 0.5 * (1.0 - (std::f64::consts::PI * s).cos())
            };
            if x_m <= b.start_m {
                blend(a.centre_m(), b.centre_m(), a.end_m, b.start_m)
            } else {
                blend(b.centre_m(), c.centre_m(), b.end_m, c.start_m)
            }
        };
        let count = sample_count(start_m, end_m, step_m);
        let y = (0..count).map(|index| centre_y(start_m + index as f64 * step_m)).collect();
        Self::from_samples(start_m, step_m, y)
    }

    /// The x of every sample, m.
    pub fn sample_x_m(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.y_m.len()).map(|index| self.start_m + index as f64 * self.step_m)
    }

    pub fn samples_y_m(&self) -> &[f64] {
        &self.y_m
    }

    /// Lateral position of the path at `x_m`, m.
    pub fn y_m(&self, x_m: f64) -> f64 {
        self.interpolate(&self.y_m, x_m)
    }

    /// Curvature of the path at `x_m`, 1/m, positive turning left.
    pub fn curvature_per_m(&self, x_m: f64) -> f64 {
        self.interpolate(&self.curvature_per_m, x_m)
    }

    /// The largest |curvature| on the path, 1/m.
    pub fn max_curvature_per_m(&self) -> f64 {
        self.curvature_per_m.iter().fold(0.0, |worst, kappa| worst.max(kappa.abs()))
    }

    fn interpolate(&self, values: &[f64], x_m: f64) -> f64 {
        let position = ((x_m - self.start_m) / self.step_m).clamp(0.0, (values.len() - 1) as f64);
        let index = (position.floor() as usize).min(values.len() - 2);
        let fraction = position - index as f64;
        values[index] + fraction * (values[index + 1] - values[index])
    }
}

/// A circle of `radius_m` tangent to the x axis at the origin, turning
/// left, sampled every `step_m` over x in [−half_span_m, half_span_m].
#[cfg(test)]
pub(crate) fn circle(radius_m: f64, half_span_m: f64, step_m: f64) -> ReferencePath {
    let count = sample_count(-half_span_m, half_span_m, step_m);
    let y =
        (0..count).map(|i| -half_span_m + i as f64 * step_m).map(|x| radius_m - (radius_m * radius_m - x * x).sqrt());
    ReferencePath::from_samples(-half_span_m, step_m, y.collect())
}

/// Samples from `start_m` to at least `end_m`, `step_m` apart (at least 3).
pub(crate) fn sample_count(start_m: f64, end_m: f64, step_m: f64) -> usize {
    (((end_m - start_m) / step_m).ceil() as usize + 1).max(3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_sampled_circle_has_its_curvature() {
        // y = R - sqrt(R² - x²): curvature 1/R throughout.
        let radius = 50.0;
        let path = circle(radius, 10.0, 0.25);
        for x in [-8.0, -1.3, 0.0, 4.1, 9.0] {
            assert_relative_eq!(path.curvature_per_m(x), 1.0 / radius, max_relative = 1e-4);
        }
        assert_relative_eq!(path.y_m(0.0), 0.0, epsilon = 1e-12);
        assert_relative_eq!(path.y_m(30.0), path.y_m(10.0), epsilon = 1e-12);
    }

    #[test]
    fn lane_centres_run_along_the_lanes() {
        let course = DoubleLaneChange::iso_3888_1(2.0);
        let path = ReferencePath::lane_centres(&course, -30.0, 140.0, 0.5);
        let [a, b, c] = course.lanes;
        assert_relative_eq!(path.y_m(5.0), a.centre_m(), epsilon = 1e-12);
        assert_relative_eq!(path.y_m(60.0), b.centre_m(), epsilon = 1e-12);
        assert_relative_eq!(path.y_m(100.0), c.centre_m(), epsilon = 1e-12);
        assert_relative_eq!(path.curvature_per_m(5.0), 0.0);
        assert!(path.curvature_per_m(16.0) > 0.0, "turning left into lane B");
        assert!(path.curvature_per_m(44.0) < 0.0, "straightening into lane B");
    }
}
