//! What a run with vehicles records about them (the `/vehicle` group of the result file):
//! the layout given once to [`crate::timedomain::Recorder::begin_vehicles`] and one
//! [`VehicleRow`] with every probe row ([`crate::timedomain::Recorder::vehicle_row`]), filled
//! from the [`Interaction`] into preallocated buffers ([`VehicleBuffers`], allocation-free).

use crate::irregularity::{RailIrregularity, RailProfile};
use crate::timedomain::interaction::Interaction;

/// Most samples of the rail's profile written to the layout (a grid finer than that is
/// coarsened; the profile under each wheel is recorded exactly in every row).
pub const MAX_PROFILE_SAMPLES: usize = 1 << 20;

/// Static description of the vehicles of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleLayout {
    /// Label of each wheel, e.g. `"vehicle[0] wheel 1"`, leading wheel of each vehicle first.
    pub wheel_labels: Vec<String>,
    /// The vehicle of each wheel (index of its `[[vehicle]]` table).
    pub wheel_vehicle: Vec<usize>,
    /// Per vehicle, the name and unit (`"m"` or `"rad"`) of each DOF, in the order of
    /// [`VehicleRow::vehicle_displacement`].
    pub vehicle_dofs: Vec<Vec<(String, &'static str)>>,
    /// Label of each unilateral support (hanging sleeper).
    pub support_labels: Vec<String>,
    /// Static load of each wheel [N] (the contact force of the static equilibrium).
    pub static_wheel_load: Vec<f64>,
    /// Positions [m] of the samples of the rail's profile (empty for a smooth rail).
    pub profile_x: Vec<f64>,
    /// The rail's profile `r(x)` [m] at `profile_x` (positive up); on two rails the left
    /// rail's.
    pub profile_r: Vec<f64>,
    /// Two rails: the right rail's profile, its sample positions [m] and values [m] (positive
    /// up; both empty for a smooth right rail); `None` on one rail.
    pub right_profile: Option<(Vec<f64>, Vec<f64>)>,
    /// Sleeper positions [m] (for plots: contact force against position, sleepers marked).
    pub sleeper_x: Vec<f64>,
}

/// The vehicles' state at one recorded instant. Wheel slices are indexed like
/// [`VehicleLayout::wheel_labels`].
#[derive(Debug, Clone, Copy)]
pub struct VehicleRow<'a> {
    /// Time [s].
    pub time: f64,
    /// Position of each wheel [m].
    pub position: &'a [f64],
    /// Contact force of each wheel [N], compression positive.
    pub contact_force: &'a [f64],
    /// Contact compression of each wheel [m].
    pub compression: &'a [f64],
    /// Displacement of each wheel [m], positive down.
    pub wheel_displacement: &'a [f64],
    /// Rail displacement under each wheel [m], positive down.
    pub rail_displacement: &'a [f64],
    /// The irregularity under each wheel `r(x) - e(s)` [m] (rail profile minus the drop of a
    /// wheel defect).
    pub irregularity: &'a [f64],
    /// 1 where the wheel is in contact (force > 0), else 0.
    pub in_contact: &'a [u8],
    /// Every vehicle's DOFs [m, rad], vehicles one after the other.
    pub vehicle_displacement: &'a [f64],
    /// Force of each unilateral support [N], compression positive.
    pub support_force: &'a [f64],
    /// Compression of each unilateral support [m]: the sleeper's displacement minus its gap
    /// (negative: the gap is open by that much).
    pub support_compression: &'a [f64],
    /// 1 where the support is closed (compression > 0: the sleeper is down on its ballast),
    /// else 0.
    pub support_in_contact: &'a [u8],
}

/// Preallocated buffers of the vehicle rows of a run.
#[derive(Debug, Clone, Default)]
pub struct VehicleBuffers {
    position: Vec<f64>,
    contact_force: Vec<f64>,
    compression: Vec<f64>,
    wheel_displacement: Vec<f64>,
    rail_displacement: Vec<f64>,
    irregularity: Vec<f64>,
    in_contact: Vec<u8>,
    vehicle_displacement: Vec<f64>,
    support_force: Vec<f64>,
    support_compression: Vec<f64>,
    support_in_contact: Vec<u8>,
}

/// Sample spacing [m] that shows an irregularity's shape.
fn sample_spacing(part: &RailIrregularity) -> f64 {
    match part {
        RailIrregularity::Sinusoid(s) => s.wavelength / 32.0,
        RailIrregularity::Random(p) => p.spacing,
        RailIrregularity::Measured(p) => {
            p.x.windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min)
        }
        RailIrregularity::DippedJoint(j) => j.half_width / 100.0,
    }
}

