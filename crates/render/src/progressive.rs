//! A render in passes: each pass adds a whole number of samples per pixel to the film, so a
//! render can be watched, cancelled, checkpointed and resumed, and still equal, bit for bit,
//! one straight [`render`](crate::render()) of the same total.
//!
//! Why the bits are equal: sample `s` of pixel `p` always uses the stream keyed by
//! (p, s, seed), and every pixel adds its contributions in the order (sample index, source
//! pixel) whatever the passes and threads ([`crate::splat`]). A resumed render starts from the
//! stored film's exact moments, so it continues the same sums.
//!
//! Cancellation: a pass checks the [`RenderControl`] flag before each tile. If any tile of a pass
//! was skipped, the whole pass is discarded, so the film always holds exactly
//! [`ProgressiveRender::spp_done`] samples per pixel (less rejected non-finite samples).

use crate::control::RenderControl;
use crate::film::{Film, FilmError};
use crate::guiding::GuidingConfig;
use crate::render::{RenderError, RenderSettings, add_samples_guided, guiding_active};
use crate::training::{TrainedGuide, training_passes};
use radiant_scene::Scene;

/// A render of one scene and settings that grows pass by pass (see the module docs).
pub struct ProgressiveRender<'s> {
    scene: &'s Scene,
    /// The strategy, integrator, seed and threads; `spp` and `first_sample` are set per pass.
    settings: RenderSettings,
    pool: rayon::ThreadPool,
    /// Every sample taken so far.
    film: Film,
    /// Samples per pixel taken: sample indices `0 .. spp_done`.
    spp_done: u32,
    /// With guiding on ([`guiding_active`]): the tree guiding the passes, once training began.
    guide: Option<TrainedGuide>,
}

impl<'s> ProgressiveRender<'s> {
    /// An empty render of `scene` with `settings` (its `spp` and `first_sample` are ignored).
    pub fn new(scene: &'s Scene, settings: &RenderSettings) -> Result<Self, RenderError> {
        let [width, height] = scene.camera.resolution;
        let pool = crate::render::thread_pool(settings.threads)?;
        Ok(Self {
            scene,
            settings: *settings,
            pool,
            film: Film::new(width, height),
            spp_done: 0,
            guide: None,
        })
    }

    /// The guide, once training began (guiding on only).
    pub fn guide(&self) -> Option<&TrainedGuide> {
        self.guide.as_ref()
    }

    /// With guiding on, one training iteration of `spp` spp ([`TrainedGuide::iterate`]), the
    /// untrained tree of `config` made first if there is none yet (`config` is then unused).
    /// `Ok(false)` when guiding is off, training was cancelled, or the node cap stopped it
    /// (see [`TrainedGuide::stopped`]). Call before the first pass: passes already in the film
    /// were guided by the tree as it was.
    pub fn train_iteration(
        &mut self,
        spp: u32,
        config: GuidingConfig,
        control: &RenderControl,
    ) -> Result<bool, RenderError> {
        if !guiding_active(&self.settings) {
            return Ok(false);
        }
        let guide = match &mut self.guide {
            Some(g) => g,
            None => self
                .guide
                .insert(TrainedGuide::untrained(self.scene, config).map_err(RenderError::Guiding)?),
        };
        if guide.stopped.is_some() {
            return Ok(false);
        }
        guide
            .iterate(self.scene, &self.settings, spp, &self.pool, Some(control))
            .map_err(RenderError::Guiding)
    }

    /// With guiding on, the training iterations of [`training_passes`]`(budget)`, stopping at a
    /// cancel or the node cap.
    pub fn train_guide(
        &mut self,
        budget: u32,
        config: GuidingConfig,
        control: &RenderControl,
    ) -> Result<(), RenderError> {
        for spp in training_passes(budget) {
            if !self.train_iteration(spp, config, control)? {
                break;
            }
        }
        Ok(())
    }

    /// Continue from `film`, a render of the same scene and settings that took sample indices
    /// `0 .. spp_done` with the same seed. Refuses a film of another size than the camera's.
    pub fn resume_from(&mut self, film: &Film, spp_done: u32) -> Result<(), FilmError> {
        let [width, height] = self.scene.camera.resolution;
        if (film.width(), film.height()) != (width, height) {
            return Err(FilmError::SizeMismatch {
                left_width: width,
                left_height: height,
                right_width: film.width(),
                right_height: film.height(),
            });
        }
        self.film = film.clone();
        self.spp_done = spp_done;
        Ok(())
    }

