//! A sweep on a real Slurm cluster: the test starts a throwaway single-node cluster (munged,
//! slurmctld and slurmd in a temporary folder, on free ports; why it is set up so:
//! `docs/models/slurm.md`), writes the job scripts with `trackdyn sweep slurm`, submits them with
//! the generated `submit.sh` (a job array and a merge job with `--dependency=afterok`), waits
//! for both to leave the queue, and compares the merged summary with a local run of the same
//! sweep: identical bytes.
//!
//! The Debian packages `slurmctld slurmd slurm-client munge` are installed by
//! `scripts/setup-debian.sh` (part of the README's test command and of `.ci/run`). Without
//! them this test fails, saying so: it never passes without a cluster. The daemons it started
//! are stopped by their process ids when it ends, also when it fails (a `Drop` guard).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::sweeps::{copy_of_shipped, trackdyn_ok, REDUCED};

/// Finds a Slurm or munge program on the PATH or in /usr/sbin (root's daemons).
fn program(name: &str) -> PathBuf {
    let path = std::env::var("PATH").unwrap_or_default();
    let dirs = path
        .split(':')
        .map(PathBuf::from)
        .chain(["/usr/sbin", "/usr/bin", "/sbin"].map(PathBuf::from));
    for d in dirs {
        let p = d.join(name);
        if p.is_file() {
            return p;
        }
    }
    panic!(
        "{name} is not installed: this test needs a real Slurm (Debian packages slurmctld, \
         slurmd, slurm-client and munge); run ./scripts/setup-debian.sh"
    );
}

