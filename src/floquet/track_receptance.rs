//! Receptance of the whole track, one rail or two, from the one-rail Floquet solvers.
//!
//! A two-rail track with equal rails splits into a symmetric and an antisymmetric motion
//! ([`Track::families`]), each a one-rail periodic problem with its own support
//! (`docs/models/two_rails.md`, "Decomposition"). Forces `F_left`, `F_right` split into a
//! symmetric part `s = (F_left + F_right) / 2` on both rails and an antisymmetric part
//! `+-d`, `d = (F_left - F_right) / 2`; with `H`, `U` the rail and seat receptances of the
//! one-rail problem of each family (unit force), the two-rail response is
//!
//! ```text
//! left rail  = s H_s + d H_a          right rail = s H_s - d H_a
//! left seat  = s U_s + d U_a          right seat = s U_s - d U_a
//! bounce     = s U_s                  roll       = d U_a / a      (a = l_P / 2)
//! ```
//!
//! (roll positive when the left seat moves down). [`FamilyWeights::combine`] is the one place
//! where this rule is written; time-domain users combine their per-family results with it too.
//!
//! A one-rail track is the half-track model: its one rail carries the symmetric load (the same
//! force on both rails of the real track), so it takes [`RailLoad::Both`] only.

use std::ops::{Add, Mul, Sub};

use num_complex::Complex64 as C64;
use rayon::prelude::*;

use super::receptance::{check_position, nearest_sleeper, LoadedTrack};
use crate::error::{Error, Result};
use crate::track::{Motion, PeriodicRail, Rails, Track};

/// Which rails a unit force [N] acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RailLoad {
    /// A unit force on the left rail only (two-rail track).
    Left,
    /// A unit force on each rail at the same `x`: the symmetric load, the only load of the
    /// one-rail (half-track) model.
    Both,
}

impl RailLoad {
    /// `"left"` or `"both"`.
    pub fn as_str(self) -> &'static str {
        match self {
            RailLoad::Left => "left",
            RailLoad::Both => "both",
        }
    }

    /// `"on the left rail"` or `"on both rails"`, for captions.
    pub fn phrase(self) -> &'static str {
        match self {
            RailLoad::Left => "on the left rail",
            RailLoad::Both => "on both rails",
        }
    }

    /// The forces on the left and right rail [N] of this unit load.
    pub fn forces(self) -> (f64, f64) {
        match self {
            RailLoad::Left => (1.0, 0.0),
            RailLoad::Both => (1.0, 1.0),
        }
    }
}

/// The response of one family's one-rail problem to its share of the load: rail and seat
/// (displacement [m], or receptance [m/N] for a unit force, real or complex).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyResponse<T> {
    /// Rail displacement (or receptance) at the response point.
    pub rail: T,
    /// Displacement (or receptance) of the pad seat on the sleeper.
    pub seat: T,
}

/// The response of a two-rail track, by side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoRailResponse<T> {
    /// Left rail [m] (or [m/N]).
    pub left_rail: T,
    /// Right rail [m] (or [m/N]).
    pub right_rail: T,
    /// Left seat of the sleeper [m] (or [m/N]).
    pub left_seat: T,
    /// Right seat of the sleeper [m] (or [m/N]).
    pub right_seat: T,
    /// Sleeper bounce, the mean of the seats [m] (or [m/N]).
    pub bounce: T,
    /// Sleeper roll, positive when the left seat moves down [rad] (or [rad/N]).
    pub roll: T,
}

/// How much of each family's unit-force response a pair of rail forces excites
/// (`docs/models/two_rails.md`, "Decomposition"): the symmetric factor `(F_left + F_right) / 2` and
/// the antisymmetric factor `(F_left - F_right) / 2` [N].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyWeights {
    /// Factor on the symmetric family's unit-force response [N].
    pub symmetric: f64,
    /// Factor on the antisymmetric family's unit-force response [N].
    pub antisymmetric: f64,
}

impl FamilyWeights {
    /// The weights of forces `left`, `right` [N] at the same `x`.
    pub fn of_forces(left: f64, right: f64) -> Self {
        FamilyWeights {
            symmetric: 0.5 * (left + right),
            antisymmetric: 0.5 * (left - right),
        }
    }

    /// The weights of a unit load (`Left`: 1/2 and 1/2; `Both`: 1 and 0).
    pub fn of_load(load: RailLoad) -> Self {
        let (left, right) = load.forces();
        Self::of_forces(left, right)
    }

