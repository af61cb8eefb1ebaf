//! What the programs `lepp`, `lepp-demo` and `lepp-report` share: the two
//! kinds of failure, the flag helpers and the exit protocol (0 success,
//! 2 bad command line with the usage, 1 other failure). Each program
//! includes this file with `#[path = "../common/cli.rs"] mod cli;`.

use std::process::ExitCode;

pub enum CliError {
    Usage(String),
    Failed(String),
}

/// Runs `run` on the arguments after the program name. `--help` or `-h`
/// anywhere (or `help` alone) prints `usage` instead; errors go to stderr
/// prefixed by `program`, command-line errors followed by `usage`.
pub fn main(program: &str, usage: &str, run: impl FnOnce(&[&str]) -> Result<(), CliError>) -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    if words == ["help"] || words.iter().any(|a| *a == "--help" || *a == "-h") {
        println!("{usage}");
        return ExitCode::SUCCESS;
    }
    match run(&words) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Usage(msg)) => {
            eprintln!("{program}: {msg}\n\n{usage}");
            ExitCode::from(2)
        }
        Err(CliError::Failed(msg)) => {
            eprintln!("{program}: {msg}");
            ExitCode::from(1)
        }
    }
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
