//! The ISO 3888-1 double-lane-change course and a look-ahead path
//! follower.
//!
//! Course (W = vehicle width): lane A 15 m long, 1.1·W + 0.25 m wide; a 30 m
//! transition; lane B 25 m long, 1.2·W + 0.25 m wide, offset 3.5 m; a 25 m
//! transition; lane C 15 m long, 1.3·W + 0.25 m wide. phevsim reads the
//! offset as the distance from the right boundary of lane A to the right
//! boundary of lane B, with lanes A and C sharing their right boundary
//! (docs/DECISIONS.md). The reference path runs along the lane centres with
//! half-cosine transitions.
//!
//! Follower: pure pursuit plus a curvature feed-forward. From the rear
//! axle, aim at the path point a look-ahead distance L_d = max(L_min, k·v)
//! ahead: δ_fb = atan(2·L·sin η / L_d), with η the bearing of that point
//! from the heading and L the wheelbase. Pure pursuit alone cuts corners by
//! about L_d²·κ/2; the feed-forward δ_ff = (L + K_us·v²)·κ(x + v·t_ff) steers
//! for the path's own curvature κ, previewed by t_ff, with K_us the
//! understeer gradient. The feedback then acts on the curvature error only:
//! δ = δ_ff + δ_fb − atan(L·κ_la) with κ_la the curvature pure pursuit
//! would ask for on the path itself.

/// One coned lane of the course.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lane {
    pub start_m: f64,
    pub end_m: f64,
    pub right_m: f64,
    pub left_m: f64,
}

impl Lane {
    fn centre_m(&self) -> f64 {
        0.5 * (self.left_m + self.right_m)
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

    /// Lateral position of the reference path at `x_m`.
    pub fn path_y_m(&self, x_m: f64) -> f64 {
        let [a, b, c] = self.lanes;
        let blend = |from: f64, to: f64, start: f64, end: f64| {
            let s = ((x_m - start) / (end - start)).clamp(0.0, 1.0);
            from + (to - from) * 0.5 * (1.0 - (std::f64::consts::PI * s).cos())
        };
        if x_m <= a.end_m {
            a.centre_m()
        } else if x_m < b.start_m {
            blend(a.centre_m(), b.centre_m(), a.end_m, b.start_m)
        } else if x_m <= b.end_m {
            b.centre_m()
        } else if x_m < c.start_m {
            blend(b.centre_m(), c.centre_m(), b.end_m, c.start_m)
        } else {
            c.centre_m()
        }
    }

    /// Curvature of the reference path at `x_m` (d²y/dx² over
    /// (1 + (dy/dx)²)^1.5), 1/m, positive turning left.
    pub fn path_curvature_per_m(&self, x_m: f64) -> f64 {
        const STEP_M: f64 = 0.05;
        let (before, here, after) = (self.path_y_m(x_m - STEP_M), self.path_y_m(x_m), self.path_y_m(x_m + STEP_M));
        let slope = (after - before) / (2.0 * STEP_M);
        let second = (after - 2.0 * here + before) / (STEP_M * STEP_M);
        second / (1.0 + slope * slope).powf(1.5)
    }

    /// How far a point at (x, y) lies outside the coned lane it is in, m
    /// (0 inside a lane or between lanes).
    pub fn cone_violation_m(&self, x_m: f64, y_m: f64) -> f64 {
        self.lanes
            .iter()
            .filter(|lane| (lane.start_m..=lane.end_m).contains(&x_m))
            .map(|lane| (lane.right_m - y_m).max(y_m - lane.left_m).max(0.0))
            .fold(0.0, f64::max)
    }
}

/// The follower's gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathFollower {
    pub min_lookahead_m: f64,
    pub lookahead_time_s: f64,
    pub max_steer_rad: f64,
    /// Understeer gradient for the feed-forward, rad per m/s² (0: none).
    pub understeer_gradient_rad_per_mps2: f64,
    /// Preview of the curvature feed-forward, s (0: no feed-forward).
    pub feed_forward_preview_s: f64,
}

