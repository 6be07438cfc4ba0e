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
        .contacts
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
