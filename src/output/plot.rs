//! Pictures of the model (PNG or SVG by file extension) drawn with plotters,
//! using an embedded DejaVu Sans font (no system libraries).
//!
//! `plot model` draws balls as filled discs (coloured by a quantity, with a
//! colour bar naming it and its unit), walls as lines and, on request, the
//! force network (segments between the centres, width ∝ |F| with a legend,
//! dark red for compression, blue for tension, over discs drawn light).
//! It frames the balls ([`frame_of`]) unless given a window. Periodic
//! images of discs that cross a periodic boundary are drawn on the other
//! side. History and `plot.xy` plots label their ticks with [`tick_label`]. A colouring or a contour
//! by another ball quantity is its name in [`COLOR_QUANTITIES`] or
//! [`CONTOUR_QUANTITIES`]: values and units come from the quantity table
//! ([`crate::model::quantity::BALL`]).

use crate::math::Vec2;
use crate::model::contact::{Contact, ContactKind};
use crate::model::domain::Domain;
use crate::model::quantity;
use crate::model::range::Range;
use crate::model::World;
use plotters::prelude::*;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The embedded font is valid; a failure would only lose the labels.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Draws with the PNG or SVG backend chosen by the file's extension
/// (checked by [`format_of`] first) and removes a partly written file on
/// error.
macro_rules! render {
    ($file:expr, $size:expr, |$root:ident| $body:expr) => {{
        register_font();
        let res = if format_of($file)? == "png" {
            let $root = BitMapBackend::new($file, $size).into_drawing_area();
            $body
        } else {
            let $root = SVGBackend::new($file, $size).into_drawing_area();
            $body
        };
        if res.is_err() {
            let _ = std::fs::remove_file($file);
        }
        res
    }};
}

/// The ball quantities a picture colours by (their values and units from
/// [`quantity::BALL`]; a vector means its magnitude).
pub const COLOR_QUANTITIES: &[&str] = &["velocity", "displacement", "rotation", "spin", "id"];

/// What colours the balls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorBy {
    /// One colour.
    Uniform,
    /// By group (categorical).
    Group,
    /// By a ball quantity of [`COLOR_QUANTITIES`] (its name).
    Quantity(&'static str),
}

impl ColorBy {
    /// Keyword names.
    pub fn names() -> Vec<&'static str> {
        let mut v = vec!["group"];
        v.extend(COLOR_QUANTITIES);
        v.push("uniform");
        v
    }
    /// From a keyword.
    pub fn parse(s: &str) -> Option<ColorBy> {
        Some(match s {
            "group" => ColorBy::Group,
            "uniform" => ColorBy::Uniform,
            q => ColorBy::Quantity(COLOR_QUANTITIES.iter().find(|c| **c == q)?),
        })
    }
    /// Value of ball `i` and the label of the quantity with its unit.
    pub fn value(self, w: &World, i: usize) -> (f64, String) {
        match self {
            ColorBy::Uniform | ColorBy::Group => (0.0, String::new()),
            ColorBy::Quantity(q) => ball_value(w, q, i),
        }
    }
}

/// Ball quantity `q` of ball `i` (a vector's magnitude) and its label.
fn ball_value(w: &World, q: &str, i: usize) -> (f64, String) {
    match quantity::BALL.find(q) {
        Some((row, part)) => ((row.get)(w, i).part(part), row.label(part)),
        None => (f64::NAN, q.to_string()),
    }
}

/// Options of `plot model`.
#[derive(Clone, Debug)]
pub struct ModelPlot {
    /// Output file (.png or .svg).
    pub file: String,
    /// Image size in pixels.
    pub size: (u32, u32),
    /// Ball colouring.
    pub color: ColorBy,
    /// Values per ball (storage order) from a rhai function (`color @f`),
    /// used instead of `color` when given, with this label.
    pub values: Option<(Vec<f64>, String)>,
    /// Draw the force network.
    pub contacts: bool,
    /// Draw walls.
    pub walls: bool,
    /// Balls to draw.
    pub range: Range,
    /// Part of the model to show (lower, upper corner); default: the
    /// balls' box, [`frame_of`].
    pub window: Option<(Vec2, Vec2)>,
}

/// Image format by file extension.
pub fn format_of(file: &str) -> Result<&'static str, String> {
    match std::path::Path::new(file)
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
    {
        Some(e) if e == "png" => Ok("png"),
        Some(e) if e == "svg" => Ok("svg"),
        _ => Err(format!(
            "'{file}': unknown picture format; use a .png or .svg file name"
        )),
    }
}

/// A colour from a value in [0, 1] (a viridis-like ramp).
pub fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * 4.0;
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Draws the model to the file in the options.
pub fn plot_model(w: &World, o: &ModelPlot) -> Result<(), String> {
    format_of(&o.file)?;
    let (wpx, hpx) = o.size;
    if wpx < 16 || hpx < 16 || wpx > 20000 || hpx > 20000 {
        return Err(format!(
            "image size {wpx}x{hpx} must be between 16 and 20000 pixels"
        ));
    }
    if w.balls().is_empty() && w.walls().is_empty() {
        return Err("nothing to plot: the model has no balls and no walls".into());
    }
    check_folder(&o.file)?;
    let res = render!(&o.file, (wpx, hpx), |root| draw(w, o, &root));
    res
}

