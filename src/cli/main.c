/* meshtune command line: subcommands in the git style (DESIGN.md). The only place
 * that prints to the terminal or exits. Exit status: 0 success, 1 a computation
 * failed, 2 bad usage or bad input (config errors). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "meshtune/io.h"

#define MESHTUNE_VERSION "0.1.0"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: meshtune COMMAND [options]\n"
            "\n"
            "commands:\n"
            "  rate CONFIG    involute geometry and ISO 6336:2006 method B rating of every mesh\n"
            "  modes CONFIG   drivetrain model and its modes, merged with the config's external mode lists\n"
            "\n"
            "options:\n"
            "  --format text|json   (rate) what goes to standard output (default text)\n"
            "  --format text|csv|json  (modes)\n"
            "  --fidelity torsional|planar  (modes) model fidelity (default torsional)\n"
            "  --shapes             (modes) also print the mode shapes\n"
            "  --out DIR            also write the results into DIR (rate.txt and rate.json; modes.txt,\n"
            "                       modes.csv and modes.json)\n"
            "  --quiet              nothing on standard output (with --out)\n"
            "\n"
            "meshtune --version prints the version. See README.md for the config format.\n");
}

static int report_error(const mt_error *e)
{
    char buf[2048];
    fprintf(stderr, "meshtune: %s\n", mt_error_format(e, buf, sizeof buf));
    return e->code == MT_ECONFIG || e->code == MT_EIO ? 2 : 1;
}

static int mkdir_p(const char *dir)
{
    char tmp[MT_FILE_LEN];
    size_t n = strlen(dir);
    if (n == 0 || n >= sizeof tmp)
        return -1;
    memcpy(tmp, dir, n + 1);
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(tmp, 0777) && errno != EEXIST)
                return -1;
            *p = '/';
        }
    if (mkdir(tmp, 0777) && errno != EEXIST)
        return -1;
    return 0;
}

typedef mt_status (*writer_fn)(FILE *, const void *);

/* Writes to DIR/NAME through a temporary file and a rename, so that a crash or a
 * full disk never leaves a half-written result under the final name. */
static int write_atomic(const char *dir, const char *name, writer_fn w, const void *ctx)
{
    char path[MT_FILE_LEN + 64], tmp[MT_FILE_LEN + 80];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *fp = fopen(tmp, "w");
    if (!fp) {
        fprintf(stderr, "meshtune: %s: cannot write: %s\n", tmp, strerror(errno));
        return 1;
    }
    mt_status s = w(fp, ctx);
    if (fclose(fp) != 0 || s != MT_OK || rename(tmp, path) != 0) {
        fprintf(stderr, "meshtune: %s: write failed: %s\n", path, strerror(errno));
        remove(tmp);
        return 1;
    }
    return 0;
}

typedef struct {
    const mt_gearbox *gb;
    const mt_gearbox_rating *r;
} rate_ctx;

static mt_status rate_text(FILE *fp, const void *c)
{
    const rate_ctx *x = c;
    return mt_write_rating_text(fp, x->gb, x->r);
}

static mt_status rate_json(FILE *fp, const void *c)
{
    const rate_ctx *x = c;
    return mt_write_rating_json(fp, x->gb, x->r);
}

static int cmd_rate(int argc, char **argv)
{
    const char *config = NULL, *out = NULL, *format = "text";
    int quiet = 0;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--format") && i + 1 < argc)
            format = argv[++i];
        else if (!strncmp(argv[i], "--format=", 9))
            format = argv[i] + 9;
        else if (!strcmp(argv[i], "--out") && i + 1 < argc)
            out = argv[++i];
        else if (!strncmp(argv[i], "--out=", 6))
            out = argv[i] + 6;
        else if (!strcmp(argv[i], "--quiet"))
            quiet = 1;
        else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "meshtune rate: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else if (!config)
            config = argv[i];
        else {
            fprintf(stderr, "meshtune rate: one CONFIG only ('%s' is extra)\n", argv[i]);
            return 2;
        }
    }
    if (!config) {
        fprintf(stderr, "meshtune rate: missing CONFIG\n");
        usage(stderr);
        return 2;
    }
    if (strcmp(format, "text") && strcmp(format, "json")) {
        fprintf(stderr, "meshtune rate: --format '%s' is not one of: text, json\n", format);
        return 2;
    }
    mt_gearbox *gb = calloc(1, sizeof *gb);
    mt_gearbox_rating *r = calloc(1, sizeof *r);
    mt_error e;
    int rc = 0;
    if (!gb || !r) {
        fprintf(stderr, "meshtune: out of memory\n");
        rc = 1;
        goto done;
    }
    if (mt_config_load(config, gb, &e) != MT_OK) {
        rc = report_error(&e);
        goto done;
    }
    if (mt_gearbox_rate(gb, r, &e) != MT_OK) {
        if (!e.file[0])
            snprintf(e.file, sizeof e.file, "%s", config);
        rc = report_error(&e);
        goto done;
    }
    if (out) {
        if (mkdir_p(out)) {
            fprintf(stderr, "meshtune: %s: cannot create directory: %s\n", out, strerror(errno));
            rc = 2;
            goto done;
        }
        rate_ctx x = {gb, r};
        if ((rc = write_atomic(out, "rate.txt", rate_text, &x)))
            goto done;
        if ((rc = write_atomic(out, "rate.json", rate_json, &x)))
            goto done;
    }
    if (!quiet) {
        mt_status s = !strcmp(format, "json") ? mt_write_rating_json(stdout, gb, r)
                                              : mt_write_rating_text(stdout, gb, r);
        if (s != MT_OK || fflush(stdout) != 0) {
            fprintf(stderr, "meshtune: cannot write to standard output\n");
            rc = 1;
        }
    }
