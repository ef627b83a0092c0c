//! Drive cycles: the validated [`DriveCycle`] type, the built-in EPA
//! schedules, loaders for phevsim CSV, EPA text and FASTSim CSV files,
//! resampling, the cycle statistics of the thesis's Tables 4.1–4.9, and how
//! closely a driven speed followed a cycle (`tracking`).

mod builtin;
mod load;
mod stats;
mod tracking;

pub use builtin::{builtin, builtin_names, resolve};
pub use load::{load_path, parse_text};
pub use stats::{
    intervals, statistics, CycleReport, CycleStatistics, Interval, MeanSpeedConvention, ReportConvention, RoadLoad,
};
pub use tracking::{SpeedTracking, TraceTolerance};

use crate::error::{Error, Result};

/// Largest grade magnitude accepted, as a fraction (30 %).
pub const MAX_GRADE_FRACTION: f64 = 0.30;

/// Fastest speed accepted, m/s (540 km/h: beyond any road vehicle's).
pub const MAX_SPEED_MPS: f64 = 150.0;

/// Largest change of speed between samples, m/s² (2 g: beyond what tires
/// can give; US06, the hardest EPA schedule, peaks at 3.8 m/s²).
pub const MAX_ACCELERATION_MPS2: f64 = 19.62;

/// Shortest time step accepted, s: every run samples the cycle at its own
/// steps, and a 1 ns step would ask for 10⁹ rows a second.
pub const MIN_TIME_STEP_S: f64 = 1e-3;

/// A speed-against-time schedule with an optional road grade.
///
/// Invariants (checked on construction): at least 2 samples; time finite and
/// increasing by at least 1 ms a step; speed finite, non-negative and at
/// most 150 m/s, changing by at most 2 g between samples; grade finite and
/// within ±30 % (fraction, rise over run, positive uphill).
#[derive(Debug, Clone, PartialEq)]
pub struct DriveCycle {
    name: String,
    time_s: Vec<f64>,
    speed_mps: Vec<f64>,
    grade_fraction: Vec<f64>,
    has_grade: bool,
    /// The shortest interval between samples, s, found on construction
    /// (each backward run asks for it, and the samples never change).
    shortest_step_s: f64,
}

/// Checks one sample against the previous sample's time and speed. Returns
/// the problem as text, so loaders can prefix it with file and line.
pub(crate) fn check_sample(
    previous: Option<(f64, f64)>,
    time_s: f64,
    speed_mps: f64,
    grade_fraction: f64,
) -> std::result::Result<(), String> {
    if !time_s.is_finite() {
        return Err(format!("time {time_s} s is not a finite number"));
    }
    if !speed_mps.is_finite() {
        return Err(format!("speed {speed_mps} m/s is not a finite number"));
    }
    if speed_mps < 0.0 {
        return Err(format!("speed {speed_mps} m/s is negative"));
    }
    if speed_mps > MAX_SPEED_MPS {
        return Err(format!("speed {} m/s is above {MAX_SPEED_MPS} m/s", crate::validate::number(speed_mps)));
    }
    if let Some((previous_time_s, previous_speed_mps)) = previous {
        if time_s <= previous_time_s {
            return Err(format!("time {time_s:.1} s is not after the previous {previous_time_s:.1} s"));
        }
        let step_s = time_s - previous_time_s;
        if step_s < MIN_TIME_STEP_S {
            return Err(format!(
                "time step {step_s:e} s after {previous_time_s} s is shorter than {MIN_TIME_STEP_S} s"
            ));
        }
        let acceleration = (speed_mps - previous_speed_mps) / step_s;
        if acceleration.abs() > MAX_ACCELERATION_MPS2 {
            return Err(format!(
                "speed changes at {acceleration:.1} m/s² from {previous_time_s} s, beyond ±{MAX_ACCELERATION_MPS2} m/s² (2 g)"
            ));
        }
    }
    if !grade_fraction.is_finite() || grade_fraction.abs() > MAX_GRADE_FRACTION {
        return Err(format!("grade {} % is outside ±{} %", grade_fraction * 100.0, MAX_GRADE_FRACTION * 100.0));
    }
    Ok(())
}

