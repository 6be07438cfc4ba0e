//! The clock of the model: time, step and timestep, and the scalar results
//! of the last cycle (mechanical ratios, energy partitions), plus the
//! scene's energies computed on demand.
//!
//! A new per-cycle scalar is a field of [`Clock`] (saved, and copied whole
//! by a rollback checkpoint) set by the stage that computes it.

use super::World;
use serde::{Deserialize, Serialize};

/// Energy partitions (only updated while `model energy` is on).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Energies {
    /// Work done on the balls by gravity and applied forces.
    pub body_work: f64,
    /// Work done on the balls by moving walls.
    pub boundary_work: f64,
    /// Energy dissipated by local damping (positive).
    pub local_damping: f64,
    /// Kinetic energy that density scaling's changes of the inertial
    /// masses added (it keeps momentum, so a mass m₀ → m turns KE into
    /// KE·m₀/m); 0 at a fixed or automatic timestep.
    #[serde(default)]
    pub mass_scaling: f64,
    /// What deleted contacts had dissipated, [`RETIRED`] by name: a
    /// contact's running totals leave with it when the search deletes it,
    /// and a balance of the boundary work needs them.
    #[serde(default)]
    pub retired: [f64; 2],
}

/// The cumulative contact energies kept when a contact is deleted (those of
/// the built-in models and `burgerfcap`; a plugin's other running totals
/// leave with their contacts). `estrain` is stored energy, so it is not
/// kept: a deleted contact has released it.
pub const RETIRED: [&str; 2] = ["eslip", "edashpot"];

/// Mechanical ratios of the last cycle (reference §8.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Ratios {
    /// mean |F_unbalanced| / mean |F_applied|.
    pub average: f64,
    /// max |F_unbalanced| / mean |F_applied|.
    pub maximum: f64,
    /// max over bodies of |F_unbalanced| / |F_applied|.
    pub local: f64,
    /// mean |F_unbalanced|.
    pub unbal_average: f64,
    /// max |F_unbalanced|.
    pub unbal_maximum: f64,
}

/// Time, step, timestep and the scalar results of the last cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// Current timestep.
    pub dt: f64,
    /// Mechanical time.
    pub time: f64,
    /// Cycles taken.
    pub step: u64,
    /// Ratios of the last cycle, when `ratios_current` (read them with
    /// [`World::ratios`]).
    pub ratios: Ratios,
    /// `ratios` belong to the forces of the last cycle (the force stage
    /// computed them for a solve limit); else they are computed when asked.
    #[serde(skip)]
    pub ratios_current: bool,
    /// Energy partitions.
    pub energy: Energies,
}

impl World {
    /// Adds contact `i`'s cumulative energies to the retired totals (it is
    /// being deleted); only while energies are tracked.
    pub(crate) fn retire_contact_energy(&mut self, i: usize) {
        if !self.tracks_energy() {
            return;
        }
        let e = self.retired_energy(self.contacts.list[i].model, self.contacts.row(i));
        self.add_retired(e);
    }

    /// What a contact of `model` with state `row` had dissipated, by
    /// [`RETIRED`] name.
    pub(crate) fn retired_energy(&self, model: u16, row: &[f64]) -> [f64; 2] {
        let m = self.models.registry.get(model as usize).get();
        let mut e = [0.0; 2];
        for (k, name) in m.energies().iter().enumerate() {
            if let Some(j) = RETIRED.iter().position(|n| n == name) {
                e[j] += m.energy(row, k);
            }
        }
        e
    }

    /// Adds `e` (from [`World::retired_energy`]) to the retired totals.
    pub(crate) fn add_retired(&mut self, e: [f64; 2]) {
        for (t, x) in self.clock.energy.retired.iter_mut().zip(e) {
            *t += x;
        }
    }

    /// Total kinetic energy (translational and rotational, inertial
    /// masses) of the bodies: balls, and clumps as the rigid bodies they
    /// are (their pebbles are not bodies of their own).
    pub fn kinetic_energy(&self) -> f64 {
        let b = &self.bodies.balls;
        let balls: f64 = (0..b.len())
            .filter(|&i| !self.is_pebble(i))
            .map(|i| {
                let m = b.mass(i) * b.mass_scale(i);
                let mi = b.moi(i) * b.moi_scale(i);
                0.5 * m * b.vel[i].length_sq() + 0.5 * mi * b.spin[i] * b.spin[i]
            })
            .sum();
        let cl = &self.bodies.clumps;
        let clumps: f64 = (0..cl.len())
            .map(|k| {
                let (ms, is) = cl.scales(k);
                0.5 * cl.mass(k) * ms * cl.vel[k].length_sq()
                    + 0.5 * cl.moi(k) * is * cl.spin[k] * cl.spin[k]
            })
            .sum();
        balls + clumps
    }

    /// Sum over contacts of model energy `name` (e.g. `estrain`), with what
    /// deleted contacts had dissipated for the cumulative ones
    /// ([`RETIRED`]).
    pub fn contact_energy(&self, name: &str) -> f64 {
        let mut e = RETIRED
            .iter()
            .position(|n| n.eq_ignore_ascii_case(name))
            .map_or(0.0, |k| self.clock.energy.retired[k]);
        for (i, c) in self.contacts.list.iter().enumerate() {
            let m = self.models.registry.get(c.model as usize).get();
            if let Some(k) = m
                .energies()
                .iter()
                .position(|n| n.eq_ignore_ascii_case(name))
            {
                e += m.energy(self.contacts.row(i), k);
            }
        }
        e
    }

    /// Energy by PFC partition name (`kinetic`, `body`, `boundary`,
    /// `local-damping`, or a contact energy such as `estrain`), or
    /// rpfc's `mass-scaling`.
    pub fn energy_by_name(&self, name: &str) -> Option<f64> {
        Some(match name.to_ascii_lowercase().as_str() {
            "kinetic" | "ekinetic" => self.kinetic_energy(),
            "body" | "ebody" => self.clock.energy.body_work,
            "boundary" | "eboundary" => self.clock.energy.boundary_work,
            "local-damping" | "localdamping" | "elocaldamping" | "edamp" => {
                self.clock.energy.local_damping
            }
            "mass-scaling" => self.clock.energy.mass_scaling,
            other => {
                let known = self
                    .models
                    .registry
                    .names()
                    .iter()
                    .filter_map(|n| self.models.registry.find(n))
                    .any(|id| {
                        self.models
                            .registry
                            .get(id)
                            .get()
                            .energies()
                            .iter()
                            .any(|e| e.eq_ignore_ascii_case(other))
                    });
                if !known {
                    return None;
                }
                self.contact_energy(other)
            }
        })
    }
}
