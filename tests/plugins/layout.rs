//! The v1 C ABI: `rpfc_plugin.h` as the C compiler sees it (every struct's
//! size, alignment, fields' offsets and sizes, and every constant) against
//! the `rpfc_plugin` Rust types; the header also compiles as C++17, and the
//! C example warning-free as C11 and C++17.

use crate::common::temp_dir;
use crate::support::{cc, must, root};
use std::process::Command;

/// Size of a field, from a projection `|x: &T| &x.f`.
fn field_size<T, F>(_f: impl Fn(&T) -> &F) -> usize {
    std::mem::size_of::<F>()
}

/// `(key, value)` rows of a struct's layout: `sizeof T`, `alignof T`, then
/// `T.f` (offset) and `sizeof T.f` for each field; C names are the Rust
/// ones without a trailing `_` (`fn_` is `fn`).
macro_rules! layout {
    ($t:ty, $c:literal, [$($f:ident),* $(,)?]) => {{
        let mut v: Vec<(String, usize)> = vec![
            (format!("sizeof {}", $c), std::mem::size_of::<$t>()),
            (format!("alignof {}", $c), std::mem::align_of::<$t>()),
        ];
        $(
            let name = stringify!($f).trim_end_matches('_');
            v.push((format!("{}.{}", $c, name), std::mem::offset_of!($t, $f)));
            v.push((format!("sizeof {}.{}", $c, name), field_size(|x: &$t| &x.$f)));
        )*
        v
    }};
}

