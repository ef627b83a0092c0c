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
