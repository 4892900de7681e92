//! Random accuracy sweep (development aid): `cargo run --release --example sweep -- [trials]`.
use naff::{Complex64, Naff, Series};
use std::f64::consts::TAU;

fn main() {
    let trials: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let mut seed = 0x1234_5678u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst = (0.0f64, 0.0f64);
    for trial in 0..trials {
        let len = [4096usize, 16384, 65536][trial % 3];
        let real = trial % 2 == 1;
        let base: Vec<f64> = (0..3).map(|_| 0.002 + 0.15 * rnd()).collect();
        let mut lines: Vec<(f64, f64, f64)> = Vec::new();
        while lines.len() < 30 {
            let k: Vec<i32> = (0..3).map(|_| (rnd() * 7.0) as i32 - 3).collect();
            let order: i32 = k.iter().map(|x| x.abs()).sum();
            if order == 0 || order > 4 {
                continue;
            }
            let mut f: f64 = k.iter().zip(&base).map(|(k, b)| *k as f64 * b).sum();
            if real {
                f = f.abs();
            }
            if f.abs() >= 0.5 || lines.iter().any(|l| (l.0 - f).abs() < 1.2 / len as f64) {
                continue;
            }
            lines.push((f, 0.5f64.powi(order) * (0.5 + rnd()), TAU * rnd()));
        }
        let series = if real {
            Series::real(
                (0..len)
                    .map(|n| {
                        lines
                            .iter()
                            .map(|l| l.1 * (TAU * l.0 * n as f64 + l.2).cos())
                            .sum()
                    })
                    .collect(),
                1.0,
                0.0,
            )
        } else {
            Series::complex(
                (0..len)
                    .map(|n| {
                        lines
                            .iter()
                            .map(|l| Complex64::from_polar(l.1, TAU * l.0 * n as f64 + l.2))
                            .sum()
                    })
                    .collect(),
                1.0,
                0.0,
            )
        }
        .unwrap();
        let d = Naff::builder()
            .max_terms(30)
            .build(len)
            .unwrap()
            .decompose(&series)
            .unwrap();
        let (mut df, mut da) = (0.0f64, 0.0f64);
        for l in &lines {
            let t = d
                .terms
                .iter()
                .min_by(|a, b| {
                    (a.frequency_cycles() - l.0)
                        .abs()
                        .total_cmp(&(b.frequency_cycles() - l.0).abs())
                })
                .unwrap();
            df = df.max((t.frequency_cycles() - l.0).abs());
            da = da.max((t.amplitude - l.1).abs() / l.1);
        }
        worst = (worst.0.max(df), worst.1.max(da));
        if df > 1e-10 && std::env::var("SWEEP_DEBUG").is_ok() {
            let mut ls = lines.clone();
            ls.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut ts: Vec<_> = d
                .terms
                .iter()
                .map(|t| (t.frequency_cycles(), t.amplitude))
                .collect();
            ts.sort_by(|a, b| a.0.total_cmp(&b.0));
            for l in &ls {
                println!(
                    "  line {:.8} bins={:.2} amp {:.4}",
                    l.0,
                    l.0 * len as f64,
                    l.1
                );
            }
            for t in &ts {
                println!(
                    "  term {:.8} bins={:.2} amp {:.4}",
                    t.0,
                    t.0 * len as f64,
                    t.1
                );
            }
        }
        println!(
            "trial {trial} N={len} {} terms={} df={df:.2e} da={da:.2e} passes={} stop={:?}",
            if real { "real" } else { "cplx" },
            d.terms.len(),
            d.refinement.iterations,
            d.stop_reason
        );
    }
    println!("worst df={:.2e} da={:.2e}", worst.0, worst.1);
}
