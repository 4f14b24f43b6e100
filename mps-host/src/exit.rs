//! The exit codes of `mps`, one per kind of trouble, so that a script can tell a case
//! to fix from a run that diverged from a full disk:
//!
//! | code | meaning |
//! |---|---|
//! | 0 | done |
//! | 1 | any other failure (a bug: please report it) |
//! | 2 | bad input: command line, case file, `.prof` file, a folder that is not a run's, a comparison that does not apply to the run |
//! | 3 | the run failed: unstable, fluid escaped, less than half of the fluid in the tank (its output so far is kept) |
//! | 4 | I/O trouble: a file that could not be read or written (disk full, permissions, a folder another run holds) |
//!
//! clap's own usage errors exit with 2 as well.

use std::fmt;

/// The kind of trouble an error reports, and its exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// Bad input (exit 2).
    BadInput = 2,
    /// The run failed (exit 3).
    RunFailed = 3,
    /// I/O trouble (exit 4).
    Io = 4,
}

/// An error tagged with its [`Exit`] kind; prints as the error it wraps.
#[derive(Debug)]
pub struct Tagged {
    /// The kind.
    pub exit: Exit,
    /// The error.
    pub error: anyhow::Error,
}

impl fmt::Display for Tagged {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:#}", self.error)
    }
}

impl std::error::Error for Tagged {}

/// Tags `error` as `exit` unless it already carries a tag.
pub fn tag(exit: Exit, error: anyhow::Error) -> anyhow::Error {
    if error.downcast_ref::<Tagged>().is_some() {
        return error;
    }
    anyhow::Error::new(Tagged { exit, error })
}

/// Tags the error of a result as bad input.
pub fn bad_input<T>(r: anyhow::Result<T>) -> anyhow::Result<T> {
    r.map_err(|e| tag(Exit::BadInput, e))
}

/// Tags the error of a command that reads a user's files as bad input (exit 2), unless
/// it carries a tag or an I/O error other than a missing or malformed file (a full disk,
/// permissions: exit 4). For commands whose every untagged failure is in what they were
/// given: `plot`, `compare`, `diverge`, `export-prof`, `bench`.
pub fn input_or_io<T>(r: anyhow::Result<T>) -> anyhow::Result<T> {
    use std::io::ErrorKind::{InvalidData, InvalidInput, NotFound, UnexpectedEof};
    r.map_err(|e| {
        let io = e.chain().find_map(|c| c.downcast_ref::<std::io::Error>());
        match io.map(std::io::Error::kind) {
            Some(k) if ![NotFound, InvalidData, InvalidInput, UnexpectedEof].contains(&k) => {
                tag(Exit::Io, e)
            }
            _ => tag(Exit::BadInput, e),
        }
    })
}

/// The exit code of an error: its tag, else 4 when an I/O error is in its chain, else 1.
pub fn code(error: &anyhow::Error) -> u8 {
    if let Some(t) = error.chain().find_map(|c| c.downcast_ref::<Tagged>()) {
        return t.exit as u8;
    }
    if error.chain().any(|c| c.is::<std::io::Error>()) {
        return Exit::Io as u8;
    }
    1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_follow_the_tag_then_the_chain() {
        let plain = anyhow::anyhow!("odd");
        assert_eq!(code(&plain), 1);
        let io = anyhow::Error::new(std::io::Error::other("full")).context("writing x.csv");
        assert_eq!(code(&io), 4);
        let bad = tag(Exit::BadInput, io).context("loading the case");
        assert_eq!(code(&bad), 2);
        assert_eq!(format!("{bad:#}"), "loading the case: writing x.csv: full");
        let missing = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let r: anyhow::Result<()> = Err(anyhow::Error::new(missing).context("front.csv"));
        assert_eq!(code(&input_or_io(r).unwrap_err()), 2);
        let full = anyhow::Error::new(std::io::Error::other("full")).context("writing a.png");
        assert_eq!(code(&input_or_io::<()>(Err(full)).unwrap_err()), 4);
        assert_eq!(
            code(&input_or_io::<()>(Err(anyhow::anyhow!("nan"))).unwrap_err()),
            2
        );
        let failed = tag(Exit::RunFailed, anyhow::anyhow!("unstable"));
        assert_eq!(code(&input_or_io::<()>(Err(failed)).unwrap_err()), 3);
        let again = tag(Exit::RunFailed, bad);
        assert_eq!(code(&again), 2, "the first tag stays");
    }
}
