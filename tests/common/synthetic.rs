//! A synthetic driver of the [`Recorder`] interface, standing in for the time-domain simulator
//! in tests: it calls a recorder exactly as the simulator does (begin, rows, snapshots,
//! finish) with made-up but consistent values from a closed form, so that the test can
//! recompute every value it reads back. It is not a simulation of the track.
//!
//! Field: a decaying oscillation under a Gaussian envelope along the rail,
//! `w(x, t) = A exp(-a t) sin(w0 t) exp(-x^2 / (2 s^2))`, its exact time derivative as the
//! rail velocity, sleepers following at [`SLEEPER_RATIO`] of the rail above them, and
//! spring forces `pad = kp (w_rail - w_sleeper)`, `ballast = kb w_sleeper`.

#![allow(dead_code)]

use std::sync::atomic::{AtomicBool, Ordering};

use trackdyn::timedomain::{ProbeRow, RecordLayout, Recorder, RunSummary, Snapshot};
use trackdyn::{Error, Result};

/// Amplitude [m].
pub const AMPLITUDE: f64 = 1.0e-3;
/// Decay rate [1/s].
pub const DECAY: f64 = 20.0;
/// Angular frequency [rad/s].
pub const OMEGA: f64 = 2.0 * std::f64::consts::PI * 50.0;
/// Envelope width [m].
pub const WIDTH: f64 = 1.5;
/// Sleeper displacement / rail displacement above it [-].
pub const SLEEPER_RATIO: f64 = 0.7;
/// Pad stiffness [N/m].
pub const PAD_STIFFNESS: f64 = 1.5e8;
/// Ballast stiffness [N/m].
pub const BALLAST_STIFFNESS: f64 = 5.0e7;
/// Sleeper spacing [m].
pub const SPACING: f64 = 0.6;
/// The run's warnings (made up; one with non-ASCII text).
pub const WARNINGS: [&str; 2] = [
    "time.step = 0.0001 s: a made-up warning of the synthetic run",
    "a second one, 7.0 % at 7500 Hz, with µ and ü",
];

/// Rail displacement [m].
pub fn rail_displacement(x: f64, t: f64) -> f64 {
    AMPLITUDE * (-DECAY * t).exp() * (OMEGA * t).sin() * (-x * x / (2.0 * WIDTH * WIDTH)).exp()
}

/// Rail velocity [m/s], the exact derivative of [`rail_displacement`].
pub fn rail_velocity(x: f64, t: f64) -> f64 {
    AMPLITUDE
        * (-DECAY * t).exp()
        * (OMEGA * (OMEGA * t).cos() - DECAY * (OMEGA * t).sin())
        * (-x * x / (2.0 * WIDTH * WIDTH)).exp()
}

/// Sleeper displacement [m] of the sleeper at `xs`.
pub fn sleeper_displacement(xs: f64, t: f64) -> f64 {
    SLEEPER_RATIO * rail_displacement(xs, t)
}

/// Pad force [N] of the sleeper at `xs`.
pub fn pad_force(xs: f64, t: f64) -> f64 {
    PAD_STIFFNESS * (rail_displacement(xs, t) - sleeper_displacement(xs, t))
}

/// Ballast force [N] under the sleeper at `xs`.
pub fn ballast_force(xs: f64, t: f64) -> f64 {
    BALLAST_STIFFNESS * sleeper_displacement(xs, t)
}

/// Force [N] of load `j`.
pub fn load_force(j: usize, t: f64) -> f64 {
    (j as f64 + 1.0) * 1.0e4 * (1.0 + 0.1 * (OMEGA * t).sin())
}

/// Position [m] of load `j` (moving at 20 m/s).
pub fn load_position(j: usize, t: f64) -> f64 {
    -3.0 + 2.5 * j as f64 + 20.0 * t
}

/// Position of the sleeper nearest `x` [m].
pub fn nearest_sleeper(x: f64) -> f64 {
    (x / SPACING).round() * SPACING
}

/// What the synthetic run records.
#[derive(Debug, Clone)]
pub struct SyntheticRun {
    /// Number of sleepers (odd).
    pub sleepers: usize,
    /// Rail elements per span.
    pub elements_per_span: usize,
    /// Number of loads.
    pub loads: usize,
    /// Probe positions [m].
    pub probes: Vec<f64>,
    /// Time step [s].
    pub time_step: f64,
    /// Number of steps.
    pub steps: usize,
    /// Record every n-th step.
    pub every: usize,
    /// Snapshot times [s].
    pub snapshot_times: Vec<f64>,
    /// Set the cancel flag (as Ctrl-C would) when this step is reached.
    pub cancel_at_step: Option<usize>,
}

impl Default for SyntheticRun {
    fn default() -> Self {
        SyntheticRun {
            sleepers: 21,
            elements_per_span: 4,
            loads: 2,
            probes: vec![0.0, 0.3, -1.2],
            time_step: 1.0e-4,
            steps: 2 * 1024 + 500,
            every: 1,
            snapshot_times: vec![0.002, 0.0045, 0.01],
            cancel_at_step: None,
        }
    }
}

