/* Inputs of the published validation cases (../shared/reference/validation.md V5
 * and V6), shared by tests/unit/test_rating.c and scripts/validate.c. */
#ifndef MESHTUNE_VALIDATION_CASES_H
#define MESHTUNE_VALIDATION_CASES_H

#include <math.h>

#include "meshtune/rating.h"

#ifndef DEG
#define DEG (M_PI / 180.0)
#endif

static inline mt_material steel(void)
{
    mt_material m = {MT_TREAT_CASE_CARBURIZED, 1500e6, 430e6, 206000e6, 0.3, 7830, 0};
    return m;
}

static inline mt_pair_spec v5_spec(void)
{
    mt_pair_spec s = {0};
    s.m_n = 8e-3; s.alpha_n = 20 * DEG; s.beta = 15.8 * DEG;
    mt_rack D = {1.0, 1.4, 0.39}; /* h_fP* 1.4 (validation.md V5) */
    int z[2] = {17, 103}; double x[2] = {0.145, 0.0};
    for (int i = 0; i < 2; i++) {
        s.g[i].z = z[i]; s.g[i].x = x[i]; s.g[i].b = 100e-3; s.g[i].rack = D; s.g[i].x_E = NAN;
    }
    return s;
}

static inline mt_rating_input v5_input(void)
{
    mt_rating_input in;
    mt_rating_input_defaults(&in);
    in.mat[0] = in.mat[1] = steel();
    in.T1 = 9000; in.n1 = 360; in.K_A = 1.0; in.life_h = 50000; in.nu40 = 320;
    in.Ra[0] = in.Ra[1] = 1.0e-6; in.Rz_root[0] = in.Rz_root[1] = 10e-6;
    in.grade = 5; in.C_a = 70e-6; in.S_Hmin = 1.0; in.S_Fmin = 1.0; in.life_limit = 0.85;
    in.bore[0] = in.bore[1] = 0;
    /* K_Hbeta = 1.16 is the example's value; it rests on shaft and helix data that
     * validation.md does not give, so it is set here, and K_Fbeta is computed from it. */
    in.K_Hbeta = 1.16;
    return in;
}

/* V6: NREL 5 MW stage 3, KISSsoft 03/2017, ISO 6336:2006 method B. */
static inline mt_pair_spec v6_spec(void)
{
    mt_pair_spec s = {0};
    s.m_n = 14e-3; s.alpha_n = 20 * DEG; s.beta = 10 * DEG;
    int z[2] = {24, 95}; double x[2] = {0.4800, 0.6691};
    for (int i = 0; i < 2; i++) {
        s.g[i].z = z[i]; s.g[i].x = x[i]; s.g[i].b = 360e-3; s.g[i].rack = mt_rack_iso53a();
        s.g[i].k_mn = -0.938e-3; s.g[i].x_E = NAN;
    }
    s.g[0].x_E = 0.4672; /* upper generating shifts x_E.e of the report (validation.md V6 */
    s.g[1].x_E = 0.6455; /* notes the pinion's; the report prints both) */
    return s;
}

static inline mt_rating_input v6_input(void)
{
    mt_rating_input in;
    mt_rating_input_defaults(&in);
    in.mat[0] = in.mat[1] = steel();
    in.T1 = 40953.0; in.n1 = 1165.9; in.K_A = 1.25; in.life_h = 175200; in.nu40 = 320;
    in.Ra[0] = in.Ra[1] = 0.8e-6; in.Rz_root[0] = in.Rz_root[1] = 20e-6;
    in.grade = 6; in.f_pb = 15.9e-6; in.f_falpha = 22e-6; in.C_a = 2.0e-6;
    in.S_Hmin = 1.0; in.S_Fmin = 1.56; in.life_limit = 0.85;
    in.bore[0] = 179.10e-3; in.bore[1] = 1193.32e-3;
    in.web_ratio = 0.25; in.rim_ratio = 5.0; /* report: C_R 0.898 (b_s/b 0.250, s_R/m_n 5.000) */
    in.K_Hbeta = 1.150;  /* set by the user in the report */
    in.K_Halpha = 1.069; /* a report setting (validation.md: do not test it) */
    return in;
}

#endif
