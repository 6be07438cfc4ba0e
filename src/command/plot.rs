//! `plot ...` commands: pictures of the model (PNG or SVG by extension).
//!
//! A new sub-command is a `pub fn` here (the drawing in `output::plot`)
//! and a row in [`super::spec::COMMANDS`].

use super::range::{parse_for, Target};
use super::{CmdError, Cursor, Host};
use crate::math::Vec2;
use crate::model::range::Range;
use crate::output::plot::{
    format_of, plot_contour, plot_model, plot_rose, plot_xy, ColorBy, Curve, ModelPlot,
    RoseQuantity, CONTOUR_QUANTITIES,
};

/// `plot bitmap ...` and `plot movie ...` (PFC's screen captures of its
/// plot windows): accepted so PFC scripts run, and say in one line that
/// nothing was drawn. The rest of the line is not read.
pub fn capture(_host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    while !cur.at_end() {
        cur.pos += 1;
    }
    Ok(format!(
        "note: {}: no effect in rpfc (no plot windows); draw files with plot model file 'f.png'",
        cur.cmd
    ))
}

/// `plot model`.
pub fn model(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    draw_model(host, cur, false)
}

/// `plot contacts`: the force network over grey discs.
pub fn contacts(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    draw_model(host, cur, true)
}

/// `plot model` or, with `network`, `plot contacts`.
fn draw_model(host: &mut dyn Host, cur: &mut Cursor, network: bool) -> Result<String, CmdError> {
    let mut o = ModelPlot {
        file: String::new(),
        size: (800, 800),
        color: if network {
            ColorBy::Uniform
        } else {
            ColorBy::Group
        },
        contacts: network,
        walls: true,
        range: Range::default(),
        window: None,
        values: None,
    };
    let mut color_fn: Option<String> = None;
    let mut file = None;
    while let Some(k) = cur.keyword(&[
        "file", "size", "color", "colour", "contacts", "walls", "window", "range",
    ])? {
        match k {
            "file" => file = Some(picture_file(cur)?),
            "size" => o.size = picture_size(cur)?,
            "color" | "colour" => {
                if let Some(super::token::Tok::At(_)) = cur.peek() {
                    let f = cur.func("colour function")?;
                    if !host.fish_exists(&f) {
                        return Err(cur.err_word(
                            format!("@{f}"),
                            "no rhai function of that name is defined",
                        ));
                    }
                    color_fn = Some(f);
                } else {
                    let q = cur.expect_keyword(&ColorBy::names())?;
                    o.color = ColorBy::parse(q).unwrap_or(ColorBy::Uniform);
                }
            }
            "contacts" => {
                o.contacts = !matches!(cur.keyword(&["force", "off", "on"])?, Some("off"));
            }
            "walls" => o.walls = cur.boolean("walls")?,
            "window" => o.window = Some(picture_window(cur)?),
            _ => {
                o.range = parse_for(cur, Target::Ball)?;
                break;
            }
        }
    }
    cur.finish()?;
    let Some(f) = file else {
        return Err(cur.err_word("", "missing value: expected file 'name.png' or 'name.svg'"));
    };
    o.file = f.clone();
    if let Some(func) = color_fn {
        // Evaluated before the model is locked for drawing (the function reads it).
        let ids: Vec<u64> = host.world().balls().id.clone();
        let mut vals = Vec::with_capacity(ids.len());
        for id in ids {
            vals.push(
                host.fish_ball_number(&func, id)
                    .map_err(|e| cur.err_word(format!("@{func}"), e))?,
            );
        }
        o.values = Some((vals, format!("@{func}")));
    }
    let w = host.world();
    plot_model(&w, &o).map_err(|e| cur.err_word(f.clone(), e))?;
    Ok(format!("wrote {f}"))
}

