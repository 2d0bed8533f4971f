//! Fuzzing of the scenario language: mutated scenarios go through the parser, expression
//! evaluation, compilation and the build that `slidewave check` runs, and none may panic;
//! every refusal is located inside the text and renders. The corpus is the bundled
//! scenarios and the bad inputs reported against the language (deep nesting, an error past
//! column 65,535, a byte-order mark, a non-regular data file, settings out of range, ...).
//!
//! The default suite runs a fixed number of cases; `cargo test --release -p slidewave-dsl
//! --test fuzz -- --ignored` runs `SLIDEWAVE_FUZZ_CASES` of them (default 200,000), from
//! the seed `SLIDEWAVE_FUZZ_SEED` when given. Each prints its cases per second.

use slidewave_core::{Scene, build};
use slidewave_dsl::{CompileOptions, compile};
use std::path::PathBuf;
use std::time::Instant;

/// xorshift64: a deterministic generator, so that a failing case can be found again.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate(src: &str, donors: &[String], rng: &mut Rng) -> String {
    let mut s: Vec<char> = src.chars().collect();
    for _ in 0..1 + rng.below(3) {
        let n = s.len();
        match rng.below(9) {
            0 if n > 0 => {
                let i = rng.below(n);
                s.remove(i);
            }
            1 if n > 0 => {
                let i = rng.below(n);
                let c = s[i];
                s.insert(i, c);
            }
            2 => {
                // delete or duplicate a line
                let text: String = s.iter().collect();
                let mut lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let i = rng.below(lines.len());
                    if rng.below(2) == 0 {
                        lines.remove(i);
                    } else {
                        let l = lines[i];
                        lines.insert(i, l);
                    }
                }
                s = lines.join("\n").chars().collect();
            }
            3 => {
                // replace a number with an extreme one
                let text: String = s.iter().collect();
                let starts: Vec<usize> = text
                    .char_indices()
                    .filter(|(_, c)| c.is_ascii_digit())
                    .map(|(i, _)| i)
                    .collect();
                if !starts.is_empty() {
                    let at = starts[rng.below(starts.len())];
                    let end = text[at..]
                        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                        .map_or(text.len(), |e| at + e);
                    let repl = [
                        "1e308",
                        "-1",
                        "0",
                        "NaN",
                        "1e-300",
                        "99999999999",
                        "-0",
                        "1e400",
                        "0.0000001",
                    ][rng.below(9)];
                    s = format!("{}{}{}", &text[..at], repl, &text[end..])
                        .chars()
                        .collect();
                }
            }
            4 => {
                let i = rng.below(n + 1);
                let junk = [
                    '(', ')', '{', '}', ',', '"', '=', '#', '\n', '\u{0}', 'é', '-', '^', '/',
                ][rng.below(14)];
                s.insert(i, junk);
            }
            5 if n > 0 => {
                // truncate
                let i = rng.below(n);
                s.truncate(i);
            }
            6 => {
                // a line of another scenario, at a random line
                let donor = &donors[rng.below(donors.len())];
                let lines: Vec<&str> = donor.lines().collect();
                if !lines.is_empty() {
                    let line = lines[rng.below(lines.len())];
                    let text: String = s.iter().collect();
                    let mut own: Vec<&str> = text.lines().collect();
                    let at = rng.below(own.len() + 1);
                    own.insert(at, line);
                    s = own.join("\n").chars().collect();
                }
            }
            7 => {
                // a keyword or unit in place of a word
                let text: String = s.iter().collect();
                let words: Vec<(usize, usize)> = text
                    .char_indices()
                    .filter(|&(i, c)| {
                        c.is_ascii_alphabetic()
                            && (i == 0 || !text.as_bytes()[i - 1].is_ascii_alphanumeric())
                    })
                    .map(|(i, _)| {
                        let end = text[i..]
                            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                            .map_or(text.len(), |e| i + e);
                        (i, end)
                    })
                    .collect();
                if !words.is_empty() {
                    let (a, b) = words[rng.below(words.len())];
                    let repl = [
                        "domain",
                        "walls",
                        "region",
                        "slide",
                        "set",
                        "let",
                        "gauge",
                        "m",
                        "kg/m3",
                        "deg",
                        "top",
                        "reach",
                        "box",
                        "polyline",
                        "water",
                        "abs",
                        "sqrt",
                        "dimension",
                        "3",
                        "2",
                    ][rng.below(20)];
                    s = format!("{}{}{}", &text[..a], repl, &text[b..])
                        .chars()
                        .collect();
                }
            }
            _ => {}
        }
    }
    s.into_iter().collect()
}

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
}

