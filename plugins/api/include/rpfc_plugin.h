/*
 * rpfc_plugin.h: contact-model plugins for rpfc, ABI version 1 (2D).
 *
 * A plugin is a shared library exporting
 *     const rpfc_plugin *rpfc_contact_plugin_v1(void);
 * which returns a static descriptor: ABI version, dimension, struct sizes
 * (later versions append fields; the host reads what both sides know) and
 * one rpfc_model per contact model.
 *
 * Ownership: per-contact properties and state live in the host, in a row of
 * n_slots doubles per contact (properties at the offsets of the property
 * table, then the model's state). The host stores, checks, saves, restores
 * and copies rows; the model instance (from create) holds only what all its
 * contacts share and must not change while cycling.
 *
 * Threading: force_displacement is called concurrently from several
 * threads, each with different contacts, on the same instance; it may write
 * only the rows it is given and its outputs. Every other entry point is
 * called from one thread at a time.
 *
 * Errors: return RPFC_OK or an error code and write a message into the
 * buffer given. C++ authors must catch every exception inside each entry
 * point (an exception crossing the boundary is undefined behaviour).
 *
 * This header mirrors plugins/api/src/lib.rs field for field; the
 * _Static_asserts below and a Rust test check the same sizes and offsets.
 */
#ifndef RPFC_PLUGIN_H
#define RPFC_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RPFC_ABI_VERSION 1u
#define RPFC_DIM 2u
#define RPFC_ENTRY_SYMBOL "rpfc_contact_plugin_v1"

#if defined(_WIN32)
#define RPFC_EXPORT __declspec(dllexport)
#else
#define RPFC_EXPORT __attribute__((visibility("default")))
#endif

/* Error codes. */
#define RPFC_OK 0
#define RPFC_ERR_VALUE 1  /* a property, argument or state value is invalid */
#define RPFC_ERR_PANIC 2  /* an exception or panic was caught */
#define RPFC_ERR_FAILED 3 /* any other failure */

/* Property kinds. */
#define RPFC_REAL 0u
#define RPFC_INTEGER 1u
#define RPFC_BOOLEAN 2u
#define RPFC_VECTOR 3u /* two slots */
#define RPFC_LIST 4u   /* a count slot, then list_max value slots */

/* Inheritance rules (surface properties of the two ends). */
#define RPFC_INHERIT_NONE 0u
#define RPFC_INHERIT_SERIES 1u /* k1 k2 / (k1 + k2) */
#define RPFC_INHERIT_MIN 2u    /* the smaller, negatives clipped to 0 */

/* rpfc_prop.flags */
#define RPFC_PROP_HAS_MIN 1u
#define RPFC_PROP_HAS_MAX 2u

/* Event bits of rpfc_fd_out.events. */
#define RPFC_EV_SLIP_START 1u  /* slip_change, value 0 */
#define RPFC_EV_SLIP_END 2u    /* slip_change, value 1 */
#define RPFC_EV_WARN 0x40u       /* advice for the user: the host calls `warning` once per model */
#define RPFC_EV_ACTIVATED 0x80u  /* set by the host when a contact became active; ignored from plugins */
#define RPFC_EV_CUSTOM0 (1u << 8) /* RPFC_EV_CUSTOM0 << k: the model's events[k] */

typedef struct rpfc_prop {
    const char *name;  /* as typed, matched case-insensitively */
    const char *alias; /* another accepted spelling, or NULL */
    const char *help;  /* one line for `help`, or NULL */
    uint32_t kind;     /* RPFC_REAL ... RPFC_LIST */
    uint32_t list_max; /* RPFC_LIST: most values */
    uint32_t offset;   /* first slot of the value in the row */
    uint32_t read_only;
    uint32_t inherit; /* RPFC_INHERIT_* */
    uint32_t flags;   /* RPFC_PROP_HAS_MIN | RPFC_PROP_HAS_MAX */
    double default_value;
    double min;
    double max;
} rpfc_prop;

typedef struct rpfc_method {
    const char *name;
    const char *help;
    uint32_t n_args;
    uint32_t reserved;
    const char *const *args; /* argument keywords */
} rpfc_method;

