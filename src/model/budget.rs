//! The force and energy budget (`model budget on|off|list|export`,
//! `budget.get()`): which parts of the physics carry the scene's contact
//! forces and where its energy goes, so a user can see what a scene need
//! not model (the thesis dropped its liquid bridge after such a check,
//! §4.4.1, Fig. 4.28).
//!
//! While it is on, after each force stage, every contact's force is split
//! into its model's named parallel parts ([`ContactModel::force_part`]:
//! linear's elastic and dashpot forces, a bond's force and moment,
//! burgerfcap's Burgers and capillary forces; a model without parts counts
//! as one part, `total`). Per model and part it accumulates over the
//! contact-steps the mean and largest magnitude of the force (normal and
//! shear together) and of the moment, the share of the scene's contact
//! force (Σ|part| over Σ|contact force|, both over contacts and steps;
//! parts that oppose each other can add to more than 1), and the work the
//! part absorbs, ½(p₀ + p₁)·Δu over each step's relative displacement and
//! rotation (positive: taken from the bodies). For a viscoelastic chain
//! ([`ContactModel::series`]) it splits the energy by member: stored in
//! the springs in series and in the Kelvin springs, dissipated in the
//! Kelvin dashpots and (the rest of the model's `edashpot`) the Maxwell
//! dashpot. Each model's own energies are summed as changes over the
//! budget's window, and the scene's terms (body work of gravity and
//! applied forces, wall work, the kinetic energy density scaling's mass
//! changes add, local damping, kinetic energy) come from the energy
//! partition, which the budget tracks while it is on as `model energy on`
//! does. The balance's error compares the work put in with the kinetic
//! energy, the parts' work and local damping.
//!
//! The budget only reads the model: a run gives the same bits with it on
//! or off. Off, the cycle tests one flag. The per-contact memory of the
//! last step (for the trapezoidal work) lives here, keyed by contact id.
//!
//! To report a new part, a model names it in
//! [`ContactModel::force_parts`] and returns it from
//! [`ContactModel::force_part`]; nothing here changes.
//!
//! [`ContactModel::force_part`]: crate::contact_models::ContactModel::force_part
//! [`ContactModel::force_parts`]: crate::contact_models::ContactModel::force_parts
//! [`ContactModel::series`]: crate::contact_models::ContactModel::series

use super::contact::Contact;
use super::World;
use crate::contact_models::{PartInput, Series};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Contact ids are distinct integers: a multiplicative mix is hash
/// enough, and far cheaper than SipHash at every contact of every step.
#[derive(Default)]
struct IdHasher(u64);

impl Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ b as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (x ^ (x >> 29)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

/// Contact id → its values of the last step.
type SeenMap = HashMap<u64, Seen, BuildHasherDefault<IdHasher>>;

/// The part a model without named parts reports.
pub const TOTAL: &str = "total";

/// What [`ContactModel::force_part`](crate::contact_models::ContactModel::force_part)
/// reads of a contact besides its row.
pub fn part_input(c: &Contact) -> PartInput {
    PartInput {
        fn_: c.fn_,
        fs: c.fs,
        moment: c.moment,
        normal: c.normal,
    }
}

/// One part's sums over contact-steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PartSum {
    /// Σ |(normal, shear)|.
    pub force_sum: f64,
    /// Largest |(normal, shear)|.
    pub force_max: f64,
    /// Σ |moment|.
    pub moment_sum: f64,
    /// Largest |moment|.
    pub moment_max: f64,
    /// Work absorbed, ½(p₀ + p₁)·Δu summed (positive: taken from the bodies).
    pub work: f64,
}

impl PartSum {
    fn add(&mut self, p: [f64; 3]) {
        let f = p[0].hypot(p[1]);
        self.force_sum += f;
        self.force_max = self.force_max.max(f);
        self.moment_sum += p[2].abs();
        self.moment_max = self.moment_max.max(p[2].abs());
    }
}

/// The energy split of a model's viscoelastic chains over the window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SeriesSum {
    /// Change of the energy in the springs in series with the force.
    pub spring_change: f64,
    /// Change of the energy in the Kelvin springs.
    pub kelvin_change: f64,
    /// Dissipated in the Kelvin dashpots.
    pub kelvin_dashpots: f64,
}