fn output(command: &mut Command) -> String {
    let o = command
        .output()
        .unwrap_or_else(|e| panic!("{command:?}: {e}"));
    assert!(
        o.status.success(),
        "{command:?} failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

fn free_ports() -> (u16, u16) {
    let a = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let b = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    (
        a.local_addr().unwrap().port(),
        b.local_addr().unwrap().port(),
    )
}

/// A single-node cluster in a temporary folder; dropping it stops its daemons.
struct Cluster {
    dir: tempfile::TempDir,
    conf: PathBuf,
    /// (name, process) of each daemon this test started, in start order.
    daemons: Vec<(&'static str, Child)>,
}

impl Cluster {
    fn path(&self, p: &str) -> PathBuf {
        self.dir.path().join(p)
    }

    fn spawn(&mut self, name: &'static str, command: &mut Command) {
        let log = std::fs::File::create(self.path(&format!("log/{name}.out"))).unwrap();
        let child = command
            .stdin(Stdio::null())
            .stdout(log.try_clone().unwrap())
            .stderr(log)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {name}: {e}"));
        self.daemons.push((name, child));
    }

    /// A Slurm client command of this cluster.
    fn client(&self, name: &str) -> Command {
        let mut c = Command::new(program(name));
        c.env("SLURM_CONF", &self.conf);
        c
    }

    fn logs(&self) -> String {
        let mut s = String::new();
        for name in [
            "munged.out",
            "slurmctld.out",
            "slurmd.out",
            "slurmctld.log",
            "slurmd.log",
        ] {
            if let Ok(text) = std::fs::read_to_string(self.path(&format!("log/{name}"))) {
                let tail: Vec<&str> = text.lines().rev().take(15).collect();
                s += &format!("--- {name} (last lines)\n");
                for l in tail.iter().rev() {
                    s += &format!("{l}\n");
                }
            }
        }
        s
    }

    fn start() -> Cluster {
        // A short path: the munge socket's must stay below about 108 bytes.
        let dir = tempfile::Builder::new()
            .prefix("trackdyn-slurm-")
            .tempdir_in("/tmp")
            .unwrap();
        let d = dir.path().to_path_buf();
        for sub in ["spool", "state", "log", "munge"] {
            std::fs::create_dir(d.join(sub)).unwrap();
        }
        use std::os::unix::fs::PermissionsExt;
        for p in [d.clone(), d.join("munge")] {
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
        }
        let mut cluster = Cluster {
            dir,
            conf: d.join("slurm.conf"),
            daemons: Vec::new(),
        };
        let munge = d.join("munge");
        output(
            Command::new(program("mungekey"))
                .arg("--create")
                .arg(format!("--keyfile={}", munge.join("munge.key").display())),
        );
        let socket = munge.join("munge.sock");
        cluster.spawn(
            "munged",
            Command::new(program("munged"))
                .arg("-F")
                .arg("--force")
                .arg(format!("--socket={}", socket.display()))
                .arg(format!("--key-file={}", munge.join("munge.key").display()))
                .arg(format!("--pid-file={}", munge.join("munged.pid").display()))
                .arg(format!(
                    "--seed-file={}",
                    munge.join("munged.seed").display()
                )),
        );
        let deadline = Instant::now() + Duration::from_secs(10);
        while !socket.exists() {
            assert!(
                Instant::now() < deadline,
                "munged did not start:\n{}",
                cluster.logs()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        let user = output(Command::new("id").arg("-un"));
        let host = output(Command::new("hostname").arg("-s"));
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap();
        let available_kb: u64 = meminfo
            .lines()
            .find(|l| l.starts_with("MemAvailable"))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse().ok())
            .unwrap();
        let memory_mb = available_kb / 1024 * 9 / 10;
        let (ctld_port, slurmd_port) = free_ports();
        let conf = format!(
            "ClusterName=trackdyn\n\
             SlurmctldHost={host}(127.0.0.1)\n\
             SlurmctldPort={ctld_port}\n\
             SlurmdPort={slurmd_port}\n\
             SlurmUser={user}\n\
             SlurmdUser={user}\n\
             AuthType=auth/munge\n\
             CredType=cred/munge\n\
             AuthInfo=socket={socket}\n\
             StateSaveLocation={d}/state\n\
             SlurmdSpoolDir={d}/spool\n\
             SlurmctldPidFile={d}/slurmctld.pid\n\
             SlurmdPidFile={d}/slurmd.pid\n\
             SlurmctldLogFile={d}/log/slurmctld.log\n\
             SlurmdLogFile={d}/log/slurmd.log\n\
             MailProg=/bin/true\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             JobAcctGatherType=jobacct_gather/none\n\
             AccountingStorageType=accounting_storage/none\n\
             JobCompType=jobcomp/filetxt\n\
             JobCompLoc={d}/log/jobcomp.txt\n\
             SchedulerType=sched/backfill\n\
             SchedulerParameters=batch_sched_delay=0\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_Core\n\
             MpiDefault=none\n\
             ReturnToService=2\n\
             InactiveLimit=0\n\
             KillWait=5\n\
             MinJobAge=300\n\
             NodeName=n1 NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={memory_mb} State=UNKNOWN\n\
             PartitionName=debug Nodes=n1 Default=YES MaxTime=INFINITE State=UP\n",
            socket = socket.display(),
            d = d.display(),
        );
        std::fs::write(&cluster.conf, conf).unwrap();
        let conf = cluster.conf.clone();
        cluster.spawn(
            "slurmctld",
            Command::new(program("slurmctld"))
                .arg("-D")
                .arg("-f")
                .arg(&conf),
        );
        cluster.spawn(
            "slurmd",
            Command::new(program("slurmd"))
                .args(["-D", "-N", "n1", "-f"])
                .arg(&conf),
        );
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            for (name, child) in cluster.daemons.iter_mut() {
                if let Some(status) = child.try_wait().unwrap() {
                    panic!("{name} exited ({status}):\n{}", cluster_logs(&d));
                }
            }
            let state = Command::new("timeout")
                .arg("5")
                .arg(program("sinfo"))
                .args(["-h", "-N", "-o", "%t"])
                .env("SLURM_CONF", &conf)
                .output()
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
                .unwrap_or_default();
            if state == "idle" {
                return cluster;
            }
            assert!(
                Instant::now() < deadline,
                "the node is not idle after 60 s (state {state:?}):\n{}",
                cluster.logs()
            );
            std::thread::sleep(Duration::from_millis(200));
        }
    }
}

fn cluster_logs(d: &Path) -> String {
    let mut s = String::new();
    for name in [
        "munged.out",
        "slurmctld.out",
        "slurmd.out",
        "slurmctld.log",
        "slurmd.log",
    ] {
        if let Ok(text) = std::fs::read_to_string(d.join("log").join(name)) {
            s += &format!("--- {name}\n{text}\n");
        }
    }
    s
}

impl Drop for Cluster {
    /// Stops the daemons this test started, by their process ids: TERM, up to 10 s, then KILL.
    fn drop(&mut self) {
        for (_, child) in self.daemons.iter_mut().rev() {
            if child.try_wait().ok().flatten().is_some() {
                continue;
            }
            // The shell's own kill (no procps needed), to this process id only.
            let _ = Command::new("sh")
                .args(["-c", &format!("kill -TERM {}", child.id())])
                .status();
            let deadline = Instant::now() + Duration::from_secs(10);
            while child.try_wait().ok().flatten().is_none() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(100));
            }
            if child.try_wait().ok().flatten().is_none() {
                let _ = child.kill();
                let _ = child.wait();
            }
        }
    }
}

#[test]
fn a_job_array_on_real_slurm_gives_the_summary_of_the_local_sweep() {
    let cluster = Cluster::start();
    let work = tempfile::tempdir().unwrap();
    // 6 runs of the shipped pad stiffness x speed sweep, reduced, in 3 array tasks.
    let parameters =
        "\"pad.stiffness\" = [1.3e8, 5.2e8, 2.08e9]\n\"load.0.speed\" = [30.0, 70.0]\n";
    let file = copy_of_shipped(
        work.path(),
        "pad_stiffness_speed.toml",
        &REDUCED,
        Some(parameters),
    );
    let out = work.path().join("cluster");
    let said = trackdyn_ok(&[
        "sweep",
        "slurm",
        file.to_str().unwrap(),
        "--tasks",
        "3",
        "--cpus",
        "1",
        "--time",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(said.contains("6 runs in 3 tasks"), "{said}");

    let submitted = output(
        Command::new("sh")
            .arg(out.join("slurm/submit.sh"))
            .env("SLURM_CONF", &cluster.conf),
    );
    let job = |key: &str| -> String {
        submitted
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key} in {submitted}"))
            .to_string()
    };
    let (array, merge) = (job("array_job="), job("merge_job="));
    let jobs = format!("{array},{merge}");
    let deadline = Instant::now() + Duration::from_secs(600);
    loop {
        let queued = cluster
            .client("squeue")
            .args(["-h", "-j", &jobs, "-o", "%i %T"])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&queued.stdout).trim().to_string();
        if queued.status.success() && text.is_empty() {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "jobs still queued after 600 s: {text}\n{}",
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    // Every array task and the merge job completed with exit code 0 (jobcomp/filetxt keeps one
    // line per job).
    let jobcomp = std::fs::read_to_string(cluster.path("log/jobcomp.txt")).unwrap_or_default();
    let task_logs = std::fs::read_dir(out.join("slurm/logs"))
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| {
                    format!(
                        "--- {}\n{}",
                        e.path().display(),
                        std::fs::read_to_string(e.path()).unwrap_or_default()
                    )
                })
                .collect::<Vec<_>>()
                .join("\n")
        })
        .unwrap_or_default();
    let completed =
        |line: &str| line.contains("JobState=COMPLETED") && line.contains("ExitCode=0:0");
    let tasks = jobcomp
        .lines()
        .filter(|l| l.contains(&format!("ArrayJobId={array} ")) && completed(l))
        .count();
    assert_eq!(tasks, 3, "array tasks completed:\n{jobcomp}\n{task_logs}");
    assert!(
        jobcomp
            .lines()
            .any(|l| l.contains(&format!("JobId={merge} ")) && completed(l)),
        "merge job:\n{jobcomp}\n{task_logs}"
    );
    assert!(out.join("summary.csv").exists(), "no summary:\n{task_logs}");
    // Named after the sweep folder (`cluster`).
    assert!(
        out.join("plots/cluster_summary_map.png").exists(),
        "{task_logs}"
    );

    // The local run of the same sweep: the same summary, byte for byte.
    let local = work.path().join("local");
    trackdyn_ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        local.to_str().unwrap(),
        "-q",
    ]);
    let cluster_csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(cluster_csv.lines().count(), 7, "{cluster_csv}");
    assert_eq!(
        cluster_csv,
        std::fs::read_to_string(local.join("summary.csv")).unwrap()
    );
    let metric = |d: &Path, name: &str| -> Vec<u64> {
        let v: Vec<f64> = hdf5::File::open(d.join("summary.h5"))
            .unwrap()
            .dataset(name)
            .unwrap()
            .read_raw()
            .unwrap();
        v.iter().map(|x| x.to_bits()).collect()
    };
    for name in [
        "metrics/max_pad_force",
        "metrics/max_rail_displacement",
        "metrics/max_ballast_force",
    ] {
        assert_eq!(metric(&out, name), metric(&local, name), "{name}");
    }
    drop(cluster);
}
