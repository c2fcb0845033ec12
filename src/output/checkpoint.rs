//! Checkpoints of a run (`trackdyn run --checkpoint-every N`, `--resume`): the whole state of
//! the run ([`RunState`]) written beside the result file every `N` steps, so that a run that was
//! killed continues from its last checkpoint and gives a result file identical to an
//! uninterrupted run's in every dataset.
//!
//! Two files stand beside the result file `NAME`:
//! - `NAME.rows`, the row log: every probe row, vehicle row and snapshot handed to the result
//!   file's recorder, appended as it is recorded (a tag byte, the time, then each slice as its
//!   length (`u32`) and its values, little endian, bit for bit). It is only ever appended to,
//!   so whatever a kill leaves, its first bytes are intact.
//! - `NAME.checkpoint`, written atomically (temporary file, `fsync`, rename) after the row log
//!   has been flushed and synced: a header identifying the run (the binary's version, a hash of
//!   the scenario's text, the model's and the record's sizes: [`Identity`]), the checkpoint
//!   interval, the length of the row log at this step, the temporary result file being
//!   written, the [`RunState`], and an FNV-1a checksum of all of it.
//!
//! The temporary HDF5 file of a killed run may be in any state, so a resume never reopens it:
//! it removes it, creates a new one, replays the first `length` bytes of the row log into it
//! (the same calls, in the same order, as the interrupted run made) and truncates the log
//! there, then the simulation continues from the state. Every dataset is then the same as an
//! uninterrupted run's; of the root attributes only `wall_time` differs (the stepping's wall
//! time, summed over the sessions). When the run finishes both files are removed; a run
//! stopped by an error or Ctrl-C leaves them (it can be resumed from its last checkpoint).

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::timedomain::envelope::Envelopes;
use crate::timedomain::state::{
    BranchState, ContactState, EnvelopeState, FamilyBranchState, IntegratorState, RecordPosition,
    RunState, WheelState,
};
use crate::timedomain::{
    ProbeRow, RecordLayout, Recorder, RunSummary, Simulation, Snapshot, VehicleLayout, VehicleRow,
};

/// First bytes of a checkpoint file (with the format's version).
const MAGIC: &[u8] = b"trackdyn checkpoint 2\n";
/// Tags of the row log's records.
const PROBE_ROW: u8 = 1;
const VEHICLE_ROW: u8 = 2;
const SNAPSHOT: u8 = 3;

/// The checkpoint file of the result file `result`: `NAME.checkpoint` beside it.
pub fn checkpoint_path(result: &Path) -> PathBuf {
    with_suffix(result, ".checkpoint")
}

/// The row log of the result file `result`: `NAME.rows` beside it.
pub fn rows_path(result: &Path) -> PathBuf {
    with_suffix(result, ".rows")
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(suffix);
    path.with_file_name(name)
}

fn io(context: String) -> impl FnOnce(std::io::Error) -> Error {
    move |source| Error::Io { context, source }
}

/// FNV-1a, 64 bits (Fowler, Noll, Vo): the hash of the scenario text and the checksum of a
/// checkpoint file.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// What identifies a run to its checkpoint: `(name, value)` pairs compared one by one on
/// `--resume`, so that a refusal names what differs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Identity(pub Vec<(String, String)>);

