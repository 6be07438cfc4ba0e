//! Help text for every command, and the vocabulary the shell completes from.
//!
//! One row per command: its path, its usage line (keywords, with PFC's
//! defaults), and a description. Adding a command means adding a row here;
//! a test checks that every dispatched command has one.

/// One help entry.
pub struct HelpEntry {
    /// Command path (`ball generate`).
    pub path: &'static str,
    /// Usage with keywords and defaults.
    pub usage: &'static str,
    /// What it does.
    pub text: &'static str,
}

/// All help entries.
pub static HELP: &[HelpEntry] = &[
    HelpEntry { path: "model new", usage: "model new", text: "Wipes the model: bodies, contacts, CMAT, histories, callbacks (PFC 5: new)." },
    HelpEntry { path: "model domain", usage: "model domain extent xmin xmax [ymin ymax] [condition stop|destroy|reflect|periodic [c_y]]", text: "Sets the domain, which must exist before bodies are created. One condition sets both directions, two set x then y. Default condition: stop. Omitted y bounds repeat the x bounds." },
    HelpEntry { path: "model gravity", usage: "model gravity gx gy | model gravity g", text: "Sets gravity. A single value g means (0, -g). PFC 5: set gravity." },
    HelpEntry { path: "model random", usage: "model random seed", text: "Seeds the random generator used by ball generate/distribute (default seed 10001)." },
    HelpEntry { path: "model mechanical", usage: "model mechanical timestep automatic | fix dt | safety-factor f (0.8) | increment f (1.05) | maximum dt | scale [f (1)] ; model mechanical time-total t", text: "Timestep control. automatic: safety*min(sqrt(m/k)) with a kinematic limit (no ball moves more than 0.1 of its radius per step), growth at most 'increment' per cycle. scale: density scaling, inertial masses set so the step is f. PFC 5: set timestep auto|fix|scale." },
    HelpEntry { path: "model cycle", usage: "model cycle n [calm i]", text: "Takes n cycles; with calm, zeroes velocities every i cycles. PFC 5: cycle. Ctrl-C stops at the end of the current cycle." },
    HelpEntry { path: "model step", usage: "model step n", text: "Same as model cycle n." },
    HelpEntry { path: "model solve", usage: "model solve [ratio f] [ratio-average f] [ratio-maximum f] [ratio-local f] [unbalanced-average f] [unbalanced-maximum f] [time f] [time-total f] [cycles i] [cycles-total i] [clock minutes] [calm i] [fish-halt @f] [elastic [only]] [and|or]", text: "Cycles until a limit is met (any limit, or all with 'and'). Bare 'model solve' means ratio-average 1e-5. ratio = ratio-average. Ratios: mean/max unbalanced force over mean applied force magnitude (contact + body + applied). elastic: first a stage with strengths suppressed (no sliding), then a normal one. PFC 5: solve, solve aratio f." },
    HelpEntry { path: "model calm", usage: "model calm", text: "Zeroes all velocities and spins that are not fixed." },
    HelpEntry { path: "model clean", usage: "model clean [all]", text: "Creates and deletes contacts now, without cycling." },
    HelpEntry { path: "model large-strain", usage: "model large-strain on|off", text: "Large strain (default on). Off: no contacts are created or deleted while cycling (small-strain approximation)." },
    HelpEntry { path: "model save", usage: "model save 'name'", text: "Saves everything needed to continue bit-identically (JSON; '.p2sav' is added when the name has no extension). PFC 5: save." },
    HelpEntry { path: "model restore", usage: "model restore 'name'", text: "Restores a saved model. PFC 5: restore." },
    HelpEntry { path: "model list", usage: "model list", text: "Prints a summary of the model." },
    HelpEntry { path: "model title", usage: "model title 'text'", text: "Sets the model title." },
    HelpEntry { path: "model energy", usage: "model energy [mechanical] on|off", text: "Energy tracking: kinetic, body work, boundary work, local damping, and per contact model strain, slip, dashpot." },
    HelpEntry { path: "model history", usage: "model history [name 's'] mechanical time-total|ratio|ratio-average|ratio-maximum|ratio-local|unbalanced-average|unbalanced-maximum|cycles-total|energy <e> ; model history [name 's'] timestep", text: "Records a model quantity every 'history interval' cycles." },
    HelpEntry { path: "ball create", usage: "ball create [id i] [radius r] [position (x,y) | position-x x position-y y] [group 's' [slot 's']]", text: "Creates one ball. Default radius: 1/40 of the smallest domain extent; default position: the origin; an existing id is an error." },
    HelpEntry { path: "ball generate", usage: "ball generate [number n] [radius rlo [rhi] (1.0)] [box xlo xhi [ylo yhi] (domain)] [group 's' [slot 's']] [tries t (20000)] [id i] [gauss [f]]", text: "Places n non-overlapping balls wholly inside the box, radii uniform in [rlo, rhi]. Unlike PFC, if the box cannot hold n balls after 'tries' attempts the command fails and creates nothing." },
    HelpEntry { path: "ball distribute", usage: "ball distribute [porosity p (0.16)] [radius rlo rhi] [box xlo xhi [ylo yhi]] [group 's'] [number-bins n bin i radius rlo rhi volume-fraction f [group 's'] ...] [resolution f (1)]", text: "Places overlapping balls at random until the area fraction 1-p (ignoring overlaps) is reached, with one radius range or a size distribution of bins whose volume fractions sum to 1. Relax afterwards, e.g. model cycle 1000 calm 10." },
    HelpEntry { path: "ball attribute", usage: "ball attribute NAME [add|multiply] value ... [range ...]; NAME: density|damp|radius|spin|velocity (x,y)|velocity-x|velocity-y|position (x,y)|position-x|position-y|displacement (x,y)|force-applied (x,y)|moment-applied|force-contact (x,y)", text: "Sets ball attributes: 'NAME v' sets, 'NAME add v' adds, 'NAME multiply f' multiplies by f (e.g. ball attribute force-contact multiply 0). PFC alias: ball initialize." },
    HelpEntry { path: "ball fix", usage: "ball fix velocity|velocity-x|velocity-y|spin ... [range ...]", text: "Fixes velocity components at their current values." },
    HelpEntry { path: "ball free", usage: "ball free velocity|velocity-x|velocity-y|spin ... [range ...]", text: "Frees fixed components." },
    HelpEntry { path: "ball delete", usage: "ball delete [range ...]", text: "Deletes balls and their contacts." },
    HelpEntry { path: "ball group", usage: "ball group 's' [slot 's'] [range ...]", text: "Puts balls in a group (slot 'Default' unless given)." },
    HelpEntry { path: "ball property", usage: "ball property 'name' value ['name' value ...] [range ...]", text: "Surface properties of any name; contact models inherit the ones they know (kn, ks: series; fric: minimum)." },
    HelpEntry { path: "ball import", usage: "ball import file 'f' [group 's']", text: "Creates balls from a text file of 'x y r' lines ('#' starts a comment)." },
    HelpEntry { path: "ball export", usage: "ball export file 'f'", text: "Writes 'x y r' lines of all balls." },
    HelpEntry { path: "ball list", usage: "ball list [range ...]", text: "Lists balls." },
    HelpEntry { path: "ball history", usage: "ball history [name 's'] position-x|position-y|velocity-x|velocity-y|displacement-x|displacement-y|spin|force-unbalanced-x|force-unbalanced-y|force-contact-x|force-contact-y id i", text: "Records a ball quantity." },
    HelpEntry { path: "wall generate", usage: "wall generate box xlo xhi [ylo yhi] [name 's' (boxWall)] [id i]", text: "Four line walls, ids i..i+3 = bottom, right, top, left, named boxWallBottom1, boxWallRight2, boxWallTop3, boxWallLeft4." },
    HelpEntry { path: "wall create", usage: "wall create vertices x1 y1 x2 y2 ... [id i] [name 's'] [group 's']", text: "A wall of consecutive facets through the vertices." },
    HelpEntry { path: "wall attribute", usage: "wall attribute velocity (x,y)|velocity-x|velocity-y|spin|rotation-center (x,y)|position (x,y)|displacement (x,y) value ... [range ...]", text: "Kinematic state of walls. position moves the wall so its centroid is there." },
    HelpEntry { path: "wall property", usage: "wall property 'name' value ... [range ...]", text: "Surface properties for inheritance (e.g. kn, ks, fric)." },
    HelpEntry { path: "wall delete", usage: "wall delete [range ...]", text: "Deletes walls and their contacts." },
    HelpEntry { path: "wall list", usage: "wall list [range ...]", text: "Lists walls with the contact force on them." },
    HelpEntry { path: "wall history", usage: "wall history [name 's'] force-contact-x|force-contact-y|velocity-x|velocity-y|position-x|position-y|displacement-x|displacement-y id i", text: "Records a wall quantity." },
    HelpEntry { path: "contact cmat", usage: "contact cmat default [type 'ball-ball'|'ball-facet'] model NAME [property p v ...] [method m arg v ...] [inheritance p on|off ...] [proximity d] ; contact cmat add [i] model NAME ... range ... ; contact cmat apply [range ...] ; contact cmat list ; contact cmat remove i|all", text: "The contact model assignment table: the first entry whose range holds a new contact wins, else the default of its type, else null. Setting a property explicitly switches its inheritance off. PFC 5: cmat." },
    HelpEntry { path: "contact model", usage: "contact model NAME [range ...]", text: "Installs a model on existing contacts (state reset; properties from the model defaults with inheritance)." },
    HelpEntry { path: "contact property", usage: "contact property p v ... [range ...]", text: "Sets properties of existing contacts (switches inheritance off for them)." },
    HelpEntry { path: "contact method", usage: "contact method NAME arg v ... [range ...]", text: "Runs a model method on existing contacts, e.g. deformability emod E kratio k." },
    HelpEntry { path: "contact list", usage: "contact list [range ...]", text: "Lists contacts." },
    HelpEntry { path: "contact history", usage: "contact history [name 's'] force-normal|force-shear|force-x|force-y|gap|position-x|position-y|active id i", text: "Records a contact quantity by contact id (0 after the contact is deleted)." },
    HelpEntry { path: "measure create", usage: "measure create [id i] [position (x,y)] [radius r (1)]", text: "A measurement circle: porosity, coordination, stress (eq. 74), strain rate." },
    HelpEntry { path: "measure modify", usage: "measure modify id i [position (x,y)] [radius r]", text: "Moves or resizes a circle." },
    HelpEntry { path: "measure delete", usage: "measure delete [id i]", text: "Deletes one circle or all." },
    HelpEntry { path: "measure list", usage: "measure list", text: "Lists circles and their current values." },
    HelpEntry { path: "measure history", usage: "measure history [name 's'] porosity|coordination|stress-xx|stress-yy|stress-xy|strainrate-xx|strainrate-yy|strainrate-xy|radius|position-x|position-y id i", text: "Records a circle quantity." },
    HelpEntry { path: "history interval", usage: "history interval i (10)", text: "Sampling interval of all histories, in cycles." },
    HelpEntry { path: "history export", usage: "history export name ... [vs name] file 'f.csv' [truncate|append]", text: "Writes histories to CSV with a header (columns: step, time, then each history; with vs, the vs history first and its samples as rows; a history without a sample at a row's step leaves a blank). truncate (default) replaces the file, append adds rows." },
    HelpEntry { path: "history list", usage: "history list", text: "Lists histories." },
    HelpEntry { path: "history delete", usage: "history delete [name ...]", text: "Deletes histories (all when no name is given)." },
    HelpEntry { path: "history purge", usage: "history purge", text: "Clears the samples of all histories." },
    HelpEntry { path: "fish callback", usage: "fish callback add @f point [interval i] | fish callback add @f event contact_activated|slip_change ; fish callback remove @f [point|event e] ; fish callback list", text: "Runs a rhai function at a cycle point (0 timestep, 10 motion, 30 search, 40 forces; servo at 9.0) or on a contact event (the function receives the contact and the event value)." },
    HelpEntry { path: "fish history", usage: "fish history [name 's'] @f", text: "Records the value a rhai function returns." },
    HelpEntry { path: "program call", usage: "program call 'file'", text: "Runs a .rhai script or a plain command file (.p2dat, .dat)." },
    HelpEntry { path: "program echo", usage: "program echo on|off", text: "Echo command lines of scripts as they run." },
    HelpEntry { path: "program list", usage: "program list plugins", text: "Lists loaded plugins." },
    HelpEntry { path: "fish list", usage: "fish list", text: "Lists callbacks and fish histories." },
    HelpEntry { path: "program load", usage: "program load contactmodelmechanical 'path'", text: "Loads a contact-model plugin (a dynamic library exporting rpfc_contact_plugin_v1; contactmodel is accepted). A path loads that file; a base name is searched only in the RPFC_PLUGIN_PATH directories and the executable's directory. The models then work like built-ins; see plugins/README.md." },
    HelpEntry { path: "model configure", usage: "model configure plugins", text: "Accepted for PFC 7 compatibility (PFC needs it before cycling with plugin models); has no effect." },
    HelpEntry { path: "plot model", usage: "plot model file 'f.png'|'f.svg' [size w h (800 800)] [color group|velocity|displacement|rotation|spin|id|uniform|@f (group)] [contacts force|off] [walls on|off (on)] [window xmin xmax ymin ymax] [range ...]", text: "Draws balls as filled discs coloured by a quantity (with a colour bar naming it and its unit), walls as lines and, with 'contacts force', the force network: segments between centres, width proportional to |F|, dark red in compression, blue in tension. Periodic images are drawn across periodic boundaries. PNG or SVG by the file extension." },
    HelpEntry { path: "plot contacts", usage: "plot contacts file 'f.png'|'f.svg' [size w h] [color ...] [walls on|off] [window ...] [range ...]", text: "The force network over grey discs (same as plot model ... contacts force color uniform)." },
    HelpEntry { path: "plot rose", usage: "plot rose file 'f.png'|'f.svg' [quantity normal|force (normal)] [bins n (36)] [size w h (600 600)] [range ...]", text: "Polar histogram of the directions of active contact normals, each contact counted in both directions; bin k is centred on k*360/n degrees. quantity force shows the mean normal force per direction. The command prints the bin values." },
    HelpEntry { path: "plot contour", usage: "plot contour file 'f.png'|'f.svg' quantity displacement-x|displacement-y|displacement|rotation|velocity|velocity-x|velocity-y|spin|strain-xx|strain-yy|strain-xy [grid nx ny (20 20)] [window xmin xmax ymin ymax] [size w h (800 700)]", text: "A binned field: each grid cell shows the mean of the quantity over the balls whose centre lies in it (strain: the symmetric part of the least-squares displacement gradient of those balls, at least 3), empty cells blank, with a colour bar." },
    HelpEntry { path: "plot history", usage: "plot history name ... [vs step|time|name (step)] file 'f.png'|'f.svg' [title 't'] [xlabel 'x'] [ylabel 'y'] [size w h (800 600)]", text: "Line plot of histories against the step, the time or another history (paired by step), e.g. a stress-strain loop." },
    HelpEntry { path: "model export", usage: "model export vtk 'folder' [index (the step)]", text: "Writes balls (points with radius, velocity, displacement, spin, rotation, group), active contacts (segments with force) and walls as VTK PolyData (.vtp) for ParaView, numbered by the step (or the index given), and updates the collection rpfc.pvd so repeated exports animate. Show balls with a Glyph filter scaled by radius." },
    HelpEntry { path: "help", usage: "help [command [sub-command]]", text: "Shows help." },
];

