//! Lookup tables on strictly increasing axes, interpolated linearly and
//! clamped at the ends, and the polynomials fitted beside them. The axes are
//! validated where a table is loaded (config), so lookups trust them.

/// Σ cᵢ·xⁱ, the coefficients from the constant term up, by Horner's rule
/// from 0 at the highest power. Three coefficients (the engine's friction,
/// a quadratic in speed, asked at most of the backward run's fuel rates)
/// are worked out without the loop, bit for bit as the loop would.
#[inline]
pub fn polynomial(coefficients: &[f64], x: f64) -> f64 {
    match *coefficients {
        [constant, linear, square] => ((0.0 * x + square) * x + linear) * x + constant,
        _ => coefficients.iter().rev().fold(0.0, |sum, c| sum * x + c),
    }
}

/// y(x) on strictly increasing nodes, linear between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl Table1 {
    pub fn lookup(&self, x: f64) -> f64 {
        interpolate_at(&self.x, &self.y, x)
    }

    /// [`Self::lookup`], trying the cell `cell` (nodes `cell` and
    /// `cell + 1`) before searching: bit for bit the same value, since a
    /// node's value is the same from the cells on either side of it. For a
    /// solver that knows which cell its iterates stay in.
    pub fn lookup_in_cell(&self, cell: usize, x: f64) -> f64 {
        match (self.x.get(cell), self.x.get(cell + 1)) {
            (Some(&low), Some(&high)) if low <= x && x <= high => {
                self.interpolate(cell, fraction_across(&self.x, cell, x))
            }
            _ => self.lookup(x),
        }
    }

    /// The cell [`Self::lookup`] reads at `x`: a hint for
    /// [`Self::lookup_in_cell`] at nearby values.
    pub fn cell_at(&self, x: f64) -> usize {
        locate(&self.x, x).0
    }

    /// The value the fraction `s` of the way across cell `i`.
    fn interpolate(&self, i: usize, s: f64) -> f64 {
        interpolate(&self.y, i, s)
    }
}

/// Several tables on one axis: one search places `x` for all of them, and
/// each value is bit for bit its own [`Table1::lookup`].
#[derive(Debug, Clone, PartialEq)]
pub struct SharedAxis {
    pub x: Vec<f64>,
}

/// Where a value lies on a [`SharedAxis`]: its cell and the fraction across.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisPosition {
    cell: usize,
    fraction: f64,
}

impl AxisPosition {
    /// The cell: nodes `cell` and `cell + 1`.
    pub fn cell(&self) -> usize {
        self.cell
    }
}

impl SharedAxis {
    /// Where `x` lies, held to the axis's ends.
    pub fn position(&self, x: f64) -> AxisPosition {
        let (cell, fraction) = locate(&self.x, x);
        AxisPosition { cell, fraction }
    }

    /// [`Self::position`], trying first the cell `cell` (where the last
    /// value lay: a battery's SOC stays in one cell for many intervals), and
    /// searching only where `x` is not inside it. The cell tried is taken
    /// only where the search would find it (`x[cell] ≤ x < x[cell + 1]`), so
    /// the position is the search's to the bit.
    pub fn position_from_cell(&self, x: f64, cell: usize) -> AxisPosition {
        if cell < self.x.len() - 1 && self.x[cell] <= x && x < self.x[cell + 1] {
            return AxisPosition { cell, fraction: fraction_across(&self.x, cell, x) };
        }
        self.position(x)
    }

    /// The value of `y`, one per node of this axis, at `position`.
    pub fn value(y: &[f64], position: AxisPosition) -> f64 {
        interpolate(y, position.cell, position.fraction)
    }

