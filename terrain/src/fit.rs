//! Soil parameters from test curves: Bekker's pressure–sinkage fit (kc, kφ, n), the
//! Mohr–Coulomb line (c, φ) and the Janosi–Hanamoto shear modulus K (the paper's eq 4 and a
//! least-squares fit). SI units; angles in radians.

use serde::Serialize;

use crate::error::ParamError;

/// Search interval of Bekker's exponent n, dimensionless ([`crate::soil::limits::N`]).
pub const N_BOUNDS: (f64, f64) = crate::soil::limits::N;
/// Search interval of the shear modulus K, m ([`crate::soil::limits::SHEAR_MODULUS_K_M`]).
pub const K_BOUNDS: (f64, f64) = crate::soil::limits::SHEAR_MODULUS_K_M;

/// One plate's pressure–sinkage curve: (sinkage m, pressure Pa) under a plate `width_m` wide.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlateData {
    /// Plate width b (the smaller side), m.
    pub width_m: f64,
    /// (sinkage z, pressure p) points, m and Pa.
    pub points: Vec<(f64, f64)>,
}

/// Bekker's p = (kc/b + kφ)·zⁿ fitted to two or more plates (Wong eq 2.1, paper eq 1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BekkerFit {
    /// Cohesive modulus kc, N/m^(n+1).
    pub kc: f64,
    /// Frictional modulus kφ, N/m^(n+2).
    pub kphi: f64,
    /// Exponent n, dimensionless.
    pub n: f64,
    /// Root-mean-square pressure residual, Pa.
    pub rms_pa: f64,
    /// `rms_pa` over the mean measured pressure, dimensionless.
    pub relative_rms: f64,
    /// Which parameters ended on a bound (kc or kφ at 0, n at an end of [`N_BOUNDS`]).
    pub on_bound: Vec<&'static str>,
}

/// The Mohr–Coulomb line τ = c + σ·tan φ through (σ, τ) strengths.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MohrCoulombFit {
    /// Cohesion c, Pa.
    pub cohesion_pa: f64,
    /// Friction angle φ, rad.
    pub friction_angle_rad: f64,
    /// Root-mean-square shear-strength residual, Pa.
    pub rms_pa: f64,
    /// True when the unconstrained line gave c < 0 and c was held at 0 (cohesionless).
    pub cohesion_on_bound: bool,
}

/// Janosi–Hanamoto τ = τmax·(1 − e^(−j/K)) fitted by least squares (Wong eq 2.56).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JanosiFit {
    /// Shear deformation modulus K, m.
    pub k_m: f64,
    /// Asymptotic shear strength τmax, Pa.
    pub tau_max_pa: f64,
    /// Root-mean-square shear-stress residual, Pa.
    pub rms_pa: f64,
    /// True when K ended on an end of [`K_BOUNDS`].
    pub on_bound: bool,
}

/// Wong's hump-shaped shear curve fitted by least squares (`shear::Mobilisation::Hump`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HumpFit {
    /// K_r, residual over peak shear stress, dimensionless.
    pub residual_ratio: f64,
    /// K_w, shear displacement at the peak, m.
    pub peak_displacement_m: f64,
    /// Root-mean-square residual, in the units of the curve's stress.
    pub rms: f64,
    /// True when K_w ended on an end of [`K_BOUNDS`] or K_r on one of
    /// `soil::limits::RESIDUAL_RATIO`.
    pub on_bound: bool,
}

fn error(owner: &str, field: &'static str, value: f64, allowed: &str) -> ParamError {
    ParamError {
        owner: owner.to_string(),
        field,
        value,
        allowed: allowed.to_string(),
    }
}

/// Minimises `f` on `[lo, hi]`: a scan of `steps` points, then golden-section refinement
/// around the best (Press et al., Numerical Recipes, 3rd ed., §10.2). Returns the argument.
fn minimise(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, steps: usize) -> f64 {
    let at = |k: usize| lo + (hi - lo) * k as f64 / steps as f64;
    let best = (0..=steps)
        .min_by(|&a, &b| f(at(a)).total_cmp(&f(at(b))))
        .unwrap_or(0);
    let (mut a, mut b) = (at(best.saturating_sub(1)), at((best + 1).min(steps)));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let x = 0.5 * (a + b);
    // The scan's best point can beat the refined one when the minimum is on an end.
    if f(at(best)) < f(x) { at(best) } else { x }
}

