/* meshtune modal layer: generalized symmetric eigenproblem K phi = w^2 M phi
 * (LAPACKE dsygvd on OpenBLAS), rigid-body modes, energy shares, planetary mode
 * families and multiplicity, damped modes; and external mode lists (FE or
 * multi-body results) that travel with their frequency window. */
#ifndef MESHTUNE_MODAL_H
#define MESHTUNE_MODAL_H

#include "meshtune/model.h"

typedef enum {
    MT_FAM_RIGID = 0,     /* rigid-body motion of the free train */
    MT_FAM_ROTATIONAL,    /* central members rotate only (Lin & Parker) */
    MT_FAM_TRANSLATIONAL, /* central members translate only */
    MT_FAM_PLANET,        /* central members at rest */
    MT_FAM_MIXED,         /* none of the above (coupled stages, unequal planets) */
    MT_FAM_NONE           /* no planetary stage in the mode */
} mt_family;

const char *mt_family_name(mt_family f);

typedef struct {
    int n, nbody, nspring, ngroup; /* n: DOFs */
    int nmodes;            /* modes held: n for a full solve, those in the window otherwise */
    double window_lo, window_hi; /* Hz; 0 and infinity for a full solve */
    double *omega2;        /* eigenvalue w^2, rad^2/s^2 (0 for rigid modes) */
    double *f;             /* undamped natural frequency, Hz */
    double *zeta, *fd, *sigma; /* damping ratio, damped frequency (Hz), real part (1/s) */
    double *phi;           /* mode shapes, column i = mode i, M-normalized (n x nmodes) */
    double *spring_share;  /* [i * nspring + s]: strain-energy share of spring s in mode i */
    double *group_share;   /* [i * ngroup + g]: share of mesh group g (all its planets) */
    double *body_ke;       /* [i * nbody + b]: kinetic-energy share of body b */
    int *rigid;            /* 1 for rigid-body modes */
    int *family;           /* mt_family in the planetary stage with the most kinetic energy */
    int *family_stage;     /* that stage, -1 if none */
    int *stage_family;     /* [i * MT_MAX_STAGES + s]: family of mode i in planetary stage s
                              (MT_FAM_NONE where the stage does not take part) */
    int *multiplicity;     /* number of modes sharing this frequency */
    int nrigid;
    int damped_complex;    /* 1: from complex eigenvalues (non-proportional C) */
} mt_modes;

/* Solves the model. Damping: modal ratio for every mode, and/or the springs' own
 * c (mesh damping, set by the builder), which makes the problem non-proportional and
 * is solved as a complex eigenproblem of the first-order system (dgeev). */
mt_status mt_modes_solve(const mt_model *m, const mt_damping *d, mt_modes **out, mt_error *err);

/* The modes with f_lo <= f <= f_hi only (LAPACKE_dsygvx, RANGE 'V'): the same
 * quantities as mt_modes_solve for those modes. */
mt_status mt_modes_solve_window(const mt_model *m, const mt_damping *d, double f_lo, double f_hi, mt_modes **out,
                                mt_error *err);
void mt_modes_destroy(mt_modes *md);

/* A mode list from another tool, in the format of the paper's lists: CSV with a
 * header row naming the columns; a frequency column (f_undamped_hz, frequency_hz or
 * f_hz) is required, damping_ratio and weight are optional. */
typedef struct {
    double f, zeta, weight;
    char label[32];
    int line;
} mt_ext_mode;

typedef struct {
    char file[MT_FILE_LEN];
    char label[MT_NAME_LEN];
    double lo, hi;          /* frequency window the list covers, Hz */
    int n;
    mt_ext_mode *modes;
} mt_ext_list;

void mt_ext_list_free(mt_ext_list *l);

#endif
