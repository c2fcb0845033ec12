//! Everything that touches files or the terminal's output format: atomic writes, plots,
//! JSON/text tables and (time domain) HDF5. Solvers never call into this module.

pub mod atomic;
pub mod checkpoint;
pub mod decay_report;
pub mod envelope_plot;
pub mod floquet_report;
pub mod hdf5;
pub mod hdf5_attrs;
pub mod hdf5_envelopes;
pub mod hdf5_vehicle;
pub mod layout;
pub mod moving_report;
pub mod pad_width_plots;
pub mod plot;
pub mod run_file;
pub mod run_plots;
pub mod support_plots;
pub mod track_report;
pub mod validation_report;
pub mod vehicle_plots;