    /// Pixels of the image (width · height).
    pub fn film_pixel_count(&self) -> usize {
        self.scene.camera.pixel_count()
    }

    /// Samples per pixel taken so far.
    pub fn spp_done(&self) -> u32 {
        self.spp_done
    }

    /// The settings of the render (with `spp` = [`Self::spp_done`] and `first_sample` 0).
    pub fn settings(&self) -> RenderSettings {
        RenderSettings {
            spp: self.spp_done,
            first_sample: 0,
            ..self.settings
        }
    }

    /// Add `spp` samples per pixel (indices `spp_done .. spp_done + spp`) to the film.
    /// Returns `false`, leaving the render as it was, if `control` was cancelled before every
    /// tile had started; tiles in flight finish first. Progress goes to `control`. With guiding
    /// on, the samples are guided by the tree trained so far (the untrained, uniform guide if
    /// [`Self::train_guide`] was not called).
    pub fn run_pass(&mut self, spp: u32, control: &RenderControl) -> bool {
        let spp = spp.min(u32::MAX - self.spp_done);
        let settings = RenderSettings {
            spp,
            first_sample: self.spp_done,
            ..self.settings
        };
        let mut film = self.film.clone();
        if guiding_active(&self.settings) && self.guide.is_none() {
            match TrainedGuide::untrained(self.scene, GuidingConfig::default()) {
                Ok(g) => self.guide = Some(g),
                Err(_) => return false,
            }
        }
        let tree = self.guide.as_ref().map(|g| &g.tree);
        if !add_samples_guided(
            self.scene,
            &settings,
            &self.pool,
            &mut film,
            Some(control),
            tree,
        ) {
            return false;
        }
        self.film = film;
        self.spp_done += spp;
        true
    }

    /// The film of every sample taken so far.
    pub fn film(&self) -> Film {
        self.film.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::render;
    use crate::strategy::Strategy;

    fn cornell() -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenes/cornell-box/scene.toml");
        let mut scene = radiant_scene::load_scene(path).unwrap();
        scene.camera = scene.camera.with_resolution([20, 18]).unwrap();
        scene
    }

    fn settings(scene: &Scene, spp: u32, seed: u64) -> RenderSettings {
        RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp,
            seed,
            threads: 2,
            ..RenderSettings::default()
        }
    }

    #[test]
    fn passes_and_a_resume_equal_a_straight_render_bit_for_bit() {
        let scene = cornell();
        let straight = render(&scene, &settings(&scene, 7, 3)).unwrap();
        let control = RenderControl::new();
        let mut passes = ProgressiveRender::new(&scene, &settings(&scene, 0, 3)).unwrap();
        for spp in [1, 2, 4] {
            assert!(passes.run_pass(spp, &control));
        }
        assert_eq!(passes.spp_done(), 7);
        assert_eq!(passes.film(), straight);
        assert!(control.rays_traced() >= 7 * 20 * 18);
        assert_eq!(control.samples_done(), 7 * 20 * 18);

        let mut first = ProgressiveRender::new(&scene, &settings(&scene, 0, 3)).unwrap();
        assert!(first.run_pass(3, &control));
        let mut resumed = ProgressiveRender::new(&scene, &settings(&scene, 0, 3)).unwrap();
        resumed.resume_from(&first.film(), 3).unwrap();
        assert!(resumed.run_pass(4, &control));
        assert_eq!(resumed.film(), straight);

        // Another seed gives another image, so the comparisons above can fail.
        let mut other = ProgressiveRender::new(&scene, &settings(&scene, 0, 4)).unwrap();
        assert!(other.run_pass(7, &control));
        assert_ne!(other.film(), straight);
        assert!(resumed.resume_from(&Film::new(3, 3), 1).is_err());
    }

    #[test]
    fn a_cancelled_pass_is_discarded_whole() {
        let scene = cornell();
        let control = RenderControl::new();
        let mut run = ProgressiveRender::new(&scene, &settings(&scene, 0, 1)).unwrap();
        assert!(run.run_pass(2, &control));
        let before = run.film();
        control.cancel();
        assert!(!run.run_pass(5, &control));
        assert_eq!(run.spp_done(), 2);
        assert_eq!(run.film(), before);
        assert_eq!(run.film().min_samples_per_pixel(), 2);
    }
}
