//! Driving a [`ProgressiveRender`] pass by pass to a budget of spp or seconds, with a progress
//! bar, periodic checkpoints and cancellation.
//!
//! Pass sizes adapt to the measured speed: the first pass takes 1 spp (unless a speed is known),
//! and each later one as many spp as the last pass's speed says fit in [`pass_seconds`]: half
//! the time rendered so far, at least [`MIN_PASS_SECONDS`] and at most [`MAX_PASS_SECONDS`] (and
//! at most a quarter of the checkpoint interval), never more than the budget has left. So a
//! render runs few passes (each costs a wait for its last tiles and a drain of the wavefront's
//! waves), and a pass grows only as the render does: a cancelled pass is discarded whole (see
//! [`radiant_render::progressive`]), so Ctrl-C loses about half the time rendered before the
//! pass at most, and never more than [`MAX_PASS_SECONDS`].
//!
//! With a time budget the passes close in on the budget: once the time left is less than a
//! full pass, each pass takes half of it (re-measuring the speed, which on a shared machine
//! changes), and when it is down to [`FINAL_PASS_SECONDS`] the last pass takes the spp nearest
//! to it. So `--time T` ends within a fraction of a second of T and reaches, on average, the
//! spp that `--spp` reaches in T seconds
//! (`benches/scripts/time_mode.py` measures it). The image depends only on the total spp, never
//! on how it was split into passes.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use radiant_render::control::RenderControl;
use radiant_render::guiding::GuidingConfig;
use radiant_render::progressive::ProgressiveRender;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The shortest wall time a pass aims at (after the first), in seconds.
pub const MIN_PASS_SECONDS: f64 = 0.5;

/// The longest wall time a pass aims at, in seconds: the most work Ctrl-C can lose.
pub const MAX_PASS_SECONDS: f64 = 10.0;

/// A time budget whose time left is at most this (seconds) ends in one last pass; more time
/// left is halved pass by pass down to it.
pub const FINAL_PASS_SECONDS: f64 = 2.0 * MIN_PASS_SECONDS;

/// The wall time the next pass aims at, `elapsed` seconds into the render: half of `elapsed`,
/// within [[`MIN_PASS_SECONDS`], [`MAX_PASS_SECONDS`]], and at most a quarter of the
/// checkpoint interval `checkpoint` (seconds) if there is one.
pub fn pass_seconds(elapsed: f64, checkpoint: Option<f64>) -> f64 {
    let grown = (elapsed / 2.0).clamp(MIN_PASS_SECONDS, MAX_PASS_SECONDS);
    checkpoint.map_or(grown, |interval| grown.min(interval / 4.0))
}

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
    let interval = checkpoint.as_ref().map(|c| c.interval.as_secs_f64());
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
                pass_seconds(elapsed, interval),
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
            let n = if left <= FINAL_PASS_SECONDS.max(2.0 * per_spp) {
                // The last pass: the spp nearest to the time left, so that the render ends as
                // close to the budget as whole samples allow (none if even one would overshoot
                // it by more than it fills).
                (left / per_spp).round()
            } else {
                // A full pass, or half the time left: a speed measured over a long last pass
                // could be stale by its end.
                (pass_target.min(left / 2.0) / per_spp).floor().max(1.0)
            };
            if n < 1.0 {
                return (done == 0).then_some(1);
            }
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

/// Trains `render`'s guide (guiding on) before its passes, for `budget`: with a spp budget the
/// doubling iterations of [`radiant_render::training::training_passes`] (at most as many spp as
/// the image), with a time budget doubling iterations while the next one, estimated at twice
/// the last, ends within half the time. Returns the seconds spent.
pub fn train_guide(
    render: &mut ProgressiveRender,
    control: &RenderControl,
    budget: Budget,
    config: GuidingConfig,
) -> Result<f64, String> {
    let start = Instant::now();
    match budget {
        Budget::Spp(spp) => render
            .train_guide(spp, config, control)
            .map_err(|e| e.to_string())?,
        Budget::Seconds(seconds) => {
            let (mut spp, mut last) = (1u32, None::<f64>);
            loop {
                let elapsed = start.elapsed().as_secs_f64();
                let next = last.map_or(0.0, |s| 2.0 * s);
                if elapsed + next > seconds / 2.0 {
                    break;
                }
                let iteration = Instant::now();
                if !render
                    .train_iteration(spp, config, control)
                    .map_err(|e| e.to_string())?
                {
                    break;
                }
                last = Some(iteration.elapsed().as_secs_f64());
                spp = match spp.checked_mul(2) {
                    Some(s) => s,
                    None => break,
                };
            }
        }
    }
    Ok(start.elapsed().as_secs_f64())
}