/// Errors unless the folder of `file` exists (nothing is created).
fn check_folder(file: &str) -> Result<(), String> {
    match std::path::Path::new(file).parent() {
        Some(parent) if !parent.as_os_str().is_empty() && !parent.is_dir() => Err(format!(
            "'{file}': the folder {} does not exist",
            parent.display()
        )),
        _ => Ok(()),
    }
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// The model picture: discs, then walls, then the force network on top,
/// and the column beside them with the colour bar and the force legend.
/// With the force network the discs are drawn light, so the chains stand
/// out.
fn draw<DB: DrawingBackend>(
    w: &World,
    o: &ModelPlot,
    root: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let bar = o.values.is_some() || !matches!(o.color, ColorBy::Uniform | ColorBy::Group);
    let fmax = if o.contacts { max_force(w) } else { 0.0 };
    let legend = fmax > 0.0;
    let layout = Layout::new(root.dim_in_pixel(), bar || legend);
    // Pebbles are drawn as discs where the range's geometry takes them.
    let sel: Vec<usize> = (0..w.balls().len())
        .filter(|&i| {
            o.range.matches_ball(w, i)
                || (w.is_pebble(i)
                    && o.range.matches_point(
                        w.balls().pos[i],
                        w.balls().radius[i],
                        w.domain(),
                        w.geometry(),
                    ))
        })
        .collect();
    let (lo, hi) = match o.window {
        Some(win) => win,
        None => frame_of(w, o.walls, &sel)?,
    };
    let view = View::new(lo, hi, layout.plot_w, layout.hpx as f64)?;
    let mut colours = disc_colours(w, o, &sel);
    if o.contacts {
        for c in &mut colours.of {
            *c = lighten(*c, 0.7);
        }
    }
    let outline = if o.contacts {
        RGBColor(150, 150, 150)
    } else {
        RGBColor(60, 60, 60)
    };
    draw_discs(root, w, &sel, &colours.of, outline, &view)?;
    if o.walls {
        draw_walls(root, w, &view, (layout.plot_w, layout.hpx as f64))?;
    }
    let wmax = force_width_max(w, &view);
    if legend {
        draw_force_network(root, w, &view, fmax, wmax)?;
    }
    if layout.bar_w > 0 {
        // Whatever reached into the column (walls, discs of a window) is cut off.
        root.draw(&Rectangle::new(
            [
                (layout.plot_w as i32, 0),
                (
                    layout.plot_w as i32 + layout.bar_w as i32,
                    layout.hpx as i32,
                ),
            ],
            WHITE.filled(),
        ))
        .map_err(err)?;
    }
    // The column: the colour bar on top, the force legend below it.
    let bar_rows = if legend { (0.12, 0.5) } else { (0.15, 0.85) };
    if bar && !sel.is_empty() {
        let label = match &o.values {
            Some((_, l)) => l.clone(),
            None => o.color.value(w, sel[0]).1,
        };
        colour_bar(
            root,
            &layout,
            (colours.vmin, colours.vmax),
            &label,
            bar_rows,
        )?;
    }
    if legend {
        let top = if bar { 0.62 } else { 0.15 };
        force_legend(root, &layout, fmax, wmax, top)?;
    }
    root.present()
        .map_err(|e| format!("cannot write the picture: {e:?}"))?;
    Ok(())
}

/// Colour `c` mixed with white by `t` (0: `c`, 1: white).
fn lighten(c: RGBColor, t: f64) -> RGBColor {
    let m = |x: u8| (x as f64 + (255.0 - x as f64) * t).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// How a picture is shared between the plot and, on its right, the column
/// of the colour bar (none wide when there is no bar).
struct Layout {
    /// Width of the plot area in pixels.
    plot_w: f64,
    /// Width of the colour-bar column in pixels.
    bar_w: u32,
    /// Height of the picture in pixels.
    hpx: u32,
}

impl Layout {
    /// The layout of a `wpx` × `hpx` picture, with room for a bar if `bar`.
    fn new((wpx, hpx): (u32, u32), bar: bool) -> Layout {
        let bar_w = if bar { (wpx / 6).max(60) } else { 0 };
        Layout {
            plot_w: wpx.saturating_sub(bar_w) as f64,
            bar_w,
            hpx,
        }
    }
}

/// Maps world points to pixels with equal scales in x and y, the window
/// centred in the plot area (y up).
struct View {
    /// Lower corner of the world window.
    lo: Vec2,
    /// Pixels per metre.
    scale: f64,
    /// Left margin in pixels.
    ox: f64,
    /// Bottom margin in pixels.
    oy: f64,
    /// Height of the plot area in pixels.
    plot_h: f64,
}

impl View {
    /// The view of the world window [lo, hi] in a plot area of the given
    /// size; an empty window cannot be scaled.
    fn new(lo: Vec2, hi: Vec2, plot_w: f64, plot_h: f64) -> Result<View, String> {
        let span = hi - lo;
        if !(span.x > 0.0 && span.y > 0.0) {
            return Err("the plot window has zero size".into());
        }
        let scale = (plot_w / span.x).min(plot_h / span.y);
        Ok(View {
            lo,
            scale,
            ox: (plot_w - span.x * scale) / 2.0,
            oy: (plot_h - span.y * scale) / 2.0,
            plot_h,
        })
    }

    /// The pixel of world point `p`.
    fn px(&self, p: Vec2) -> (i32, i32) {
        let (x, y) = self.pxf(p);
        (x.round() as i32, y.round() as i32)
    }

    /// The pixel position of world point `p`, unrounded.
    fn pxf(&self, p: Vec2) -> (f64, f64) {
        (
            self.ox + (p.x - self.lo.x) * self.scale,
            self.plot_h - self.oy - (p.y - self.lo.y) * self.scale,
        )
    }
}

/// The part of the model a picture shows when no `window` is given: the
/// bounding box of the selected balls (the pile, not the mostly empty box
/// around it) with a margin of 4 % of its larger side; walls reaching past
/// it are cut at the picture's edge. Without balls, the walls' box (when
/// they are drawn).
pub fn frame_of(w: &World, walls: bool, sel: &[usize]) -> Result<(Vec2, Vec2), String> {
    let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for &i in sel {
        let (p, r) = (w.balls().pos[i], w.balls().radius[i]);
        lo = Vec2::new(lo.x.min(p.x - r), lo.y.min(p.y - r));
        hi = Vec2::new(hi.x.max(p.x + r), hi.y.max(p.y + r));
    }
    if sel.is_empty() && walls {
        for wl in w.walls() {
            let (a, b) = wl.bbox();
            lo = Vec2::new(lo.x.min(a.x), lo.y.min(a.y));
            hi = Vec2::new(hi.x.max(b.x), hi.y.max(b.y));
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        return Err("nothing to plot in the selected range".into());
    }
    let pad = 0.04 * (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
    Ok((lo - Vec2::new(pad, pad), hi + Vec2::new(pad, pad)))
}

/// The colour of each selected disc, with the value range the colour bar
/// must show for them to be read.
struct DiscColours {
    /// One colour per selected ball, in selection order.
    of: Vec<RGBColor>,
    /// Smallest value coloured.
    vmin: f64,
    /// Largest value coloured.
    vmax: f64,
}

/// Colours the selected balls: script values or a quantity on the ramp
/// over their own range, groups from the palette, or one grey.
fn disc_colours(w: &World, o: &ModelPlot, sel: &[usize]) -> DiscColours {
    let vals: Vec<f64> = match &o.values {
        Some((v, _)) => sel
            .iter()
            .map(|&i| v.get(i).copied().unwrap_or(f64::NAN))
            .collect(),
        None => sel.iter().map(|&i| o.color.value(w, i).0).collect(),
    };
    let (vmin, vmax) = vals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let on_ramp = |v: f64| {
        let t = if vmax > vmin {
            (v - vmin) / (vmax - vmin)
        } else {
            0.5
        };
        ramp(t)
    };
    let groups = group_names(w, sel);
    let of = sel
        .iter()
        .zip(&vals)
        .map(|(&i, &v)| {
            if o.values.is_some() {
                return on_ramp(v);
            }
            match o.color {
                ColorBy::Uniform => RGBColor(170, 170, 170),
                ColorBy::Group => {
                    let g = w.balls().group_name(i);
                    PALETTE[groups.iter().position(|x| x == g).unwrap_or(0) % PALETTE.len()]
                }
                _ => on_ramp(v),
            }
        })
        .collect();
    DiscColours { of, vmin, vmax }
}

/// The sorted, distinct group names of the selected balls, so a group's
/// palette colour does not depend on storage order.
fn group_names(w: &World, sel: &[usize]) -> Vec<String> {
    let mut g: Vec<String> = sel
        .iter()
        .map(|&i| w.balls().group_name(i).to_string())
        .collect();
    g.sort();
    g.dedup();
    g
}

/// Draws the selected balls as filled discs (outlined when big enough to
/// show it), with their periodic images.
fn draw_discs<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    w: &World,
    sel: &[usize],
    colours: &[RGBColor],
    outline: RGBColor,
    view: &View,
) -> Result<(), String> {
    let dom = w.domain();
    for (&i, &c) in sel.iter().zip(colours) {
        let (p, r) = (w.balls().pos[i], w.balls().radius[i]);
        let rp = ((r * view.scale).round() as i32).max(1) as u32;
        for s in periodic_shifts(dom, p, r) {
            let q = view.px(p + s);
            root.draw(&plotters::element::Circle::new(q, rp, c.filled()))
                .map_err(err)?;
            if rp >= 4 {
                root.draw(&plotters::element::Circle::new(
                    q,
                    rp,
                    outline.stroke_width(1),
                ))
                .map_err(err)?;
            }
        }
    }
    Ok(())
}

/// The shifts at which a disc at `p` of radius `r` is drawn: itself, and
/// its images one period over where it crosses a periodic boundary.
fn periodic_shifts(dom: Option<&Domain>, p: Vec2, r: f64) -> Vec<Vec2> {
    let Some(d) = dom else {
        return vec![Vec2::ZERO];
    };
    let l = d.size();
    let sx: &[f64] = if d.periodic(0) && p.x - r < d.lo.x {
        &[0.0, 1.0]
    } else if d.periodic(0) && p.x + r > d.hi.x {
        &[0.0, -1.0]
    } else {
        &[0.0]
    };
    let sy: &[f64] = if d.periodic(1) && p.y - r < d.lo.y {
        &[0.0, 1.0]
    } else if d.periodic(1) && p.y + r > d.hi.y {
        &[0.0, -1.0]
    } else {
        &[0.0]
    };
    sx.iter()
        .flat_map(|&a| sy.iter().map(move |&b| Vec2::new(a * l.x, b * l.y)))
        .collect()
}

/// Draws every wall as a black polyline through its vertices, and the
/// geometry sets' polylines as thin blue ones, each
/// segment clipped to the plot area (a raster backend would pile a segment
/// far outside onto the picture's edge).
fn draw_walls<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    w: &World,
    view: &View,
    area: (f64, f64),
) -> Result<(), String> {
    let walls = w
        .walls()
        .iter()
        .flat_map(|wl| wl.vertices.windows(2).map(|s| (s[0], s[1])));
    // Geometry sets (imported outlines) are thin blue lines under nothing.
    let geometry = w.geometry().sets.iter().flat_map(|g| g.edges());
    let wall_style = BLACK.stroke_width(2);
    let geometry_style = RGBColor(60, 100, 200).stroke_width(1);
    let styled = walls
        .map(|s| (s, wall_style))
        .chain(geometry.map(|s| (s, geometry_style)));
    for ((p, q), style) in styled {
        let Some((a, b)) = clip_segment(view.pxf(p), view.pxf(q), area) else {
            continue;
        };
        let r = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
        root.draw(&PathElement::new(vec![r(a), r(b)], style))
            .map_err(err)?;
    }
    Ok(())
}

/// The part of the segment a–b inside [0, w] × [0, h] (Liang–Barsky), if any.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (w, h): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0), (dx, w - a.0), (-dy, a.1), (dy, h - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// The largest contact force magnitude of the active contacts (0 if none).
fn max_force(w: &World) -> f64 {
    w.contacts()
        .list
        .iter()
        .filter(|c| c.active)
        .map(|c| c.force().length())
        .fold(0.0, f64::max)
}

/// The width in pixels of the largest force's segment: half the largest
/// radius, 1 to 12 pixels.
fn force_width_max(w: &World, view: &View) -> f64 {
    (0.5 * view.scale * w.balls().radius.iter().cloned().fold(0.0, f64::max)).clamp(1.0, 12.0)
}

/// The width of the segment of a force `f`: ∝ |F|, at least one pixel.
fn force_width(f: f64, fmax: f64, wmax: f64) -> u32 {
    ((f / fmax) * wmax).round().max(1.0) as u32
}

/// Draws the force network: a segment per active contact carrying force,
/// its width [`force_width`], dark red in compression and blue in tension.
fn draw_force_network<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    w: &World,
    view: &View,
    fmax: f64,
    wmax: f64,
) -> Result<(), String> {
    for c in w.contacts().list.iter().filter(|c| c.active) {
        let f = c.force().length();
        if f <= 0.0 {
            continue;
        }
        let (p1, p2) = contact_segment(w, c);
        let col = if c.fn_ >= 0.0 { COMPRESSION } else { TENSION };
        root.draw(&PathElement::new(
            vec![view.px(p1), view.px(p2)],
            col.stroke_width(force_width(f, fmax, wmax)),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// Colour of a force segment in compression.
const COMPRESSION: RGBColor = RGBColor(150, 0, 0);
/// Colour of a force segment in tension.
const TENSION: RGBColor = RGBColor(0, 60, 200);

/// The force legend in the column right of the plot, from `top` (a
/// fraction of the height) down: `|F| [N]` and a sample segment for the
/// largest force, a half and a quarter of it, each with its value.
fn force_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    layout: &Layout,
    fmax: f64,
    wmax: f64,
    top: f64,
) -> Result<(), String> {
    let &Layout { plot_w, bar_w, hpx } = layout;
    let fs = ((hpx as f64) / 40.0).clamp(9.0, 28.0) as u32;
    let style = ("sans-serif", fs).into_font().color(&BLACK);
    let x0 = plot_w as i32 + (bar_w as i32) / 10;
    let x1 = x0 + (bar_w as i32) * 3 / 10;
    let mut y = (hpx as f64 * top) as i32;
    root.draw(&Text::new("|F| [N]", (x0, y), style.clone()))
        .map_err(err)?;
    let step = (fs as i32 + 6).max(wmax as i32 + 6);
    y += fs as i32 + step / 2 + 4;
    for frac in [1.0, 0.5, 0.25] {
        let f = fmax * frac;
        root.draw(&PathElement::new(
            vec![(x0, y), (x1, y)],
            COMPRESSION.stroke_width(force_width(f, fmax, wmax)),
        ))
        .map_err(err)?;
        root.draw(&Text::new(
            tick_label(f, (0.0, f)),
            (x1 + 4, y - fs as i32 / 2),
            style.clone(),
        ))
        .map_err(err)?;
        y += step;
    }
    Ok(())
}

/// The ends of a contact's force segment: from the first ball's centre to
/// the other ball's centre (along the normal, so periodic contacts stay
/// short) or to the contact point on a wall.
fn contact_segment(w: &World, c: &Contact) -> (Vec2, Vec2) {
    let p1 = w.balls().pos[c.e1 as usize];
    let p2 = match c.kind {
        ContactKind::BallBall => {
            p1 + c.normal
                * (w.balls().radius[c.e1 as usize] + w.balls().radius[c.e2 as usize] + c.gap)
        }
        ContactKind::BallFacet => w.contact_point(c),
    };
    (p1, p2)
}

/// What a rose diagram counts per direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoseQuantity {
    /// Number of contact normals.
    Normal,
    /// Mean normal force of the contacts in the bin.
    Force,
    /// Long axes of the clumps (each in both of its directions).
    Orientation,
}

/// Rose-diagram bins of the active contacts in `range` (contacts matching it):
/// bin k is centred on the direction k·360°/n (so [(k − ½)Δ, (k + ½)Δ)), and
/// each contact counts in both directions of its normal (θ and θ + 180°).
/// Returns per bin the count, or the mean normal force.
pub fn rose_bins(w: &World, n: usize, q: RoseQuantity, range: &Range) -> Vec<f64> {
    let mut count = vec![0.0; n];
    let mut force = vec![0.0; n];
    let d = std::f64::consts::TAU / n as f64;
    if q == RoseQuantity::Orientation {
        let cl = w.clumps();
        for k in 0..cl.len() {
            if !range.matches_clump(w, k) {
                continue;
            }
            let th = cl.axis(k);
            for t in [th, th + std::f64::consts::PI] {
                let b = ((t / d + 0.5).floor() as i64).rem_euclid(n as i64) as usize;
                count[b] += 1.0;
            }
        }
        return count;
    }
    for (ci, c) in w.contacts().list.iter().enumerate() {
        if !c.active || !range.matches_contact(w, ci) {
            continue;
        }
        let th = c.normal.y.atan2(c.normal.x);
        for t in [th, th + std::f64::consts::PI] {
            let k = ((t / d + 0.5).floor() as i64).rem_euclid(n as i64) as usize;
            count[k] += 1.0;
            force[k] += c.fn_;
        }
    }
    match q {
        RoseQuantity::Normal | RoseQuantity::Orientation => count,
        RoseQuantity::Force => count
            .iter()
            .zip(&force)
            .map(|(c, f)| if *c > 0.0 { f / c } else { 0.0 })
            .collect(),
    }
}

/// Draws a rose diagram (polar histogram) of [`rose_bins`] to `file`.
pub fn plot_rose(
    w: &World,
    file: &str,
    size: (u32, u32),
    n: usize,
    q: RoseQuantity,
    range: &Range,
) -> Result<Vec<f64>, String> {
    format_of(file)?;
    if q == RoseQuantity::Orientation {
        if w.clumps().is_empty() {
            return Err("nothing to plot: the model has no clumps".into());
        }
    } else if w.contacts().list.iter().all(|c| !c.active) {
        return Err("nothing to plot: the model has no active contacts".into());
    }
    check_folder(file)?;
    let bins = rose_bins(w, n, q, range);
    let res = render!(file, size, |root| draw_rose(&root, &bins, q));
    res.map(|_| bins)
}

fn draw_rose<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    bins: &[f64],
    q: RoseQuantity,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let (wpx, hpx) = root.dim_in_pixel();
    let (cx, cy) = (wpx as f64 / 2.0, hpx as f64 / 2.0 + 10.0);
    let rmax = 0.4 * (wpx.min(hpx) as f64);
    let vmax = bins.iter().cloned().fold(0.0, f64::max);
    let n = bins.len();
    let d = std::f64::consts::TAU / n as f64;
    let at = |r: f64, t: f64| {
        (
            (cx + r * t.cos()).round() as i32,
            (cy - r * t.sin()).round() as i32,
        )
    };
    for ring in 1..=4 {
        let r = rmax * ring as f64 / 4.0;
        let pts: Vec<(i32, i32)> = (0..=72)
            .map(|k| at(r, k as f64 * std::f64::consts::TAU / 72.0))
            .collect();
        root.draw(&PathElement::new(
            pts,
            RGBColor(200, 200, 200).stroke_width(1),
        ))
        .map_err(err)?;
    }
    for (k, &v) in bins.iter().enumerate() {
        if vmax <= 0.0 || v <= 0.0 {
            continue;
        }
        let r = rmax * v / vmax;
        let (t0, t1) = ((k as f64 - 0.5) * d, (k as f64 + 0.5) * d);
        let mut pts = vec![at(0.0, 0.0)];
        let steps = 8;
        for s in 0..=steps {
            pts.push(at(r, t0 + (t1 - t0) * s as f64 / steps as f64));
        }
        root.draw(&Polygon::new(pts.clone(), RGBColor(31, 119, 180).filled()))
            .map_err(err)?;
        pts.push(at(0.0, 0.0));
        root.draw(&PathElement::new(
            pts,
            RGBColor(20, 60, 110).stroke_width(1),
        ))
        .map_err(err)?;
    }
    let fs = ((hpx as f64) / 30.0).clamp(9.0, 28.0) as u32;
    let title = match q {
        RoseQuantity::Normal => format!("contact normals per direction (max {vmax})"),
        RoseQuantity::Force => format!("mean normal force per direction [N] (max {vmax:.3e})"),
        RoseQuantity::Orientation => format!("clump long axes per direction (max {vmax})"),
    };
    root.draw(&Text::new(
        title,
        (10, 8),
        ("sans-serif", fs).into_font().color(&BLACK),
    ))
    .map_err(err)?;
    root.present()
        .map_err(|e| format!("cannot write the picture: {e:?}"))?;
    Ok(())
}

/// Quantities a contour shows: ball quantities of [`quantity::BALL`]
/// averaged over the balls whose centre is in a cell, and the strain.
pub const CONTOUR_QUANTITIES: &[&str] = &[
    "displacement-x",
    "displacement-y",
    "displacement",
    "rotation",
    "velocity",
    "velocity-x",
    "velocity-y",
    "spin",
    "strain-xx",
    "strain-yy",
    "strain-xy",
];

/// A binned field: cell (i, j) of an nx × ny grid over [lo, hi] holds the
/// mean of the quantity over the balls whose centre lies in it (NaN when
/// empty). Values are stored row by row from the bottom (`j·nx + i`).
#[derive(Clone, Debug)]
pub struct Grid {
    /// Lower corner.
    pub lo: Vec2,
    /// Upper corner.
    pub hi: Vec2,
    /// Cells in x.
    pub nx: usize,
    /// Cells in y.
    pub ny: usize,
    /// Cell means.
    pub values: Vec<f64>,
    /// Quantity and unit.
    pub label: String,
}

/// Bins quantity `q` ([`CONTOUR_QUANTITIES`]) on a grid; the window defaults
/// to the balls' extent.
pub fn contour_grid(
    w: &World,
    q: &str,
    nx: usize,
    ny: usize,
    window: Option<(Vec2, Vec2)>,
) -> Result<Grid, String> {
    if w.balls().is_empty() {
        return Err("nothing to plot: the model has no balls".into());
    }
    let (lo, hi) = window.unwrap_or_else(|| {
        let b = &w.balls();
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for i in 0..b.len() {
            let (p, r) = (b.pos[i], b.radius[i]);
            lo = Vec2::new(lo.x.min(p.x - r), lo.y.min(p.y - r));
            hi = Vec2::new(hi.x.max(p.x + r), hi.y.max(p.y + r));
        }
        (lo, hi)
    });
    if let Some(comp) = q.strip_prefix("strain-") {
        return strain_grid(w, comp, nx, ny, lo, hi);
    }
    let mut sum = vec![0.0; nx * ny];
    let mut cnt = vec![0usize; nx * ny];
    let Some((row, part)) = quantity::BALL.find(q) else {
        return Err(format!("'{q}' is not a quantity a contour shows"));
    };
    for i in 0..w.balls().len() {
        let p = w.balls().pos[i];
        let Some(k) = cell_index(p, lo, hi, nx, ny) else {
            continue;
        };
        sum[k] += (row.get)(w, i).part(part);
        cnt[k] += 1;
    }
    let label = row.label(part);
    let values = sum
        .iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect();
    Ok(Grid {
        lo,
        hi,
        nx,
        ny,
        values,
        label,
    })
}

/// Draws a binned field with a colour bar.
pub fn plot_contour(
    w: &World,
    file: &str,
    size: (u32, u32),
    q: &str,
    nx: usize,
    ny: usize,
    window: Option<(Vec2, Vec2)>,
) -> Result<Grid, String> {
    format_of(file)?;
    check_folder(file)?;
    let g = contour_grid(w, q, nx, ny, window)?;
    let res = render!(file, size, |root| draw_grid(&root, &g));
    res.map(|_| g)
}

fn draw_grid<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    g: &Grid,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let layout = Layout::new(root.dim_in_pixel(), true);
    let plot_w = layout.plot_w;
    let plot_h = layout.hpx as f64;
    let span = g.hi - g.lo;
    let scale = (plot_w / span.x).min(plot_h / span.y);
    let (ox, oy) = (
        (plot_w - span.x * scale) / 2.0,
        (plot_h - span.y * scale) / 2.0,
    );
    let (vmin, vmax) = g
        .values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (cw, ch) = (span.x / g.nx as f64, span.y / g.ny as f64);
    for j in 0..g.ny {
        for i in 0..g.nx {
            let v = g.values[j * g.nx + i];
            if !v.is_finite() {
                continue;
            }
            let t = if vmax > vmin {
                (v - vmin) / (vmax - vmin)
            } else {
                0.5
            };
            let x0 = (ox + i as f64 * cw * scale).round() as i32;
            let x1 = (ox + (i + 1) as f64 * cw * scale).round() as i32;
            let y0 = (plot_h - oy - (j + 1) as f64 * ch * scale).round() as i32;
            let y1 = (plot_h - oy - j as f64 * ch * scale).round() as i32;
            root.draw(&Rectangle::new([(x0, y0), (x1, y1)], ramp(t).filled()))
                .map_err(err)?;
        }
    }
    colour_bar(root, &layout, (vmin, vmax), &g.label, (0.15, 0.85))?;
    root.present()
        .map_err(|e| format!("cannot write the picture: {e:?}"))?;
    Ok(())
}

/// One curve of an x–y plot.
#[derive(Clone, Debug)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// An x–y line plot (histories, `plot.xy` data) with axes, labels, legend.
pub fn plot_xy(
    file: &str,
    size: (u32, u32),
    curves: &[Curve],
    title: &str,
    xlabel: &str,
    ylabel: &str,
) -> Result<(), String> {
    format_of(file)?;
    check_curves(curves)?;
    check_folder(file)?;
    let png = format_of(file)? == "png";
    let res = render!(file, size, |root| draw_xy(
        &root, curves, title, xlabel, ylabel, png
    ));
    res.map(|_| ())
}

/// The pixel rectangle of a plot's frame (the area inside its axes):
/// columns `x0..x1`, rows `y0..y1` (end exclusive, row 0 at the top).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame {
    /// First column inside the frame.
    pub x0: i32,
    /// One past the last column.
    pub x1: i32,
    /// First row inside the frame.
    pub y0: i32,
    /// One past the last row.
    pub y1: i32,
}

