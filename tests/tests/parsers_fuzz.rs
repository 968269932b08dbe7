//! Fuzzing every input parser (issue 16): the shipped assets, mutated (a key dropped or
//! repeated, an unknown key added, a value or number replaced by NaN, ±inf, a negative, zero,
//! huge or tiny number, the wrong type or an empty string, the file cut short, random bytes),
//! must give no panic; a rejected file gets an error naming it, and an accepted one holds only
//! finite numbers.
//!
//! Each parser runs `PROPTEST_CASES` cases (default 64, a second or so in all); set it higher
//! for a long run, e.g. `PROPTEST_CASES=20000 cargo test -p uatv-tests --test parsers_fuzz`.

#[path = "parsers_fuzz/mutate.rs"]
mod mutate;

use std::cell::Cell;
use std::path::{Path, PathBuf};

use missions::calibration::{Calibration, Targets};
use missions::mission::spec::MissionFile;
use missions::sweep::Plan;
use mutate::{Format, Mutation};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, TestRunner};
use terrain::Soil;
use terrain::beach::Beach;
use vehicle_models::Vehicle;
use vehicle_models::design_space::{DesignSpace, TABLE4};
use vehicle_models::sidecar::Sidecar;
use vehicle_models::urdf::{Inertial, VisualBox};

/// What a parser accepted, as the numbers it holds, or its error message.
type Outcome = Result<Vec<f64>, String>;

