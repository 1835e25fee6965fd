//! Unbiasedness of every policy on toy estimators with known answers.

use super::*;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

const SAMPLES: usize = 1_000_000;
const MAX_DEPTH: u32 = 64;

fn uniform(rng: &mut Xoshiro256PlusPlus) -> f32 {
    (rng.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// A toy path: each vertex emits Le = 1 and reflects with a random weight of mean ρ, so the
/// expected sum over at most `max_depth` vertices is Σ_{k<max_depth} ρ^k (a furnace along one
/// line). `divide` switches the 1/q compensation off for the negative control.
fn toy_path(
    policy: RoulettePolicy,
    rho: f32,
    rng: &mut Xoshiro256PlusPlus,
    max_depth: u32,
    divide: bool,
) -> f64 {
    let (mut throughput, mut sum) = (1.0f32, 0.0f64);
    for depth in 0..max_depth {
        sum += throughput as f64;
        let weight = 2.0 * rho * uniform(rng); // f·cos/pdf of the sampled direction, mean ρ.
        let input = RouletteInput {
            albedo: rho,
            sampled_weight: weight,
            throughput,
            depth,
        };
        let q = policy.survival(&input);
        assert!(q > 0.0 && q <= 1.0, "{policy:?} gave q = {q}");
        if !survives(q, uniform(rng)) {
            break;
        }
        throughput *= weight / if divide { q } else { 1.0 };
    }
    sum
}

/// (mean, standard error) of the toy estimator.
fn estimate(policy: RoulettePolicy, rho: f32, max_depth: u32, divide: bool) -> (f64, f64) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let (mut s, mut s2) = (0.0, 0.0);
    for _ in 0..SAMPLES {
        let x = toy_path(policy, rho, &mut rng, max_depth, divide);
        s += x;
        s2 += x * x;
    }
    let n = SAMPLES as f64;
    let mean = s / n;
    (mean, ((s2 / n - mean * mean) / (n - 1.0)).sqrt())
}

fn exact(rho: f64, max_depth: u32) -> f64 {
    (1.0 - rho.powi(max_depth as i32)) / (1.0 - rho)
}

const POLICIES: [RoulettePolicy; 4] = [
    RoulettePolicy::Off,
    RoulettePolicy::Reflectance,
    RoulettePolicy::SampledDirection,
    RoulettePolicy::Throughput { start_depth: 2 },
];

#[test]
fn every_policy_is_unbiased() {
    for policy in POLICIES {
        let (mean, se) = estimate(policy, 0.7, MAX_DEPTH, true);
        let truth = exact(0.7, MAX_DEPTH);
        assert!(
            (mean - truth).abs() < 4.0 * se,
            "{policy:?}: {mean} ± {se} vs {truth}"
        );
    }
}

#[test]
fn off_with_a_short_max_depth_matches_the_truncated_sum() {
    let (mean, se) = estimate(RoulettePolicy::Off, 0.5, 3, true);
    assert!(
        (mean - exact(0.5, 3)).abs() < 4.0 * se.max(1e-12),
        "{mean} ± {se}"
    );
}

/// Negative control: the same test rejects roulette that forgets to divide by q.
#[test]
fn forgetting_the_division_is_detected() {
    for policy in &POLICIES[1..] {
        let (mean, se) = estimate(*policy, 0.7, MAX_DEPTH, false);
        let truth = exact(0.7, MAX_DEPTH);
        assert!(
            (mean - truth).abs() > 4.0 * se,
            "{policy:?}: {mean} ± {se} vs {truth}"
        );
    }
}

#[test]
fn q_is_never_zero_for_live_paths() {
    for policy in POLICIES {
        for value in [
            0.0,
            -1.0,
            f32::NAN,
            f32::from_bits(1),
            1e-30,
            0.5,
            1.0,
            7.0,
            f32::INFINITY,
        ] {
            let input = RouletteInput {
                albedo: value,
                sampled_weight: value,
                throughput: value,
                depth: 9,
            };
            let q = policy.survival(&input);
            assert!(
                (MIN_SURVIVAL..=1.0).contains(&q),
                "{policy:?} {value} -> {q}"
            );
        }
    }
}

#[test]
fn q_is_exactly_one_where_the_policy_says_one() {
    let bright = RouletteInput {
        albedo: 1.0,
        sampled_weight: 1.5,
        throughput: 2.0,
        depth: 9,
    };
    for policy in POLICIES {
        assert_eq!(policy.survival(&bright), 1.0, "{policy:?}");
    }
    let early = RouletteInput {
        depth: 1,
        throughput: 0.01,
        ..bright
    };
    assert_eq!(
        RoulettePolicy::Throughput { start_depth: 2 }.survival(&early),
        1.0
    );
}
