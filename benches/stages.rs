//! Micro-benchmarks of the cycle's stages on the peer bench bed (10 000
//! settled discs, benches/data): the contact search, the force stage per
//! contact model on the same contacts, the law of motion, and a
//! measurement circle. `cargo bench --bench stages`; CI only compiles
//! them (timings are never asserted). Each bench sets the scene up once
//! with PFC commands and times one call of a stage.

use rpfc::script::{Options, Session};

fn main() {
    divan::main();
}

/// The settled bed with `cmat`'s contact model, after 20 cycles (contacts
/// found and loaded).
fn bed(cmat: &str) -> Session {
    let s = Session::new(Options {
        quiet: true,
        ..Default::default()
    });
    let bed = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/benches/data/settled-base-n10000.xyr"
    );
    let src = format!(
        "model new\n\
         model domain extent 0 0.21 -0.01 0.26 condition periodic stop\n\
         {cmat}\n\
         wall create vertices -0.01 0 0.22 0\n\
         wall create vertices 0.22 0.25 -0.01 0.25\n\
         ball import file '{bed}'\n\
         ball attribute density 2650\n\
         model gravity 0 -9.81\n\
         model mechanical timestep fix 5e-6\n\
         measure create id 1 position 0.105 0.05 radius 0.03\n\
         model cycle 20"
    );
    s.run_source(&src, "bench", false).expect("bench scene");
    s
}

const LINEAR: &str =
    "contact cmat default model linear property kn 1e6 ks 2.857e5 fric 0.5 dp_nratio 0.3";

/// Contact search from scratch (the grid, the pairs, the merge).
#[divan::bench]
fn search(b: divan::Bencher) {
    let s = bed(LINEAR);
    let mut w = s.world();
    b.bench_local(|| w.run_search().expect("search"));
}

/// The force stage (laws and per-body sums) with each built-in model on
/// the same contacts.
#[divan::bench(args = ["linear", "hooke", "burger", "burger bur_scheme 1", "hertz"])]
fn forces(b: divan::Bencher, model: &str) {
    let cmat = match model {
        "linear" => LINEAR.to_string(),
        "hooke" => "contact cmat default model hooke property kn 1e6 ks 2.857e5 \
                    gamma_n 1e4 gamma_s 5e3 fric 0.5"
            .to_string(),
        "hertz" => "contact cmat default model hertz property hz_shear 1e8 hz_poiss 0.25 \
                    fric 0.5 dp_nratio 0.3"
            .to_string(),
        burger => format!(
            "contact cmat default model burger property bur_knk 1e6 bur_ksk 1e6 \
             bur_cnk 10 bur_csk 10 bur_knm 1e6 bur_ksm 1e6 bur_cnm 1e3 bur_csm 1e3 bur_fric 0.5{}",
            burger.strip_prefix("burger").unwrap_or("")
        ),
    };
    let s = bed(&cmat);
    let mut w = s.world();
    b.bench_local(|| w.stage_forces().expect("forces"));
}

/// The law of motion and the domain conditions.
#[divan::bench]
fn motion(b: divan::Bencher) {
    let s = bed(LINEAR);
    let mut w = s.world();
    b.bench_local(|| w.stage_motion());
}

/// Porosity and stress of a measurement circle.
#[divan::bench]
fn measure(b: divan::Bencher) {
    let s = bed(LINEAR);
    let w = s.world();
    let m = &w.measures()[0];
    b.bench_local(|| (m.porosity(&w), m.stress(&w)));
}