impl Identity {
    /// The identity of `simulation`'s run: the binary's version, the FNV-1a hash of its
    /// scenario text, its DOFs, steps, time step [s], rails, probes, loads, contacts, rows and
    /// snapshots.
    pub fn of(simulation: &Simulation) -> Identity {
        let layout = simulation.layout();
        let spec = simulation.spec();
        let contacts = simulation.interaction().map_or(0, |i| i.contact_count());
        let pairs = [
            ("trackdyn version", env!("CARGO_PKG_VERSION").to_string()),
            (
                "scenario text (FNV-1a hash)",
                format!("{:016x}", fnv1a(layout.scenario_text.as_bytes())),
            ),
            ("model DOFs", simulation.model().dof_count().to_string()),
            ("time steps", spec.step_count().to_string()),
            ("time step [s]", format!("{:e}", layout.time_step)),
            ("rails", layout.rails.to_string()),
            ("probes", layout.probe_x.len().to_string()),
            ("loads", layout.load_count.to_string()),
            ("contacts", contacts.to_string()),
            ("probe rows", layout.expected_rows.to_string()),
            ("snapshots", layout.expected_snapshots.to_string()),
        ];
        Identity(pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
    }

    /// `Ok` when `saved` (a checkpoint's) is this identity; else an input error naming the
    /// checkpoint file and every entry that differs.
    fn check(&self, saved: &Identity, file: &Path) -> Result<()> {
        let mut differ = Vec::new();
        for (key, value) in &self.0 {
            match saved.0.iter().find(|(k, _)| k == key) {
                Some((_, v)) if v == value => {}
                Some((_, v)) => differ.push(format!("{key}: checkpoint {v}, this run {value}")),
                None => differ.push(format!("{key}: not in the checkpoint, this run {value}")),
            }
        }
        if differ.is_empty() {
            return Ok(());
        }
        Err(Error::invalid(
            "--resume",
            file.display(),
            &format!(
                "the checkpoint is of another run, it cannot be resumed with this scenario ({}); \
                 run without --resume to start over",
                differ.join("; ")
            ),
        ))
    }
}

/// What `trackdyn run` asks of the checkpoints of one run.
#[derive(Debug, Clone)]
pub struct CheckpointPlan {
    /// The result file [path]; the checkpoint and the row log stand beside it.
    pub result: PathBuf,
    /// The run's identity.
    pub identity: Identity,
    /// Checkpoint every this many steps (>= 1).
    pub every: usize,
    /// The checkpoint resumed from, `None` for a fresh run.
    pub resume: Option<Resume>,
}

/// A checkpoint read back for `--resume` ([`read_checkpoint`]).
#[derive(Debug, Clone)]
pub struct Resume {
    /// The state of the run at the checkpoint.
    pub state: RunState,
    /// The checkpoint interval of the interrupted run [steps].
    pub every: usize,
    /// Bytes of the row log written up to the checkpoint.
    pub log_length: u64,
    /// The temporary result file the interrupted run was writing (removed on resume).
    pub temporary: PathBuf,
}

/// Reads the checkpoint of the result file `result` for `--resume` and checks it against the
/// run's `identity`. Input errors (exit code 2): no checkpoint, one of another run, a damaged
/// one.
pub fn read_checkpoint(result: &Path, identity: &Identity) -> Result<Resume> {
    let file = checkpoint_path(result);
    let bytes = match std::fs::read(&file) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(Error::invalid(
                "--resume",
                file.display(),
                &format!(
                    "no checkpoint of {} to resume from: start the run with \
                     --checkpoint-every N (steps)",
                    result.display()
                ),
            ))
        }
        Err(source) => {
            return Err(Error::Io {
                context: format!("cannot read {}", file.display()),
                source,
            })
        }
    };
    let damaged = |what: &str| {
        Error::invalid(
            "--resume",
            file.display(),
            &format!("not a readable trackdyn checkpoint ({what}); run without --resume"),
        )
    };
    if bytes.starts_with(b"trackdyn checkpoint ") && !bytes.starts_with(MAGIC) {
        return Err(damaged(
            "written in another checkpoint format, by another version of trackdyn",
        ));
    }
    if bytes.len() < MAGIC.len() + 8 || !bytes.starts_with(MAGIC) {
        return Err(damaged("no checkpoint header"));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    let sum = u64::from_le_bytes(sum.try_into().map_err(|_| damaged("no checksum"))?);
    if fnv1a(body) != sum {
        return Err(damaged("checksum mismatch"));
    }
    let mut r = Decoder {
        bytes: &body[MAGIC.len()..],
    };
    let decoded = (|| -> Option<(Identity, Resume)> {
        let n = r.usize()?;
        let mut pairs = Vec::with_capacity(n.min(64));
        for _ in 0..n {
            pairs.push((r.string()?, r.string()?));
        }
        let every = r.usize()?;
        let log_length = r.u64()?;
        let temporary = PathBuf::from(r.string()?);
        let state = r.run_state()?;
        r.bytes.is_empty().then_some(())?;
        Some((
            Identity(pairs),
            Resume {
                state,
                every,
                log_length,
                temporary,
            },
        ))
    })()
    .ok_or_else(|| damaged("truncated or malformed"))?;
    identity.check(&decoded.0, &file)?;
    Ok(decoded.1)
}

