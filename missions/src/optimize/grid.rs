//! Cross-check for the optimiser: a dense grid over the whole design box, refined by zooming.
//!
//! Level 0 evaluates `points`⁵ designs spread evenly over the bounds; each further level
//! re-grids a box of ±1 cell around the best feasible design so far, so the cell shrinks by
//! (points − 1)/2 per level. Independent of WOA: no randomness, no population.

use rayon::prelude::*;

use super::{Design, TrackProblem, design};

/// Result of the grid search.
#[derive(Debug, Clone, PartialEq)]
pub struct GridResult {
    /// Best design found.
    pub best: Design,
    /// Its penalised fitness, N.
    pub best_fitness: f64,
    /// Designs evaluated.
    pub evaluations: usize,
}

/// Searches `problem` with `points` per variable and `levels` zoom levels.
pub fn search(problem: &TrackProblem, points: usize, levels: usize) -> GridResult {
    let points = points.max(2);
    let mut bounds = problem.space.bounds();
    let full = bounds;
    let mut best: Option<(Design, f64)> = None;
    let mut evaluations = 0;
    for _ in 0..levels.max(1) {
        let axes: Vec<Vec<f64>> = bounds
            .iter()
            .map(|&[lo, hi]| {
                (0..points)
                    .map(|k| lo + (hi - lo) * k as f64 / (points - 1) as f64)
                    .collect()
            })
            .collect();
        let total = points.pow(5);
        let level_best = (0..total)
            .into_par_iter()
            .map(|mut k| {
                let x: Vec<f64> = (0..5)
                    .map(|d| {
                        let i = k % points;
                        k /= points;
                        axes[d][i]
                    })
                    .collect();
                let x = design(&x);
                (x, problem.fitness(&x))
            })
            // Ties go to the lower index, so the result does not depend on thread scheduling.
            .reduce_with(|a, b| if b.1 > a.1 { b } else { a })
            .expect("the grid has points");
        evaluations += total;
        if best.as_ref().is_none_or(|b| level_best.1 > b.1) {
            best = Some(level_best);
        }
        let (x, _) = best.expect("set above");
        bounds = std::array::from_fn(|d| {
            let cell = (bounds[d][1] - bounds[d][0]) / (points - 1) as f64;
            [(x[d] - cell).max(full[d][0]), (x[d] + cell).min(full[d][1])]
        });
    }
    let (best, best_fitness) = best.expect("at least one level");
    GridResult {
        best,
        best_fitness,
        evaluations,
    }
}