    /// ∫ y dx from `from` to `to` (negative backwards), exactly: y is
    /// linear across each cell, so each cell's piece is a trapezoid, and
    /// held at its end values beyond the axis, as lookups clamp it.
    pub fn integral(&self, y: &[f64], from: f64, to: f64) -> f64 {
        let (low, high, sign) = if from <= to { (from, to, 1.0) } else { (to, from, -1.0) };
        let x = &self.x;
        let last = x.len() - 1;
        let at = |value: f64| Self::value(y, self.position(value));
        let mut total = (x[0].min(high) - low).max(0.0) * y[0] + (high - x[last].max(low)).max(0.0) * y[last];
        for cell in 0..last {
            let (start, end) = (x[cell].max(low), x[cell + 1].min(high));
            if start < end {
                total += 0.5 * (end - start) * (at(start) + at(end));
            }
        }
        sign * total
    }
}

/// y at `value` on the strictly increasing nodes `x`, linear between them
/// and held at the ends: [`Table1::lookup`] on borrowed slices (a recorded
/// series, say).
pub fn interpolate_at(x: &[f64], y: &[f64], value: f64) -> f64 {
    let (i, s) = locate(x, value);
    interpolate(y, i, s)
}

fn interpolate(y: &[f64], i: usize, s: f64) -> f64 {
    (1.0 - s) * y[i] + s * y[i + 1]
}

/// z(x, y) on a grid, bilinear between nodes; `z[i][j]` is at (x_i, y_j).
#[derive(Debug, Clone, PartialEq)]
pub struct Table2 {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<Vec<f64>>,
}

/// Axes of up to this many cells are scanned, longer ones halved.
const SCANNED_CELLS: usize = 32;

/// The cell index i with axis[i] ≤ value ≤ axis[i+1] (clamped) and the
/// fraction of the way across it.
fn locate(axis: &[f64], value: f64) -> (usize, f64) {
    let last = axis.len() - 1;
    if value <= axis[0] {
        return (0, 0.0);
    }
    if value >= axis[last] {
        return (last - 1, 1.0);
    }
    let lower = upper_node(axis, value) - 1;
    (lower, fraction_across(axis, lower, value))
}

/// The first node above `value`, for axis[0] < value < axis[last]. A
/// short axis is scanned: a run's lookups mostly land in the cell they
/// landed in last time, so the scan's branches are predicted and the
/// lookup's arithmetic runs ahead of the search. `partition_point`'s
/// halving has no branch to predict (it selects), so its loads wait on
/// each other: that chain was most of a battery circuit's time, 7 % of a
/// hybrid's backward run. Both find the same node.
fn upper_node(axis: &[f64], value: f64) -> usize {
    let last = axis.len() - 1;
    if last <= SCANNED_CELLS {
        axis[1..last].iter().position(|node| *node > value).map_or(last, |index| index + 1)
    } else {
        axis.partition_point(|node| *node <= value).min(last)
    }
}

/// How far `value` lies across the cell from `axis[lower]` to the next node.
fn fraction_across(axis: &[f64], lower: usize, value: f64) -> f64 {
    (value - axis[lower]) * (1.0 / (axis[lower + 1] - axis[lower]))
}

impl Table2 {
    pub fn lookup(&self, x: f64, y: f64) -> f64 {
        let (i, s) = locate(&self.x, x);
        let (j, t) = locate(&self.y, y);
        let (z00, z01, z10, z11) = (self.z[i][j], self.z[i][j + 1], self.z[i + 1][j], self.z[i + 1][j + 1]);
        (1.0 - s) * ((1.0 - t) * z00 + t * z01) + s * ((1.0 - t) * z10 + t * z11)
    }

