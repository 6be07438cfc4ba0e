/*
 * clinear.c: a linear spring with Coulomb friction as an rpfc contact-model
 * plugin written in C (model `clinear`), using only rpfc_plugin.h. It is
 * the same law as the Rust example plugins/examples/rust-linear (PFC's
 * `linear` model, reference 6.1, without dashpots, rgap or lin_mode):
 *   active while gap <= 0, overlap = -gap;
 *   Fn = kn * overlap (never tension);
 *   Fs <- Fs - c * ks * ds, c = fraction of the step spent in contact on the
 *         step the contact becomes active (-overlap/dn, 1 if negative, at
 *         most 1), else 1;
 *   |Fs| <= fric * Fn (sliding, slip_change events on each transition).
 *
 * Build (from this folder):
 *   Linux: cc -shared -fPIC -O2 -I../../api/include -o libclinear.so clinear.c
 *   macOS: cc -dynamiclib -O2 -I../../api/include -o libclinear.dylib clinear.c
 * (or `make`). Load in rpfc:
 *   program load contactmodelmechanical 'plugins/examples/c-linear/libclinear.so'
 *   contact cmat default model clinear property kn 1e6 ks 1e6 fric 0.5
 *
 * It also compiles as C++ (c++ -x c++ -std=c++17 ...); a C++ model must
 * catch every exception inside each entry point.
 */
#include "rpfc_plugin.h"

/* The slot row of one contact: properties at the offsets of the table
 * below, then state. The read-only property cl_force (two slots: Fn, Fs)
 * is the state itself, as lin_force is in PFC. */
enum {
    S_KN = 0,
    S_KS = 1,
    S_FRIC = 2,
    S_FN = 3,    /* cl_force[0] */
    S_FS = 4,    /* cl_force[1]: the shear force carried between steps */
    S_SLIP = 5,  /* 1 while sliding */
    S_ESLIP = 6, /* slip energy accumulated */
    S_COUNT = 7
};

static double absd(double x) { return x < 0.0 ? -x : x; }

/* No shared parameters: create is NULL and every `inst` is NULL. */

static double cl_activity_distance(void *inst, const double *s)
{
    (void)inst;
    (void)s;
    return 0.0;
}

static void cl_deactivate(void *inst, double *s)
{
    (void)inst;
    s[S_FN] = 0.0; /* forces and sliding reset; eslip stays accumulated */
    s[S_FS] = 0.0;
    s[S_SLIP] = 0.0;
}

/* Called concurrently from several threads, each with different contacts:
 * write only the rows given (in[i].slots) and out[i]. */
static int32_t cl_force_displacement(void *inst, uint32_t n, const rpfc_fd_in *in,
                                     rpfc_fd_out *out, char *msg, uint32_t msg_len)
{
    uint32_t i;
    /* On failure: snprintf(msg, msg_len, "...at contact %llu...", ...), set
     * out[i].error to the code (the host names the first contact whose error
     * is set) and return the code. This law cannot fail. */
    (void)msg;
    (void)msg_len;
    for (i = 0; i < n; ++i) {
        const rpfc_fd_in *c = &in[i];
        rpfc_fd_out *o = &out[i];
        double *s = c->slots;
        double overlap, corr, fnl, trial, fs, fmax;
        int was_slip, slip;

        o->fn = o->fs = o->moment = 0.0;
        o->active = 0;
        o->events = 0;
        o->error = RPFC_OK;
        o->reserved = 0;

        /* The model decides activity on every call. */
        if (c->gap > 0.0) {
            cl_deactivate(inst, s);
            continue;
        }
        overlap = -c->gap;

        /* Fraction of this step spent in contact, on the first active step. */
        corr = 1.0;
        if (!c->was_active && c->dn != 0.0) {
            corr = -overlap / c->dn;
            if (corr < 0.0)
                corr = 1.0;
            if (corr > 1.0)
                corr = 1.0;
        }

        fnl = s[S_KN] * overlap;
        if (fnl < 0.0)
            fnl = 0.0;
        trial = s[S_FS] - corr * s[S_KS] * c->ds;
        fs = trial;
        was_slip = s[S_SLIP] != 0.0;
        slip = 0;
        if (c->can_fail) {
            fmax = s[S_FRIC] * fnl;
            if (absd(trial) > fmax) {
                fs = trial > 0.0 ? fmax : -fmax;
                slip = 1;
            }
        }
        if (slip != was_slip)
            o->events |= slip ? RPFC_EV_SLIP_START : RPFC_EV_SLIP_END;
        /* Slip energy: the shear force times the slip part of the increment. */
        if (c->track_energy && slip && s[S_KS] > 0.0)
            s[S_ESLIP] += absd(fs) * absd(trial - fs) / s[S_KS];

        s[S_FN] = fnl;
        s[S_FS] = fs;
        s[S_SLIP] = slip ? 1.0 : 0.0;
        o->fn = fnl;
        o->fs = fs;
        o->active = 1;
    }
    return RPFC_OK;
}