/// One contact model's sums.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelSum {
    /// The model's name.
    pub name: String,
    /// Parts by name, in the model's order.
    pub parts: Vec<(String, PartSum)>,
    /// Active contact-steps counted.
    pub contact_steps: u64,
    /// Σ |contact force| (normal and shear).
    pub force_sum: f64,
    /// Σ |contact moment|.
    pub moment_sum: f64,
    /// Largest |Σ parts − force| relative to the larger of |force| and
    /// Σ|parts| (rounding: about 1e-16).
    pub closure: f64,
    /// Change of each of the model's energies over the window, by name.
    pub energies: Vec<(String, f64)>,
    /// The chains' energy split (models with [`ContactModel::series`](crate::contact_models::ContactModel::series)).
    pub series: Option<SeriesSum>,
}

/// The scene's own energy terms at the start of the window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SceneStart {
    body: f64,
    scaling: f64,
    boundary: f64,
    damping: f64,
    kinetic: f64,
}

/// A contact's values after the last step it was seen in.
#[derive(Clone, Copy, Debug)]
struct Seen {
    model: u16,
    /// Offset of its values in `Budget::vals`: the parts (3 each), the
    /// model's energies, then the chain state (6) when it has one.
    at: usize,
}

/// The budget's accumulators (not saved).
#[derive(Debug, Default)]
pub struct Budget {
    on: bool,
    /// Cycles sampled.
    cycles: u64,
    /// Mechanical time covered.
    time: f64,
    /// Step last sampled (a cycle replayed after a rollback is not
    /// counted twice).
    last_step: Option<u64>,
    models: Vec<ModelSum>,
    start: SceneStart,
    seen: SeenMap,
    vals: Vec<f64>,
    next_seen: SeenMap,
    next_vals: Vec<f64>,
    /// One contact's parts (reused).
    parts: Vec<[f64; 3]>,
}

/// The chain state kept per contact: force (2), spring energy, Kelvin
/// energy, Kelvin stretch (2).
const SERIES_VALS: usize = 6;

fn series_vals(s: &Series) -> [f64; SERIES_VALS] {
    [
        s.force[0],
        s.force[1],
        s.spring_energy,
        s.kelvin_energy,
        s.kelvin_stretch[0],
        s.kelvin_stretch[1],
    ]
}

impl Budget {
    /// Whether the budget is on.
    pub fn on(&self) -> bool {
        self.on
    }
    /// Cycles sampled in the window.
    pub fn cycles(&self) -> u64 {
        self.cycles
    }
}

/// The budget of a window (or of one moment, for `list range`), ready
/// to print.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Cycles sampled (1 for a snapshot).
    pub cycles: u64,
    /// Mechanical time covered.
    pub time: f64,
    /// A snapshot of the contacts now (no work or energies).
    pub snapshot: bool,
    /// Per model in use.
    pub models: Vec<ModelSum>,
    /// Σ |contact force| over every model.
    pub force_sum: f64,
    /// Scene terms: (name, value) — work of gravity and applied forces,
    /// wall work, local damping, change of kinetic energy, of stored
    /// contact energy, contact dissipation, and the balance's error.
    pub scene: Vec<(&'static str, f64)>,
}

impl Report {
    /// Share of the scene's contact force carried by parts named `part`
    /// (any model); 0 when no model has such a part.
    pub fn share(&self, part: &str) -> f64 {
        let s: f64 = self
            .models
            .iter()
            .flat_map(|m| &m.parts)
            .filter(|(n, _)| n.eq_ignore_ascii_case(part))
            .map(|(_, p)| p.force_sum)
            .sum();
        if self.force_sum > 0.0 {
            s / self.force_sum
        } else {
            0.0
        }
    }
    /// The part names in use, in the order the models list them.
    pub fn part_names(&self) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for (n, _) in self.models.iter().flat_map(|m| &m.parts) {
            if !v.iter().any(|x| x == n) {
                v.push(n.clone());
            }
        }
        v
    }
    /// A scene term by name.
    pub fn scene_term(&self, name: &str) -> Option<f64> {
        self.scene.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }
}