/// `plot rose`.
pub fn rose(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut file = None;
    let mut size = (600u32, 600u32);
    let mut bins = 36usize;
    let mut q = RoseQuantity::Normal;
    let mut range = Range::default();
    while let Some(k) = cur.keyword(&["file", "size", "quantity", "bins", "range"])? {
        match k {
            "file" => file = Some(picture_file(cur)?),
            "size" => size = picture_size(cur)?,
            "quantity" => {
                q = match cur.expect_keyword(&["normal", "force", "orientation"])? {
                    "force" => RoseQuantity::Force,
                    "orientation" => RoseQuantity::Orientation,
                    _ => RoseQuantity::Normal,
                }
            }
            "bins" => {
                let t = cur.peek().map(|t| t.text()).unwrap_or_default();
                let n = cur.uint("bins")?;
                if !(1..=3600).contains(&n) {
                    return Err(cur.err_word(t, "bins must be between 1 and 3600"));
                }
                bins = n as usize;
            }
            _ => {
                let t = if q == RoseQuantity::Orientation {
                    Target::Clump
                } else {
                    Target::Contact
                };
                range = parse_for(cur, t)?;
                break;
            }
        }
    }
    cur.finish()?;
    let Some(f) = file else {
        return Err(cur.err_word("", "missing value: expected file 'name.png' or 'name.svg'"));
    };
    let w = host.world();
    let counts =
        plot_rose(&w, &f, size, bins, q, &range).map_err(|e| cur.err_word(f.clone(), e))?;
    let list: Vec<String> = counts.iter().map(|c| format!("{c}")).collect();
    Ok(format!("wrote {f}; bins: {}", list.join(" ")))
}

/// `plot contour`.
pub fn contour(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut file = None;
    let mut size = (800u32, 700u32);
    let mut q = None;
    let (mut nx, mut ny) = (20usize, 20usize);
    let mut window = None;
    while let Some(k) = cur.keyword(&["file", "size", "quantity", "grid", "window"])? {
        match k {
            "file" => file = Some(picture_file(cur)?),
            "size" => size = picture_size(cur)?,
            "quantity" => q = Some(cur.expect_keyword(CONTOUR_QUANTITIES)?),
            "grid" => {
                let t = cur.peek().map(|t| t.text()).unwrap_or_default();
                let (a, b) = (cur.uint("grid nx")?, cur.uint("grid ny")?);
                if !(1..=2000).contains(&a) || !(1..=2000).contains(&b) {
                    return Err(cur.err_word(t, "grid sizes must be between 1 and 2000"));
                }
                (nx, ny) = (a as usize, b as usize);
            }
            _ => window = Some(picture_window(cur)?),
        }
    }
    cur.finish()?;
    let Some(f) = file else {
        return Err(cur.err_word("", "missing value: expected file 'name.png' or 'name.svg'"));
    };
    let Some(q) = q else {
        return Err(cur.err_word(
            "",
            format!(
                "missing value: expected quantity {}",
                CONTOUR_QUANTITIES.join("|")
            ),
        ));
    };
    let w = host.world();
    plot_contour(&w, &f, size, q, nx, ny, window).map_err(|e| cur.err_word(f.clone(), e))?;
    Ok(format!("wrote {f}"))
}

/// `plot history`.
pub fn history(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut names: Vec<String> = Vec::new();
    let mut vs = "step".to_string();
    let mut file = None;
    let mut size = (800u32, 600u32);
    let (mut title, mut xlabel, mut ylabel) = (String::new(), None, String::new());
    while !cur.at_end() {
        match cur.try_keyword(&["vs", "file", "title", "xlabel", "ylabel", "size"]) {
            Some("vs") => vs = cur.name("history name, step or time")?,
            Some("file") => file = Some(picture_file(cur)?),
            Some("title") => title = cur.name("title")?,
            Some("xlabel") => xlabel = Some(cur.name("x label")?),
            Some("ylabel") => ylabel = cur.name("y label")?,
            Some(_) => size = picture_size(cur)?,
            None => names.push(cur.name("history name")?),
        }
    }
    let Some(f) = file else {
        return Err(cur.err_word("", "missing value: expected file 'name.png' or 'name.svg'"));
    };
    if names.is_empty() {
        return Err(cur.err_word(
            "",
            "missing value: expected the names of the histories to plot",
        ));
    }
    let w = host.world();
    let find = |n: &str| super::history::find_history(&w, cur, n);
    let hs = names
        .iter()
        .map(|n| find(n))
        .collect::<Result<Vec<_>, _>>()?;
    let xh = match vs.as_str() {
        "step" | "time" => None,
        n => Some(find(n)?),
    };
    let curves: Vec<Curve> = hs
        .iter()
        .map(|h| {
            let points = match (vs.as_str(), xh) {
                ("time", _) => h
                    .times
                    .iter()
                    .copied()
                    .zip(h.values.iter().copied())
                    .collect(),
                (_, Some(x)) => {
                    // Pair by step.
                    let mut k = 0;
                    let mut pts = Vec::new();
                    for (s, v) in h.steps.iter().zip(&h.values) {
                        while k < x.steps.len() && x.steps[k] < *s {
                            k += 1;
                        }
                        if k < x.steps.len() && x.steps[k] == *s {
                            pts.push((x.values[k], *v));
                        }
                    }
                    pts
                }
                _ => h
                    .steps
                    .iter()
                    .map(|s| *s as f64)
                    .zip(h.values.iter().copied())
                    .collect(),
            };
            Curve {
                label: h.name.clone(),
                points,
            }
        })
        .collect();
    let xl = xlabel.unwrap_or_else(|| vs.clone());
    plot_xy(&f, size, &curves, &title, &xl, &ylabel).map_err(|e| cur.err_word(f.clone(), e))?;
    Ok(format!("wrote {f}"))
}

