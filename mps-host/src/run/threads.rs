//! The thread pool that runs the core's per-particle phases ([`mps_nostd::parallel`]):
//! the same bits for any number of threads.

use anyhow::{Context, Result};
use mps_nostd::Executor;

/// The particle count from which a run uses every core by default.
pub const AUTO_MIN_PARTICLES: usize = 4_000;

/// `--threads N`: a rayon pool of `N` threads, or the calling thread alone for 1.
pub struct Threads {
    pool: Option<rayon::ThreadPool>,
    count: usize,
}

impl Threads {
    /// A pool of `count` threads (at least 1).
    pub fn new(count: usize) -> Result<Self> {
        let count = count.max(1);
        let pool = if count > 1 {
            let p = rayon::ThreadPoolBuilder::new()
                .num_threads(count)
                .thread_name(|k| format!("mps-{k}"))
                .build()
                .context("starting the thread pool")?;
            Some(p)
        } else {
            None
        };
        Ok(Threads { pool, count })
    }

    /// The machine's cores (1 when unknown).
    pub fn available() -> usize {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }

    /// The default of `--threads` for a run of `particles` particles: the machine's
    /// cores from [`AUTO_MIN_PARTICLES`] on, one thread below (where a pool costs more
    /// than it gains; docs/performance.md). `asked` wins when given.
    pub fn for_run(asked: Option<usize>, particles: usize) -> Result<Self> {
        let auto = if particles >= AUTO_MIN_PARTICLES {
            Self::available()
        } else {
            1
        };
        Self::new(asked.unwrap_or(auto))
    }

    /// Threads in the pool.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Runs `f` (a whole step) on one of the pool's threads, so that the phases' joins
    /// stay inside the pool (no hand-over from the calling thread per phase); on the
    /// calling thread without a pool.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(p) => p.install(f),
            None => f(),
        }
    }
}

impl Executor for Threads {
    fn join(&self, a: &mut (dyn FnMut() + Send), b: &mut (dyn FnMut() + Send)) {
        match &self.pool {
            Some(p) => {
                // Inside `install` (a step) this is the pool's own join at once.
                p.install(|| rayon::join(&mut *a, &mut *b));
            }
            None => {
                a();
                b();
            }
        }
    }
}