    /// The two-rail response from the families' unit-force responses (the module's rule);
    /// `antisymmetric` may be `None` only when its weight is zero (it is then not needed).
    /// `rail_seat_distance` is `l_P` [m]. Works for receptances (complex) and for
    /// time-domain displacements (real) alike.
    pub fn combine<T>(
        &self,
        symmetric: FamilyResponse<T>,
        antisymmetric: Option<FamilyResponse<T>>,
        rail_seat_distance: f64,
    ) -> TwoRailResponse<T>
    where
        T: Copy + Default + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>,
    {
        debug_assert!(antisymmetric.is_some() || self.antisymmetric == 0.0);
        let zero = FamilyResponse {
            rail: T::default(),
            seat: T::default(),
        };
        let anti = antisymmetric.unwrap_or(zero);
        let (s, d) = (self.symmetric, self.antisymmetric);
        let half_distance = 0.5 * rail_seat_distance;
        TwoRailResponse {
            left_rail: symmetric.rail * s + anti.rail * d,
            right_rail: symmetric.rail * s - anti.rail * d,
            left_seat: symmetric.seat * s + anti.seat * d,
            right_seat: symmetric.seat * s - anti.seat * d,
            bounce: symmetric.seat * s,
            roll: anti.seat * (d / half_distance),
        }
    }
}

/// The receptances of the whole track at one frequency for a unit load at `force_x`.
/// On one rail only `rail` and `sleeper` exist (the other fields are `None`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackResponse {
    /// The loaded rail (the left one) at the response point [m/N].
    pub rail: C64,
    /// The seat under the loaded rail on the chosen sleeper [m/N].
    pub sleeper: C64,
    /// The other (right) rail at the same `x` [m/N]; two rails only.
    pub other_rail: Option<C64>,
    /// Bounce of the chosen sleeper [m/N]; two rails only.
    pub sleeper_bounce: Option<C64>,
    /// Roll of the chosen sleeper, positive when the left seat moves down [rad/N]; two rails
    /// only.
    pub sleeper_roll: Option<C64>,
}

/// A receptance sweep of the whole track; on one rail the two-rail fields are `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackReceptanceSweep {
    /// The load.
    pub load: RailLoad,
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// The loaded rail at the response point [m/N].
    pub rail: Vec<C64>,
    /// The seat under the loaded rail on the chosen sleeper [m/N].
    pub sleeper: Vec<C64>,
    /// The other rail at the response point [m/N]; two rails only.
    pub other_rail: Option<Vec<C64>>,
    /// Sleeper bounce [m/N]; two rails only.
    pub sleeper_bounce: Option<Vec<C64>>,
    /// Sleeper roll [rad/N]; two rails only.
    pub sleeper_roll: Option<Vec<C64>>,
}

/// The harmonic field of the whole track under a unit load at one frequency: one solved
/// one-rail problem per excited family.
#[derive(Debug, Clone)]
pub struct LoadedWholeTrack {
    rails: Rails,
    weights: FamilyWeights,
    rail_seat_distance: f64,
    symmetric: LoadedTrack,
    antisymmetric: Option<LoadedTrack>,
}

impl LoadedWholeTrack {
    /// Rail receptance of the loaded (left) rail at `x` [m/N] (on one rail: the rail).
    pub fn rail(&self, x: f64) -> C64 {
        let rail_only = |loaded: &LoadedTrack| FamilyResponse {
            rail: loaded.rail(x),
            seat: C64::default(),
        };
        let symmetric = rail_only(&self.symmetric);
        match self.rails {
            Rails::One => symmetric.rail,
            Rails::Two => {
                self.weights
                    .combine(
                        symmetric,
                        self.antisymmetric.as_ref().map(rail_only),
                        self.rail_seat_distance,
                    )
                    .left_rail
            }
        }
    }

    /// All receptances with the rails at `response_x` [m] and sleeper `sleeper_index` (at
    /// `sleeper_index * l`).
    pub fn response_at(&self, response_x: f64, sleeper_index: i64) -> TrackResponse {
        let family = |loaded: &LoadedTrack| FamilyResponse {
            rail: loaded.rail(response_x),
            seat: loaded.sleeper(sleeper_index),
        };
        let symmetric = family(&self.symmetric);
        match self.rails {
            Rails::One => TrackResponse {
                rail: symmetric.rail,
                sleeper: symmetric.seat,
                other_rail: None,
                sleeper_bounce: None,
                sleeper_roll: None,
            },
            Rails::Two => {
                let both = self.weights.combine(
                    symmetric,
                    self.antisymmetric.as_ref().map(family),
                    self.rail_seat_distance,
                );
                TrackResponse {
                    rail: both.left_rail,
                    sleeper: both.left_seat,
                    other_rail: Some(both.right_rail),
                    sleeper_bounce: Some(both.bounce),
                    sleeper_roll: Some(both.roll),
                }
            }
        }
    }
}

