//! Hostile input for every reader: the scenario TOML, the URDF, a camera_info YAML and a
//! `--configs` CSV, each mutated at random (proptest, fixed seed, bounded case count), fed to
//! `argus check` under a 3 GB address-space limit. Every run must end with exit 0, 1 or 2 —
//! never a panic (101), never an abort or a signal from an allocation past the caps — and a
//! refusal (exit 1) is one `error:` line with no number printed as hundreds of digits.

mod common;

use std::path::Path;
use std::process::Command;

use common::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A camera_info file for the second camera of the base scenario.
const CAMERA_INFO: &str = "\
image_width: 320
image_height: 240
camera_matrix:
  rows: 3
  cols: 3
  data: [260.0, 0.0, 159.5, 0.0, 260.0, 119.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.1, 0.01, 0.0, 0.0, 0.0]
binning_x: 0
";

const CONFIGS: &str = "x,y,yaw\n0,0,0\n0.5,-0.5,1.0\n";

/// Tokens worth splicing in: numbers at the edges of every range, structure, names.
const TOKENS: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "inf",
    "-inf",
    "4294967296",
    "99999999999",
    "1000000000",
    "\"",
    "[",
    "]",
    "{",
    "}",
    "=",
    ",",
    ":",
    "\n",
    " ",
    "#",
    "---",
    "<",
    ">",
    "/>",
    "\"\"",
    "[[camera]]",
    "[[check]]",
    "[robot]",
    "name",
    "width",
    "height",
    "radius",
    "size",
    "<link name=\"x\"/>",
    "<joint",
    "type=\"continuous\"",
    "mimic",
    "data: [",
    "rows: 1000000",
    "plumb_bob",
    "equidistant",
    "rational_polynomial",
    "x,y",
    "yaw",
    "1e9,1e9,1e9",
];

/// One edit: at a fraction of the text, delete up to `cut` bytes and insert a token.
fn edits() -> impl Strategy<Value = Vec<(f64, usize, usize)>> {
    prop::collection::vec((0.0..1.0f64, 0usize..24, 0..TOKENS.len()), 1..6)
}

fn mutate(text: &str, edits: &[(f64, usize, usize)]) -> String {
    let mut s = text.to_string();
    for &(at, cut, token) in edits {
        let mut i = ((s.len() as f64) * at) as usize;
        while !s.is_char_boundary(i) {
            i -= 1;
        }
        let mut j = (i + cut).min(s.len());
        while !s.is_char_boundary(j) {
            j += 1;
        }
        s.replace_range(i..j, TOKENS[token]);
    }
    s
}

/// The base scenario: Figure 5 with its second camera from `cam1.yaml`.
fn scenario() -> String {
    FIGURE5.replacen(
        "name = \"cam1\"\nwidth = 320\nheight = 240\nfx = 260.0\nfy = 260.0\ncx = 159.5\ncy = 119.5\n",
        "name = \"cam1\"\ncamera_info = \"cam1.yaml\"\n",
        1,
    )
}

/// Writes the four files, one of them mutated, and runs `argus check` on them.
fn run_case(which: usize, edits: &[(f64, usize, usize)]) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let mut files = [
        ("scenario.toml", scenario()),
        ("planar.urdf", PLANAR_URDF.to_string()),
        ("cam1.yaml", CAMERA_INFO.to_string()),
        ("configs.csv", CONFIGS.to_string()),
    ];
    files[which].1 = mutate(&files[which].1, edits);
    for (name, text) in &files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let o = limited(dir.path());
    let code = o.status.code();
    let err = String::from_utf8_lossy(&o.stderr);
    prop_assert!(
        matches!(code, Some(0..=2)),
        "{}: exit {code:?} (signal or panic)\n{err}\n--- input ---\n{}",
        files[which].0,
        files[which].1
    );
    prop_assert!(!err.contains("panicked"), "{err}");
    if code == Some(1) {
        let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning")).collect();
        prop_assert_eq!(lines.len(), 1, "{}", err);
        prop_assert!(lines[0].starts_with("error: "), "{}", err);
        // Numbers such as 1e308 are printed short, not as 309 digits.
        let run = lines[0]
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        prop_assert!(run <= 24, "{}", err);
    }
    Ok(())
}

/// `argus check scenario.toml --configs configs.csv` with at most 3 GB of address space.
fn limited(dir: &Path) -> std::process::Output {
    Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 3000000 && exec \"$0\" check scenario.toml --configs configs.csv")
        .arg(env!("CARGO_BIN_EXE_argus"))
        .current_dir(dir)
        .output()
        .expect("sh runs")
}

#[test]
fn the_unmutated_inputs_load() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("scenario.toml", scenario()),
        ("planar.urdf", PLANAR_URDF.to_string()),
        ("cam1.yaml", CAMERA_INFO.to_string()),
        ("configs.csv", CONFIGS.to_string()),
    ] {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let o = limited(dir.path());
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn mutated_readers_never_panic_or_abort() {
    for which in 0..4 {
        let config = Config {
            cases: 48,
            failure_persistence: None,
            ..Config::default()
        };
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[which as u8 + 1; 32]);
        let mut runner = TestRunner::new_with_rng(config, rng);
        runner
            .run(&edits(), |e| run_case(which, &e))
            .unwrap_or_else(|e| panic!("{e}"));
    }
}
