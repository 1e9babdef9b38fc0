//! Errors in three kinds that map to exit codes: bad input (2), interrupted runs (130),
//! and everything else (1).

use std::fmt;

#[derive(Debug)]
pub enum Error {
    /// Bad config, spectrum, tally file or flag: exit code 2, nothing traced.
    Input(String),
    /// I/O or internal failure: exit code 1.
    Runtime(String),
    /// Stopped by SIGINT or SIGTERM after writing a checkpoint: exit code 130.
    Interrupted(String),
}

impl Error {
    pub fn input(msg: impl Into<String>) -> Self {
        Error::Input(msg.into())
    }
    pub fn runtime(msg: impl Into<String>) -> Self {
        Error::Runtime(msg.into())
    }
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            Error::Runtime(_) => 1,
            Error::Interrupted(_) => 130,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(m) | Error::Runtime(m) | Error::Interrupted(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Runtime(e.to_string())
    }
}