/// Receptance calculator of the whole infinite track (one or two rails).
#[derive(Debug, Clone)]
pub struct TrackReceptance {
    rails: Rails,
    spacing: f64,
    rail_seat_distance: f64,
    symmetric: PeriodicRail,
    antisymmetric: Option<PeriodicRail>,
}

impl TrackReceptance {
    /// The receptance of `track` (checked; a two-rail track needs its antisymmetric support,
    /// i.e. the roll data when the sleeper rolls).
    pub fn new(track: &Track) -> Result<Self> {
        track.validate()?;
        track.pad.require_point("the Floquet receptance")?;
        let mut symmetric = None;
        let mut antisymmetric = None;
        for family in track.families() {
            match family.motion {
                Motion::Single | Motion::Symmetric => symmetric = Some(family.problem),
                Motion::Antisymmetric => antisymmetric = Some(family.problem),
            }
        }
        let symmetric = symmetric.expect("every track has a symmetric (or single) family");
        if track.rails == Rails::Two && antisymmetric.is_none() {
            return Err(Error::MissingParameter {
                key: "sleeper.rotational_inertia".into(),
                allowed: "the antisymmetric motion of a two-rail track needs the roll data of the sleeper".into(),
            });
        }
        Ok(TrackReceptance {
            rails: track.rails,
            spacing: track.sleeper_spacing(),
            rail_seat_distance: track.sleeper.rail_seat_distance,
            symmetric,
            antisymmetric,
        })
    }

    /// One rail or two.
    pub fn rails(&self) -> Rails {
        self.rails
    }

    /// The default load: the left rail on two rails, [`RailLoad::Both`] (the half-track's
    /// symmetric load) on one.
    pub fn default_load(&self) -> RailLoad {
        match self.rails {
            Rails::One => RailLoad::Both,
            Rails::Two => RailLoad::Left,
        }
    }

    fn check_load(&self, load: RailLoad) -> Result<()> {
        if self.rails == Rails::One && load != RailLoad::Both {
            return Err(Error::invalid(
                "rail",
                load.as_str(),
                "a one-rail track (the half-track model) carries the same force on both rails \
                 only; a force on one rail needs [track] rails = 2",
            ));
        }
        Ok(())
    }

    /// Decay [dB/m] of the least attenuated Floquet wave that `load` excites at
    /// `frequency_hz` [Hz] (`20 log10(e) Im lambda`, over the excited families).
    pub fn least_attenuated_decay_db_per_m(
        &self,
        frequency_hz: f64,
        load: RailLoad,
    ) -> Result<f64> {
        self.check_load(load)?;
        super::receptance::check_frequency(frequency_hz)?;
        let weights = FamilyWeights::of_load(load);
        let mut problems = vec![&self.symmetric];
        if let (Some(problem), true) = (&self.antisymmetric, weights.antisymmetric != 0.0) {
            problems.push(problem);
        }
        Ok(problems
            .into_iter()
            .map(|p| {
                super::decay_db_per_m(super::Cell::new(p, frequency_hz).propagation_constants()[0])
            })
            .fold(f64::INFINITY, f64::min))
    }

    /// Solves the track for `load` at `force_x` [m] at `frequency_hz` [Hz].
    pub fn loaded(
        &self,
        frequency_hz: f64,
        force_x: f64,
        load: RailLoad,
    ) -> Result<LoadedWholeTrack> {
        self.check_load(load)?;
        let weights = FamilyWeights::of_load(load);
        let symmetric = LoadedTrack::new(&self.symmetric, frequency_hz, force_x)?;
        let antisymmetric = match (&self.antisymmetric, weights.antisymmetric != 0.0) {
            (Some(problem), true) => Some(LoadedTrack::new(problem, frequency_hz, force_x)?),
            _ => None,
        };
        Ok(LoadedWholeTrack {
            rails: self.rails,
            weights,
            rail_seat_distance: self.rail_seat_distance,
            symmetric,
            antisymmetric,
        })
    }

