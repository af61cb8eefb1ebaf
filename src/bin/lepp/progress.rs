//! The progress line of `lepp mesh` and `lepp refine`: one line on stderr,
//! redrawn in place with `\r` at most ten times a second, only when stderr
//! is a terminal and `--quiet` was not given (nothing at all when piped).
//! Fed by the library's budget callback ([`lepp::Budget::progress`]).

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

pub struct Bar {
    enabled: bool,
    label: String,
    /// Lepp-Bisection knows its targets (a bar); quality refinement makes
    /// new bad triangles as it goes (a counter).
    bounded: bool,
    last: Option<Instant>,
    drawn: bool,
}

impl Bar {
    pub fn new(quiet: bool) -> Bar {
        Bar {
            enabled: !quiet && std::io::stderr().is_terminal(),
            label: String::new(),
            bounded: true,
            last: None,
            drawn: false,
        }
    }

    /// Starts a new phase (the line is redrawn with this label).
    pub fn phase(&mut self, label: &str, bounded: bool) {
        self.label = label.to_string();
        self.bounded = bounded;
        self.last = None;
    }

    /// The budget callback: draws (throttled) and never cancels.
    pub fn update(&mut self, p: &lepp::Progress) -> bool {
        if !self.enabled || self.last.is_some_and(|t| t.elapsed() < Duration::from_millis(100)) {
            return true;
        }
        self.last = Some(Instant::now());
        let line = if self.bounded {
            let done = if p.targets == 0 { 1.0 } else { (p.processed as f64 / p.targets as f64).min(1.0) };
            let filled = (done * 30.0).round() as usize;
            format!(
                "{} [{}{}] {:>3.0}% {}/{} targets, {} triangles, {:.1} s",
                self.label,
                "#".repeat(filled),
                "-".repeat(30 - filled),
                100.0 * done,
                p.processed,
                p.targets,
                p.triangles,
                p.elapsed.as_secs_f64()
            )
        } else {
            format!(
                "{}: {} processed ({} bad at the start), {} vertices, {} triangles, {:.1} s",
                self.label,
                p.processed,
                p.targets,
                p.vertices,
                p.triangles,
                p.elapsed.as_secs_f64()
            )
        };
        let mut e = std::io::stderr().lock();
        let _ = write!(e, "\r{line}\x1b[K");
        let _ = e.flush();
        self.drawn = true;
        true
    }

    /// Clears the line, so that what follows starts on a clean line.
    pub fn finish(&mut self) {
        if self.drawn {
            let mut e = std::io::stderr().lock();
            let _ = write!(e, "\r\x1b[K");
            let _ = e.flush();
            self.drawn = false;
        }
    }
}
