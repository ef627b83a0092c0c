//! A reference path through the double-lane-change course that keeps the
//! whole body inside the cones: the smoothest path, in the sense of least
//! squared jerk of the lateral position along x, for which every part of
//! the body's rectangle stays a margin inside each lane while within that
//! lane's length.
//!
//! Quadratic programme on a grid x_k = x_0 + k·h:
//!
//!   minimise   Σ_k h·(Δ³y_k / h³)²
//!   subject to y_0 = y_1 = y_2 = y_start          (straight approach)
//!              y_{n-1} = y_{n-2} = y_{n-3}         (straight exit)
//!              for every CG station k and lane whose length the body
//!              overlaps, at each end s of the overlap (s measured along
//!              the body from the CG):
//!              right + m + W/2 ≤ y_k + s·(y_{k+1} − y_{k−1})/(2h) ≤ left − m − W/2
//!
//! The side of a straight body at station s lies at y + s·tan ψ ± W/(2·cos ψ)
//! with tan ψ = y'. The constraint uses W/2 for W/(2·cos ψ), which is
//! optimistic by W/2·(1/cos ψ − 1): 4 mm at 5° for W = 2 m. The margin m
//! covers that and the follower's tracking error. Only the ends of the
//! overlap are constrained because the body's side is linear in s.
//!
//! [`min_peak_curvature_per_m`] solves the companion linear programme, the
//! least peak |y''| any path can have under the same constraints: the
//! course's own demand, against which the smooth path is judged.
//!
//! Both are solved with Clarabel, an interior-point solver
//! (docs/DECISIONS.md D18).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::course::{BodyOutline, DoubleLaneChange};
use super::reference_path::{sample_count, ReferencePath};
use crate::error::{Error, Result};

/// Where and how finely the path is planned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanGrid {
    pub start_m: f64,
    pub end_m: f64,
    pub step_m: f64,
}

/// Plans the path for `outline` through `course`, keeping `margin_m` from
/// every cone. An infeasible margin is an error on `analysis.path_margin_m`.
pub fn plan_path(
    course: &DoubleLaneChange,
    outline: &BodyOutline,
    margin_m: f64,
    grid: PlanGrid,
) -> Result<ReferencePath> {
    let problem = CourseProblem::new(course, outline, margin_m, grid)?;
    let count = problem.count;
    // Objective: h·(Δ³y/h³)², assembled as Dᵀ·D with D the third difference.
    let weight = grid.step_m.powi(-5);
    let stencil = [-1.0, 3.0, -3.0, 1.0];
    let mut hessian = Triplets::default();
    for first in 0..count - 3 {
        for (a, coefficient_a) in stencil.iter().enumerate() {
            for (b, coefficient_b) in stencil.iter().enumerate().skip(a) {
                hessian.push(first + a, first + b, 2.0 * weight * coefficient_a * coefficient_b);
            }
        }
    }
    let y = problem.solve(hessian, vec![0.0; count], CourseProblem::no_extra_rows)?;
    Ok(ReferencePath::from_samples(grid.start_m, grid.step_m, y))
}

/// The least peak |y''| (1/m) any path through the course can have with
/// the same constraints as [`plan_path`]: a linear programme in (y, t),
/// minimising t subject to |Δ²y_k| ≤ h²·t. Times v², it is the least peak
/// lateral acceleration the course asks for at speed v.
pub fn min_peak_curvature_per_m(
    course: &DoubleLaneChange,
    outline: &BodyOutline,
    margin_m: f64,
    grid: PlanGrid,
) -> Result<f64> {
    let problem = CourseProblem::new(course, outline, margin_m, grid)?;
    let count = problem.count;
    let peak = count;
    let mut linear = vec![0.0; count + 1];
    linear[peak] = 1.0;
    let step_squared = grid.step_m * grid.step_m;
    let solution = problem.solve(Triplets::default(), linear, |rows, bounds| {
        for middle in 1..count - 1 {
            for sign in [1.0, -1.0] {
                let row = bounds.len();
                rows.push(row, middle - 1, sign);
                rows.push(row, middle, -2.0 * sign);
                rows.push(row, middle + 1, sign);
                rows.push(row, peak, -step_squared);
                bounds.push(0.0);
            }
        }
    })?;
    Ok(solution[peak])
}

