//! Figures: the data a figure shows (series, panels, grids, map labels)
//! and the contour tracing, always; their SVG rendering through `plotters`
//! behind the `plots` feature, which the `phevsim` command enables, so that
//! the library runs and tests without it.

mod contour;
#[cfg(feature = "plots")]
mod svg;

pub use contour::{contour_segments, Segment};
#[cfg(feature = "plots")]
pub use svg::{contour_map, time_series, xy_curves};

/// Most points a figure draws of one line, or of a map's operating points:
/// beyond a few thousand a figure shows nothing more, and a 10⁶ s cycle
/// made a 92 MB SVG.
pub const MAX_FIGURE_POINTS: usize = 4000;

/// `points` thinned to at most `max_points` (≥ 4), keeping the shape a
/// figure shows: the first and last points and, in each of equal buckets
/// along the series, its lowest and highest y in their order.
pub fn thin(points: Vec<(f64, f64)>, max_points: usize) -> Vec<(f64, f64)> {
    let max_points = max_points.max(4);
    if points.len() <= max_points {
        return points;
    }
    let inner = &points[1..points.len() - 1];
    let buckets = (max_points - 2) / 2;
    let mut thinned = Vec::with_capacity(max_points);
    thinned.push(points[0]);
    for bucket in 0..buckets {
        let slice = &inner[bucket * inner.len() / buckets..(bucket + 1) * inner.len() / buckets];
        let by_y = |a: &(usize, &(f64, f64)), b: &(usize, &(f64, f64))| a.1 .1.total_cmp(&b.1 .1);
        let (Some((low_at, low)), Some((high_at, high))) =
            (slice.iter().enumerate().min_by(by_y), slice.iter().enumerate().max_by(by_y))
        else {
            continue;
        };
        match low_at.cmp(&high_at) {
            std::cmp::Ordering::Equal => thinned.push(*low),
            std::cmp::Ordering::Less => thinned.extend([*low, *high]),
            std::cmp::Ordering::Greater => thinned.extend([*high, *low]),
        }
    }
    thinned.push(points[points.len() - 1]);
    thinned
}

/// A corner of a figure's axes, where its legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendCorner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

impl LegendCorner {
    /// In the order they are preferred when the lines leave several free.
    const PREFERRED: [LegendCorner; 4] =
        [LegendCorner::UpperRight, LegendCorner::UpperLeft, LegendCorner::LowerRight, LegendCorner::LowerLeft];

    /// Whether the point (u, v), as fractions of the axes' width and
    /// height from the lower left, lies under a legend of `size` (the
    /// same fractions) in this corner.
    fn covers(self, size: (f64, f64), (u, v): (f64, f64)) -> bool {
        let right = matches!(self, LegendCorner::UpperRight | LegendCorner::LowerRight);
        let upper = matches!(self, LegendCorner::UpperRight | LegendCorner::UpperLeft);
        let across = if right { u >= 1.0 - size.0 } else { u <= size.0 };
        let up = if upper { v >= 1.0 - size.1 } else { v <= size.1 };
        across && up
    }
}

/// The corner whose legend, of `size` (fractions of the axes' width and
/// height), hides least of `lines` (each a polyline in data coordinates,
/// a single point for a marker) drawn on axes spanning `x_range` and
/// `y_range`: a fixed corner hid a trace where the trace ran through it.
/// The lines are sampled every half percent of the axes along their
/// length, so that a long straight segment counts for what it crosses.
pub fn legend_corner<'a>(
    lines: impl IntoIterator<Item = &'a [(f64, f64)]>,
    x_range: std::ops::Range<f64>,
    y_range: std::ops::Range<f64>,
    size: (f64, f64),
) -> LegendCorner {
    const SAMPLE_SPACING: f64 = 0.005;
    const MAX_SAMPLES_PER_SEGMENT: f64 = 400.0;
    let scale = |value: f64, range: &std::ops::Range<f64>| (value - range.start) / (range.end - range.start);
    let to_axes = |(x, y): (f64, f64)| (scale(x, &x_range), scale(y, &y_range));
    let mut hidden = [0usize; 4];
    let mut count = |point: (f64, f64)| {
        if point.0.is_finite() && point.1.is_finite() {
            for (corner, hidden) in LegendCorner::PREFERRED.iter().zip(&mut hidden) {
                *hidden += usize::from(corner.covers(size, point));
            }
        }
    };
    for line in lines {
        let Some(first) = line.first() else { continue };
        count(to_axes(*first));
        for pair in line.windows(2) {
            let (start, end) = (to_axes(pair[0]), to_axes(pair[1]));
            let length = (end.0 - start.0).hypot(end.1 - start.1);
            let samples = (length / SAMPLE_SPACING).ceil().clamp(1.0, MAX_SAMPLES_PER_SEGMENT);
            // A non-finite end makes the length NaN, which the clamp passes on.
            let samples = if samples.is_nan() { 1 } else { samples as usize };
            for index in 1..=samples {
                let along = index as f64 / samples as f64;
                count((start.0 + along * (end.0 - start.0), start.1 + along * (end.1 - start.1)));
            }
        }
    }
    let least = hidden.iter().copied().min().unwrap_or(0);
    let at = hidden.iter().position(|hidden| *hidden == least).unwrap_or(0);
    LegendCorner::PREFERRED[at]
}

