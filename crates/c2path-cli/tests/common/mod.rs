//! Helpers shared by the CLI's integration tests.
// Each test binary includes this module and uses some of the helpers.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `c2path` binary with `args`.
pub fn c2path(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_c2path"))
        .args(args)
        .output()
        .expect("run c2path")
}

/// A path inside the repository, as a string for the command line.
pub fn repo(path: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .display()
        .to_string()
}

/// The scratch folder of this test process (created if missing).
pub fn scratch_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("c2path-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A path in the scratch folder, for a file the command writes.
pub fn scratch_path(name: &str) -> String {
    scratch_dir().join(name).display().to_string()
}

/// A scratch file unique to this test process, with `bytes` in it.
pub fn scratch(name: &str, bytes: &[u8]) -> String {
    let p = scratch_path(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A P5 PGM: `rows` of '.' (free, 255) and '#' (wall, 0), row 0 on top.
pub fn pgm(rows: &[&str]) -> Vec<u8> {
    let mut v = format!("P5\n{} {}\n255\n", rows[0].len(), rows.len()).into_bytes();
    for r in rows {
        v.extend(r.bytes().map(|c| if c == b'#' { 0u8 } else { 255 }));
    }
    v
}
