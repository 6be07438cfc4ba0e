//! The hot loops are compiled twice, for x86-64 as is and with AVX2, and
//! chosen at run time (`rpfc::platform::avx2`). Both builds must give the
//! same bits: the same scenes run by the binary with `RPFC_SIMD=off` and
//! without give byte-identical ball exports and contact lists, for each
//! built-in law the peer and the thesis scenes use, on one thread and two.
//! On a processor without AVX2 both runs take the same path and the test
//! says so.

use std::path::Path;
use std::process::Command;

/// Periodic in x, walls below and above, discs settling onto the floor:
/// ball–ball and ball–facet contacts, sliding, contacts opening and
/// closing, balls crossing the period. `MODEL` is replaced by the
/// contact model and its properties.
const SCENE: &str = r#"
model new
model domain extent 0 0.04 -0.01 0.05 condition periodic stop
model random 11
contact cmat default model MODEL
wall create vertices -0.01 0 0.05 0
wall create vertices 0.05 0.04 -0.01 0.04
ball generate number 400 radius 0.0007 0.0012 box 0 0.04 0 0.035
ball attribute density 2650
model gravity 0 -9.81
model mechanical timestep fix 5e-6
model cycle 20000
ball attribute velocity-x 0.05
model cycle 400
ball export file 'OUT/balls.txt'
"#;

const MODELS: &[(&str, &str)] = &[
    (
        "hooke",
        "hooke property kn 1e6 ks 2.857e5 gamma_n 1e4 gamma_s 5e3 fric 0.5",
    ),
    (
        "linear",
        "linear property kn 1e6 ks 5e5 fric 0.3 dp_nratio 0.3 dp_sratio 0.2",
    ),
    (
        "burger",
        "burger property bur_knk 5e5 bur_cnk 1e3 bur_knm 1e6 bur_cnm 1e4 bur_ksk 2e5 bur_csk 1e3 bur_ksm 4e5 bur_csm 1e4 fric 0.5",
    ),
];

/// Runs the scene with `model` on `threads` threads, the AVX2 build allowed
/// or not; returns the ball export and the printed contact list.
fn run(dir: &Path, model: &str, threads: u32, simd: bool) -> (String, String) {
    let out = dir.join(format!("{}-{threads}-{simd}", &model[..5]));
    std::fs::create_dir_all(&out).unwrap();
    let script = SCENE
        .replace("MODEL", model)
        .replace("OUT", &out.display().to_string())
        + "contact list\n";
    let file = out.join("scene.p2dat");
    std::fs::write(&file, script).unwrap();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_rpfc"));
    cmd.arg(&file).arg("--threads").arg(threads.to_string());
    if simd {
        cmd.env_remove("RPFC_SIMD");
    } else {
        cmd.env("RPFC_SIMD", "off");
    }
    let o = cmd.output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{model}: {}\n{stdout}",
        String::from_utf8_lossy(&o.stderr)
    );
    let balls = std::fs::read_to_string(out.join("balls.txt")).unwrap();
    (balls, stdout)
}

#[test]
fn the_avx2_build_gives_the_same_bits_as_the_baseline_one() {
    #[cfg(target_arch = "x86_64")]
    let has = std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    let has = false;
    if !has {
        eprintln!("no AVX2 on this processor: both runs take the baseline build");
    }
    let dir = std::env::temp_dir().join(format!("rpfc-simd-{}", std::process::id()));
    for (name, model) in MODELS {
        for threads in [1, 2] {
            let (a, la) = run(&dir, model, threads, true);
            let (b, lb) = run(&dir, model, threads, false);
            // The scene is not trivial: contacts were found and balls moved.
            assert!(a.lines().count() > 250, "{name}: export too short");
            let touching = la.matches(" true ").count();
            assert!(touching > 200, "{name}: {touching} active contacts\n{la}");
            assert!(a == b, "{name}, {threads} thread(s): ball exports differ");
            assert!(
                la == lb,
                "{name}, {threads} thread(s): contact lists differ"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
