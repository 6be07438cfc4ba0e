//! The one table of commands: every command's path, other spellings, usage,
//! help text and the function that parses and applies it, and the table of
//! other spellings of command words (PFC 5's). Dispatch
//! ([`super::execute`]), `help`, the canonical form of a line and the
//! shell's completion all read these tables, so a command or a spelling is
//! one row here.
//!
//! Adding a command: write `pub fn NAME(host, cur) -> Result<String, CmdError>`
//! in its family module (parse the whole line into values first, then apply
//! them through `World` methods, so a refused command changes nothing), and
//! add its row here; a test checks every row's canonical path. A spelling of
//! an existing command is a row of [`SPELLINGS`]; a spelling whose words
//! must be reordered is a row there leading to a row here whose function
//! rewrites the tokens and runs the target row (`set fish callback` →
//! `fish set` → `fish callback add`; `history id n ...`).

use super::token::Tok;
use super::{
    ball, clump, contact, fish, fracture, geometry, history, measure, model, plot, program, wall,
};
use super::{CmdError, Cursor, Host};

/// What runs a command: the host, and the cursor after the command's path.
pub type Run = fn(&mut dyn Host, &mut Cursor) -> Result<String, CmdError>;

/// One command.
pub struct Spec {
    /// Command path (`ball generate`).
    pub path: &'static str,
    /// Other spellings of the path's last word (`ball initialize`).
    pub aliases: &'static [&'static str],
    /// Usage with keywords and defaults.
    pub usage: &'static str,
    /// What it does.
    pub text: &'static str,
    /// Parses and applies the rest of the line.
    pub run: Run,
}

/// `help` is answered by the dispatcher, which knows the models too.
fn help(_: &mut dyn Host, _: &mut Cursor) -> Result<String, CmdError> {
    Err(CmdError::new("help", "", "answered by the dispatcher"))
}

