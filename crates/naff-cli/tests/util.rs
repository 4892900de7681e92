//! Shared helpers for the integration tests: a small harness that runs the built `naff`
//! binary in a fresh temporary directory.

#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The path of a committed fixture (`tests/fixtures/NAME`).
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("fixtures")
        .join(name)
}

/// What a run of the binary produced.
#[derive(Debug)]
pub struct Output {
    /// Exit code (`-1` when killed by a signal).
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Output {
    /// Panics with the whole output unless the run exited 0 with an empty stderr (no
    /// progress display when stderr is not a terminal, no warnings).
    pub fn success(self) -> Output {
        assert_eq!(self.code, 0, "naff failed: {self:#?}");
        assert!(self.stderr.is_empty(), "unexpected stderr: {self:#?}");
        self
    }
    /// Like [`success`](Self::success), but stderr may hold output (`--timings`).
    pub fn success_with_stderr(self) -> Output {
        assert_eq!(self.code, 0, "naff failed: {self:#?}");
        assert!(
            !self.stderr.contains("panicked"),
            "naff panicked: {self:#?}"
        );
        self
    }
    /// Panics unless the run failed with `code` and printed exactly one line on stderr,
    /// without panicking; returns that line.
    pub fn failure(self, code: i32) -> String {
        assert_eq!(self.code, code, "unexpected exit code: {self:#?}");
        assert!(
            !self.stderr.contains("panicked"),
            "naff panicked: {self:#?}"
        );
        let lines: Vec<&str> = self.stderr.lines().collect();
        assert_eq!(lines.len(), 1, "expected one line on stderr: {self:#?}");
        assert!(lines[0].starts_with("naff: "), "{self:#?}");
        lines[0].to_string()
    }
}

/// A command for the `naff` binary built for these tests.
pub fn naff_command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_naff"))
}

/// A temporary working directory in which to run `naff`.
pub struct Naff {
    dir: tempfile::TempDir,
}

impl Naff {
    pub fn new() -> Naff {
        Naff {
            dir: tempfile::tempdir().expect("a temporary directory"),
        }
    }

    /// A path inside the working directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// Writes a file in the working directory and returns its path.
    pub fn write(&self, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, contents).expect("write a test file");
        p
    }

    /// Reads a file of the working directory as text.
    pub fn read(&self, name: &str) -> String {
        std::fs::read_to_string(self.path(name)).expect("read an output file")
    }

    /// Runs `naff ARGS` in the working directory.
    pub fn run<S: AsRef<std::ffi::OsStr>>(&self, args: &[S]) -> Output {
        self.run_with_stdin(args, b"")
    }

    /// Runs `naff ARGS` with `stdin` as standard input.
    pub fn run_with_stdin<S: AsRef<std::ffi::OsStr>>(&self, args: &[S], stdin: &[u8]) -> Output {
        let mut child = naff_command()
            .args(args)
            .current_dir(self.dir.path())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start naff");
        {
            let mut input = child.stdin.take().expect("stdin");
            // naff may exit before reading everything (on an error): that is fine.
            let _ = input.write_all(stdin);
        }
        let out = child.wait_with_output().expect("wait for naff");
        Output {
            code: out.status.code().unwrap_or(-1),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }
}

/// Asserts `|actual − expected| ≤ tolerance`, with a message naming `what`.
#[track_caller]
pub fn assert_close(what: &str, actual: f64, expected: f64, tolerance: f64) {
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: {actual:e} differs from {expected:e} by {:e} > {tolerance:e}",
        (actual - expected).abs()
    );
}

/// Width, height, the fraction of pixels that are not the white background, and the
/// number of dark pixels (text, traces) of a PNG.
pub fn png_stats(path: &Path) -> (u32, u32, f64, usize) {
    let s = naff_plot::PngSummary::read(path).unwrap();
    (s.width, s.height, s.ink_fraction, s.dark_pixels)
}
