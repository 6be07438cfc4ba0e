//! `plot model` / `plot contacts` (issue 3, first part): image size, content
//! that depends on the force network, bad input.

mod common;
use common::{run, session, temp_dir};

/// Width and height from a PNG header (IHDR, bytes 16–23, big-endian).
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[1..4], b"PNG");
    let be = |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    (be(16), be(20))
}

const SCENE: &str = "model domain extent -0.6 0.6\n\
    contact cmat default model linear property kn 1e6 ks 1e6 fric 0.5\n\
    wall generate box -0.5 0.5\n\
    ball generate number 120 radius 0.03 0.04 box -0.5 0.5\n\
    ball attribute density 2600 damp 0.7\n";

#[test]
fn pictures_have_the_requested_size_and_format() {
    let dir = temp_dir("pic");
    let s = session();
    run(&s, SCENE);
    let png = dir.join("a.png");
    let svg = dir.join("a.svg");
    run(
        &s,
        &format!(
            "plot model file '{}' size 640 360 color velocity\nplot model file '{}' color id",
            png.display(),
            svg.display()
        ),
    );
    assert_eq!(png_size(&std::fs::read(&png).unwrap()), (640, 360));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg")
            && text.contains("width=\"800\"")
            && text.contains("height=\"800\"")
    );
    // The colour bar names the quantity.
    assert!(text.contains("\nid\n"), "colour bar label missing");
}