/// Every command, families in the order `help` lists them.
pub static COMMANDS: &[Spec] = &[
    Spec {
        path: "model new",
        aliases: &[],
        usage: "model new",
        text: "Wipes the model: bodies, contacts, CMAT, histories, callbacks (PFC 5: new).",
        run: model::new,
    },
    Spec {
        path: "model domain",
        aliases: &[],
        usage: "model domain extent xmin xmax [ymin ymax] [condition stop|destroy|reflect|periodic [c_y]] ; pairs may be written extent (xmin,xmax) (ymin,ymax)",
        text: "Sets the domain, which must exist before bodies are created. One condition sets both directions, two set x then y. Default condition: stop. Omitted y bounds repeat the x bounds.",
        run: model::domain,
    },
    Spec {
        path: "model gravity",
        aliases: &[],
        usage: "model gravity gx gy | model gravity g",
        text: "Sets gravity. A single value g means (0, -g). PFC 5: set gravity.",
        run: model::gravity,
    },
    Spec {
        path: "model random",
        aliases: &[],
        usage: "model random seed",
        text: "Seeds the random generator used by ball generate/distribute (default seed 10001).",
        run: model::random,
    },
    Spec {
        path: "model mechanical",
        aliases: &[],
        usage: "model mechanical timestep automatic | fix dt | safety-factor f (0.8) | increment f (1.05) | maximum dt | scale [f (1)] ; model mechanical time-total t",
        text: "Timestep control. automatic: safety*min(sqrt(m/k)) with a kinematic limit (no ball moves more than 0.1 of its radius per step), growth at most 'increment' per cycle. scale: density scaling, inertial masses set so the step is f. PFC 5: set timestep auto|fix|scale.",
        run: model::mechanical,
    },
    Spec {
        path: "model cycle",
        aliases: &[],
        usage: "model cycle n [calm i]",
        text: "Takes n cycles; with calm, zeroes velocities every i cycles. PFC 5: cycle. Ctrl-C stops at the end of the current cycle.",
        run: model::cycle,
    },
    Spec {
        path: "model step",
        aliases: &[],
        usage: "model step n",
        text: "Same as model cycle n.",
        run: model::cycle,
    },
    Spec {
        path: "model solve",
        aliases: &[],
        usage: "model solve [ratio f] [ratio-average f] [ratio-maximum f] [ratio-local f] [unbalanced-average f] [unbalanced-maximum f] [time f] [time-total f] [cycles i] [cycles-total i] [clock minutes] [calm i] [fish-halt @f] [elastic [only]] [and|or]",
        text: "Cycles until a limit is met (any limit, or all with 'and'). Bare 'model solve' means ratio-average 1e-5. ratio = ratio-average. Ratios: mean/max unbalanced force over mean applied force magnitude (contact + body + applied). elastic: first a stage with strengths suppressed (no sliding), then a normal one. PFC 5: solve, solve aratio f.",
        run: model::solve,
    },
    Spec {
        path: "model calm",
        aliases: &[],
        usage: "model calm",
        text: "Zeroes all velocities and spins that are not fixed.",
        run: model::calm,
    },
    Spec {
        path: "model clean",
        aliases: &[],
        usage: "model clean [all]",
        text: "Creates and deletes contacts now, without cycling.",
        run: model::clean,
    },
    Spec {
        path: "model large-strain",
        aliases: &["largestrain"],
        usage: "model large-strain on|off",
        text: "Large strain (default on). Off: no contacts are created or deleted while cycling (small-strain approximation).",
        run: model::large_strain,
    },
    Spec {
        path: "model save",
        aliases: &[],
        usage: "model save 'name'",
        text: "Saves everything needed to continue bit-identically (JSON; '.p2sav' is added when the name has no extension). PFC 5: save.",
        run: model::save,
    },
    Spec {
        path: "model restore",
        aliases: &[],
        usage: "model restore 'name'",
        text: "Restores a saved model. PFC 5: restore.",
        run: model::restore,
    },
    Spec {
        path: "model list",
        aliases: &[],
        usage: "model list",
        text: "Prints a summary of the model.",
        run: model::list,
    },
    Spec {
        path: "model title",
        aliases: &[],
        usage: "model title 'text'",
        text: "Sets the model title.",
        run: model::title,
    },
    Spec {
        path: "model energy",
        aliases: &[],
        usage: "model energy [mechanical] on|off",
        text: "Energy tracking: kinetic, body work, boundary work, local damping, and per contact model strain, slip, dashpot.",
        run: model::energy,
    },
    Spec {
        path: "model profile",
        aliases: &[],
        usage: "model profile on|off|list|export 'file.csv'",
        text: "The cost profile (rpfc, not PFC), like LAMMPS's timing breakdown: while on (from zero), every cycle is timed as a whole and by part: timestep, motion (the law of motion; walls and servos), search (per search run), forces (each contact model's law in thread-seconds, with its contacts; the per-body sums and ratios), each callback function, event callbacks, histories, results files, checkpoints, and what they leave of the cycle (the loop itself). list prints calls, seconds, time per call and per item and the share of the cycle; export writes the same as CSV. off stops timing and keeps the table. Results are the same bits on or off.",
        run: model::profile,
    },
    Spec {
        path: "model budget",
        aliases: &[],
        usage: "model budget on|off|list [range ...]|export 'file.csv'",
        text: "The force and energy budget (rpfc, not PFC): while on (a new window from each on), after every force stage each contact's force is split into its model's named parts (linear, hertz: elastic and dashpot; rrlinear: also rolling (a moment); linearpbond, linearcbond: also bond; hooke: spring and dashpot; burger, gburgers: burger; a plugin: the parts it declares, else total), and per model and part it sums the mean and largest force and moment, the share of the scene's contact force (sum of |part| over sum of |contact force|, over contacts and steps) and the work each part absorbs (trapezoidal, positive when taken from the bodies); for Burgers chains the energy stored in the springs in series and in the Kelvin springs and dissipated in the Kelvin dashpots and the Maxwell dashpot; each model's energy changes; and the scene's terms (body work, wall work, the kinetic energy density scaling's mass changes add, kinetic energy, local damping) with the energy balance's error (work in against kinetic energy, the parts' work and local damping). Energies are tracked while it is on, as with model energy on. list prints the window; list range ... prints the selected contacts' force split now (a snapshot, no work); export writes the window as CSV (model,part,quantity,value). off keeps the window (not saved). Results are the same bits on or off. In rhai: budget.get() (a map), budget.share(part).",
        run: model::budget,
    },
    Spec {
        path: "model advise",
        aliases: &[],
        usage: "model advise",
        text: "Suggestions (rpfc, not PFC) for modelling only what the scene needs, each with what to change and what it saves, every number computed from this model: a few bodies holding the automatic timestep down (how many, their size and mass share, the speed-up without them), a fixed step far from the critical one, collisions resolved in under 10 steps (the restitution a two-disc collision gets at this step, replayed by the scheme, and the step that brings it within 1 %), what each contact model in use says of its parameters at this step (a viscous chain that rings), local damping taking more than a tenth of the moving walls' work (with model energy on or the budget), a callback taking more than a tenth of the cycle (with model profile on), a force part carrying less than a thousandth of its model's force (with model budget on: the part, its share, the registered model without it, the law's cost from the profile). It changes nothing.",
        run: model::advise,
    },
    Spec {
        path: "model history",
        aliases: &[],
        usage: "model history [name 's'] mechanical time-total|ratio|ratio-average|ratio-maximum|ratio-local|unbalanced-average|unbalanced-maximum|cycles-total|energy <e> ; model history [name 's'] timestep ; <e>: energy-kinetic|energy-body|energy-boundary|energy-local-damping|energy-strain|energy-slip|energy-dashpot|energy-rrstrain|energy-rrslip",
        text: "Records a model quantity every 'history interval' cycles. A contact energy sums over the contacts whose model keeps it (0 when there are none, as in PFC); a name no contact model keeps is refused.",
        run: model::history,
    },
    Spec {
        path: "ball create",
        aliases: &[],
        usage: "ball create [id i] [radius r] [position (x,y) | position-x x position-y y] [group 's' [slot 's']]",
        text: "Creates one ball. Default radius: 1/40 of the smallest domain extent; default position: the origin; an existing id is an error.",
        run: ball::create,
    },
    Spec {
        path: "ball generate",
        aliases: &[],
        usage: "ball generate [number n] [radius rlo [rhi] (1.0)] [box xlo xhi [ylo yhi] (domain)] [group 's' [slot 's']] [tries t (20000)] [id i] [gauss [f]] [range ...] [strict]",
        text: "Places n non-overlapping balls wholly inside the box, radii uniform in [rlo, rhi]. As in PFC, if the box cannot hold n balls after 'tries' attempts, the balls placed so far stay and a warning gives the count; with strict the command fails instead and creates nothing.",
        run: ball::generate,
    },
    Spec {
        path: "ball distribute",
        aliases: &[],
        usage: "ball distribute [porosity p (0.16)] [radius rlo rhi] [box xlo xhi [ylo yhi]] [group 's' [slot 's']] [number-bins n bin i radius rlo rhi volume-fraction f [group 's'] ...] [resolution f (1)] [range ...]",
        text: "Places overlapping balls at random until the area fraction 1-p (ignoring overlaps) is reached, with one radius range or a size distribution of bins whose volume fractions sum to 1. With a range, only centres it admits are used and the fraction refers to the part of the box the range covers. Relax afterwards, e.g. model cycle 1000 calm 10.",
        run: ball::distribute,
    },
    Spec {
        path: "ball attribute",
        aliases: &["initialize"],
        usage: "ball attribute NAME [add|multiply] value ... [range ...]; NAME: density|damp|radius|spin|velocity (x,y)|velocity-x|velocity-y|position (x,y)|position-x|position-y|displacement (x,y)|force-applied (x,y)|moment-applied|force-contact (x,y)",
        text: "Sets ball attributes: 'NAME v' sets, 'NAME add v' adds, 'NAME multiply f' multiplies by f (e.g. ball attribute force-contact multiply 0). PFC alias: ball initialize.",
        run: ball::attribute,
    },
    Spec {
        path: "ball fix",
        aliases: &[],
        usage: "ball fix velocity|velocity-x|velocity-y|spin ... [range ...]",
        text: "Fixes velocity components at their current values.",
        run: ball::fix,
    },
    Spec {
        path: "ball free",
        aliases: &[],
        usage: "ball free velocity|velocity-x|velocity-y|spin ... [range ...]",
        text: "Frees fixed components.",
        run: ball::free,
    },
    Spec {
        path: "ball delete",
        aliases: &[],
        usage: "ball delete [range ...]",
        text: "Deletes balls and their contacts.",
        run: ball::delete,
    },
    Spec {
        path: "ball group",
        aliases: &[],
        usage: "ball group 's' [slot 's'] [range ...]",
        text: "Puts balls in a group (slot 'Default' unless given).",
        run: ball::group,
    },
    Spec {
        path: "ball property",
        aliases: &[],
        usage: "ball property 'name' value ['name' value ...] [range ...]",
        text: "Surface properties of any name; contact models inherit the ones they know (kn, ks: series; fric: minimum).",
        run: ball::property,
    },
    Spec {
        path: "ball import",
        aliases: &[],
        usage: "ball import file 'f' [group 's']",
        text: "Creates balls from a text file of 'x y r' lines ('#' starts a comment).",
        run: ball::import,
    },
    Spec {
        path: "ball export",
        aliases: &[],
        usage: "ball export file 'f'",
        text: "Writes 'x y r' lines of all balls.",
        run: ball::export,
    },
    Spec {
        path: "ball list",
        aliases: &[],
        usage: "ball list [range ...]",
        text: "Lists balls.",
        run: ball::list,
    },
    Spec {
        path: "ball history",
        aliases: &[],
        usage: "ball history [name 's'] position-x|position-y|velocity-x|velocity-y|displacement-x|displacement-y|spin|force-unbalanced-x|force-unbalanced-y|force-contact-x|force-contact-y id i",
        text: "Records a ball quantity.",
        run: ball::history,
    },
    Spec {
        path: "wall generate",
        aliases: &[],
        usage: "wall generate [id i] box xlo xhi [ylo yhi] [one-wall] [name 's' (boxWall)] [group 's'] ; wall generate [id i] plane [position x y (0 0)] [dip d (0)] [name 's']",
        text: "box: four line walls, ids i..i+3 = bottom, right, top, left, named boxWallBottom1, boxWallRight2, boxWallTop3, boxWallLeft4 (the name gives the prefix); with one-wall, one wall of the four sides as a closed polyline (counter-clockwise, facing inwards), named vessel<i> unless a name is given. Bounds may be written (xlo,xhi) (ylo,yhi). plane: one straight wall through the position, descending at dip degrees towards +x, across the whole domain, named plane<i> unless a name is given; balls above it rest on it.",
        run: wall::generate,
    },
    Spec {
        path: "wall create",
        aliases: &[],
        usage: "wall create vertices x1 y1 x2 y2 ... | (x1,y1) (x2,y2) ... [id i] [name 's'] [group 's']",
        text: "A wall of consecutive facets through the vertices.",
        run: wall::create,
    },
    Spec {
        path: "wall attribute",
        aliases: &["initialize"],
        usage: "wall attribute velocity (x,y)|velocity-x|velocity-y|spin|rotation-center (x,y)|position (x,y)|displacement (x,y) value ... [range ...]",
        text: "Kinematic state of walls. position moves the wall so its centroid is there.",
        run: wall::attribute,
    },
    Spec {
        path: "wall property",
        aliases: &[],
        usage: "wall property 'name' value ... [range ...]",
        text: "Surface properties for inheritance (e.g. kn, ks, fric).",
        run: wall::property,
    },
    Spec {
        path: "wall servo",
        aliases: &[],
        usage: "wall servo [activate on|off] [force (fx,fy)] [force-x f] [force-y f] [gain-factor a (0.8)] [gain-update i (1)] [velocity-max v] [integral r (0)] [range ...]",
        text: "The built-in servo: while active, the wall's velocity along the target force is set every cycle to G (target + contact force on the wall) along that direction, G = gain-factor / (stiffness of the wall's contacts along it x timestep), recomputed every gain-update cycles, capped by velocity-max; the velocity across the target is left as it is. The target is the force the wall exerts on the bodies (PFC's convention: force-x negative on a right wall compresses). With no contact the wall moves at velocity-max towards the bodies. A FISH function at cycle point 9.0 may change the target every cycle (wall.servo.force.x(wp) = ...). gain is accepted for gain-factor. integral r (rpfc, not PFC) adds a PI term: a bias gathering r times the force error each cycle (at most the target itself) while the wall touches, so a creeping sample does not leave the wall short of its target.",
        run: wall::servo,
    },
    Spec {
        path: "wall import",
        aliases: &[],
        usage: "wall import geometry 's' | from-geometry 's' | filename 'f.dxf' [id i] [name 'n'] [group 'g']",
        text: "Walls from the polylines of a geometry set or a DXF file, one wall per polyline (a closed one joins its ends); several walls are named n_1, n_2, … (name default: the set's). PFC 5 spelling: wall import geometry s.",
        run: wall::import,
    },
    Spec {
        path: "wall group",
        aliases: &[],
        usage: "wall group 'g' [slot s (Default)] [range …]",
        text: "Puts walls in a group, in the default slot or another; ranges (range group 'g' [slot s]) and CMAT entries test it at both ends of a contact.",
        run: wall::group,
    },
    Spec {
        path: "wall delete",
        aliases: &[],
        usage: "wall delete [range ...]",
        text: "Deletes walls and their contacts.",
        run: wall::delete,
    },
    Spec {
        path: "wall list",
        aliases: &[],
        usage: "wall list [range ...]",
        text: "Lists walls with the contact force on them.",
        run: wall::list,
    },
    Spec {
        path: "wall history",
        aliases: &[],
        usage: "wall history [name 's'] force-contact-x|force-contact-y|velocity-x|velocity-y|position-x|position-y|displacement-x|displacement-y id i",
        text: "Records a wall quantity.",
        run: wall::history,
    },
    Spec {
        path: "contact cmat",
        aliases: &[],
        usage: "contact cmat default [type 'ball-ball'|'ball-facet'] [model NAME] [property p v ...] [method m arg v ...] [inheritance p on|off ...] [proximity d] ; contact cmat add [i] model NAME ... range ... ; contact cmat modify i [model NAME] [property ...] [method ...] [range ...] ; contact cmat apply [range ...] ; contact cmat list ; contact cmat remove i|all",
        text: "The contact model assignment table: the first entry whose range holds a new contact wins, else the default of its type, else null. Setting a property explicitly switches its inheritance off. default without model keeps the default's model and changes its settings; type may come anywhere on the line. Property names may be quoted ('bur_knk'). PFC 5: cmat.",
        run: contact::cmat,
    },
    Spec {
        path: "contact model",
        aliases: &[],
        usage: "contact model NAME [range ...]",
        text: "Installs a model on existing contacts (state reset; properties from the model defaults with inheritance).",
        run: contact::model,
    },
    Spec {
        path: "contact property",
        aliases: &[],
        usage: "contact property p v ... [range ...]",
        text: "Sets properties of existing contacts (switches inheritance off for them).",
        run: contact::property,
    },
    Spec {
        path: "contact method",
        aliases: &[],
        usage: "contact method NAME arg v ... [NAME2 arg v ...] [range ...]",
        text: "Runs model methods, in order, on the existing contacts whose model has them, e.g. deformability emod E kratio k, bond gap g1 [g2] (linearpbond, linearcbond: bonds contacts whose gap is at most g1, or in [g1, g2]; default 0), unbond, pb_deformability emod E kratio k, cb_strength tensile s shear s. A method no contact in the range has is an error.",
        run: contact::method,
    },
    Spec {
        path: "contact group",
        aliases: &[],
        usage: "contact group 'name' [slot s] [remove] [range ...]",
        text: "Puts the contacts in the range in a group (FISH contact.groupmap, contact.group); remove takes them out of it. Contacts that end leave their group.",
        run: contact::group,
    },
    Spec {
        path: "contact list",
        aliases: &[],
        usage: "contact list [range ...]",
        text: "Lists contacts.",
        run: contact::list,
    },
    Spec {
        path: "contact history",
        aliases: &[],
        usage: "contact history [name 's'] force-normal|force-shear|force-x|force-y|gap|position-x|position-y|active id i",
        text: "Records a contact quantity by contact id (0 after the contact is deleted).",
        run: contact::history,
    },
    Spec {
        path: "measure create",
        aliases: &[],
        usage: "measure create [id i] [position (x,y)] [radius r (1)]",
        text: "A measurement circle: porosity, coordination, stress (eq. 74), strain rate.",
        run: measure::create,
    },
    Spec {
        path: "measure modify",
        aliases: &[],
        usage: "measure modify id i [position (x,y)] [radius r]",
        text: "Moves or resizes a circle.",
        run: measure::modify,
    },
    Spec {
        path: "measure delete",
        aliases: &[],
        usage: "measure delete [id i]",
        text: "Deletes one circle or all.",
        run: measure::delete,
    },
    Spec {
        path: "measure list",
        aliases: &[],
        usage: "measure list",
        text: "Lists circles and their current values.",
        run: measure::list,
    },
    Spec {
        path: "measure history",
        aliases: &[],
        usage: "measure history [name 's'] porosity|coordination|stress-xx|stress-yy|stress-xy|stress-yx|strainrate-xx|strainrate-yy|strainrate-xy|strainrate-yx|fabric-xx|fabric-yy|fabric-xy|anisotropy|anisotropy-direction|radius|position-x|position-y id i",
        text: "Records a circle quantity.",
        run: measure::history,
    },
    Spec {
        path: "geometry import",
        aliases: &[],
        usage: "geometry import 'f.dxf' [set 's'] [format dxf]",
        text: "Reads the LWPOLYLINE and POLYLINE entities of a DXF file (arcs split into chords of at most 5°, other entities skipped and counted) into geometry set s (default: the file's stem; a set of that name is replaced).",
        run: geometry::import,
    },
    Spec {
        path: "geometry polygon",
        aliases: &[],
        usage: "geometry polygon create by-positions (x,y) (x,y) (x,y) … [set 's' (default)]",
        text: "Adds a closed outline to a geometry set, creating the set.",
        run: geometry::polygon,
    },
    Spec {
        path: "geometry edge",
        aliases: &[],
        usage: "geometry edge create by-positions (x,y) (x,y) … [set 's' (default)]",
        text: "Adds an open polyline to a geometry set, creating the set.",
        run: geometry::edge,
    },
    Spec {
        path: "geometry list",
        aliases: &[],
        usage: "geometry list",
        text: "Lists the geometry sets: polylines, closed ones, vertices, total length, source.",
        run: geometry::list,
    },
    Spec {
        path: "geometry delete",
        aliases: &[],
        usage: "geometry delete [set 's']",
        text: "Deletes one geometry set, or all. Walls and templates made from a set keep their shape.",
        run: geometry::delete,
    },
    Spec {
        path: "clump template",
        aliases: &[],
        usage: "clump template create name 'n' pebbles n r (x,y) … | polygon x y … | polygon-file 'f' | geometry 's' | random [seed s (1)] [elongation e (1.5)] [roughness r (0.1)] [size d (1)] [vertices n (64)] [bubblepack] [distance φ (150)] [ratio ρ (0.25)] | clump template list",
        text: "A clump template: pebbles (radius, centre) in the template's frame, or an outline (a polygon, a file of x y lines, the closed polylines of a geometry set — one template per outline, named n_1, n_2, … when there are several — or a seeded random grain) bubble-packed: the largest inscribed pebbles first, overlapping where the circles meet at ≥ 180° − φ, down to ρ times the largest. Mass, centroid and inertia are those of the pebbles' union (overlaps counted once).",
        run: clump::template,
    },
    Spec {
        path: "clump create",
        aliases: &[],
        usage: "clump create [id i] pebbles n r (x,y) … [position (x,y)] [angle a (deg)] [density d] [group 'g']",
        text: "A clump of these pebbles, where given or with its centroid at position, turned by angle. Pebbles of one clump never touch each other.",
        run: clump::create,
    },
    Spec {
        path: "clump replicate",
        aliases: &[],
        usage: "clump replicate name 't' [id i] [position (x,y) (0,0)] [angle a (deg)] [diameter d] [density d] [group 'g']",
        text: "A clump of template t, centroid at position, turned by angle, scaled to an equivalent-area diameter d.",
        run: clump::replicate,
    },
    Spec {
        path: "clump generate",
        aliases: &[],
        usage: "clump generate number n [diameter [size] lo hi] templates k 't1' w1 … | template 't' [box x1 x2 y1 y2] [azimuth a1 a2 (0 360) | angle a] [density d] [group 'g'] [tries n (20000)]",
        text: "Non-overlapping clumps at random in the box (templates by weight, equivalent-area diameters uniform in lo..hi, rotation uniform in the azimuth range or fixed); places what fits and warns.",
        run: clump::generate,
    },
    Spec {
        path: "clump distribute",
        aliases: &[],
        usage: "clump distribute porosity p [diameter [size] lo hi] templates k 't1' w1 … | template 't' [box x1 x2 y1 y2] [azimuth a1 a2 | angle a] [density d] [group 'g']",
        text: "Overlapping clumps to a porosity of the box (by the clumps' areas, overlaps within a clump counted once), to be resolved by cycling.",
        run: clump::distribute,
    },
    Spec {
        path: "clump attribute",
        aliases: &[],
        usage: "clump attribute density d | damp a | velocity (x,y) | velocity-x f | velocity-y f | spin w | force-applied (x,y) | moment-applied m | displacement (x,y) … [range]",
        text: "Sets clump values (the pebbles follow).",
        run: clump::attribute,
    },
    Spec {
        path: "clump fix",
        aliases: &[],
        usage: "clump fix velocity|velocity-x|velocity-y|spin … [range]",
        text: "Fixes velocity components or the spin of clumps.",
        run: clump::fix,
    },
    Spec {
        path: "clump free",
        aliases: &[],
        usage: "clump free velocity|velocity-x|velocity-y|spin … [range]",
        text: "Frees what clump fix fixed.",
        run: clump::free,
    },
    Spec {
        path: "clump group",
        aliases: &[],
        usage: "clump group 'g' [slot 's'] [range]",
        text: "Puts clumps in a group.",
        run: clump::group,
    },
    Spec {
        path: "clump delete",
        aliases: &[],
        usage: "clump delete [range]",
        text: "Deletes clumps with their pebbles.",
        run: clump::delete,
    },
    Spec {
        path: "clump list",
        aliases: &[],
        usage: "clump list [range]",
        text: "Lists clumps: centroid, pebbles, mass, moment of inertia, rotation from the template.",
        run: clump::list,
    },
    Spec {
        path: "clump history",
        aliases: &[],
        usage: "clump history [name 'n'] position-x|position-y|velocity-x|velocity-y|spin|displacement-x|displacement-y|mass|moi|area|density|damp|orientation|axis|force-contact-x|force-contact-y|moment-contact id i",
        text: "Records a quantity of one clump every history interval (orientation: rotation from the template in degrees; axis: the long axis in [0, 180) degrees).",
        run: clump::history,
    },
    Spec {
        path: "fracture delete",
        aliases: &[],
        usage: "fracture delete",
        text: "Deletes every fracture (crack tracking: FISH fracture.create); the sets stay, empty.",
        run: fracture::delete,
    },
    Spec {
        path: "fracture list",
        aliases: &[],
        usage: "fracture list",
        text: "Lists the fracture sets and how many fractures each holds.",
        run: fracture::list,
    },
    Spec {
        path: "fragment clear",
        aliases: &[],
        usage: "fragment clear",
        text: "Forgets the fragments and the registered contact types.",
        run: fracture::clear,
    },
    Spec {
        path: "fragment register",
        aliases: &[],
        usage: "fragment register ball-ball|ball-facet …",
        text: "Contact types whose bonds (linearpbond, linearcbond) join balls into fragments.",
        run: fracture::register,
    },
    Spec {
        path: "fragment compute",
        aliases: &[],
        usage: "fragment compute",
        text: "Groups the balls into fragments by their intact bonds (FISH fragment.num, ball.fragment).",
        run: fracture::compute,
    },
    Spec {
        path: "history interval",
        aliases: &["nstep"],
        usage: "history interval i (10)",
        text: "Sampling interval of all histories, in cycles.",
        run: history::interval,
    },
    Spec {
        path: "history export",
        aliases: &["write"],
        usage: "history export name ... [vs name] file 'f.csv' [truncate|append]",
        text: "Writes histories to CSV with a header (columns: step, time, then each history; with vs, the vs history first and its samples as rows; a history without a sample at a row's step leaves a blank). truncate (default) replaces the file, append adds rows.",
        run: history::export,
    },
    Spec {
        path: "history id",
        aliases: &[],
        usage: "history id n @f | history id n mechanical age|<quantity> | history id n ball|wall|contact|measure <quantity> id i",
        text: "PFC 5 spelling: a history named 'n' (as fish history name 'n' @f, model history name 'n' mechanical ..., ball history name 'n' ...).",
        run: history::pfc5_id,
    },
    Spec {
        path: "history add",
        aliases: &[],
        usage: "history add [id n] fish @f | history add [id n] mechanical ... | history add [id n] ball ...",
        text: "PFC 5 spelling, as history id n ...",
        run: history::pfc5_add,
    },
    Spec {
        path: "history list",
        aliases: &[],
        usage: "history list",
        text: "Lists histories.",
        run: history::list,
    },
    Spec {
        path: "history delete",
        aliases: &[],
        usage: "history delete [name ...]",
        text: "Deletes histories (all when no name is given).",
        run: history::delete,
    },
    Spec {
        path: "history purge",
        aliases: &[],
        usage: "history purge",
        text: "Clears the samples of all histories.",
        run: history::purge,
    },
    Spec {
        path: "fish callback",
        aliases: &[],
        usage: "fish callback add @f point [interval i] | fish callback add @f event contact_activated|slip_change ; fish callback remove @f [point|event e] ; fish callback list",
        text: "Runs a FISH or rhai function at a cycle point (0 timestep, 10 motion, 30 search, 40 forces; servo at 9.0; PFC 5: -1) or on a contact event. An event function gets the contact, and for events with a value also the value: contact_activated (c), slip_change (c, flag: 0 when slip starts, 1 when it ends), a plugin's own events (c) or (c, value) as the plugin documents; a function with another number of arguments is refused when the event comes.",
        run: fish::callback,
    },
    Spec {
        path: "fish set",
        aliases: &[],
        usage: "set fish callback point @f ; set fish callback point remove @f",
        text: "PFC 5 spelling (set fish callback) of fish callback add @f point and fish callback remove @f point.",
        run: set_fish,
    },
    Spec {
        path: "fish history",
        aliases: &[],
        usage: "fish history [name 's'] @f",
        text: "Records the value a rhai function returns.",
        run: fish::history,
    },
    Spec {
        path: "program call",
        aliases: &[],
        usage: "program call 'file'",
        text: "Runs a .rhai script or a plain command file (.p2dat, .dat).",
        run: program::call,
    },
    Spec {
        path: "program echo",
        aliases: &[],
        usage: "program echo on|off",
        text: "Echo command lines of scripts as they run.",
        run: program::echo,
    },
    Spec {
        path: "program thread",
        aliases: &[],
        usage: "program thread auto|N",
        text: "Accepted for PFC compatibility: rpfc's threads are set with --threads when it starts; results are bit-identical for any thread count, so this changes nothing.",
        run: program::thread,
    },
    Spec {
        path: "program log",
        aliases: &["log-file"],
        usage: "program log on|off ; program log-file 'name'",
        text: "Accepted for PFC compatibility: rpfc writes no log file (redirect its output instead); has no effect.",
        run: program::log,
    },
    Spec {
        path: "program echo-line",
        aliases: &[],
        usage: "program echo-line 'text'",
        text: "Prints the text.",
        run: program::echo_line,
    },
    Spec {
        path: "program return",
        aliases: &[],
        usage: "program return",
        text: "Ends the command file being run (as return); in a .rhai script use rhai's return.",
        run: program::ret,
    },
    Spec {
        path: "fish automatic-create",
        aliases: &[],
        usage: "fish automatic-create on|off",
        text: "Accepted for PFC compatibility: rpfc's FISH always creates a variable with 0 on its first use (on); off is refused.",
        run: fish::automatic_create,
    },
    Spec {
        path: "project save",
        aliases: &["new", "restore"],
        usage: "project save ['name']",
        text: "Accepted for PFC compatibility: rpfc has no project files (the command files are the project); has no effect. model save saves the model.",
        run: program::project,
    },
    Spec {
        path: "program list",
        aliases: &[],
        usage: "program list plugins",
        text: "Lists loaded plugins.",
        run: program::list,
    },
    Spec {
        path: "fish list",
        aliases: &[],
        usage: "fish list",
        text: "Lists the FISH and rhai functions, the globals with their values, the callbacks and the fish histories.",
        run: fish::list,
    },
    Spec {
        path: "program load",
        aliases: &[],
        usage: "program load contactmodelmechanical 'path'",
        text: "Loads a contact-model plugin (a dynamic library exporting rpfc_contact_plugin_v1; contactmodel is accepted). A path loads that file; a base name is searched only in the RPFC_PLUGIN_PATH directories and the executable's directory. The models then work like built-ins; see plugins/README.md.",
        run: program::load,
    },
    Spec {
        path: "model results",
        aliases: &["result"],
        usage: "model results interval mechanical t | interval N | interval off [warn on|off] ; model results prefix 'p' ; model results export 'f' ; model results import 'f' [skip-fish] ; model results map @v ; model results list",
        text: "Records the balls and walls while cycling, every t of model time or every N cycles, one file per record (PREFIX_0001.p2res, default prefix results/result); import brings a record back (contacts are found again), map puts {time: file} in a FISH/rhai variable, export writes one now.",
        run: model::results,
    },
    Spec {
        path: "ball results",
        aliases: &["result"],
        usage: "ball results active on|off [add-attribute name]...",
        text: "Accepted for PFC compatibility: results files hold every ball attribute.",
        run: model::body_results,
    },
    Spec {
        path: "wall results",
        aliases: &["result"],
        usage: "wall results active on|off [add-attribute name]...",
        text: "Accepted for PFC compatibility: results files hold every wall attribute.",
        run: model::body_results,
    },
    Spec {
        path: "model orientation-tracking",
        aliases: &[],
        usage: "model orientation-tracking on|off",
        text: "Accepted for PFC 7 compatibility: rpfc always tracks ball rotations (ball attribute rotation, b.rotation); off changes nothing.",
        run: model::orientation_tracking,
    },
    Spec {
        path: "model configure",
        aliases: &[],
        usage: "model configure plugins",
        text: "Accepted for PFC 7 compatibility (PFC needs it before cycling with plugin models); has no effect.",
        run: model::configure,
    },
    Spec {
        path: "plot model",
        aliases: &[],
        usage: "plot model file 'f.png'|'f.svg' [size w h (800 800)] [color group|velocity|displacement|rotation|spin|id|uniform|@f (group)] [contacts force|off] [walls on|off (on)] [window xmin xmax ymin ymax] [range ...]",
        text: "Draws balls as filled discs coloured by a quantity (with a colour bar naming it and its unit), walls as lines and, with 'contacts force', the force network: segments between centres, width proportional to |F|, dark red in compression, blue in tension. Periodic images are drawn across periodic boundaries. PNG or SVG by the file extension.",
        run: plot::model,
    },
    Spec {
        path: "plot contacts",
        aliases: &[],
        usage: "plot contacts file 'f.png'|'f.svg' [size w h] [color ...] [walls on|off] [window ...] [range ...]",
        text: "The force network over grey discs (same as plot model ... contacts force color uniform).",
        run: plot::contacts,
    },
    Spec {
        path: "plot rose",
        aliases: &[],
        usage: "plot rose file 'f.png'|'f.svg' [quantity normal|force|orientation (normal)] [bins n (36)] [size w h (600 600)] [range ...]",
        text: "Polar histogram of the directions of active contact normals, each contact counted in both directions; bin k is centred on k*360/n degrees. quantity force shows the mean normal force per direction; quantity orientation the long axes of the clumps (a clump range). The command prints the bin values.",
        run: plot::rose,
    },
    Spec {
        path: "plot contour",
        aliases: &[],
        usage: "plot contour file 'f.png'|'f.svg' quantity displacement-x|displacement-y|displacement|rotation|velocity|velocity-x|velocity-y|spin|strain-xx|strain-yy|strain-xy [grid nx ny (20 20)] [window xmin xmax ymin ymax] [size w h (800 700)]",
        text: "A binned field: each grid cell shows the mean of the quantity over the balls whose centre lies in it (strain: the symmetric part of the least-squares displacement gradient of those balls, at least 3), empty cells blank, with a colour bar.",
        run: plot::contour,
    },
    Spec {
        path: "plot history",
        aliases: &[],
        usage: "plot history name ... [vs step|time|name (step)] file 'f.png'|'f.svg' [title 't'] [xlabel 'x'] [ylabel 'y'] [size w h (800 600)]",
        text: "Line plot of histories against the step, the time or another history (paired by step), e.g. a stress-strain loop.",
        run: plot::history,
    },
    Spec {
        path: "plot table",
        aliases: &[],
        usage: "plot table 't' ['t2' ...] file 'f.png'|'f.svg' [title 's'] [xlabel 's'] [ylabel 's'] [size w h]",
        text: "Draws FISH tables (table.x/table.y, history export ... table t) as curves of their points.",
        run: plot::table,
    },
    Spec {
        path: "plot create",
        aliases: &["add", "clear", "current", "set", "show", "item", "delete", "view", "legend"],
        usage: "plot create|add|clear|current|set|show|item|delete|view|legend ...",
        text: "Accepted so PFC scripts run: these build PFC's plot windows; rpfc has none, so it draws nothing and says so (draw files with plot model, plot contacts, plot history, plot table).",
        run: plot::capture,
    },
    Spec {
        path: "plot bitmap",
        aliases: &[],
        usage: "plot bitmap ...",
        text: "Accepted so PFC scripts run: PFC saves a plot window as a picture; rpfc has no plot windows, so it draws nothing and says so (use plot model file 'f.png').",
        run: plot::capture,
    },
    Spec {
        path: "plot movie",
        aliases: &[],
        usage: "plot movie ...",
        text: "Accepted so PFC scripts run, with no effect (as plot bitmap); for animations use model export vtk at intervals.",
        run: plot::capture,
    },
    Spec {
        path: "model export",
        aliases: &[],
        usage: "model export vtk 'folder' [index (the step)]",
        text: "Writes balls (points with radius, velocity, displacement, spin, rotation, group), active contacts (segments with force) and walls as VTK PolyData (.vtp) for ParaView, numbered by the step (or the index given), and updates the collection rpfc.pvd so repeated exports animate. Show balls with a Glyph filter scaled by radius.",
        run: model::export,
    },
    Spec {
        path: "help",
        aliases: &[],
        usage: "help [command [sub-command]]",
        text: "Shows help.",
        run: help,
    },
];

