//! SVG rendering through `plotters` (the `plots` feature): time series on
//! stacked axes, x–y curves and contour maps with a run's operating points
//! overlaid. Every figure has a title, axis labels with units and a legend,
//! and is written whole (atomically).

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{contour_segments, Grid, MapLabels, Panel, Series};
use crate::error::{Error, Result};

const WIDTH_PX: u32 = 960;
const PANEL_HEIGHT_PX: u32 = 300;
/// Matplotlib's ten "tab10" colours: an engine map's nine BSFC levels each
/// get their own (with eight, 250 and 1000 g/kWh were both blue).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A title's font at `nominal_px`, smaller where the title would be wider
/// than the figure: a fixed size cut long titles off at both edges.
/// plotters writes a font of size s as s / 1.24 px in the SVG (22 → 17.74),
/// and the width is reckoned at 0.6 em a character of that, above DejaVu
/// Sans's mean for text (plotters' SVG backend measures no font).
fn title_font(title: &str, nominal_px: u32) -> (&'static str, u32) {
    const SVG_PX_PER_SIZE: f64 = 1.0 / 1.24;
    const EM_PER_CHARACTER: f64 = 0.6;
    const SMALLEST: u32 = 13;
    let characters = title.chars().count().max(1) as f64;
    let fitting = (f64::from(WIDTH_PX) * 0.96 / (EM_PER_CHARACTER * SVG_PX_PER_SIZE * characters)).floor();
    let size = if fitting >= f64::from(nominal_px) { nominal_px } else { (fitting as u32).max(SMALLEST) };
    ("sans-serif", size)
}

fn color(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

fn plot_error(path: &Path, error: impl std::fmt::Display) -> Error {
    Error::Plot { path: path.display().to_string(), message: error.to_string() }
}

/// The padded range of the finite values, never empty.
fn range<'a>(values: impl Iterator<Item = &'a f64>) -> std::ops::Range<f64> {
    let (low, high) = values
        .filter(|value| value.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), value| (low.min(*value), high.max(*value)));
    if !low.is_finite() {
        return 0.0..1.0;
    }
    let span = high - low;
    let pad = if span > 0.0 { 0.05 * span } else { 0.5 * low.abs().max(1.0) };
    (low - pad)..(high + pad)
}

/// Finite (x, y) pairs of a series, thinned for drawing.
fn points(series: &Series<'_>) -> Vec<(f64, f64)> {
    let finite: Vec<(f64, f64)> =
        series.x.iter().zip(series.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, *y)).collect();
    super::thin(finite, super::MAX_FIGURE_POINTS)
}

fn save_svg(path: &Path, svg: &str) -> Result<()> {
    crate::results::write_atomic(path, |writer| writer.write_all(svg.as_bytes()))
}

/// Draws lines on one set of axes and returns nothing but errors.
fn draw_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: Option<&str>,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> std::result::Result<(), String> {
    let x_range = range(series.iter().flat_map(|line| line.x.iter()));
    let y_range = range(series.iter().flat_map(|line| line.y.iter()));
    let mut builder = ChartBuilder::on(area);
    builder.margin(12).x_label_area_size(40).y_label_area_size(64);
    if let Some(caption) = caption {
        builder.caption(caption, title_font(caption, 22));
    }
    let mut chart = builder.build_cartesian_2d(x_range, y_range).map_err(|error| error.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style(("sans-serif", 17))
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|error| error.to_string())?;
    let drawn: Vec<Vec<(f64, f64)>> = series.iter().map(points).collect();
    for (index, (line, drawn)) in series.iter().zip(&drawn).enumerate() {
        let line_color = color(index);
        chart
            .draw_series(LineSeries::new(drawn.iter().copied(), line_color.stroke_width(2)))
            .map_err(|error| error.to_string())?
            .label(line.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], line_color.stroke_width(2)));
    }
    let labels: Vec<&str> = series.iter().map(|line| line.label).collect();
    draw_legend(&mut chart, &labels, drawn.iter().map(Vec::as_slice))
}

const LEGEND_FONT: (&str, u32) = ("sans-serif", 15);
/// Between the axes and a legend drawn beside them, px.
const LEGEND_GAP_PX: u32 = 12;

/// The legend box's width and height as plotters lays it out, px: the
/// labels' text, a 30 px key and 10 px margins about both.
fn legend_box_px(labels: &[&str]) -> std::result::Result<(u32, u32), String> {
    let mut text = MultiLineText::<_, &str>::new((0, 0), LEGEND_FONT);
    for label in labels {
        text.push_line(*label);
    }
    let (text_width, text_height) = text.estimate_dimension().map_err(|error| error.to_string())?;
    let pixels = |length: i32| u32::try_from(length).unwrap_or(0);
    Ok((pixels(text_width) + 30 + 20, pixels(text_height) + 20))
}

