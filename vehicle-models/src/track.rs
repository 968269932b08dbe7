//! The four tracks by name (fl, fr, rl, rr: vehicle order), their sides and partners, and
//! per-track arrays indexed by [`Track`].

use std::fmt;
use std::ops::{Index, IndexMut};

/// Number of tracks on the vehicle.
pub const TRACKS: usize = 4;

/// Which side of the hull a track runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// +y.
    Left,
    /// −y.
    Right,
}

/// One of the four tracks; the declaration order is the vehicle order of every per-track array.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Track {
    /// Front left.
    Fl,
    /// Front right.
    Fr,
    /// Rear left.
    Rl,
    /// Rear right.
    Rr,
}

impl Track {
    /// Every track, in vehicle order.
    pub const ALL: [Track; TRACKS] = [Track::Fl, Track::Fr, Track::Rl, Track::Rr];

    /// Position in vehicle order (0 fl, 1 fr, 2 rl, 3 rr).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The name used in messages, files, recordings and plots: `fl`, `fr`, `rl` or `rr`.
    pub const fn label(self) -> &'static str {
        match self {
            Track::Fl => "fl",
            Track::Fr => "fr",
            Track::Rl => "rl",
            Track::Rr => "rr",
        }
    }

    /// The track labelled `label` (`fl`, `fr`, `rl`, `rr`), if any.
    pub fn from_label(label: &str) -> Option<Track> {
        Track::ALL.into_iter().find(|t| t.label() == label)
    }

    /// The side of the hull it runs on.
    pub const fn side(self) -> Side {
        match self {
            Track::Fl | Track::Rl => Side::Left,
            Track::Fr | Track::Rr => Side::Right,
        }
    }

    /// The track on the same side at the other axle (fl ↔ rl, fr ↔ rr).
    pub const fn side_partner(self) -> Track {
        match self {
            Track::Fl => Track::Rl,
            Track::Fr => Track::Rr,
            Track::Rl => Track::Fl,
            Track::Rr => Track::Fr,
        }
    }

    /// The track on the same axle on the other side (fl ↔ fr, rl ↔ rr).
    pub const fn axle_partner(self) -> Track {
        match self {
            Track::Fl => Track::Fr,
            Track::Fr => Track::Fl,
            Track::Rl => Track::Rr,
            Track::Rr => Track::Rl,
        }
    }

    /// The track diagonally opposite (fl ↔ rr, fr ↔ rl).
    pub const fn diagonal(self) -> Track {
        self.side_partner().axle_partner()
    }
}

impl fmt::Display for Track {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

impl<T> Index<Track> for [T; TRACKS] {
    type Output = T;

    fn index(&self, track: Track) -> &T {
        &self[track.index()]
    }
}

impl<T> IndexMut<Track> for [T; TRACKS] {
    fn index_mut(&mut self, track: Track) -> &mut T {
        &mut self[track.index()]
    }
}

/// Written as its label.
impl serde::Serialize for Track {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.label())
    }
}

/// Read from its label or, as files written before tracks had names, its vehicle-order index.
impl<'de> serde::Deserialize<'de> for Track {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(TrackVisitor)
    }
}

struct TrackVisitor;

impl serde::de::Visitor<'_> for TrackVisitor {
    type Value = Track;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a track: \"fl\", \"fr\", \"rl\" or \"rr\" (or its vehicle-order index 0–3)")
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Track, E> {
        Track::from_label(v).ok_or_else(|| E::invalid_value(serde::de::Unexpected::Str(v), &self))
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Track, E> {
        usize::try_from(v)
            .ok()
            .and_then(|k| Track::ALL.get(k).copied())
            .ok_or_else(|| E::invalid_value(serde::de::Unexpected::Unsigned(v), &self))
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Track, E> {
        u64::try_from(v)
            .map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
            .and_then(|u| self.visit_u64(u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vehicle_order_labels_and_sides() {
        let labels = Track::ALL.map(Track::label);
        assert_eq!(labels, ["fl", "fr", "rl", "rr"]);
        for (k, t) in Track::ALL.into_iter().enumerate() {
            assert_eq!(t.index(), k);
            assert_eq!(Track::from_label(t.label()), Some(t));
            assert_eq!(t.to_string(), t.label());
        }
        assert_eq!(Track::from_label("track_fl"), None);
        assert_eq!(Track::Rl.side(), Side::Left);
        assert_eq!(Track::Fr.side(), Side::Right);
    }

    #[test]
    fn partners_pair_the_tracks_by_side_axle_and_diagonal() {
        assert_eq!(
            Track::ALL.map(Track::side_partner),
            [Track::Rl, Track::Rr, Track::Fl, Track::Fr]
        );
        assert_eq!(
            Track::ALL.map(Track::axle_partner),
            [Track::Fr, Track::Fl, Track::Rr, Track::Rl]
        );
        assert_eq!(
            Track::ALL.map(Track::diagonal),
            [Track::Rr, Track::Rl, Track::Fr, Track::Fl]
        );
        for t in Track::ALL {
            assert_eq!(t.side_partner().side(), t.side());
            assert_ne!(t.axle_partner().side(), t.side());
            assert_ne!(t.diagonal().side(), t.side());
            for partner in [t.side_partner(), t.axle_partner(), t.diagonal()] {
                assert_ne!(partner, t);
            }
        }
    }

    #[test]
    fn arrays_index_by_track() {
        let mut a = [10, 11, 12, 13];
        a[Track::Rl] += 100;
        assert_eq!((a[Track::Fl], a[Track::Rl], a[Track::Rr]), (10, 112, 13));
    }

    #[derive(Debug, serde::Deserialize, serde::Serialize)]
    struct Holder {
        track: Track,
    }

    #[test]
    fn reads_labels_and_indices_and_names_the_allowed_values() {
        let read = |text: &str| toml::from_str::<Holder>(text).map(|h| h.track);
        assert_eq!(read("track = \"rl\"").unwrap(), Track::Rl);
        assert_eq!(read("track = 3").unwrap(), Track::Rr);
        for bad in ["track = \"rear\"", "track = 4", "track = -1"] {
            let e = read(bad).unwrap_err().to_string();
            assert!(e.contains("\"fl\", \"fr\", \"rl\" or \"rr\""), "{bad}: {e}");
        }
        let written = toml::to_string(&Holder { track: Track::Fr }).unwrap();
        assert_eq!(written.trim(), "track = \"fr\"");
    }
}
