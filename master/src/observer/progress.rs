//! The progress observer: a bar on stderr (only ever on a terminal) with the steps taken
//! and the simulated time, cleared when the run stops.

use std::io::IsTerminal;

use super::{Observer, Point, Report, StopError};
use crate::results::WriteError;
use crate::system::System;

/// Steps between two updates of the bar, so drawing costs nothing next to stepping.
const UPDATE_EVERY: u64 = 256;

/// A progress bar over the communication steps of a run.
pub struct Progress {
    /// Whether to show the bar (when stderr is a terminal).
    wanted: bool,
    /// Steps of the whole run.
    total: u64,
    /// The bar, from the start of the run on.
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    /// A bar for the steps of `system`, shown from the start of the run when `wanted` and
    /// stderr is a terminal.
    pub fn new(system: &System, wanted: bool) -> Self {
        Self {
            wanted,
            total: ((system.stop_time - system.start_time) / system.step).ceil() as u64,
            bar: None,
        }
    }
}

impl Observer for Progress {
    fn started(&mut self, _: &Point<'_>) -> Result<(), StopError> {
        if self.wanted && std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(self.total);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} steps  t = {msg} s  ({eta} left)",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            self.bar = Some(bar);
        }
        Ok(())
    }

    fn step_completed(&mut self, point: &Point<'_>) -> Result<(), StopError> {
        if let Some(bar) = &self.bar {
            if point.steps % UPDATE_EVERY == 0 {
                bar.set_position(point.steps);
                bar.set_message(format!("{:.3}", point.time));
            }
        }
        Ok(())
    }

    fn finished(&mut self, _: &Report<'_>) -> Result<(), WriteError> {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        Ok(())
    }
}