/// A recorder that hands everything on to `inner` (the result file's) and keeps the
/// checkpoints of the run (module docs): it logs every row, writes a checkpoint on
/// [`Recorder::checkpoint`], on resume replays the log into `inner` before the first new row,
/// and removes the checkpoint and the log when the run has finished.
pub struct CheckpointRecorder<'r> {
    inner: &'r mut dyn Recorder,
    identity: Identity,
    every: usize,
    checkpoint: PathBuf,
    rows: PathBuf,
    log: BufWriter<File>,
    /// Bytes appended to the row log so far.
    log_length: u64,
    /// The result file's temporary file (recorded in the checkpoint).
    temporary: PathBuf,
    /// Bytes of the row log still to replay into `inner` (resume), once `begin` has been seen.
    replay: Option<u64>,
    began: bool,
    encoded: Vec<u8>,
}

impl<'r> CheckpointRecorder<'r> {
    /// Wraps `inner`, which writes the temporary file `temporary` of `plan.result`. A fresh
    /// run starts an empty row log (and removes an older checkpoint); a resumed one removes the
    /// interrupted run's temporary file and truncates the log to the checkpoint's length.
    pub fn new(
        inner: &'r mut dyn Recorder,
        plan: &CheckpointPlan,
        temporary: &Path,
    ) -> Result<Self> {
        let checkpoint = checkpoint_path(&plan.result);
        let rows = rows_path(&plan.result);
        let (file, log_length, replay) = match &plan.resume {
            None => {
                // The older checkpoint goes first: it must never count rows of a log that
                // has been emptied.
                match std::fs::remove_file(&checkpoint) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(source) => {
                        return Err(Error::Io {
                            context: format!("cannot remove {}", checkpoint.display()),
                            source,
                        })
                    }
                }
                let file = File::create(&rows)
                    .map_err(io(format!("cannot create the row log {}", rows.display())))?;
                (file, 0, None)
            }
            Some(resume) => {
                if resume.temporary != temporary {
                    let _ = std::fs::remove_file(&resume.temporary);
                }
                let file = std::fs::OpenOptions::new()
                    .read(true)
                    .write(true)
                    .open(&rows)
                    .map_err(io(format!("cannot open the row log {}", rows.display())))?;
                let length = file
                    .metadata()
                    .map_err(io(format!("cannot read {}", rows.display())))?
                    .len();
                if length < resume.log_length {
                    return Err(Error::invalid(
                        "--resume",
                        rows.display(),
                        &format!(
                            "the row log holds {length} bytes, the checkpoint needs {}: run \
                             without --resume to start over",
                            resume.log_length
                        ),
                    ));
                }
                file.set_len(resume.log_length)
                    .map_err(io(format!("cannot truncate {}", rows.display())))?;
                let mut file = file;
                std::io::Seek::seek(&mut file, std::io::SeekFrom::End(0))
                    .map_err(io(format!("cannot seek {}", rows.display())))?;
                (file, resume.log_length, Some(resume.log_length))
            }
        };
        Ok(CheckpointRecorder {
            inner,
            identity: plan.identity.clone(),
            every: plan.every,
            checkpoint,
            rows,
            log: BufWriter::with_capacity(1 << 16, file),
            log_length,
            temporary: temporary.to_path_buf(),
            replay,
            began: false,
            encoded: Vec::new(),
        })
    }

    /// Replays the first bytes of the row log into the inner recorder (once, on resume).
    fn replay(&mut self) -> Result<()> {
        let Some(length) = self.replay.take() else {
            return Ok(());
        };
        if !self.began {
            return Err(Error::Output(
                "a resumed run must begin its recorder before its first row".into(),
            ));
        }
        let file = File::open(&self.rows).map_err(io(format!(
            "cannot read the row log {}",
            self.rows.display()
        )))?;
        let mut reader = BufReader::new(file.take(length));
        let damaged = |what: &str| {
            Error::Output(format!(
                "the row log {} is damaged ({what}): run without --resume to start over",
                self.rows.display()
            ))
        };
        let mut slices: Vec<Vec<f64>> = vec![Vec::new(); 9];
        let mut flags: Vec<Vec<u8>> = vec![Vec::new(); 2];
        loop {
            let mut tag = [0u8; 1];
            match reader.read(&mut tag) {
                Ok(0) => break,
                Ok(_) => {}
                Err(source) => {
                    return Err(Error::Io {
                        context: format!("cannot read {}", self.rows.display()),
                        source,
                    })
                }
            }
            let time = read_f64(&mut reader).ok_or_else(|| damaged("truncated record"))?;
            let (floats, bytes) = match tag[0] {
                PROBE_ROW => (8, 0),
                VEHICLE_ROW => (9, 2),
                SNAPSHOT => (3, 0),
                _ => return Err(damaged("unknown record")),
            };
            for s in slices.iter_mut().take(floats) {
                read_f64_slice(&mut reader, s).ok_or_else(|| damaged("truncated record"))?;
            }
            for s in flags.iter_mut().take(bytes) {
                read_u8_slice(&mut reader, s).ok_or_else(|| damaged("truncated record"))?;
            }
            let s = &slices;
            match tag[0] {
                PROBE_ROW => self.inner.probe_row(&ProbeRow {
                    time,
                    load_force: &s[0],
                    load_position: &s[1],
                    rail_displacement: &s[2],
                    rail_velocity: &s[3],
                    sleeper_displacement: &s[4],
                    sleeper_roll: &s[5],
                    pad_force: &s[6],
                    ballast_force: &s[7],
                })?,
                VEHICLE_ROW => self.inner.vehicle_row(&VehicleRow {
                    time,
                    position: &s[0],
                    contact_force: &s[1],
                    compression: &s[2],
                    wheel_displacement: &s[3],
                    rail_displacement: &s[4],
                    irregularity: &s[5],
                    vehicle_displacement: &s[6],
                    support_force: &s[7],
                    support_compression: &s[8],
                    in_contact: &flags[0],
                    support_in_contact: &flags[1],
                })?,
                _ => self.inner.snapshot(&Snapshot {
                    time,
                    rail_displacement: &s[0],
                    sleeper_displacement: &s[1],
                    sleeper_roll: &s[2],
                })?,
            }
        }
        Ok(())
    }

    fn write(&mut self, bytes: &[u8]) -> Result<()> {
        self.log.write_all(bytes).map_err(io(format!(
            "cannot write the row log {}",
            self.rows.display()
        )))?;
        self.log_length += bytes.len() as u64;
        Ok(())
    }

    fn write_f64s(&mut self, values: &[f64]) -> Result<()> {
        self.write(&(values.len() as u32).to_le_bytes())?;
        for v in values {
            self.write(&v.to_le_bytes())?;
        }
        Ok(())
    }

    fn write_u8s(&mut self, values: &[u8]) -> Result<()> {
        self.write(&(values.len() as u32).to_le_bytes())?;
        self.write(values)
    }

    /// Removes the checkpoint and the row log (the run is complete).
    fn remove_files(&self) -> Result<()> {
        for path in [&self.checkpoint, &self.rows] {
            match std::fs::remove_file(path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(source) => {
                    return Err(Error::Io {
                        context: format!("cannot remove {}", path.display()),
                        source,
                    })
                }
            }
        }
        Ok(())
    }
}

