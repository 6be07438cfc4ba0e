//! Helpers the plugin suites share: building the plugin libraries, once
//! per test process ([`libs`]), and the `program load` line of one;
//! reading a contact's properties and model; bit-for-bit state comparisons
//! ([`assert_same_state`]); the scenes several suites use (two overlapping
//! discs, the faulty plugin's push, the parallel packing box, the Burgers
//! chains [`BUR`]); and a test plugin in C ([`CUSTOM_C`]) for the cases
//! `plugins/tests/broken/broken.c` does not build.

use crate::common::{run, session, temp_dir};
use rpfc::contact_models::{find_prop, PropValue};
use rpfc::model::contact::ContactKind;
use rpfc::model::World;
use rpfc::script::Session;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::Instant;

// ---------------------------------------------------------------------------
// Building the libraries
// ---------------------------------------------------------------------------

/// The defects of `plugins/tests/broken/broken.c` (`-DBROKEN_<CASE>`).
pub const BROKEN_CASES: [&str; 8] = [
    "NO_SYMBOL",
    "ABI_VERSION",
    "DIM",
    "DUPLICATE",
    "MALFORMED_NULL_NAME",
    "MALFORMED_SIZE",
    "NO_FD",
    "TWO_SAME",
];

/// Paths of the built plugin libraries (absolute).
pub struct Libs {
    pub rlinear: PathBuf,
    pub faulty: PathBuf,
    pub burgerfcap: PathBuf,
    pub clinear: PathBuf,
    /// `broken.c` built without a defect (model `broken_ok`).
    pub broken_ok: PathBuf,
    /// One library per [`BROKEN_CASES`] entry, in that order.
    pub broken: Vec<PathBuf>,
}

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `lib<name>.so` (the platform's spelling).
pub fn dll(name: &str) -> String {
    format!(
        "{}{name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

pub fn cc() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".to_string())
}

/// Runs a command; panics with its output when it fails.
pub fn must(mut c: Command, what: &str) -> String {
    let out = c
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run {c:?}: {e}"));
    if !out.status.success() {
        panic!(
            "{what} failed ({}):\n{}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `cc -std=c11 -O2 -shared -fPIC -I plugins/api/include [defs] -o out src`.
fn compile_c_library(src: &str, out: &Path, defs: &[String]) {
    let mut c = Command::new(cc());
    c.current_dir(root()).args(["-std=c11", "-O2"]);
    if cfg!(target_os = "macos") {
        c.arg("-dynamiclib");
    } else {
        c.args(["-shared", "-fPIC"]);
    }
    c.args(["-I", "plugins/api/include"])
        .args(defs)
        .arg("-o")
        .arg(out)
        .arg(src);
    must(c, &format!("compiling {src} {defs:?}"));
}

/// The libraries, built once per test process.
pub fn libs() -> &'static Libs {
    static LIBS: OnceLock<Libs> = OnceLock::new();
    LIBS.get_or_init(|| {
        let t0 = Instant::now();
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .map(|p| if p.is_relative() { root().join(p) } else { p })
            .unwrap_or_else(|| root().join("target"))
            .join("plugin-build");
        let cargo = Command::new(env!("CARGO"))
            .current_dir(root())
            .args([
                "build",
                "--release",
                "-p",
                "rpfc-example-linear",
                "-p",
                "rpfc-test-faulty",
                "-p",
                "burgerfcap",
                "--target-dir",
            ])
            .arg(&target)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("cannot start cargo");
        // The C libraries build while cargo runs.
        let dir = temp_dir("plugin-libs");
        let clinear = dir.join(dll("clinear"));
        compile_c_library("plugins/examples/c-linear/clinear.c", &clinear, &[]);
        let broken_ok = dir.join(dll("broken_ok"));
        compile_c_library("plugins/tests/broken/broken.c", &broken_ok, &[]);
        let broken: Vec<PathBuf> = BROKEN_CASES
            .iter()
            .map(|case| {
                let p = dir.join(dll(&format!("broken_{}", case.to_lowercase())));
                compile_c_library(
                    "plugins/tests/broken/broken.c",
                    &p,
                    &[format!("-DBROKEN_{case}")],
                );
                p
            })
            .collect();
        let out = cargo.wait_with_output().expect("cargo did not finish");
        if !out.status.success() {
            panic!(
                "building the plugin crates failed ({}):\n{}",
                out.status,
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let rel = target.join("release");
        let libs = Libs {
            rlinear: rel.join(dll("rlinear")),
            faulty: rel.join(dll("faulty")),
            burgerfcap: rel.join(dll("burgerfcap")),
            clinear,
            broken_ok,
            broken,
        };
        for p in [&libs.rlinear, &libs.faulty, &libs.burgerfcap] {
            assert!(p.is_file(), "cargo built no {}", p.display());
        }
        eprintln!(
            "plugin libraries built in {:.1} s (cargo: {}, C: {})",
            t0.elapsed().as_secs_f64(),
            rel.display(),
            dir.display()
        );
        libs
    })
}

/// `path` canonicalized, as the host records it.
pub fn canon(p: &Path) -> String {
    std::fs::canonicalize(p).unwrap().display().to_string()
}

/// `program load contactmodelmechanical 'path'`.
pub fn load_line(p: &Path) -> String {
    format!("program load contactmodelmechanical '{}'", p.display())
}

// ---------------------------------------------------------------------------
// Reading contacts
// ---------------------------------------------------------------------------

/// Property `name` of contact index `i` as a number.
pub fn prop(w: &World, i: usize, name: &str) -> f64 {
    let m = w.registry().get(w.contacts().list[i].model as usize).get();
    let pi = find_prop(m.props(), name)
        .unwrap_or_else(|| panic!("model {} has no property {name}", m.name()));
    match m.get_prop(w.contacts().row(i), pi) {
        PropValue::Real(x) => x,
        PropValue::Int(k) => k as f64,
        PropValue::Bool(b) => b as u8 as f64,
        v => panic!("{name} is {v:?}"),
    }
}

/// Model name of contact index `i`.
pub fn model_of(w: &World, i: usize) -> &'static str {
    w.registry()
        .get(w.contacts().list[i].model as usize)
        .get()
        .name()
}

/// Index of the contact between balls with ids `a` and `b`.
pub fn bb_contact(w: &World, a: u64, b: u64) -> Option<usize> {
    w.contacts().list.iter().position(|c| {
        c.kind == ContactKind::BallBall && {
            let (x, y) = (w.balls().id[c.e1 as usize], w.balls().id[c.e2 as usize]);
            (x, y) == (a, b) || (x, y) == (b, a)
        }
    })
}

// ---------------------------------------------------------------------------
// State comparisons
// ---------------------------------------------------------------------------

/// Ball state bits (id, pos, vel, spin), in storage order.
pub fn ball_bits(w: &World) -> Vec<[u64; 6]> {
    let b = &w.balls();
    (0..b.len())
        .map(|i| {
            [
                b.id[i],
                b.pos[i].x.to_bits(),
                b.pos[i].y.to_bits(),
                b.vel[i].x.to_bits(),
                b.vel[i].y.to_bits(),
                b.spin[i].to_bits(),
            ]
        })
        .collect()
}

/// Contact bits: key, active, gap, forces, and the whole row.
fn contact_bits(w: &World) -> Vec<(u64, bool, [u64; 5], Vec<u64>)> {
    w.contacts()
        .list
        .iter()
        .enumerate()
        .map(|(i, c)| {
            (
                c.id,
                c.active,
                [
                    c.gap.to_bits(),
                    c.fn_.to_bits(),
                    c.fs.to_bits(),
                    c.force().x.to_bits(),
                    c.force().y.to_bits(),
                ],
                w.contacts().row(i).iter().map(|v| v.to_bits()).collect(),
            )
        })
        .collect()
}

/// Asserts that two worlds hold the same cycle state, bit for bit.
pub fn assert_same_state(got: &World, want: &World, what: &str) {
    assert_eq!(got.step(), want.step(), "{what}: step");
    assert_eq!(got.time().to_bits(), want.time().to_bits(), "{what}: time");
    assert_eq!(got.dt().to_bits(), want.dt().to_bits(), "{what}: dt");
    assert_eq!(ball_bits(got), ball_bits(want), "{what}: balls");
    let fc = |w: &World| -> Vec<(u64, u64)> {
        w.balls()
            .force_contact
            .iter()
            .map(|f| (f.x.to_bits(), f.y.to_bits()))
            .collect()
    };
    assert_eq!(fc(got), fc(want), "{what}: ball contact forces");
    assert_eq!(contact_bits(got), contact_bits(want), "{what}: contacts");
    assert_eq!(got.state_hash(), want.state_hash(), "{what}: state hash");
}

// ---------------------------------------------------------------------------
// Scenes
// ---------------------------------------------------------------------------

/// Burgers chains of the `burgerfcap`/`burger` scenes (normal Maxwell time
/// 1 ms, Kelvin time 0.4 ms), fric 0.3.
pub const BUR: &str = "bur_knk 5e5 bur_cnk 2e2 bur_knm 1e6 bur_cnm 1e3 bur_ksk 2.5e5 bur_csk 1e2 bur_ksm 5e5 bur_csm 5e2 fric 0.3";

/// Two fixed discs overlapping by 1e-3 with the default model `model`
/// (`props`), one cycle: returns the contact's Fn (kn·overlap).
pub fn two_disc_force(s: &Session, model: &str, props: &str) -> f64 {
    run(
        s,
        &format!(
            "model new
model domain extent -1 1
contact cmat default model {model} property {props}
ball create id 1 radius 0.1 position (-0.1,0)
ball create id 2 radius 0.1 position (0.099,0)
ball attribute density 1000
ball fix velocity spin
model cycle 1"
        ),
    );
    s.world().contacts().list[0].fn_
}

/// Ball 2 (fixed velocity, −0.05 m/s along x, 5e-6 per 1e-4 s step) pushes
/// the free ball 1 (radius 0.1, density 1000) from a gap of 1e-5; ball 3
/// flies free elsewhere under gravity. Model `model` of the faulty plugin,
/// kn 1e6, trigger 5e-5: the overlap passes the trigger after ~13 cycles.
pub fn faulty_scene(model: &str) -> Session {
    faulty_scene_at(model, "model domain extent -1 1", 0.20001)
}

/// [`faulty_scene`] with another domain command and ball 2 at `x2`.
pub fn faulty_scene_at(model: &str, domain: &str, x2: f64) -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "{}
model new
{domain}
model gravity 0 -9.81
model mechanical timestep fix 1e-4
contact cmat default model {model} property kn 1e6 trigger 5e-5
ball create id 1 radius 0.1 position (0,0)
ball create id 2 radius 0.1 position ({x2},0)
ball create id 3 radius 0.05 position (-0.5,0.5)
ball attribute density 1000
ball fix velocity spin range id 2
ball attribute velocity-x -0.05 range id 2
ball attribute velocity (0.3,-0.2) spin 1 range id 3",
            load_line(&libs().faulty)
        ),
    );
    s
}

/// A box of 4 cm with about 3000 balls of 0.3–0.45 mm (porosity 0.16,
/// density 2650, local damping 0.7, gravity) and the CMAT line `cmat`;
/// `load` lines first. More than 4096 contacts once detected, so the force
/// stage runs in parallel chunks.
pub fn packing_box(load: &str, cmat: &str) -> String {
    format!(
        "{load}
model new
model domain extent -0.021 0.021
wall generate box -0.02 0.02
model gravity 0 -9.81
{cmat}
ball distribute porosity 0.16 radius 0.3e-3 0.45e-3 box -0.02 0.02
ball attribute density 2650 damp 0.7"
    )
}

// ---------------------------------------------------------------------------
// A test plugin in C for the cases `broken.c` does not build
// ---------------------------------------------------------------------------

/// A C plugin for the cases `broken.c` does not build (`-DCASE_<X>`):
/// `COUNT` counts `create`/`destroy` calls (exported as
/// `rpfc_test_creates`/`rpfc_test_destroys`); `CREATE_NULL`'s create
/// returns NULL; `DESC_NULL`'s entry function returns NULL; `NO_MODELS`
/// has `n_models` 0; `V10` is a plugin built against version 1's first
/// header: `rpfc_model` without the `warning` field appended later
/// (`struct_size` and `model_size` = offsetof(rpfc_model, warning), the
/// descriptor copied into a zero-filled buffer).
pub const CUSTOM_C: &str = r#"
#include <string.h>
#include "rpfc_plugin.h"
#ifndef MODEL_NAME
#define MODEL_NAME "custom_" CASE
#endif
static int creates, destroys, the_instance;
RPFC_EXPORT int rpfc_test_creates(void);
RPFC_EXPORT int rpfc_test_destroys(void);
int rpfc_test_creates(void) { return creates; }
int rpfc_test_destroys(void) { return destroys; }
static void *c_create(void) {
    ++creates;
#if defined(CASE_CREATE_NULL)
    return NULL;
#else
    return &the_instance;
#endif
}
static void c_destroy(void *inst) { (void)inst; ++destroys; }
static double c_activity(void *inst, const double *s) { (void)inst; (void)s; return 0.0; }
static int32_t c_fd(void *inst, uint32_t n, const rpfc_fd_in *in, rpfc_fd_out *out, char *msg, uint32_t len) {
    uint32_t i;
    (void)msg; (void)len;
    if (inst != &the_instance) return RPFC_ERR_FAILED;
    for (i = 0; i < n; ++i) {
        double ov = -in[i].gap;
        memset(&out[i], 0, sizeof out[i]);
        out[i].active = ov >= 0.0;
        out[i].fn = ov >= 0.0 ? in[i].slots[0] * ov : 0.0;
    }
    return RPFC_OK;
}
static void c_stiffness(void *inst, const double *s, double dt, double *k) {
    (void)inst; (void)dt; k[0] = s[0]; k[1] = 0.0; k[2] = 0.0;
}
static const rpfc_prop c_props[] = {
    {"kn", NULL, "normal stiffness", RPFC_REAL, 0, 0, 0, RPFC_INHERIT_NONE, RPFC_PROP_HAS_MIN, 0.0, 0.0, 0.0},
};
static const rpfc_model c_models[] = {{
    sizeof(rpfc_model), 1, MODEL_NAME, "test plugin written by tests/plugins/support.rs", 1, 0, c_props, NULL,
    0, 0, NULL, NULL, 0, 0, NULL, c_create, c_destroy, NULL, NULL, NULL, NULL,
    c_activity, c_fd, NULL, c_stiffness, NULL, NULL, NULL, NULL,
}};
static const rpfc_plugin c_plugin = {
    RPFC_ABI_VERSION, sizeof(rpfc_plugin), RPFC_DIM,
#if defined(CASE_NO_MODELS)
    0,
#else
    1,
#endif
    sizeof(rpfc_model), 0, "custom-" CASE, c_models,
};
#if defined(CASE_V10)
static union { rpfc_model m; unsigned char b[2 * sizeof(rpfc_model)]; } v10;
static rpfc_plugin v10_plugin;
#endif
RPFC_EXPORT const rpfc_plugin *rpfc_contact_plugin_v1(void);
const rpfc_plugin *rpfc_contact_plugin_v1(void) {
#if defined(CASE_DESC_NULL)
    return NULL;
#elif defined(CASE_V10)
    memcpy(v10.b, &c_models[0], offsetof(rpfc_model, warning));
    v10.m.struct_size = (uint32_t)offsetof(rpfc_model, warning);
    v10_plugin = c_plugin;
    v10_plugin.model_size = (uint32_t)offsetof(rpfc_model, warning);
    v10_plugin.models = &v10.m;
    return &v10_plugin;
#else
    return &c_plugin;
#endif
}
"#;

/// Builds [`CUSTOM_C`] for `case` into a fresh temp dir.
pub fn custom_plugin(case: &str) -> PathBuf {
    custom_plugin_named(case, None)
}

/// [`custom_plugin`] with the model named `name` instead of `custom_<case>`.
pub fn custom_plugin_named(case: &str, name: Option<&str>) -> PathBuf {
    let dir = temp_dir(&format!("custom-{}", case.to_lowercase()));
    let src = dir.join("custom.c");
    std::fs::write(&src, CUSTOM_C).unwrap();
    let out = dir.join(dll(&format!("custom_{}", case.to_lowercase())));
    compile_c_library(
        src.to_str().unwrap(),
        &out,
        &[
            format!("-DCASE_{case}"),
            format!("-DCASE=\"{}\"", case.to_lowercase()),
            name.map(|n| format!("-DMODEL_NAME=\"{n}\""))
                .unwrap_or_else(|| "-DCUSTOM".into()),
        ],
    );
    out
}