/// Whether a model energy is stored (its change is not dissipation).
fn stored(name: &str) -> bool {
    name.contains("strain")
}

impl World {
    /// Whether energies are tracked: `model energy on`, or the budget.
    pub(crate) fn tracks_energy(&self) -> bool {
        self.setup.energy_on || self.run.budget.on
    }

    /// Switches the budget on (a new window from now) or off (keeping it).
    pub fn set_budget(&mut self, on: bool) {
        if !on {
            self.run.budget.on = false;
            return;
        }
        let mut b = std::mem::take(&mut self.run.budget);
        b.on = true;
        b.cycles = 0;
        b.time = 0.0;
        b.last_step = None;
        b.models.clear();
        b.start = SceneStart {
            body: self.clock.energy.body_work,
            scaling: self.clock.energy.mass_scaling,
            boundary: self.clock.energy.boundary_work,
            damping: self.clock.energy.local_damping,
            kinetic: self.kinetic_energy(),
        };
        // What the contacts hold now is the window's origin.
        self.budget_pass(&mut b, false, None);
        self.run.budget = b;
    }

    /// The budget.
    pub fn budget(&self) -> &Budget {
        &self.run.budget
    }

    /// Adds this cycle's contact forces to the budget (after the force
    /// stage, while it is on).
    pub(crate) fn sample_budget(&mut self) {
        if !self.run.budget.on || self.run.budget.last_step == Some(self.clock.step) {
            return;
        }
        let mut b = std::mem::take(&mut self.run.budget);
        b.cycles += 1;
        b.time += self.clock.dt;
        b.last_step = Some(self.clock.step);
        self.budget_pass(&mut b, true, None);
        self.run.budget = b;
    }