/// The straight approach and exit and the body-in-lane rows shared by the
/// planners, over the path samples y_0 … y_{n−1} (the first n variables).
struct CourseProblem {
    count: usize,
    rows: Triplets,
    bounds: Vec<f64>,
    equalities: usize,
    margin_m: f64,
    width_m: f64,
}

impl CourseProblem {
    fn new(course: &DoubleLaneChange, outline: &BodyOutline, margin_m: f64, grid: PlanGrid) -> Result<Self> {
        let count = sample_count(grid.start_m, grid.end_m, grid.step_m);
        let mut problem = CourseProblem {
            count,
            rows: Triplets::default(),
            bounds: Vec::new(),
            equalities: 0,
            margin_m,
            width_m: 2.0 * outline.half_width_m,
        };
        if count < 8 {
            return Err(problem.infeasible(format!("the grid has {count} points; it needs at least 8")));
        }
        let (rows, bounds) = (&mut problem.rows, &mut problem.bounds);
        let start_y = course.lanes[0].centre_m();
        for index in 0..3 {
            rows.push(bounds.len(), index, 1.0);
            bounds.push(start_y);
        }
        for index in [count - 1, count - 2] {
            rows.push(bounds.len(), index, 1.0);
            rows.push(bounds.len(), index - 1, -1.0);
            bounds.push(0.0);
        }
        problem.equalities = bounds.len();
        let half_width = outline.half_width_m;
        for index in 1..count - 1 {
            let x = grid.start_m + index as f64 * grid.step_m;
            for lane in &course.lanes {
                let from = lane.start_m.max(x - outline.rear_m);
                let to = lane.end_m.min(x + outline.front_m);
                if from > to {
                    continue;
                }
                for station in [from - x, to - x] {
                    let slope_weight = station / (2.0 * grid.step_m);
                    for (sign, limit) in
                        [(1.0, lane.left_m - margin_m - half_width), (-1.0, -(lane.right_m + margin_m + half_width))]
                    {
                        let row = bounds.len();
                        rows.push(row, index, sign);
                        rows.push(row, index + 1, sign * slope_weight);
                        rows.push(row, index - 1, -sign * slope_weight);
                        bounds.push(limit);
                    }
                }
            }
        }
        Ok(problem)
    }

    fn no_extra_rows(_: &mut Triplets, _: &mut Vec<f64>) {}

    fn infeasible(&self, why: String) -> Error {
        Error::Invalid {
            key: "analysis.path_margin_m".into(),
            value: self.margin_m.to_string(),
            rule: format!(
                "no path through the course keeps a body {:.3} m wide this far from the cones: {why}",
                self.width_m
            ),
        }
    }

    /// Minimises ½·zᵀ·P·z + qᵀ·z over z (at least the n path samples) with
    /// the course rows plus the inequality rows `extra` appends.
    fn solve(
        mut self,
        hessian: Triplets,
        linear: Vec<f64>,
        extra: impl FnOnce(&mut Triplets, &mut Vec<f64>),
    ) -> Result<Vec<f64>> {
        let variables = linear.len();
        extra(&mut self.rows, &mut self.bounds);
        let inequalities = self.bounds.len() - self.equalities;
        let hessian = hessian.into_matrix(variables, variables);
        let rows = std::mem::take(&mut self.rows).into_matrix(self.bounds.len(), variables);
        let cones = [SupportedConeT::ZeroConeT(self.equalities), SupportedConeT::NonnegativeConeT(inequalities)];
        let settings = DefaultSettings { verbose: false, ..DefaultSettings::default() };
        let mut solver = DefaultSolver::new(&hessian, &linear, &rows, &self.bounds, &cones, settings)
            .map_err(|error| self.infeasible(format!("the solver refused the problem: {error}")))?;
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            status => return Err(self.infeasible(format!("solver status {status:?}"))),
        }
        let solution = std::mem::take(&mut solver.solution.x);
        if solution.iter().any(|value| !value.is_finite()) {
            return Err(self.infeasible("the solver returned a non-finite path".into()));
        }
        Ok(solution)
    }
}