/// A picture of a loaded force network differs from the unloaded one, and
/// drawing the network adds dark-red (compression) pixels.
#[test]
fn loaded_and_unloaded_force_networks_differ() {
    let dir = temp_dir("pic");
    let s = session();
    run(&s, SCENE);
    let a = dir.join("unloaded.png");
    run(&s, &format!("plot contacts file '{}'", a.display()));
    run(&s, "model gravity 0 -9.81\nmodel cycle 4000");
    assert!(s
        .world()
        .contacts()
        .list
        .iter()
        .any(|c| c.active && c.fn_ > 0.0));
    let b = dir.join("loaded.png");
    run(&s, &format!("plot contacts file '{}'", b.display()));
    let (ba, bb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_ne!(ba, bb);
    // SVG of the loaded network holds compression segments (rgb(150,0,0)).
    let c = dir.join("loaded.svg");
    run(&s, &format!("plot contacts file '{}'", c.display()));
    let text = std::fs::read_to_string(&c).unwrap();
    assert!(text.contains("#960000"), "no compression segments drawn");
}

#[test]
fn bad_plot_input_writes_nothing() {
    let dir = temp_dir("pic");
    let s = session();
    run(&s, "model domain extent -1 1");
    let empty = dir.join("empty.png");
    let e = s
        .command(&format!("plot model file '{}'", empty.display()))
        .unwrap_err();
    assert!(e.expected.contains("nothing to plot"), "{e}");
    assert!(!empty.exists());
    run(&s, SCENE);
    for (cmd, want) in [
        (
            format!("plot model file '{}'", dir.join("x.jpg").display()),
            "png or .svg",
        ),
        (
            "plot model file '/nonexistent/dir/x.png'".to_string(),
            "does not exist",
        ),
        (
            format!(
                "plot model file '{}' size 0 100",
                dir.join("y.png").display()
            ),
            "between 16 and 20000",
        ),
        (
            format!(
                "plot model file '{}' color mass",
                dir.join("z.png").display()
            ),
            "unknown keyword",
        ),
        ("plot model size 100 100".to_string(), "missing value"),
    ] {
        let e = s.command(&cmd).unwrap_err();
        assert!(e.to_string().contains(want), "{cmd}: {e}");
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "a file was written"
    );
}

/// A periodic hexagonal packing (every disc touches six neighbours along 0°,
/// 60°, 120°, ...) gives a rose of six equal peaks when the bins are centred
/// on the lattice directions: with N discs there are 3N contacts, each counted
/// in both directions, so each of the six bins holds exactly N; with 12 bins
/// the in-between bins are empty. The picture is written too.
#[test]
fn rose_of_a_hexagonal_packing_has_six_equal_peaks() {
    let dir = temp_dir("pic");
    let s = session();
    run(
        &s,
        "let r = 0.01;\n\
         let nx = 8;\n\
         let ny = 8;\n\
         model domain extent 0 [nx * 2.0 * r] 0 [ny * sqrt(3.0) * r] condition periodic\n\
         contact cmat default model linear property kn 1e6\n\
         for j in 0..ny {\n\
           for i in 0..nx {\n\
             let x = (i + 0.5 * (j % 2) + 0.25) * 2.0 * r;\n\
             let y = (j + 0.5) * sqrt(3.0) * r;\n\
             ball create radius [r * 1.000001] position [x] [y]\n\
           }\n\
         }\n\
         ball attribute density 1000\n\
         ball fix velocity spin\n\
         model cycle 1",
    );
    let n = 64.0;
    let w = s.world();
    assert_eq!(
        w.contacts().list.iter().filter(|c| c.active).count(),
        3 * 64
    );
    let range = rpfc::model::range::Range::default();
    use rpfc::output::plot::{rose_bins, RoseQuantity};
    let six = rose_bins(&w, 6, RoseQuantity::Normal, &range);
    assert_eq!(six, vec![n; 6]);
    let twelve = rose_bins(&w, 12, RoseQuantity::Normal, &range);
    for (k, c) in twelve.iter().enumerate() {
        assert_eq!(*c, if k % 2 == 0 { n } else { 0.0 }, "bin {k}");
    }
    let f = rose_bins(&w, 6, RoseQuantity::Force, &range);
    let fn0 = 1e6 * 0.02 * 1e-6; // kn × overlap (2r·1e-6)
    assert!(f.iter().all(|v| (v - fn0).abs() < 1e-6 * fn0), "{f:?}");
    drop(w);
    let file = dir.join("rose.png");
    let out = s
        .command(&format!("plot rose file '{}' bins 6", file.display()))
        .unwrap();
    assert!(out.ends_with("bins: 64 64 64 64 64 64"), "{out}");
    assert_eq!(png_size(&std::fs::read(&file).unwrap()), (600, 600));
    let e = s
        .command(&format!("plot rose file '{}' bins 0", file.display()))
        .unwrap_err();
    assert_eq!(e.word, "0");
}

/// A contour of a prescribed linear displacement field u_x = a·x + b·y is
/// linear: with four discs placed symmetrically about each cell centre, the
/// cell mean equals the field at the centre (to rounding); empty cells are
/// NaN (blank).
#[test]
fn contour_of_a_linear_field_is_linear() {
    let dir = temp_dir("pic");
    let s = session();
    run(
        &s,
        "model domain extent -1 6 -1 5\n\
         let id = 0;\n\
         for j in 0..3 { for i in 0..4 { for d in [[-0.25, -0.25], [0.25, -0.25], [-0.25, 0.25], [0.25, 0.25]] {\n\
           let x = i + 0.5 + d[0];\n\
           let y = j + 0.5 + d[1];\n\
           id += 1;\n\
           ball create id [id] radius 0.1 position [x] [y]\n\
           ball attribute displacement-x [0.3 * x - 0.2 * y] range id [id]\n\
         } } }\n\
         ball create id 100 radius 0.1 position (5.5, 4.5)",
    );
    let w = s.world();
    let win = Some((
        rpfc::math::Vec2::new(0.0, 0.0),
        rpfc::math::Vec2::new(6.0, 5.0),
    ));
    let g = rpfc::output::plot::contour_grid(&w, "displacement-x", 6, 5, win).unwrap();
    for j in 0..5 {
        for i in 0..6 {
            let v = g.values[j * 6 + i];
            if i < 4 && j < 3 {
                let exact = 0.3 * (i as f64 + 0.5) - 0.2 * (j as f64 + 0.5);
                assert!((v - exact).abs() < 1e-12, "cell ({i},{j}): {v} vs {exact}");
            } else if (i, j) == (5, 4) {
                assert_eq!(v, 0.0);
            } else {
                assert!(v.is_nan(), "cell ({i},{j}) should be empty");
            }
        }
    }
    // Strain of the same field: exx = 0.3, exy = ½(−0.2) = −0.1, eyy = 0.
    for (q, exact) in [("strain-xx", 0.3), ("strain-xy", -0.1), ("strain-yy", 0.0)] {
        let g = rpfc::output::plot::contour_grid(&w, q, 6, 5, win).unwrap();
        for j in 0..3 {
            for i in 0..4 {
                let v = g.values[j * 6 + i];
                assert!((v - exact).abs() < 1e-9, "{q} cell ({i},{j}): {v}");
            }
        }
        assert!(
            g.values[4 * 6 + 5].is_nan(),
            "one disc cannot give a gradient"
        );
    }
    drop(w);
    let f = dir.join("c.png");
    run(
        &s,
        &format!(
            "plot contour file '{}' quantity displacement-x grid 6 5 window 0 6 0 5",
            f.display()
        ),
    );
    assert_eq!(png_size(&std::fs::read(&f).unwrap()), (800, 700));
    let e = s
        .command(&format!(
            "plot contour file '{}' quantity mass",
            f.display()
        ))
        .unwrap_err();
    assert!(e.to_string().contains("unknown keyword"), "{e}");
    let e = s
        .command(&format!(
            "plot contour file '{}' quantity spin grid 0 3",
            f.display()
        ))
        .unwrap_err();
    assert_eq!(e.word, "0");
}

/// `plot history` draws histories against the step, the time or another
/// history; unknown names are refused and nothing is written.
#[test]
fn history_plots() {
    let dir = temp_dir("pic");
    let s = session();
    run(
        &s,
        "model domain extent -1 1\n\
         ball create id 1 radius 0.1 position (0,0.5)\n\
         ball attribute density 1000\n\
         model gravity 0 -9.81\n\
         model mechanical timestep fix 1e-3\n\
         history interval 5\n\
         ball history name 'y' position-y id 1\n\
         ball history name 'vy' velocity-y id 1\n\
         model cycle 200",
    );
    let a = dir.join("y.png");
    let b = dir.join("loop.svg");
    run(
        &s,
        &format!(
            "plot history 'y' 'vy' file '{}' size 500 300 title 'fall'\n\
             plot history 'vy' vs 'y' file '{}' xlabel 'y [m]' ylabel 'vy [m/s]'",
            a.display(),
            b.display()
        ),
    );
    assert_eq!(png_size(&std::fs::read(&a).unwrap()), (500, 300));
    let text = std::fs::read_to_string(&b).unwrap();
    assert!(
        text.contains("y [m]") && text.contains("vy [m/s]"),
        "axis labels missing"
    );
    assert!(text.contains("<polyline"), "no curve drawn");
    let bad = dir.join("bad.png");
    let e = s
        .command(&format!("plot history 'nope' file '{}'", bad.display()))
        .unwrap_err();
    assert_eq!(e.word, "nope");
    assert!(!bad.exists());
}

/// rhai `plot.xy(xs, ys, options)` draws script-made data (e.g. a closed
/// form against a simulation), one or several curves; bad options are errors.
#[test]
fn rhai_plot_xy() {
    let dir = temp_dir("pic");
    let s = session();
    let f = dir.join("xy.svg");
    run(
        &s,
        &format!(
            "let xs = []; let a = []; let b = [];\n\
             for i in 0..50 {{ let t = i * 0.1; xs.push(t); a.push(sin(t)); b.push(cos(t)); }}\n\
             plot.xy([xs, xs], [a, b], #{{file: \"{}\", title: \"closed form\", xlabel: \"t [s]\", label: [\"sin\", \"cos\"], size: [400, 300]}});",
            f.display()
        ),
    );
    let text = std::fs::read_to_string(&f).unwrap();
    assert!(text.contains("width=\"400\"") && text.contains("closed form") && text.contains("cos"));
    assert!(text.matches("<polyline").count() >= 2, "two curves");
    for bad in [
        "plot.xy([1, 2], [1], #{file: \"x.png\"});",
        "plot.xy([1, 2], [1, 2], #{});",
        "plot.xy([1, 2], [1, 2], #{file: \"x.bmp\"});",
    ] {
        assert!(s.run_source(bad, "t", false).is_err(), "{bad}");
    }
}

/// The values of the DataArray `name` in a .vtp written by rpfc.
fn vtp_array(text: &str, name: &str) -> Vec<f64> {
    let key = format!("Name=\"{name}\"");
    let start = text.find(&key).unwrap_or_else(|| panic!("no array {name}"));
    let body = &text[start..];
    let open = body.find('>').unwrap() + 1;
    let close = body.find("</DataArray>").unwrap();
    body[open..close]
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

/// `model export vtk`: the files parse, hold the right counts and values, and
/// repeated exports are collected in rpfc.pvd by model time.
#[test]
fn vtk_export_counts_and_values() {
    let dir = temp_dir("vtk");
    let out = dir.join("run");
    let s = session();
    run(&s, SCENE);
    run(&s, "model gravity 0 -9.81\nmodel cycle 2000");
    run(&s, &format!("model export vtk '{}'", out.display()));
    run(
        &s,
        &format!("model cycle 10\nmodel export vtk '{}'", out.display()),
    );
    let w = s.world();
    let step = w.step();
    let balls = std::fs::read_to_string(out.join(format!("balls_{step:08}.vtp"))).unwrap();
    assert!(balls.contains(&format!("NumberOfPoints=\"{}\"", w.balls().len())));
    assert_eq!(vtp_array(&balls, "radius"), w.balls().radius);
    let vel = vtp_array(&balls, "velocity");
    assert_eq!(vel.len(), 3 * w.balls().len());
    assert_eq!((vel[0], vel[1]), (w.balls().vel[0].x, w.balls().vel[0].y));
    let contacts = std::fs::read_to_string(out.join(format!("contacts_{step:08}.vtp"))).unwrap();
    let active: Vec<_> = w.contacts().list.iter().filter(|c| c.active).collect();
    assert!(contacts.contains(&format!("NumberOfLines=\"{}\"", active.len())));
    let fnorm = vtp_array(&contacts, "force_normal");
    assert_eq!(fnorm, active.iter().map(|c| c.fn_).collect::<Vec<_>>());
    let walls = std::fs::read_to_string(out.join(format!("walls_{step:08}.vtp"))).unwrap();
    assert!(walls.contains("NumberOfLines=\"4\""));
    let pvd = std::fs::read_to_string(out.join("rpfc.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 6);
    assert!(pvd.contains(&format!("timestep=\"{:e}\"", w.time())));
    drop(w);
    let e = session()
        .command(&format!(
            "model export vtk '{}'",
            dir.join("empty").display()
        ))
        .unwrap_err();
    assert!(e.expected.contains("nothing to export"), "{e}");
}

/// `plot model ... color @f` colours by a rhai function of the ball, with
/// the function's name on the colour bar; periodic images of discs crossing
/// a periodic boundary are drawn on the other side.
#[test]
fn colour_by_function_and_periodic_images() {
    let dir = temp_dir("pic");
    let s = session();
    let f = dir.join("f.svg");
    run(
        &s,
        &format!(
            "model domain extent -1 1 -1 1 condition periodic\n\
             ball create id 1 radius 0.2 position (-0.95, 0)\n\
             ball create id 2 radius 0.2 position (0.3, 0.3)\n\
             fn height(b) {{ b.pos_y * 10.0 }}\n\
             plot model file '{}' color @height window -1 1 -1 1",
            f.display()
        ),
    );
    let text = std::fs::read_to_string(&f).unwrap();
    assert!(text.contains("\n@height\n"), "colour bar label");
    assert!(
        text.contains("3.000e0") && text.contains("0.000e0"),
        "range of height values"
    );
    // Ball 1 (x = -0.95, r = 0.2) crosses x = -1: drawn twice; ball 2 once.
    assert_eq!(
        text.matches("<circle").count(),
        3 * 2,
        "discs with outlines"
    );
    let e = s
        .command(&format!("plot model file '{}' color @nope", f.display()))
        .unwrap_err();
    assert_eq!(e.word, "@nope");
}

/// `model export vtk 'dir' index` numbers the files by the given index.
#[test]
fn vtk_export_with_index() {
    let dir = temp_dir("vtk");
    let s = session();
    run(&s, SCENE);
    run(&s, &format!("model export vtk '{}' 7", dir.display()));
    assert!(dir.join("balls_00000007.vtp").exists() && dir.join("walls_00000007.vtp").exists());
}

/// A history plot of a noisy curve that turns back on itself at every
/// point (the settling force of the quickstart looks like this) stays
/// inside its frame: no pixel of the curve's colour lies outside it.
/// (plotters joins a wide polyline with unlimited mitres, which drew long
/// spikes out of the frame, over the axes and off the picture.)
#[test]
fn history_curve_stays_inside_its_frame() {
    use rpfc::output::plot::{plot_xy_pixels, Curve};
    // A zigzag with steep, near-reversing turns and a known range.
    let points: Vec<(f64, f64)> = (0..3000)
        .map(|i| {
            let x = i as f64 * 50.0;
            let y = if i % 2 == 0 {
                -5000.0
            } else {
                -5000.0 + 40.0 * ((i * 7919) % 97) as f64
            };
            (x, y)
        })
        .collect();
    let curves = [Curve {
        label: "bottom_fy".into(),
        points,
    }];
    let (w, h) = (500u32, 350u32);
    let (px, frame) = plot_xy_pixels((w, h), &curves, "settling", "step", "force [N]").unwrap();
    assert!(frame.x0 > 0 && frame.x1 < w as i32 && frame.y0 > 0 && frame.y1 < h as i32);
    // The first curve's colour (31, 119, 180); text and axes are grey or black.
    let bluish = |k: usize| {
        let (r, g, b) = (px[k] as i32, px[k + 1] as i32, px[k + 2] as i32);
        b - r > 60 && b - g > 20
    };
    let (mut inside, mut outside) = (0, 0);
    for y in 0..h as i32 {
        for x in 0..w as i32 {
            let k = 3 * (y as usize * w as usize + x as usize);
            if !bluish(k) {
                continue;
            }
            if x >= frame.x0 && x < frame.x1 && y >= frame.y0 && y < frame.y1 {
                inside += 1;
            } else {
                outside += 1;
            }
        }
    }
    assert!(inside > 1000, "the curve was not drawn ({inside} pixels)");
    assert_eq!(
        outside, 0,
        "{outside} curve pixels outside the frame {frame:?}"
    );
}

/// Tick labels are numbers as a user writes them.
#[test]
fn tick_labels_read_as_written_numbers() {
    use rpfc::output::plot::tick_label;
    let cases = [
        (20000.0, (0.0, 160000.0), "20000"),
        (-7000.0, (-7350.0, 350.0), "-7000"),
        (0.0, (-7350.0, 350.0), "0"),
        (0.5, (0.0, 1.0), "0.5"),
        (0.1 + 0.2, (0.0, 1.0), "0.3"),
        (1e-17, (-1.0, 1.0), "0"),
        (-0.25, (-1.0, 1.0), "-0.25"),
        (0.0025, (0.0, 0.01), "0.0025"),
        (1e-4, (0.0, 5e-4), "1e-4"),
        (2.5e-5, (0.0, 1e-4), "2.5e-5"),
        (1.5e6, (0.0, 4e6), "1.5e6"),
        (3e9, (0.0, 1e10), "3e9"),
        (12.0, (10.0, 14.0), "12"),
    ];
    for (v, r, want) in cases {
        assert_eq!(tick_label(v, r), want, "tick {v} on {r:?}");
    }
}

/// Without a window, a model picture frames the balls (their bounding box
/// with a margin of 4 % of its larger side), not the box of walls around.
#[test]
fn model_picture_frames_the_balls() {
    let s = session();
    run(
        &s,
        "model domain extent -2 2\n\
         wall generate box -1.5 1.5\n\
         ball create radius 0.1 position (-0.5, -1.2)\n\
         ball create radius 0.2 position (0.7, -1.0)\n\
         ball create radius 0.05 position (0.0, -0.6)",
    );
    let w = s.world();
    let all: Vec<usize> = (0..w.balls().len()).collect();
    let (lo, hi) = rpfc::output::plot::frame_of(&w, true, &all).unwrap();
    // Balls span x -0.6..0.9, y -1.3..-0.55: the larger side is 1.5.
    let pad = 0.04 * 1.5;
    for (got, want) in [
        (lo.x, -0.6 - pad),
        (lo.y, -1.3 - pad),
        (hi.x, 0.9 + pad),
        (hi.y, -0.55 + pad),
    ] {
        assert!((got - want).abs() < 1e-12, "frame {lo:?} {hi:?}");
    }
    // Only one ball selected: its own box.
    let (lo, hi) = rpfc::output::plot::frame_of(&w, true, &[2]).unwrap();
    assert!((lo.x + 0.05 + 0.004).abs() < 1e-12 && (hi.y + 0.55 - 0.004).abs() < 1e-12);
    // No balls: the walls' box.
    let (lo, hi) = rpfc::output::plot::frame_of(&w, true, &[]).unwrap();
    assert!((lo.x + 1.5 + 0.12).abs() < 1e-12 && (hi.y - 1.5 - 0.12).abs() < 1e-12);
    assert!(rpfc::output::plot::frame_of(&w, false, &[]).is_err());
}

/// The fill colours of the `<circle>` elements of an SVG written by plotters.
fn circle_fills(svg: &str) -> Vec<(u8, u8, u8)> {
    svg.split("<circle")
        .skip(1)
        .filter_map(|c| {
            let c = &c[..c.find('>')?];
            let k = c.find("fill=\"#")? + 7;
            let hex = |a: usize| u8::from_str_radix(&c[k + a..k + a + 2], 16).ok();
            Some((hex(0)?, hex(2)?, hex(4)?))
        })
        .collect()
}

/// With the force network drawn, the discs are light (the chains, dark
/// red, stand out over them) and a legend relates the line width to |F|;
/// without it they keep their full colour and there is no legend.
#[test]
fn force_chains_stand_out_over_light_discs() {
    let dir = temp_dir("pic");
    let s = session();
    run(&s, SCENE);
    run(&s, "model gravity 0 -9.81\nmodel cycle 3000");
    let with = dir.join("net.svg");
    let without = dir.join("plain.svg");
    run(
        &s,
        &format!(
            "plot model file '{}' contacts force\nplot model file '{}'",
            with.display(),
            without.display()
        ),
    );
    let net = std::fs::read_to_string(&with).unwrap();
    let plain = std::fs::read_to_string(&without).unwrap();
    let light = |c: &(u8, u8, u8)| c.0.min(c.1).min(c.2) >= 150;
    let fills = circle_fills(&net);
    assert!(fills.len() >= 120, "discs drawn: {}", fills.len());
    assert!(fills.iter().all(light), "a dark disc under the network");
    assert!(net.contains("#960000"), "no compression segments");
    assert!(net.contains("|F| [N]"), "no force legend");
    let plain_fills = circle_fills(&plain);
    assert!(
        plain_fills.iter().any(|c| !light(c)),
        "plain discs should keep their colour"
    );
    assert!(!plain.contains("|F| [N]"));
}
