//! What the programs `lepp`, `lepp-demo`, `lepp-report` and `lepp-bench`
//! share: the kinds of failure, the flag helpers, `--help` and `--version`,
//! the exit protocol (0 success, 2 bad command line, 1 other failure) and the
//! writes to stdout and stderr, which never panic. Each program includes this
//! file: `#[path = "../common/cli.rs"] mod cli;` in src/bin/lepp/, `#[path =
//! "../../../../src/bin/common/cli.rs"] mod cli;` in tools/src/bin/*/ and
//! bench/src/bin/lepp-bench/.
//!
//! Output goes through [`outln!`](crate::outln!) (stdout is what the
//! command makes: a closed pipe, as `| head` leaves it, ends the command
//! quietly with exit 0) or [`noteln!`](crate::noteln!) (a report next to
//! files the command writes: a closed pipe drops the report and the command
//! goes on to write its files), and messages through
//! [`errln!`](crate::errln!) (stderr; a write that fails is dropped). Rust
//! ignores SIGPIPE, so without these a closed pipe makes `println!` panic.

use std::fmt;
use std::io::{ErrorKind, Write};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

pub enum CliError {
    Usage(String),
    Failed(String),
    /// Stdout was closed by its reader: the command ends quietly (exit 0).
    Closed,
}

/// Set once a write to stdout found the pipe closed; later writes are not tried.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes `text` to stdout (locked, flushed). A closed pipe is
/// [`CliError::Closed`], now and for every later call; any other failure
/// (a full disk) is [`CliError::Failed`].
pub fn out(text: fmt::Arguments) -> Result<(), CliError> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Err(CliError::Closed);
    }
    let mut o = std::io::stdout().lock();
    match o.write_fmt(text).and_then(|()| o.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Err(CliError::Closed)
        }
        Err(e) => Err(CliError::Failed(format!("cannot write to stdout: {e}"))),
    }
}

/// [`out`] for a command whose product is a file: a closed pipe drops this
/// and every later line, and the command goes on.
pub fn note(text: fmt::Arguments) -> Result<(), CliError> {
    match out(text) {
        Err(CliError::Closed) => Ok(()),
        r => r,
    }
}

/// Writes `text` to stderr (locked); a failed write (stderr closed) is dropped.
pub fn err(text: fmt::Arguments) {
    let _ = std::io::stderr().lock().write_fmt(text);
}

/// `println!` through [`out`]: `Err(CliError::Closed)` once stdout is closed.
#[macro_export]
macro_rules! outln {
    () => { $crate::cli::out(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::cli::out(format_args!("{}\n", format_args!($($arg)*))) };
}

/// `println!` through [`note`]: a closed stdout is not an error.
#[macro_export]
macro_rules! noteln {
    () => { $crate::cli::note(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::cli::note(format_args!("{}\n", format_args!($($arg)*))) };
}

/// `eprintln!` through [`err`]: never panics.
#[macro_export]
macro_rules! errln {
    ($($arg:tt)*) => { $crate::cli::err(format_args!("{}\n", format_args!($($arg)*))) };
}

/// What a program prints for `--help`: the whole `usage`, and for programs
/// with commands (`lepp mesh ...`) each command's own help.
pub struct Help<'a> {
    pub usage: &'a str,
    /// (command, its help). With commands, `PROGRAM COMMAND --help` (or
    /// `PROGRAM help COMMAND`) prints only that command's help, and a bad
    /// command line gets a one-line hint instead of the whole usage.
    pub commands: &'a [(&'a str, &'a str)],
}

/// Runs `run` on the arguments after the program name. `--version` or `-V`
/// alone prints the version; `--help` or `-h` anywhere (or `help` alone)
/// prints the help (the command's, after a command); errors go to stderr
/// prefixed by `program`, command-line errors followed by the usage, or for
/// programs with commands by a hint where to find it.
pub fn main(program: &str, help: &Help, run: impl FnOnce(&[&str]) -> Result<(), CliError>) -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = if words == ["--version"] || words == ["-V"] {
        outln!("{program} {}", env!("CARGO_PKG_VERSION"))
    } else if words.first() == Some(&"help") && words.len() <= 2 {
        match (words.get(1), command(help, words.get(1))) {
            (None, _) => outln!("{}", help.usage),
            (Some(_), Some((_, text))) => outln!("{text}"),
            (Some(w), None) => {
                errln!("{program}: no command {w:?}; see `{program} --help`");
                return ExitCode::from(2);
            }
        }
    } else if words.iter().any(|a| *a == "--help" || *a == "-h") {
        outln!("{}", command(help, words.first()).map_or(help.usage, |c| c.1))
    } else {
        run(&words)
    };
    match result {
        Ok(()) | Err(CliError::Closed) => ExitCode::SUCCESS,
        Err(CliError::Usage(msg)) => {
            match command(help, words.first()) {
                Some((name, _)) => errln!("{program} {name}: {msg}; see `{program} {name} --help`"),
                None if !help.commands.is_empty() => errln!("{program}: {msg}; see `{program} --help`"),
                None => errln!("{program}: {msg}\n\n{}", help.usage),
            }
            ExitCode::from(2)
        }
        Err(CliError::Failed(msg)) => {
            errln!("{program}: {msg}");
            ExitCode::from(1)
        }
    }
}

/// The command named `word` and its help, if `help` has it.
fn command<'a>(help: &'a Help, word: Option<&&str>) -> Option<&'a (&'a str, &'a str)> {
    word.and_then(|w| help.commands.iter().find(|c| c.0 == *w))
}

/// The value following `flag` in `args`, if present.
pub fn option<'a>(args: &[&'a str], flag: &str) -> Result<Option<&'a str>, CliError> {
    match args.iter().position(|a| *a == flag) {
        None => Ok(None),
        Some(i) => args.get(i + 1).copied().map(Some).ok_or_else(|| CliError::Usage(format!("{flag} needs a value"))),
    }
}

/// Rejects flags not in `known` (values of options are skipped).
pub fn check_flags(args: &[&str], known: &[&str], with_value: &[&str]) -> Result<(), CliError> {
    let mut i = 0;
    while i < args.len() {
        let a = args[i];
        if with_value.contains(&a) {
            i += 2;
            continue;
        }
        if !known.contains(&a) {
            return Err(CliError::Usage(format!("unknown argument {a:?}")));
        }
        i += 1;
    }
    Ok(())
}