/// The legend of a figure with lines on one set of axes, in the corner of
/// the axes where it hides least of `lines` (in data coordinates), top
/// right where that is free.
fn draw_legend<'a, 'b, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    labels: &[&str],
    lines: impl IntoIterator<Item = &'b [(f64, f64)]>,
) -> std::result::Result<(), String> {
    let (area_width, area_height) = chart.plotting_area().dim_in_pixel();
    // The box stands 5 px off the axes' edges.
    let (box_width, box_height) = legend_box_px(labels)?;
    let size = (
        f64::from(box_width + 5) / f64::from(area_width.max(1)),
        f64::from(box_height + 5) / f64::from(area_height.max(1)),
    );
    let position = match super::legend_corner(lines, chart.x_range(), chart.y_range(), size) {
        super::LegendCorner::UpperRight => SeriesLabelPosition::UpperRight,
        super::LegendCorner::UpperLeft => SeriesLabelPosition::UpperLeft,
        super::LegendCorner::LowerRight => SeriesLabelPosition::LowerRight,
        super::LegendCorner::LowerLeft => SeriesLabelPosition::LowerLeft,
    };
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(LEGEND_FONT)
        .draw()
        .map_err(|error| error.to_string())
}

/// What a legend entry shows beside its label.
#[derive(Debug, Clone, Copy)]
enum LegendKey {
    Line(RGBColor),
    Dot,
}

/// A legend drawn on the figure (`root`) beside the axes rather than on
/// them, its box's upper left corner at `corner` (px), laid out as
/// plotters lays its own: the same box, key area and margins.
fn draw_legend_beside<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    corner: (i32, i32),
    entries: &[(&str, LegendKey)],
) -> std::result::Result<(), String> {
    const MARGIN_PX: i32 = 10;
    const KEY_PX: i32 = 30;
    let labels: Vec<&str> = entries.iter().map(|(label, _)| *label).collect();
    let (width, height) = legend_box_px(&labels)?;
    let pixels = |length: u32| i32::try_from(length).unwrap_or(i32::MAX);
    let far = (corner.0 + pixels(width), corner.1 + pixels(height));
    let fail = |error: DrawingAreaErrorKind<DB::ErrorType>| error.to_string();
    root.draw(&Rectangle::new([corner, far], WHITE.filled())).map_err(fail)?;
    root.draw(&Rectangle::new([corner, far], BLACK)).map_err(fail)?;
    let mut text = MultiLineText::<_, &str>::new((corner.0 + MARGIN_PX + KEY_PX, corner.1 + MARGIN_PX), LEGEND_FONT);
    for label in &labels {
        text.push_line(*label);
    }
    root.draw(&text).map_err(fail)?;
    let rows = text.compute_line_layout().map_err(|error| error.to_string())?;
    for (((_, top), (_, bottom)), (_, key)) in rows.into_iter().zip(entries) {
        let (x, y) = (corner.0 + MARGIN_PX, (top + bottom) / 2);
        match key {
            LegendKey::Line(line_color) => {
                root.draw(&PathElement::new(vec![(x, y), (x + 20, y)], line_color.stroke_width(2))).map_err(fail)?;
            }
            LegendKey::Dot => root.draw(&Circle::new((x + 10, y), 3, BLACK.filled())).map_err(fail)?,
        }
    }
    Ok(())
}