    /// All receptances at one frequency: force at `force_x`, rails at `response_x`, sleeper
    /// `sleeper_index` (at `sleeper_index * l`) [m].
    pub fn at(
        &self,
        frequency_hz: f64,
        force_x: f64,
        response_x: f64,
        sleeper_index: i64,
        load: RailLoad,
    ) -> Result<TrackResponse> {
        check_position("response position", response_x)?;
        Ok(self
            .loaded(frequency_hz, force_x, load)?
            .response_at(response_x, sleeper_index))
    }

    /// Transfer receptances of the loaded rail at every `response_x` [m] for a force at
    /// `force_x` [m], one frequency (one solve per family, then evaluated at each point).
    pub fn rail_transfers(
        &self,
        frequency_hz: f64,
        force_x: f64,
        response_x: &[f64],
        load: RailLoad,
    ) -> Result<Vec<C64>> {
        for &x in response_x {
            check_position("response position", x)?;
        }
        let loaded = self.loaded(frequency_hz, force_x, load)?;
        Ok(response_x.iter().map(|&x| loaded.rail(x)).collect())
    }

    /// A sweep over `frequencies_hz` (in parallel; the result does not depend on the thread
    /// count): rails at `response_x` [m], sleeper `sleeper_index` (default: the one nearest
    /// the force).
    pub fn sweep(
        &self,
        frequencies_hz: &[f64],
        force_x: f64,
        response_x: f64,
        sleeper_index: Option<i64>,
        load: RailLoad,
    ) -> Result<TrackReceptanceSweep> {
        self.check_load(load)?;
        check_position("response position", response_x)?;
        let sleeper = sleeper_index.unwrap_or_else(|| nearest_sleeper(force_x, self.spacing));
        check_position("sleeper position", sleeper as f64 * self.spacing)?;
        let responses: Vec<TrackResponse> = frequencies_hz
            .par_iter()
            .with_min_len(64)
            .map(|&f| self.at(f, force_x, response_x, sleeper, load))
            .collect::<Result<_>>()?;
        let two = self.rails == Rails::Two;
        let column = |pick: fn(&TrackResponse) -> Option<C64>| -> Option<Vec<C64>> {
            two.then(|| {
                responses
                    .iter()
                    .map(|r| pick(r).unwrap_or_default())
                    .collect()
            })
        };
        Ok(TrackReceptanceSweep {
            load,
            frequency_hz: frequencies_hz.to_vec(),
            rail: responses.iter().map(|r| r.rail).collect(),
            sleeper: responses.iter().map(|r| r.sleeper).collect(),
            other_rail: column(|r| r.other_rail),
            sleeper_bounce: column(|r| r.sleeper_bounce),
            sleeper_roll: column(|r| r.sleeper_roll),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The combination rule on numbers chosen by hand: a unit force on the left rail is half
    /// a symmetric and half an antisymmetric unit load (docs/models/two_rails.md).
    #[test]
    fn left_load_is_half_symmetric_half_antisymmetric() {
        let w = FamilyWeights::of_load(RailLoad::Left);
        let r = w.combine(
            FamilyResponse {
                rail: 4.0,
                seat: 2.0,
            },
            Some(FamilyResponse {
                rail: 2.0,
                seat: 1.0,
            }),
            2.0,
        );
        assert_eq!(
            r,
            TwoRailResponse {
                left_rail: 3.0,
                right_rail: 1.0,
                left_seat: 1.5,
                right_seat: 0.5,
                bounce: 1.0,
                roll: 0.5,
            }
        );
        // roll and bounce reproduce the seats: u_left = z + a theta, u_right = z - a theta
        assert_eq!(r.bounce + 1.0 * r.roll, r.left_seat);
        assert_eq!(r.bounce - 1.0 * r.roll, r.right_seat);
    }

    /// The same force on both rails excites the symmetric family only.
    #[test]
    fn both_rails_load_is_symmetric() {
        let w = FamilyWeights::of_load(RailLoad::Both);
        assert_eq!(
            w,
            FamilyWeights {
                symmetric: 1.0,
                antisymmetric: 0.0
            }
        );
        let r = w.combine(
            FamilyResponse {
                rail: 4.0,
                seat: 2.0,
            },
            None,
            1.435,
        );
        assert_eq!((r.left_rail, r.right_rail, r.roll), (4.0, 4.0, 0.0));
    }

    /// A one-rail track refuses a load on one rail, naming the option.
    #[test]
    fn one_rail_track_refuses_left_load() {
        let t = TrackReceptance::new(&Track::paper_table1()).unwrap();
        let e = t.loaded(100.0, 0.0, RailLoad::Left).unwrap_err();
        assert!(e.to_string().contains("`rail`"), "{e}");
    }
}