/* What the host passes per contact to force_displacement. */
typedef struct rpfc_fd_in {
    double *slots;       /* the contact's row (n_slots values) */
    uint64_t contact_id; /* for messages */
    double gap;          /* current gap, positive when apart */
    double dn;           /* relative normal displacement increment (opening positive) */
    double ds;           /* relative shear increment: end 2 relative to end 1 along s = normal turned +90 deg */
    double dtheta;       /* relative rotation increment (end 2 minus end 1) */
    double dt;           /* timestep */
    double r1;           /* curvature radius of end 1 */
    double r2;           /* curvature radius of end 2 (0: a facet) */
    double m_eff;        /* effective inertial mass */
    double normal[2];    /* unit normal from end 1 to end 2 */
    double point[2];     /* contact point */
    uint32_t kind;       /* 0 ball-ball, 1 ball-facet */
    uint32_t was_active; /* active after the last step */
    uint32_t can_fail;   /* 0 during the elastic stage of `model solve elastic` */
    uint32_t track_energy;
} rpfc_fd_in;

/* What force_displacement returns per contact. A failing call sets `error`
 * of the contact that failed (that is how the host names it) and returns
 * the error code. */
typedef struct rpfc_fd_out {
    double fn;       /* normal force, compression positive */
    double fs;       /* shear force on end 2 along s */
    double moment;   /* extra moment on end 2 */
    uint32_t active; /* active after this step (inactive: no force, state reset by the model) */
    uint32_t events; /* RPFC_EV_* bits */
    int32_t error;   /* RPFC_OK or an error code: stops the cycle */
    uint32_t reserved;
} rpfc_fd_out;

typedef struct rpfc_model {
    uint32_t struct_size; /* sizeof(rpfc_model) */
    uint32_t n_slots;     /* doubles per contact: properties, then state */
    const char *name;
    const char *help; /* the law and its source */
    uint32_t n_props;
    uint32_t n_methods;
    const rpfc_prop *props;
    const rpfc_method *methods;
    uint32_t n_energies;
    uint32_t n_force_parts;
    const char *const *energies;    /* e.g. "estrain" */
    const char *const *force_parts; /* named parts of the force, e.g. "capillary" */
    uint32_t n_events;
    uint32_t reserved;
    const char *const *events; /* custom event names */

    /* Entry points. Required: activity_distance, force_displacement,
     * stiffness (and method/energy/force_part when the counts are non-zero).
     * The others may be NULL. */
    void *(*create)(void);      /* the shared instance; must not return NULL (leave create NULL for none) */
    void (*destroy)(void *inst);
    /* The host stored property `prop` in `slots`: update derived slots, or
     * refuse (non-zero; the host keeps the row as it was). */
    int32_t (*prop_changed)(void *inst, double *slots, uint32_t prop, char *msg, uint32_t msg_len);
    /* A row after one command set several properties. */
    int32_t (*validate)(void *inst, const double *slots, char *msg, uint32_t msg_len);
    /* A row before cycling starts. */
    int32_t (*check)(void *inst, const double *slots, char *msg, uint32_t msg_len);
    /* Method `method`; args[i] is valid when given[i] != 0; *props_set gets a bit per property set. */
    int32_t (*method)(void *inst, double *slots, uint32_t method, const double *args,
                      const uint8_t *given, double r1, double r2, uint64_t *props_set,
                      char *msg, uint32_t msg_len);
    /* The contact may be active while gap <= this; the host keeps contacts within it. */
    double (*activity_distance)(void *inst, const double *slots);
    /* The law for n contacts: decide activity, update each row, fill out[i]. */
    int32_t (*force_displacement)(void *inst, uint32_t n, const rpfc_fd_in *in, rpfc_fd_out *out,
                                  char *msg, uint32_t msg_len);
    /* Reset state when the host makes a contact inactive. */
    void (*deactivate)(void *inst, double *slots);
    /* k[0] = kn, k[1] = ks, k[2] = kr for the timestep dt. */
    void (*stiffness)(void *inst, const double *slots, double dt, double *k);
    double (*energy)(void *inst, const double *slots, uint32_t idx);
    /* f[0] = fn, f[1] = fs of force part idx. */
    int32_t (*force_part)(void *inst, const double *slots, uint32_t idx, double *f);
    /* Largest timestep this contact allows (0 or infinity: none). */
    double (*timestep_limit)(void *inst, const double *slots);
    /* After a step raised RPFC_EV_WARN: write the advice into msg and return non-zero. */
    int32_t (*warning)(void *inst, const double *slots, double dt, char *msg, uint32_t msg_len);
    /* Optional (NULL: activity_distance). The gap below which a new contact between ends of
       radii r1, r2 (0: a facet) with this CMAT row may become active; the spatial search creates
       contacts out to it. Must not decrease as r1 or r2 grow. Appended after `warning`. */
    double (*creation_distance)(void *inst, const double *slots, double r1, double r2);
    /* Optional (NULL: none). PFC's validate(state) with each contact's geometry (gap, normal,
       point, radii, dt; dn, ds, dtheta are 0), for every contact of the model at the start of
       each cycle command and after a command changed its properties; may update in[k].slots.
       Appended after `creation_distance`. */
    int32_t (*validate_contact)(void *inst, uint32_t n, const rpfc_fd_in *in, char *msg,
                                uint32_t msg_len);
    /* Optional (NULL: `method`, which has no gap). The methods with the contact's gap (positive
       when apart; 0 on a CMAT row), for methods that act by gap such as `bond gap g`; called
       instead of `method` when set. Appended after `validate_contact`. */
    int32_t (*method_gap)(void *inst, double *slots, uint32_t idx, const double *args,
                          const uint8_t *given, double r1, double r2, double gap,
                          uint64_t *props_set, char *msg, uint32_t msg_len);
} rpfc_model;