/// A time-series figure: one panel per set of axes, stacked, sharing x.
pub fn time_series(path: &Path, title: &str, x_label: &str, panels: &[Panel<'_>]) -> Result<()> {
    let mut svg = String::new();
    {
        let height = PANEL_HEIGHT_PX * panels.len().max(1) as u32 + 40;
        let root = SVGBackend::with_string(&mut svg, (WIDTH_PX, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|error| plot_error(path, error))?;
        let root = root.titled(title, title_font(title, 24)).map_err(|error| plot_error(path, error))?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, panel) in areas.iter().zip(panels) {
            draw_lines(area, None, x_label, panel.y_label, &panel.series).map_err(|error| plot_error(path, error))?;
        }
        root.present().map_err(|error| plot_error(path, error))?;
    }
    save_svg(path, &svg)
}

/// An x–y figure with several curves on one set of axes.
pub fn xy_curves(path: &Path, title: &str, x_label: &str, y_label: &str, curves: &[Series<'_>]) -> Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH_PX, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(|error| plot_error(path, error))?;
        draw_lines(&root, Some(title), x_label, y_label, curves).map_err(|error| plot_error(path, error))?;
        root.present().map_err(|error| plot_error(path, error))?;
    }
    save_svg(path, &svg)
}

/// A map: contour lines of `grid` at `levels`, with operating points, and
/// the legend beside the axes (the contours reach every corner).
pub fn contour_map(
    path: &Path,
    labels: &MapLabels<'_>,
    grid: &Grid<'_>,
    levels: &[f64],
    operating_points: &[(f64, f64)],
) -> Result<()> {
    let fail = |error: &dyn std::fmt::Display| plot_error(path, error);
    let level_labels: Vec<String> = levels.iter().map(|level| format!("{} = {level}", labels.z_label)).collect();
    let mut legend: Vec<&str> = level_labels.iter().map(String::as_str).collect();
    legend.push(labels.points_label);
    let (legend_width, _) = legend_box_px(&legend).map_err(|error| fail(&error))?;
    let beside = legend_width + 2 * LEGEND_GAP_PX;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH_PX + beside, 720)).into_drawing_area();
        root.fill(&WHITE).map_err(|error| fail(&error))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(labels.title, title_font(labels.title, 22))
            .margin(12)
            .margin_right(beside)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(range(grid.x.iter()), range(grid.y.iter()))
            .map_err(|error| fail(&error))?;
        chart
            .configure_mesh()
            .x_desc(labels.x_label)
            .y_desc(labels.y_label)
            .axis_desc_style(("sans-serif", 17))
            .label_style(("sans-serif", 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|error| fail(&error))?;
        for (index, level) in levels.iter().enumerate() {
            let level_color = color(index);
            let segments = contour_segments(grid, *level);
            // A segment shorter than a pixel is drawn as nothing (and a
            // polyline of one point is an SVG renderer's warning).
            let visible: Vec<PathElement<(f64, f64)>> = segments
                .iter()
                .filter(|segment| chart.backend_coord(&segment.start) != chart.backend_coord(&segment.end))
                .map(|segment| PathElement::new(vec![segment.start, segment.end], level_color.stroke_width(2)))
                .collect();
            chart.draw_series(visible).map_err(|error| fail(&error))?;
        }
        let shown = operating_points
            .iter()
            .step_by(operating_points.len().div_ceil(super::MAX_FIGURE_POINTS).max(1))
            .map(|point| Circle::new(*point, 2, BLACK.filled()));
        chart.draw_series(shown).map_err(|error| fail(&error))?;
        let keys = (0..levels.len()).map(|index| LegendKey::Line(color(index))).chain([LegendKey::Dot]);
        let entries: Vec<(&str, LegendKey)> = legend.iter().copied().zip(keys).collect();
        let (axes_left, axes_top) = chart.plotting_area().get_base_pixel();
        let axes_width = i32::try_from(chart.plotting_area().dim_in_pixel().0).unwrap_or(i32::MAX);
        let corner = (axes_left + axes_width + LEGEND_GAP_PX as i32, axes_top);
        draw_legend_beside(&root, corner, &entries).map_err(|error| fail(&error))?;
        root.present().map_err(|error| fail(&error))?;
    }
    save_svg(path, &svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polyline_point_counts(svg: &str) -> Vec<usize> {
        svg.match_indices("<polyline")
            .filter_map(|(start, _)| {
                let rest = &svg[start..];
                let points = rest.find("points=\"")? + 8;
                let end = rest[points..].find('"')?;
                Some(rest[points..points + end].split_whitespace().count())
            })
            .collect()
    }

    #[test]
    fn figures_have_titles_labels_legends_and_long_lines() {
        let directory = tempfile::tempdir().unwrap();
        let x: Vec<f64> = (0..50).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|value| value.sin()).collect();
        let path = directory.path().join("series.svg");
        time_series(
            &path,
            "A title",
            "time (s)",
            &[
                Panel { y_label: "speed (m/s)", series: vec![Series { label: "speed", x: &x, y: &y }] },
                Panel { y_label: "force (N)", series: vec![Series { label: "force", x: &x, y: &x }] },
            ],
        )
        .unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        // plotters writes each text on a line of its own inside <text>.
        for text in ["A title", "time (s)", "speed (m/s)", "force (N)", "\nspeed\n", "\nforce\n"] {
            assert!(svg.contains(text), "missing {text}");
        }
        assert!(polyline_point_counts(&svg).iter().any(|count| *count > 10));
        let path = directory.path().join("xy.svg");
        xy_curves(&path, "Curves", "slip (-)", "force (N)", &[Series { label: "Fz = 4 kN", x: &x, y: &y }]).unwrap();
        assert!(std::fs::read_to_string(&path).unwrap().contains("Fz = 4 kN"));
    }

    /// The x of the `<text>` element holding `label`, px.
    fn text_x(svg: &str, label: &str) -> Option<f64> {
        let at = svg.find(&format!("\n{label}\n"))?;
        let start = svg[..at].rfind("<text x=\"")? + 9;
        svg[start..].split('"').next()?.parse().ok()
    }

    /// Each polyline's stroke colour and points, px.
    fn polylines(svg: &str) -> Vec<(String, Vec<(f64, f64)>)> {
        svg.split("<polyline")
            .skip(1)
            .filter_map(|element| {
                let attribute = |name: &str| {
                    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
                    element[start..].split('"').next()
                };
                let points = attribute("points")?
                    .split_whitespace()
                    .filter_map(|pair| pair.split_once(','))
                    .filter_map(|(x, y)| Some((x.parse().ok()?, y.parse().ok()?)))
                    .collect();
                Some((attribute("stroke")?.to_string(), points))
            })
            .collect()
    }

    /// The SVG of a map of r² = x² + y² on [-1, 1]², `cells` a side.
    fn bowl_map(cells: i32, levels: &[f64], points: &[(f64, f64)]) -> String {
        let directory = tempfile::tempdir().unwrap();
        let x: Vec<f64> = (0..=cells).map(|i| f64::from(2 * i) / f64::from(cells) - 1.0).collect();
        let y = x.clone();
        let z: Vec<Vec<f64>> = x.iter().map(|a| y.iter().map(|b| a * a + b * b).collect()).collect();
        let path = directory.path().join("map.svg");
        let labels =
            MapLabels { title: "Bowl", x_label: "x (m)", y_label: "y (m)", z_label: "r2 (m2)", points_label: "points" };
        contour_map(&path, &labels, &Grid { x: &x, y: &y, z: &z }, levels, points).unwrap();
        std::fs::read_to_string(&path).unwrap()
    }

    #[test]
    fn contour_map_draws_levels_and_points() {
        let svg = bowl_map(20, &[0.25, 0.5], &[(0.0, 0.0), (0.5, 0.5)]);
        assert!(svg.contains("r2 (m2) = 0.25"));
        assert!(svg.contains("<circle"));
    }

    /// Regression: the engine map's nine levels shared eight colours (250
    /// and 1000 g/kWh both blue), its legend covered the 250 g/kWh
    /// contour in every corner, and sub-pixel segments were one-point
    /// polylines (a warning each from resvg).
    #[test]
    fn a_map_s_levels_each_have_a_colour_and_its_legend_stands_beside_the_axes() {
        let levels: Vec<f64> = (1..=9).map(|i| f64::from(i) * 0.18).collect();
        let svg = bowl_map(40, &levels, &[(0.0, 0.0)]);
        let lines = polylines(&svg);
        let mut colours: Vec<&str> =
            lines.iter().map(|(stroke, _)| stroke.as_str()).filter(|stroke| *stroke != "#000000").collect();
        colours.sort_unstable();
        colours.dedup();
        assert_eq!(colours.len(), levels.len(), "a colour a level: {colours:?}");
        for (stroke, points) in &lines {
            assert!(points.windows(2).any(|pair| pair[0] != pair[1]), "a {stroke} polyline of one point: {points:?}");
        }
        // The axes' right edge: the end of the x axis, the rightmost black line.
        let black = lines.iter().filter(|(stroke, _)| stroke == "#000000").flat_map(|(_, points)| points);
        let axes_right = black.map(|point| point.0).fold(f64::NEG_INFINITY, f64::max);
        for label in levels.iter().map(|level| format!("r2 (m2) = {level}")).chain(["points".to_string()]) {
            let x = text_x(&svg, &label).unwrap_or_else(|| panic!("no legend entry {label}"));
            assert!(x > axes_right, "{label} at x = {x} px, on the axes (right edge {axes_right} px)");
        }
    }

    #[test]
    fn long_titles_shrink_to_fit_the_figure() {
        assert_eq!(title_font("Fuel rate against throttle at constant speed", 22).1, 22);
        let long = "ISO 3888-1 double lane change at 80 km/h, hybrid Pacifica in blend mode, the hybrid brake: \
                    path through the ISO 3888-1 course";
        let (_, size) = title_font(long, 22);
        let width_px = f64::from(size) / 1.24 * 0.6 * long.chars().count() as f64;
        assert!(size < 22 && width_px <= f64::from(WIDTH_PX), "{size}: {width_px} px");
        assert_eq!(title_font(&"x".repeat(1000), 22).1, 13, "never unreadably small");
    }

    #[test]
    fn ranges_ignore_non_finite_values_and_never_collapse() {
        let values = [1.0, f64::NAN, 3.0];
        let padded = range(values.iter());
        assert!(padded.start < 1.0 && padded.end > 3.0);
        let flat = range([2.0, 2.0].iter());
        assert!(flat.end > flat.start);
        assert_eq!(range([f64::NAN].iter()), 0.0..1.0);
    }
}