/// The x–y plot of [`plot_xy`] drawn into memory instead of a file: the
/// RGB bytes (row by row from the top, 3 per pixel) and the frame, so the
/// picture can be checked pixel by pixel.
pub fn plot_xy_pixels(
    size: (u32, u32),
    curves: &[Curve],
    title: &str,
    xlabel: &str,
    ylabel: &str,
) -> Result<(Vec<u8>, Frame), String> {
    check_curves(curves)?;
    register_font();
    let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
    let frame = {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        draw_xy(&root, curves, title, xlabel, ylabel, true)?
    };
    Ok((buf, frame))
}

/// Refuses curves without a single finite point.
fn check_curves(curves: &[Curve]) -> Result<(), String> {
    if curves.iter().all(|c| {
        c.points
            .iter()
            .all(|p| !(p.0.is_finite() && p.1.is_finite()))
    }) {
        return Err("nothing to plot: the curves have no finite points".into());
    }
    Ok(())
}

/// A tick label as a user would write the number: `20000`, `0.5`, `-1.25`,
/// `1e-4`, `2.5e6`. `range` is the axis (low, high): its span sets how many
/// decimals the ticks need (so `0.30000000000000004` reads `0.3` and a
/// rounding residue at zero reads `0`), its magnitude whether the whole
/// axis is written with exponents (below 1e-3 or from 1e6 up).
pub fn tick_label(v: f64, range: (f64, f64)) -> String {
    let span = (range.1 - range.0).abs();
    let mag = range.0.abs().max(range.1.abs());
    if !v.is_finite() {
        return format!("{v}");
    }
    if !(span > 0.0 && span.is_finite()) {
        return trim_number(&format!("{v:.6}"));
    }
    if v.abs() <= span * 1e-9 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&mag) {
        let sig = ((mag / span).log10().floor() as i64 + 3).clamp(2, 12) as usize;
        let s = format!("{:.*e}", sig - 1, v);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{e}", trim_number(m));
    }
    let decimals = (3 - span.log10().floor() as i64).clamp(0, 15) as usize;
    trim_number(&format!("{v:.decimals$}"))
}