static void cl_stiffness(void *inst, const double *s, double dt, double *k)
{
    (void)inst;
    (void)dt;
    k[0] = s[S_KN];
    k[1] = s[S_KS];
    k[2] = 0.0;
}

static double half_f2_over_k(double f, double k) { return k > 0.0 ? f * f / (2.0 * k) : 0.0; }

static double cl_energy(void *inst, const double *s, uint32_t idx)
{
    (void)inst;
    switch (idx) {
    case 0: /* estrain */
        return half_f2_over_k(s[S_FN], s[S_KN]) + half_f2_over_k(s[S_FS], s[S_KS]);
    case 1: /* eslip */
        return s[S_ESLIP];
    default:
        return 0.0;
    }
}

/* Positional initializers (designated ones are not C++17). Fields:
 * name, alias, help, kind, list_max, offset, read_only, inherit, flags,
 * default_value, min, max. */
static const rpfc_prop cl_props[] = {
    {"kn", NULL, "normal stiffness [force/length]", RPFC_REAL, 0, S_KN, 0,
     RPFC_INHERIT_SERIES, RPFC_PROP_HAS_MIN, 0.0, 0.0, 0.0},
    {"ks", NULL, "shear stiffness [force/length]", RPFC_REAL, 0, S_KS, 0,
     RPFC_INHERIT_SERIES, RPFC_PROP_HAS_MIN, 0.0, 0.0, 0.0},
    {"fric", NULL, "friction coefficient", RPFC_REAL, 0, S_FRIC, 0,
     RPFC_INHERIT_MIN, RPFC_PROP_HAS_MIN, 0.0, 0.0, 0.0},
    {"cl_force", NULL, "contact force (Fn compression positive, Fs)", RPFC_VECTOR, 0, S_FN, 1,
     RPFC_INHERIT_NONE, 0, 0.0, 0.0, 0.0},
};

static const char *const cl_energies[] = {"estrain", "eslip"};

static const rpfc_model cl_models[] = {{
    sizeof(rpfc_model), /* struct_size */
    S_COUNT,            /* n_slots */
    "clinear",          /* name */
    "clinear: linear spring with Coulomb friction (PFC linear, no dashpots): "
    "active while gap <= 0; Fn = kn*overlap >= 0; Fs -= ks*ds; |Fs| <= fric*Fn. "
    "kn, ks inherit (series), fric inherits (minimum). Example plugin "
    "(plugins/examples/c-linear).",
    sizeof cl_props / sizeof cl_props[0], /* n_props */
    0,                                    /* n_methods */
    cl_props,
    NULL,                                       /* methods */
    sizeof cl_energies / sizeof cl_energies[0], /* n_energies */
    0,                                          /* n_force_parts */
    cl_energies,
    NULL, /* force_parts */
    0,    /* n_events */
    0,    /* reserved */
    NULL, /* events */
    NULL, /* create: no shared instance */
    NULL, /* destroy */
    NULL, /* prop_changed */
    NULL, /* validate */
    NULL, /* check */
    NULL, /* method */
    cl_activity_distance,
    cl_force_displacement,
    cl_deactivate,
    cl_stiffness,
    cl_energy,
    NULL, /* force_part */
    NULL, /* timestep_limit */
    NULL, /* warning */
    NULL, /* creation_distance: activity_distance */
    NULL, /* validate_contact */
    NULL, /* method_gap: method */
}};

static const rpfc_plugin cl_plugin = {
    RPFC_ABI_VERSION,
    sizeof(rpfc_plugin),
    RPFC_DIM,
    sizeof cl_models / sizeof cl_models[0], /* n_models */
    sizeof(rpfc_model),                     /* model_size: the stride of models */
    0,
    "clinear-example",
    cl_models,
};

#ifdef __cplusplus
extern "C" {
#endif
RPFC_EXPORT const rpfc_plugin *rpfc_contact_plugin_v1(void);
#ifdef __cplusplus
}
#endif

RPFC_EXPORT const rpfc_plugin *rpfc_contact_plugin_v1(void) { return &cl_plugin; }
