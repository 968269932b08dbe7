//! Whole-number keys of the input files (counts: stations, solver iterations, segments): a
//! negative, fractional or NaN value is refused with the key's allowed range, which serde's
//! own `usize` error does not give.

use serde::{Deserialize, Deserializer};

/// Reads a whole number in `LO ..= HI` (serde `deserialize_with`).
pub fn whole<'de, D: Deserializer<'de>, const LO: usize, const HI: usize>(
    d: D,
) -> Result<usize, D::Error> {
    let v = f64::deserialize(d)?;
    // Written so that NaN fails the test.
    if v.fract() == 0.0 && v >= LO as f64 && v <= HI as f64 {
        Ok(v as usize)
    } else {
        Err(serde::de::Error::custom(format!(
            "{v} is not allowed: a whole number in {LO} ..= {HI}"
        )))
    }
}
