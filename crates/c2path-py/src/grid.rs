//! `c2path.OccupancyGrid` and `c2path.load_map`: the core's grid from numpy arrays and files.

use std::path::PathBuf;

use c2path::nalgebra::Point2;
use c2path::{Occupancy, OccupancyGrid};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::errors;

/// An occupancy grid: cells free, occupied or unknown (unknown counts as blocked), square
/// cells of `resolution` metres, the bottom-left corner of the map at world `origin`.
#[pyclass(name = "OccupancyGrid", module = "c2path", frozen)]
#[derive(Clone)]
pub struct PyGrid {
    pub grid: OccupancyGrid,
    /// What the plan reports call the map (`"map"` in the JSON).
    pub name: String,
}

/// The cell code of the arrays: 0 free, 1 occupied, 2 unknown (the browser binding's).
fn code(state: Occupancy) -> u8 {
    match state {
        Occupancy::Free => 0,
        Occupancy::Occupied => 1,
        Occupancy::Unknown => 2,
    }
}

/// Grid row `iy` of array row `row` (row 0 on top unless `bottom_up`).
fn grid_row(height: usize, row: usize, bottom_up: bool) -> usize {
    if bottom_up { row } else { height - 1 - row }
}

/// The states of a bool mask (true occupied) or of uint8 codes (0 free, 1 occupied, 2 unknown).
fn states(occupied: &Bound<'_, PyUntypedArray>) -> PyResult<Vec<Occupancy>> {
    let py = occupied.py();
    let dtype = occupied.dtype();
    if dtype.is_equiv_to(&numpy::dtype::<bool>(py)) {
        let a = occupied.cast::<PyArray2<bool>>()?.readonly();
        let cells = a.as_slice().map_err(|e| errors::input(e.to_string()))?;
        return Ok(cells
            .iter()
            .map(|&b| {
                if b {
                    Occupancy::Occupied
                } else {
                    Occupancy::Free
                }
            })
            .collect());
    }
    let a = occupied.cast::<PyArray2<u8>>()?.readonly();
    let cells = a.as_slice().map_err(|e| errors::input(e.to_string()))?;
    cells
        .iter()
        .map(|&v| match v {
            0 => Ok(Occupancy::Free),
            1 => Ok(Occupancy::Occupied),
            2 => Ok(Occupancy::Unknown),
            v => Err(errors::input(format!(
                "occupied: a uint8 cell must be 0 (free), 1 (occupied) or 2 (unknown), got {v} \
                 (for an image, pass a bool mask such as `image < 128`)"
            ))),
        })
        .collect()
}

#[pymethods]
impl PyGrid {
    /// A grid from a 2-D numpy array, one element per cell: `bool` (True occupied) or
    /// `uint8` codes (0 free, 1 occupied, 2 unknown).
    ///
    /// Row 0 of the array is the **top** row of the map (image order: what `imageio` /
    /// `PIL` give, `plt.imshow` shows upright); with `bottom_up=True` row 0 is the bottom row,
    /// at world y = origin y (the order of a ROS `nav_msgs/OccupancyGrid`). Column 0 is at
    /// world x = origin x. `resolution` is metres per cell, `origin` the world position of
    /// the map's bottom-left corner. The array must be C-contiguous
    /// (`np.ascontiguousarray`).
    #[staticmethod]
    #[pyo3(signature = (occupied, resolution, origin = (0.0, 0.0), *, bottom_up = false, name = None))]
    fn from_array(
        occupied: &Bound<'_, PyAny>,
        resolution: f64,
        origin: (f64, f64),
        bottom_up: bool,
        name: Option<String>,
    ) -> PyResult<PyGrid> {
        let array = occupied.cast::<PyUntypedArray>().map_err(|_| {
            PyTypeError::new_err(format!(
                "occupied must be a numpy array of bool or uint8, got {}",
                occupied
                    .get_type()
                    .name()
                    .map_or("?".into(), |n| n.to_string())
            ))
        })?;
        if array.ndim() != 2 {
            return Err(errors::input(format!(
                "occupied must be a 2-D array (rows, columns), got {} dimensions",
                array.ndim()
            )));
        }
        let py = occupied.py();
        let dtype = array.dtype();
        if !dtype.is_equiv_to(&numpy::dtype::<bool>(py))
            && !dtype.is_equiv_to(&numpy::dtype::<u8>(py))
        {
            return Err(PyTypeError::new_err(format!(
                "occupied must be a bool or uint8 array, got dtype {}",
                dtype.str()?
            )));
        }
        let (height, width) = (array.shape()[0], array.shape()[1]);
        // The core checks the size (empty, too many cells), the resolution and the origin
        // before anything is read or allocated.
        let origin = Point2::new(origin.0, origin.1);
        let mut grid = OccupancyGrid::filled(width, height, resolution, origin, Occupancy::Free)
            .map_err(errors::core)?;
        if !array.is_c_contiguous() {
            return Err(errors::input(
                "occupied must be C-contiguous: pass np.ascontiguousarray(occupied)",
            ));
        }
        let cells = states(array)?;
        for (row, states) in cells.chunks_exact(width).enumerate() {
            let iy = grid_row(height, row, bottom_up);
            for (ix, &state) in states.iter().enumerate() {
                grid.set(ix, iy, state);
            }
        }
        Ok(PyGrid {
            grid,
            name: name.unwrap_or_else(|| "array".into()),
        })
    }

