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