fn read_exact<const N: usize>(r: &mut impl Read) -> Option<[u8; N]> {
    let mut b = [0u8; N];
    r.read_exact(&mut b).ok()?;
    Some(b)
}

fn read_f64(r: &mut impl Read) -> Option<f64> {
    read_exact::<8>(r).map(f64::from_le_bytes)
}

fn read_f64_slice(r: &mut impl Read, into: &mut Vec<f64>) -> Option<()> {
    let n = u32::from_le_bytes(read_exact::<4>(r)?) as usize;
    into.clear();
    for _ in 0..n {
        into.push(read_f64(r)?);
    }
    Some(())
}

fn read_u8_slice(r: &mut impl Read, into: &mut Vec<u8>) -> Option<()> {
    let n = u32::from_le_bytes(read_exact::<4>(r)?) as usize;
    into.resize(n, 0);
    r.read_exact(into).ok()
}

impl Recorder for CheckpointRecorder<'_> {
    fn begin(&mut self, layout: &RecordLayout) -> Result<()> {
        self.began = true;
        self.inner.begin(layout)
    }

    fn begin_vehicles(&mut self, layout: &VehicleLayout) -> Result<()> {
        self.inner.begin_vehicles(layout)
    }

    fn probe_row(&mut self, row: &ProbeRow<'_>) -> Result<()> {
        self.replay()?;
        self.write(&[PROBE_ROW])?;
        self.write(&row.time.to_le_bytes())?;
        for s in [
            row.load_force,
            row.load_position,
            row.rail_displacement,
            row.rail_velocity,
            row.sleeper_displacement,
            row.sleeper_roll,
            row.pad_force,
            row.ballast_force,
        ] {
            self.write_f64s(s)?;
        }
        self.inner.probe_row(row)
    }

    fn vehicle_row(&mut self, row: &VehicleRow<'_>) -> Result<()> {
        self.replay()?;
        self.write(&[VEHICLE_ROW])?;
        self.write(&row.time.to_le_bytes())?;
        for s in [
            row.position,
            row.contact_force,
            row.compression,
            row.wheel_displacement,
            row.rail_displacement,
            row.irregularity,
            row.vehicle_displacement,
            row.support_force,
            row.support_compression,
        ] {
            self.write_f64s(s)?;
        }
        self.write_u8s(row.in_contact)?;
        self.write_u8s(row.support_in_contact)?;
        self.inner.vehicle_row(row)
    }

    fn snapshot(&mut self, snapshot: &Snapshot<'_>) -> Result<()> {
        self.replay()?;
        self.write(&[SNAPSHOT])?;
        self.write(&snapshot.time.to_le_bytes())?;
        for s in [
            snapshot.rail_displacement,
            snapshot.sleeper_displacement,
            snapshot.sleeper_roll,
        ] {
            self.write_f64s(s)?;
        }
        self.inner.snapshot(snapshot)
    }

    fn envelopes(&mut self, envelopes: &Envelopes) -> Result<()> {
        self.replay()?;
        self.inner.envelopes(envelopes)
    }

    fn checkpoint(&mut self, state: &RunState) -> Result<()> {
        self.replay()?;
        // The rows first (flushed and synced), then the checkpoint that counts them.
        self.log
            .flush()
            .and_then(|()| self.log.get_ref().sync_data())
            .map_err(io(format!(
                "cannot write the row log {}",
                self.rows.display()
            )))?;
        let mut e = Encoder(std::mem::take(&mut self.encoded));
        e.0.clear();
        e.0.extend_from_slice(MAGIC);
        e.usize(self.identity.0.len());
        for (k, v) in &self.identity.0 {
            e.string(k);
            e.string(v);
        }
        e.usize(self.every);
        e.u64(self.log_length);
        e.string(&self.temporary.to_string_lossy());
        e.run_state(state);
        let sum = fnv1a(&e.0);
        e.u64(sum);
        let temporary = crate::output::atomic::temporary_path(&self.checkpoint);
        let written = File::create(&temporary)
            .and_then(|mut f| {
                f.write_all(&e.0)?;
                f.sync_all()
            })
            .and_then(|()| std::fs::rename(&temporary, &self.checkpoint));
        self.encoded = e.0;
        written.map_err(|source| {
            let _ = std::fs::remove_file(&temporary);
            Error::Io {
                context: format!("cannot write the checkpoint {}", self.checkpoint.display()),
                source,
            }
        })
    }

    fn finish(&mut self, summary: &RunSummary) -> Result<()> {
        self.replay()?;
        self.inner.finish(summary)?;
        self.remove_files()
    }
}

