//! `model ...` commands. `model cycle` and `model solve` parse their
//! request and hand it to the loop of [`crate::model::run`].

use super::{CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::model::domain::{Condition, Domain};
use crate::model::quantity;
use crate::model::records::history::HistSource;
use crate::model::run::{Limits, RunSpec};
use crate::model::{TimestepMode, World};

/// A callback may not replace the model the running cycle command works on
/// (nor start another cycle command).
fn refuse_while_cycling(host: &mut dyn Host, cur: &Cursor) -> Result<(), CmdError> {
    if host.world().is_cycling() {
        return Err(CmdError::new(
            cur.cmd.clone(),
            "",
            "refused inside a callback or fish function while the model is cycling; call it after the running cycle command returns",
        ));
    }
    Ok(())
}

/// `model new`.
pub fn new(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    refuse_while_cycling(host, cur)?;
    let mut w = host.world();
    *w = World::new_keeping_plugins(&w);
    Ok(String::new())
}

/// `model gravity`.
pub fn gravity(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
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
    host.world().set_gravity(g);
    Ok(String::new())
}

/// `model random`.
pub fn random(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let seed = if cur.at_end() {
        10001
    } else {
        cur.uint("seed")?
    };
    cur.finish()?;
    host.world().seed_random(seed);
    Ok(String::new())
}

/// `model cycle`.
pub fn cycle(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let n = cur.uint("number of cycles")?;
    let mut calm = None;
    if cur.try_keyword(&["calm"]).is_some() {
        calm = Some(cur.uint("calm interval")?.max(1));
    }
    cur.finish()?;
    let spec = RunSpec {
        calm,
        ..RunSpec::cycles(n)
    };
    let done = super::run_cycles(host, &cur.cmd, &spec)?;
    let w = host.world();
    Ok(format!(
        "cycle: {done} cycles, time {:.6e} s (step {})",
        w.time(),
        w.step()
    ))
}

/// `model calm`.
pub fn calm(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    host.world().calm();
    Ok(String::new())
}

/// `model clean`.
pub fn clean(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.try_keyword(&["all"]);
    cur.finish()?;
    let mut w = host.world();
    w.invalidate_search();
    w.run_search()
        .map_err(|e| CmdError::new(cur.cmd.clone(), "", e.to_string()))?;
    Ok(String::new())
}

/// `model large-strain`.
pub fn large_strain(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let b = cur.boolean("large-strain")?;
    cur.finish()?;
    host.world().set_large_strain(b);
    Ok(String::new())
}

/// `model save`.
pub fn save(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = cur.file_name("file name")?;
    cur.finish()?;
    let path = crate::output::save::save_path(&name);
    let globals = host.globals_to_json();
    let w = host.world();
    crate::output::save::save(&w, globals, &path)
        .map_err(|e| CmdError::new(cur.cmd.clone(), path.clone(), e.to_string()))?;
    Ok(format!("saved {path}"))
}

/// `model restore`.
pub fn restore(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = cur.file_name("file name")?;
    cur.finish()?;
    let path = crate::output::save::restore_path(&name);
    let (reg, plugins) = {
        let w = host.world();
        (w.registry().clone(), w.plugins().to_vec())
    };
    refuse_while_cycling(host, cur)?;
    let (w, globals) = crate::output::save::restore(&path, &reg, &plugins)
        .map_err(|e| CmdError::new(cur.cmd.clone(), path.clone(), e.to_string()))?;
    host.globals_from_json(&globals)
        .map_err(|e| CmdError::new(cur.cmd.clone(), path.clone(), e))?;
    *host.world() = w;
    Ok(format!("restored {path}"))
}

/// `model list`.
pub fn list(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    Ok(summary(&host.world()))
}

/// `model title`.
pub fn title(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let t = cur.name("title")?;
    cur.finish()?;
    host.world().set_title(t);
    Ok(String::new())
}

/// `model energy`.
pub fn energy(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.try_keyword(&["mechanical"]);
    let on = cur.boolean("energy")?;
    cur.finish()?;
    host.world().set_energy_tracking(on);
    Ok(String::new())
}

/// `model profile on|off|list|export 'file'`: the cost profile of the
/// cycles run while it is on ([`crate::model::profile`]).
pub fn profile(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let what = cur.expect_keyword(&["on", "off", "list", "export"])?;
    let file = if what == "export" {
        Some(cur.file_name("file name")?)
    } else {
        None
    };
    cur.finish()?;
    if what == "on" || what == "off" {
        // The cycle's timers are set when a cycle command starts.
        refuse_while_cycling(host, cur)?;
    }
    let mut w = host.world();
    match what {
        "on" | "off" => {
            w.set_profile(what == "on");
            Ok(String::new())
        }
        _ => {
            let rows = w.profile_rows();
            if rows[0].calls == 0 {
                return Err(cur.err_word(
                    what,
                    "no cycles profiled yet: model profile on, then model cycle N",
                ));
            }
            let Some(file) = file else {
                return Ok(crate::model::profile::table(
                    &rows,
                    rayon::current_num_threads(),
                ));
            };
            write_csv(cur, &file, &crate::model::profile::csv(&rows))
        }
    }
}

/// `model budget on|off|list [range …]|export 'file'`: the force and
/// energy budget ([`crate::model::budget`]).
pub fn budget(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    use super::range::{ask_fish_for, parse_optional_for, Target};
    let what = cur.expect_keyword(&["on", "off", "list", "export"])?;
    let file = if what == "export" {
        Some(cur.file_name("file name")?)
    } else {
        None
    };
    let mut range = if what == "list" {
        Some(parse_optional_for(cur, Target::Contact)?)
    } else {
        None
    };
    if let Some(r) = range.as_mut().filter(|r| r.has_fish()) {
        ask_fish_for(host, cur, r, Target::Contact)?;
    }
    cur.finish()?;
    if what == "on" || what == "off" {
        refuse_while_cycling(host, cur)?;
        host.world().set_budget(what == "on");
        return Ok(String::new());
    }
    let w = host.world();
    if let Some(r) = range.filter(|r| !r.is_all()) {
        let sel: Vec<usize> = (0..w.contacts().len())
            .filter(|&i| r.matches_contact(&w, i))
            .collect();
        if sel.is_empty() {
            return Ok(super::range::nothing_selected(cur, &r, "contacts"));
        }
        return Ok(crate::model::budget::table(&w.budget_snapshot(&sel)));
    }
    if w.budget().cycles() == 0 {
        return Err(cur.err_word(
            what,
            "no cycles in the budget yet: model budget on, then model cycle N (or list range ... for the contacts now)",
        ));
    }
    let report = w.budget_report();
    let Some(file) = file else {
        return Ok(crate::model::budget::table(&report));
    };
    write_csv(cur, &file, &crate::model::budget::csv(&report))
}

/// Writes an export's CSV `text` to `file` (`.csv` when it has no
/// extension) in the output folder.
fn write_csv(cur: &Cursor, file: &str, text: &str) -> Result<String, CmdError> {
    let path = crate::platform::output_file(&crate::platform::default_extension(file, "csv"));
    std::fs::write(&path, text).map_err(|e| cur.err_word(path.clone(), e.to_string()))?;
    Ok(format!("wrote {path}"))
}

/// `model advise`: suggestions with numbers ([`crate::model::advise`]).
pub fn advise(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.finish()?;
    let advice = host.world().advice();
    if advice.is_empty() {
        return Ok("model advise: nothing to suggest: the step is not held down by a few bodies, collisions last 10 steps or more, neither local damping (with energies on) nor a callback (with the profile on) takes a large share, and no force part (with the budget on) carries next to nothing".to_string());
    }
    let mut s = String::new();
    for (k, a) in advice.iter().enumerate() {
        s.push_str(&format!("{}. [{}] {}\n", k + 1, a.topic, a.text));
    }
    s.pop();
    Ok(s)
}

/// `model history`.
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let name = super::history::opt_name(cur)?;
    let k = cur.expect_keyword(&["mechanical", "timestep"])?;
    let q = if k == "timestep" {
        "timestep".to_string()
    } else {
        let mut all = quantity::MECH.keywords(false);
        all.push("energy");
        match cur.expect_keyword(&all)? {
            "energy" => {
                let e = cur.name("energy name")?;
                let name = energy_name(&e);
                if host.world().energy_by_name(&name).is_none() {
                    return Err(cur.err_word(
                        e,
                        "an energy: energy-kinetic, energy-body, energy-boundary, energy-local-damping, or one the contact models keep (energy-strain, energy-slip, energy-dashpot, energy-rrstrain, energy-rrslip, ...)",
                    ));
                }
                format!("energy-{name}")
            }
            q => quantity::MECH
                .find(q)
                .map_or(q, |(row, _)| row.name)
                .to_string(),
        }
    };
    cur.finish()?;
    let n = host
        .world()
        .add_history(name, HistSource::Mech(q))
        .map_err(|e| CmdError::new(cur.cmd.clone(), "", e.to_string()))?;
    Ok(format!("history '{n}'"))
}