impl DriveCycle {
    /// Builds a validated cycle. `grade_fraction`, when given, must have one
    /// value per sample.
    pub fn new(
        name: impl Into<String>,
        time_s: Vec<f64>,
        speed_mps: Vec<f64>,
        grade_fraction: Option<Vec<f64>>,
    ) -> Result<Self> {
        let name = name.into();
        let count = time_s.len();
        if count < 2 {
            return Err(Error::invalid(
                format!("cycle `{name}`"),
                format!("{count} samples"),
                "needs at least 2 samples",
            ));
        }
        let has_grade = grade_fraction.is_some();
        let grade_fraction = grade_fraction.unwrap_or_else(|| vec![0.0; count]);
        if speed_mps.len() != count || grade_fraction.len() != count {
            return Err(Error::invalid(
                format!("cycle `{name}`"),
                format!("{count} times, {} speeds, {} grades", speed_mps.len(), grade_fraction.len()),
                "columns must have equal lengths",
            ));
        }
        for index in 0..count {
            let previous = index.checked_sub(1).map(|i| (time_s[i], speed_mps[i]));
            check_sample(previous, time_s[index], speed_mps[index], grade_fraction[index]).map_err(|rule| {
                let sample = format!(
                    "({} s, {} m/s)",
                    crate::validate::number(time_s[index]),
                    crate::validate::number(speed_mps[index])
                );
                Error::invalid(format!("cycle `{name}` sample {index}"), sample, rule)
            })?;
        }
        let shortest_step_s = time_s.windows(2).map(|pair| pair[1] - pair[0]).fold(f64::INFINITY, f64::min);
        Ok(DriveCycle { name, time_s, speed_mps, grade_fraction, has_grade, shortest_step_s })
    }

    /// The cycle's name (a built-in name or the file stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Sample times, s.
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// Target speeds, m/s.
    pub fn speed_mps(&self) -> &[f64] {
        &self.speed_mps
    }

    /// Road grade as a fraction (rise over run), positive uphill.
    pub fn grade_fraction(&self) -> &[f64] {
        &self.grade_fraction
    }

