//! The cost profile (`model profile on|off|list|export`): where a run's
//! wall time goes, by cycle stage, contact model and callback, like
//! LAMMPS's timing breakdown.
//!
//! While it is on, the run loop ([`super::run`]) times every cycle as a
//! whole and, inside it, each stage, each callback function, the event
//! callbacks, history samples, result writing and rollback checkpoints;
//! the motion stage times its walls and servos apart from the law of
//! motion; the force stage times each run of contacts of one model
//! (in thread-seconds: summed over the threads that ran them, which with
//! one thread is wall time) and its per-body sums. What the parts leave of
//! the cycle's own time is the loop itself (progress, limits, Ctrl-C).
//! Off, nothing reads the clock: one test of a flag per stage. The timers
//! read the clock and nothing else, so a run gives the same bits with the
//! profile on or off.
//!
//! To time a new part: add a [`Part`] with its name, parent and unit in
//! [`Part::info`], and wrap the code in [`Profile::start`] /
//! [`Profile::stop`] (a run of contacts of one model goes through
//! [`ModelTimer`] instead, which threads share).

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// A timed part of the cycle with a fixed place in the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The whole cycle, as the loop measures it.
    Cycle,
    /// Stage 0: the timestep.
    Timestep,
    /// Stage 10: law of motion, walls, domain conditions.
    Motion,
    /// The walls and their servos (inside motion).
    Walls,
    /// Stage 30: the spatial search.
    Search,
    /// Stages 40 and 42: force–displacement and per-body sums.
    Forces,
    /// The contact laws' loop (inside forces; wall time).
    Laws,
    /// The per-body sums, the blow-up guard and the mechanical ratios
    /// (inside forces).
    Sums,
    /// The force and energy budget (inside forces, while it is on).
    Budget,
    /// Event callbacks.
    Events,
    /// History samples (FISH histories included).
    Histories,
    /// Results files written while cycling.
    Results,
    /// Rollback checkpoints taken before cycles.
    Checkpoints,
}

impl Part {
    /// Every fixed part, in table order.
    pub const ALL: [Part; 13] = [
        Part::Cycle,
        Part::Timestep,
        Part::Motion,
        Part::Walls,
        Part::Search,
        Part::Forces,
        Part::Laws,
        Part::Sums,
        Part::Budget,
        Part::Events,
        Part::Histories,
        Part::Results,
        Part::Checkpoints,
    ];
    /// (name, parent, what an item is).
    pub fn info(self) -> (&'static str, Option<Part>, &'static str) {
        match self {
            Part::Cycle => ("cycle", None, "cycle"),
            Part::Timestep => ("timestep", Some(Part::Cycle), "body"),
            Part::Motion => ("motion", Some(Part::Cycle), "body"),
            Part::Walls => ("walls and servos", Some(Part::Motion), "wall"),
            Part::Search => ("search", Some(Part::Cycle), "search"),
            Part::Forces => ("forces", Some(Part::Cycle), "contact"),
            Part::Laws => ("contact laws", Some(Part::Forces), "contact"),
            Part::Sums => ("sums per body, ratios", Some(Part::Forces), "body"),
            Part::Budget => ("force and energy budget", Some(Part::Forces), "contact"),
            Part::Events => ("event callbacks", Some(Part::Cycle), "event"),
            Part::Histories => ("histories", Some(Part::Cycle), "sample"),
            Part::Results => ("results files", Some(Part::Cycle), "write"),
            Part::Checkpoints => ("checkpoints", Some(Part::Cycle), "checkpoint"),
        }
    }
}

/// Time and calls of one part.
#[derive(Clone, Copy, Debug, Default)]
struct Tally {
    calls: u64,
    secs: f64,
    items: u64,
}

impl Tally {
    fn add(&mut self, secs: f64, items: u64) {
        self.calls += 1;
        self.secs += secs;
        self.items += items;
    }
}