/// Reads a picture file name and checks its extension (.png or .svg).
fn picture_file(cur: &mut Cursor) -> Result<String, CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let f = cur.file_name("file name")?;
    format_of(&f).map_err(|e| cur.err_word(t, e))?;
    Ok(crate::platform::output_file(&f))
}

/// Reads `width height` in pixels (16 to 20000).
fn picture_size(cur: &mut Cursor) -> Result<(u32, u32), CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let (a, b) = (cur.uint("width")?, cur.uint("height")?);
    if !(16..=20000).contains(&a) || !(16..=20000).contains(&b) {
        return Err(cur.err_word(
            t,
            "image width and height must be between 16 and 20000 pixels",
        ));
    }
    Ok((a as u32, b as u32))
}

/// Reads `xmin xmax ymin ymax` of a picture window.
fn picture_window(cur: &mut Cursor) -> Result<(Vec2, Vec2), CmdError> {
    let t = cur.peek().map(|t| t.text()).unwrap_or_default();
    let (x1, x2) = (cur.number("window xmin")?, cur.number("window xmax")?);
    let (y1, y2) = (cur.number("window ymin")?, cur.number("window ymax")?);
    if !(x2 > x1 && y2 > y1 && (x2 - x1).is_finite() && (y2 - y1).is_finite()) {
        return Err(cur.err_word(
            t,
            "window bounds must be xmin xmax ymin ymax with max > min",
        ));
    }
    Ok((Vec2::new(x1, y1), Vec2::new(x2, y2)))
}

/// `plot table 't' ['t2' ...] file 'f.png'`: FISH tables (`table.x`,
/// `history export … table t`) as curves of their (x, y) points.
pub fn table(host: &mut dyn Host, cur: &mut Cursor) -> Result<String, CmdError> {
    let mut names: Vec<String> = Vec::new();
    let mut file = None;
    let mut size = (800u32, 600u32);
    let (mut title, mut xlabel, mut ylabel) = (String::new(), String::from("x"), String::from("y"));
    while !cur.at_end() {
        match cur.try_keyword(&["file", "title", "xlabel", "ylabel", "size"]) {
            Some("file") => file = Some(picture_file(cur)?),
            Some("title") => title = cur.name("title")?,
            Some("xlabel") => xlabel = cur.name("x label")?,
            Some("ylabel") => ylabel = cur.name("y label")?,
            Some(_) => size = picture_size(cur)?,
            None => names.push(cur.name("table name")?),
        }
    }
    let Some(f) = file else {
        return Err(cur.err_word("", "missing value: expected file 'name.png' or 'name.svg'"));
    };
    if names.is_empty() {
        return Err(cur.err_word(
            "",
            "missing value: expected the names of the tables to plot",
        ));
    }
    let mut curves = Vec::new();
    for n in &names {
        let points = host
            .table(n)
            .ok_or_else(|| cur.err_word(n.clone(), "no FISH table of this name"))?;
        curves.push(Curve {
            label: format!("table {n}"),
            points,
        });
    }
    plot_xy(&f, size, &curves, &title, &xlabel, &ylabel).map_err(|e| cur.err_word(f.clone(), e))?;
    Ok(format!("wrote {f}"))
}