    /// The cells as a (height, width) uint8 array of codes (0 free, 1 occupied, 2 unknown),
    /// row 0 the top row unless `bottom_up`: `from_array(g.to_array(), g.resolution,
    /// g.origin)` is `g` again.
    #[pyo3(signature = (*, bottom_up = false))]
    fn to_array<'py>(
        &self,
        py: Python<'py>,
        bottom_up: bool,
    ) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let (w, h) = (self.grid.width(), self.grid.height());
        let cells = self.grid.cells();
        let a = Array2::from_shape_fn((h, w), |(row, ix)| {
            code(cells[grid_row(h, row, bottom_up) * w + ix])
        });
        Ok(a.into_pyarray(py))
    }

    /// Cells along x.
    #[getter]
    fn width(&self) -> usize {
        self.grid.width()
    }

    /// Cells along y.
    #[getter]
    fn height(&self) -> usize {
        self.grid.height()
    }

    /// Metres per cell.
    #[getter]
    fn resolution(&self) -> f64 {
        self.grid.resolution()
    }

    /// World position (x, y) of the map's bottom-left corner (m).
    #[getter]
    fn origin(&self) -> (f64, f64) {
        let o = self.grid.origin();
        (o.x, o.y)
    }

    /// The map's name in plan reports: the file path given to `load_map`, else `"array"`
    /// or the `name` given to `from_array`.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    fn __repr__(&self) -> String {
        let o = self.grid.origin();
        format!(
            "OccupancyGrid({}×{} cells of {} m, origin ({}, {}), name {:?})",
            self.grid.width(),
            self.grid.height(),
            self.grid.resolution(),
            o.x,
            o.y,
            self.name
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyGrid>()
            .is_ok_and(|o| o.get().grid == self.grid)
    }
}

/// Loads a map file by its extension, as the CLI does: `.png` / `.pgm` images (`resolution`
/// m/px, default `c2path.DEFAULT_RESOLUTION`; the image's bottom-left corner at `origin`;
/// pixels classified as ROS map_server does), ROS map_server `.yaml` maps (their own
/// resolution and origin) and MovingAI `.map` files (1 m cells). The grid's `name` is
/// `str(path)`, the CLI's `map`.
#[pyfunction]
#[pyo3(signature = (path, resolution = None, origin = (0.0, 0.0)))]
pub fn load_map(path: PathBuf, resolution: Option<f64>, origin: (f64, f64)) -> PyResult<PyGrid> {
    let resolution = resolution.unwrap_or(c2path::DEFAULT_RESOLUTION);
    let grid = c2path::load_map(&path, resolution, Point2::new(origin.0, origin.1))
        .map_err(errors::core)?;
    Ok(PyGrid {
        grid,
        name: path.display().to_string(),
    })
}
