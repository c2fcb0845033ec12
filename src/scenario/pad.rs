//! The `[pad]` table of a scenario file and its sub-tables `[[pad.branch]]`,
//! `[pad.temperature]` and `[pad.preload]` (declared in [`super::schema::track`]).
//!
//! `[pad] model` selects the law (default `"kelvin-voigt"`, the keys of the paper's pad); a key
//! that does not belong to the chosen model is an error naming it, as is a missing one.

use super::schema::{FloatOrList, Reader};
use crate::error::Result;
use crate::pad::{
    MaxwellBranch, MeasuredTable, Pad, PadLaw, Preload, Prony, ShiftLaw, StaticCurve, Temperature,
};

/// The `[pad]` keys of a model besides `model`, `temperature`, `preload`, as messages list them.
fn model_keys(model: &str) -> &'static [&'static str] {
    match model {
        "maxwell" => &["stiffness", "damping", "branch", "fitted_band"],
        "fractional-zener" => &[
            "static_stiffness",
            "high_frequency_stiffness",
            "relaxation_time",
            "order",
            "fitted_band",
        ],
        "table" => &[
            "frequency",
            "storage_stiffness",
            "loss_factor",
            "static_stiffness",
        ],
        _ => &["stiffness", "damping", "loss_factor"],
    }
}

/// Reads and checks the `[pad]` table `r`.
pub fn read_pad(r: &mut Reader<'_>) -> Result<Pad> {
    let model = r.choice("model")?.unwrap_or("kelvin-voigt");
    r.set_kind(model);
    r.finish()?;
    let keys = model_keys(model).join(", ");
    let need = |key: &str, unit: &str| -> Result<f64> {
        r.f64(key)?.ok_or_else(|| {
            r.missing(
                key,
                &format!("a {model} pad needs {key} {unit} (its keys: {keys})"),
            )
        })
    };
    let need_list = |key: &str, unit: &str| -> Result<Vec<f64>> {
        r.f64_list(key)?.ok_or_else(|| {
            r.missing(
                key,
                &format!("a table pad needs the list {key} {unit} (its keys: {keys})"),
            )
        })
    };
    let law =
        match model {
            "maxwell" => {
                let branches = r.tables("branch")?;
                let branches = branches
                    .iter()
                    .map(|b| {
                        b.finish()?;
                        Ok(MaxwellBranch {
                            stiffness: b.required_f64("stiffness")?,
                            relaxation_time: b.required_f64("relaxation_time")?,
                        })
                    })
                    .collect::<Result<Vec<_>>>()?;
                let stiffness = need("stiffness", "[N/m]")?;
                if branches.is_empty() {
                    return Err(r.missing(
                    "branch",
                    "a maxwell pad needs at least one [[pad.branch]] table with stiffness [N/m] \
                     and relaxation_time [s] (without branches it is a kelvin-voigt pad)",
                ));
                }
                PadLaw::Maxwell(Prony {
                    long_term_stiffness: stiffness,
                    damping: r.f64("damping")?.unwrap_or(0.0),
                    branches,
                })
            }
            "fractional-zener" => PadLaw::FractionalZener {
                static_stiffness: need("static_stiffness", "[N/m]")?,
                high_frequency_stiffness: need("high_frequency_stiffness", "[N/m]")?,
                relaxation_time: need("relaxation_time", "[s]")?,
                order: need("order", "[-], in (0, 1]")?,
            },
            "table" => PadLaw::Table(MeasuredTable {
                frequency_hz: need_list("frequency", "[Hz]")?,
                storage_stiffness: need_list("storage_stiffness", "[N/m]")?,
                loss_factor: match r.f64_or_list("loss_factor")? {
                    Some(FloatOrList::List(v)) => v,
                    Some(FloatOrList::One(v)) => {
                        return Err(r.invalid(
                            "loss_factor",
                            v,
                            "a table pad takes a list of loss factors [-], one per frequency",
                        ))
                    }
                    None => need_list("loss_factor", "[-]")?,
                },
                static_stiffness: need("static_stiffness", "[N/m]")?,
            }),
            _ => PadLaw::KelvinVoigt {
                stiffness: need("stiffness", "[N/m]")?,
                damping: need("damping", "[N s/m]")?,
                loss_factor: match r.f64_or_list("loss_factor")? {
                    None => 0.0,
                    Some(FloatOrList::One(v)) => v,
                    Some(FloatOrList::List(v)) => return Err(r.invalid(
                        "loss_factor",
                        format!("{v:?}"),
                        "a kelvin-voigt pad takes one hysteretic loss factor [-], not a list (a \
                         list of loss factors against frequency is a model = \"table\" pad)",
                    )),
                },
            },
        };
    let fitted_band_hz = match r.f64_list("fitted_band")? {
        None => None,
        Some(v) if v.len() == 2 => Some((v[0], v[1])),
        Some(v) => {
            return Err(r.invalid(
                "fitted_band",
                format!("{v:?}"),
                "must be two frequencies [lo, hi] [Hz]",
            ))
        }
    };
    let temperature = match r.table("temperature")? {
        Some(t) => Some(read_temperature(&t)?),
        None => None,
    };
    let preload = match r.table("preload")? {
        Some(mut p) => Some(read_preload(&mut p)?),
        None => None,
    };
    let pad = Pad {
        law,
        fitted_band_hz,
        temperature,
        preload,
        storage_only: false,
        width: r.f64("width")?.unwrap_or(0.0),
    };
    pad.validate()?;
    Ok(pad)
}

