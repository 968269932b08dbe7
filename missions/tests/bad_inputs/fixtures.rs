//! The shipped assets the cases start from, cut down so that a run which is not refused ends
//! in about a second, and edits of their TOML by dotted key path.

use std::path::Path;

use toml::{Table, Value};

/// The text of a shipped asset, e.g. `missions/drawbar-pull.toml`.
pub fn asset(rel: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets")
        .join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A shipped asset parsed as a TOML table.
pub fn asset_table(rel: &str) -> Table {
    asset(rel).parse().unwrap()
}

/// A TOML table written back as text.
pub fn text(t: &Table) -> String {
    toml::to_string(t).unwrap()
}

/// Sets the value at a dotted path (`beach_tow.propulsor.afloat_share`, `sim.dt_s`,
/// `beach_tow.hull_size_m[1]`), creating tables on the way.
pub fn set(t: &mut Table, path: &str, v: Value) {
    let (parents, last) = path.rsplit_once('.').map_or(("", path), |(a, b)| (a, b));
    let mut table = t;
    for key in parents.split('.').filter(|k| !k.is_empty()) {
        table = table
            .entry(key)
            .or_insert_with(|| Value::Table(Table::new()))
            .as_table_mut()
            .unwrap_or_else(|| panic!("{path}: {key} is not a table"));
    }
    match last.split_once('[') {
        Some((key, index)) => {
            let k: usize = index.trim_end_matches(']').parse().unwrap();
            table.get_mut(key).unwrap().as_array_mut().unwrap()[k] = v;
        }
        None => {
            table.insert(last.to_string(), v);
        }
    }
}

/// Removes the key at a dotted path.
pub fn remove(t: &mut Table, path: &str) {
    let (parents, last) = path.rsplit_once('.').map_or(("", path), |(a, b)| (a, b));
    let mut table = t;
    for key in parents.split('.').filter(|k| !k.is_empty()) {
        table = table.get_mut(key).unwrap().as_table_mut().unwrap();
    }
    assert!(table.remove(last).is_some(), "{path} is not in the asset");
}

/// A float value.
pub fn f(x: f64) -> Value {
    Value::Float(x)
}

/// A string value.
pub fn s(x: &str) -> Value {
    Value::String(x.to_string())
}

/// An array of floats.
pub fn floats(xs: &[f64]) -> Value {
    Value::Array(xs.iter().map(|&x| f(x)).collect())
}

/// The shipped mission of `kind` (`drawbar-pull`, `grade-climb`, `beach-tow`), cut down to a
/// run of about a second: one slip or two ramps with short windows, or a 0.5 s beach tow.
pub fn tiny_mission(kind: &str) -> Table {
    let mut t = asset_table(&format!("missions/{kind}.toml"));
    match kind {
        "drawbar-pull" => {
            set(&mut t, "drawbar_pull.slips", floats(&[0.1]));
            set(&mut t, "drawbar_pull.settle_s", f(0.1));
            set(&mut t, "drawbar_pull.measure_s", f(0.01));
        }
        "grade-climb" => {
            set(&mut t, "grade_climb.slopes_deg", floats(&[0.0, 5.0]));
            set(&mut t, "grade_climb.tolerance_deg", f(5.0));
            set(&mut t, "grade_climb.settle_s", f(0.1));
            set(&mut t, "grade_climb.measure_s", f(0.01));
        }
        "beach-tow" => set(&mut t, "beach_tow.time_limit_s", f(0.5)),
        _ => panic!("no shipped mission {kind}"),
    }
    t
}

/// The tiny drawbar-pull mission as text, valid.
pub fn tiny_rig() -> String {
    text(&tiny_mission("drawbar-pull"))
}

/// The tiny beach tow as text, valid.
pub fn tiny_tow() -> String {
    text(&tiny_mission("beach-tow"))
}

/// The post vehicle's URDF naming the sidecar `vehicle.tracks.toml`.
pub fn urdf() -> String {
    asset("vehicles/post.urdf").replace("post.tracks.toml", "vehicle.tracks.toml")
}

/// The post vehicle's sidecar.
pub fn sidecar() -> Table {
    asset_table("vehicles/post.tracks.toml")
}