/// `set fish callback p [remove] @f` (PFC 5), which [`SPELLINGS`] turns
/// into `fish set callback ...`: runs `fish callback add|remove @f p`.
fn set_fish(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    cur.expect_keyword(&["callback"])?;
    let point = match cur.peek() {
        Some(t @ Tok::Num(..)) => t.clone(),
        _ => return Err(cur.err("a cycle point (e.g. -1.0 or 9.0) before the function")),
    };
    cur.pos += 1;
    let action = if cur.try_keyword(&["remove"]).is_some() {
        "remove"
    } else {
        "add"
    };
    let f = cur.func("callback function")?;
    cur.finish()?;
    let toks = [Tok::Word(action.to_string()), Tok::At(f), point];
    let row = find("fish", "callback")
        .ok_or_else(|| CmdError::new("set fish callback", "callback", "fish callback"))?;
    (row.run)(host, &mut Cursor::new("fish callback", &toks))
}

/// Other spellings of command words (PFC 5 and older): a line whose first
/// words are `from` is read as if they were `to`. The first match wins, so
/// longer phrases come first. PFC 5's own command words abbreviate as its
/// keywords do: every unique prefix of two letters or more among the top-level
/// words is a row (a unit test checks the list is complete), except those
/// that are rhai keywords (`do`).
pub static SPELLINGS: &[(&str, &str)] = &[
    ("set timestep", "model mechanical timestep"),
    ("set echo", "program echo"),
    ("set fish", "fish set"),
    ("set", "model"),
    ("call", "program call"),
    ("new", "model new"),
    ("cycle", "model cycle"),
    ("step", "model step"),
    ("solve", "model solve"),
    ("domain", "model domain"),
    ("save", "model save"),
    ("restore", "model restore"),
    ("calm", "model calm"),
    ("title", "model title"),
    ("cmat", "contact cmat"),
    // Abbreviations of PFC 5 words (exact words above win).
    ("cy", "model cycle"),
    ("cyc", "model cycle"),
    ("cycl", "model cycle"),
    ("st", "model step"),
    ("ste", "model step"),
    ("so", "model solve"),
    ("sol", "model solve"),
    ("solv", "model solve"),
    ("sa", "model save"),
    ("sav", "model save"),
    ("re", "model restore"),
    ("res", "model restore"),
    ("rest", "model restore"),
    ("resto", "model restore"),
    ("restor", "model restore"),
    ("ti", "model title"),
    ("tit", "model title"),
    ("titl", "model title"),
    ("ne", "model new"),
    ("dom", "model domain"),
    ("doma", "model domain"),
    ("domai", "model domain"),
    ("cm", "contact cmat"),
    ("cma", "contact cmat"),
];