/// Time spent in one contact model's law, shared by the force stage's
/// threads (nanoseconds and contacts, added atomically once per run of
/// contacts).
#[derive(Debug, Default)]
pub struct ModelTimer {
    nanos: AtomicU64,
    contacts: AtomicU64,
    runs: AtomicU64,
}

impl ModelTimer {
    /// Adds a run of `contacts` contacts that started at `t0`.
    #[inline]
    pub fn add(&self, t0: Instant, contacts: usize) {
        let ns = t0.elapsed().as_nanos().min(u64::MAX as u128) as u64;
        self.nanos.fetch_add(ns, Ordering::Relaxed);
        self.contacts.fetch_add(contacts as u64, Ordering::Relaxed);
        self.runs.fetch_add(1, Ordering::Relaxed);
    }
}

/// One row of the profile's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What was timed (`forces: law burger`, `callback @servo`).
    pub name: String,
    /// Depth below the cycle (0: the cycle).
    pub depth: usize,
    /// Times it ran.
    pub calls: u64,
    /// Seconds in all (thread-seconds for a contact model).
    pub secs: f64,
    /// Items it handled (bodies, contacts, samples …) in all.
    pub items: u64,
    /// What an item is.
    pub item: &'static str,
    /// Share of the cycle's time (for a contact model: its part of the
    /// laws' thread-seconds times the laws' wall time).
    pub share: f64,
}

/// The profile of the cycles run since it was switched on.
#[derive(Debug, Default)]
pub struct Profile {
    on: bool,
    fixed: [Tally; Part::ALL.len()],
    /// Callback functions: (name, tally), in the order first seen.
    callbacks: Vec<(String, Tally)>,
    /// Contact models by registry id.
    models: Vec<ModelTimer>,
    /// Searches run since the search stage was last timed.
    searches: u64,
}