/// One line: a label and its x and y values (equal lengths).
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    pub label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
}

/// One set of axes of a time-series figure.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    /// The y-axis label, with its unit.
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
}

/// A scalar field z(x, y) on a rectangular grid: `z[i][j]` at `(x[i], y[j])`.
#[derive(Debug, Clone, Copy)]
pub struct Grid<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub z: &'a [Vec<f64>],
}

/// Labels of a contour map.
#[derive(Debug, Clone, Copy)]
pub struct MapLabels<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// Name and unit of the mapped quantity, for the legend.
    pub z_label: &'a str,
    /// Legend entry of the operating points.
    pub points_label: &'a str,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corner_for(lines: &[&[(f64, f64)]]) -> LegendCorner {
        legend_corner(lines.iter().copied(), 0.0..1.0, 0.0..1.0, (0.3, 0.2))
    }

    #[test]
    fn the_legend_goes_where_the_lines_leave_room() {
        assert_eq!(corner_for(&[]), LegendCorner::UpperRight, "free axes keep the usual corner");
        // A rising line crosses the lower left and upper right.
        assert_eq!(corner_for(&[&[(0.0, 0.0), (1.0, 1.0)]]), LegendCorner::UpperLeft);
        // A trace along the top, and one along the top and the left.
        assert_eq!(corner_for(&[&[(0.0, 0.9), (1.0, 0.9)]]), LegendCorner::LowerRight);
        assert_eq!(corner_for(&[&[(0.0, 0.9), (1.0, 0.9)], &[(0.1, 0.0), (0.1, 1.0)]]), LegendCorner::LowerRight);
        // Two end points alone would miss it: the segment between them is sampled.
        assert_eq!(corner_for(&[&[(0.5, 0.95), (1.0, 0.95)], &[(0.0, 0.95), (0.5, 0.95)]]), LegendCorner::LowerRight);
        // Lines everywhere: the corner that hides least, not the usual one.
        let busy: &[(f64, f64)] = &[(0.0, 0.95), (1.0, 0.95), (1.0, 0.05), (0.5, 0.05)];
        assert_eq!(corner_for(&[busy]), LegendCorner::LowerLeft);
        // Markers count as points, and non-finite values are passed over.
        assert_eq!(corner_for(&[&[(0.9, 0.9)], &[(f64::NAN, 0.1)], &[(0.1, f64::INFINITY)]]), LegendCorner::UpperLeft);
    }

    /// Regression (issue "Reliability", item 20): long runs were drawn
    /// point by point.
    #[test]
    fn thinning_keeps_the_ends_and_every_extreme_within_the_cap() {
        let points: Vec<(f64, f64)> = (0..1_000_000)
            .map(|i| (f64::from(i), (f64::from(i) * 0.001).sin() + if i == 777_777 { 5.0 } else { 0.0 }))
            .collect();
        let thinned = thin(points.clone(), MAX_FIGURE_POINTS);
        assert!(thinned.len() <= MAX_FIGURE_POINTS, "{}", thinned.len());
        assert_eq!((thinned[0], thinned[thinned.len() - 1]), (points[0], points[999_999]));
        assert!(thinned.contains(&points[777_777]), "the spike survives");
        let lowest = points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert!(thinned.iter().any(|p| p.1 == lowest));
        assert!(thinned.windows(2).all(|pair| pair[1].0 > pair[0].0), "still in order");
        assert_eq!(thin(points[..10].to_vec(), MAX_FIGURE_POINTS), points[..10].to_vec());
    }
}