/// The family words, in the order `help` lists them.
pub fn families() -> &'static [&'static str] {
    static F: std::sync::OnceLock<Vec<&'static str>> = std::sync::OnceLock::new();
    F.get_or_init(|| {
        let mut v: Vec<&'static str> = Vec::new();
        for s in COMMANDS {
            let f = s.path.split(' ').next().unwrap_or("");
            if !v.contains(&f) {
                v.push(f);
            }
        }
        v
    })
}

/// The sub-command words of a family, aliases included (empty for a
/// family without sub-commands).
pub fn subcommands(family: &str) -> &'static [&'static str] {
    static S: std::sync::OnceLock<Vec<(&'static str, Vec<&'static str>)>> =
        std::sync::OnceLock::new();
    let all = S.get_or_init(|| {
        let mut out: Vec<(&'static str, Vec<&'static str>)> = Vec::new();
        for s in COMMANDS {
            let Some((f, sub)) = s.path.split_once(' ') else {
                continue;
            };
            let i = match out.iter().position(|(x, _)| *x == f) {
                Some(i) => i,
                None => {
                    out.push((f, Vec::new()));
                    out.len() - 1
                }
            };
            out[i].1.push(sub);
            out[i].1.extend(s.aliases);
        }
        out
    });
    all.iter()
        .find(|(f, _)| *f == family)
        .map_or(&[], |(_, v)| v.as_slice())
}

