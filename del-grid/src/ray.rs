//! Ray traversal: the cells a segment crosses, in order, by Amanatides–Woo.
//!
//! Amanatides and Woo, "A fast voxel traversal algorithm for ray tracing" (1987): from the cell of
//! the start point, step to whichever neighbour the segment enters next, comparing the
//! parameter at which it crosses the next vertical and the next horizontal grid line. Unlike
//! Bresenham, which picks one cell per column, it visits *every* cell the segment passes through,
//! in order, each step to a 4-neighbour, which is what a laser beam clears. The number of steps
//! is fixed in advance (the Manhattan distance between the first and last cell), so floating
//! point never makes it overshoot or loop.

use crate::geometry::{Cell, GridGeometry};

/// The cells a segment crosses, from the start cell to the end cell, clipped to the grid.
///
/// # Complexity
/// O(1) per cell yielded; O(1) to construct.
///
/// # Example
/// ```
/// use del_grid::{ray::GridRay, Cell};
/// let cells: Vec<Cell> = GridRay::new(10, 10, (0.5, 0.5), (2.5, 1.5)).collect();
/// assert_eq!(cells.first(), Some(&Cell::new(0, 0)));
/// assert_eq!(cells.last(), Some(&Cell::new(2, 1)));
/// assert_eq!(cells.len(), 4);
/// ```
#[derive(Clone, Debug)]
pub struct GridRay {
    x: i64,
    y: i64,
    end_x: i64,
    end_y: i64,
    step_x: i64,
    step_y: i64,
    t_max_x: f64,
    t_max_y: f64,
    t_delta_x: f64,
    t_delta_y: f64,
    remaining: usize,
    started: bool,
    ends_inside: bool,
}

impl GridRay {
    /// The ray from `from` to `to` in continuous grid coordinates (cell units from the origin, see
    /// [`GridGeometry::world_to_grid`]) on a `width × height` grid.
    ///
    /// The segment is clipped to the grid first; a segment that misses the grid, or has a
    /// non-finite end, or a grid with no cell, yields no cell.
    pub fn new(width: usize, height: usize, from: (f64, f64), to: (f64, f64)) -> GridRay {
        if width == 0 || height == 0 {
            return GridRay::empty();
        }
        let ends_inside = inside(width, height, to);
        match clip(width as f64, height as f64, from, to) {
            Some((a, b)) => GridRay::between(width, height, a, b, ends_inside),
            None => GridRay::empty(),
        }
    }

    /// The ray between two world points on a grid.
    pub fn world(geometry: &GridGeometry, from: (f64, f64), to: (f64, f64)) -> GridRay {
        GridRay::new(
            geometry.width(),
            geometry.height(),
            geometry.world_to_grid(from.0, from.1),
            geometry.world_to_grid(to.0, to.1),
        )
    }

    /// Whether the segment's end point lies inside the grid, so that the last cell yielded is the
    /// cell of the end point (and not where the segment leaves the grid).
    pub fn ends_inside(&self) -> bool {
        self.ends_inside
    }

    fn empty() -> GridRay {
        GridRay {
            x: 0,
            y: 0,
            end_x: 0,
            end_y: 0,
            step_x: 0,
            step_y: 0,
            t_max_x: f64::INFINITY,
            t_max_y: f64::INFINITY,
            t_delta_x: f64::INFINITY,
            t_delta_y: f64::INFINITY,
            remaining: 0,
            started: true,
            ends_inside: false,
        }
    }