/// A sparse matrix under assembly; repeated entries add.
#[derive(Default)]
struct Triplets {
    rows: Vec<usize>,
    columns: Vec<usize>,
    values: Vec<f64>,
}

impl Triplets {
    fn push(&mut self, row: usize, column: usize, value: f64) {
        self.rows.push(row);
        self.columns.push(column);
        self.values.push(value);
    }

    fn into_matrix(self, row_count: usize, column_count: usize) -> CscMatrix<f64> {
        CscMatrix::new_from_triplets(row_count, column_count, self.rows, self.columns, self.values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OUTLINE: BodyOutline = BodyOutline { front_m: 2.28, rear_m: 2.77, half_width_m: 1.007 };
    const GRID: PlanGrid = PlanGrid { start_m: -30.0, end_m: 140.0, step_m: 0.5 };

    /// The worst cone violation of a body that follows `path` with its
    /// heading along the path, sampled every 5 cm.
    fn violation_along(course: &DoubleLaneChange, path: &ReferencePath) -> f64 {
        (0..=3000)
            .map(|i| -20.0 + f64::from(i) * 0.05)
            .map(|x| {
                let heading = ((path.y_m(x + 0.05) - path.y_m(x - 0.05)) / 0.1).atan();
                course.body_violation_m(&OUTLINE.corners(x, path.y_m(x), heading))
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_planned_path_keeps_the_body_inside_the_cones_with_a_third_of_the_lane_centres_curvature() {
        let course = DoubleLaneChange::iso_3888_1(2.014);
        let planned = plan_path(&course, &OUTLINE, 0.1, GRID).expect("feasible");
        let centres = ReferencePath::lane_centres(&course, GRID.start_m, GRID.end_m, GRID.step_m);
        assert_eq!(violation_along(&course, &planned), 0.0, "planned path");
        // And it asks for less curvature: at 22.2 m/s, 0.0079 1/m is 3.9 m/s².
        assert!(planned.max_curvature_per_m() < 0.0079, "{}", planned.max_curvature_per_m());
        assert!(centres.max_curvature_per_m() > 3.0 * planned.max_curvature_per_m());
        // Straight in and straight out.
        assert!(planned.y_m(-30.0).abs() < 1e-6);
        let samples = planned.samples_y_m();
        assert!((samples[samples.len() - 1] - samples[samples.len() - 3]).abs() < 1e-6);
    }

    #[test]
    fn the_planned_path_peaks_near_the_least_peak_curvature_any_path_can_have() {
        let course = DoubleLaneChange::iso_3888_1(2.014);
        let planned = plan_path(&course, &OUTLINE, 0.1, GRID).expect("feasible");
        let least = min_peak_curvature_per_m(&course, &OUTLINE, 0.1, GRID).expect("feasible");
        let samples = planned.samples_y_m();
        let planned_peak = samples
            .windows(3)
            .map(|w| (w[0] - 2.0 * w[1] + w[2]).abs() / (GRID.step_m * GRID.step_m))
            .fold(0.0, f64::max);
        // No path beats the bound; least jerk costs under 25 % over it.
        assert!(least <= planned_peak * (1.0 + 1e-6), "{least} vs {planned_peak}");
        assert!(planned_peak < 1.25 * least, "{least} vs {planned_peak}");
        // A tighter margin leaves more room, so a lower bound.
        let loose = min_peak_curvature_per_m(&course, &OUTLINE, 0.0, GRID).expect("feasible");
        assert!(loose < least, "{loose} vs {least}");
    }

    #[test]
    fn a_wider_margin_than_the_lanes_allow_is_an_error() {
        let course = DoubleLaneChange::iso_3888_1(2.014);
        // Lane A leaves 0.226 m a side.
        let error = plan_path(&course, &OUTLINE, 0.25, GRID).expect_err("infeasible");
        let message = error.to_string();
        assert!(message.contains("analysis.path_margin_m = 0.25"), "{message}");
        assert!(min_peak_curvature_per_m(&course, &OUTLINE, 0.25, GRID).is_err());
    }
}
