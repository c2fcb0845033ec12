//! What a run reports of each wheel ([`WheelSummary`] in [`crate::timedomain::RunSummary`]):
//! the largest and smallest contact force and how long the contact was lost, over the state
//! at t = 0 and every step (not only the recorded rows: a file written with `every = n` holds
//! every n-th). Updated every step from the contact forces ([`WheelExtremes::update`],
//! allocation-free), saved in a run's checkpoints ([`WheelState`]).

use crate::error::Result;
use crate::linalg::{copy_into, restore_into};
use crate::timedomain::interaction::Interaction;
use crate::timedomain::state::WheelState;

/// One wheel over a whole run.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSummary {
    /// Label, e.g. `"vehicle[0] wheel 1"` (on two rails `"vehicle[0] wheel 1 left"`).
    pub label: String,
    /// Rail of the wheel on a two-rail track: 0 left, 1 right; `None` on one rail.
    pub rail: Option<usize>,
    /// Static load of the wheel [N] (its contact force in the static equilibrium; on two
    /// rails one wheel's, as the scenario's `static_load` is).
    pub static_load: f64,
    /// Largest contact force [N], compression positive.
    pub max_contact_force: f64,
    /// Smallest contact force [N] (0: the contact was lost at least once).
    pub min_contact_force: f64,
    /// Number of instants (t = 0 and the steps) at which the contact force was not positive
    /// (the contact lost; `/vehicle/in_contact` = 0 in the recorded rows).
    pub contact_lost_steps: usize,
    /// How long the contact was lost [s]: `contact_lost_steps` times the time step.
    pub contact_lost_time: f64,
}

/// The running extremes of the wheels' contact forces (wheels first among the contacts, in
/// the order of [`Interaction::wheel_label`]).
#[derive(Debug, Clone, Default)]
pub struct WheelExtremes {
    max: Vec<f64>,
    min: Vec<f64>,
    lost: Vec<usize>,
}

impl WheelExtremes {
    /// A tracker of `wheels` wheels (0 for a run without vehicles).
    pub fn new(wheels: usize) -> Self {
        WheelExtremes {
            max: vec![f64::NEG_INFINITY; wheels],
            min: vec![f64::INFINITY; wheels],
            lost: vec![0; wheels],
        }
    }

    /// Takes the contact forces [N] of one instant (wheels, then unilateral supports; the
    /// supports are ignored).
    pub fn update(&mut self, contact_forces: &[f64]) {
        for (j, &f) in contact_forces.iter().take(self.max.len()).enumerate() {
            self.max[j] = self.max[j].max(f);
            self.min[j] = self.min[j].min(f);
            if f.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                self.lost[j] += 1;
            }
        }
    }

    /// The summary of each wheel of `interaction` for a run with time step `time_step` [s]
    /// (empty without vehicles).
    pub fn summaries(
        &self,
        interaction: Option<&Interaction>,
        time_step: f64,
    ) -> Vec<WheelSummary> {
        let Some(interaction) = interaction else {
            return Vec::new();
        };
        let two_rails = interaction.rail_count() == 2;
        let loads = interaction.static_wheel_loads();
        interaction
            .wheel_rails()
            .take(self.max.len())
            .enumerate()
            .map(|(j, rail)| WheelSummary {
                label: interaction.wheel_label(j),
                rail: two_rails.then_some(rail),
                static_load: loads.get(j).copied().unwrap_or(f64::NAN),
                max_contact_force: self.max[j],
                min_contact_force: self.min[j],
                contact_lost_steps: self.lost[j],
                contact_lost_time: self.lost[j] as f64 * time_step,
            })
            .collect()
    }

    /// Copies the running extremes into `into` (allocation-free once `into` has the lengths):
    /// for a checkpoint of the run.
    pub fn save_state(&self, into: &mut WheelState) {
        copy_into(&mut into.contact_force[0], &self.max);
        copy_into(&mut into.contact_force[1], &self.min);
        into.contact_lost_steps.clear();
        into.contact_lost_steps.extend_from_slice(&self.lost);
    }

    /// Sets the running extremes saved by [`WheelExtremes::save_state`] of a tracker of as many
    /// wheels; errors when a length is not theirs.
    pub fn restore_state(&mut self, from: &WheelState) -> Result<()> {
        restore_into(
            &mut self.max,
            &from.contact_force[0],
            "wheel force extremes",
        )?;
        restore_into(
            &mut self.min,
            &from.contact_force[1],
            "wheel force extremes",
        )?;
        if from.contact_lost_steps.len() != self.lost.len() {
            return Err(crate::Error::Numerical(format!(
                "the run state's contact-loss counts have {} values, the run {}",
                from.contact_lost_steps.len(),
                self.lost.len()
            )));
        }
        self.lost.copy_from_slice(&from.contact_lost_steps);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extremes_and_lost_contact_follow_the_forces_given() {
        // Two wheels and one support (ignored); the expected values are read off the input.
        let mut w = WheelExtremes::new(2);
        for f in [
            [5.0, 1.0, 9.0],
            [7.0, 0.0, 9.0],
            [-0.0, 3.0, 9.0],
            [6.0, 0.0, 9.0],
        ] {
            w.update(&f);
        }
        assert_eq!(w.max, [7.0, 3.0]);
        assert_eq!(w.min, [0.0, 0.0]);
        assert_eq!(w.lost, [1, 2]);
        let mut saved = WheelState::default();
        w.save_state(&mut saved);
        let mut back = WheelExtremes::new(2);
        back.restore_state(&saved).unwrap();
        assert_eq!((back.max, back.min, back.lost), (w.max, w.min, w.lost));
        assert!(WheelExtremes::new(3).restore_state(&saved).is_err());
    }
}