/// Command families and their sub-commands.
pub fn families() -> Vec<(&'static str, Vec<&'static str>)> {
    let mut out: Vec<(&'static str, Vec<&'static str>)> = Vec::new();
    for h in HELP {
        let mut it = h.path.split(' ');
        let fam = it.next().unwrap_or("");
        let sub = it.next();
        match out.iter_mut().find(|(f, _)| *f == fam) {
            Some((_, subs)) => subs.extend(sub),
            None => out.push((fam, sub.into_iter().collect())),
        }
    }
    out
}

/// Keywords appearing in the usage of a command (for completion).
pub fn keywords(path: &str) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for h in HELP.iter().filter(|h| h.path == path) {
        for w in h
            .usage
            .split(|c: char| c.is_whitespace() || c == '|' || c == '[' || c == ']' || c == ';')
        {
            let w = w.trim_matches(|c: char| c == '(' || c == ')' || c == ',');
            if w.len() > 1
                && w.chars()
                    .all(|c| c.is_ascii_lowercase() || c == '-' || c == '_')
                && !v.iter().any(|x| x == w)
            {
                v.push(w.to_string());
            }
        }
    }
    v
}

/// The help text for `words` (a prefix of a command path).
pub fn help_for(words: &[String]) -> Result<String, String> {
    // Abbreviations resolve as in commands (`help ball gen`).
    let mut words: Vec<String> = words.iter().map(|w| w.to_ascii_lowercase()).collect();
    if let Some(f) = words.first().cloned() {
        let fams: Vec<&'static str> = families().into_iter().map(|(f, _)| f).collect();
        if let Ok(full) = super::cursor::match_keyword("help", &f, &fams) {
            words[0] = full.to_string();
            let subs = super::subcommands(full);
            if let Some(s) = words.get(1).cloned() {
                if let Ok(sfull) = super::cursor::match_keyword("help", &s, subs) {
                    words[1] = sfull.to_string();
                }
            }
        }
    }
    let key = words.join(" ");
    if key.is_empty() {
        let mut s = String::from("Command families (type 'help FAMILY' or 'help FAMILY SUB'):\n");
        for (f, subs) in families() {
            s.push_str(&format!("  {f:<8} {}\n", subs.join(", ")));
        }
        s.push_str("Lines whose first word is not a command word are rhai code (DESIGN §3).");
        return Ok(s);
    }
    let exact: Vec<&HelpEntry> = HELP.iter().filter(|h| h.path == key).collect();
    if !exact.is_empty() {
        return Ok(exact
            .iter()
            .map(|h| format!("{}\n  {}", h.usage, h.text))
            .collect::<Vec<_>>()
            .join("\n"));
    }
    let under: Vec<&HelpEntry> = HELP
        .iter()
        .filter(|h| h.path.starts_with(&format!("{key} ")))
        .collect();
    if !under.is_empty() {
        return Ok(under
            .iter()
            .map(|h| format!("{}\n  {}", h.usage, h.text))
            .collect::<Vec<_>>()
            .join("\n"));
    }
    let paths: Vec<&str> = HELP.iter().map(|h| h.path).collect();
    let sugg = super::error::closest(&key, paths.iter().copied());
    Err(match sugg {
        Some(s) => format!("no such command or model (did you mean '{s}'?)"),
        None => "no such command or model (a plugin's model needs its plugin loaded); type 'help' for the list".to_string(),
    })
}

