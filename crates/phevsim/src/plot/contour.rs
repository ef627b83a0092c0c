//! Contour lines by marching squares over a rectangular grid.

use super::Grid;

/// One straight piece of a contour line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub start: (f64, f64),
    pub end: (f64, f64),
}

/// The segments of the `level` contour of `grid`. Cells with a non-finite
/// corner are skipped; a saddle cell yields two segments.
pub fn contour_segments(grid: &Grid<'_>, level: f64) -> Vec<Segment> {
    let mut segments = Vec::new();
    let columns = grid.y.len();
    if grid.x.len() < 2 || columns < 2 || grid.z.len() != grid.x.len() || grid.z.iter().any(|row| row.len() != columns)
    {
        return segments;
    }
    for i in 0..grid.x.len() - 1 {
        for j in 0..columns - 1 {
            // Corners counter-clockwise from (x_i, y_j).
            let corners = [
                (grid.x[i], grid.y[j], grid.z[i][j]),
                (grid.x[i + 1], grid.y[j], grid.z[i + 1][j]),
                (grid.x[i + 1], grid.y[j + 1], grid.z[i + 1][j + 1]),
                (grid.x[i], grid.y[j + 1], grid.z[i][j + 1]),
            ];
            if corners.iter().any(|corner| !corner.2.is_finite()) {
                continue;
            }
            let mut crossings = [(0.0, 0.0); 4];
            let mut count = 0;
            for edge in 0..4 {
                let (xa, ya, za) = corners[edge];
                let (xb, yb, zb) = corners[(edge + 1) % 4];
                if (za < level) != (zb < level) {
                    let weight = (level - za) / (zb - za);
                    crossings[count] = (xa + weight * (xb - xa), ya + weight * (yb - ya));
                    count += 1;
                }
            }
            for pair in crossings[..count].chunks_exact(2) {
                segments.push(Segment { start: pair[0], end: pair[1] });
            }
        }
    }
    segments
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_gives_a_straight_contour_at_the_right_place() {
        // z = x on [0, 2] x [0, 1]: the z = 0.5 contour is the line x = 0.5.
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 1.0];
        let z = vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![2.0, 2.0]];
        let segments = contour_segments(&Grid { x: &x, y: &y, z: &z }, 0.5);
        assert_eq!(segments.len(), 1);
        assert!((segments[0].start.0 - 0.5).abs() < 1e-12 && (segments[0].end.0 - 0.5).abs() < 1e-12);
        assert!(contour_segments(&Grid { x: &x, y: &y, z: &z }, 5.0).is_empty());
        let ragged = vec![vec![0.0], vec![1.0, 1.0], vec![2.0, 2.0]];
        assert!(contour_segments(&Grid { x: &x, y: &y, z: &ragged }, 0.5).is_empty());
    }
}
