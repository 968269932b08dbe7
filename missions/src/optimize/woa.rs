//! Whale Optimization Algorithm (Mirjalili & Lewis, "The Whale Optimization Algorithm",
//! Advances in Engineering Software 95, 2016, 51–67), maximising a fitness over a box.
//!
//! Each iteration a falls linearly from 2 to 0. Per whale: A = 2a·r₁ − a, C = 2r₂ (their
//! eqs 2.3–2.4), p ~ U(0, 1), l ~ U(−1, 1). With p < 0.5 the whale encircles the best whale X*
//! when |A| < 1 (X ← X* − A·|C·X* − X|, eqs 2.1–2.2) and otherwise searches towards a random
//! whale X_r (X ← X_r − A·|C·X_r − X|, eqs 2.7–2.8); with p ≥ 0.5 it follows the bubble-net
//! spiral X ← |X* − X|·e^{bl}·cos(2πl) + X* with b = 1 (eq 2.5). The whales move in the unit
//! cube, mapped linearly onto the box, because |C·X* − X| depends on where the origin is: in
//! raw units a variable whose range sits far from zero (spacing 50–150 mm) would be explored
//! differently from one that starts at zero. Positions are clipped to the cube. A seeded
//! ChaCha8 generator makes a run reproducible bit for bit.

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Settings of one WOA run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WoaSettings {
    /// Population size.
    pub whales: usize,
    /// Iterations.
    pub iterations: usize,
    /// Random seed.
    pub seed: u64,
}

/// Outcome of a WOA run.
#[derive(Debug, Clone, PartialEq)]
pub struct WoaResult {
    /// Best position found.
    pub best: Vec<f64>,
    /// Its fitness.
    pub best_fitness: f64,
    /// Best fitness after each iteration (index 0: the initial population).
    pub history: Vec<f64>,
    /// Fitness evaluations made.
    pub evaluations: usize,
}

fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

/// Maximises `fitness` over the box `bounds` (one `[lo, hi]` per dimension).
pub fn maximise(
    fitness: impl Fn(&[f64]) -> f64,
    bounds: &[[f64; 2]],
    settings: &WoaSettings,
) -> WoaResult {
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let n = settings.whales.max(1);
    let to_box = |u: &[f64]| -> Vec<f64> {
        u.iter()
            .zip(bounds)
            .map(|(u, [lo, hi])| lo + (hi - lo) * u)
            .collect()
    };
    let fitness = |u: &[f64]| fitness(&to_box(u));
    let mut whales: Vec<Vec<f64>> = (0..n)
        .map(|_| bounds.iter().map(|_| rng.random::<f64>()).collect())
        .collect();
    let mut scores: Vec<f64> = whales.iter().map(|w| fitness(w)).collect();
    let mut evaluations = n;
    let pick_best = |scores: &[f64]| {
        (0..scores.len()).fold(0, |b, k| if scores[k] > scores[b] { k } else { b })
    };
    let k = pick_best(&scores);
    let (mut best, mut best_fitness) = (whales[k].clone(), scores[k]);
    let mut history = vec![best_fitness];
    for t in 0..settings.iterations {
        let a = 2.0 * (1.0 - t as f64 / settings.iterations as f64);
        for i in 0..n {
            let big_a = 2.0 * a * rng.random::<f64>() - a;
            let c = 2.0 * rng.random::<f64>();
            let p = rng.random::<f64>();
            let l = uniform(&mut rng, -1.0, 1.0);
            let leader = if p < 0.5 && big_a.abs() >= 1.0 {
                whales[rng.random_range(0..n)].clone()
            } else {
                best.clone()
            };
            let w = &mut whales[i];
            for (d, x) in w.iter_mut().enumerate() {
                let moved = if p < 0.5 {
                    leader[d] - big_a * (c * leader[d] - *x).abs()
                } else {
                    (leader[d] - *x).abs() * l.exp() * (2.0 * std::f64::consts::PI * l).cos()
                        + leader[d]
                };
                *x = moved.clamp(0.0, 1.0);
            }
            scores[i] = fitness(w);
            evaluations += 1;
            if scores[i] > best_fitness {
                best_fitness = scores[i];
                best = w.clone();
            }
        }
        history.push(best_fitness);
    }
    WoaResult {
        best: to_box(&best),
        best_fitness,
        history,
        evaluations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_peak_of_a_shifted_paraboloid() {
        // Maximum 0 at (1, −2, 3) inside the box.
        let f = |x: &[f64]| -((x[0] - 1.0).powi(2) + (x[1] + 2.0).powi(2) + (x[2] - 3.0).powi(2));
        let s = WoaSettings {
            whales: 30,
            iterations: 300,
            seed: 7,
        };
        let r = maximise(f, &[[-5.0, 5.0]; 3], &s);
        // Located within 0.5 % of the box width in every coordinate, the same relative
        // agreement the track optimiser's cross-check asks for.
        for (x, x_star) in r.best.iter().zip([1.0, -2.0, 3.0]) {
            assert!((x - x_star).abs() <= 0.005 * 10.0, "{:?}", r.best);
        }
        assert_eq!(r.evaluations, 30 * 301);
        assert!(
            r.history.windows(2).all(|w| w[1] >= w[0]),
            "best never gets worse"
        );
    }

    #[test]
    fn stays_in_bounds_and_finds_a_corner_optimum() {
        let f = |x: &[f64]| x[0] + 2.0 * x[1];
        let s = WoaSettings {
            whales: 20,
            iterations: 200,
            seed: 1,
        };
        let r = maximise(f, &[[0.0, 1.0], [-1.0, 0.5]], &s);
        assert!(
            (r.best[0] - 1.0).abs() < 1e-9 && (r.best[1] - 0.5).abs() < 1e-9,
            "{:?}",
            r.best
        );
    }

    #[test]
    fn same_seed_same_run() {
        let f = |x: &[f64]| (x[0] * 3.0).sin() * x[1].cos();
        let s = WoaSettings {
            whales: 10,
            iterations: 50,
            seed: 42,
        };
        let a = maximise(f, &[[-2.0, 2.0]; 2], &s);
        let b = maximise(f, &[[-2.0, 2.0]; 2], &s);
        assert_eq!(a, b);
        let c = maximise(f, &[[-2.0, 2.0]; 2], &WoaSettings { seed: 43, ..s });
        assert_ne!(a.history, c.history);
    }
}