typedef struct rpfc_plugin {
    uint32_t abi_version; /* RPFC_ABI_VERSION */
    uint32_t struct_size; /* sizeof(rpfc_plugin) */
    uint32_t dim;         /* RPFC_DIM */
    uint32_t n_models;
    uint32_t model_size; /* sizeof(rpfc_model): the stride of models */
    uint32_t reserved;
    const char *name; /* plugin name */
    const rpfc_model *models;
} rpfc_plugin;

typedef const rpfc_plugin *(*rpfc_entry_fn)(void);

/* Layout checks: the same numbers as plugins/api/src/lib.rs (64-bit). */
#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L && UINTPTR_MAX == 0xffffffffffffffffu
_Static_assert(sizeof(rpfc_prop) == 72, "rpfc_prop size");
_Static_assert(offsetof(rpfc_prop, kind) == 24, "rpfc_prop.kind");
_Static_assert(offsetof(rpfc_prop, default_value) == 48, "rpfc_prop.default_value");
_Static_assert(sizeof(rpfc_method) == 32, "rpfc_method size");
_Static_assert(sizeof(rpfc_fd_in) == 128, "rpfc_fd_in size");
_Static_assert(offsetof(rpfc_fd_in, normal) == 80, "rpfc_fd_in.normal");
_Static_assert(offsetof(rpfc_fd_in, kind) == 112, "rpfc_fd_in.kind");
_Static_assert(sizeof(rpfc_fd_out) == 40, "rpfc_fd_out size");
_Static_assert(offsetof(rpfc_fd_out, active) == 24, "rpfc_fd_out.active");
_Static_assert(offsetof(rpfc_fd_out, error) == 32, "rpfc_fd_out.error");
_Static_assert(offsetof(rpfc_model, props) == 32, "rpfc_model.props");
_Static_assert(offsetof(rpfc_model, events) == 80, "rpfc_model.events");
_Static_assert(offsetof(rpfc_model, create) == 88, "rpfc_model.create");
_Static_assert(offsetof(rpfc_model, timestep_limit) == 184, "rpfc_model.timestep_limit");
_Static_assert(offsetof(rpfc_model, warning) == 192, "rpfc_model.warning");
_Static_assert(offsetof(rpfc_model, creation_distance) == 200, "rpfc_model.creation_distance");
_Static_assert(offsetof(rpfc_model, validate_contact) == 208, "rpfc_model.validate_contact");
_Static_assert(offsetof(rpfc_model, method_gap) == 216, "rpfc_model.method_gap");
_Static_assert(sizeof(rpfc_model) == 224, "rpfc_model size");
_Static_assert(sizeof(rpfc_plugin) == 40, "rpfc_plugin size");
_Static_assert(offsetof(rpfc_plugin, models) == 32, "rpfc_plugin.models");
#endif

#ifdef __cplusplus
}
#endif

#endif /* RPFC_PLUGIN_H */
