//! `model ...` commands, including the cycling loop that runs the stages of
//! [`crate::model::cycle`] with callbacks, histories, solve limits, progress
//! and Ctrl-C between them.

use super::{sub, CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::measure::history::{HistSource, MECH_QUANTITIES};
use crate::model::domain::{Condition, Domain};
use crate::model::{TimestepMode, World};
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// Sub-commands (the executor and [`super::canonical`] match against these).
pub const SUBS: &[&str] = &[
    "new",
    "domain",
    "gravity",
    "random",
    "mechanical",
    "cycle",
    "step",
    "solve",
    "calm",
    "clean",
    "large-strain",
    "largestrain",
    "save",
    "restore",
    "list",
    "title",
    "energy",
    "history",
    "configure",
    "export",
];

/// A callback may not replace the model the running cycle command works on
/// (nor start another cycle command).
fn refuse_while_cycling(host: &mut dyn Host, cur: &Cursor) -> Result<(), CmdError> {
    if host.world().cycling {
        return Err(CmdError::new(
            cur.cmd.clone(),
            "",
            "refused inside a callback or fish function while the model is cycling; call it after the running cycle command returns",
        ));
    }
    Ok(())
}

/// Runs a `model` command.
pub fn run(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let s = sub(cur, SUBS)?;
    match s {
        "new" => {
            cur.finish()?;
            refuse_while_cycling(host, cur)?;
            let mut w = host.world();
            *w = World::new_keeping_plugins(&w);
            Ok(String::new())
        }
        "domain" => domain(host, cur),
        "gravity" => {
            let g = if let Some(super::token::Tok::Num(..)) = cur.peek() {
                let a = cur.number("gravity")?;
                if cur.next_is_number() {
                    Vec2::new(a, cur.number("gravity y")?)
                } else {
                    Vec2::new(0.0, -a.abs())
                }
            } else {
                cur.vector("gravity")?
            };
            cur.finish()?;
            host.world().gravity = g;
            Ok(String::new())
        }
        "random" => {
            let seed = if cur.at_end() {
                10001
            } else {
                cur.uint("seed")?
            };
            cur.finish()?;
            host.world().rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            Ok(String::new())
        }
        "mechanical" => mechanical(host, cur),
        "cycle" | "step" => {
            let n = cur.uint("number of cycles")?;
            let mut calm = None;
            if cur.try_keyword(&["calm"]).is_some() {
                calm = Some(cur.uint("calm interval")?.max(1));
            }
            cur.finish()?;
            let done = run_cycles(host, &cur.cmd, Some(n), None, calm)?;
            Ok(format!("{done} cycles"))
        }
        "solve" => solve(host, cur),
        "calm" => {
            cur.finish()?;
            host.world().calm();
            Ok(String::new())
        }
        "clean" => {
            cur.try_keyword(&["all"]);
            cur.finish()?;
            let mut w = host.world();
            w.dirty = true;
            w.search()
                .map_err(|e| CmdError::new(cur.cmd.clone(), "", e))?;
            Ok(String::new())
        }
        "large-strain" | "largestrain" => {
            let b = cur.boolean("large-strain")?;
            cur.finish()?;
            host.world().large_strain = b;
            Ok(String::new())
        }
        "save" => {
            let name = cur.file_name("file name")?;
            cur.finish()?;
            let path = crate::output::save::save_path(&name);
            let globals = host.globals_to_json();
            let w = host.world();
            crate::output::save::save(&w, globals, &path)
                .map_err(|e| CmdError::new(cur.cmd.clone(), path.clone(), e))?;
            Ok(format!("saved {path}"))
        }
        "restore" => {
            let name = cur.file_name("file name")?;
            cur.finish()?;
            let path = crate::output::save::restore_path(&name);
            let (reg, plugins) = {
                let w = host.world();
                (w.registry.clone(), w.plugins.clone())
            };
            refuse_while_cycling(host, cur)?;
            let (w, globals) = crate::output::save::restore(&path, &reg, &plugins)
                .map_err(|e| CmdError::new(cur.cmd.clone(), path.clone(), e))?;
            host.globals_from_json(&globals)
                .map_err(|e| CmdError::new(cur.cmd.clone(), path.clone(), e))?;
            *host.world() = w;
            Ok(format!("restored {path}"))
        }
        "list" => {
            cur.finish()?;
            Ok(list(&host.world()))
        }
        "title" => {
            let t = cur.name("title")?;
            cur.finish()?;
            host.world().title = t;
            Ok(String::new())
        }
        "energy" => {
            cur.try_keyword(&["mechanical"]);
            let on = cur.boolean("energy")?;
            cur.finish()?;
            host.world().energy_on = on;
            Ok(String::new())
        }
        "history" => {
            let name = super::history::opt_name(cur)?;
            let k = cur.expect_keyword(&["mechanical", "timestep"])?;
            let q = if k == "timestep" {
                "timestep".to_string()
            } else {
                let mut all: Vec<&'static str> = MECH_QUANTITIES.to_vec();
                all.extend(["energy", "age", "aratio"]);
                match cur.expect_keyword(&all)? {
                    "energy" => format!("energy-{}", cur.name("energy name")?),
                    "age" => "time-total".into(),
                    "aratio" => "ratio-average".into(),
                    q => q.to_string(),
                }
            };
            cur.finish()?;
            let src = HistSource::Mech(q);
            let mut w = host.world();
            if let Err(e) = w.history_value(&src) {
                return Err(CmdError::new(cur.cmd.clone(), "", e));
            }
            let n = w
                .histories
                .add(name, src)
                .map_err(|e| CmdError::new(cur.cmd.clone(), "", e))?;
            Ok(format!("history '{n}'"))
        }
        "export" => {
            cur.expect_keyword(&["vtk"])?;
            let dir = cur.file_name("folder name")?;
            let index = if cur.next_is_number() {
                Some(cur.uint("file index")?)
            } else {
                None
            };
            cur.finish()?;
            let w = host.world();
            let files = crate::output::vtk::export(&w, &dir, index)
                .map_err(|e| CmdError::new(cur.cmd.clone(), dir.clone(), e))?;
            Ok(format!("wrote {} in {dir}", files.join(", ")))
        }
        "configure" => {
            cur.try_keyword(&["plugins", "plugin"]);
            cur.finish()?;
            Ok(String::new())
        }
        _ => Err(cur.err_word(s, "unknown model command")),
    }
}

fn condition(cur: &mut Cursor) -> Result<Condition, CmdError> {
    Ok(
        match cur.expect_keyword(&["stop", "destroy", "reflect", "periodic"])? {
            "stop" => Condition::Stop,
            "destroy" => Condition::Destroy,
            "reflect" => Condition::Reflect,
            _ => Condition::Periodic,
        },
    )
}

fn domain(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let cur_dom = host.world().domain;
    let mut lo_hi: Option<(Vec2, Vec2)> = cur_dom.map(|d| (d.lo, d.hi));
    let mut cond = cur_dom.map(|d| d.cond).unwrap_or([Condition::Stop; 2]);
    let mut any = false;
    while let Some(k) = cur.keyword(&["extent", "condition"])? {
        any = true;
        if k == "extent" {
            let t = cur.peek().map(|t| t.text()).unwrap_or_default();
            let x1 = cur.number("xmin")?;
            let x2 = cur.number("xmax")?;
            let (y1, y2) = if cur.next_is_number() {
                (cur.number("ymin")?, cur.number("ymax")?)
            } else {
                (x1, x2)
            };
            if !(x2 > x1 && y2 > y1) {
                return Err(cur.err_word(
                    t,
                    "the upper bounds must exceed the lower bounds (xmin xmax [ymin ymax])",
                ));
            }
            if !((x2 - x1).is_finite() && (y2 - y1).is_finite()) {
                return Err(cur.err_word(t, "the domain size must be finite"));
            }
            lo_hi = Some((Vec2::new(x1, y1), Vec2::new(x2, y2)));
        } else {
            let c = condition(cur)?;
            let c2 = if cur.peek_word().is_some_and(|w| {
                super::cursor::match_keyword("", w, &["stop", "destroy", "reflect", "periodic"])
                    .is_ok()
            }) {
                condition(cur)?
            } else {
                c
            };
            cond = [c, c2];
        }
    }
    if !any {
        return Err(cur.err("extent or condition"));
    }
    let Some((lo, hi)) = lo_hi else {
        return Err(cur.err_word(
            "condition",
            "set the extent first (model domain extent xmin xmax ...)",
        ));
    };
    let mut w = host.world();
    w.domain = Some(Domain { lo, hi, cond });
    w.dirty = true;
    Ok(String::new())
}

fn mechanical(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut ts = host.world().ts;
    let mut time_total = None;
    let mut any = false;
    const TS: [&str; 8] = [
        "automatic",
        "auto",
        "fix",
        "safety-factor",
        "increment",
        "maximum",
        "scale",
        "update",
    ];
    let mut in_timestep = false;
    loop {
        // After `timestep`, further timestep settings may follow without
        // repeating it (`timestep automatic increment 1.05`).
        let t = match in_timestep.then(|| cur.try_keyword(&TS)).flatten() {
            Some(t) => t,
            None => match cur.keyword(&["timestep", "time-total", "age"])? {
                None => break,
                Some("timestep") => {
                    any = true;
                    in_timestep = true;
                    cur.expect_keyword(&TS)?
                }
                Some(_) => {
                    any = true;
                    in_timestep = false;
                    time_total = Some(cur.nonneg("time-total", false)?);
                    continue;
                }
            },
        };
        match t {
            "automatic" | "auto" => ts.mode = TimestepMode::Automatic,
            "fix" => ts.mode = TimestepMode::Fix(cur.nonneg("timestep", true)?),
            "safety-factor" => ts.safety = cur.nonneg("safety-factor", true)?,
            "increment" => {
                let v = cur.nonneg("increment", true)?;
                if v < 1.0 {
                    return Err(cur.err_word(v.to_string(), "increment must be >= 1"));
                }
                ts.increment = v;
            }
            "maximum" => ts.maximum = Some(cur.nonneg("maximum timestep", true)?),
            "scale" => {
                ts.mode = TimestepMode::Scale(if cur.next_is_number() {
                    cur.nonneg("scale", true)?
                } else {
                    1.0
                })
            }
            _ => {
                cur.uint("update interval")?;
            }
        }
    }
    if !any {
        return Err(cur.err("timestep or time-total"));
    }
    let mut w = host.world();
    if !matches!(ts.mode, TimestepMode::Scale(_)) && matches!(w.ts.mode, TimestepMode::Scale(_)) {
        // Leaving density scaling: back to real masses, momentum kept.
        let b = &mut w.balls;
        for i in 0..b.len() {
            b.vel[i] = b.vel[i] * b.mass_scale[i];
            b.spin[i] *= b.moi_scale[i];
            b.mass_scale[i] = 1.0;
            b.moi_scale[i] = 1.0;
        }
    }
    w.ts = ts;
    if let Some(t) = time_total {
        w.time = t;
    }
    Ok(String::new())
}

/// Solve limits (reference §1 model solve).
#[derive(Clone, Debug, Default)]
pub struct Limits {
    /// ratio-average limit.
    pub ratio_avg: Option<f64>,
    /// ratio-maximum limit.
    pub ratio_max: Option<f64>,
    /// ratio-local limit.
    pub ratio_local: Option<f64>,
    /// unbalanced-average limit.
    pub unbal_avg: Option<f64>,
    /// unbalanced-maximum limit.
    pub unbal_max: Option<f64>,
    /// Model time elapsed in this solve.
    pub time: Option<f64>,
    /// Total model time.
    pub time_total: Option<f64>,
    /// Cycles in this solve.
    pub cycles: Option<u64>,
    /// Total cycles.
    pub cycles_total: Option<u64>,
    /// Wall-clock minutes.
    pub clock: Option<f64>,
    /// Stop when this function returns true/non-zero.
    pub fish_halt: Option<String>,
    /// All limits must be met (instead of any).
    pub and: bool,
}

impl Limits {
    fn met(
        &self,
        w: &World,
        start_time: f64,
        done: u64,
        started: std::time::Instant,
        halt: Option<bool>,
    ) -> bool {
        let mut tests: Vec<bool> = Vec::new();
        let r = &w.ratios;
        if let Some(l) = self.ratio_avg {
            tests.push(r.average <= l);
        }
        if let Some(l) = self.ratio_max {
            tests.push(r.maximum <= l);
        }
        if let Some(l) = self.ratio_local {
            tests.push(r.local <= l);
        }
        if let Some(l) = self.unbal_avg {
            tests.push(r.unbal_average <= l);
        }
        if let Some(l) = self.unbal_max {
            tests.push(r.unbal_maximum <= l);
        }
        if let Some(t) = self.time {
            tests.push(w.time - start_time >= t * (1.0 - 1e-12));
        }
        if let Some(t) = self.time_total {
            tests.push(w.time >= t * (1.0 - 1e-12));
        }
        if let Some(c) = self.cycles {
            tests.push(done >= c);
        }
        if let Some(c) = self.cycles_total {
            tests.push(w.step >= c);
        }
        if let Some(c) = self.clock {
            tests.push(started.elapsed().as_secs_f64() >= c * 60.0);
        }
        if let Some(h) = halt {
            tests.push(h);
        }
        if tests.is_empty() {
            return false;
        }
        if self.and {
            tests.iter().all(|&t| t)
        } else {
            tests.iter().any(|&t| t)
        }
    }
}

fn solve(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut l = Limits::default();
    let mut calm = None;
    let mut elastic = None;
    let kws = [
        "ratio",
        "ratio-average",
        "ratio-maximum",
        "ratio-local",
        "unbalanced-average",
        "unbalanced-maximum",
        "time",
        "time-total",
        "cycles",
        "cycles-total",
        "clock",
        "calm",
        "fish-halt",
        "fishhalt",
        "elastic",
        "and",
        "or",
        "aratio",
        "mratio",
        "age",
        "mechanical",
    ];
    while let Some(k) = cur.keyword(&kws)? {
        match k {
            "ratio" | "ratio-average" | "aratio" => l.ratio_avg = Some(cur.nonneg(k, false)?),
            "ratio-maximum" | "mratio" => l.ratio_max = Some(cur.nonneg(k, false)?),
            "ratio-local" => l.ratio_local = Some(cur.nonneg(k, false)?),
            "unbalanced-average" => l.unbal_avg = Some(cur.nonneg(k, false)?),
            "unbalanced-maximum" => l.unbal_max = Some(cur.nonneg(k, false)?),
            "time" => l.time = Some(cur.nonneg(k, false)?),
            "time-total" | "age" => l.time_total = Some(cur.nonneg(k, false)?),
            "cycles" => l.cycles = Some(cur.uint(k)?),
            "cycles-total" => l.cycles_total = Some(cur.uint(k)?),
            "clock" => l.clock = Some(cur.nonneg(k, false)?),
            "calm" => calm = Some(cur.uint(k)?.max(1)),
            "fish-halt" | "fishhalt" => {
                let f = cur.func("fish-halt")?;
                if !host.fish_exists(&f) {
                    return Err(
                        cur.err_word(format!("@{f}"), "no rhai function of that name is defined")
                    );
                }
                l.fish_halt = Some(f);
            }
            "elastic" => elastic = Some(cur.try_keyword(&["only"]).is_some()),
            "and" => l.and = true,
            "or" => l.and = false,
            _ => {}
        }
    }
    cur.finish()?;
    let plain = l.ratio_avg.is_none()
        && l.ratio_max.is_none()
        && l.ratio_local.is_none()
        && l.unbal_avg.is_none()
        && l.unbal_max.is_none()
        && l.time.is_none()
        && l.time_total.is_none()
        && l.cycles.is_none()
        && l.cycles_total.is_none()
        && l.clock.is_none()
        && l.fish_halt.is_none();
    if plain {
        l.ratio_avg = Some(1e-5);
    }
    let mut total = 0;
    if let Some(only) = elastic {
        host.world().can_fail = false;
        let r = run_cycles(host, &cur.cmd, None, Some(&l), calm);
        host.world().can_fail = true;
        total += r?;
        if only {
            return Ok(format!("{total} cycles (elastic stage only)"));
        }
    }
    total += run_cycles(host, &cur.cmd, None, Some(&l), calm)?;
    Ok(format!("{total} cycles"))
}

/// Callback buckets by stage: before 0, before 10, before 30, before 40, after 42.
fn buckets(w: &World) -> [Vec<(String, u64)>; 5] {
    let mut b: [Vec<(String, u64)>; 5] = Default::default();
    let mut cbs: Vec<_> = w.callbacks.iter().filter(|c| c.point.is_some()).collect();
    cbs.sort_by(|a, b| {
        a.point
            .partial_cmp(&b.point)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    for c in cbs {
        let p = c.point.unwrap_or(0.0);
        let k = if p < 0.0 {
            0
        } else if p < 10.0 {
            1
        } else if p < 30.0 {
            2
        } else if p < 40.0 {
            3
        } else {
            4
        };
        b[k].push((c.func.clone(), c.interval.max(1)));
    }
    b
}

/// Runs the callbacks of bucket `b` due at `step`; true when any ran.
fn run_bucket(
    host: &mut dyn Host,
    cmd: &str,
    b: &[(String, u64)],
    step: u64,
) -> Result<bool, CmdError> {
    let mut ran = false;
    for (f, every) in b {
        if step.is_multiple_of(*every) {
            ran = true;
            host.call_point(f).map_err(|e| {
                CmdError::new(cmd, format!("@{f}"), format!("callback failed: {e}"))
            })?;
        }
    }
    Ok(ran)
}

/// After a failed force stage: restore the run's checkpoint, taken when
/// `cp_done` cycles of the run were complete, and replay the cycles up to
/// `done` (the ones completed before the failing cycle). Returns the
/// failure `e` with where the model was left.
fn roll_back(
    w: &mut World,
    e: String,
    done: u64,
    cp_done: Option<u64>,
    calm: Option<u64>,
) -> String {
    let Some(first) = cp_done else { return e };
    if !w.restore_checkpoint() {
        return format!("{e}; the model is at the stage where the cycle stopped (bodies or histories were created or deleted since its checkpoint, by a callback or a domain condition, so it could not be undone)");
    }
    let at = w.step;
    match replay(w, first, done - first, calm) {
        Ok(()) => format!("{e}; the cycle was stopped and the model is at the end of the last completed cycle (step {})", w.step),
        Err(again) => {
            // A plugin that fails differently the second time is not
            // deterministic: go back to the checkpoint itself.
            w.restore_checkpoint();
            format!("{e}; while the model was being returned to the end of the last completed cycle (by replaying the cycles since step {at}), a cycle failed again: {again}; the plugin's results are not reproducible, and the model is at step {at}")
        }
    }
}

/// Runs `cycles` cycles again after a restore, as `run_cycles` ran them
/// (a run without rhai callbacks): the stages, calming and history
/// samples. `first` is the run's cycle count at the restored checkpoint.
fn replay(w: &mut World, first: u64, cycles: u64, calm: Option<u64>) -> Result<(), String> {
    for k in 1..=cycles {
        w.cycle_once()?;
        if calm.is_some_and(|c| (first + k).is_multiple_of(c)) {
            w.calm();
        }
        if !w.histories.list.is_empty() && w.step.is_multiple_of(w.histories.interval.max(1)) {
            w.sample_histories(&mut |f| Err(format!("no value for @{f}")))?;
        }
    }
    Ok(())
}

/// Runs `n` cycles (or until `limits` are met) with callbacks, events,
/// histories, calming, progress and Ctrl-C. Returns the cycles taken.
pub fn run_cycles(
    host: &mut dyn Host,
    cmd: &str,
    n: Option<u64>,
    limits: Option<&Limits>,
    calm: Option<u64>,
) -> Result<u64, CmdError> {
    let err = |e: String| CmdError::new(cmd, "", e);
    if host.world().cycling {
        return Err(err(
            "refused inside a callback or fish function while the model is cycling (it would cycle within a cycle); call it after the running cycle command returns".into(),
        ));
    }
    let (cbs, events, fish_hist, start_time) = {
        let mut w = host.world();
        w.prepare_cycling().map_err(err)?;
        let events: Vec<(String, String)> = w
            .callbacks
            .iter()
            .filter_map(|c| c.event.clone().map(|e| (c.func.clone(), e)))
            .collect();
        w.want_events = !events.is_empty();
        let fish_hist = w
            .histories
            .list
            .iter()
            .any(|h| matches!(h.source, HistSource::Fish(_)));
        (buckets(&w), events, fish_hist, w.time)
    };
    let any_cb = cbs.iter().any(|b| !b.is_empty());
    let started = std::time::Instant::now();
    let mut done = 0u64;
    let mut last_report = std::time::Instant::now();
    host.interrupted(true);
    let mut evs: Vec<(u64, u32, u16)> = Vec::new();
    // With plugin models a checkpoint lets a failing plugin call leave the
    // model at the end of the last completed cycle. Cycles are
    // deterministic, so one is taken every REPLAY_WINDOW cycles and the
    // cycles completed since are run again after restoring it. A cycle in
    // which rhai code ran (callbacks, events, fish histories, fish-halt)
    // acted outside the model and must not run again: the next cycle takes
    // a new checkpoint (and decides again whether plugins are in use: the
    // code may have installed a plugin model). A run that may delete bodies
    // (a `destroy` domain condition) takes one before every cycle.
    let window = if host
        .world()
        .domain
        .is_none_or(|d| !d.cond.contains(&crate::model::domain::Condition::Destroy))
    {
        crate::model::checkpoint::REPLAY_WINDOW
    } else {
        1
    };
    let mut rhai_ran = false;
    // `done` when plugin use was last decided, and at the checkpoint.
    let mut decided: Option<u64> = None;
    let mut cp_done: Option<u64> = None;
    host.world().drop_checkpoint();
    host.world().cycling = true;
    // A failing stage (a plugin's force law, a plugin method while a
    // search installs contacts, a non-finite plugin stiffness) goes back to
    // the end of the last completed cycle.
    let stage = |host: &mut dyn Host,
                 f: fn(&mut World) -> Result<(), String>,
                 done: u64,
                 cp_done: Option<u64>|
     -> Result<(), CmdError> {
        let mut w = host.world();
        f(&mut w).map_err(|e| CmdError::new(cmd, "", roll_back(&mut w, e, done, cp_done, calm)))
    };
    let result = (|| -> Result<(), CmdError> {
        loop {
            if let Some(n) = n {
                if done >= n {
                    break;
                }
            }
            if host.interrupted(true) {
                host.progress(done, n, 0.0, true);
                return Err(CmdError::new(cmd, "", format!("interrupted (Ctrl-C) after {done} cycles; the model is at the end of the last completed cycle")));
            }
            let step = host.world().step + 1;
            // A callback due before the force stage runs in the cycle that
            // may fail: the checkpoint must be taken before it.
            let early = cbs[..4]
                .iter()
                .flatten()
                .any(|(_, e)| step.is_multiple_of(*e));
            if rhai_ran || early || decided.is_none_or(|d| done - d >= window) {
                let mut w = host.world();
                decided = Some(done);
                rhai_ran = false;
                if w.plugins_in_use() {
                    w.take_checkpoint(window);
                    cp_done = Some(done);
                } else {
                    w.drop_checkpoint();
                    cp_done = None;
                }
            }
            if any_cb {
                rhai_ran |= run_bucket(host, cmd, &cbs[0], step)?;
                stage(host, World::stage_timestep, done, cp_done)?;
                rhai_ran |= run_bucket(host, cmd, &cbs[1], step)?;
                host.world().stage_motion();
                rhai_ran |= run_bucket(host, cmd, &cbs[2], step)?;
                stage(host, World::stage_search, done, cp_done)?;
                rhai_ran |= run_bucket(host, cmd, &cbs[3], step)?;
                stage(host, World::stage_forces, done, cp_done)?;
                // Events are taken before later callbacks can change the contacts.
                if !events.is_empty() {
                    evs.clear();
                    evs.extend_from_slice(&host.world().scratch.events);
                }
                rhai_ran |= run_bucket(host, cmd, &cbs[4], step)?;
            } else {
                stage(host, World::stage_timestep, done, cp_done)?;
                host.world().stage_motion();
                stage(host, World::stage_search, done, cp_done)?;
                stage(host, World::stage_forces, done, cp_done)?;
                if !events.is_empty() {
                    evs.clear();
                    evs.extend_from_slice(&host.world().scratch.events);
                }
            }
            done += 1;
            let new_warnings: Vec<String> = {
                let mut w = host.world();
                if w.warnings.len() > w.warnings_shown {
                    let v = w.warnings[w.warnings_shown..].to_vec();
                    w.warnings_shown = w.warnings.len();
                    v
                } else {
                    Vec::new()
                }
            };
            for m in &new_warnings {
                host.warn(m);
            }
            // Events (contact_activated, slip_change, a plugin's own) to rhai callbacks.
            if !events.is_empty() {
                for &(cid, bits, model) in &evs {
                    let custom: &[&str] = if bits >> 8 != 0 {
                        host.world()
                            .registry
                            .get(model as usize)
                            .get()
                            .custom_events()
                    } else {
                        &[]
                    };
                    for (f, ev) in &events {
                        let fire: Vec<Option<f64>> = match ev.as_str() {
                            "contact_activated"
                                if bits & crate::contact_models::event::ACTIVATED != 0 =>
                            {
                                vec![None]
                            }
                            "slip_change" => {
                                let mut v = Vec::new();
                                if bits & crate::contact_models::event::SLIP_START != 0 {
                                    v.push(Some(0.0));
                                }
                                if bits & crate::contact_models::event::SLIP_END != 0 {
                                    v.push(Some(1.0));
                                }
                                v
                            }
                            name => {
                                match custom.iter().position(|c| c.eq_ignore_ascii_case(name)) {
                                    Some(k)
                                        if bits & (crate::contact_models::event::CUSTOM0 << k)
                                            != 0 =>
                                    {
                                        vec![None]
                                    }
                                    _ => vec![],
                                }
                            }
                        };
                        for val in fire {
                            rhai_ran = true;
                            host.call_event(f, cid, val).map_err(|e| {
                                CmdError::new(
                                    cmd,
                                    format!("@{f}"),
                                    format!("event callback failed: {e}"),
                                )
                            })?;
                        }
                    }
                }
            }
            if let Some(c) = calm {
                if done.is_multiple_of(c) {
                    host.world().calm();
                }
            }
            let (interval, step_now, has_hist) = {
                let w = host.world();
                (
                    w.histories.interval.max(1),
                    w.step,
                    !w.histories.list.is_empty(),
                )
            };
            if has_hist && step_now % interval == 0 {
                let mut fish_vals: Vec<(String, f64)> = Vec::new();
                if fish_hist {
                    let names: Vec<String> = host
                        .world()
                        .histories
                        .list
                        .iter()
                        .filter_map(|h| match &h.source {
                            HistSource::Fish(f) => Some(f.clone()),
                            _ => None,
                        })
                        .collect();
                    for f in names {
                        rhai_ran = true;
                        let v = host.fish_number(&f).map_err(|e| {
                            CmdError::new(cmd, format!("@{f}"), format!("fish history failed: {e}"))
                        })?;
                        fish_vals.push((f, v));
                    }
                }
                let mut w = host.world();
                w.sample_histories(&mut |f| {
                    fish_vals
                        .iter()
                        .find(|(n, _)| n == f)
                        .map(|(_, v)| *v)
                        .ok_or_else(|| format!("no value for @{f}"))
                })
                .map_err(err)?;
            }
            if let Some(l) = limits {
                let halt = match &l.fish_halt {
                    Some(f) => Some({
                        rhai_ran = true;
                        host.fish_truthy(f).map_err(|e| {
                            CmdError::new(cmd, format!("@{f}"), format!("fish-halt failed: {e}"))
                        })?
                    }),
                    None => None,
                };
                let met = {
                    let w = host.world();
                    l.met(&w, start_time, done, started, halt)
                };
                if met {
                    break;
                }
            }
            if last_report.elapsed().as_millis() >= 200 {
                last_report = std::time::Instant::now();
                let r = host.world().ratios.average;
                host.progress(done, n, r, false);
            }
        }
        Ok(())
    })();
    // A checkpoint belongs to this run: never restored by a later one.
    host.world().drop_checkpoint();
    host.world().cycling = false;
    result?;
    let r = host.world().ratios.average;
    host.progress(done, n, r, true);
    Ok(done)
}

/// Summary printed by `model list`.
pub fn list(w: &World) -> String {
    let mut s = String::new();
    if !w.title.is_empty() {
        s.push_str(&format!("title: {}\n", w.title));
    }
    match &w.domain {
        Some(d) => s.push_str(&format!(
            "domain: x [{}, {}] y [{}, {}] condition {} {}\n",
            d.lo.x,
            d.hi.x,
            d.lo.y,
            d.hi.y,
            d.cond[0].name(),
            d.cond[1].name()
        )),
        None => s.push_str("domain: not set\n"),
    }
    let active = w.contacts.list.iter().filter(|c| c.active).count();
    s.push_str(&format!(
        "balls: {}  walls: {}  contacts: {} ({} active)  measures: {}  histories: {}\n",
        w.balls.len(),
        w.walls.len(),
        w.contacts.len(),
        active,
        w.measures.len(),
        w.histories.list.len()
    ));
    s.push_str(&format!(
        "step: {}  time: {:e}  timestep: {:e} ({:?})  gravity: ({}, {})\n",
        w.step, w.time, w.dt, w.ts.mode, w.gravity.x, w.gravity.y
    ));
    s.push_str(&format!(
        "ratio-average: {:e}  ratio-maximum: {:e}  energy tracking: {}",
        w.ratios.average,
        w.ratios.maximum,
        if w.energy_on { "on" } else { "off" }
    ));
    s
}
