//! Progress of a run on stderr: a bar on a terminal, a plain line in a log.

/// Progress on stderr over simulated time: a bar when stderr is a terminal, otherwise (a log
/// file, a pipe) a plain line at most every 30 s of wall time.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    log: Option<std::cell::RefCell<LogLine>>,
    t_end: f64,
}

struct LogLine {
    label: String,
    last: std::time::Instant,
    start: std::time::Instant,
    msg: String,
}

impl Progress {
    /// Progress from 0 to `t_end`; nothing when `show` is false.
    pub fn new(show: bool, t_end: f64, label: &str) -> Self {
        use std::io::IsTerminal;
        let tty = std::io::stderr().is_terminal();
        let bar = (show && tty).then(|| {
            let b = indicatif::ProgressBar::new(1000);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix} [{elapsed_precise}] {wide_bar} {percent}% eta {eta} {msg}",
                )
                .expect("valid progress template"),
            );
            b.set_prefix(label.to_string());
            b
        });
        let now = std::time::Instant::now();
        let log = (show && !tty).then(|| {
            std::cell::RefCell::new(LogLine {
                label: label.to_string(),
                last: now,
                start: now,
                msg: String::new(),
            })
        });
        Progress { bar, log, t_end }
    }
    /// Moves the bar to simulated time `t`.
    pub fn set(&self, t: f64) {
        if let Some(b) = &self.bar {
            b.set_position((1000.0 * t / self.t_end).clamp(0.0, 1000.0) as u64);
        }
        if let Some(l) = &self.log {
            let mut l = l.borrow_mut();
            if l.last.elapsed().as_secs_f64() >= 30.0 {
                l.last = std::time::Instant::now();
                eprintln!(
                    "{}: t = {:.3} of {:.3} ({:.1} %), {:.0} s elapsed {}",
                    l.label,
                    t,
                    self.t_end,
                    100.0 * t / self.t_end,
                    l.start.elapsed().as_secs_f64(),
                    l.msg
                );
            }
        }
    }
    /// Sets the message shown after the bar.
    pub fn message(&self, msg: String) {
        if let Some(b) = &self.bar {
            b.set_message(msg);
        } else if let Some(l) = &self.log {
            l.borrow_mut().msg = msg;
        }
    }
    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
