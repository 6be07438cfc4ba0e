//! Save and restore with plugin rows: a run with `rlinear` or `burgerfcap`
//! (liquid bridges across gaps) saved mid-way, restored in a fresh session
//! after `program load` (also with other plugins loaded first, so model ids
//! are remapped by name) and continued is bit-identical to the
//! uninterrupted run; without the plugin, or with a library whose model
//! row has another size, `model restore` is refused and the model is
//! unchanged.

use crate::common::{assert_has, cmd, cmd_err, run, session, temp_dir};
use crate::support::{
    ball_bits, canon, custom_plugin_named, libs, load_line, model_of, prop, two_disc_force, BUR,
};
use rpfc::script::Session;
use std::path::{Path, PathBuf};

/// Balls (radius 1–1.5 mm, porosity 0.3) settling under gravity in a box
/// of 4 cm with the CMAT line `cmat`; `load` lines first.
fn packing(load: &str, cmat: &str) -> Session {
    let s = session();
    run(
        &s,
        &format!(
            "{load}
model new
model domain extent -0.021 0.021
model random 7
wall generate box -0.02 0.02
model gravity 0 -9.81
{cmat}
ball distribute porosity 0.3 radius 1e-3 1.5e-3 box -0.02 0.02
ball attribute density 2650 damp 0.7"
        ),
    );
    s
}

/// Saved mid-run, restored in a fresh session after `program load` of the
/// same library and continued: bit-identical (`state_hash`, step) to the
/// uninterrupted run, also when other plugins were loaded first (model ids
/// are remapped by name: the restored contacts carry the right model).
/// Without the plugin, `model restore` is an error naming the model, the
/// plugin and its recorded file, and the session's model is unchanged.
fn save_restore_case(
    tag: &str,
    lib: &Path,
    model: &str,
    plugin: &str,
    cmat: &str,
    bridged: bool,
) -> PathBuf {
    let l = libs();
    let dir = temp_dir(&format!("save-{tag}"));
    let file = dir.join("mid.p2sav");
    let a = packing(&load_line(lib), cmat);
    cmd(&a, "model cycle 150");
    cmd(&a, &format!("model save '{}'", file.display()));
    let (n_contacts, n_bridges) = {
        let w = a.world();
        let bridges = (0..w.contacts().len())
            .filter(|&i| {
                model_of(&w, i) == model
                    && bridged
                    && prop(&w, i, "cap_state") == 1.0
                    && w.contacts().list[i].gap > 0.0
            })
            .count();
        (w.contacts().len(), bridges)
    };
    if bridged {
        assert!(n_bridges > 0, "{tag}: no bridge across a gap at the save");
    }
    cmd(&a, "model cycle 150");
    let (h_full, step_full, id_a) = {
        let w = a.world();
        (w.state_hash(), w.step(), w.registry().find(model).unwrap())
    };
    assert_eq!(step_full, 300);

    // Same library, fresh session; and other plugins loaded first.
    let others = [&l.faulty, &l.clinear, &l.rlinear, &l.burgerfcap]
        .into_iter()
        .filter(|p| *p != lib)
        .map(|p| load_line(p))
        .collect::<Vec<_>>()
        .join("\n");
    for (what, loads) in [
        ("same order", load_line(lib)),
        (
            "other plugins first",
            format!("{others}\n{}", load_line(lib)),
        ),
    ] {
        let b = session();
        run(&b, &loads);
        cmd(&b, &format!("model restore '{}'", file.display()));
        {
            let w = b.world();
            assert_eq!(w.step(), 150);
            let id = w.registry().find(model).unwrap();
            if what != "same order" {
                assert_ne!(id, id_a, "{tag}: the test must change the model id");
            }
            let mine = w
                .contacts()
                .list
                .iter()
                .filter(|c| c.model as usize == id)
                .count();
            assert!(mine > 0, "{tag}, {what}: no contact has model {model}");
        }
        cmd(&b, "model cycle 150");
        let w = b.world();
        assert_eq!(w.step(), 300);
        assert_eq!(
            w.state_hash(),
            h_full,
            "{tag}, {what}: continued run differs"
        );
    }

    // Without the plugin: refused, the session's model unchanged.
    let c = session();
    two_disc_force(&c, "linear", "kn 1e6");
    let (h0, balls0) = {
        let w = c.world();
        (w.state_hash(), ball_bits(&w))
    };
    let e = cmd_err(&c, &format!("model restore '{}'", file.display()));
    let path = canon(lib);
    assert_has(
        &e,
        &[
            &format!("the save uses contact model '{model}' of plugin '{plugin}' (file '{path}'), which is not loaded"),
            &format!("program load contactmodelmechanical '{path}'"),
        ],
    );
    {
        let w = c.world();
        assert_eq!(w.state_hash(), h0);
        assert_eq!(ball_bits(&w), balls0);
        assert_eq!(w.step(), 1);
    }
    cmd(&c, "model cycle 2");
    eprintln!(
        "save/restore {tag}: {n_contacts} contacts at the save ({n_bridges} bridged across a gap); \
         continued runs bit-identical; without the plugin: {e}"
    );
    file
}

/// `rlinear` packing: see [`save_restore_case`]. Also: a library whose
/// model is named `rlinear` but has another row (1 slot instead of 7) is
/// refused by `model restore` (rows are restored slot by slot), and the
/// session's model is unchanged.
#[test]
fn save_restore_with_rlinear_is_bit_identical() {
    let file = save_restore_case(
        "rlinear",
        &libs().rlinear,
        "rlinear",
        "rlinear-example",
        "contact cmat default model rlinear property kn 1e6 ks 1e6 fric 0.5",
        false,
    );
    let fake = custom_plugin_named("COUNT", Some("rlinear"));
    let s = session();
    cmd(&s, &load_line(&fake));
    two_disc_force(&s, "rlinear", "kn 1e6");
    let h0 = s.world().state_hash();
    let e = cmd_err(&s, &format!("model restore '{}'", file.display()));
    assert_has(
        &e,
        &["contact model 'rlinear' now has 1 slots per contact, but the save was made with a version that had 7"],
    );
    assert_eq!(s.world().state_hash(), h0);
}

/// `burgerfcap` packing with liquid bridges (some across gaps at the save):
/// see [`save_restore_case`].
#[test]
fn save_restore_with_burgerfcap_bridges_is_bit_identical() {
    save_restore_case(
        "burgerfcap",
        &libs().burgerfcap,
        "burgerfcap",
        "burgerfcap",
        &format!(
            "contact cmat default model burgerfcap property {BUR} cap_phi 0.05 cap_sten 5 cap_theta 10"
        ),
        true,
    );
}
