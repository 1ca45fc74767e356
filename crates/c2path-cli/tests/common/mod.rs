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

/// Which standard stream of the child is a pipe whose reader has gone away.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Closed {
    Stdout,
    Stderr,
}

/// Runs `c2path` with `closed` connected to a pipe whose read end is already closed (so every
/// write to it fails with `EPIPE`), the other stream captured. Returns the exit status and
/// the captured stream.
pub fn c2path_closed(args: &[&str], closed: Closed) -> (std::process::ExitStatus, String) {
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_c2path"));
    cmd.args(args);
    match closed {
        Closed::Stdout => cmd.stdout(writer),
        Closed::Stderr => cmd.stderr(writer),
    };
    let out = cmd.output().expect("run c2path");
    let open = match closed {
        Closed::Stdout => out.stderr,
        Closed::Stderr => out.stdout,
    };
    (out.status, String::from_utf8_lossy(&open).into_owned())
}

/// Runs `c2path` with `args`, killing it if it has not finished after `limit`.
///
/// # Panics
/// If it had to be killed (a hang).
pub fn c2path_within(args: &[&str], limit: std::time::Duration) -> Output {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_c2path"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run c2path");
    let t0 = std::time::Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{args:?}: still running after {limit:?} (killed)");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}