    /// The table along y at a fixed x: its lookups are this table's at that
    /// x, with one axis searched instead of two (a battery's tables at its
    /// pack temperature, looked up several times an interval).
    pub fn at_x(&self, x: f64) -> Table1 {
        let (i, s) = locate(&self.x, x);
        let y = (0..self.y.len()).map(|j| (1.0 - s) * self.z[i][j] + s * self.z[i + 1][j]).collect();
        Table1 { x: self.y.clone(), y }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    proptest::proptest! {
        /// The unrolled quadratic is the loop's, bit for bit, signed zeros
        /// and all; other lengths are the loop itself.
        #[test]
        fn the_unrolled_polynomial_is_the_fold_bit_for_bit(
            coefficients in proptest::collection::vec(
                proptest::prop_oneof![-1e6..1e6_f64, proptest::strategy::Just(-0.0), proptest::strategy::Just(0.0)],
                1..6,
            ),
            x in 0.0..12.0_f64,
        ) {
            let fold = coefficients.iter().rev().fold(0.0, |sum, c| sum * x + c);
            proptest::prop_assert_eq!(polynomial(&coefficients, x).to_bits(), fold.to_bits());
        }
    }

    /// The case that takes the leading 0·x: the fold starts from +0, so
    /// all three coefficients −0 give +0, where (c₂·x + c₁)·x + c₀ gives −0.
    #[test]
    fn the_unrolled_polynomial_keeps_the_fold_s_signed_zero() {
        let fold = [-0.0, -0.0, -0.0_f64].iter().rev().fold(0.0, |sum, c| sum * 0.0 + c);
        assert_eq!(fold.to_bits(), 0.0_f64.to_bits());
        assert_eq!(polynomial(&[-0.0, -0.0, -0.0], 0.0).to_bits(), fold.to_bits());
    }

    #[test]
    fn a_bilinear_function_is_reproduced_and_the_ends_are_clamped() {
        // z = 1 + 2x + 3y + 4xy is bilinear, so exact inside every cell.
        let x = vec![0.0, 1.0, 3.0];
        let y = vec![-1.0, 2.0];
        let z = x.iter().map(|xi| y.iter().map(|yj| 1.0 + 2.0 * xi + 3.0 * yj + 4.0 * xi * yj).collect()).collect();
        let table = Table2 { x, y, z };
        for (xi, yj) in [(0.5, 0.0), (2.2, 1.5), (3.0, 2.0), (0.0, -1.0)] {
            assert_relative_eq!(table.lookup(xi, yj), 1.0 + 2.0 * xi + 3.0 * yj + 4.0 * xi * yj, max_relative = 1e-12);
        }
        assert_relative_eq!(table.lookup(10.0, 5.0), table.lookup(3.0, 2.0));
        assert_relative_eq!(table.lookup(-10.0, -5.0), table.lookup(0.0, -1.0));
    }

    #[test]
    fn a_shared_axis_gives_each_table_s_own_lookup_to_the_bit() {
        let axis = SharedAxis { x: vec![0.0, 0.1, 0.2, 0.3, 0.5, 1.0] };
        let columns = [vec![3.0, 3.4, 3.55, 3.6, 3.7, 4.1], vec![0.004, 0.0031, 0.0027, 0.0025, 0.0024, 0.0022]];
        for x in [-0.5, 0.0, 0.05, 0.1, 0.2999999, 0.3, 0.77, 1.0, 2.0] {
            let position = axis.position(x);
            for y in &columns {
                let table = Table1 { x: axis.x.clone(), y: y.clone() };
                assert_eq!(SharedAxis::value(y, position).to_bits(), table.lookup(x).to_bits(), "{x}");
            }
        }
    }

    #[test]
    fn the_integral_on_an_axis_is_exact_for_the_piecewise_line() {
        let axis = SharedAxis { x: vec![0.0, 0.1, 0.25, 0.6, 1.0] };
        let y = [3.0, 3.5, 3.6, 3.8, 4.2];
        let table = Table1 { x: axis.x.clone(), y: y.to_vec() };
        // A fine midpoint sum of the lookups, beyond the axis at both ends.
        let midpoint = |from: f64, to: f64| {
            let steps = 200_000;
            let step = (to - from) / f64::from(steps);
            (0..steps).map(|i| table.lookup(from + (f64::from(i) + 0.5) * step) * step).sum::<f64>()
        };
        for (from, to) in [(0.0, 1.0), (0.05, 0.7), (0.3, 0.31), (-0.2, 1.3), (0.9, 0.2), (0.5, 0.5)] {
            assert_relative_eq!(axis.integral(&y, from, to), midpoint(from, to), max_relative = 1e-9, epsilon = 1e-12);
        }
        // Over the axis: the trapezoids of the nodes.
        let nodes = 0.05 * 6.5 + 0.075 * 7.1 + 0.175 * 7.4 + 0.2 * 8.0;
        assert_relative_eq!(axis.integral(&y, 0.0, 1.0), nodes, max_relative = 1e-14);
    }

    #[test]
    fn a_lookup_in_a_given_cell_is_the_searched_lookup_to_the_bit() {
        let table = Table1 { x: vec![0.0, 0.1, 0.35, 0.6, 1.0], y: vec![1.0, 0.93, 0.7, 0.41, 0.0] };
        for x in [-0.5, 0.0, 0.05, 0.1, 0.2, 0.35, 0.599_999, 0.6, 0.8, 1.0, 1.5] {
            for cell in 0..6 {
                assert_eq!(table.lookup_in_cell(cell, x).to_bits(), table.lookup(x).to_bits(), "{cell} {x}");
            }
        }
    }

    proptest::proptest! {
        // The cell tried first, right, wrong, out of range or none, never
        // changes the position: between nodes, on them, beyond the ends.
        #[test]
        fn a_position_from_a_cell_is_the_searched_position_to_the_bit(
            x in proptest::prop_oneof![-0.5..1.5_f64, proptest::sample::select(vec![0.0, 0.1, 0.35, 0.6, 1.0])],
            cell in proptest::prop_oneof![0..7_usize, proptest::strategy::Just(usize::MAX)],
        ) {
            let axis = SharedAxis { x: vec![0.0, 0.1, 0.35, 0.6, 1.0] };
            let (searched, tried) = (axis.position(x), axis.position_from_cell(x, cell));
            proptest::prop_assert_eq!(tried.cell, searched.cell);
            proptest::prop_assert_eq!(tried.fraction.to_bits(), searched.fraction.to_bits());
        }
    }

    #[test]
    fn the_scan_of_a_short_axis_finds_the_node_the_halving_finds() {
        // Short axes are scanned, long ones halved: each must find the
        // first node above the value, between nodes and on them.
        for cells in [1, 2, 10, SCANNED_CELLS, SCANNED_CELLS + 1, 100] {
            let axis: Vec<f64> = (0..=cells).map(|node| (node as f64).powf(1.3) - 2.0).collect();
            let last = axis.len() - 1;
            let nodes_and_between = axis.windows(2).flat_map(|pair| [pair[0], 0.5 * (pair[0] + pair[1]), pair[1]]);
            for value in nodes_and_between.filter(|value| axis[0] < *value && *value < axis[last]) {
                let expected = axis.iter().position(|node| *node > value).expect("inside the axis");
                assert_eq!(upper_node(&axis, value), expected, "{cells} cells at {value}");
            }
        }
    }

    #[test]
    fn a_slice_at_fixed_x_looks_up_as_the_grid_does() {
        let x = vec![273.15, 298.15, 313.15];
        let y = vec![0.0, 0.3, 0.7, 1.0];
        let z = x.iter().map(|xi| y.iter().map(|yj| 3.0 + 0.01 * xi + yj * yj).collect()).collect();
        let table = Table2 { x, y, z };
        for temperature in [260.0, 273.15, 290.0, 313.15, 330.0] {
            let slice = table.at_x(temperature);
            for soc in [-0.1, 0.0, 0.15, 0.5, 0.7, 0.99, 1.0, 1.2] {
                assert_relative_eq!(slice.lookup(soc), table.lookup(temperature, soc), max_relative = 1e-14);
            }
        }
    }
}
