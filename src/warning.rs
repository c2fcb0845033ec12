//! The warnings of a run, a sweep or a study: what is legal but unwise, one [`Warning`] each.
//!
//! A warning never stops anything: the CLI prints it on stderr (`warning: {text}`), a result
//! file records its text in the root attribute `warnings` and its kind ([`Warning::kind`]) in
//! `warning_kinds`, in the same order. The library never prints them.
//!
//! This room knows no scenario keys of its own: the layer that raises a warning gives the key
//! path it concerns as data (the scenario layer for [`Warning::ImplausibleValue`], the run's
//! checks for the others, which name the keys they check).

use std::fmt;

/// One warning. [`fmt::Display`] gives its text as printed and recorded.
#[derive(Debug, Clone, PartialEq)]
pub enum Warning {
    /// A time step with fewer than the advised steps per time scale of a load or of a vehicle's
    /// excitation (the trapezoidal rule lengthens the period there); the text says by how much.
    CoarseTimeStep(String),
    /// A moving load or a vehicle that crosses more than one rail element per time step (its
    /// path is sampled coarser than the mesh).
    CoarseLoadPath(String),
    /// A record (`output.every`) too coarse for the loads' highest frequency.
    CoarseRecord(String),
    /// A pad's Maxwell branch that relaxes faster than half the time step (the branch force
    /// changes sign from step to step).
    FastPadRelaxation(String),
    /// A pad's temperature shift carries the frequencies that matter outside the band where its
    /// law is known (extrapolated).
    PadTemperatureShift(String),
    /// A measured pad table that covers less than the run's band (the fit extrapolates outside
    /// it).
    PadTableBand(String),
    /// The pads linearised uniformly about their preload at rest instead of per pad.
    PadPreloadUniform(String),
    /// More Slurm array tasks than runs in a sweep.
    IdleArrayTasks(String),
    /// A scenario value outside the range of real track, with the unit slip that would bring it
    /// inside.
    ImplausibleValue(Implausible),
    /// A result beyond anything a real track shows (a rail deflection over 50 mm, a contact
    /// force over 10 MN): the model or its input is wrong.
    AbsurdResult(Absurd),
}

impl Warning {
    /// The variant's name in snake_case (`coarse_time_step`, `implausible_value`): the
    /// structured form of the warning (result files' `warning_kinds`, Python).
    pub fn kind(&self) -> &'static str {
        match self {
            Warning::CoarseTimeStep(_) => "coarse_time_step",
            Warning::CoarseLoadPath(_) => "coarse_load_path",
            Warning::CoarseRecord(_) => "coarse_record",
            Warning::FastPadRelaxation(_) => "fast_pad_relaxation",
            Warning::PadTemperatureShift(_) => "pad_temperature_shift",
            Warning::PadTableBand(_) => "pad_table_band",
            Warning::PadPreloadUniform(_) => "pad_preload_uniform",
            Warning::IdleArrayTasks(_) => "idle_array_tasks",
            Warning::ImplausibleValue(_) => "implausible_value",
            Warning::AbsurdResult(_) => "absurd_result",
        }
    }

    /// Every kind [`Warning::kind`] gives, in declaration order (for the layout's docs).
    pub const KINDS: &'static [&'static str] = &[
        "coarse_time_step",
        "coarse_load_path",
        "coarse_record",
        "fast_pad_relaxation",
        "pad_temperature_shift",
        "pad_table_band",
        "pad_preload_uniform",
        "idle_array_tasks",
        "implausible_value",
        "absurd_result",
    ];
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::CoarseTimeStep(t)
            | Warning::CoarseLoadPath(t)
            | Warning::CoarseRecord(t)
            | Warning::FastPadRelaxation(t)
            | Warning::PadTemperatureShift(t)
            | Warning::PadTableBand(t)
            | Warning::PadPreloadUniform(t)
            | Warning::IdleArrayTasks(t) => f.write_str(t),
            Warning::ImplausibleValue(i) => i.fmt(f),
            Warning::AbsurdResult(a) => a.fmt(f),
        }
    }
}

