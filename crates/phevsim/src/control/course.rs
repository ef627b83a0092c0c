//! The ISO 3888-1 double-lane-change course and the body outline that must
//! stay inside it.
//!
//! Course (W = vehicle width): lane A 15 m long, 1.1·W + 0.25 m wide; a 30 m
//! transition; lane B 25 m long, 1.2·W + 0.25 m wide, offset 3.5 m; a 25 m
//! transition; lane C 15 m long, 1.3·W + 0.25 m wide. phevsim reads the
//! offset as the distance from the right boundary of lane A to the right
//! boundary of lane B, with lanes A and C sharing their right boundary
//! (docs/DECISIONS.md D15).
//!
//! Axes: x along the course, y to the left, heading positive turning left.
//! A cone is hit when any part of the body's rectangle lies outside a
//! lane's boundaries while within that lane's length.

/// One coned lane of the course.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lane {
    pub start_m: f64,
    pub end_m: f64,
    pub right_m: f64,
    pub left_m: f64,
}

impl Lane {
    pub fn centre_m(&self) -> f64 {
        0.5 * (self.left_m + self.right_m)
    }

    /// How far the point (x, y) lies outside this lane, m (0 inside it or
    /// beyond its length).
    fn violation_m(&self, x_m: f64, y_m: f64) -> f64 {
        if (self.start_m..=self.end_m).contains(&x_m) {
            (self.right_m - y_m).max(y_m - self.left_m).max(0.0)
        } else {
            0.0
        }
    }
}

/// The ISO 3888-1 course.
#[derive(Debug, Clone, PartialEq)]
pub struct DoubleLaneChange {
    pub lanes: [Lane; 3],
}

impl DoubleLaneChange {
    /// The course for a vehicle `width_m` wide, starting at x = 0 and
    /// centred on y = 0 in lane A.
    pub fn iso_3888_1(width_m: f64) -> Self {
        let widths = [1.1 * width_m + 0.25, 1.2 * width_m + 0.25, 1.3 * width_m + 0.25];
        let right_a = -0.5 * widths[0];
        let right_b = right_a + 3.5;
        DoubleLaneChange {
            lanes: [
                Lane { start_m: 0.0, end_m: 15.0, right_m: right_a, left_m: right_a + widths[0] },
                Lane { start_m: 45.0, end_m: 70.0, right_m: right_b, left_m: right_b + widths[1] },
                Lane { start_m: 95.0, end_m: 110.0, right_m: right_a, left_m: right_a + widths[2] },
            ],
        }
    }

    /// Where the course ends, m.
    pub fn end_m(&self) -> f64 {
        self.lanes[2].end_m
    }

    /// How far the point (x, y) lies outside the coned lane it is in, m
    /// (0 inside a lane or between lanes).
    pub fn cone_violation_m(&self, x_m: f64, y_m: f64) -> f64 {
        self.lanes.iter().map(|lane| lane.violation_m(x_m, y_m)).fold(0.0, f64::max)
    }

    /// How far any part of a body with these `corners` (in order around the
    /// rectangle) lies outside the lane it is in, m.
    ///
    /// The extremes of the rectangle within a lane's length lie at a corner
    /// inside that length or where an edge crosses the lane's first or last
    /// cone, so those points are all that is checked.
    pub fn body_violation_m(&self, corners: &[(f64, f64); 4]) -> f64 {
        let mut worst: f64 = 0.0;
        for (index, &(x, y)) in corners.iter().enumerate() {
            worst = worst.max(self.cone_violation_m(x, y));
            let (next_x, next_y) = corners[(index + 1) % 4];
            for lane in &self.lanes {
                for cone_x in [lane.start_m, lane.end_m] {
                    let crosses = (x - cone_x) * (next_x - cone_x) <= 0.0 && x != next_x;
                    if crosses {
                        let edge_y = y + (next_y - y) * (cone_x - x) / (next_x - x);
                        worst = worst.max(lane.violation_m(cone_x, edge_y));
                    }
                }
            }
        }
        worst
    }
}