/// `help MODEL`: the model's law and its property table.
pub fn model_help(m: &dyn crate::contact_models::ContactModel) -> String {
    use crate::contact_models::PropKind;
    let mut s = format!("{}\nproperties:\n", m.help());
    for p in m.props() {
        let kind = match p.kind {
            PropKind::Real => "real".to_string(),
            PropKind::Integer => "integer".to_string(),
            PropKind::Boolean => "boolean".to_string(),
            PropKind::Vector => "vector".to_string(),
            PropKind::List(n) => format!("list of up to {n} reals"),
        };
        let mut flags = Vec::new();
        if p.read_only {
            flags.push("read-only".to_string());
        }
        if p.inherit.is_some() {
            flags.push("inheritable".to_string());
        }
        if !p.alias.is_empty() {
            flags.push(format!("also '{}'", p.alias));
        }
        let flags = if flags.is_empty() {
            String::new()
        } else {
            format!(" ({})", flags.join(", "))
        };
        s.push_str(&format!("  {:<12} {kind}{flags}: {}\n", p.name, p.help));
    }
    if !m.methods().is_empty() {
        s.push_str("methods:\n");
        for me in m.methods() {
            s.push_str(&format!(
                "  {} {}: {}\n",
                me.name,
                me.args.join(" "),
                me.help
            ));
        }
    }
    s.trim_end().to_string()
}