    /// The model sum of registry id `id`, made on first use.
    fn model_sum<'a>(&self, models: &'a mut Vec<ModelSum>, id: usize) -> &'a mut ModelSum {
        if models.len() <= id {
            models.resize(id + 1, ModelSum::default());
        }
        let m = self.models.registry.get(id).get();
        let ms = &mut models[id];
        if ms.name.is_empty() {
            ms.name = m.name().to_string();
            ms.parts = if m.force_parts().is_empty() {
                vec![(TOTAL.to_string(), PartSum::default())]
            } else {
                m.force_parts()
                    .iter()
                    .map(|n| (n.to_string(), PartSum::default()))
                    .collect()
            };
            ms.energies = m.energies().iter().map(|n| (n.to_string(), 0.0)).collect();
        }
        ms
    }

    /// One pass over the contacts: with `count`, adds forces, work and
    /// energy changes since the last pass; always records each contact's
    /// values for the next. With `only`, a snapshot of the contacts it
    /// selects (nothing recorded).
    fn budget_pass(&self, b: &mut Budget, count: bool, only: Option<&[bool]>) {
        let snapshot = only.is_some();
        b.next_seen.clear();
        b.next_vals.clear();
        let mut parts = std::mem::take(&mut b.parts);
        for (i, c) in self.contacts.list.iter().enumerate() {
            if only.is_some_and(|o| !o[i]) {
                continue;
            }
            let id = c.model as usize;
            let m = self.models.registry.get(id).get();
            if id == crate::contact_models::Registry::NULL && !c.active {
                continue;
            }
            let row = self.contacts.row(i);
            let np = m.force_parts().len().max(1);
            if parts.len() < np {
                parts.resize(np, [0.0; 3]);
            }
            let pin = part_input(c);
            if c.active {
                if m.force_parts().is_empty() {
                    parts[0] = [c.fn_, c.fs, c.moment];
                } else {
                    for (k, p) in parts[..np].iter_mut().enumerate() {
                        *p = m.force_part(row, &pin, k).unwrap_or([0.0; 3]);
                    }
                }
            } else {
                parts[..np].iter_mut().for_each(|p| *p = [0.0; 3]);
            }
            let series = m.series(row);
            let prev = b.seen.get(&c.id).filter(|s| s.model == c.model).copied();
            let ne = m.energies().len();
            if count {
                let ms = self.model_sum(&mut b.models, id);
                let old = |k: usize| prev.map_or(0.0, |p| b.vals[p.at + k]);
                if c.active {
                    ms.contact_steps += 1;
                    let total = [c.fn_, c.fs, c.moment];
                    ms.force_sum += total[0].hypot(total[1]);
                    ms.moment_sum += total[2].abs();
                    let mut sum = [0.0; 3];
                    let mut mag = 0.0;
                    for (k, p) in parts[..np].iter().enumerate() {
                        ms.parts[k].1.add(*p);
                        for j in 0..3 {
                            sum[j] += p[j];
                        }
                        mag += p[0].hypot(p[1]) + p[2].abs();
                    }
                    let res =
                        (sum[0] - total[0]).hypot(sum[1] - total[1]) + (sum[2] - total[2]).abs();
                    let scale = mag.max(total[0].hypot(total[1]) + total[2].abs());
                    if res > 0.0 {
                        ms.closure = ms.closure.max(res / scale.max(f64::MIN_POSITIVE));
                    }
                }
                // The step a contact lets go still moved its last force.
                let was_loaded = prev.is_some() && (0..3 * np).any(|k| old(k) != 0.0);
                if !snapshot && (c.active || was_loaded) {
                    let (dn, ds, dth) = self.contact_increments(c);
                    for (k, p) in parts[..np].iter().enumerate() {
                        let (p0, p1, p2) = (old(3 * k), old(3 * k + 1), old(3 * k + 2));
                        ms.parts[k].1.work -=
                            0.5 * ((p0 + p[0]) * dn + (p1 + p[1]) * ds + (p2 + p[2]) * dth);
                    }
                }
                if !snapshot {
                    for k in 0..ne {
                        ms.energies[k].1 += m.energy(row, k) - old(3 * np + k);
                    }
                    if let Some(s) = series {
                        let v = series_vals(&s);
                        let o: [f64; SERIES_VALS] = std::array::from_fn(|k| old(3 * np + ne + k));
                        let sum = ms.series.get_or_insert_with(SeriesSum::default);
                        sum.spring_change += v[2] - o[2];
                        let de = v[3] - o[3];
                        sum.kelvin_change += de;
                        let w = 0.5 * (o[0] + v[0]) * (v[4] - o[4])
                            + 0.5 * (o[1] + v[1]) * (v[5] - o[5]);
                        sum.kelvin_dashpots += w - de;
                    }
                }
            }
            if snapshot {
                continue;
            }
            let at = b.next_vals.len();
            b.next_seen.insert(c.id, Seen { model: c.model, at });
            for p in &parts[..np] {
                b.next_vals.extend_from_slice(p);
            }
            for k in 0..ne {
                b.next_vals.push(m.energy(row, k));
            }
            if let Some(s) = series {
                b.next_vals.extend_from_slice(&series_vals(&s));
            }
        }
        if !snapshot {
            std::mem::swap(&mut b.seen, &mut b.next_seen);
            std::mem::swap(&mut b.vals, &mut b.next_vals);
        }
        b.parts = parts;
    }

    /// The budget's window so far.
    pub fn budget_report(&self) -> Report {
        let b = &self.run.budget;
        let models: Vec<ModelSum> = b
            .models
            .iter()
            .filter(|m| !m.name.is_empty())
            .cloned()
            .collect();
        let force_sum = models.iter().map(|m| m.force_sum).sum();
        let e = &self.clock.energy;
        let body = e.body_work - b.start.body;
        let boundary = e.boundary_work - b.start.boundary;
        let damping = e.local_damping - b.start.damping;
        let scaling = e.mass_scaling - b.start.scaling;
        let kinetic = self.kinetic_energy() - b.start.kinetic;
        let (mut stored_change, mut dissipated) = (0.0, 0.0);
        for (n, v) in models.iter().flat_map(|m| &m.energies) {
            if stored(n) {
                stored_change += v;
            } else {
                dissipated += v;
            }
        }
        let absorbed: f64 = models
            .iter()
            .flat_map(|m| &m.parts)
            .map(|(_, p)| p.work)
            .sum();
        // The balance uses the parts' trapezoidal work: with velocities at
        // half steps it is the work the contact forces did on the bodies
        // (the laws' own energies may book a dashpot's step with its new
        // force only, which is off by O(Δt)).
        let input = body + boundary + scaling;
        let output = kinetic + absorbed + damping;
        let scale = [body, boundary, scaling, kinetic, absorbed, damping]
            .iter()
            .fold(0.0f64, |a, x| a.max(x.abs()));
        let error = if scale > 0.0 {
            (input - output) / scale
        } else {
            0.0
        };
        Report {
            cycles: b.cycles,
            time: b.time,
            snapshot: false,
            models,
            force_sum,
            scene: vec![
                ("body work", body),
                ("wall work", boundary),
                ("mass scaling", scaling),
                ("kinetic energy change", kinetic),
                ("contact work", absorbed),
                ("contact energy stored (laws)", stored_change),
                ("contact energy dissipated (laws)", dissipated),
                ("local damping", damping),
                ("balance error", error),
            ],
        }
    }

    /// The contact forces now, split by part, over the contacts `sel`
    /// selects (indices into the contact list).
    pub fn budget_snapshot(&self, sel: &[usize]) -> Report {
        let mut only = vec![false; self.contacts.list.len()];
        for &i in sel {
            if let Some(o) = only.get_mut(i) {
                *o = true;
            }
        }
        let mut b = Budget::default();
        self.budget_pass(&mut b, true, Some(&only));
        let models: Vec<ModelSum> = b
            .models
            .into_iter()
            .filter(|m| !m.name.is_empty())
            .collect();
        Report {
            cycles: 1,
            time: 0.0,
            snapshot: true,
            force_sum: models.iter().map(|m| m.force_sum).sum(),
            models,
            scene: Vec::new(),
        }
    }
}