/// rpfc's name of an energy written the PFC 7 way (`energy-kinetic`,
/// `energy-local-damping`, `energy-strain` → `estrain`, `energy-rrslip` →
/// `errslip`) or the older way (`kinetic`, `estrain`). A contact energy
/// that no contact of the scene has sums to 0, as in PFC; a name that no
/// contact model keeps is refused by the caller.
fn energy_name(word: &str) -> String {
    let w = word.to_ascii_lowercase();
    let w = w.strip_prefix("energy-").unwrap_or(&w);
    match w {
        "kinetic" | "body" | "boundary" | "local-damping" => w.to_string(),
        "localdamping" | "damping" => "local-damping".to_string(),
        _ if w.starts_with('e') => w.to_string(),
        _ => format!("e{w}"),
    }
}

/// `model export`.
pub fn export(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.expect_keyword(&["vtk"])?;
    let dir = crate::platform::output_file(&cur.file_name("folder name")?);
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

/// `model orientation-tracking on|off`: rpfc always tracks each ball's
/// rotation (`rotation`, `b.rotation`), so the switch is accepted and
/// changes nothing; the output says so.
pub fn orientation_tracking(_host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let on = cur.boolean("orientation-tracking")?;
    cur.finish()?;
    Ok(if on {
        "note: orientation-tracking: ball rotations are always tracked".to_string()
    } else {
        "note: orientation-tracking: ball rotations are always tracked (off has no effect)"
            .to_string()
    })
}

/// `model configure`.
pub fn configure(_host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.try_keyword(&["plugins", "plugin"]);
    cur.finish()?;
    Ok(String::new())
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

/// `model domain`.
pub fn domain(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let cur_dom = host.world().domain().copied();
    let mut lo_hi: Option<(Vec2, Vec2)> = cur_dom.map(|d| (d.lo, d.hi));
    let mut cond = cur_dom.map(|d| d.cond).unwrap_or([Condition::Stop; 2]);
    let mut any = false;
    while let Some(k) = cur.keyword(&["extent", "condition"])? {
        any = true;
        if k == "extent" {
            let t = cur.peek().map(|t| t.text()).unwrap_or_default();
            let (x1, x2) = cur.pair("xmin", "xmax")?;
            let (y1, y2) = if cur.next_is_value() {
                cur.pair("ymin", "ymax")?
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
    host.world().set_domain(Domain { lo, hi, cond });
    Ok(String::new())
}

/// `model mechanical timestep ...` and `time-total`.
pub fn mechanical(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut ts = *host.world().timestep_settings();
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
    w.set_timestep_settings(ts);
    if let Some(t) = time_total {
        w.set_time(t);
    }
    Ok(String::new())
}

/// `model solve`: cycles until the limits are met.
pub fn solve(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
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
    if l.is_empty() {
        l.ratio_avg = Some(1e-5);
    }
    let spec = RunSpec {
        calm,
        ..RunSpec::solve(l.clone())
    };
    let mut total = 0;
    let mut start = host.world().time();
    if let Some(only) = elastic {
        let stage = RunSpec {
            strength: false,
            ..spec.clone()
        };
        total += super::run_cycles(host, &cur.cmd, &stage)?;
        if only {
            let w = host.world();
            let how = solve_ending(&w, &l, start, total);
            return Ok(format!(
                "solve (elastic stage only): {how} after {total} cycles, time {:.6e} s",
                w.time()
            ));
        }
        start = host.world().time();
    }
    let last = super::run_cycles(host, &cur.cmd, &spec)?;
    total += last;
    let w = host.world();
    let how = solve_ending(&w, &l, start, last);
    Ok(format!(
        "solve: {how} after {total} cycles, time {:.6e} s",
        w.time()
    ))
}

/// How a solve ended, in words: the limits met after its `done` cycles
/// (from model time `start`), joined by `and`/`or` as given; a run that
/// met none stopped on fish-halt or by an interrupt.
fn solve_ending(w: &World, l: &Limits, start: f64, done: u64) -> String {
    let r = w.ratios();
    let le = |name: &str, v: f64, lim: Option<f64>| {
        lim.filter(|&x| v <= x)
            .map(|x| format!("{name} {v:.3e} <= {x:.3e}"))
    };
    let ge = |name: &str, v: f64, lim: Option<f64>| {
        lim.filter(|&x| v >= x * (1.0 - 1e-12))
            .map(|x| format!("{name} {v:.6e} >= {x:.6e}"))
    };
    let met: Vec<String> = [
        le("ratio-average", r.average, l.ratio_avg),
        le("ratio-maximum", r.maximum, l.ratio_max),
        le("ratio-local", r.local, l.ratio_local),
        le("unbalanced-average", r.unbal_average, l.unbal_avg),
        le("unbalanced-maximum", r.unbal_maximum, l.unbal_max),
        ge("time", w.time() - start, l.time),
        ge("time-total", w.time(), l.time_total),
        l.cycles
            .filter(|&c| done >= c)
            .map(|c| format!("cycles {done} >= {c}")),
        l.cycles_total
            .filter(|&c| w.step() >= c)
            .map(|c| format!("cycles-total {} >= {c}", w.step())),
    ]
    .into_iter()
    .flatten()
    .collect();
    if met.is_empty() {
        return match (&l.fish_halt, l.clock) {
            (Some(f), _) => format!("fish-halt @{f} asked to stop"),
            (None, Some(m)) => format!("clock {m} minutes reached"),
            _ => "stopped before a limit was met".to_string(),
        };
    }
    met.join(if l.and { " and " } else { ", " })
}

/// Summary printed by `model list`.
pub fn summary(w: &World) -> String {
    let mut s = String::new();
    if !w.title().is_empty() {
        s.push_str(&format!("title: {}\n", w.title()));
    }
    match &w.domain() {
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
    let active = w.contacts().list.iter().filter(|c| c.active).count();
    s.push_str(&format!(
        "balls: {}  walls: {}  contacts: {} ({} active)  measures: {}  histories: {}\n",
        w.balls().len(),
        w.walls().len(),
        w.contacts().len(),
        active,
        w.measures().len(),
        w.histories().list.len()
    ));
    s.push_str(&format!(
        "step: {}  time: {:e}  timestep: {:e} ({:?})  gravity: ({}, {})\n",
        w.step(),
        w.time(),
        w.dt(),
        w.timestep_settings().mode,
        w.gravity().x,
        w.gravity().y
    ));
    s.push_str(&format!(
        "ratio-average: {:e}  ratio-maximum: {:e}  energy tracking: {}",
        w.ratios().average,
        w.ratios().maximum,
        if w.energy_on() { "on" } else { "off" }
    ));
    s
}

/// `model results`: record the bodies at intervals while cycling, and
/// bring records back (PFC's results files; see
/// [`crate::model::records::results`]).
pub fn results(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    use crate::model::records::results::Every;
    let what = cur.expect_keyword(&["interval", "prefix", "export", "import", "map", "list"])?;
    match what {
        "interval" => {
            let every = match cur.try_keyword(&["mechanical", "time", "off"]) {
                Some("off") => None,
                Some(_) => {
                    let t = cur.number("interval of model time")?;
                    if !(t > 0.0 && t.is_finite()) {
                        return Err(
                            cur.err_word(t.to_string(), "a positive interval of model time")
                        );
                    }
                    Some(Every::Time(t))
                }
                None => {
                    let n = cur.uint("interval in cycles")?;
                    if n == 0 {
                        return Err(cur.err_word("0", "at least 1 cycle"));
                    }
                    Some(Every::Cycles(n))
                }
            };
            // PFC's `warn on|off` (about filling the disk) is accepted.
            if cur.try_keyword(&["warn"]).is_some() {
                cur.boolean("warn")?;
            }
            cur.finish()?;
            host.world().set_results_interval(every);
            Ok(String::new())
        }
        "prefix" => {
            let p = cur.file_name("file-name prefix")?;
            cur.finish()?;
            host.world().set_results_options(Some(p), None, None);
            Ok(String::new())
        }
        "export" => {
            let p = cur.file_name("results file")?;
            cur.finish()?;
            let path = crate::platform::default_extension(&p, "p2res");
            crate::output::results::write(&host.world(), &path)
                .map_err(|e| cur.err_word(path.clone(), e))?;
            Ok(format!("wrote {path}"))
        }
        "import" => {
            let p = cur.file_name("results file")?;
            cur.try_keyword(&["skip-fish"]);
            cur.finish()?;
            refuse_while_cycling(host, cur)?;
            let path = crate::platform::default_extension(&p, "p2res");
            let (bodies, time, step) =
                crate::output::results::read(&path).map_err(|e| cur.err_word(path.clone(), e))?;
            host.world().import_bodies(bodies, time, step);
            Ok(format!("imported {path}"))
        }
        "map" => {
            let v = cur.func("FISH variable for the map")?;
            cur.finish()?;
            let mut m = serde_json::Map::new();
            for (t, f) in &host.world().results().files {
                m.insert(format!("{t}"), serde_json::Value::String(f.clone()));
            }
            let n = m.len();
            host.set_global(&v, serde_json::Value::Object(m))
                .map_err(|e| cur.err_word(format!("@{v}"), e))?;
            Ok(format!("@{v}: {n} results"))
        }
        _ => {
            cur.finish()?;
            let w = host.world();
            let r = w.results();
            let every = match r.every {
                None => "not recording".to_string(),
                Some(Every::Time(t)) => format!("every {t} s of model time"),
                Some(Every::Cycles(n)) => format!("every {n} cycles"),
            };
            let mut s = format!("results: {every}, files {}_NNNN.p2res", r.prefix());
            for (t, f) in &r.files {
                s.push_str(&format!("\n  time {t}: {f}"));
            }
            Ok(s)
        }
    }
}

/// `ball results` / `wall results`: `active on|off` and PFC's
/// `add-attribute NAME` (a results file holds every attribute already).
pub fn body_results(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let balls = cur.cmd.starts_with("ball");
    let mut active = None;
    while !cur.at_end() {
        match cur.expect_keyword(&["active", "add-attribute", "remove-attribute"])? {
            "active" => active = Some(cur.boolean("active")?),
            _ => {
                cur.name("attribute")?;
            }
        }
    }
    let mut w = host.world();
    if balls {
        w.set_results_options(None, active, None);
    } else {
        w.set_results_options(None, None, active);
    }
    Ok(String::new())
}
