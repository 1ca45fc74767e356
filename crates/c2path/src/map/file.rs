//! Reading the user's files: bounded in size, and quoted safely in error messages.

use std::path::Path;

use crate::error::{Error, Result};

/// The largest map or scenario file the loaders read (64 MiB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Reads a whole file, refusing anything larger than [`MAX_FILE_BYTES`].
pub(crate) fn read_bounded(path: &Path) -> Result<Vec<u8>> {
    read_at_most(path, MAX_FILE_BYTES)
}

/// Reads a whole file, refusing anything larger than `limit` bytes, and anything that is not
/// a regular file (after following symlinks) before opening it: a FIFO with no writer would
/// block `open` forever, a character device (`/dev/zero`) never ends.
pub(crate) fn read_at_most(path: &Path, limit: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    let bad = |e: std::io::Error| Error::BadMap {
        reason: format!("{}: {e}", shown(path)),
    };
    let kind = std::fs::metadata(path).map_err(bad)?.file_type();
    if !kind.is_file() {
        return Err(Error::BadMap {
            reason: format!(
                "{}: not a regular file (it is {})",
                shown(path),
                file_kind(kind)
            ),
        });
    }
    let file = std::fs::File::open(path).map_err(bad)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(bad)?;
    if bytes.len() as u64 > limit {
        return Err(Error::BadMap {
            reason: format!("{}: larger than the limit of {limit} bytes", shown(path)),
        });
    }
    Ok(bytes)
}

/// What a non-regular file is, for the error message.
fn file_kind(kind: std::fs::FileType) -> &'static str {
    if kind.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_socket() {
            return "a socket";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "a device";
        }
    }
    "a special file"
}

/// Reads a whole text file (see [`read_bounded`]), refusing invalid UTF-8.
pub(crate) fn read_text(path: &Path) -> Result<String> {
    String::from_utf8(read_bounded(path)?).map_err(|_| Error::BadMap {
        reason: format!("{}: not a text file (invalid UTF-8)", shown(path)),
    })
}

/// A file name as an error message shows it (see [`excerpt`]: a YAML file names its image).
pub(crate) fn shown(path: &Path) -> String {
    excerpt(&path.display().to_string(), 300)
}

/// A piece of the user's file as an error message quotes it: at most `max` characters, and
/// control and other invisible characters (carriage returns, escapes, bidi overrides) escaped,
/// so the message stays one short line that cannot rewrite the user's terminal.
pub(crate) fn excerpt(text: &str, max: usize) -> String {
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == max {
            out.push('…');
            break;
        }
        let escaped: String = c.escape_debug().collect();
        if c.is_control() || escaped.starts_with("\\u") {
            out.push_str(&escaped);
        } else {
            out.push(c);
        }
    }
    out
}

pub(crate) fn with_path(e: Error, path: &Path) -> Error {
    match e {
        Error::BadMap { reason } => Error::BadMap {
            reason: format!("{}: {reason}", shown(path)),
        },
        e => e,
    }
}