/// Little-endian writer of a checkpoint.
struct Encoder(Vec<u8>);

impl Encoder {
    fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn usize(&mut self, x: usize) {
        self.u64(x as u64);
    }
    fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    fn string(&mut self, s: &str) {
        self.usize(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        self.usize(v.len());
        for x in v {
            self.f64(*x);
        }
    }
    fn integrator(&mut self, s: &IntegratorState) {
        for v in [
            &s.displacement,
            &s.velocity,
            &s.acceleration,
            &s.combined_mass,
            &s.combined_damping,
            &s.physical,
        ] {
            self.f64s(v);
        }
        self.usize(s.steps);
    }
    fn branches(&mut self, s: &BranchState) {
        self.f64s(&s.force);
        self.f64s(&s.compression);
        self.f64s(&s.total);
    }
    fn run_state(&mut self, s: &RunState) {
        self.usize(s.step);
        self.integrator(&s.track);
        self.branches(&s.pad_branches);
        match &s.family_branches {
            None => self.u64(0),
            Some(f) => {
                self.u64(1);
                self.branches(&f.branches[0]);
                self.branches(&f.branches[1]);
                self.f64s(&f.family[0]);
                self.f64s(&f.family[1]);
                self.f64s(&f.forces);
            }
        }
        match &s.contacts {
            None => self.u64(0),
            Some(c) => {
                self.u64(1);
                self.f64(c.time);
                self.f64s(&c.force);
                self.f64s(&c.compression);
                self.f64s(&c.rail_displacement);
                self.usize(c.iterations[0]);
                self.usize(c.iterations[1]);
                self.usize(c.vehicles.len());
                for v in &c.vehicles {
                    self.integrator(v);
                }
            }
        }
        let e = &s.envelopes;
        for v in [
            &e.pad_force[0],
            &e.pad_force[1],
            &e.ballast_force[0],
            &e.ballast_force[1],
            &e.sleeper_displacement[0],
            &e.sleeper_displacement[1],
        ] {
            self.f64s(v);
        }
        let w = &s.wheels;
        self.f64s(&w.contact_force[0]);
        self.f64s(&w.contact_force[1]);
        self.usize(w.contact_lost_steps.len());
        for &n in &w.contact_lost_steps {
            self.usize(n);
        }
        let r = &s.record;
        self.usize(r.rows);
        self.usize(r.snapshots);
        self.f64(r.max_rail_displacement);
        self.f64(r.wall_time);
    }
}

/// Little-endian reader of a checkpoint (`None`: truncated or malformed).
struct Decoder<'a> {
    bytes: &'a [u8],
}