impl Profile {
    /// Whether the profile is on.
    #[inline]
    pub fn on(&self) -> bool {
        self.on
    }
    /// Switches the profile on (from zero) or off (keeping what it has for
    /// `list`).
    pub fn set(&mut self, on: bool) {
        if on {
            *self = Profile {
                on: true,
                ..Profile::default()
            };
        } else {
            self.on = false;
        }
    }
    /// The clock now, when the profile is on.
    #[inline]
    pub fn start(&self) -> Option<Instant> {
        self.on.then(Instant::now)
    }
    /// Adds the time since `t0` (from [`Profile::start`]) to `part`.
    #[inline]
    pub fn stop(&mut self, part: Part, t0: Option<Instant>, items: u64) {
        if let Some(t0) = t0 {
            self.fixed[part as usize].add(t0.elapsed().as_secs_f64(), items);
        }
    }
    /// Counts a search that ran (the search stage's items).
    #[inline]
    pub fn searched(&mut self) {
        self.searches += 1;
    }
    /// The searches counted since the last call.
    pub fn take_searches(&mut self) -> u64 {
        std::mem::take(&mut self.searches)
    }
    /// Adds the time since `t0` to the callback function `func`.
    pub fn stop_callback(&mut self, func: &str, t0: Option<Instant>) {
        let Some(t0) = t0 else { return };
        let secs = t0.elapsed().as_secs_f64();
        match self.callbacks.iter_mut().find(|(n, _)| n == func) {
            Some((_, t)) => t.add(secs, 0),
            None => {
                let mut t = Tally::default();
                t.add(secs, 0);
                self.callbacks.push((func.to_string(), t));
            }
        }
    }
    /// Makes room for the timers of `n` contact models (registry ids),
    /// when the profile is on (allocates only when a model was added).
    pub fn prepare_models(&mut self, n: usize) {
        if self.on && self.models.len() < n {
            self.models.resize_with(n, ModelTimer::default);
        }
    }
    /// The timers of the contact models by registry id, when the profile
    /// is on.
    #[inline]
    pub fn model_timers(&self) -> Option<&[ModelTimer]> {
        self.on.then_some(&self.models[..])
    }
    /// The table: the cycle, then each part under its parent, contact
    /// models under the contact laws, callbacks under the cycle, and what
    /// the parts leave of the cycle (`other`) and of the force stage
    /// (`set-up`). `model_name` names a registry id.
    pub fn rows(&self, model_name: impl Fn(usize) -> String) -> Vec<Row> {
        let cycle = self.fixed[Part::Cycle as usize].secs;
        let share = |s: f64| if cycle > 0.0 { s / cycle } else { 0.0 };
        let fixed_row = |p: Part, depth: usize| {
            let t = self.fixed[p as usize];
            let (name, _, item) = p.info();
            Row {
                name: name.to_string(),
                depth,
                calls: t.calls,
                secs: t.secs,
                items: t.items,
                item,
                share: share(t.secs),
            }
        };
        let mut rows = vec![fixed_row(Part::Cycle, 0)];
        let mut covered = 0.0;
        for p in Part::ALL {
            let (_, parent, _) = p.info();
            if parent != Some(Part::Cycle) {
                continue;
            }
            let t = self.fixed[p as usize];
            if t.calls == 0 {
                continue;
            }
            covered += t.secs;
            rows.push(fixed_row(p, 1));
            if p == Part::Motion {
                let walls = self.fixed[Part::Walls as usize];
                let mut law = fixed_row(Part::Motion, 2);
                law.name = "law of motion".to_string();
                law.secs = (t.secs - walls.secs).max(0.0);
                law.share = share(law.secs);
                rows.push(law);
                rows.push(fixed_row(Part::Walls, 2));
            }
            if p == Part::Forces {
                let laws = self.fixed[Part::Laws as usize];
                let sums = self.fixed[Part::Sums as usize];
                rows.push(fixed_row(Part::Laws, 2));
                let thread_secs: f64 = self
                    .models
                    .iter()
                    .map(|m| m.nanos.load(Ordering::Relaxed) as f64 * 1e-9)
                    .sum();
                for (id, m) in self.models.iter().enumerate() {
                    let runs = m.runs.load(Ordering::Relaxed);
                    if runs == 0 {
                        continue;
                    }
                    let secs = m.nanos.load(Ordering::Relaxed) as f64 * 1e-9;
                    let part = if thread_secs > 0.0 {
                        secs / thread_secs
                    } else {
                        0.0
                    };
                    rows.push(Row {
                        name: format!("{} (thread-seconds)", model_name(id)),
                        depth: 3,
                        calls: runs,
                        secs,
                        items: m.contacts.load(Ordering::Relaxed),
                        item: "contact",
                        share: share(part * laws.secs),
                    });
                }
                rows.push(fixed_row(Part::Sums, 2));
                let budget = self.fixed[Part::Budget as usize];
                if budget.calls > 0 {
                    rows.push(fixed_row(Part::Budget, 2));
                }
                let rest = (t.secs - laws.secs - sums.secs - budget.secs).max(0.0);
                rows.push(Row {
                    name: "set-up (inertial masses, sums zeroed)".to_string(),
                    depth: 2,
                    calls: t.calls,
                    secs: rest,
                    items: 0,
                    item: "",
                    share: share(rest),
                });
            }
        }
        for (name, t) in &self.callbacks {
            covered += t.secs;
            rows.push(Row {
                name: format!("callback @{name}"),
                depth: 1,
                calls: t.calls,
                secs: t.secs,
                items: 0,
                item: "",
                share: share(t.secs),
            });
        }
        let other = (cycle - covered).max(0.0);
        rows.push(Row {
            name: "other (the loop: progress, limits, Ctrl-C)".to_string(),
            depth: 1,
            calls: self.fixed[Part::Cycle as usize].calls,
            secs: other,
            items: 0,
            item: "",
            share: share(other),
        });
        rows
    }
}

