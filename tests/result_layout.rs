//! The result layout described once (`trackdyn::output::layout`): real result files of the
//! shipped scenarios (shortened) hold exactly the datasets and attributes the table gives for
//! their run (nothing missing, nothing more), with the table's shapes (in the sizes of the run's
//! axes, taken from an in-memory record of the same run), types, chunks, units and
//! descriptions; the reader refuses a dataset whose shape is not the table's; and the committed
//! page `docs/reference/result-layout.md` is the table's Markdown.

mod common;

use std::collections::BTreeSet;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use hdf5::types::{TypeDescriptor, VarLenUnicode};
use hdf5::H5Type;
use trackdyn::output::hdf5::{read_run, Hdf5Recorder};
use trackdyn::output::layout::{
    self, AttributeType, Axis, AxisSizes, Dtype, RunFeatures, Storage, ATTRIBUTES, DATASETS,
};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::envelope::Envelopes;
use trackdyn::timedomain::{
    MemoryRecorder, ProbeRow, RecordLayout, Recorder, RunSummary, Simulation, Snapshot,
    VehicleLayout, VehicleRow,
};
use trackdyn::Error;

/// The committed layout page, relative to the crate.
const PAGE: &str = "docs/reference/result-layout.md";

/// A recorder that hands everything to an in-memory record and to the HDF5 file.
struct Both {
    memory: MemoryRecorder,
    file: Hdf5Recorder,
}

impl Recorder for Both {
    fn begin(&mut self, layout: &RecordLayout) -> trackdyn::Result<()> {
        self.memory.begin(layout)?;
        self.file.begin(layout)
    }
    fn probe_row(&mut self, row: &ProbeRow<'_>) -> trackdyn::Result<()> {
        self.memory.probe_row(row)?;
        self.file.probe_row(row)
    }
    fn snapshot(&mut self, snapshot: &Snapshot<'_>) -> trackdyn::Result<()> {
        self.memory.snapshot(snapshot)?;
        self.file.snapshot(snapshot)
    }
    fn begin_vehicles(&mut self, layout: &VehicleLayout) -> trackdyn::Result<()> {
        self.memory.begin_vehicles(layout)?;
        self.file.begin_vehicles(layout)
    }
    fn vehicle_row(&mut self, row: &VehicleRow<'_>) -> trackdyn::Result<()> {
        self.memory.vehicle_row(row)?;
        self.file.vehicle_row(row)
    }
    fn finish(&mut self, summary: &RunSummary) -> trackdyn::Result<()> {
        self.memory.finish(summary)?;
        self.file.finish(summary)
    }
    fn envelopes(&mut self, envelopes: &Envelopes) -> trackdyn::Result<()> {
        self.memory.envelopes(envelopes)?;
        self.file.envelopes(envelopes)
    }
}

