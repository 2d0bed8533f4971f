//! The translational slide law of Watts (1998) and Grilli & Watts (2005), s(t) = s0 ln cosh(t / t0), with
//! Enet & Grilli's (2007) published u_t = 1.70 m/s and a0 = 1.12 m/s2, against the measured
//! slide displacement of their experiments (`enet_grilli_2007_*.dat` in the reference-data folder, columns 6
//! and 7, two records each, valid to t = 2.0 s).
//!
//! Measured gaps: up to t = 1.0 s the law is within 6.3 / 9.1 mm (d120, the two records) and
//! 10.9 / 19.3 mm (d189); from 0.5 s to 2.0 s within 6.5% / 5.2% and 3.8% / 6.9% of the record
//! (the lab slide keeps accelerating slightly longer than the law: 1.89 m against 1.79 m at
//! 2.0 s for d120). The bounds below are these figures rounded up: 20 mm to 1 s, 7% to 2 s.

use slidewave_core::motion::SlideLaw;

const LAW: SlideLaw = SlideLaw {
    a0: 1.12,
    u_t: 1.70,
};

fn records(name: &str) -> Option<Vec<[f64; 3]>> {
    let path = slidewave_tests::reference_data(name)?;
    let text = std::fs::read_to_string(&path).expect("readable record");
    let rows = text
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            (v.len() == 7 && v[0] <= 2.0 + 1e-9).then(|| [v[0], v[5], v[6]])
        })
        .collect();
    Some(rows)
}

fn check(name: &str) {
    let Some(rows) = records(name) else {
        return;
    };
    assert_eq!(rows.len(), 1001, "{name}: t = 0 to 2 s every 2 ms");
    for col in 1..=2 {
        let early = rows
            .iter()
            .filter(|r| r[0] <= 1.0)
            .map(|r| (r[col] - LAW.displacement(r[0])).abs())
            .fold(0.0, f64::max);
        let late = rows
            .iter()
            .filter(|r| r[0] >= 0.5)
            .map(|r| (r[col] - LAW.displacement(r[0])).abs() / r[col])
            .fold(0.0, f64::max);
        eprintln!(
            "{name} record {col}: largest gap to 1 s {:.1} mm, largest relative gap 0.5-2 s {:.2}%",
            1e3 * early,
            100.0 * late
        );
        assert!(early <= 0.020, "{name} record {col}: {early} m");
        assert!(late <= 0.07, "{name} record {col}: {late}");
    }
}

#[test]
fn slide_law_matches_enet_grilli_d120() {
    check("enet_grilli_2007_d120mm__nhwave.dat");
}

#[test]
fn slide_law_matches_enet_grilli_d189() {
    check("enet_grilli_2007_d189mm__nhwave.dat");
}
