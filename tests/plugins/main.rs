//! Contact-model plugins (DESIGN §6; `plugins/README.md`), one test binary
//! with a module per suite:
//! * [`layout`]: the v1 C ABI, `rpfc_plugin.h` against the Rust types;
//! * [`loading`]: `program load contactmodelmechanical`, where it looks,
//!   the refusals at load, descriptor edge cases, the first v1 header;
//! * [`like_builtins`]: plugin models working like built-in ones (the
//!   examples against the built-in `linear`, plugin contacts, help, events
//!   to callbacks);
//! * [`rollback`]: faulty plugins and the rollback (or replay) of a failing
//!   cycle;
//! * [`save_restore`]: save/restore of plugin rows;
//! * [`burgerfcap`]: the liquid bridge–Burgers model against the thesis's
//!   formulas (§4.2.2, eqs. 68–73, appendix A) and, without surface
//!   tension, against the built-in `burger`;
//! * [`threads`]: independence of the thread count.
//!
//! The helpers the suites share are in [`support`]; those useful to every
//! integration test in `tests/common/mod.rs`.
//!
//! The libraries are built by this test binary itself, once per process
//! (see [`support::libs`]): the Rust plugins with a nested `cargo build
//! --release` in the separate target dir `target/plugin-build` (the outer
//! cargo holds the lock of `target`), the C example and every case of
//! `plugins/tests/broken/broken.c` with `cc` into a temp dir. The first test
//! that needs them waits for that build (about 0.5 s when the plugin crates
//! are up to date, about 2 s from scratch on 2 cores: they are small and
//! have no dependencies but `rpfc-plugin`); the time is printed on stderr
//! (`cargo test --release --test plugins -- --nocapture`). The whole binary
//! runs in about 2 s after that.
//!
//! Every scene is built from command lines a user would type, run through a
//! scripting [`Session`](rpfc::script::Session); expected values are
//! written out in the tests from the formulas (never by calling the
//! plugins' own code).

#[path = "../common/mod.rs"]
mod common;
mod support;

mod burgerfcap;
mod layout;
mod like_builtins;
mod loading;
mod rollback;
mod save_restore;
mod threads;