impl PathFollower {
    /// Road-wheel steer angle toward the look-ahead point.
    ///
    /// `rear_axle` is the rear-axle centre (X, Y) and `heading_rad` the
    /// vehicle's heading in the course's axes.
    pub fn steer_rad(
        &self,
        course: &DoubleLaneChange,
        rear_axle: (f64, f64),
        heading_rad: f64,
        speed_mps: f64,
        wheelbase_m: f64,
    ) -> f64 {
        let lookahead = self.min_lookahead_m.max(self.lookahead_time_s * speed_mps);
        // The path is nearly straight in x: the target lies about L_d ahead.
        let target_x = rear_axle.0 + lookahead * heading_rad.cos();
        let target_y = course.path_y_m(target_x);
        let bearing = (target_y - rear_axle.1).atan2(target_x - rear_axle.0) - heading_rad;
        let distance = (target_x - rear_axle.0).hypot(target_y - rear_axle.1);
        let feedback = (2.0 * wheelbase_m * bearing.sin() / distance).atan();
        let steer = if self.feed_forward_preview_s > 0.0 {
            let preview_x = rear_axle.0 + speed_mps * self.feed_forward_preview_s;
            let curvature = course.path_curvature_per_m(preview_x);
            let feed_forward =
                (wheelbase_m + self.understeer_gradient_rad_per_mps2 * speed_mps * speed_mps) * curvature;
            // What pure pursuit would already ask for on the path itself:
            // the chord to a point L_d ahead on a curve of curvature κ.
            let on_path = (wheelbase_m * course.path_curvature_per_m(rear_axle.0 + 0.5 * lookahead)).atan();
            feed_forward + feedback - on_path
        } else {
            feedback
        };
        steer.clamp(-self.max_steer_rad, self.max_steer_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn course_geometry_follows_iso_3888_1() {
        let course = DoubleLaneChange::iso_3888_1(2.0);
        let [a, b, c] = course.lanes;
        assert_relative_eq!(a.left_m - a.right_m, 2.45);
        assert_relative_eq!(b.left_m - b.right_m, 2.65);
        assert_relative_eq!(c.left_m - c.right_m, 2.85);
        assert_relative_eq!(b.right_m - a.right_m, 3.5);
        assert_relative_eq!(course.path_y_m(5.0), 0.0);
        assert_relative_eq!(course.path_y_m(60.0), b.centre_m());
        assert_eq!(course.cone_violation_m(5.0, 0.0), 0.0);
        assert_relative_eq!(course.cone_violation_m(5.0, 2.225), 1.0, max_relative = 1e-12);
        assert_eq!(course.cone_violation_m(30.0, 10.0), 0.0, "no cones in a transition");
    }

    #[test]
    fn follower_steers_toward_the_path() {
        let course = DoubleLaneChange::iso_3888_1(2.0);
        let follower = PathFollower {
            min_lookahead_m: 5.0,
            lookahead_time_s: 0.5,
            max_steer_rad: 0.5,
            understeer_gradient_rad_per_mps2: 0.002,
            feed_forward_preview_s: 0.1,
        };
        // Right of the path: steer left (positive).
        assert!(follower.steer_rad(&course, (0.0, -1.0), 0.0, 20.0, 2.954) > 0.0);
        assert!(follower.steer_rad(&course, (0.0, 1.0), 0.0, 20.0, 2.954) < 0.0);
        assert_relative_eq!(follower.steer_rad(&course, (0.0, 0.0), 0.0, 20.0, 2.954), 0.0);
        // On the straight lanes the path has no curvature; in a transition it does.
        assert_relative_eq!(course.path_curvature_per_m(5.0), 0.0);
        assert!(course.path_curvature_per_m(16.0) > 0.0, "turning left into lane B");
        assert!(course.path_curvature_per_m(44.0) < 0.0, "straightening into lane B");
    }
}