/// The bundled scenarios, then the reported bad inputs.
fn corpus() -> Vec<String> {
    let mut out = Vec::new();
    let mut paths: Vec<PathBuf> = std::fs::read_dir(scenarios_dir())
        .expect("scenarios/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("sw"))
        .collect();
    paths.sort();
    for p in paths {
        out.push(std::fs::read_to_string(&p).expect("read"));
    }
    assert!(!out.is_empty());
    let base = "scenario \"t\"\ndimension 2\nspacing 0.05 m\nduration 0.1 s\ndomain (0, 0) (2, 1) walls left right bottom\nmaterial water { newtonian density 1000 kg/m3 viscosity 1.0e-3 Pa.s }\n";
    let water = "region water box (0, 0) (0.5, 0.5)\n";
    let long_line = {
        let pts: String = (0..6000)
            .map(|i| format!(" ({}, {})", i as f64 * 1e-4, 0.1))
            .collect();
        format!("{base}{water}bathymetry polyline{pts} (2, 0.1 s)\n")
    };
    out.extend([
        format!("{base}let a = {}1 m\n{water}", "-".repeat(15_000)),
        format!("{base}let a = {}1 m{}\n{water}", "abs(".repeat(5_000), ")".repeat(5_000)),
        long_line,
        format!("{base}{water}bathymetry from \"/dev/zero\"\n"),
        format!("\u{feff}{base}{water}"),
        format!("{base}{water}").replace("spacing 0.05 m", "spacing 002 m"),
        format!("{base}{water}set cfl 100\n"),
        format!("{base}{water}gauge pressure at (1, -0.5)\n"),
        "scenario \"t\"\ndimension 3\nspacing 0.05 m\nduration 0.1 s\ndomain (0, 0, 0) (1, 1, 1) walls left right front back\nregion water box (0, 0, 0) (0.5, 0.5, 0.5)\n".to_string(),
        format!("{base}{water}set wall_height 0.2 m\n"),
    ]);
    out
}

/// What a run of cases met.
#[derive(Debug, Default)]
struct Tally {
    cases: usize,
    refused: usize,
    compiled: usize,
    built: usize,
    build_refused: usize,
}

/// The build `check` runs, in the scene's dimension.
fn check(scene: &Scene) -> bool {
    match scene.dimension {
        2 => build::<f64, 2>(scene).is_ok(),
        _ => build::<f64, 3>(scene).is_ok(),
    }
}

/// Runs `cases` mutated inputs from `seed`, and the corpus itself first.
fn run(cases: usize, seed: u64) -> Tally {
    let sources = corpus();
    // Builds of more particles than this are refused before any allocation, which keeps
    // a case fast; the scenes under it (the 2D ones at their own spacing) are built.
    let opts = CompileOptions {
        base_dir: scenarios_dir(),
        max_particles: 40_000,
        ..CompileOptions::default()
    };
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    for round in 0..sources.len() + cases {
        let src = if round < sources.len() {
            sources[round].clone()
        } else {
            mutate(&sources[round % sources.len()], &sources, &mut rng)
        };
        let result = std::panic::catch_unwind(|| match compile(&src, &opts) {
            Ok(s) => Ok(check(&s.scene)),
            Err(e) => {
                // The error must render, whatever its column.
                let text = e.render("fuzz.sw", &src, false);
                Err((e, text.len()))
            }
        });
        match result {
            Err(_) => panic!("panic on case {round} (seed {seed:#x}):\n{src}"),
            Ok(Err((e, rendered))) => {
                tally.refused += 1;
                let lines = src.split('\n').count().max(1);
                assert!(
                    e.line >= 1 && e.line <= lines + 1,
                    "line {} of {lines}: {e}",
                    e.line
                );
                assert!(
                    e.column >= 1 && e.span.start <= src.len() && e.span.end <= src.len(),
                    "{e}"
                );
                assert!(!e.message.is_empty() && rendered > 0);
            }
            Ok(Ok(built)) => {
                tally.compiled += 1;
                if built {
                    tally.built += 1;
                } else {
                    tally.build_refused += 1;
                }
            }
        }
        tally.cases += 1;
    }
    tally
}

fn report(t: &Tally, started: Instant) {
    let s = started.elapsed().as_secs_f64();
    eprintln!(
        "fuzz: {} cases in {s:.1} s ({:.0} cases/s): {} refused with a located error, {} compiled ({} built, {} refused by the build)",
        t.cases,
        t.cases as f64 / s,
        t.refused,
        t.compiled,
        t.built,
        t.build_refused
    );
}

#[test]
fn mutated_scenarios_never_panic() {
    let started = Instant::now();
    let t = run(4000, 0x5eed_1234_abcd_9876);
    report(&t, started);
    assert_eq!(t.cases, 4000 + corpus().len());
    // Most mutations are refused, and a fair share still compiles and builds: both paths ran.
    assert!(t.refused > 1000, "{t:?}");
    assert!(t.built > 200, "{t:?}");
}

#[test]
#[ignore = "long fuzzing run: SLIDEWAVE_FUZZ_CASES cases (default 200,000)"]
fn mutated_scenarios_never_panic_long() {
    let cases = std::env::var("SLIDEWAVE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200_000);
    let seed = std::env::var("SLIDEWAVE_FUZZ_SEED")
        .ok()
        .and_then(|v| u64::from_str_radix(v.trim_start_matches("0x"), 16).ok())
        .unwrap_or(0x0dd_ba11_cafe_f00d);
    let started = Instant::now();
    let t = run(cases, seed);
    report(&t, started);
}