/// A parser and the files it is fuzzed from.
struct Parser {
    /// Syntax of its files.
    format: Format,
    /// Seed files: the origin the parser is told and the original text.
    seeds: Vec<(PathBuf, String)>,
    /// Parses `bytes` as read from the origin.
    parse: fn(&[u8], &Path) -> Outcome,
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The files of `dir` (relative to the repository) ending in `ext`, sorted.
fn files(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(repo().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(ext))
        .collect();
    found.sort();
    assert!(!found.is_empty(), "no {ext} files in {dir}");
    found
}

/// Seeds read from `paths`, parsed from where they are.
fn in_place(paths: Vec<PathBuf>) -> Vec<(PathBuf, String)> {
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// Seeds read from `paths`, parsed from a copy in `dir` (parsers that only read files).
fn copied(paths: Vec<PathBuf>, dir: &Path) -> Vec<(PathBuf, String)> {
    in_place(paths)
        .into_iter()
        .map(|(p, text)| (dir.join(p.file_name().unwrap()), text))
        .collect()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Writes `bytes` to `origin`, which the parser then reads.
fn write(bytes: &[u8], origin: &Path) {
    std::fs::write(origin, bytes).unwrap();
}

/// Every float in a serialisable value (NaN stays NaN, unlike in JSON).
fn floats<T: serde::Serialize>(value: &T) -> Vec<f64> {
    fn walk(v: &toml::Value, out: &mut Vec<f64>) {
        match v {
            toml::Value::Float(f) => out.push(*f),
            toml::Value::Array(a) => a.iter().for_each(|v| walk(v, out)),
            toml::Value::Table(t) => t.values().for_each(|v| walk(v, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(&toml::Value::try_from(value).unwrap(), &mut out);
    out
}

fn soil_numbers(s: &Soil) -> Vec<f64> {
    let s = s.spec();
    vec![
        s.cohesion_pa,
        s.friction_angle_deg,
        s.shear_modulus_k_m,
        s.kc,
        s.kphi,
        s.n,
        s.bulk_density_kg_m3,
    ]
}

fn parse_soil(bytes: &[u8], origin: &Path) -> Outcome {
    let soil = Soil::from_toml_str(&text(bytes), origin).map_err(|e| e.to_string())?;
    Ok(soil_numbers(&soil))
}

fn parse_beach(bytes: &[u8], origin: &Path) -> Outcome {
    let b = Beach::from_toml_str(&text(bytes), origin).map_err(|e| e.to_string())?;
    let mut out = floats(b.spec());
    let ((x0, x1), w) = (b.x_range(), b.spec().width_m);
    // The surface the simulator samples, across the profile and the strip.
    for k in 0..=40 {
        let x = x0 - 5.0 + (x1 - x0 + 10.0) * f64::from(k) / 40.0;
        for y in [-0.5 * w, 0.0, 0.3 * w] {
            out.extend([b.height(x, y), b.slope(x), b.water_depth(x, y)]);
        }
    }
    Ok(out)
}

fn inertial_numbers(i: &Inertial, out: &mut Vec<f64>) {
    out.push(i.mass_kg);
    out.extend(i.com_m);
    out.extend(i.inertia_kg_m2);
}

fn visual_numbers(v: &[VisualBox], out: &mut Vec<f64>) {
    for b in v {
        out.extend(b.origin_m);
        out.extend(b.rpy_rad);
        out.extend(b.size_m);
    }
}

fn sidecar_numbers(s: &Sidecar) -> Vec<f64> {
    let (t, d) = (&s.track, &s.drivetrain);
    vec![
        t.width_mm,
        t.length_mm,
        t.grouser_height_mm,
        t.grouser_spacing_mm,
        t.v_angle_deg,
        t.grouser_base_mm.unwrap_or(0.0),
        t.belt_depth_m,
        d.sprocket_radius_m,
        d.max_torque_nm,
        d.max_power_w,
        d.efficiency,
    ]
}

fn parse_urdf(bytes: &[u8], origin: &Path) -> Outcome {
    let v = Vehicle::from_urdf_str(&text(bytes), origin).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    inertial_numbers(&v.hull, &mut out);
    visual_numbers(&v.hull_visuals, &mut out);
    for t in &v.tracks {
        out.extend(t.pivot_m);
        out.extend([t.pitch_limits_rad.0, t.pitch_limits_rad.1]);
        inertial_numbers(&t.inertial, &mut out);
        visual_numbers(&t.visuals, &mut out);
    }
    out.extend(sidecar_numbers(&v.sidecar));
    Ok(out)
}

fn parse_sidecar(bytes: &[u8], origin: &Path) -> Outcome {
    let s = Sidecar::from_toml_str(&text(bytes), origin).map_err(|e| e.to_string())?;
    Ok(sidecar_numbers(&s))
}

fn parse_design_space(bytes: &[u8], origin: &Path) -> Outcome {
    let d = DesignSpace::parse(&text(bytes), &origin.display().to_string())
        .map_err(|e| e.to_string())?;
    Ok(d.bounds().into_iter().flatten().collect())
}

fn parse_mission(bytes: &[u8], origin: &Path) -> Outcome {
    let m = MissionFile::parse(&text(bytes), origin).map_err(|e| e.to_string())?;
    Ok(floats(&m))
}

fn parse_calibration(bytes: &[u8], origin: &Path) -> Outcome {
    write(bytes, origin);
    let c = Calibration::load(origin).map_err(|e| e.to_string())?;
    let mut out = soil_numbers(&c.soil);
    out.extend([c.grouser_base_m, c.operating_slip]);
    if let Some(fit) = &c.fit {
        out.extend(floats(fit));
    }
    Ok(out)
}

fn parse_targets(bytes: &[u8], origin: &Path) -> Outcome {
    write(bytes, origin);
    let t = Targets::load(origin).map_err(|e| e.to_string())?;
    Ok(floats(&t))
}

fn parse_sweep(bytes: &[u8], origin: &Path) -> Outcome {
    write(bytes, origin);
    let p = Plan::load(origin).map_err(|e| e.to_string())?;
    Ok(floats(&p))
}

fn config() -> Config {
    let mut c = Config {
        failure_persistence: None,
        ..Config::default()
    };
    if std::env::var_os("PROPTEST_CASES").is_none() {
        c.cases = 64;
    }
    c
}

/// Runs the mutated seeds of `parser`, asserting no panic, an error that contains the name
/// `names` gives for the input's origin (the file, or for a URDF its folder, which also holds
/// the sidecar the URDF names), and only finite numbers in what is accepted.
fn fuzz(parser: &Parser, names: fn(&Path) -> String) {
    let mut runner = TestRunner::new(config());
    let strategy = (any::<Index>(), mutate::mutations());
    let (accepted, rejected) = (Cell::new(0), Cell::new(0));
    let result = runner.run(&strategy, |(seed, edits): (Index, Vec<Mutation>)| {
        let (origin, original) = &parser.seeds[seed.index(parser.seeds.len())];
        let input = mutate::apply(original, parser.format, &edits);
        let shown = || text(&input);
        let outcome = (parser.parse)(&input, origin);
        match &outcome {
            Ok(_) => accepted.set(accepted.get() + 1),
            Err(_) => rejected.set(rejected.get() + 1),
        }
        match outcome {
            Ok(numbers) => prop_assert!(
                numbers.iter().all(|v| v.is_finite()),
                "{}: accepted non-finite numbers {numbers:?} from\n{}",
                origin.display(),
                shown()
            ),
            Err(message) => {
                let name = names(origin);
                prop_assert!(
                    message.contains(&name),
                    "error does not name {name}: {message}\ninput:\n{}",
                    shown()
                );
            }
        }
        Ok(())
    });
    eprintln!("accepted {}, rejected {}", accepted.get(), rejected.get());
    if let Err(e) = result {
        panic!("{e}");
    }
    assert!(
        rejected.get() > 0,
        "no mutation was rejected: the fuzz reached no check"
    );
}

fn the_file(origin: &Path) -> String {
    origin.display().to_string()
}

fn its_folder(origin: &Path) -> String {
    origin.parent().unwrap().display().to_string()
}

#[test]
fn soil_files() {
    let mut seeds = in_place(files("assets/soils", ".toml"));
    seeds.extend(in_place(files("assets/soils/wong", ".toml")));
    fuzz(
        &Parser {
            format: Format::Toml,
            seeds,
            parse: parse_soil,
        },
        the_file,
    );
}

#[test]
fn beach_file() {
    fuzz(
        &Parser {
            format: Format::Toml,
            seeds: in_place(files("assets/terrain", ".toml")),
            parse: parse_beach,
        },
        the_file,
    );
}

#[test]
fn urdf_files() {
    fuzz(
        &Parser {
            format: Format::Xml,
            seeds: in_place(files("assets/vehicles", ".urdf")),
            parse: parse_urdf,
        },
        its_folder,
    );
}

#[test]
fn sidecar_files() {
    fuzz(
        &Parser {
            format: Format::Toml,
            seeds: in_place(files("assets/vehicles", ".tracks.toml")),
            parse: parse_sidecar,
        },
        the_file,
    );
}

#[test]
fn design_space_file() {
    fuzz(
        &Parser {
            format: Format::Toml,
            seeds: vec![(
                PathBuf::from("bounds.toml"),
                toml::to_string(&TABLE4).unwrap(),
            )],
            parse: parse_design_space,
        },
        the_file,
    );
}

fn missions() -> Parser {
    Parser {
        format: Format::Toml,
        seeds: in_place(files("assets/missions", ".toml")),
        parse: parse_mission,
    }
}

fn calibration(dir: &Path) -> Parser {
    let seed = repo().join("assets/calibration/beach-sand.toml");
    Parser {
        format: Format::Toml,
        seeds: copied(vec![seed], dir),
        parse: parse_calibration,
    }
}

fn calibration_targets(dir: &Path) -> Parser {
    let seed = repo().join("assets/calibration/table6-targets.toml");
    Parser {
        format: Format::Toml,
        seeds: copied(vec![seed], dir),
        parse: parse_targets,
    }
}

fn sweeps(dir: &Path) -> Parser {
    Parser {
        format: Format::Toml,
        seeds: copied(files("assets/sweeps", ".toml"), dir),
        parse: parse_sweep,
    }
}

#[test]
fn mission_files() {
    fuzz(&missions(), the_file);
}

#[test]
fn calibration_file() {
    let dir = tempfile::tempdir().unwrap();
    fuzz(&calibration(dir.path()), the_file);
}

#[test]
fn calibration_targets_file() {
    let dir = tempfile::tempdir().unwrap();
    fuzz(&calibration_targets(dir.path()), the_file);
}

#[test]
fn sweep_plans() {
    let dir = tempfile::tempdir().unwrap();
    fuzz(&sweeps(dir.path()), the_file);
}