/// Significant digits for a table.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:.4e}")
    }
}

/// The budget as a table.
pub fn table(r: &Report) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    if r.snapshot {
        s.push_str("force budget of the selected contacts now (no work: a snapshot)\n");
    } else {
        let _ = writeln!(
            s,
            "force and energy budget over {} cycles ({} s of model time)",
            r.cycles,
            num(r.time)
        );
    }
    for m in &r.models {
        let steps = m.contact_steps.max(1) as f64;
        let per = if r.snapshot {
            1.0
        } else {
            r.cycles.max(1) as f64
        };
        let _ = writeln!(
            s,
            "model {}: {:.1} active contacts on average, {:.1}% of the scene's contact force, parts add up to it within {:.1e}",
            m.name,
            m.contact_steps as f64 / per,
            100.0 * if r.force_sum > 0.0 { m.force_sum / r.force_sum } else { 0.0 },
            m.closure
        );
        let _ = writeln!(
            s,
            "  {:<12} {:>11} {:>11} {:>11} {:>11} {:>9} {:>9} {:>12}",
            "part", "mean |F|", "max |F|", "mean |M|", "max |M|", "of model", "of scene", "work"
        );
        for (n, p) in &m.parts {
            let of = |x: f64| if x > 0.0 { p.force_sum / x } else { 0.0 };
            let work = if r.snapshot {
                "-".to_string()
            } else {
                num(p.work)
            };
            let _ = writeln!(
                s,
                "  {:<12} {:>11} {:>11} {:>11} {:>11} {:>8.3}% {:>8.3}% {:>12}",
                n,
                num(p.force_sum / steps),
                num(p.force_max),
                num(p.moment_sum / steps),
                num(p.moment_max),
                100.0 * of(m.force_sum),
                100.0 * of(r.force_sum),
                work
            );
        }
        if !r.snapshot {
            let e: Vec<String> = m
                .energies
                .iter()
                .map(|(n, v)| format!("{n} {}", num(*v)))
                .collect();
            if !e.is_empty() {
                let _ = writeln!(s, "  energy changes: {}", e.join(", "));
            }
            if let Some(ser) = &m.series {
                let ed = m
                    .energies
                    .iter()
                    .find(|(n, _)| n == "edashpot")
                    .map_or(0.0, |e| e.1);
                let _ = writeln!(
                    s,
                    "  members in series: springs in series stored {}, Kelvin springs stored {}, Kelvin dashpots dissipated {}, Maxwell dashpot dissipated {}",
                    num(ser.spring_change),
                    num(ser.kelvin_change),
                    num(ser.kelvin_dashpots),
                    num(ed - ser.kelvin_dashpots)
                );
            }
        }
    }
    if r.models.is_empty() {
        s.push_str("no contact carried a force\n");
    }
    if !r.scene.is_empty() {
        let terms: Vec<String> = r
            .scene
            .iter()
            .map(|(n, v)| {
                if *n == "balance error" {
                    format!("{n} {:.3}%", 100.0 * v)
                } else {
                    format!("{n} {}", num(*v))
                }
            })
            .collect();
        let _ = writeln!(s, "scene (J): {}", terms.join(", "));
    }
    s.pop();
    s
}

