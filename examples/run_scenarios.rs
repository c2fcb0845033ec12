use std::sync::atomic::AtomicBool;
use trackdyn::timedomain::*;
struct Peak {
    rows: usize,
    snaps: usize,
    max_w: f64,
    max_pad: f64,
}
impl Recorder for Peak {
    fn begin(&mut self, _: &RecordLayout) -> trackdyn::Result<()> {
        Ok(())
    }
    fn probe_row(&mut self, r: &ProbeRow<'_>) -> trackdyn::Result<()> {
        self.rows += 1;
        for &w in r.rail_displacement {
            self.max_w = self.max_w.max(w.abs());
        }
        for &p in r.pad_force {
            self.max_pad = self.max_pad.max(p.abs());
        }
        Ok(())
    }
    fn snapshot(&mut self, _: &Snapshot<'_>) -> trackdyn::Result<()> {
        self.snaps += 1;
        Ok(())
    }
    fn finish(&mut self, _: &RunSummary) -> trackdyn::Result<()> {
        Ok(())
    }
}
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    for name in &args {
        let s = trackdyn::scenario::Scenario::from_file(std::path::Path::new(name)).unwrap();
        let spec = s.run.as_ref().unwrap();
        let mut sim = Simulation::new(&s.track, spec).unwrap();
        let layout = sim.layout();
        let mut rec = Peak {
            rows: 0,
            snaps: 0,
            max_w: 0.0,
            max_pad: 0.0,
        };
        let sum = sim
            .run(&mut rec, &mut |_, _| {}, &AtomicBool::new(false))
            .unwrap();
        println!("{name}: {} steps, {:.3} s wall ({:.2} us/step), rows {}/{}, snaps {}/{}, max w {:.3e} m, max pad force {:.3e} N, static w under F at start {:.3e}",
            sum.steps, sum.wall_time, sum.wall_time / sum.steps as f64 * 1e6, rec.rows, layout.expected_rows, rec.snaps, layout.expected_snapshots, sum.max_rail_displacement, rec.max_pad,
            trackdyn::timedomain::simulation::static_deflection(sim.model(), &[(spec.loads[0].position(0.0), 1.0e5)], spec.loads[0].position(0.0)).unwrap());
    }
}
