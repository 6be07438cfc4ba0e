//! Thread-count independence: a `burgerfcap` packing with more than 4096
//! contacts (so the force stage runs in parallel chunks) gives the same
//! state with rayon pools of 1 and 2 threads. (A failing plugin in the
//! parallel force stage is in [`rollback`](crate::rollback).)

use crate::common::{pool, run, session};
use crate::support::{ball_bits, libs, load_line, model_of, packing_box, prop, BUR};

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
            let bridged = (0..w.contacts().len())
                .filter(|&i| model_of(&w, i) == "burgerfcap" && prop(&w, i, "cap_state") == 1.0)
                .count();
            (
                w.state_hash(),
                ball_bits(&w),
                w.contacts().len(),
                w.step(),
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