/// The table as text: part, calls, seconds, time per call and per item,
/// share of the cycle.
pub fn table(rows: &[Row], threads: usize) -> String {
    use std::fmt::Write;
    let mut s = format!(
        "{:<44} {:>10} {:>11} {:>12} {:>16} {:>7}\n",
        "part", "calls", "seconds", "per call", "per item", "share"
    );
    for r in rows {
        let name = format!("{}{}", "  ".repeat(r.depth), r.name);
        let per_call = if r.calls > 0 {
            human(r.secs / r.calls as f64)
        } else {
            String::new()
        };
        let per_item = if r.items > 0 {
            format!("{}/{}", human(r.secs / r.items as f64), r.item)
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "{name:<44} {:>10} {:>11.4} {per_call:>12} {per_item:>16} {:>6.1}%",
            r.calls,
            r.secs,
            100.0 * r.share
        );
    }
    let _ = write!(
        s,
        "(contact models: thread-seconds over {threads} thread(s); each one's share is its part of those times the contact laws' wall time)"
    );
    s
}

/// A duration in s, ms, µs or ns.
fn human(secs: f64) -> String {
    if secs >= 1.0 {
        format!("{secs:.3} s")
    } else if secs >= 1e-3 {
        format!("{:.3} ms", secs * 1e3)
    } else if secs >= 1e-6 {
        format!("{:.3} µs", secs * 1e6)
    } else {
        format!("{:.1} ns", secs * 1e9)
    }
}

/// The table as CSV: part, depth, calls, seconds, items, item, share.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from("part,depth,calls,seconds,items,item,share\n");
    for r in rows {
        s.push_str(&format!(
            "\"{}\",{},{},{:e},{},{},{:e}\n",
            r.name.replace('"', "\"\""),
            r.depth,
            r.calls,
            r.secs,
            r.items,
            r.item,
            r.share
        ));
    }
    s
}

impl super::World {
    /// Switches the cost profile on (from zero) or off (keeping its table).
    pub fn set_profile(&mut self, on: bool) {
        self.run.profile.set(on);
    }
    /// The cost profile.
    pub fn profile(&self) -> &Profile {
        &self.run.profile
    }
    /// The profile's table, contact models named.
    pub fn profile_rows(&self) -> Vec<Row> {
        let reg = &self.models.registry;
        self.run
            .profile
            .rows(|id| reg.get(id).get().name().to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parts land under their parents; what they leave of the cycle is
    /// `other`; a contact model's share is its part of the laws' wall time.
    #[test]
    fn rows_nest_and_the_rest_is_other() {
        let mut p = Profile::default();
        p.set(true);
        p.fixed[Part::Cycle as usize].add(1.0, 0);
        p.fixed[Part::Forces as usize].add(0.6, 100);
        p.fixed[Part::Laws as usize].add(0.3, 100);
        p.fixed[Part::Sums as usize].add(0.2, 10);
        p.fixed[Part::Motion as usize].add(0.1, 10);
        p.stop_callback("f", Some(Instant::now()));
        p.prepare_models(2);
        let t = p.model_timers().unwrap();
        t[1].nanos.store(3_000_000_000, Ordering::Relaxed);
        t[1].runs.store(1, Ordering::Relaxed);
        t[1].contacts.store(100, Ordering::Relaxed);
        let rows = p.rows(|id| format!("m{id}"));
        let law = rows
            .iter()
            .find(|r| r.name == "m1 (thread-seconds)")
            .unwrap();
        assert_eq!((law.depth, law.items), (3, 100));
        // All of the laws' 0.3 s of wall time, 30 % of the cycle.
        assert!((law.share - 0.3).abs() < 1e-12, "{}", law.share);
        let setup = rows.iter().find(|r| r.name.starts_with("set-up")).unwrap();
        assert!((setup.secs - 0.1).abs() < 1e-12, "{}", setup.secs);
        let other = rows.last().unwrap();
        assert!(other.name.starts_with("other"));
        assert!((other.secs - 0.3).abs() < 1e-3, "{}", other.secs);
        assert!(!rows.iter().any(|r| r.name.starts_with("m0")));
    }
}
