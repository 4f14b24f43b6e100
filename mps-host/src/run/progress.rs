//! How a run shows that it is alive: a progress bar on a terminal, and on any other
//! stderr (a batch job's log) a plain line every few seconds.

use std::io::IsTerminal;
use std::time::Instant;

/// The progress display of one session.
pub struct Progress {
    bar: indicatif::ProgressBar,
    plain: Option<Plain>,
}

/// The plain-line form.
struct Plain {
    name: String,
    every: f64,
    started: Instant,
    last: Instant,
}

impl Progress {
    /// The display of a run of case `name` over `total` steps: nothing when `quiet`; a
    /// bar on a terminal; else a line every `every` seconds (0: none).
    pub fn new(name: &str, total: u64, quiet: bool, every: f64) -> Self {
        let hidden = Progress {
            bar: indicatif::ProgressBar::hidden(),
            plain: None,
        };
        if quiet {
            return hidden;
        }
        if !std::io::stderr().is_terminal() {
            let now = Instant::now();
            return Progress {
                plain: (every > 0.0).then(|| Plain {
                    name: name.to_string(),
                    every,
                    started: now,
                    last: now,
                }),
                ..hidden
            };
        }
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} steps  {elapsed_precise} (eta {eta})  {msg}",
            )
            .expect("static template"),
        );
        Progress { bar, plain: None }
    }

    /// After a step: `step` of `total`, simulated time `t` (s) and `t_star` (T).
    pub fn update(&mut self, step: u64, total: u64, t: f64, t_star: f64) {
        self.bar.set_message(format!("T = {t_star:.2}"));
        self.bar.set_position(step);
        let Some(p) = &mut self.plain else { return };
        if p.last.elapsed().as_secs_f64() < p.every {
            return;
        }
        p.last = Instant::now();
        let wall = p.started.elapsed().as_secs_f64();
        let left = total.saturating_sub(step) as f64;
        let eta = if step > 0 {
            wall / step as f64 * left
        } else {
            f64::NAN
        };
        eprintln!(
            "mps {}: step {step}/{total} ({:.1} %), t = {t:.4} s, T = {t_star:.2}, {wall:.0} s elapsed, about {eta:.0} s left",
            p.name,
            100.0 * step as f64 / total.max(1) as f64
        );
    }

    /// Runs `f` (a note on stderr) without tearing the bar.
    pub fn suspend(&self, f: impl FnOnce()) {
        self.bar.suspend(f);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