impl SyntheticRun {
    /// Sleeper positions [m], x = 0 at the middle one.
    pub fn sleeper_x(&self) -> Vec<f64> {
        let half = (self.sleepers / 2) as f64;
        (0..self.sleepers)
            .map(|i| (i as f64 - half) * SPACING)
            .collect()
    }

    /// Rail node positions [m].
    pub fn rail_x(&self) -> Vec<f64> {
        let half = (self.sleepers / 2) as f64;
        let n = (self.sleepers - 1) * self.elements_per_span + 1;
        let h = SPACING / self.elements_per_span as f64;
        (0..n).map(|i| -half * SPACING + i as f64 * h).collect()
    }

    /// Number of probe rows the run writes (initial state, then every `every`-th step).
    pub fn expected_rows(&self) -> usize {
        self.steps / self.every + 1
    }

    /// Time of recorded row `i` [s].
    pub fn row_time(&self, i: usize) -> f64 {
        (i * self.every) as f64 * self.time_step
    }

    /// Step index at which snapshot `k` is taken (first step at or after its time).
    pub fn snapshot_step(&self, k: usize) -> usize {
        (self.snapshot_times[k] / self.time_step - 1e-9).ceil() as usize
    }

    /// The layout handed to `begin`.
    pub fn layout(&self) -> RecordLayout {
        RecordLayout {
            probe_x: self.probes.clone(),
            probe_sleeper_x: self.probes.iter().map(|&x| nearest_sleeper(x)).collect(),
            rail_x: self.rail_x(),
            sleeper_x: self.sleeper_x(),
            rails: 1,
            load_count: self.loads,
            expected_rows: self.expected_rows(),
            expected_snapshots: self.snapshot_times.len(),
            time_step: self.time_step,
            scenario_text: "# synthetic test scenario\n[time]\nstep = 1e-4\n".into(),
            warnings: WARNINGS
                .iter()
                .map(|w| trackdyn::warning::Warning::CoarseTimeStep(w.to_string()))
                .collect(),
            pad: String::new(),
            pad_fit_error: None,
            pad_preload: None,
        }
    }

    /// Drives `recorder` like the simulator's `run` would; returns the summary it gave to
    /// `finish`, or an error if `cancel` was set.
    pub fn run(
        &self,
        recorder: &mut dyn Recorder,
        progress: &mut dyn FnMut(usize, usize),
        cancel: &AtomicBool,
    ) -> Result<RunSummary> {
        let layout = self.layout();
        recorder.begin(&layout)?;
        let p = self.probes.len();
        let (mut force, mut position) = (vec![0.0; self.loads], vec![0.0; self.loads]);
        let (mut w, mut v, mut ws, mut fp, mut fb) = (
            vec![0.0; p],
            vec![0.0; p],
            vec![0.0; p],
            vec![0.0; p],
            vec![0.0; p],
        );
        let mut rail = vec![0.0; layout.rail_x.len()];
        let mut sleepers = vec![0.0; layout.sleeper_x.len()];
        let mut next_snapshot = 0;
        let mut max_w: f64 = 0.0;
        for step in 0..=self.steps {
            if self.cancel_at_step == Some(step) {
                cancel.store(true, Ordering::SeqCst);
            }
            if cancel.load(Ordering::SeqCst) {
                return Err(Error::Output(format!("run cancelled at step {step}")));
            }
            let t = step as f64 * self.time_step;
            if step % self.every == 0 {
                for j in 0..self.loads {
                    force[j] = load_force(j, t);
                    position[j] = load_position(j, t);
                }
                for (i, (&x, &xs)) in layout
                    .probe_x
                    .iter()
                    .zip(&layout.probe_sleeper_x)
                    .enumerate()
                {
                    w[i] = rail_displacement(x, t);
                    v[i] = rail_velocity(x, t);
                    ws[i] = sleeper_displacement(xs, t);
                    fp[i] = pad_force(xs, t);
                    fb[i] = ballast_force(xs, t);
                    max_w = max_w.max(w[i].abs());
                }
                recorder.probe_row(&ProbeRow {
                    time: t,
                    load_force: &force,
                    load_position: &position,
                    rail_displacement: &w,
                    rail_velocity: &v,
                    sleeper_displacement: &ws,
                    sleeper_roll: &[],
                    pad_force: &fp,
                    ballast_force: &fb,
                })?;
            }
            while next_snapshot < self.snapshot_times.len()
                && self.snapshot_step(next_snapshot) == step
            {
                for (r, &x) in rail.iter_mut().zip(&layout.rail_x) {
                    *r = rail_displacement(x, t);
                    max_w = max_w.max(r.abs());
                }
                for (s, &x) in sleepers.iter_mut().zip(&layout.sleeper_x) {
                    *s = sleeper_displacement(x, t);
                }
                recorder.snapshot(&Snapshot {
                    time: t,
                    rail_displacement: &rail,
                    sleeper_displacement: &sleepers,
                    sleeper_roll: &[],
                })?;
                next_snapshot += 1;
            }
            progress(step, self.steps);
        }
        let summary = RunSummary {
            steps: self.steps,
            wall_time: 0.0,
            max_rail_displacement: max_w,
            wheels: Vec::new(),
            warnings: Vec::new(),
        };
        recorder.finish(&summary)?;
        Ok(summary)
    }
}
