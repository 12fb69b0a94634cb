//! The arguments of the lattice profiles (`uniform_profile`, `refined_profile`) and their
//! thread pool.

use anyhow::{Context, Result};

use crate::profile_args;

/// The arguments of the lattice profiles (`uniform_profile`, `refined_profile`):
/// `[side] [blocks] [threads]`.
pub struct LatticeArgs {
    /// The lattice's side (cells; default 1000).
    pub side: usize,
    /// Timed blocks of steps (default 15).
    pub blocks: usize,
    /// Threads (default 1).
    pub threads: usize,
}

impl LatticeArgs {
    /// The program's arguments.
    pub fn of_args() -> Result<Self> {
        let args: Vec<String> = std::env::args().skip(1).collect();
        Ok(Self {
            side: profile_args::count(&args, 0, 1000, "the lattice's side")?,
            blocks: profile_args::count(&args, 1, 15, "the number of blocks")?,
            threads: profile_args::count(&args, 2, 1, "the number of threads")?,
        })
    }

    /// A thread pool of [`LatticeArgs::threads`] threads.
    pub fn pool(&self) -> Result<rayon::ThreadPool> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .context("cannot start the thread pool")
    }
}