/// Reads `[pad.temperature]`: the temperature and its shift law; exactly one law must be given.
fn read_temperature(t: &Reader<'_>) -> Result<Temperature> {
    t.finish()?;
    let value = t.required_f64("value")?;
    let reference = t.required_f64("reference")?;
    let shift = match (
        t.f64("wlf_c1")?,
        t.f64("wlf_c2")?,
        t.f64("activation_energy")?,
    ) {
        (Some(c1), Some(c2), None) => ShiftLaw::Wlf { c1, c2 },
        (None, None, Some(activation_energy)) => ShiftLaw::Arrhenius { activation_energy },
        (None, None, None) => {
            return Err(t.missing(
                "wlf_c1",
                "a pad temperature needs its shift constants: wlf_c1 [-] and wlf_c2 [K] \
                 (Williams-Landel-Ferry) or activation_energy [J/mol] (Arrhenius)",
            ))
        }
        (Some(_), None, None) => {
            return Err(t.missing("wlf_c2", "the WLF law needs wlf_c2 [K] with wlf_c1"))
        }
        (None, Some(_), None) => {
            return Err(t.missing("wlf_c1", "the WLF law needs wlf_c1 [-] with wlf_c2"))
        }
        (_, _, Some(e)) => {
            return Err(t.invalid(
                "activation_energy",
                e,
                "give either the WLF constants (wlf_c1, wlf_c2) or an Arrhenius \
                 activation_energy, not both",
            ))
        }
    };
    let temperature = Temperature {
        value,
        reference,
        shift,
    };
    temperature.validate()?;
    Ok(temperature)
}

/// Reads `[pad.preload]`: the static curve and preload; each law needs its own keys and no
/// others.
fn read_preload(p: &mut Reader<'_>) -> Result<Preload> {
    let law = p.required_choice("law")?;
    p.set_kind(law);
    p.finish()?;
    let own: &[&str] = match law {
        "exponential" => &["tangent_stiffness", "force_scale"],
        "power" => &["coefficient", "exponent"],
        _ => &["deflection", "force"],
    };
    let need = |key: &str, unit: &str| -> Result<f64> {
        p.f64(key)?.ok_or_else(|| {
            p.missing(
                key,
                &format!(
                    "the {law} static curve needs {} (give {key} {unit})",
                    own.join(" and ")
                ),
            )
        })
    };
    let curve = match law {
        "exponential" => StaticCurve::Exponential {
            tangent_stiffness: need("tangent_stiffness", "[N/m]")?,
            force_scale: need("force_scale", "[N]")?,
        },
        "power" => StaticCurve::Power {
            coefficient: need("coefficient", "[N/m^m]")?,
            exponent: need("exponent", "[-]")?,
        },
        _ => {
            let list = |key: &str, unit: &str| -> Result<Vec<f64>> {
                p.f64_list(key)?.ok_or_else(|| {
                    p.missing(
                        key,
                        &format!(
                            "the table static curve needs the lists deflection [m] and force \
                             [N] (give {key} {unit})"
                        ),
                    )
                })
            };
            StaticCurve::table(list("deflection", "[m]")?, list("force", "[N]")?)?
        }
    };
    let preload = Preload {
        curve,
        reference: p.required_f64("reference")?,
        value: p.f64("value")?,
    };
    preload.validate()?;
    Ok(preload)
}