/// kc, kφ ≥ 0 minimising Σ(p − (kc/b + kφ)zⁿ)² at fixed n: the two-parameter normal
/// equations, or the better one-parameter fit when one of them would be negative (the
/// non-negative least-squares solution for two unknowns, Lawson & Hanson 1974, ch. 23).
/// Returns (kc, kφ, sum of squares).
fn bekker_linear(plates: &[PlateData], n: f64) -> (f64, f64, f64) {
    let (mut s11, mut s12, mut s22, mut s1p, mut s2p) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for pl in plates {
        for &(z, p) in &pl.points {
            let x2 = z.powf(n);
            let x1 = x2 / pl.width_m;
            s11 += x1 * x1;
            s12 += x1 * x2;
            s22 += x2 * x2;
            s1p += x1 * p;
            s2p += x2 * p;
        }
    }
    let sse = |kc: f64, kphi: f64| -> f64 {
        plates
            .iter()
            .flat_map(|pl| {
                pl.points
                    .iter()
                    .map(move |&(z, p)| (p - (kc / pl.width_m + kphi) * z.powf(n)).powi(2))
            })
            .sum()
    };
    let det = s11 * s22 - s12 * s12;
    if det > 0.0 {
        let kc = (s1p * s22 - s2p * s12) / det;
        let kphi = (s2p * s11 - s1p * s12) / det;
        if kc >= 0.0 && kphi >= 0.0 {
            return (kc, kphi, sse(kc, kphi));
        }
    }
    let only_kc = (s1p / s11).max(0.0);
    let only_kphi = (s2p / s22).max(0.0);
    let (a, b) = (sse(only_kc, 0.0), sse(0.0, only_kphi));
    if a < b {
        (only_kc, 0.0, a)
    } else {
        (0.0, only_kphi, b)
    }
}

/// Fits Bekker's p = (kc/b + kφ)·zⁿ to every plate's curve at once by least squares in
/// pressure: linear in kc, kφ at fixed n (solved exactly, kc, kφ ≥ 0), n searched in
/// [`N_BOUNDS`]. Needs two or more distinct widths (one width cannot separate kc from kφ)
/// and points with z > 0, p > 0.
pub fn bekker(plates: &[PlateData]) -> Result<BekkerFit, ParamError> {
    let o = "Bekker fit";
    let mut widths: Vec<f64> = plates.iter().map(|p| p.width_m).collect();
    widths.sort_by(f64::total_cmp);
    widths.dedup();
    if widths.len() < 2 {
        return Err(error(
            o,
            "plate widths",
            widths.len() as f64,
            ">= 2 distinct widths",
        ));
    }
    for pl in plates {
        if !(pl.width_m > 0.0 && pl.width_m.is_finite()) {
            return Err(error(o, "width_m", pl.width_m, "> 0 m, finite"));
        }
        if pl.points.len() < 2 {
            return Err(error(o, "points", pl.points.len() as f64, ">= 2 per plate"));
        }
        for &(z, p) in &pl.points {
            if !(z > 0.0 && z.is_finite()) {
                return Err(error(o, "sinkage_m", z, "> 0 m, finite"));
            }
            if !(p > 0.0 && p.is_finite()) {
                return Err(error(o, "pressure_pa", p, "> 0 Pa, finite"));
            }
        }
    }
    let n = minimise(&|n| bekker_linear(plates, n).2, N_BOUNDS.0, N_BOUNDS.1, 390);
    let (kc, kphi, sse) = bekker_linear(plates, n);
    let count = plates.iter().map(|p| p.points.len()).sum::<usize>() as f64;
    let mean = plates
        .iter()
        .flat_map(|p| p.points.iter().map(|q| q.1))
        .sum::<f64>()
        / count;
    let rms_pa = (sse / count).sqrt();
    let mut on_bound = Vec::new();
    let tol = 1e-6 * (N_BOUNDS.1 - N_BOUNDS.0);
    if kc == 0.0 {
        on_bound.push("kc");
    }
    if kphi == 0.0 {
        on_bound.push("kphi");
    }
    if n - N_BOUNDS.0 < tol || N_BOUNDS.1 - n < tol {
        on_bound.push("n");
    }
    Ok(BekkerFit {
        kc,
        kphi,
        n,
        rms_pa,
        relative_rms: rms_pa / mean,
        on_bound,
    })
}