/// The budget as CSV, one value per row: `model,part,quantity,value`
/// (`scene` rows carry the scene's terms).
pub fn csv(r: &Report) -> String {
    use std::fmt::Write;
    let mut s = String::from("model,part,quantity,value\n");
    let mut row = |m: &str, p: &str, q: &str, v: f64| {
        let _ = writeln!(s, "{m},{p},{q},{v:e}");
    };
    row("scene", "", "cycles", r.cycles as f64);
    row("scene", "", "time", r.time);
    for m in &r.models {
        let steps = m.contact_steps.max(1) as f64;
        row(&m.name, "", "contact_steps", m.contact_steps as f64);
        row(&m.name, "", "share", ratio(m.force_sum, r.force_sum));
        row(&m.name, "", "closure", m.closure);
        for (n, p) in &m.parts {
            row(&m.name, n, "mean_force", p.force_sum / steps);
            row(&m.name, n, "max_force", p.force_max);
            row(&m.name, n, "mean_moment", p.moment_sum / steps);
            row(&m.name, n, "max_moment", p.moment_max);
            row(&m.name, n, "share_model", ratio(p.force_sum, m.force_sum));
            row(&m.name, n, "share", ratio(p.force_sum, r.force_sum));
            row(&m.name, n, "work", p.work);
        }
        for (n, v) in &m.energies {
            row(&m.name, n, "energy_change", *v);
        }
        if let Some(ser) = &m.series {
            row(
                &m.name,
                "springs in series",
                "stored_change",
                ser.spring_change,
            );
            row(
                &m.name,
                "kelvin springs",
                "stored_change",
                ser.kelvin_change,
            );
            row(
                &m.name,
                "kelvin dashpots",
                "dissipated",
                ser.kelvin_dashpots,
            );
        }
    }
    for (n, v) in &r.scene {
        row("scene", n, "energy", *v);
    }
    s
}

/// a / b, 0 when b is 0.
fn ratio(a: f64, b: f64) -> f64 {
    if b > 0.0 {
        a / b
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_sum_parts_of_a_name_and_are_zero_for_an_absent_part() {
        let part = |f: f64| PartSum {
            force_sum: f,
            ..PartSum::default()
        };
        let r = Report {
            models: vec![
                ModelSum {
                    name: "a".into(),
                    parts: vec![("elastic".into(), part(3.0)), ("dashpot".into(), part(1.0))],
                    force_sum: 4.0,
                    ..ModelSum::default()
                },
                ModelSum {
                    name: "b".into(),
                    parts: vec![("elastic".into(), part(4.0))],
                    force_sum: 4.0,
                    ..ModelSum::default()
                },
            ],
            force_sum: 8.0,
            ..Report::default()
        };
        assert_eq!(r.share("Elastic"), 7.0 / 8.0);
        assert_eq!(r.share("dashpot"), 1.0 / 8.0);
        assert_eq!(r.share("capillary"), 0.0);
        assert_eq!(r.part_names(), vec!["elastic", "dashpot"]);
        assert!(csv(&r).contains("a,dashpot,share,1.25e-1"));
    }
}