done:
    free(gb);
    free(r);
    return rc;
}

typedef struct {
    const mt_gearbox *gb;
    const mt_model *m;
    const mt_modes *md;
    const mt_ext_list *ext;
    int n_ext, shapes;
    mt_format fmt;
} modes_ctx;

static mt_status modes_write(FILE *fp, const void *c)
{
    const modes_ctx *x = c;
    return mt_write_modes(fp, x->fmt, x->gb, x->m, x->md, x->ext, x->n_ext, x->shapes);
}

static int cmd_modes(int argc, char **argv)
{
    const char *config = NULL, *out = NULL, *format = "text", *fidelity = "torsional";
    int quiet = 0, shapes = 0;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--format") && i + 1 < argc)
            format = argv[++i];
        else if (!strcmp(argv[i], "--fidelity") && i + 1 < argc)
            fidelity = argv[++i];
        else if (!strcmp(argv[i], "--out") && i + 1 < argc)
            out = argv[++i];
        else if (!strcmp(argv[i], "--quiet"))
            quiet = 1;
        else if (!strcmp(argv[i], "--shapes"))
            shapes = 1;
        else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "meshtune modes: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else if (!config)
            config = argv[i];
        else {
            fprintf(stderr, "meshtune modes: one CONFIG only ('%s' is extra)\n", argv[i]);
            return 2;
        }
    }
    if (!config) {
        fprintf(stderr, "meshtune modes: missing CONFIG\n");
        usage(stderr);
        return 2;
    }
    mt_format fmt;
    if (!strcmp(format, "text"))
        fmt = MT_FMT_TEXT;
    else if (!strcmp(format, "csv"))
        fmt = MT_FMT_CSV;
    else if (!strcmp(format, "json"))
        fmt = MT_FMT_JSON;
    else {
        fprintf(stderr, "meshtune modes: --format '%s' is not one of: text, csv, json\n", format);
        return 2;
    }
    mt_fidelity fid;
    if (!strcmp(fidelity, "torsional"))
        fid = MT_FID_TORSIONAL;
    else if (!strcmp(fidelity, "planar"))
        fid = MT_FID_PLANAR;
    else {
        fprintf(stderr, "meshtune modes: --fidelity '%s' is not one of: torsional, planar\n", fidelity);
        return 2;
    }
    mt_gearbox *gb = calloc(1, sizeof *gb);
    mt_gearbox_rating *r = calloc(1, sizeof *r);
    mt_ext_list ext[MT_MAX_EXT_SOURCES];
    int n_ext = 0, rc = 0;
    mt_model *m = NULL;
    mt_modes *md = NULL;
    mt_error e;
    memset(ext, 0, sizeof ext);
    if (!gb || !r) {
        fprintf(stderr, "meshtune: out of memory\n");
        rc = 1;
        goto done;
    }
    if (mt_config_load(config, gb, &e) != MT_OK) {
        rc = report_error(&e);
        goto done;
    }
    if (mt_gearbox_rate(gb, r, &e) != MT_OK) {
        if (!e.file[0])
            snprintf(e.file, sizeof e.file, "%s", config);
        rc = report_error(&e);
        goto done;
    }
    mt_damping dmp = {gb->modal_damping, gb->mesh_damping};
    if (mt_model_from_gearbox(gb, r, fid, &dmp, &m, &e) != MT_OK) {
        if (!e.file[0])
            snprintf(e.file, sizeof e.file, "%s", config);
        rc = report_error(&e);
        goto done;
    }
    if (mt_modes_solve(m, &dmp, &md, &e) != MT_OK) {
        if (!e.file[0])
            snprintf(e.file, sizeof e.file, "%s", config);
        rc = report_error(&e);
        goto done;
    }
    for (; n_ext < gb->n_ext; n_ext++)
        if (mt_ext_modes_load(config, &gb->ext[n_ext], &ext[n_ext], &e) != MT_OK) {
            rc = report_error(&e);
            goto done;
        }
    modes_ctx x = {gb, m, md, ext, n_ext, shapes, fmt};
    if (out) {
        if (mkdir_p(out)) {
            fprintf(stderr, "meshtune: %s: cannot create directory: %s\n", out, strerror(errno));
            rc = 2;
            goto done;
        }
        modes_ctx y = x;
        y.fmt = MT_FMT_TEXT;
        if ((rc = write_atomic(out, "modes.txt", modes_write, &y)))
            goto done;
        y.fmt = MT_FMT_CSV;
        if ((rc = write_atomic(out, "modes.csv", modes_write, &y)))
            goto done;
        y.fmt = MT_FMT_JSON;
        if ((rc = write_atomic(out, "modes.json", modes_write, &y)))
            goto done;
    }
    if (!quiet && (modes_write(stdout, &x) != MT_OK || fflush(stdout) != 0)) {
        fprintf(stderr, "meshtune: cannot write to standard output\n");
        rc = 1;
    }
done:
    for (int i = 0; i < MT_MAX_EXT_SOURCES; i++)
        mt_ext_list_free(&ext[i]);
    mt_modes_destroy(md);
    mt_model_destroy(m);
    free(gb);
    free(r);
    return rc;
}

/* OpenBLAS threads: the models are small, and the search runs its candidates in
 * parallel, so BLAS stays single-threaded (DESIGN.md, Search). */
void openblas_set_num_threads(int num_threads);

int main(int argc, char **argv)
{
    openblas_set_num_threads(1);
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("meshtune %s\n", MESHTUNE_VERSION);
        return 0;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "rate"))
        return cmd_rate(argc - 2, argv + 2);
    if (!strcmp(argv[1], "modes"))
        return cmd_modes(argc - 2, argv + 2);
    fprintf(stderr, "meshtune: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
