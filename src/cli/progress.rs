//! Progress of the long commands on stderr: on a terminal an indicatif bar with the phase, the
//! elapsed time and an ETA; otherwise (a log file, a pipe, a batch job) a plain line at the
//! first report and every [`PLAIN_INTERVAL`] after; nothing under `--quiet`. Output on stdout
//! is untouched.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Time between two plain progress lines.
pub const PLAIN_INTERVAL: Duration = Duration::from_secs(10);

/// `--quiet`: no bar and no plain lines (set once by `main`).
static QUIET: AtomicBool = AtomicBool::new(false);

/// Silence every progress report of this process (`--quiet`).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// When a plain line is due: at the first report and `interval` after the last line. The clock
/// is the caller's (time since the start), so the rule is testable.
#[derive(Debug)]
pub struct LinePolicy {
    interval: Duration,
    last: Option<Duration>,
}

impl LinePolicy {
    pub fn new(interval: Duration) -> Self {
        Self {
            interval,
            last: None,
        }
    }

    /// Whether a line is due at `elapsed`; if so, it counts as printed.
    pub fn due(&mut self, elapsed: Duration) -> bool {
        let due = self.last.is_none_or(|at| elapsed >= at + self.interval);
        if due {
            self.last = Some(elapsed);
        }
        due
    }
}

/// `h:mm:ss` of a duration, rounded down to the second.
fn clock(d: Duration) -> String {
    let s = d.as_secs();
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// One plain progress line: command, phase, percentage, elapsed time and the ETA at the mean
/// rate so far (none before any progress).
pub fn plain_line(command: &str, phase: &str, fraction: f64, elapsed: Duration) -> String {
    let f = fraction.clamp(0.0, 1.0);
    let eta = if f > 0.0 {
        clock(elapsed.mul_f64((1.0 - f) / f))
    } else {
        "unknown".into()
    };
    format!(
        "{command}: {phase}: {:.0} % [{} elapsed, ETA {eta}]",
        100.0 * f,
        clock(elapsed)
    )
}

enum Display {
    Quiet,
    Bar(indicatif::ProgressBar),
    Plain(Mutex<LinePolicy>),
}

/// The progress report of one command. Shared by reference between threads.
pub struct Progress {
    command: String,
    start: Instant,
    display: Display,
}

/// Positions of the bar: a fraction in thousandths.
const BAR_LENGTH: u64 = 1000;

impl Progress {
    /// The report of `command`: a bar on a terminal, plain lines elsewhere, nothing if quiet.
    pub fn new(command: &str) -> Self {
        let display = if QUIET.load(Ordering::Relaxed) {
            Display::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(BAR_LENGTH);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix} [{elapsed_precise}] {wide_bar} {percent:>3}% ETA {eta} {msg}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar.set_prefix(command.to_string());
            bar.enable_steady_tick(Duration::from_millis(500));
            Display::Bar(bar)
        } else {
            Display::Plain(Mutex::new(LinePolicy::new(PLAIN_INTERVAL)))
        };
        Self {
            command: command.to_string(),
            start: Instant::now(),
            display,
        }
    }

    /// Report `fraction` (0–1) of the whole command done, now in `phase`.
    pub fn update(&self, phase: &str, fraction: f64) {
        match &self.display {
            Display::Quiet => {}
            Display::Bar(bar) => {
                bar.set_position((fraction.clamp(0.0, 1.0) * BAR_LENGTH as f64) as u64);
                if bar.message() != phase {
                    bar.set_message(phase.to_string());
                }
            }
            Display::Plain(policy) => {
                let elapsed = self.start.elapsed();
                let due = policy.lock().is_ok_and(|mut p| p.due(elapsed));
                if due {
                    eprintln!("{}", plain_line(&self.command, phase, fraction, elapsed));
                }
            }
        }
    }

    /// Run `work` on this thread while another reports `status()` (phase, fraction) every
    /// quarter second, then [`Progress::finish`].
    pub fn polled<T>(
        &self,
        status: &(dyn Fn() -> (String, f64) + Sync),
        work: impl FnOnce() -> T,
    ) -> T {
        let done = AtomicBool::new(false);
        let (phase, fraction) = status();
        self.update(&phase, fraction);
        let out = std::thread::scope(|scope| {
            let poller = scope.spawn(|| {
                loop {
                    std::thread::park_timeout(Duration::from_millis(250));
                    if done.load(Ordering::Relaxed) {
                        break;
                    }
                    let (phase, fraction) = status();
                    self.update(&phase, fraction);
                }
            });
            let out = work();
            done.store(true, Ordering::Relaxed);
            poller.thread().unpark();
            out
        });
        self.finish();
        out
    }

    /// Run `work`, which reports (phase, fraction) through its argument, with the report
    /// repeated every quarter second from another thread ([`Progress::polled`]): the bar's
    /// clock and the plain lines go on while a phase runs without reporting.
    pub fn phased<T>(&self, work: impl FnOnce(&mut dyn FnMut(&str, f64)) -> T) -> T {
        let state = Mutex::new((String::from("starting"), 0.0));
        let status = || state.lock().map(|s| s.clone()).unwrap_or_default();
        self.polled(&status, || {
            work(&mut |phase, fraction| {
                if let Ok(mut s) = state.lock() {
                    s.0.clear();
                    s.0.push_str(phase);
                    s.1 = fraction;
                }
            })
        })
    }

    /// Remove the bar (a plain report ends with a line of the total time).
    pub fn finish(&self) {
        match &self.display {
            Display::Quiet => {}
            Display::Bar(bar) => bar.finish_and_clear(),
            Display::Plain(_) => {
                eprintln!("{}: done in {}", self.command, clock(self.start.elapsed()))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plain_line_is_due_first_then_every_interval() {
        let mut p = LinePolicy::new(Duration::from_secs(10));
        let s = Duration::from_secs;
        assert!(p.due(s(0)));
        assert!(!p.due(s(3)));
        assert!(!p.due(s(9)));
        assert!(p.due(s(10)));
        assert!(!p.due(s(19)));
        assert!(p.due(s(20)));
        // A late report prints, and the next interval counts from it.
        assert!(p.due(s(47)));
        assert!(!p.due(s(56)));
        assert!(p.due(s(57)));
    }

    #[test]
    fn a_plain_line_names_the_phase_and_the_eta_at_the_mean_rate() {
        let line = plain_line("tools", "wedge 40°, seed 1", 0.25, Duration::from_secs(75));
        assert_eq!(
            line,
            "tools: wedge 40°, seed 1: 25 % [0:01:15 elapsed, ETA 0:03:45]"
        );
        let start = plain_line("run", "fill", 0.0, Duration::ZERO);
        assert_eq!(start, "run: fill: 0 % [0:00:00 elapsed, ETA unknown]");
        assert!(
            plain_line("x", "y", 1.0, Duration::from_secs(3661))
                .contains("1:01:01 elapsed, ETA 0:00:00")
        );
    }
}