/// The body's plan-view rectangle about the CG.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyOutline {
    /// CG to the front bumper, m (> 0).
    pub front_m: f64,
    /// CG to the rear bumper, m (> 0).
    pub rear_m: f64,
    pub half_width_m: f64,
}

impl BodyOutline {
    /// The corners (x, y) of a body with its CG at (x, y) and this heading,
    /// in order around the rectangle: front left, front right, rear right,
    /// rear left.
    pub fn corners(&self, x_m: f64, y_m: f64, heading_rad: f64) -> [(f64, f64); 4] {
        let (sin, cos) = heading_rad.sin_cos();
        let (front, rear, half) = (self.front_m, -self.rear_m, self.half_width_m);
        [(front, half), (front, -half), (rear, -half), (rear, half)]
            .map(|(along, across)| (x_m + along * cos - across * sin, y_m + along * sin + across * cos))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const OUTLINE: BodyOutline = BodyOutline { front_m: 2.0, rear_m: 3.0, half_width_m: 1.0 };

    #[test]
    fn course_geometry_follows_iso_3888_1() {
        let course = DoubleLaneChange::iso_3888_1(2.0);
        let [a, b, c] = course.lanes;
        assert_relative_eq!(a.left_m - a.right_m, 2.45);
        assert_relative_eq!(b.left_m - b.right_m, 2.65);
        assert_relative_eq!(c.left_m - c.right_m, 2.85);
        assert_relative_eq!(b.right_m - a.right_m, 3.5);
        assert_eq!(course.cone_violation_m(5.0, 0.0), 0.0);
        assert_relative_eq!(course.cone_violation_m(5.0, 2.225), 1.0, max_relative = 1e-12);
        assert_eq!(course.cone_violation_m(30.0, 10.0), 0.0, "no cones in a transition");
    }

    #[test]
    fn a_centred_straight_body_clears_lane_a() {
        let course = DoubleLaneChange::iso_3888_1(2.0);
        assert_eq!(course.body_violation_m(&OUTLINE.corners(7.5, 0.0, 0.0)), 0.0);
        // 0.3 m left: the left side is 0.075 m over the 1.225 m half-lane.
        assert_relative_eq!(course.body_violation_m(&OUTLINE.corners(7.5, 0.3, 0.0)), 0.075, max_relative = 1e-9);
    }

    #[test]
    fn an_edge_across_the_last_cone_is_caught_though_no_corner_is_in_the_lane() {
        let course = DoubleLaneChange::iso_3888_1(2.0);
        // CG 1 m past lane A's end, heading 20° right: the rear corners are
        // inside lane A and clear, but the right edge, where it crosses the
        // last cone at x = 15 m, is 0.27 m outside.
        let (x, y, heading) = (16.0, -0.8, -0.35);
        let corners = OUTLINE.corners(x, y, heading);
        let corner_worst = corners.iter().map(|&(cx, cy)| course.cone_violation_m(cx, cy)).fold(0.0, f64::max);
        let body_worst = course.body_violation_m(&corners);
        assert_eq!(corner_worst, 0.0);
        assert!(body_worst > 0.25, "edge {body_worst}");
        // The right edge's y at x = 15 m, by hand.
        let (sin, cos) = f64::sin_cos(heading);
        let rear_right = (x - 3.0 * cos + sin, y - 3.0 * sin - cos);
        let along = (15.0 - rear_right.0) / cos;
        let edge_y = rear_right.1 + along * sin;
        assert_relative_eq!(body_worst, -1.225 - edge_y, max_relative = 1e-9);
    }

    #[test]
    fn corners_go_round_the_rectangle() {
        let corners = OUTLINE.corners(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        assert_relative_eq!(corners[0].0, -1.0, epsilon = 1e-12);
        assert_relative_eq!(corners[0].1, 2.0, epsilon = 1e-12);
        assert_relative_eq!(corners[2].0, 1.0, epsilon = 1e-12);
        assert_relative_eq!(corners[2].1, -3.0, epsilon = 1e-12);
    }
}