/// The texts of `warnings` (as printed and recorded).
pub fn texts(warnings: &[Warning]) -> Vec<String> {
    warnings.iter().map(Warning::to_string).collect()
}

/// The kinds of `warnings` ([`Warning::kind`]), in the same order.
pub fn kinds(warnings: &[Warning]) -> Vec<String> {
    warnings.iter().map(|w| w.kind().to_string()).collect()
}

/// A unit slip: the unit probably meant and the value in SI it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitSlip {
    /// The unit probably meant (`MN/m`, `km/h`, `mm`).
    pub unit: String,
    /// The value converted from that unit to SI.
    pub si_value: f64,
}

/// A value outside its plausible range, in the key's SI unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Implausible {
    /// The key path as written (`pad.stiffness`, `vehicle[0].speed`, `load[1].peak`).
    pub key: String,
    /// The value, in `unit`.
    pub value: f64,
    /// The key's SI unit (`N/m`).
    pub unit: String,
    /// What the range stands for (`real pads`, `real track`).
    pub what: String,
    /// The plausible range `(low, high)` in `unit`.
    pub range: (f64, f64),
    /// The unit slip that brings the value inside the range, if one does.
    pub slip: Option<UnitSlip>,
}

impl fmt::Display for Implausible {
    /// `pad.stiffness = 100 N/m is 1e5 below real pads (1e7–1e10 N/m): MN/m meant? 1e8`; a
    /// speed also in km/h: `vehicle[0].speed = 120 m/s (432 km/h) is above ...`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi) = self.range;
        let unit = &self.unit;
        let value = number(self.value);
        write!(f, "{} = {value} {unit}", self.key)?;
        if unit == "m/s" {
            write!(f, " ({} km/h)", number(self.value * 3.6))?;
        }
        // A range from 0 up is one of magnitudes (a force up or down, a dip or a bump).
        let magnitude = if lo >= 0.0 {
            self.value.abs()
        } else {
            self.value
        };
        let (side, ratio) = if magnitude < lo {
            ("below", lo / magnitude)
        } else {
            ("above", magnitude / hi)
        };
        let range = format!("{}–{} {unit}", number(lo), number(hi));
        // A factor of ten or more is a power of ten; a smaller one is said as a factor.
        if magnitude > 0.0 && ratio.is_finite() && ratio >= 10.0 {
            write!(
                f,
                " is {} {side} {} ({range})",
                power_of_ten(ratio),
                self.what
            )?;
        } else {
            write!(f, " is {side} {} ({range})", self.what)?;
        }
        match &self.slip {
            Some(s) => write!(f, ": {} meant? {} {unit}", s.unit, number(s.si_value)),
            None => write!(f, ": legal, but check the unit (SI: {unit}) and the value"),
        }
    }
}

/// A result beyond real track.
#[derive(Debug, Clone, PartialEq)]
pub struct Absurd {
    /// What was measured (`the largest rail displacement`, `the largest contact force`).
    pub quantity: String,
    /// Its value in `unit` (SI).
    pub value: f64,
    /// The limit beyond which it is absurd, in `unit`.
    pub limit: f64,
    /// The SI unit (`m`, `N`).
    pub unit: String,
    /// What it suggests to check.
    pub hint: String,
}

impl fmt::Display for Absurd {
    /// `the largest rail displacement is 15.7 m, over 0.05 m (50 mm), beyond any real track:
    /// check ...`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let shown = |v: f64| match self.unit.as_str() {
            "m" => format!("{} m ({} mm)", number(v), number(v * 1e3)),
            "N" => format!("{} N ({} kN)", number(v), number(v * 1e-3)),
            u => format!("{} {u}", number(v)),
        };
        write!(
            f,
            "{} is {}, over {}, beyond any real track: {}",
            self.quantity,
            shown(self.value),
            shown(self.limit),
            self.hint
        )
    }
}