impl Decoder<'_> {
    fn u64(&mut self) -> Option<u64> {
        let (head, tail) = self.bytes.split_at_checked(8)?;
        self.bytes = tail;
        Some(u64::from_le_bytes(head.try_into().ok()?))
    }
    fn usize(&mut self) -> Option<usize> {
        usize::try_from(self.u64()?).ok()
    }
    fn f64(&mut self) -> Option<f64> {
        self.u64().map(f64::from_bits)
    }
    fn string(&mut self) -> Option<String> {
        let n = self.usize()?;
        let (head, tail) = self.bytes.split_at_checked(n)?;
        self.bytes = tail;
        String::from_utf8(head.to_vec()).ok()
    }
    fn f64s(&mut self) -> Option<Vec<f64>> {
        let n = self.usize()?;
        if n > self.bytes.len() / 8 {
            return None;
        }
        (0..n).map(|_| self.f64()).collect()
    }
    fn flag(&mut self) -> Option<bool> {
        match self.u64()? {
            0 => Some(false),
            1 => Some(true),
            _ => None,
        }
    }
    fn integrator(&mut self) -> Option<IntegratorState> {
        Some(IntegratorState {
            displacement: self.f64s()?,
            velocity: self.f64s()?,
            acceleration: self.f64s()?,
            combined_mass: self.f64s()?,
            combined_damping: self.f64s()?,
            physical: self.f64s()?,
            steps: self.usize()?,
        })
    }
    fn branches(&mut self) -> Option<BranchState> {
        Some(BranchState {
            force: self.f64s()?,
            compression: self.f64s()?,
            total: self.f64s()?,
        })
    }
    fn run_state(&mut self) -> Option<RunState> {
        let step = self.usize()?;
        let track = self.integrator()?;
        let pad_branches = self.branches()?;
        let family_branches = if self.flag()? {
            Some(FamilyBranchState {
                branches: [self.branches()?, self.branches()?],
                family: [self.f64s()?, self.f64s()?],
                forces: self.f64s()?,
            })
        } else {
            None
        };
        let contacts = if self.flag()? {
            let time = self.f64()?;
            let force = self.f64s()?;
            let compression = self.f64s()?;
            let rail_displacement = self.f64s()?;
            let iterations = [self.usize()?, self.usize()?];
            let n = self.usize()?;
            let mut vehicles = Vec::with_capacity(n.min(1024));
            for _ in 0..n {
                vehicles.push(self.integrator()?);
            }
            Some(ContactState {
                time,
                force,
                compression,
                rail_displacement,
                iterations,
                vehicles,
            })
        } else {
            None
        };
        let envelopes = EnvelopeState {
            pad_force: [self.f64s()?, self.f64s()?],
            ballast_force: [self.f64s()?, self.f64s()?],
            sleeper_displacement: [self.f64s()?, self.f64s()?],
        };
        let contact_force = [self.f64s()?, self.f64s()?];
        let n = self.usize()?;
        if n > self.bytes.len() / 8 {
            return None;
        }
        let wheels = WheelState {
            contact_force,
            contact_lost_steps: (0..n).map(|_| self.usize()).collect::<Option<_>>()?,
        };
        let record = RecordPosition {
            rows: self.usize()?,
            snapshots: self.usize()?,
            max_rail_displacement: self.f64()?,
            wall_time: self.f64()?,
        };
        Some(RunState {
            step,
            track,
            pad_branches,
            family_branches,
            contacts,
            envelopes,
            wheels,
            record,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> RunState {
        let v = |k: f64| vec![k, -k * 1e-300, f64::MIN_POSITIVE, -0.0];
        RunState {
            step: 17,
            track: IntegratorState {
                displacement: v(1.0),
                velocity: v(2.0),
                acceleration: v(3.0),
                combined_mass: v(4.0),
                combined_damping: v(5.0),
                physical: Vec::new(),
                steps: 17,
            },
            pad_branches: BranchState {
                force: v(6.0),
                compression: v(7.0),
                total: v(8.0),
            },
            family_branches: None,
            contacts: Some(ContactState {
                time: 0.1,
                force: v(9.0),
                compression: v(10.0),
                rail_displacement: v(11.0),
                iterations: [40, 3],
                vehicles: vec![IntegratorState {
                    displacement: v(12.0),
                    ..IntegratorState::default()
                }],
            }),
            envelopes: EnvelopeState {
                pad_force: [v(13.0), v(14.0)],
                ..EnvelopeState::default()
            },
            wheels: WheelState {
                contact_force: [v(15.0), v(16.0)],
                contact_lost_steps: vec![0, 3, usize::MAX],
            },
            record: RecordPosition {
                rows: 9,
                snapshots: 1,
                max_rail_displacement: 1.5e-3,
                wall_time: 0.25,
            },
        }
    }

    #[test]
    fn a_run_state_reads_back_bit_for_bit() {
        let s = state();
        let mut e = Encoder(Vec::new());
        e.run_state(&s);
        let mut d = Decoder { bytes: &e.0 };
        let back = d.run_state().unwrap();
        assert!(d.bytes.is_empty());
        assert_eq!(back, s);
        assert_eq!(
            back.track.velocity[3].to_bits(),
            (-0.0f64).to_bits(),
            "the sign of zero is kept"
        );
        // Every truncation is refused, never misread.
        for cut in 0..e.0.len() {
            assert!(
                Decoder { bytes: &e.0[..cut] }.run_state().is_none(),
                "{cut}"
            );
        }
    }

    #[test]
    fn the_checkpoint_names_sit_beside_the_result_file() {
        let result = Path::new("out/run.h5");
        assert_eq!(checkpoint_path(result), Path::new("out/run.h5.checkpoint"));
        assert_eq!(rows_path(result), Path::new("out/run.h5.rows"));
    }

    #[test]
    fn a_different_identity_is_refused_naming_what_differs() {
        let ours = Identity(vec![
            ("scenario".into(), "a".into()),
            ("model DOFs".into(), "10".into()),
        ]);
        let theirs = Identity(vec![
            ("scenario".into(), "b".into()),
            ("model DOFs".into(), "10".into()),
        ]);
        assert!(ours.check(&ours.clone(), Path::new("c")).is_ok());
        let e = ours.check(&theirs, Path::new("c")).unwrap_err();
        assert!(e.is_input_error());
        let m = e.to_string();
        assert!(m.contains("scenario: checkpoint b, this run a"), "{m}");
        assert!(!m.contains("model DOFs"), "{m}");
    }

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        // The FNV-1a 64-bit test vectors of Fowler, Noll and Vo ("" and "a").
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
