//! Writing results and messages without panicking: `println!` panics when standard output is
//! closed early or the disk is full, so results go through [`out`], which reports both as a
//! [`Failure`], and messages through [`note`], which cannot fail.

use crate::exit::Failure;
use std::io::Write;

/// Writes `text` to standard output and flushes it (a full disk shows only at the flush).
///
/// # Errors
///
/// A broken pipe (quiet) or another I/O error.
pub fn out(text: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| Failure::write("standard output", &e))
}

/// Writes one line to standard error. A message that cannot be written is dropped: standard
/// error is where failures are reported, so there is nowhere left to report this one.
pub fn note(line: &str) {
    let mut stderr = std::io::stderr().lock();
    let _ = writeln!(stderr, "{line}");
}

/// `println!` to standard output through [`out`]: `outln!(fmt, args)?`.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::output::out(&format!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` through [`note`].
macro_rules! noteln {
    ($($arg:tt)*) => {
        $crate::output::note(&format!($($arg)*))
    };
}

pub(crate) use {noteln, outln};

/// Writes `text` to the file at `path`.
///
/// # Errors
///
/// An I/O error naming the file.
pub fn write_file(path: &std::path::Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| Failure::write(&path.display().to_string(), &e))
}

/// Checks that `dir`, an output directory given on the command line, is one: a missing
/// directory and a file in its place are both bad usage, each named as what it is.
pub fn require_directory(dir: &std::path::Path) -> Result<(), Failure> {
    if dir.is_dir() {
        Ok(())
    } else if dir.exists() {
        Err(Failure::usage(format!(
            "{}: not a directory",
            dir.display()
        )))
    } else {
        Err(Failure::usage(format!(
            "{}: no such directory (create it first)",
            dir.display()
        )))
    }
}
