//! Contact-model plugins (DESIGN §6; `plugins/README.md`): the v1 C ABI,
//! `program load contactmodelmechanical`, the refusals at load, faulty
//! plugins and the rollback of a failing cycle, save/restore of plugin rows,
//! and the `burgerfcap` liquid bridge–Burgers model against the thesis's
//! formulas (§4.2.2, eqs. 68–73, appendix A).
//!
//! The libraries are built by this test binary itself, once per process
//! (see [`libs`]): the Rust plugins with a nested `cargo build --release` in
//! the separate target dir `target/plugin-build` (the outer cargo holds the
//! lock of `target`), the C example and every case of
//! `plugins/tests/broken/broken.c` with `cc` into a temp dir. The first test
//! that needs them waits for that build (about 0.5 s when the plugin crates
//! are up to date, about 2 s from scratch on 2 cores: they are small and
//! have no dependencies but `rpfc-plugin`); the time is printed on stderr
//! (`cargo test --release --test plugins -- --nocapture`). The whole file
//! runs in about 2 s after that.
//!
//! Every scene is built from command lines a user would type, run through a
//! scripting [`Session`]; expected values are written out here from the
//! formulas (never by calling the plugins' own code).

use common::{pool, run, session};
use support::{ball_bits, libs, load_line, model_of, packing_box, prop, BUR};
mod burgerfcap;
#[path = "../common/mod.rs"]
mod common;
mod layout;
mod like_builtins;
mod loading;
mod rollback;
mod save_restore;
mod support;

// ---------------------------------------------------------------------------
// 9. Threads
// ---------------------------------------------------------------------------

/// A burgerfcap packing (about 3000 balls of 0.3–0.45 mm with bridges,
/// more than 4096 contacts, so the force stage runs in parallel chunks) gives the
/// same state hash, ball bits and contact count with rayon pools of 1 and
/// 2 threads (`stage_forces` sums per body in contact order).
#[test]
fn burgerfcap_packing_is_independent_of_the_thread_count() {
    let lib = load_line(&libs().burgerfcap);
    let go = |n: usize| {
        pool(n).install(|| {
            let s = session();
            run(
                &s,
                &(packing_box(
                    &lib,
                    &format!("contact cmat default model burgerfcap property {BUR} cap_phi 0.05 cap_sten 0.5"),
                ) + "\nmodel cycle 100"),
            );
            let w = s.world();
            let bridged = (0..w.contacts.len())
                .filter(|&i| model_of(&w, i) == "burgerfcap" && prop(&w, i, "cap_state") == 1.0)
                .count();
            (
                w.state_hash(),
                ball_bits(&w),
                w.contacts.len(),
                w.step,
                bridged,
            )
        })
    };
    let one = go(1);
    assert!(one.2 > 4096, "only {} contacts: not parallel", one.2);
    assert_eq!(one.3, 100);
    assert!(one.4 > 0, "no bridges");
    let two = go(2);
    assert_eq!(two.2, one.2, "2 threads: contact count differs");
    assert!(two.1 == one.1, "2 threads: balls differ");
    assert_eq!(two.0, one.0, "2 threads: state hash differs");
    eprintln!(
        "threads: {} balls, {} contacts ({} bridged), hash {:x} with 1 and 2 threads",
        one.1.len(),
        one.2,
        one.4,
        one.0
    );
}