/// Runs the scenario `text` into the result file `path`; the in-memory record of the same run.
fn run_into(text: &str, path: &Path) -> MemoryRecorder {
    let scenario = Scenario::from_str(text, Path::new("layout.toml")).unwrap();
    let spec = scenario.run.as_ref().expect("a run scenario");
    let mut simulation = Simulation::new(&scenario.track, spec).unwrap();
    let mut both = Both {
        memory: MemoryRecorder::default(),
        file: Hdf5Recorder::create(path, false).unwrap(),
    };
    simulation
        .run(&mut both, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap();
    assert!(both.file.is_finished());
    both.memory
}

/// The size of every axis of the run recorded in `memory` (independent of the file).
fn sizes_of(memory: &MemoryRecorder) -> AxisSizes {
    let layout = memory.layout.as_ref().unwrap();
    let vehicles = memory.vehicle_layout.as_ref();
    AxisSizes {
        rows: memory.time.len(),
        loads: layout.load_count,
        probes: layout.probe_x.len(),
        snapshots: memory.snapshot_time.len(),
        rail_nodes: layout.rail_x.len(),
        sleepers: layout.sleeper_x.len(),
        wheels: vehicles.map_or(0, |v| v.wheel_labels.len()),
        vehicle_dofs: vehicles.map_or(0, |v| v.vehicle_dofs.iter().map(Vec::len).sum()),
        supports: vehicles.map_or(0, |v| v.support_labels.len()),
        profile_samples: vehicles.map_or(0, |v| v.profile_x.len()),
        right_profile_samples: vehicles
            .and_then(|v| v.right_profile.as_ref())
            .map_or(0, |(x, _)| x.len()),
        hanging_sleepers: memory.envelopes.as_ref().unwrap().hanging.len(),
    }
}

/// Every group and dataset under `group` (paths without the leading slash).
fn walk(group: &hdf5::Group, groups: &mut BTreeSet<String>, sets: &mut BTreeSet<String>) {
    for set in group.datasets().unwrap() {
        sets.insert(set.name().trim_start_matches('/').to_string());
    }
    for g in group.groups().unwrap() {
        groups.insert(g.name().trim_start_matches('/').to_string());
        walk(&g, groups, sets);
    }
}

fn descriptor(dtype: Dtype) -> TypeDescriptor {
    match dtype {
        Dtype::F64 => f64::type_descriptor(),
        Dtype::U8 => u8::type_descriptor(),
    }
}

fn string_attr(location: &hdf5::Location, name: &str) -> String {
    let v: VarLenUnicode = location.attr(name).unwrap().read_scalar().unwrap();
    v.as_str().to_string()
}

/// Requires the attribute `name` of `object` on `location` to have the type `kind`.
fn assert_attribute_type(location: &hdf5::Location, object: &str, name: &str, kind: AttributeType) {
    let a = location.attr(name).unwrap();
    let (descriptor, ndim) = (a.dtype().unwrap().to_descriptor().unwrap(), a.ndim());
    let (expected, expected_ndim) = match kind {
        AttributeType::Text => (TypeDescriptor::VarLenUnicode, 0),
        AttributeType::TextList => (TypeDescriptor::VarLenUnicode, 1),
        AttributeType::Float => (f64::type_descriptor(), 0),
        AttributeType::FloatList => (f64::type_descriptor(), 1),
        AttributeType::Integer => (u64::type_descriptor(), 0),
    };
    assert_eq!(
        (descriptor, ndim),
        (expected, expected_ndim),
        "/{object}@{name}: type"
    );
}

/// The attributes the table gives `object` in a run of `features`.
fn table_attributes(object: &str, features: &RunFeatures) -> BTreeSet<String> {
    layout::attributes_of(features)
        .filter(|a| a.object == object)
        .map(|a| a.name.to_string())
        .collect()
}

/// Runs `text` and requires its result file to be what the table says for `features`; returns
/// the number of datasets checked. `sleepers` is the scenario's `[mesh] sleepers`.
fn assert_file_is_the_table(text: &str, features: RunFeatures, sleepers: usize) -> usize {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let memory = run_into(text, &path);
    let sizes = sizes_of(&memory);
    let record = memory.layout.as_ref().unwrap();
    assert_eq!(sizes.sleepers, sleepers, "the scenario's sleepers");
    assert_eq!(sizes.rows, record.expected_rows, "rows announced");
    let file = hdf5::File::open(&path).unwrap();

    // Nothing missing, nothing more.
    let (mut groups, mut sets) = (BTreeSet::new(), BTreeSet::new());
    walk(&file, &mut groups, &mut sets);
    let expected: Vec<_> = layout::datasets_of(&features).collect();
    let expected_sets: BTreeSet<String> = expected.iter().map(|s| s.path()).collect();
    assert_eq!(expected_sets.len(), expected.len(), "one entry per path");
    let missing: Vec<_> = expected_sets.difference(&sets).collect();
    let unlisted: Vec<_> = sets.difference(&expected_sets).collect();
    assert!(
        missing.is_empty() && unlisted.is_empty(),
        "datasets of the table missing from the file: {missing:?}; datasets of the file not \
         in the table: {unlisted:?}"
    );
    let mut expected_groups = BTreeSet::new();
    for s in &expected {
        let mut path = String::new();
        for part in s.group.split('/').filter(|p| !p.is_empty()) {
            if !path.is_empty() {
                path.push('/');
            }
            path.push_str(part);
            expected_groups.insert(path.clone());
        }
    }
    assert_eq!(
        groups, expected_groups,
        "groups of the file against the table"
    );

    // Each dataset as its entry says.
    let chunks = layout::ChunkLengths::of_run(record.expected_rows, record.expected_snapshots);
    for spec in &expected {
        let name = spec.path();
        let set = file.dataset(&name).unwrap();
        assert_eq!(
            set.shape(),
            sizes.shape(spec),
            "/{name}: shape ({})",
            spec.shape_names()
        );
        assert_eq!(
            set.dtype().unwrap().to_descriptor().unwrap(),
            descriptor(spec.dtype),
            "/{name}: type"
        );
        let chunk_rows = match spec.storage {
            // The HDF5 library chunks an empty dataset (one element per chunk).
            Storage::Fixed if sizes.shape(spec).contains(&0) => Some(1),
            Storage::Fixed => None,
            Storage::RunRows => Some(chunks.rows),
            Storage::FullRows => Some(trackdyn::output::hdf5::CHUNK_ROWS),
            Storage::SnapshotTimes => Some(chunks.snapshot_times),
            Storage::OneSnapshot => Some(1),
        };
        let expected_chunk = chunk_rows.map(|rows| {
            std::iter::once(rows)
                .chain(spec.axes[1..].iter().map(|&a| sizes.of(a).max(1)))
                .collect::<Vec<_>>()
        });
        assert_eq!(set.chunk(), expected_chunk, "/{name}: chunks");
        assert_eq!(string_attr(&set, "units"), spec.unit, "/{name}: units");
        assert_eq!(
            string_attr(&set, "description"),
            spec.description,
            "/{name}: description"
        );
        let mut attributes = table_attributes(&name, &features);
        attributes.extend(["units".to_string(), "description".to_string()]);
        if spec.axes.contains(&Axis::Rails) {
            attributes.insert("rails".to_string());
            let rails: Vec<VarLenUnicode> = set.attr("rails").unwrap().read_raw().unwrap();
            assert_eq!(
                rails.iter().map(|r| r.as_str()).collect::<Vec<_>>(),
                ["left", "right"],
                "/{name}@rails"
            );
        }
        let found: BTreeSet<String> = set.attr_names().unwrap().into_iter().collect();
        assert_eq!(found, attributes, "/{name}: attributes");
        for a in ATTRIBUTES.iter().filter(|a| a.object == name) {
            assert_attribute_type(&set, &name, a.name, a.kind);
        }
    }

    // The root's and the groups' attributes.
    for object in std::iter::once(String::new()).chain(groups) {
        let group = if object.is_empty() {
            file.group("/").unwrap()
        } else {
            file.group(&object).unwrap()
        };
        let found: BTreeSet<String> = group.attr_names().unwrap().into_iter().collect();
        assert_eq!(
            found,
            table_attributes(&object, &features),
            "/{object}: attributes"
        );
        for a in layout::attributes_of(&features).filter(|a| a.object == object) {
            assert_attribute_type(&group, &object, a.name, a.kind);
        }
    }
    println!(
        "{} datasets, {} attributes as the table says ({sizes:?})",
        expected.len(),
        layout::attributes_of(&features).count()
    );
    expected.len()
}

const ONE_RAIL: RunFeatures = RunFeatures {
    rails: 1,
    contacts: false,
    pad_preload: false,
    variation: false,
    fitted_pad: false,
};

/// A standing 100 kN load on 41 sleepers from the static state (as tests/pad_preload_time_domain.rs).
const SHORT_STANDING_RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = 0.002
start_from_static = true
[[load]]
kind = "moving"
force = 1.0e5
speed = 0.0
start = 0.0
[output]
probes = [0.0, 6.0]
snapshots = [0.001]
"#;

#[test]
fn one_rail_impulse_file_is_the_table() {
    let text = common::replace(
        &common::scenario_text("impulse_above_sleeper.toml"),
        "duration = 0.5 ",
        "duration = 0.011 ",
    );
    assert_eq!(assert_file_is_the_table(&text, ONE_RAIL, 201), 27);
}

#[test]
fn two_rail_impulse_file_is_the_table() {
    let text = common::replace(
        &common::scenario_text("impulse_one_rail.toml"),
        "duration = 0.25 ",
        "duration = 0.006 ",
    );
    let features = RunFeatures {
        rails: 2,
        ..ONE_RAIL
    };
    assert_eq!(assert_file_is_the_table(&text, features, 201), 29);
}

#[test]
fn vehicle_file_is_the_table() {
    let text = common::replace(
        &common::scenario_text("dipped_joint_100kmh.toml"),
        "duration = 0.3 ",
        "duration = 0.01 ",
    );
    let features = RunFeatures {
        contacts: true,
        ..ONE_RAIL
    };
    assert_eq!(assert_file_is_the_table(&text, features, 101), 42);
}

#[test]
fn two_rail_vehicle_file_is_the_table() {
    let text = format!(
        "{}\n{}",
        common::scenario_text("paper_table1_two_rails.toml"),
        common::short_car_run(common::HERTZ, &common::sinusoid(5e-5, "rail = \"left\""))
    );
    let features = RunFeatures {
        rails: 2,
        contacts: true,
        ..ONE_RAIL
    };
    assert_eq!(assert_file_is_the_table(&text, features, 61), 46);
}

#[test]
fn hanging_sleeper_file_is_the_table() {
    let text = common::replace(
        &common::scenario_text("hanging_sleeper_80kmh.toml"),
        "duration = 1.5 ",
        "duration = 0.02 ",
    );
    let features = RunFeatures {
        contacts: true,
        ..ONE_RAIL
    };
    assert_eq!(assert_file_is_the_table(&text, features, 161), 42);
}

#[test]
fn scattered_support_file_is_the_table() {
    let text = common::replace(
        &common::scenario_text("random_support.toml"),
        "duration = 1.5 ",
        "duration = 0.02 ",
    );
    let features = RunFeatures {
        variation: true,
        ..ONE_RAIL
    };
    assert_eq!(assert_file_is_the_table(&text, features, 161), 29);
}

#[test]
fn preloaded_pad_file_is_the_table() {
    let text = format!(
        "{}\n{SHORT_STANDING_RUN}",
        common::pad_scenario_text("paper_table1_studded_pad_preload.toml")
    );
    let features = RunFeatures {
        pad_preload: true,
        ..ONE_RAIL
    };
    assert_eq!(assert_file_is_the_table(&text, features, 41), 31);
}

#[test]
fn fitted_pad_file_is_the_table() {
    let text = format!(
        "{}\n{SHORT_STANDING_RUN}",
        common::pad_scenario_text("paper_table1_eva_fractional_zener.toml")
    );
    let features = RunFeatures {
        fitted_pad: true,
        ..ONE_RAIL
    };
    assert_eq!(assert_file_is_the_table(&text, features, 41), 27);
}

/// Every path of the table is there once for each rail count, and every attribute's object is
/// a dataset or group of the table (or the root).
#[test]
fn table_has_one_entry_per_path_and_rail_count() {
    for rails in [1, 2] {
        let every = RunFeatures {
            rails,
            contacts: true,
            pad_preload: true,
            variation: true,
            fitted_pad: true,
        };
        let paths: Vec<String> = layout::datasets_of(&every).map(|s| s.path()).collect();
        let unique: BTreeSet<&String> = paths.iter().collect();
        assert_eq!(unique.len(), paths.len(), "{rails} rail(s): {paths:?}");
        for path in &paths {
            assert_eq!(&layout::dataset(path, rails).unwrap().path(), path);
        }
    }
    for a in ATTRIBUTES {
        assert!(
            a.object.is_empty()
                || DATASETS
                    .iter()
                    .any(|s| s.path() == a.object || s.group == a.object),
            "attribute {}@{} on nothing of the table",
            a.object,
            a.name
        );
    }
    assert!(matches!(
        layout::dataset("probes/sleeper_roll", 1),
        Err(Error::Output(m)) if m.contains("probes/sleeper_roll")
    ));
}

/// The reader takes each dataset's shape from the table: a `/probes/pad_force` with one probe
/// fewer than `/probes/x` is refused, naming the dataset and both shapes.
#[test]
fn reader_refuses_a_shape_that_is_not_the_tables() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let text = format!(
        "{}\n{SHORT_STANDING_RUN}",
        common::pad_scenario_text("paper_table1_studded_pad_preload.toml")
    );
    let memory = run_into(&text, &path);
    assert!(read_run(&path).is_ok());
    let rows = memory.time.len();
    {
        let file = hdf5::File::open_rw(&path).unwrap();
        let probes = file.group("probes").unwrap();
        probes.unlink("pad_force").unwrap();
        probes
            .new_dataset_builder()
            .with_data(&ndarray::Array2::<f64>::zeros((rows, 1)))
            .create("pad_force")
            .unwrap();
    }
    match read_run(&path) {
        Err(Error::Output(m)) => {
            assert!(m.contains("probes/pad_force"), "{m}");
            assert!(m.contains(&format!("expected shape [{rows}, 2]")), "{m}");
            assert!(m.contains(&format!("found [{rows}, 1]")), "{m}");
        }
        other => panic!("{other:?}"),
    }
}

/// The committed page is the table's Markdown (`TRACKDYN_BLESS=1` rewrites it).
#[test]
fn committed_layout_page_is_the_tables_markdown() {
    let page = Path::new(env!("CARGO_MANIFEST_DIR")).join(PAGE);
    let generated = layout::markdown();
    if std::env::var_os("TRACKDYN_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(page.parent().unwrap()).unwrap();
        std::fs::write(&page, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&page).unwrap_or_default();
    assert!(
        committed == generated,
        "{PAGE} is not the layout table's Markdown (src/output/layout.rs changed?); \
         regenerate it with `TRACKDYN_BLESS=1 cargo test --release --test result_layout`"
    );
    for spec in DATASETS {
        assert!(generated.contains(&format!("`/{}`", spec.path())));
    }
}
