/*
 * broken.c: deliberately broken rpfc contact-model plugins, for the tests of
 * what `program load contactmodelmechanical 'FILE'` refuses. Not an example.
 *
 * One source, compiled once per case with -DBROKEN_<CASE> into its own
 * library; the tests compile each case as
 *     cc -shared -fPIC -I plugins/api/include -DBROKEN_<CASE> \
 *        -o DIR/libbroken_<case>.so plugins/tests/broken/broken.c
 * (macOS: -dynamiclib instead of -shared -fPIC). Without any BROKEN_ macro
 * it is a valid plugin with one model, `broken_ok`, which the tests may load
 * to show that the baseline is fine; each case changes exactly one thing.
 * Each case names its model after itself (`broken_abi_version`, ...; the
 * baseline `broken_ok`), so the libraries can be loaded in any order in one
 * session without a duplicate-name refusal hiding the defect under test.
 *
 * Cases, and what the host is expected to say. Every message names the
 * file it refused and the reason, and the library is refused as a whole, so
 * no model from it becomes known. The quotes are src/plugin.rs's wording
 * when this was written (models are numbered from 1); tests should match
 * the file name and the reason's key words, not the whole sentence.
 *   NO_SYMBOL            exports `rpfc_contact_plugin` but not
 *                        rpfc_contact_plugin_v1:
 *                        "'FILE' has no entry symbol rpfc_contact_plugin_v1:
 *                        it is not an rpfc contact-model plugin of ABI
 *                        version 1"
 *   ABI_VERSION          abi_version 99:
 *                        "'FILE' was built for plugin ABI version 99; this
 *                        rpfc supports version 1"
 *   DIM                  dim 3:
 *                        "'FILE' was built for dimension 3; rpfc is 2D ..."
 *   DUPLICATE            its model is named `linear`:
 *                        "'FILE' (plugin broken-duplicate): model name
 *                        'linear' is already defined as a built-in model"
 *   MALFORMED_NULL_NAME  its model's name is NULL:
 *                        "'FILE' (plugin broken-malformed_null_name):
 *                        malformed descriptor (model #1: the model name is
 *                        NULL)"
 *   MALFORMED_SIZE       its model's struct_size is 8 (smaller than the
 *                        192 bytes of a version-1 rpfc_model; the plugin's
 *                        model_size stride stays right):
 *                        "... malformed descriptor (model #1: struct_size 8,
 *                        expected at least 192)"
 *   NO_FD                force_displacement is NULL:
 *                        "... malformed descriptor (model #1: model
 *                        broken_no_fd: the required entry point
 *                        force_displacement is NULL)"
 *   TWO_SAME             two models, both named `twin`:
 *                        "'FILE' (plugin broken-two_same): model name 'twin'
 *                        appears twice in the plugin"
 */
#include "rpfc_plugin.h"

#if defined(BROKEN_NO_SYMBOL)
#define CASE "no_symbol"
#elif defined(BROKEN_ABI_VERSION)
#define CASE "abi_version"
#elif defined(BROKEN_DIM)
#define CASE "dim"
#elif defined(BROKEN_DUPLICATE)
#define CASE "duplicate"
#elif defined(BROKEN_MALFORMED_NULL_NAME)
#define CASE "malformed_null_name"
#elif defined(BROKEN_MALFORMED_SIZE)
#define CASE "malformed_size"
#elif defined(BROKEN_NO_FD)
#define CASE "no_fd"
#elif defined(BROKEN_TWO_SAME)
#define CASE "two_same"
#else
#define CASE "ok"
#endif

/* A minimal valid model: a normal spring kn, active while gap <= 0. */
static double b_activity_distance(void *inst, const double *s)
{
    (void)inst;
    (void)s;
    return 0.0;
}

#if !defined(BROKEN_NO_FD)
static int32_t b_force_displacement(void *inst, uint32_t n, const rpfc_fd_in *in,
                                    rpfc_fd_out *out, char *msg, uint32_t msg_len)
{
    uint32_t i;
    (void)inst;
    (void)msg;
    (void)msg_len;
    for (i = 0; i < n; ++i) {
        double overlap = -in[i].gap;
        int active = overlap >= 0.0;
        out[i].fn = active ? in[i].slots[0] * overlap : 0.0;
        out[i].fs = 0.0;
        out[i].moment = 0.0;
        out[i].active = (uint32_t)active;
        out[i].events = 0;
        out[i].error = RPFC_OK;
        out[i].reserved = 0;
    }
    return RPFC_OK;
}
#endif

static void b_stiffness(void *inst, const double *s, double dt, double *k)
{
    (void)inst;
    (void)dt;
    k[0] = s[0];
    k[1] = 0.0;
    k[2] = 0.0;
}

static const rpfc_prop b_props[] = {
    {"kn", NULL, "normal stiffness", RPFC_REAL, 0, 0, 0, RPFC_INHERIT_NONE, RPFC_PROP_HAS_MIN,
     0.0, 0.0, 0.0},
};

#if defined(BROKEN_MALFORMED_SIZE)
#define MODEL_SIZE 8u /* the defect */
#else
#define MODEL_SIZE ((uint32_t)sizeof(rpfc_model))
#endif

#if defined(BROKEN_NO_FD)
#define FD NULL /* the defect */
#else
#define FD b_force_displacement
#endif

/* One model named NAME; only the fields a case breaks vary. */
#define MODEL(NAME)                                                                             \
    {                                                                                           \
        MODEL_SIZE, 1, NAME, "deliberately broken test plugin (plugins/tests/broken)", 1, 0,    \
            b_props, NULL, 0, 0, NULL, NULL, 0, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL,    \
            b_activity_distance, FD, NULL, b_stiffness, NULL, NULL, NULL, NULL                      \
    }

static const rpfc_model b_models[] = {
#if defined(BROKEN_DUPLICATE)
    MODEL("linear"), /* the defect: a built-in model's name */
#elif defined(BROKEN_MALFORMED_NULL_NAME)
    MODEL(NULL), /* the defect */
#elif defined(BROKEN_TWO_SAME)
    MODEL("twin"),
    MODEL("twin"), /* the defect */
#else
    MODEL("broken_" CASE),
#endif
};

static const rpfc_plugin b_plugin = {
#if defined(BROKEN_ABI_VERSION)
    99u, /* the defect */
#else
    RPFC_ABI_VERSION,
#endif
    (uint32_t)sizeof(rpfc_plugin),
#if defined(BROKEN_DIM)
    3u, /* the defect */
#else
    RPFC_DIM,
#endif
    (uint32_t)(sizeof b_models / sizeof b_models[0]),
    (uint32_t)sizeof(rpfc_model),
    0,
    "broken-" CASE,
    b_models,
};

#if defined(BROKEN_NO_SYMBOL)
/* The defect: a plausible wrong name, and no rpfc_contact_plugin_v1. */
#define ENTRY rpfc_contact_plugin
#else
#define ENTRY rpfc_contact_plugin_v1
#endif

RPFC_EXPORT const rpfc_plugin *ENTRY(void);
RPFC_EXPORT const rpfc_plugin *ENTRY(void) { return &b_plugin; }