/// The worker threads `threads` means (0: all cores).
pub fn thread_count(threads: usize) -> usize {
    match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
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

    #[test]
    fn the_last_pass_of_a_time_budget_takes_the_nearest_spp() {
        // 0.96 s left at 0.1 s per spp: one last pass of 10 (0.06 s over), not 9 (0.04 under)
        // and then none.
        assert_eq!(
            next_pass(8, Budget::Seconds(5.0), 4.04, Some(0.1), 1.0),
            Some(10)
        );
        // 1.6 s left: half of it (8 spp), then the rest.
        assert_eq!(
            next_pass(8, Budget::Seconds(5.0), 3.4, Some(0.1), 1.0),
            Some(8)
        );
        // 3.0 s left: a full pass.
        assert_eq!(
            next_pass(8, Budget::Seconds(5.0), 2.0, Some(0.1), 1.0),
            Some(10)
        );
        // 0.26 s left: 3 spp (0.3 s) end nearer the budget than 2 (0.2 s).
        assert_eq!(
            next_pass(8, Budget::Seconds(5.0), 4.74, Some(0.1), 1.0),
            Some(3)
        );
        // Slower than the time left: nothing more once something is done, one spp otherwise.
        assert_eq!(
            next_pass(1, Budget::Seconds(5.0), 4.0, Some(3.0), 1.0),
            None
        );
        assert_eq!(
            next_pass(0, Budget::Seconds(5.0), 4.0, Some(3.0), 1.0),
            Some(1)
        );
    }

    #[test]
    fn passes_grow_with_the_render_and_stay_bounded() {
        assert_eq!(pass_seconds(0.0, None), MIN_PASS_SECONDS);
        assert_eq!(pass_seconds(3.0, None), 1.5);
        assert_eq!(pass_seconds(1e6, None), MAX_PASS_SECONDS);
        assert_eq!(pass_seconds(3.0, Some(2.0)), 0.5);
        assert_eq!(pass_seconds(3.0, Some(100.0)), 1.5);
    }

    /// Runs the planner of [`run`] against a renderer that takes `overhead` seconds per pass
    /// and `per_spp` seconds per spp (after a first pass that costs `warmup` more), measuring
    /// each pass's speed as `run` does. Returns (spp, seconds, passes, longest pass).
    fn simulate(budget: Budget, per_spp: f64, overhead: f64, warmup: f64) -> (u32, f64, u32, f64) {
        let (mut done, mut elapsed, mut passes, mut longest) = (0, 0.0, 0, 0.0_f64);
        let mut measured = None;
        while let Some(n) = next_pass(done, budget, elapsed, measured, pass_seconds(elapsed, None))
        {
            let first = if passes == 0 { warmup } else { 0.0 };
            let seconds = first + overhead + f64::from(n) * per_spp;
            measured = Some(seconds / f64::from(n));
            longest = longest.max(seconds);
            elapsed += seconds;
            done += n;
            passes += 1;
        }
        (done, elapsed, passes, longest)
    }

    #[test]
    fn a_time_budget_reaches_the_spp_a_spp_budget_takes_in_that_time() {
        for per_spp in [0.003, 0.02, 0.15, 0.4] {
            for spp in [16, 64, 256, 1024] {
                let (n, seconds, spp_passes, _) = simulate(Budget::Spp(spp), per_spp, 0.01, 0.05);
                assert_eq!(n, spp);
                if seconds < 2.0 {
                    // Budgets of a few passes: the first pass's warm-up skews the speed.
                    continue;
                }
                let (m, time_seconds, passes, longest) =
                    simulate(Budget::Seconds(seconds), per_spp, 0.01, 0.05);
                let case = format!(
                    "{per_spp} s/spp, --spp {spp} in {seconds:.2} s ({spp_passes} passes): \
                     --time reached {m} spp in {time_seconds:.2} s ({passes} passes)"
                );
                assert!(f64::from(m) >= 0.97 * f64::from(n), "{case}");
                // At most one spp and one pass overhead past the budget.
                assert!(time_seconds <= seconds + per_spp + 0.01, "{case}");
                // Few passes: their count grows with the log of the time (and a few to close in
                // on the budget), and none is longer than the longest target (the most Ctrl-C
                // loses).
                let bound = 16 + (seconds / MAX_PASS_SECONDS) as u32;
                assert!(passes <= spp_passes + 5 && passes <= bound, "{case}");
                assert!(longest <= MAX_PASS_SECONDS + 0.06 + per_spp, "{case}");
            }
        }
        // The same planner with a pass target that ignores the measured overhead (a fixed
        // half-second pass with 0.3 s of overhead each) falls short of the bound, so the
        // assertion above can fail.
        let (n, seconds, _, _) = simulate(Budget::Spp(64), 0.02, 0.3, 0.0);
        let (mut done, mut elapsed, mut measured) = (0, 0.0, None);
        while let Some(k) = next_pass(done, Budget::Seconds(seconds), elapsed, measured, 0.05) {
            let t = 0.3 + f64::from(k) * 0.02;
            measured = Some(t / f64::from(k));
            elapsed += t;
            done += k;
        }
        assert!(f64::from(done) < 0.97 * f64::from(n), "{done} of {n}");
    }
}