/// The least-squares Mohr–Coulomb line τ = c + σ·tan φ through `points` (σ, τ in Pa),
/// with c ≥ 0: a line of negative intercept is replaced by the best line through the origin
/// (`cohesion_on_bound`). Needs two or more distinct normal stresses.
pub fn mohr_coulomb(points: &[(f64, f64)]) -> Result<MohrCoulombFit, ParamError> {
    let o = "Mohr–Coulomb fit";
    for &(s, t) in points {
        if !(s >= 0.0 && s.is_finite()) {
            return Err(error(o, "normal_pa", s, ">= 0 Pa, finite"));
        }
        if !t.is_finite() {
            return Err(error(o, "shear_pa", t, "finite Pa"));
        }
    }
    let n = points.len() as f64;
    let (ms, mt) = points
        .iter()
        .fold((0.0, 0.0), |a, q| (a.0 + q.0 / n, a.1 + q.1 / n));
    let sxx: f64 = points.iter().map(|q| (q.0 - ms).powi(2)).sum();
    if points.len() < 2 || sxx <= 0.0 {
        return Err(error(
            o,
            "normal stresses",
            points.len() as f64,
            ">= 2 distinct values",
        ));
    }
    let sxy: f64 = points.iter().map(|q| (q.0 - ms) * (q.1 - mt)).sum();
    let mut slope = sxy / sxx;
    let mut c = mt - slope * ms;
    let cohesion_on_bound = c < 0.0;
    if cohesion_on_bound {
        c = 0.0;
        slope = points.iter().map(|q| q.0 * q.1).sum::<f64>()
            / points.iter().map(|q| q.0 * q.0).sum::<f64>();
    }
    let rms_pa = (points
        .iter()
        .map(|q| (q.1 - c - slope * q.0).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    Ok(MohrCoulombFit {
        cohesion_pa: c,
        friction_angle_rad: slope.atan(),
        rms_pa,
        cohesion_on_bound,
    })
}

/// Checks a shear curve (j m, τ Pa): at least two points, j ≥ 0, finite.
fn check_shear(o: &str, curve: &[(f64, f64)]) -> Result<(), ParamError> {
    if curve.len() < 2 {
        return Err(error(o, "points", curve.len() as f64, ">= 2"));
    }
    for &(j, t) in curve {
        if !(j >= 0.0 && j.is_finite()) {
            return Err(error(o, "displacement_m", j, ">= 0 m, finite"));
        }
        if !t.is_finite() {
            return Err(error(o, "shear_pa", t, "finite Pa"));
        }
    }
    Ok(())
}

/// The paper's eq 4 (Wong, "Data processing methodology in the characterization of the
/// mechanical properties of terrain", J. Terramechanics 17 (1980) 13): the weighted
/// least-squares K of ln(1 − τ/τmax) = −j/K, weights (1 − τ/τmax)²,
/// K = −Σ(1 − τ/τmax)²j² / Σ(1 − τ/τmax)²j·ln(1 − τ/τmax), m. Points with j = 0 or
/// τ/τmax outside (0, 1) carry no information on the logarithm and are skipped.
pub fn shear_modulus_eq4(curve: &[(f64, f64)], tau_max_pa: f64) -> Result<f64, ParamError> {
    let o = "eq 4 shear modulus";
    check_shear(o, curve)?;
    if !(tau_max_pa > 0.0 && tau_max_pa.is_finite()) {
        return Err(error(o, "tau_max_pa", tau_max_pa, "> 0 Pa, finite"));
    }
    let (mut num, mut den) = (0.0, 0.0);
    for &(j, t) in curve {
        let u = 1.0 - t / tau_max_pa;
        if j > 0.0 && u > 0.0 && u < 1.0 {
            num += u * u * j * j;
            den += u * u * j * u.ln();
        }
    }
    if den >= 0.0 {
        return Err(error(o, "points", 0.0, ">= 1 with j > 0 and 0 < τ < τmax"));
    }
    Ok(-num / den)
}

/// Searches ln K over [`K_BOUNDS`] for the least sum of squares `solve(K).1`, the fit's linear
/// parameter `solve(K).0` being solved exactly at each K. Returns (K m, that parameter, the sum
/// of squares, whether K ended on a bound).
fn search_k(solve: &dyn Fn(f64) -> (f64, f64)) -> (f64, f64, f64, bool) {
    let (lo, hi) = (K_BOUNDS.0.ln(), K_BOUNDS.1.ln());
    let lnk = minimise(&|x| solve(x.exp()).1, lo, hi, 400);
    let (p, sse) = solve(lnk.exp());
    let tol = 1e-6 * (hi - lo);
    (lnk.exp(), p, sse, lnk - lo < tol || hi - lnk < tol)
}

/// Least-squares Janosi–Hanamoto fit τ = τmax·(1 − e^(−j/K)) to `curve` (j m, τ Pa): τmax
/// is linear at fixed K (solved exactly), ln K is searched over [`K_BOUNDS`].
pub fn janosi(curve: &[(f64, f64)]) -> Result<JanosiFit, ParamError> {
    check_shear("Janosi–Hanamoto fit", curve)?;
    let solve = |k: f64| {
        let (mut sff, mut sft) = (0.0, 0.0);
        for &(j, t) in curve {
            let f = -(-j / k).exp_m1();
            sff += f * f;
            sft += f * t;
        }
        let tau = if sff > 0.0 { sft / sff } else { 0.0 };
        let sse: f64 = curve
            .iter()
            .map(|&(j, t)| (t + tau * (-j / k).exp_m1()).powi(2))
            .sum();
        (tau, sse)
    };
    let (k, tau, sse, on_bound) = search_k(&solve);
    Ok(JanosiFit {
        k_m: k,
        tau_max_pa: tau,
        rms_pa: (sse / curve.len() as f64).sqrt(),
        on_bound,
    })
}

/// Least-squares fit of Wong's hump τ/τ_peak = m(j) to `curve` (j m, τ over its peak, the
/// whole curve, rise and post-peak drop). At fixed K_w the curve is linear in K_r,
/// m = K_r·[(1 − e^(−u)) − e(e^(−u) − e^(−2u))] + e(e^(−u) − e^(−2u))/(1 − 1/e), u = j/K_w,
/// so K_r is solved exactly (then held to `soil::limits::RESIDUAL_RATIO`) and ln K_w is
/// searched over [`K_BOUNDS`].
pub fn hump(curve: &[(f64, f64)]) -> Result<HumpFit, ParamError> {
    check_shear("hump shear fit", curve)?;
    let (kr_lo, kr_hi) = crate::soil::limits::RESIDUAL_RATIO;
    let e = std::f64::consts::E;
    let solve = |kw: f64| {
        // m = kr·a(u) + c(u).
        let parts = |j: f64| {
            let u = j / kw;
            let bump = e * ((-u).exp() - (-2.0 * u).exp());
            (-(-u).exp_m1() - bump, bump / (1.0 - 1.0 / e))
        };
        let (mut saa, mut sar) = (0.0, 0.0);
        for &(j, t) in curve {
            let (a, c) = parts(j);
            saa += a * a;
            sar += a * (t - c);
        }
        let kr = if saa > 0.0 { sar / saa } else { 1.0 }.clamp(kr_lo, kr_hi);
        let sse: f64 = curve
            .iter()
            .map(|&(j, t)| {
                let (a, c) = parts(j);
                (t - kr * a - c).powi(2)
            })
            .sum();
        (kr, sse)
    };
    let (kw, kr, sse, kw_on_bound) = search_k(&solve);
    Ok(HumpFit {
        residual_ratio: kr,
        peak_displacement_m: kw,
        rms: (sse / curve.len() as f64).sqrt(),
        on_bound: kw_on_bound || kr <= kr_lo || kr >= kr_hi,
    })
}