/// Drops trailing zeros after a decimal point (and the point itself), and
/// the sign of a negative zero.
fn trim_number(s: &str) -> String {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if t == "-0" {
        "0".into()
    } else {
        t.to_string()
    }
}

/// Draws the plot; returns its frame. On a raster (`raster`) each curve is
/// drawn segment by segment: plotters joins a wide polyline with mitres
/// that shoot far out of the frame where a noisy curve turns back on
/// itself (the spikes of the quickstart's settling history). SVG viewers
/// limit mitres themselves, so SVG keeps one polyline per curve.
fn draw_xy<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    curves: &[Curve],
    title: &str,
    xlabel: &str,
    ylabel: &str,
    raster: bool,
) -> Result<Frame, String> {
    root.fill(&WHITE).map_err(err)?;
    let finite = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in finite {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    let pad = |a: f64, b: f64| {
        let d = if b > a {
            0.05 * (b - a)
        } else {
            0.5 * a.abs().max(1.0)
        };
        (a - d, b + d)
    };
    let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
    let (_, hpx) = root.dim_in_pixel();
    let fs = ((hpx as f64) / 30.0).clamp(10.0, 28.0) as u32;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", fs))
        .margin(12)
        .x_label_area_size(fs * 3)
        .y_label_area_size(fs * 5)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let xfmt = move |v: &f64| tick_label(*v, (x0, x1));
    let yfmt = move |v: &f64| tick_label(*v, (y0, y1));
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(("sans-serif", (fs * 3) / 4))
        .draw()
        .map_err(err)?;
    for (k, c) in curves.iter().enumerate() {
        let col = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let style = col.stroke_width(2);
        let series = if raster {
            chart.draw_series(
                pts.windows(2)
                    .map(|s| PathElement::new(vec![s[0], s[1]], style)),
            )
        } else {
            chart.draw_series(LineSeries::new(pts, style))
        };
        series
            .map_err(err)?
            .label(c.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", (fs * 3) / 4))
        .draw()
        .map_err(err)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    root.present()
        .map_err(|e| format!("cannot write the picture: {e:?}"))?;
    Ok(Frame {
        x0: xr.start,
        x1: xr.end,
        y0: yr.start,
        y1: yr.end,
    })
}

/// Small-strain tensor per cell: the symmetric part of the displacement
/// gradient fitted by least squares to the displacements of the balls whose
/// centre lies in the cell (at least 3, not collinear; else NaN).
fn strain_grid(
    w: &World,
    comp: &str,
    nx: usize,
    ny: usize,
    lo: Vec2,
    hi: Vec2,
) -> Result<Grid, String> {
    // (position, displacement) of the balls of each cell.
    let mut cells = vec![Vec::new(); nx * ny];
    for i in 0..w.balls().len() {
        let p = w.balls().pos[i];
        if let Some(k) = cell_index(p, lo, hi, nx, ny) {
            cells[k].push((p, w.balls().disp[i]));
        }
    }
    let values = cells
        .iter()
        .map(|c| match crate::lsq::gradient(c) {
            Some(g) => match comp {
                "xx" => g[(0, 0)],
                "yy" => g[(1, 1)],
                _ => 0.5 * (g[(0, 1)] + g[(1, 0)]),
            },
            None => f64::NAN,
        })
        .collect();
    let label = match comp {
        "xx" => "strain-xx [-]",
        "yy" => "strain-yy [-]",
        _ => "strain-xy [-]",
    }
    .to_string();
    Ok(Grid {
        lo,
        hi,
        nx,
        ny,
        values,
        label,
    })
}

/// Left edge of a colour-bar label: inside the bar column, moved left into
/// the picture only as far as a long label needs.
fn label_x(plot_w: f64, bar_w: u32, label: &str, fs: u32) -> i32 {
    let width = (label.chars().count() as f64 * 0.55 * label_fs(label, bar_w, fs) as f64) as i32;
    (plot_w as i32 + bar_w as i32 - width - 4).max(2)
}

fn label_fs(label: &str, bar_w: u32, fs: u32) -> u32 {
    let fit = ((2 * bar_w) as f64 / (0.55 * label.chars().count().max(1) as f64)) as u32;
    fs.min(fit).max(8)
}

fn label_style(label: &str, bar_w: u32, fs: u32) -> TextStyle<'static> {
    ("sans-serif", label_fs(label, bar_w, fs))
        .into_font()
        .color(&BLACK)
}

/// A vertical colour bar right of the plot, over the rows `rows` (fractions
/// of the height, top and bottom): the ramp from `vmin` (bottom) to `vmax`
/// (top), both values, and the quantity's label above it.
fn colour_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    layout: &Layout,
    (vmin, vmax): (f64, f64),
    label: &str,
    rows: (f64, f64),
) -> Result<(), String> {
    let &Layout { plot_w, bar_w, hpx } = layout;
    let x0 = plot_w as i32 + (bar_w as i32) / 5;
    let x1 = x0 + (bar_w as i32) / 4;
    let (y0, y1) = ((hpx as f64 * rows.0) as i32, (hpx as f64 * rows.1) as i32);
    let n = (y1 - y0).max(1);
    for k in 0..n {
        let t = 1.0 - k as f64 / n as f64;
        root.draw(&Rectangle::new(
            [(x0, y0 + k), (x1, y0 + k + 1)],
            ramp(t).filled(),
        ))
        .map_err(err)?;
    }
    let fs = ((hpx as f64) / 40.0).clamp(9.0, 28.0) as u32;
    let style = ("sans-serif", fs).into_font().color(&BLACK);
    root.draw(&Text::new(
        format!("{vmax:.3e}"),
        (x0, y0 - fs as i32 - 2),
        style.clone(),
    ))
    .map_err(err)?;
    root.draw(&Text::new(format!("{vmin:.3e}"), (x0, y1 + 4), style))
        .map_err(err)?;
    root.draw(&Text::new(
        label.to_string(),
        (label_x(plot_w, bar_w, label, fs), y0 - 2 * fs as i32 - 8),
        label_style(label, bar_w, fs),
    ))
    .map_err(err)?;
    Ok(())
}

/// Index `j·nx + i` of the grid cell holding `p`, if inside [lo, hi).
fn cell_index(p: Vec2, lo: Vec2, hi: Vec2, nx: usize, ny: usize) -> Option<usize> {
    let fx = (p.x - lo.x) / (hi.x - lo.x) * nx as f64;
    let fy = (p.y - lo.y) / (hi.y - lo.y) * ny as f64;
    (fx >= 0.0 && fy >= 0.0 && fx < nx as f64 && fy < ny as f64)
        .then(|| fy as usize * nx + fx as usize)
}

#[cfg(test)]
mod tests {
    use super::clip_segment;

    /// A wall segment far above the picture is dropped, not laid on its
    /// top edge; one crossing the area keeps only its inside part.
    #[test]
    fn wall_segments_are_clipped_to_the_plot_area() {
        let area = (100.0, 50.0);
        assert_eq!(clip_segment((-20.0, -300.0), (120.0, -300.0), area), None);
        let (a, b) = clip_segment((-50.0, 25.0), (150.0, 25.0), area).unwrap();
        assert_eq!((a, b), ((0.0, 25.0), (100.0, 25.0)));
        let (a, b) = clip_segment((10.0, -100.0), (10.0, 20.0), area).unwrap();
        assert_eq!((a, b), ((10.0, 0.0), (10.0, 20.0)));
        let inside = ((5.0, 5.0), (60.0, 40.0));
        assert_eq!(clip_segment(inside.0, inside.1, area), Some(inside));
    }
}
