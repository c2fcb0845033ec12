//! Moving-load steady state (issue 9): a 2,001-point history at one speed (target < 50 ms)
//! and a 160-speed critical-speed scan (target < 2 s on both cores), Table 1 Timoshenko track.
//! Run: `cargo bench --bench moving` (record `uptime` beside the figures).

use criterion::{criterion_group, criterion_main, Criterion};
use trackdyn::floquet::moving::{speed_grid, MovingLoad, MovingSolver, Quadrature};
use trackdyn::track::Track;

fn history(c: &mut Criterion) {
    let solver = MovingSolver::new(&Track::paper_table1_timoshenko()).unwrap();
    let load = MovingLoad::constant(8.0e4, 80.0);
    let q = Quadrature::history(true);
    c.bench_function("moving_history_2001_points_80_m_s_timoshenko", |b| {
        b.iter(|| {
            let h = solver.history(&load, 0.0, -12.0, 0.012, 2001, &q).unwrap();
            assert_eq!(h.rail.len(), 2001);
            h
        })
    });
}

fn scan(c: &mut Criterion) {
    let solver = MovingSolver::new(&Track::paper_table1_timoshenko()).unwrap();
    let speeds = speed_grid(5.0, 800.0, 5.0).unwrap();
    assert_eq!(speeds.len(), 160);
    let q = Quadrature::under_load(true);
    let mut group = c.benchmark_group("moving_scan");
    group.sample_size(10);
    group.bench_function("critical_speed_160_speeds_timoshenko", |b| {
        b.iter(|| solver.critical_speed(1.0, &speeds, &q).unwrap())
    });
    group.finish();
}

criterion_group!(benches, history, scan);
criterion_main!(benches);
