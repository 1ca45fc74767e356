//! The search's result: a lattice path, and the waypoints it gives the smoother.

use nalgebra::Point2;

use super::lattice::Node;

/// A lattice path found by A\*.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LatticePath {
    /// The window positions from start to goal.
    pub nodes: Vec<Node>,
    /// Their world positions.
    pub positions: Vec<Point2<f64>>,
    /// The path cost (its length along the lattice), in metres.
    pub cost: f64,
    /// Nodes expanded by the search.
    pub expanded: usize,
}

impl LatticePath {
    /// The waypoint list for the smoother: `start`, the lattice positions, `goal`.
    ///
    /// A point equal to its predecessor is not repeated, and the first (last) lattice position
    /// is dropped if it is closer than `c/2` to `start` (`goal`): a tiny first or last chord
    /// would make a huge curvature spike.
    pub fn waypoints(
        &self,
        start: Point2<f64>,
        goal: Point2<f64>,
        cell_size: f64,
    ) -> Vec<Point2<f64>> {
        let mut inner: &[Point2<f64>] = &self.positions;
        if inner
            .first()
            .is_some_and(|p| (p - start).norm() < cell_size / 2.0)
        {
            inner = &inner[1..];
        }
        if inner
            .last()
            .is_some_and(|p| (p - goal).norm() < cell_size / 2.0)
        {
            inner = &inner[..inner.len() - 1];
        }
        let mut out: Vec<Point2<f64>> = Vec::with_capacity(inner.len() + 2);
        for &p in std::iter::once(&start)
            .chain(inner)
            .chain(std::iter::once(&goal))
        {
            if out.last() != Some(&p) {
                out.push(p);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waypoints_drop_close_snaps_and_repeats() {
        let path = LatticePath {
            nodes: vec![[0, 0], [1, 0], [2, 0]],
            positions: vec![
                Point2::new(0.2, 0.0),
                Point2::new(1.0, 0.0),
                Point2::new(2.0, 0.0),
            ],
            cost: 2.0,
            expanded: 3,
        };
        let w = path.waypoints(Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), 1.0);
        assert_eq!(
            w,
            vec![
                Point2::new(0.0, 0.0),
                Point2::new(1.0, 0.0),
                Point2::new(2.0, 0.0)
            ]
        );
    }
}
