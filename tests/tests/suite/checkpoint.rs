//! Checkpoints in the core: a simulation written to a checkpoint at a step boundary and
//! restored into a fresh build of its scene steps on bitwise identical to the original, and
//! a checkpoint whose content was changed (then sealed with a fitting checksum, so that only
//! the decoder stands between it and the solver) is refused or restored, never a panic.
//! The command line's kill-and-resume tests are in `cli/tests/resume.rs`.

use slidewave_core::checkpoint::{self, RunPosition, fingerprint};
use slidewave_core::{Real, Scene, Simulation, build};
use slidewave_tests::{assert_bitwise_equal, load_scenario};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("slidewave-ckpt-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp dir");
    d
}

fn steps<T: Real, const D: usize>(sim: &mut Simulation<T, D>, n: usize) {
    for _ in 0..n {
        sim.step(f64::INFINITY).expect("healthy");
    }
}

fn round_trip<T: Real, const D: usize>(scene: &Scene, name: &str) {
    let dir = tmp(&format!("{name}-{}", T::NAME));
    let mut a = build::<T, D>(scene).expect("builds");
    steps(&mut a, 60);
    let position = RunPosition {
        until: 1.0,
        snapshot_times: vec![0.0, 0.5],
        gauges_bytes: Some(1234),
        ..RunPosition::default()
    };
    let bytes = checkpoint::write(&dir, &a, fingerprint(scene), "{}", &position).expect("write");
    let loaded = checkpoint::read(&dir.join(checkpoint::FILE)).expect("reads");
    assert_eq!(loaded.header.steps, 60);
    let mut b = build::<T, D>(scene).expect("builds");
    assert_eq!(
        loaded
            .restore(&mut b, fingerprint(scene))
            .expect("restores"),
        position
    );
    assert_bitwise_equal(&a, &b);
    // The load record of the steps since the last gauge sample (here all 60) travels too.
    assert_eq!(a.bodies[0].loads, b.bodies[0].loads);
    assert!(a.bodies[0].loads.time > 0.0);
    steps(&mut a, 60);
    steps(&mut b, 60);
    assert_bitwise_equal(&a, &b);
    assert_eq!(a.bodies[0].state.centre, b.bodies[0].state.centre);
    assert_eq!(a.dt_stats.sum.to_bits(), b.dt_stats.sum.to_bits());
    println!(
        "{name} {}: {} fluid + {} wall particles, checkpoint {bytes} bytes",
        T::NAME,
        a.fluid.len(),
        a.walls.len()
    );

    // Another scene (one setting changed) is refused.
    let mut other = scene.clone();
    other.duration += 1.0;
    let mut c = build::<T, D>(scene).expect("builds");
    let err = loaded.restore(&mut c, fingerprint(&other)).unwrap_err();
    assert!(err.to_string().contains("another scene"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_restored_simulation_steps_on_bitwise_identical() {
    // A sliding block (its motion's memory) in 2D, Bingham sand with implicit viscosity in 2D.
    let heinrich = load_scenario("heinrich-1992-block.sw", Some(0.05));
    round_trip::<f64, 2>(&heinrich, "heinrich");
    round_trip::<f32, 2>(&heinrich, "heinrich");
    let mut sand = load_scenario("rzadkiewicz-1997-sand.sw", Some(0.05));
    sand.bodies = heinrich.bodies.clone();
    sand.bodies[0].motion = slidewave_core::scene::BodyMotion::Free;
    round_trip::<f64, 2>(&sand, "sand");
}

/// Seals `payload` as a checkpoint file (the layout of `checkpoint`'s module doc).
fn seal(payload: &[u8]) -> Vec<u8> {
    let mut out = b"SWCKPT\r\n".to_vec();
    out.extend_from_slice(&checkpoint::FORMAT.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    out
}

#[test]
fn changed_content_with_a_fitting_checksum_never_panics() {
    let scene = load_scenario("heinrich-1992-block.sw", Some(0.1));
    let dir = tmp("mutants");
    let mut sim = build::<f64, 2>(&scene).expect("builds");
    steps(&mut sim, 5);
    checkpoint::write(
        &dir,
        &sim,
        fingerprint(&scene),
        "{}",
        &RunPosition::default(),
    )
    .expect("write");
    let path = dir.join(checkpoint::FILE);
    let good = std::fs::read(&path).expect("read");
    let payload = &good[20..good.len() - 4];
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        // xorshift64: a fixed sequence, so a failure replays.
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let (mut refused, mut restored, mut cut_refused) = (0, 0, 0);
    for case in 0..300 {
        let mut p = payload.to_vec();
        let at = (next() as usize) % p.len();
        match case % 3 {
            0 => p[at] = next() as u8,
            1 => p.truncate(at),
            _ => {
                // Eight bytes: a count or a length somewhere becomes anything.
                for (k, b) in next().to_le_bytes().iter().enumerate() {
                    if let Some(x) = p.get_mut(at + k) {
                        *x = *b;
                    }
                }
            }
        }
        std::fs::write(&path, seal(&p)).expect("write");
        let mut fresh = build::<f64, 2>(&scene).expect("builds");
        match checkpoint::read(&path).and_then(|l| l.restore(&mut fresh, fingerprint(&scene))) {
            Ok(_) => restored += 1,
            Err(e) => {
                assert!(!e.to_string().is_empty());
                refused += 1;
                cut_refused += usize::from(case % 3 == 1);
            }
        }
    }
    println!("300 changed checkpoints: {refused} refused, {restored} restored (a changed value)");
    assert_eq!(cut_refused, 100, "every shortened one is refused");
    let _ = std::fs::remove_dir_all(&dir);
}
