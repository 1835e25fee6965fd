//! Driving a [`ProgressiveRender`] pass by pass to a budget of spp or seconds, with a progress
//! bar, periodic checkpoints and cancellation.
//!
//! Pass sizes adapt: the first pass takes 1 spp, and each later one as many spp as the last
//! pass's speed says fit in [`PASS_SECONDS`] (or a quarter of the checkpoint interval, if
//! shorter), never more than the budget has left. A cancelled pass is discarded whole (see
//! [`radiant_render::progressive`]), so short passes keep the work lost to Ctrl-C small.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use radiant_render::control::RenderControl;
use radiant_render::progressive::ProgressiveRender;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The wall time a pass aims at, in seconds.
pub const PASS_SECONDS: f64 = 0.5;

/// How much to render.
#[derive(Clone, Copy, Debug)]
pub enum Budget {
    /// Until this many samples per pixel in total.
    Spp(u32),
    /// For this many seconds of wall time (at least one pass).
    Seconds(f64),
}

/// How a run of passes ended.
#[derive(Clone, Copy, Debug)]
pub struct Outcome {
    /// Whether it stopped because the control was cancelled.
    pub cancelled: bool,
    /// Wall time of the passes, in seconds.
    pub seconds: f64,
}

/// A checkpoint: every `interval`, `write` is called with the render after a pass.
pub struct Checkpoint<'a> {
    /// Time between writes.
    pub interval: Duration,
    /// Writes the outputs.
    pub write: &'a mut dyn FnMut(&ProgressiveRender) -> Result<(), String>,
}

/// Render passes until `budget` is met or `control` is cancelled. `seconds_per_spp` is a known
/// speed (from earlier passes of the same render) that sizes the first pass; without it the
/// first pass takes 1 spp.
pub fn run(
    render: &mut ProgressiveRender,
    control: &RenderControl,
    budget: Budget,
    show_progress: bool,
    mut checkpoint: Option<Checkpoint>,
    seconds_per_spp: Option<f64>,
) -> Result<Outcome, String> {
    let start = Instant::now();
    let pixels = render.film_pixel_count() as u64;
    let bar = progress_bar(render, budget, pixels, show_progress);
    let samples_at_start = control.samples_done();
    let finished = AtomicBool::new(false);
    let pass_target = checkpoint.as_ref().map_or(PASS_SECONDS, |c| {
        (c.interval.as_secs_f64() / 4.0).min(PASS_SECONDS)
    });
    let (result, seconds) = std::thread::scope(|scope| {
        if show_progress {
            scope.spawn(|| {
                while !finished.load(Ordering::Relaxed) {
                    match budget {
                        Budget::Spp(_) => {
                            bar.set_position(control.samples_done() - samples_at_start)
                        }
                        Budget::Seconds(_) => bar.set_position(start.elapsed().as_millis() as u64),
                    }
                    std::thread::sleep(Duration::from_millis(100));
                }
            });
        }
        let mut last_checkpoint = Instant::now();
        let mut seconds_per_spp = seconds_per_spp;
        let outcome = loop {
            let elapsed = start.elapsed().as_secs_f64();
            let Some(spp) = next_pass(
                render.spp_done(),
                budget,
                elapsed,
                seconds_per_spp,
                pass_target,
            ) else {
                break Ok(false);
            };
            let pass_start = Instant::now();
            if !render.run_pass(spp, control) {
                break Ok(true);
            }
            seconds_per_spp = Some(pass_start.elapsed().as_secs_f64() / f64::from(spp));
            if let Some(c) = checkpoint.as_mut()
                && last_checkpoint.elapsed() >= c.interval
            {
                if let Err(e) = (c.write)(render) {
                    break Err(e);
                }
                last_checkpoint = Instant::now();
            }
        };
        // The time is taken before the progress thread is told to stop and joined, so its
        // sleep is not counted.
        let seconds = start.elapsed().as_secs_f64();
        finished.store(true, Ordering::Relaxed);
        (outcome, seconds)
    });
    bar.finish_and_clear();
    Ok(Outcome {
        cancelled: result?,
        seconds,
    })
}

/// The spp of the next pass, or `None` when the budget is met.
fn next_pass(
    done: u32,
    budget: Budget,
    elapsed: f64,
    seconds_per_spp: Option<f64>,
    pass_target: f64,
) -> Option<u32> {
    match budget {
        Budget::Spp(total) => {
            let left = total.checked_sub(done).filter(|&l| l > 0)?;
            let fit = seconds_per_spp.map_or(1.0, |s| (pass_target / s.max(1e-9)).floor());
            Some(fit.clamp(1.0, f64::from(left)) as u32)
        }
        Budget::Seconds(seconds) => {
            let left = seconds - elapsed;
            if done > 0 && left <= 0.0 {
                return None;
            }
            let Some(per_spp) = seconds_per_spp.map(|s| s.max(1e-9)) else {
                return Some(1);
            };
            // Stop if one more spp would overshoot the budget by more than it fills.
            if done > 0 && left / per_spp < 0.5 {
                return None;
            }
            let n = (left.min(pass_target) / per_spp).floor().max(1.0);
            Some(n.min(f64::from(u32::MAX - done)) as u32)
        }
    }
}

fn progress_bar(
    render: &ProgressiveRender,
    budget: Budget,
    pixels: u64,
    show: bool,
) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let (length, template) = match budget {
        Budget::Spp(total) => (
            u64::from(total.saturating_sub(render.spp_done())) * pixels,
            "{elapsed_precise} [{wide_bar}] {percent}% of the samples, eta {eta}",
        ),
        Budget::Seconds(s) => (
            (s * 1000.0) as u64,
            "{elapsed_precise} [{wide_bar}] {percent}% of the time",
        ),
    };
    let bar = ProgressBar::with_draw_target(Some(length), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pass_sizes_follow_the_budget() {
        // First pass: 1 spp.
        assert_eq!(next_pass(0, Budget::Spp(100), 0.0, None, 0.5), Some(1));
        // 0.01 s per spp: 50 fit in half a second; never past the total.
        assert_eq!(
            next_pass(1, Budget::Spp(100), 0.1, Some(0.01), 0.5),
            Some(50)
        );
        assert_eq!(
            next_pass(90, Budget::Spp(100), 0.1, Some(0.01), 0.5),
            Some(10)
        );
        assert_eq!(next_pass(100, Budget::Spp(100), 0.1, Some(0.01), 0.5), None);
        // Slow: still 1 spp per pass.
        assert_eq!(next_pass(1, Budget::Spp(100), 9.0, Some(3.0), 0.5), Some(1));
        // Time: what fits in the time left, and stop when none does.
        assert_eq!(next_pass(0, Budget::Seconds(2.0), 0.0, None, 0.5), Some(1));
        assert_eq!(
            next_pass(4, Budget::Seconds(2.0), 1.9, Some(0.01), 0.5),
            Some(10)
        );
        assert_eq!(
            next_pass(4, Budget::Seconds(2.0), 1.995, Some(0.01), 0.5),
            None
        );
        assert_eq!(
            next_pass(4, Budget::Seconds(2.0), 2.5, Some(0.01), 0.5),
            None
        );
    }
}
