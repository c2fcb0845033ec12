//! The small HDF5 writing helpers every result-file writer shares: error context, string and
//! scalar attributes, dataset descriptions (units and description attributes), and the chunk
//! length along time.

use std::str::FromStr;

use hdf5::types::VarLenUnicode;
use hdf5::Dataset;

use crate::error::{Error, Result};

/// Number of probe rows buffered in memory before they are appended to the file (and the
/// HDF5 chunk length along time).
pub const CHUNK_ROWS: usize = 1024;

/// Maps an HDF5 error to [`Error::Output`] with the name of what was being written.
pub(crate) fn h5err(context: &str) -> impl Fn(hdf5::Error) -> Error + '_ {
    move |e| Error::Output(format!("HDF5: {context}: {e}"))
}

/// Writes a scalar variable-length string attribute `name` on `location`.
pub(crate) fn string_attr(location: &hdf5::Location, name: &str, value: &str) -> Result<()> {
    let v = VarLenUnicode::from_str(value)
        .map_err(|e| Error::Output(format!("HDF5: attribute `{name}`: {e}")))?;
    location
        .new_attr::<VarLenUnicode>()
        .shape(())
        .create(name)
        .and_then(|a| a.write_scalar(&v))
        .map_err(h5err(name))
}

/// A 1-D attribute of variable-length strings (h5py reads it as an array of `str`; possibly
/// empty).
pub(crate) fn string_list_attr(
    location: &hdf5::Location,
    name: &str,
    values: &[String],
) -> Result<()> {
    let data = values
        .iter()
        .map(|v| VarLenUnicode::from_str(v))
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(|e| Error::Output(format!("HDF5: attribute `{name}`: {e}")))?;
    let attr = location
        .new_attr::<VarLenUnicode>()
        .shape(data.len())
        .create(name)
        .map_err(h5err(name))?;
    if !data.is_empty() {
        attr.write(&data).map_err(h5err(name))?;
    }
    Ok(())
}

/// Writes a scalar attribute `name` of any HDF5 type on `location`.
pub(crate) fn write_scalar_attr<T: hdf5::H5Type>(
    location: &hdf5::Location,
    name: &str,
    value: &T,
) -> Result<()> {
    location
        .new_attr::<T>()
        .shape(())
        .create(name)
        .and_then(|a| a.write_scalar(value))
        .map_err(h5err(name))
}

/// Sets a dataset's `units` and `description` attributes.
pub(crate) fn describe_dataset(set: &Dataset, units: &str, description: &str) -> Result<()> {
    string_attr(set, "units", units)?;
    string_attr(set, "description", description)
}