    /// Whether the source gave a grade column.
    pub fn has_grade(&self) -> bool {
        self.has_grade
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Always false: a valid cycle has at least two samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Duration from the first to the last sample, s.
    pub fn duration_s(&self) -> f64 {
        self.time_s[self.len() - 1] - self.time_s[0]
    }

    /// The shortest interval between samples, s.
    pub fn shortest_step_s(&self) -> f64 {
        self.shortest_step_s
    }

    /// Target speed and grade at time `t_s`, linearly interpolated and held
    /// constant outside the cycle.
    pub fn sample_at(&self, t_s: f64) -> (f64, f64) {
        let times = &self.time_s;
        if t_s <= times[0] {
            return (self.speed_mps[0], self.grade_fraction[0]);
        }
        let last = self.len() - 1;
        if t_s >= times[last] {
            return (self.speed_mps[last], self.grade_fraction[last]);
        }
        // First index whose time exceeds t_s; it is in 1..=last here. On an
        // evenly sampled cycle (every built-in one) the sample's place
        // guesses it, checked against its neighbours; else it is searched.
        let guess = ((t_s - times[0]) / (times[last] - times[0]) * last as f64) as usize + 1;
        let upper = if guess <= last && times[guess - 1] <= t_s && t_s < times[guess] {
            guess
        } else {
            times.partition_point(|&time| time <= t_s)
        };
        let lower = upper - 1;
        let weight = (t_s - times[lower]) / (times[upper] - times[lower]);
        let lerp = |values: &[f64]| values[lower] + weight * (values[upper] - values[lower]);
        (lerp(&self.speed_mps), lerp(&self.grade_fraction))
    }

    /// Linear resampling onto a uniform step `step_s` from the first sample
    /// time; the last sample lands on or before the cycle's end.
    pub fn resample(&self, step_s: f64) -> Result<DriveCycle> {
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(Error::invalid("step_s", step_s, "must be > 0"));
        }
        let start = self.time_s[0];
        let duration = self.duration_s();
        // A tolerance keeps the end sample when the duration is a whole
        // number of steps up to rounding.
        let steps = (duration / step_s + 1e-9).floor() as usize;
        let mut time = Vec::with_capacity(steps + 1);
        let mut speed = Vec::with_capacity(steps + 1);
        let mut grade = Vec::with_capacity(steps + 1);
        for step in 0..=steps {
            let t = start + step as f64 * step_s;
            let (v, g) = self.sample_at(t);
            time.push(t);
            speed.push(v);
            grade.push(g);
        }
        DriveCycle::new(self.name.clone(), time, speed, self.has_grade.then_some(grade))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn triangle() -> DriveCycle {
        DriveCycle::new("t", vec![0.0, 10.0, 20.0], vec![0.0, 10.0, 0.0], None).unwrap()
    }

    #[test]
    fn construction_rejects_bad_samples() {
        assert!(DriveCycle::new("a", vec![0.0], vec![0.0], None).is_err());
        assert!(DriveCycle::new("a", vec![0.0, 0.0], vec![0.0, 1.0], None).is_err());
        assert!(DriveCycle::new("a", vec![0.0, 1.0], vec![0.0, -1.0], None).is_err());
        assert!(DriveCycle::new("a", vec![0.0, 1.0], vec![0.0, f64::NAN], None).is_err());
        assert!(DriveCycle::new("a", vec![0.0, 1.0], vec![0.0, 1.0], Some(vec![0.0, 0.31])).is_err());
        assert!(DriveCycle::new("a", vec![0.0, 1.0], vec![0.0], None).is_err());
        assert!(DriveCycle::new("a", vec![0.0, 1.0], vec![0.0, 1.0], Some(vec![0.0, -0.3])).is_ok());
    }

    /// Regression: a bad sample was refused as `sample 2 = : …`, the
    /// value left blank.
    #[test]
    fn a_bad_sample_is_shown_with_its_time_and_speed() {
        let error = DriveCycle::new("arrays", vec![0.0, 1.0, f64::NAN], vec![0.0, 1.0, 2.0], None).unwrap_err();
        assert_eq!(error.to_string(), "cycle `arrays` sample 2 = (NaN s, 2 m/s): time NaN s is not a finite number");
    }

    /// The shortest step is the smallest difference of neighbouring times,
    /// wherever in the cycle it lies, and a resampled cycle's its step.
    #[test]
    fn the_shortest_step_is_the_smallest_interval() {
        let ragged = DriveCycle::new("r", vec![0.0, 2.0, 2.5, 4.0, 4.25, 9.0], vec![0.0; 6], None).unwrap();
        assert_eq!(ragged.shortest_step_s(), 0.25);
        assert_eq!(triangle().shortest_step_s(), 10.0);
        assert_relative_eq!(ragged.resample(0.1).unwrap().shortest_step_s(), 0.1, max_relative = 1e-9);
    }

    #[test]
    fn interpolation_is_linear_and_held_outside() {
        let cycle = triangle();
        assert_relative_eq!(cycle.sample_at(5.0).0, 5.0);
        assert_relative_eq!(cycle.sample_at(15.0).0, 5.0);
        assert_relative_eq!(cycle.sample_at(-1.0).0, 0.0);
        assert_relative_eq!(cycle.sample_at(25.0).0, 0.0);
        assert_relative_eq!(cycle.sample_at(10.0).0, 10.0);
    }

    /// The guessed sample is the searched one to the bit, on an evenly
    /// sampled cycle and on a ragged one, at the samples and between them.
    #[test]
    fn the_guessed_sample_is_the_searched_one() {
        let reference = |cycle: &DriveCycle, t_s: f64| {
            let times = cycle.time_s();
            let upper = times.iter().position(|&time| time > t_s).expect("inside");
            let weight = (t_s - times[upper - 1]) / (times[upper] - times[upper - 1]);
            let speed = cycle.speed_mps();
            speed[upper - 1] + weight * (speed[upper] - speed[upper - 1])
        };
        let even = triangle().resample(0.1).unwrap();
        let times = vec![0.0, 0.3, 0.31, 2.0, 2.5, 7.0, 7.01, 9.0];
        let ragged = DriveCycle::new("ragged", times, vec![0.0, 1.0, 1.01, 4.0, 3.0, 8.0, 8.02, 0.0], None).unwrap();
        for cycle in [&even, &ragged] {
            let end = cycle.duration_s();
            let mut checked = 0;
            for step in 1..4000 {
                let t_s = end * step as f64 / 4000.0;
                if t_s < end {
                    assert_eq!(cycle.sample_at(t_s).0.to_bits(), reference(cycle, t_s).to_bits(), "{t_s} s");
                    checked += 1;
                }
            }
            for &t_s in &cycle.time_s()[1..cycle.len() - 1] {
                assert_eq!(cycle.sample_at(t_s).0.to_bits(), reference(cycle, t_s).to_bits(), "{t_s} s");
            }
            assert!(checked > 3000);
        }
    }

    #[test]
    fn resampling_to_half_a_second_keeps_the_end_points() {
        let cycle = triangle().resample(0.5).unwrap();
        assert_eq!(cycle.len(), 41);
        assert_relative_eq!(cycle.time_s()[40], 20.0);
        assert_relative_eq!(cycle.speed_mps()[1], 0.5);
        assert!(triangle().resample(0.0).is_err());
        // A step that does not divide the duration stops before the end.
        let coarse = triangle().resample(3.0).unwrap();
        assert_relative_eq!(*coarse.time_s().last().unwrap(), 18.0);
        assert_relative_eq!(*coarse.speed_mps().last().unwrap(), 2.0);
    }
}
