//! PNG and PGM images as maps.
//!
//! The decoder bounds what it allocates by [`MAX_MAP_CELLS`] before decoding, so a corrupt or
//! hostile header (a "decompression bomb") is an error, not an out-of-memory abort.

use std::io::Cursor;
use std::path::Path;

use nalgebra::Point2;

use super::file::{excerpt, read_bounded, shown};
use super::grid::{MAX_MAP_CELLS, OccupancyGrid, Thresholds, check_dimensions};
use crate::error::{Error, Result};

/// The largest side of an image map, in pixels.
pub const MAX_IMAGE_SIDE: u32 = 1 << 14;

/// Decodes a PNG or PGM/PPM image into an occupancy grid (colour images via luma; see
/// [`Thresholds`] for the classification).
///
/// `resolution` is metres per pixel, `origin` the world position of the bottom-left corner.
///
/// # Errors
/// [`Error::BadMap`] if the bytes are not a supported, intact image, or its header claims more
/// than [`MAX_MAP_CELLS`] pixels (checked before any pixel buffer is allocated); otherwise as
/// [`OccupancyGrid::from_luma`].
pub fn decode_image(
    bytes: &[u8],
    resolution: f64,
    origin: Point2<f64>,
    thresholds: Thresholds,
) -> Result<OccupancyGrid> {
    let luma = decode_bounded(bytes)?.into_luma8();
    let (w, h) = luma.dimensions();
    OccupancyGrid::from_luma(
        w as usize,
        h as usize,
        luma.as_raw(),
        resolution,
        origin,
        thresholds,
    )
}

/// Decodes a PNG or PGM/PPM image, refusing one whose header claims more than
/// [`MAX_MAP_CELLS`] pixels or a side over [`MAX_IMAGE_SIDE`] before any pixel buffer is
/// allocated.
pub(crate) fn decode_bounded(bytes: &[u8]) -> Result<image::DynamicImage> {
    let bad = |e: image::ImageError| Error::BadMap {
        reason: match e {
            // The decoders' own words ("failed to fill whole buffer") do not say what is wrong.
            image::ImageError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
                "the image is truncated (the file ends before its last pixel)".into()
            }
            image::ImageError::Limits(_) => format!(
                "the image is too large (the limits are {MAX_IMAGE_SIDE} pixels a side and \
                 {MAX_MAP_CELLS} pixels)"
            ),
            e => excerpt(&e.to_string(), 300),
        },
    };
    if bytes.is_empty() {
        return Err(Error::BadMap {
            reason: "the image file is empty".into(),
        });
    }
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::BadMap {
            reason: e.to_string(),
        })?;
    if reader.format().is_none() {
        return Err(Error::BadMap {
            reason: "not a PNG or PGM image".into(),
        });
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    // RGBA16 is the widest pixel these formats decode to: 8 bytes per pixel.
    limits.max_alloc = Some(MAX_MAP_CELLS as u64 * 8);
    reader.limits(limits.clone());
    let (w, h) = reader.into_dimensions().map_err(bad)?;
    check_dimensions(w as usize, h as usize)?;
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::BadMap {
            reason: e.to_string(),
        })?;
    reader.limits(limits);
    reader.decode().map_err(bad)
}

/// Loads a PNG or PGM map from a file; see [`decode_image`].
///
/// # Errors
/// [`Error::BadMap`] if the file cannot be read; otherwise as [`decode_image`].
pub fn load_image(
    path: impl AsRef<Path>,
    resolution: f64,
    origin: Point2<f64>,
    thresholds: Thresholds,
) -> Result<OccupancyGrid> {
    let path = path.as_ref();
    let bytes = read_bounded(path)?;
    decode_image(&bytes, resolution, origin, thresholds).map_err(|e| match e {
        Error::BadMap { reason } => Error::BadMap {
            reason: format!("{}: {reason}", shown(path)),
        },
        e => e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Occupancy;

    #[test]
    fn images_decode_and_corrupt_ones_fail() {
        let pgm = b"P5\n2 2\n255\n\x00\xff\xff\xff";
        let g = decode_image(pgm, 0.1, Point2::origin(), Thresholds::default()).unwrap();
        assert_eq!(g.get(0, 1), Some(Occupancy::Occupied));
        assert_eq!(g.free_count(), 3);
        for bytes in [
            &b""[..],
            b"P5\n2 2\n255\n\x00",
            b"\x89PNG\r\n\x1a\nxx",
            b"hello",
        ] {
            assert!(
                matches!(
                    decode_image(bytes, 0.1, Point2::origin(), Thresholds::default()),
                    Err(Error::BadMap { .. })
                ),
                "{bytes:?}"
            );
        }
        let huge = b"P5\n100000 100000\n255\n";
        assert!(decode_image(huge, 0.1, Point2::origin(), Thresholds::default()).is_err());
    }
}