    fn between(
        width: usize,
        height: usize,
        a: (f64, f64),
        b: (f64, f64),
        ends_inside: bool,
    ) -> GridRay {
        let cell_of = |p: (f64, f64)| {
            (
                (p.0.floor() as i64).clamp(0, width as i64 - 1),
                (p.1.floor() as i64).clamp(0, height as i64 - 1),
            )
        };
        let (x, y) = cell_of(a);
        let (end_x, end_y) = cell_of(b);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        // The parameter t runs from 0 at `a` to 1 at `b`; t_max is where the next grid line on
        // each axis is crossed, t_delta how much t grows from one line to the next.
        let axis = |position: f64, cell: i64, delta: f64| -> (i64, f64, f64) {
            if delta > 0.0 {
                (1, ((cell + 1) as f64 - position) / delta, 1.0 / delta)
            } else if delta < 0.0 {
                (-1, (cell as f64 - position) / delta, -1.0 / delta)
            } else {
                (0, f64::INFINITY, f64::INFINITY)
            }
        };
        let (step_x, t_max_x, t_delta_x) = axis(a.0, x, dx);
        let (step_y, t_max_y, t_delta_y) = axis(a.1, y, dy);
        GridRay {
            x,
            y,
            end_x,
            end_y,
            step_x,
            step_y,
            t_max_x,
            t_max_y,
            t_delta_x,
            t_delta_y,
            remaining: (end_x - x).unsigned_abs() as usize + (end_y - y).unsigned_abs() as usize,
            started: false,
            ends_inside,
        }
    }
}

impl Iterator for GridRay {
    type Item = Cell;

    fn next(&mut self) -> Option<Cell> {
        if !self.started {
            self.started = true;
            return Some(Cell::new(self.x as usize, self.y as usize));
        }
        if self.remaining == 0 {
            return None;
        }
        self.remaining -= 1;
        // Step along the axis whose grid line comes first, unless that axis is already at the
        // end cell: rounding may disagree with the cell arithmetic, and the cells win.
        let step_along_x = if self.x == self.end_x {
            false
        } else if self.y == self.end_y {
            true
        } else {
            self.t_max_x < self.t_max_y
        };
        if step_along_x {
            self.x += self.step_x;
            self.t_max_x += self.t_delta_x;
        } else {
            self.y += self.step_y;
            self.t_max_y += self.t_delta_y;
        }
        Some(Cell::new(self.x as usize, self.y as usize))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.remaining + usize::from(!self.started);
        (n, Some(n))
    }
}

impl ExactSizeIterator for GridRay {}

fn inside(width: usize, height: usize, p: (f64, f64)) -> bool {
    p.0 >= 0.0 && p.1 >= 0.0 && p.0 < width as f64 && p.1 < height as f64
}

/// Clip the segment `a`–`b` to the box `[0, w] × [0, h]` (Liang–Barsky).
fn clip(w: f64, h: f64, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    if ![a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    if !(dx.is_finite() && dy.is_finite()) {
        // Ends near ±f64::MAX on opposite sides: no cell of a grid is meant.
        return None;
    }
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [(-dx, a.0), (dx, w - a.0), (-dy, a.1), (dy, h - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_aligned_and_reversed() {
        let forward: Vec<Cell> = GridRay::new(5, 5, (0.5, 2.5), (4.5, 2.5)).collect();
        assert_eq!(forward, (0..5).map(|x| Cell::new(x, 2)).collect::<Vec<_>>());
        let back: Vec<Cell> = GridRay::new(5, 5, (4.5, 2.5), (0.5, 2.5)).collect();
        assert_eq!(
            back,
            (0..5).rev().map(|x| Cell::new(x, 2)).collect::<Vec<_>>()
        );
    }

    #[test]
    fn clipped_to_the_grid() {
        let ray = GridRay::new(4, 4, (1.5, 1.5), (10.5, 1.5));
        assert!(!ray.ends_inside());
        let cells: Vec<Cell> = ray.collect();
        assert_eq!(cells.last(), Some(&Cell::new(3, 1)));
        assert_eq!(GridRay::new(4, 4, (-3.0, -3.0), (-1.0, 9.0)).count(), 0);
        assert_eq!(GridRay::new(4, 4, (f64::NAN, 0.0), (1.0, 1.0)).count(), 0);
        assert_eq!(GridRay::new(0, 4, (0.0, 0.0), (0.0, 1.0)).count(), 0);
        let entering: Vec<Cell> = GridRay::new(4, 4, (-2.0, 0.5), (1.5, 0.5)).collect();
        assert_eq!(entering, vec![Cell::new(0, 0), Cell::new(1, 0)]);
    }
}