/// Sizes, alignments, every field's offset and size of every struct of the
/// v1 ABI, and every constant, as the C compiler sees `rpfc_plugin.h`
/// (a program printing `sizeof`/`_Alignof`/`offsetof`, compiled with
/// `-std=c11 -Wall -Wextra -pedantic -Werror`, which also evaluates the
/// header's `_Static_assert`s) against `size_of`/`offset_of!` of the
/// `rpfc_plugin` types. The C program is generated from the same list, so
/// a field missing on either side fails to compile or to compare. The
/// header also compiles as C++17, and the C example warning-free as C11 and
/// C++17, as `plugins/README.md` claims.
#[test]
fn c_header_layout_matches_the_rust_types() {
    use rpfc_plugin as abi;
    let mut rows = Vec::new();
    rows.extend(layout!(
        abi::PropDesc,
        "rpfc_prop",
        [
            name,
            alias,
            help,
            kind,
            list_max,
            offset,
            read_only,
            inherit,
            flags,
            default_value,
            min,
            max
        ]
    ));
    rows.extend(layout!(
        abi::MethodDesc,
        "rpfc_method",
        [name, help, n_args, reserved, args]
    ));
    rows.extend(layout!(
        abi::FdIn,
        "rpfc_fd_in",
        [
            slots,
            contact_id,
            gap,
            dn,
            ds,
            dtheta,
            dt,
            r1,
            r2,
            m_eff,
            normal,
            point,
            kind,
            was_active,
            can_fail,
            track_energy
        ]
    ));
    rows.extend(layout!(
        abi::FdOut,
        "rpfc_fd_out",
        [fn_, fs, moment, active, events, error, reserved]
    ));
    rows.extend(layout!(
        abi::ModelDesc,
        "rpfc_model",
        [
            struct_size,
            n_slots,
            name,
            help,
            n_props,
            n_methods,
            props,
            methods,
            n_energies,
            n_force_parts,
            energies,
            force_parts,
            n_events,
            reserved,
            events,
            create,
            destroy,
            prop_changed,
            validate,
            check,
            method,
            activity_distance,
            force_displacement,
            deactivate,
            stiffness,
            energy,
            force_part,
            timestep_limit,
            warning,
            creation_distance,
            validate_contact,
            method_gap
        ]
    ));
    rows.extend(layout!(
        abi::PluginDesc,
        "rpfc_plugin",
        [
            abi_version,
            struct_size,
            dim,
            n_models,
            model_size,
            reserved,
            name,
            models
        ]
    ));
    let consts: Vec<(&str, i64)> = vec![
        ("RPFC_ABI_VERSION", abi::ABI_VERSION as i64),
        ("RPFC_DIM", abi::DIM as i64),
        ("RPFC_OK", abi::OK as i64),
        ("RPFC_ERR_VALUE", abi::ERR_VALUE as i64),
        ("RPFC_ERR_PANIC", abi::ERR_PANIC as i64),
        ("RPFC_ERR_FAILED", abi::ERR_FAILED as i64),
        ("RPFC_REAL", abi::kind::REAL as i64),
        ("RPFC_INTEGER", abi::kind::INTEGER as i64),
        ("RPFC_BOOLEAN", abi::kind::BOOLEAN as i64),
        ("RPFC_VECTOR", abi::kind::VECTOR as i64),
        ("RPFC_LIST", abi::kind::LIST as i64),
        ("RPFC_INHERIT_NONE", abi::inherit::NONE as i64),
        ("RPFC_INHERIT_SERIES", abi::inherit::SERIES as i64),
        ("RPFC_INHERIT_MIN", abi::inherit::MIN as i64),
        ("RPFC_PROP_HAS_MIN", abi::PROP_HAS_MIN as i64),
        ("RPFC_PROP_HAS_MAX", abi::PROP_HAS_MAX as i64),
        ("RPFC_EV_SLIP_START", abi::event::SLIP_START as i64),
        ("RPFC_EV_SLIP_END", abi::event::SLIP_END as i64),
        ("RPFC_EV_WARN", abi::event::WARN as i64),
        ("RPFC_EV_ACTIVATED", abi::event::ACTIVATED as i64),
        ("RPFC_EV_CUSTOM0", abi::event::CUSTOM0 as i64),
    ];
    // The C program, generated from the rows.
    let mut src = String::from(
        "#include <stdio.h>\n#include <stddef.h>\n#include \"rpfc_plugin.h\"\nint main(void) {\n",
    );
    for (key, _) in &rows {
        let expr = if let Some(t) = key.strip_prefix("alignof ") {
            format!("_Alignof({t})")
        } else if let Some(tf) = key.strip_prefix("sizeof ") {
            match tf.split_once('.') {
                Some((t, f)) => format!("sizeof(((const {t} *)0)->{f})"),
                None => format!("sizeof({tf})"),
            }
        } else {
            let (t, f) = key.split_once('.').unwrap();
            format!("offsetof({t}, {f})")
        };
        src.push_str(&format!(
            "    printf(\"{key} %zu\\n\", (size_t)({expr}));\n"
        ));
    }
    for (name, _) in &consts {
        src.push_str(&format!(
            "    printf(\"{name} %lld\\n\", (long long)({name}));\n"
        ));
    }
    src.push_str("    printf(\"RPFC_ENTRY_SYMBOL %s\\n\", RPFC_ENTRY_SYMBOL);\n    return 0;\n}\n");
    let dir = temp_dir("layout");
    let c_file = dir.join("layout.c");
    std::fs::write(&c_file, &src).unwrap();
    let exe = dir.join("layout");
    let mut c = Command::new(cc());
    c.current_dir(root())
        .args(["-std=c11", "-Wall", "-Wextra", "-pedantic", "-Werror"])
        .args(["-I", "plugins/api/include", "-o"])
        .arg(&exe)
        .arg(&c_file);
    must(c, "compiling the layout program");
    let out = must(Command::new(&exe), "running the layout program");
    let c_vals: std::collections::BTreeMap<String, String> = out
        .lines()
        .map(|l| {
            let (k, v) = l.rsplit_once(' ').unwrap();
            (k.to_string(), v.to_string())
        })
        .collect();
    let mut compared = 0;
    for (key, want) in &rows {
        let got = c_vals
            .get(key)
            .unwrap_or_else(|| panic!("C printed no {key}"));
        assert_eq!(got, &want.to_string(), "{key}: C {got}, Rust {want}");
        compared += 1;
    }
    for (name, want) in &consts {
        assert_eq!(c_vals[*name], want.to_string(), "{name}");
    }
    let sym = std::str::from_utf8(&abi::ENTRY_SYMBOL[..abi::ENTRY_SYMBOL.len() - 1]).unwrap();
    assert_eq!(c_vals["RPFC_ENTRY_SYMBOL"], sym);
    // The field lists are complete: sorted by offset, each field starts
    // where the previous one ends (up to its alignment, min(size, 8)), and
    // the last one ends, up to the struct's alignment, at its size.
    let get = |k: &str| -> usize { c_vals[k].parse().unwrap() };
    for t in [
        "rpfc_prop",
        "rpfc_method",
        "rpfc_fd_in",
        "rpfc_fd_out",
        "rpfc_model",
        "rpfc_plugin",
    ] {
        let mut fields: Vec<(usize, usize, &str)> = rows
            .iter()
            .filter_map(|(k, _)| k.strip_prefix(&format!("{t}.")))
            .map(|f| (get(&format!("{t}.{f}")), get(&format!("sizeof {t}.{f}")), f))
            .collect();
        fields.sort();
        let up = |x: usize, a: usize| x.div_ceil(a) * a;
        let mut end = 0;
        for &(off, size, f) in &fields {
            assert_eq!(
                off,
                up(end, size.min(8)),
                "{t}.{f}: a field is missing before it"
            );
            end = off + size;
        }
        assert_eq!(
            up(end, get(&format!("alignof {t}"))),
            get(&format!("sizeof {t}")),
            "{t}: a field is missing at its end"
        );
    }
    eprintln!(
        "layout: {compared} sizes/alignments/offsets and {} constants agree",
        consts.len() + 1
    );

    // The header as C++17, and the C example warning-free in both languages.
    let cxx = std::env::var("CXX").unwrap_or_else(|_| "c++".to_string());
    let have_cxx = Command::new(&cxx).arg("--version").output().is_ok();
    if !have_cxx {
        eprintln!("layout: no C++ compiler '{cxx}': the C++ checks are skipped");
    }
    let hdr = dir.join("hdr.cpp");
    std::fs::write(
        &hdr,
        "#include \"rpfc_plugin.h\"\nint main() { return 0; }\n",
    )
    .unwrap();
    let mut c = Command::new(&cxx);
    c.current_dir(root())
        .args(["-std=c++17", "-Wall", "-Wextra", "-Werror", "-fsyntax-only"])
        .args(["-I", "plugins/api/include"])
        .arg(&hdr);
    if have_cxx {
        must(c, "compiling rpfc_plugin.h as C++17");
    }
    let mut c = Command::new(cc());
    c.current_dir(root())
        .args([
            "-std=c11",
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Werror",
            "-fsyntax-only",
        ])
        .args([
            "-I",
            "plugins/api/include",
            "plugins/examples/c-linear/clinear.c",
        ]);
    must(
        c,
        "compiling clinear.c with -Wall -Wextra -pedantic -Werror",
    );
    let mut c = Command::new(&cxx);
    c.current_dir(root())
        .args([
            "-x",
            "c++",
            "-std=c++17",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-fsyntax-only",
        ])
        .args([
            "-I",
            "plugins/api/include",
            "plugins/examples/c-linear/clinear.c",
        ]);
    if have_cxx {
        must(c, "compiling clinear.c as C++17");
    }
}
