//! Stage 2, the search: the robot's window lattice of a map, A\* and JPS over it, open lists.
//!
//! A\* over the paper's searching window (section II.B).
//!
//! Search cells of side `c` are laid from the map origin; a cell is blocked if any map pixel
//! overlapping it with positive area is not free. The robot occupies a window of `k × k`
//! cells, `k = ⌈2r/c⌉` (k = 2 for the paper's `c = r`): the robot disk fits inside the
//! window. A window position is identified by its lower-left cell `(i, j)`; its world position
//! is `origin + c·(i + k/2, j + k/2)`: a lattice vertex for even `k`, a cell centre for odd
//! `k`. The window moves one cell at a time to its 8 neighbours (cost `c` straight, `c√2`
//! diagonal); a diagonal move also needs both orthogonal neighbour windows feasible, so the
//! window never cuts a corner and the swept disk stays inside free cells.
//!
//! The set of feasible windows is an erosion of the free cells by the window, computed once
//! per lattice in O(cells) with a summed-area table.

mod astar;
mod jps;
mod lattice;
mod path;
mod queue;

pub use astar::{SearchAlgorithm, Searcher};
pub use lattice::{MAX_LATTICE_CELLS, MAX_WINDOW, Node, SNAP_RADIUS_CELLS, SearchLattice};
pub use path::LatticePath;