/// Samples of `profile` over `[start, end]` [m], at the finest spacing its parts need (at most
/// [`MAX_PROFILE_SAMPLES`]); empty for a smooth rail.
pub fn sample_profile(profile: &RailProfile, start: f64, end: f64) -> (Vec<f64>, Vec<f64>) {
    if profile.is_smooth() || end <= start {
        return (Vec::new(), Vec::new());
    }
    let h = profile
        .parts
        .iter()
        .map(sample_spacing)
        .fold(f64::INFINITY, f64::min);
    let count = (((end - start) / h).ceil() as usize + 1).clamp(2, MAX_PROFILE_SAMPLES);
    let step = (end - start) / (count - 1) as f64;
    let x: Vec<f64> = (0..count).map(|i| start + i as f64 * step).collect();
    let r = x.iter().map(|&x| profile.elevation(x)).collect();
    (x, r)
}

impl VehicleBuffers {
    /// Buffers sized for `interaction`.
    pub fn new(interaction: &Interaction) -> Self {
        let nw = interaction.wheel_count();
        let nv: usize = interaction.vehicle_models().map(|m| m.dof_count()).sum();
        let ns = interaction.contact_count() - nw;
        VehicleBuffers {
            position: vec![0.0; nw],
            contact_force: vec![0.0; nw],
            compression: vec![0.0; nw],
            wheel_displacement: vec![0.0; nw],
            rail_displacement: vec![0.0; nw],
            irregularity: vec![0.0; nw],
            in_contact: vec![0; nw],
            vehicle_displacement: vec![0.0; nv],
            support_force: vec![0.0; ns],
            support_compression: vec![0.0; ns],
            support_in_contact: vec![0; ns],
        }
    }

    /// Fills the buffers from the current state of `interaction` (allocation-free) and returns
    /// the row at time `time` [s].
    pub fn fill(&mut self, interaction: &Interaction, time: f64) -> VehicleRow<'_> {
        let nw = interaction.wheel_count();
        let forces = interaction.forces();
        let compressions = interaction.compressions();
        for (b, x) in self.position.iter_mut().zip(interaction.wheel_positions()) {
            *b = x;
        }
        self.contact_force.copy_from_slice(&forces[..nw]);
        self.compression.copy_from_slice(&compressions[..nw]);
        self.support_force.copy_from_slice(&forces[nw..]);
        self.support_compression
            .copy_from_slice(&compressions[nw..]);
        for (b, d) in self.support_in_contact.iter_mut().zip(&compressions[nw..]) {
            *b = u8::from(*d > 0.0);
        }
        for (b, z) in self
            .wheel_displacement
            .iter_mut()
            .zip(interaction.wheel_displacements())
        {
            *b = z;
        }
        for (b, w) in self
            .rail_displacement
            .iter_mut()
            .zip(interaction.rail_displacements())
        {
            *b = w;
        }
        for (b, r) in self
            .irregularity
            .iter_mut()
            .zip(interaction.wheel_irregularities())
        {
            *b = r;
        }
        for (b, f) in self.in_contact.iter_mut().zip(&forces[..nw]) {
            *b = u8::from(*f > 0.0);
        }
        let mut k = 0;
        for v in 0..interaction.vehicle_count() {
            let z = interaction.vehicle_displacement(v);
            self.vehicle_displacement[k..k + z.len()].copy_from_slice(z);
            k += z.len();
        }
        VehicleRow {
            time,
            position: &self.position,
            contact_force: &self.contact_force,
            compression: &self.compression,
            wheel_displacement: &self.wheel_displacement,
            rail_displacement: &self.rail_displacement,
            irregularity: &self.irregularity,
            in_contact: &self.in_contact,
            vehicle_displacement: &self.vehicle_displacement,
            support_force: &self.support_force,
            support_compression: &self.support_compression,
            support_in_contact: &self.support_in_contact,
        }
    }
}

/// The layout of the vehicles of `interaction` on a mesh from `start` to `end` [m] with
/// sleepers at `sleeper_x` [m]; `profile` is the rail's profile (on two rails the left one),
/// `right_profile` the right rail's on two rails.
pub fn layout(
    interaction: &Interaction,
    profile: &RailProfile,
    right_profile: Option<&RailProfile>,
    start: f64,
    end: f64,
    sleeper_x: Vec<f64>,
) -> VehicleLayout {
    let mut wheel_labels = Vec::new();
    let mut wheel_vehicle = Vec::new();
    let mut vehicle_dofs = Vec::new();
    let mut contact = 0;
    for (v, model) in interaction.vehicle_models().enumerate() {
        for _ in 0..model.wheel_count() {
            wheel_labels.push(interaction.wheel_label(contact));
            wheel_vehicle.push(v);
            contact += 1;
        }
        vehicle_dofs.push(
            model
                .dof_names
                .iter()
                .cloned()
                .zip(model.dof_units.iter().copied())
                .collect(),
        );
    }
    let (profile_x, profile_r) = sample_profile(profile, start, end);
    VehicleLayout {
        wheel_labels,
        wheel_vehicle,
        vehicle_dofs,
        support_labels: interaction.support_labels().map(str::to_string).collect(),
        static_wheel_load: interaction.static_wheel_loads().to_vec(),
        profile_x,
        profile_r,
        right_profile: right_profile.map(|p| sample_profile(p, start, end)),
        sleeper_x,
    }
}
