//! Cases that may never return (a hang in the library) run in a child
//! process, the test binary itself started on one test, which can be
//! killed: a thread could only be leaked, and would spin on a core for the
//! rest of the run.
//!
//! The parent starts the child with the case ids in an environment
//! variable; the child runs them in order, each under `catch_unwind`, and
//! prints one line per case. A case that prints nothing within the time
//! limit is a hang: the child is killed and a new one goes on with the
//! next case.
#![allow(dead_code)]

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

const CHILD_ENV: &str = "LEPP_EXACT_ORACLE_CASES";
const LINE: &str = "ORACLE-CASE ";

#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    Pass,
    Fail(String),
    Hang,
}

/// Children at a time: a hung case costs the time limit, so a few run side
/// by side.
const PARALLEL: usize = 4;

/// Runs `case(id)` for every id (no `;` in them) in child processes of
/// the test binary, `test` being the name of the calling test function (at
/// the crate root), and returns each outcome, in the order of `ids`. In the
/// child (the variable set), runs its share and returns an empty list: the
/// calling test then has nothing to assert.
pub fn run_isolated(
    test: &str,
    ids: &[String],
    limit: Duration,
    case: impl Fn(&str) + std::panic::RefUnwindSafe,
) -> Vec<(String, Outcome)> {
    if let Ok(list) = std::env::var(CHILD_ENV) {
        std::panic::set_hook(Box::new(|_| {}));
        let mut out = std::io::stdout();
        for id in list.split(';').filter(|s| !s.is_empty()) {
            let r = std::panic::catch_unwind(|| case(id));
            let line = match r {
                Ok(()) => format!("{LINE}{id} ok"),
                Err(e) => {
                    let msg = e
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_else(|| "panic".into());
                    format!("{LINE}{id} FAIL {}", msg.replace('\n', " | "))
                }
            };
            writeln!(out, "{line}").unwrap();
            out.flush().unwrap();
        }
        return Vec::new();
    }
    // Round robin: neighbouring cases (nearby scales) tend to hang alike.
    let parts: Vec<Vec<String>> =
        (0..PARALLEL).map(|r| ids.iter().skip(r).step_by(PARALLEL).cloned().collect()).collect();
    let mut results: Vec<(String, Outcome)> = std::thread::scope(|s| {
        let runs: Vec<_> = parts.iter().map(|part| s.spawn(move || run_children(test, part, limit))).collect();
        runs.into_iter().flat_map(|r| r.join().expect("a runner thread")).collect()
    });
    results.sort_by_key(|r| ids.iter().position(|id| *id == r.0));
    results
}

fn run_children(test: &str, ids: &[String], limit: Duration) -> Vec<(String, Outcome)> {
    let exe = std::env::current_exe().expect("the test binary");
    let mut rest: VecDeque<String> = ids.iter().cloned().collect();
    let mut results = Vec::new();
    while !rest.is_empty() {
        let list: Vec<&str> = rest.iter().map(|s| s.as_str()).collect();
        let mut child = Command::new(&exe)
            .args([test, "--exact", "--nocapture", "--test-threads=1"])
            .env(CHILD_ENV, list.join(";"))
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start the test binary as a child");
        let stdout = child.stdout.take().unwrap();
        let (tx, rx) = mpsc::channel();
        let reader = std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                // libtest may print "test NAME ... " before it on the line.
                if let Some(at) = line.find(LINE) {
                    if tx.send(line[at + LINE.len()..].to_string()).is_err() {
                        break;
                    }
                }
            }
        });
        loop {
            match rx.recv_timeout(limit) {
                Ok(line) => {
                    let id = rest.pop_front().expect("a case for every line");
                    let (got, status) = line.split_once(' ').unwrap_or((&line, ""));
                    assert_eq!(got, id, "the child answered for another case");
                    let outcome = match status.strip_prefix("FAIL ") {
                        Some(msg) => Outcome::Fail(msg.to_string()),
                        None => Outcome::Pass,
                    };
                    results.push((id, outcome));
                    if rest.is_empty() {
                        break;
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    let _ = child.kill();
                    results.push((rest.pop_front().unwrap(), Outcome::Hang));
                    break;
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    let status = child.wait().ok();
                    let id = rest.pop_front().unwrap();
                    results.push((id, Outcome::Fail(format!("the child ended without an answer ({status:?})"))));
                    break;
                }
            }
        }
        let _ = child.wait();
        let _ = reader.join();
    }
    results
}

/// Panics with a summary when any case failed or hung.
pub fn assert_all_pass(what: &str, results: &[(String, Outcome)], limit: Duration) {
    let hung: Vec<&str> = results.iter().filter(|r| r.1 == Outcome::Hang).map(|r| r.0.as_str()).collect();
    let failed: Vec<(&str, &str)> = results
        .iter()
        .filter_map(|r| match &r.1 {
            Outcome::Fail(m) => Some((r.0.as_str(), m.as_str())),
            _ => None,
        })
        .collect();
    if hung.is_empty() && failed.is_empty() {
        return;
    }
    let mut msg = format!("{what}: {} of {} cases wrong", hung.len() + failed.len(), results.len());
    if !hung.is_empty() {
        msg += &format!("\n  {} hung (no answer within {limit:?}): {}", hung.len(), hung.join(", "));
    }
    if !failed.is_empty() {
        msg += &format!("\n  {} failed:", failed.len());
        for (id, m) in failed.iter().take(12) {
            let short: String = m.chars().take(300).collect();
            msg += &format!("\n    {id}: {short}");
        }
        if failed.len() > 12 {
            msg += &format!("\n    ... and {} more", failed.len() - 12);
        }
    }
    panic!("{msg}");
}
