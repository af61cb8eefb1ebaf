//! What the programs `lepp`, `lepp-demo` and `lepp-report` share: the two
//! kinds of failure, the flag helpers, `--help` and `--version`, and the
//! exit protocol (0 success, 2 bad command line, 1 other failure). Each program
//! includes this file with `#[path = "../common/cli.rs"] mod cli;`.

use std::process::ExitCode;

pub enum CliError {
    Usage(String),
    Failed(String),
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
    if words == ["--version"] || words == ["-V"] {
        println!("{program} {}", env!("CARGO_PKG_VERSION"));
        return ExitCode::SUCCESS;
    }
    let command = |w: Option<&&str>| w.and_then(|w| help.commands.iter().find(|c| c.0 == *w));
    if words.first() == Some(&"help") && words.len() <= 2 {
        match (words.get(1), command(words.get(1))) {
            (None, _) => println!("{}", help.usage),
            (Some(_), Some((_, text))) => println!("{text}"),
            (Some(w), None) => {
                eprintln!("{program}: no command {w:?}; see `{program} --help`");
                return ExitCode::from(2);
            }
        }
        return ExitCode::SUCCESS;
    }
    if words.iter().any(|a| *a == "--help" || *a == "-h") {
        println!("{}", command(words.first()).map_or(help.usage, |c| c.1));
        return ExitCode::SUCCESS;
    }
    match run(&words) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Usage(msg)) => {
            match command(words.first()) {
                Some((name, _)) => eprintln!("{program} {name}: {msg}; see `{program} {name} --help`"),
                None if !help.commands.is_empty() => eprintln!("{program}: {msg}; see `{program} --help`"),
                None => eprintln!("{program}: {msg}\n\n{}", help.usage),
            }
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
