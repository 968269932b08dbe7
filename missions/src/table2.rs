//! The paper's Table 2 single-shoe test matrix.

use serde::Serialize;

/// One row of Table 2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Table2Row {
    /// The set the row belongs to.
    pub set: &'static str,
    /// Grouser height h, mm.
    pub grouser_height_mm: f64,
    /// V-shaped angle α, degrees (the table's column header prints "/mm", a misprint).
    pub v_angle_deg: f64,
    /// Grouser spacing l (shoe pitch), mm.
    pub grouser_spacing_mm: f64,
    /// Vertical load, N. The text of §3.3 says 5000/7500/10000 N but Table 2 lists
    /// 500/750/1000 N; a 0.28 m × 0.1 m shoe under 1000 N sees 36 kPa, close to the track's
    /// 57 kPa, so the table's values are taken and the text's read as a misprint.
    pub load_n: f64,
}

/// Shoe width used for the Table 2 runs, mm. The paper does not state it; the original
/// track's 280 mm is assumed.
pub const SHOE_WIDTH_MM: f64 = 280.0;

const fn row(set: &'static str, h: f64, v: f64, l: f64, w: f64) -> Table2Row {
    Table2Row {
        set,
        grouser_height_mm: h,
        v_angle_deg: v,
        grouser_spacing_mm: l,
        load_n: w,
    }
}

/// Table 2 as printed (12 rows: load, height, spacing and V-angle sets).
pub const ROWS: [Table2Row; 12] = [
    row("vertical load", 15.0, 0.0, 100.0, 500.0),
    row("vertical load", 15.0, 0.0, 100.0, 750.0),
    row("vertical load", 15.0, 0.0, 100.0, 1000.0),
    row("grouser height", 10.0, 0.0, 100.0, 1000.0),
    row("grouser height", 15.0, 0.0, 100.0, 1000.0),
    row("grouser height", 20.0, 0.0, 100.0, 1000.0),
    row("grouser spacing", 15.0, 0.0, 50.0, 1000.0),
    row("grouser spacing", 15.0, 0.0, 75.0, 1000.0),
    row("grouser spacing", 15.0, 0.0, 100.0, 1000.0),
    row("V-shaped angle", 15.0, 30.0, 90.0, 1000.0),
    row("V-shaped angle", 15.0, 45.0, 90.0, 1000.0),
    row("V-shaped angle", 15.0, 60.0, 90.0, 1000.0),
];

/// The largest grouser base length d, mm, whose footprint d/cos α fits within the pitch of
/// every Table 2 row (eq 27's d/(l cos α) ≤ 1).
pub fn largest_grouser_base_mm() -> f64 {
    ROWS.iter()
        .map(|r| r.grouser_spacing_mm * r.v_angle_deg.to_radians().cos())
        .fold(f64::INFINITY, f64::min)
}
