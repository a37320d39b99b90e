//! The `cojump` command-line tool's subcommands. Each returns a typed error that `main`
//! prints as one line.

/// Evaluates `$body` with `$f` bound to the constructor (`fn(&Scene) -> Result<B,
/// BackendError>`) of the physics backend named `$backend`, for each built backend: every
/// backend is its own type, so `$body` (typically a call of a function generic over the
/// backend) is compiled once per backend. Any other name gives `Err(`[`unbuilt_backend`]`)`,
/// with `$hint` (default empty) after the list of built backends.
#[cfg(feature = "native")]
macro_rules! with_backend {
    ($backend:expr, |$f:ident| $body:expr) => {
        with_backend!($backend, "", |$f| $body)
    };
    ($backend:expr, $hint:expr, |$f:ident| $body:expr) => {
        match $backend {
            "native" => {
                let $f = cojump_native::NativeBackend::new;
                $body
            }
            #[cfg(feature = "mujoco")]
            "mujoco" => {
                let $f = cojump_mujoco::MujocoBackend::new;
                $body
            }
            #[cfg(feature = "rapier")]
            "rapier" => {
                let $f = cojump_rapier::RapierBackend::new;
                $body
            }
            other => Err($crate::cli::unbuilt_backend(other, $hint)),
        }
    };
}

/// `println!` for the command's results, through [`write_stdout`]: a reader that has gone
/// (`cojump eval … | head`) ends the process quietly instead of `println!`'s panic.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::write_stdout(format_args!($($arg)*), true)
    };
}

/// `eprintln!` for progress, notes and warnings, through [`write_stderr`]: a stderr that
/// cannot be written does not end the command.
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::cli::write_stderr(format_args!($($arg)*))
    };
}

/// Implements `FromStr` for the enum `$ty` of flag `--$flag`'s values, named by the string
/// literals: any other string is refused with `--$flag must be a, b or c, got "…"`.
#[cfg(feature = "native")]
macro_rules! flag_values {
    ($ty:ident, $flag:literal, $($name:literal => $variant:ident),+ $(,)?) => {
        impl std::str::FromStr for $ty {
            type Err = $crate::cli::CliError;
            fn from_str(s: &str) -> Result<Self, $crate::cli::CliError> {
                match s {
                    $($name => Ok($ty::$variant),)+
                    _ => Err($crate::cli::CliError(format!(
                        "--{} must be {}, got {s:?}",
                        $flag,
                        $crate::cli::one_of(&[$($name),+])
                    ))),
                }
            }
        }
    };
}

#[cfg(feature = "native")]
pub mod baseline;
pub mod bench;
pub mod dynamics;
#[cfg(feature = "native")]
pub mod replay;
#[cfg(feature = "native")]
pub mod rollout;
pub mod sim;
#[cfg(feature = "native")]
pub mod snapshots;
pub mod task;
#[cfg(feature = "native")]
pub mod train;

use std::fmt;

/// An error of a subcommand: what failed, in one line.
#[derive(Debug)]
pub struct CliError(pub String);

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CliError {}

/// Writes a result to stdout (and a newline with `newline`), flushed — for the command-line
/// tool only: it may end the process. A reader that has gone
/// (`| head`) ends the process with status 0 and no message, as a Unix tool ends on SIGPIPE
/// and ripgrep on a broken pipe — the result was not wanted; `println!` would panic. Any other
/// write error ends it with status 2 and a one-line error. Files are written to a temporary
/// and renamed, so ending here leaves nothing half-written.
pub fn write_stdout(args: fmt::Arguments<'_>, newline: bool) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let res = out
        .write_fmt(args)
        .and_then(|()| {
            if newline {
                out.write_all(b"\n")
            } else {
                Ok(())
            }
        })
        .and_then(|()| out.flush());
    if let Err(e) = res {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        write_stderr(format_args!("error: stdout: {e}"));
        std::process::exit(2);
    }
}

/// Writes a line of progress, a note, a warning or an error to stderr, and drops it when
/// stderr cannot be written (`cojump train 2>&1 | head` once `head` has gone, a closed
/// terminal). Where `eprintln!` would panic, this keeps a training run going: its record is
/// `train.csv` and its checkpoints, not the progress lines, and a reader that stopped reading
/// them did not ask for the run to end (`kill -INT` does, with a checkpoint).
pub fn write_stderr(args: fmt::Arguments<'_>) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    // Ignored on purpose: there is nowhere left to report a failure to write the report.
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

/// `names` as a list in a sentence: `a`, `a or b`, `a, b or c`.
pub fn one_of(names: &[&str]) -> String {
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        Some((last, _)) => last.to_string(),
        None => String::new(),
    }
}

/// `--backend NAME` names no backend of this build: the error lists the built ones
/// ([`bench::built_backends`]), then `hint`.
pub fn unbuilt_backend(name: &str, hint: &str) -> CliError {
    CliError(format!(
        "--backend {name}: not available in this build (built: {}{hint})",
        bench::built_backends()
    ))
}

impl From<cojump_core::CoreError> for CliError {
    fn from(e: cojump_core::CoreError) -> Self {
        CliError(e.to_string())
    }
}