/// The row of `family sub` (`sub` canonical or an alias).
pub fn find(family: &str, sub: &str) -> Option<&'static Spec> {
    COMMANDS.iter().find(|s| {
        s.path
            .split_once(' ')
            .is_some_and(|(f, w)| f == family && (w == sub || s.aliases.contains(&sub)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Paths are unique; a family's sub-command words and aliases are
    /// unique; every spelling leads to a family (and a command, when it
    /// names one).
    #[test]
    fn the_table_is_consistent() {
        let mut paths: Vec<&str> = COMMANDS.iter().map(|s| s.path).collect();
        paths.sort_unstable();
        assert!(paths.windows(2).all(|w| w[0] != w[1]), "duplicate path");
        for f in families() {
            let mut subs = subcommands(f).to_vec();
            subs.sort_unstable();
            assert!(subs.windows(2).all(|w| w[0] != w[1]), "{f}: duplicate word");
        }
        for (from, to) in SPELLINGS {
            let mut w = to.split(' ');
            let fam = w.next().unwrap_or("");
            assert!(families().contains(&fam), "{from} -> {to}");
            if let Some(sub) = w.next() {
                assert!(find(fam, sub).is_some(), "{from} -> {to}");
            }
        }
    }

    /// The abbreviation rows are exactly the unique prefixes (two letters or
    /// more, not rhai keywords, not prefixes of a family) of the PFC 5
    /// words that are commands by themselves.
    #[test]
    fn pfc5_abbreviations_are_complete() {
        let words: Vec<&str> = SPELLINGS
            .iter()
            .map(|(f, _)| *f)
            .filter(|f| !f.contains(' '))
            .collect();
        let full: Vec<&str> = words
            .iter()
            .copied()
            .filter(|w| !words.iter().any(|o| o != w && o.starts_with(*w)))
            .filter(|w| *w != "set")
            .collect();
        let mut top: Vec<&str> = families().to_vec();
        top.extend(
            words
                .iter()
                .copied()
                .filter(|w| full.contains(w) || *w == "set"),
        );
        let mut want: Vec<(String, String)> = Vec::new();
        for w in &full {
            let to = SPELLINGS.iter().find(|(f, _)| f == w).unwrap().1;
            for n in 2..w.len() {
                let p = &w[..n];
                let hits = top.iter().filter(|t| t.starts_with(p)).count();
                if hits == 1 && !["do", "in", "fn", "if", "as"].contains(&p) {
                    want.push((p.to_string(), to.to_string()));
                }
            }
        }
        let mut have: Vec<(String, String)> = SPELLINGS
            .iter()
            .filter(|(f, _)| !f.contains(' ') && !full.contains(f) && *f != "set")
            .map(|(f, t)| (f.to_string(), t.to_string()))
            .collect();
        want.sort();
        have.sort();
        assert_eq!(have, want);
    }
}