/// A number as a person writes it: 4 significant digits, `1e8` for a power of ten,
/// scientific notation outside [1e-3, 1e6).
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    let exponent = a.log10().floor();
    let mantissa = v / 10f64.powf(exponent);
    if (mantissa.abs() - 1.0).abs() < 1e-9 && !(1e-3..1e6).contains(&a) {
        return format!("{}1e{}", if v < 0.0 { "-" } else { "" }, exponent as i64);
    }
    if (1e-3..1e6).contains(&a) {
        let decimals = (3 - exponent as i64).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{:.3}", mantissa);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        format!("{s}e{}", exponent as i64)
    }
}

/// A ratio >= 10 as its nearest power of ten (`1e5`) or, off a power of ten, as `350x`.
fn power_of_ten(ratio: f64) -> String {
    let e = ratio.log10();
    if (e - e.round()).abs() < 0.05 {
        format!("1e{}", e.round() as i64)
    } else {
        format!("{}x", number(ratio))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pad(value: f64, slip: Option<(&str, f64)>) -> Warning {
        Warning::ImplausibleValue(Implausible {
            key: "pad.stiffness".into(),
            value,
            unit: "N/m".into(),
            what: "real pads".into(),
            range: (1e7, 1e10),
            slip: slip.map(|(u, v)| UnitSlip {
                unit: u.into(),
                si_value: v,
            }),
        })
    }

    #[test]
    fn an_implausible_pad_stiffness_reads_as_the_issue_writes_it() {
        // The text of issue 20, item 1.
        assert_eq!(
            pad(100.0, Some(("MN/m", 1e8))).to_string(),
            "pad.stiffness = 100 N/m is 1e5 below real pads (1e7–1e10 N/m): MN/m meant? 1e8 N/m"
        );
        assert_eq!(pad(100.0, None).kind(), "implausible_value");
    }

    #[test]
    fn a_speed_is_also_said_in_km_per_hour() {
        let w = Warning::ImplausibleValue(Implausible {
            key: "vehicle[0].speed".into(),
            value: 120.0,
            unit: "m/s".into(),
            what: "real trains".into(),
            range: (0.1, 100.0),
            slip: Some(UnitSlip {
                unit: "km/h".into(),
                si_value: 120.0 / 3.6,
            }),
        });
        assert_eq!(
            w.to_string(),
            "vehicle[0].speed = 120 m/s (432 km/h) is above real trains (0.1–100 m/s): km/h \
             meant? 33.33 m/s"
        );
    }

    #[test]
    fn a_force_upward_is_compared_by_its_magnitude() {
        let w = Warning::ImplausibleValue(Implausible {
            key: "load[0].peak".into(),
            value: -5e7,
            unit: "N".into(),
            what: "real loads".into(),
            range: (1.0, 2e6),
            slip: None,
        });
        assert_eq!(
            w.to_string(),
            "load[0].peak = -5e7 N is 25x above real loads (1–2e6 N): legal, but check the unit \
             (SI: N) and the value"
        );
    }

    #[test]
    fn numbers_are_written_as_a_person_writes_them() {
        assert_eq!(number(100.0), "100");
        assert_eq!(number(1e8), "1e8");
        assert_eq!(number(33.333333), "33.33");
        assert_eq!(number(2.1e11), "2.1e11");
        assert_eq!(number(0.0157), "0.0157");
        assert_eq!(number(-1e-5), "-1e-5");
    }

    #[test]
    fn every_variant_has_its_kind_listed() {
        let texts = [
            Warning::CoarseTimeStep(String::new()),
            Warning::CoarseLoadPath(String::new()),
            Warning::CoarseRecord(String::new()),
            Warning::FastPadRelaxation(String::new()),
            Warning::PadTemperatureShift(String::new()),
            Warning::PadTableBand(String::new()),
            Warning::PadPreloadUniform(String::new()),
            Warning::IdleArrayTasks(String::new()),
            pad(1.0, None),
            Warning::AbsurdResult(Absurd {
                quantity: String::new(),
                value: 1.0,
                limit: 0.05,
                unit: "m".into(),
                hint: String::new(),
            }),
        ];
        let kinds: Vec<&str> = texts.iter().map(Warning::kind).collect();
        assert_eq!(kinds, Warning::KINDS);
    }
}
