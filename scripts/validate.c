/* Prints every published validation number (validation.md V1, V4, V5, V6) next to
 * the value meshtune computes and the error. A report for people; the tests in
 * tests/unit assert the same numbers. */
#include <math.h>
#include <stdio.h>

#include "../tests/validation_cases.h"
#include "meshtune/io.h"

static int bad;

static void line(const char *c, const char *what, double ref, double got, double tol_abs)
{
    double err = got - ref;
    int ok = fabs(err) <= tol_abs;
    bad += !ok;
    printf("%-4s %-34s %14.6g %14.6g %+11.3g (%+.3f %%) %s\n", c, what, ref, got, err,
           ref != 0 ? 100.0 * err / ref : 0.0, ok ? "ok" : "OUT OF TOLERANCE");
}
#define REL(c, w, ref, got, rel) line(c, w, ref, got, (rel) * fabs((double)(ref)))

static mt_pair_spec pair(int z1, int z2, double mn, double b, double x1, double x2)
{
    mt_pair_spec s = {0};
    s.m_n = mn * 1e-3; s.alpha_n = 20 * DEG; s.beta = b * DEG;
    s.g[0].z = z1; s.g[0].x = x1; s.g[0].b = 0.18; s.g[0].rack = mt_rack_iso53a(); s.g[0].x_E = NAN;
    s.g[1].z = z2; s.g[1].x = x2; s.g[1].b = 0.18; s.g[1].rack = mt_rack_iso53a(); s.g[1].x_E = NAN;
    return s;
}

int main(void)
{
    mt_error e;
    mt_pair_geom g, g2;
    mt_rating r;
    printf("case what                                     reference       meshtune       error\n");
    mt_pair_spec s = pair(31, 127, 7, 9, 0.2498, -0.2346);
    mt_pair_geometry(&s, &g, &e);
    line("V1", "31/127 a_w [mm]", 560.00, g.a_w * 1e3, 0.005);
    line("V1", "31/127 alpha_wt [deg]", 20.259, g.alpha_wt / DEG, 0.001);
    line("V1", "31/127 u", 4.09677, g.u, 5e-6);
    line("V1", "f_mesh 1030/1810/2040 rpm [Hz]", 532.17, 1030 * 31 / 60.0, 0.005);
    line("V1", "", 935.17, 1810 * 31 / 60.0, 0.005);
    line("V1", "", 1054.0, 2040 * 31 / 60.0, 0.05);
    s = pair(22, 90, 9, 25, 0.3361, 0.1062);
    mt_pair_geometry(&s, &g, &e);
    line("V1", "22/90 a_w [mm]", 560.00, g.a_w * 1e3, 0.005);
    line("V1", "22/90 alpha_wt [deg]", 22.853, g.alpha_wt / DEG, 0.001);
    line("V1", "22/90 u", 4.09091, g.u, 5e-6);
    line("V1", "f_mesh 1030/1810/2040 rpm [Hz]", 377.67, 1030 * 22 / 60.0, 0.005);
    line("V1", "", 663.67, 1810 * 22 / 60.0, 0.005);
    line("V1", "", 748.0, 2040 * 22 / 60.0, 0.05);
    line("V1", "gcd(22, 90)", 2, g.gcd, 0);
    mt_pair_spec sp = pair(26, 31, 30, 8, 0.2702, 0.2093), pr = pair(31, -89, 30, 8, 0.2093, -0.1591);
    mt_pair_geometry(&sp, &g, &e);
    mt_pair_geometry(&pr, &g2, &e);
    line("V4", "sun/planet a_w [mm]", 877.03, g.a_w * 1e3, 0.005);
    line("V4", "planet/ring |a_w| [mm]", 877.03, fabs(g2.a_w) * 1e3, 0.005);

    s = v5_spec();
    mt_rating_input in = v5_input();
    mt_pair_geometry(&s, &g, &e);
    mt_rate_pair(&s, &g, &in, &r, &e);
    REL("V5", "F_t [N]", 127352, r.F_t, 1e-3);
    REL("V5", "v [m/s]", 2.664, r.v, 5e-3);
    REL("V5", "K_v", 1.003, r.K_v, 5e-3);
    REL("V5", "K_Halpha", 1.0, r.K_Halpha, 5e-3);
    REL("V5", "K_Fbeta (from K_Hbeta 1.16, set)", 1.12803, r.K_Fbeta, 5e-3);
    REL("V5", "Z_H", 2.39533, r.Z_H, 1e-3);
    REL("V5", "Z_E", 189.81170, r.Z_E, 1e-3);
    REL("V5", "Z_eps", 0.803, r.Z_eps, 5e-3);
    REL("V5", "Z_beta", 1.01944, r.Z_beta, 5e-3);
    REL("V5", "Z_L", 1.04739, r.Z_L, 5e-3);
    REL("V5", "Z_v", 0.96911, r.Z_v, 5e-3);
    REL("V5", "Z_R", 0.96599, r.Z_R, 5e-3);
    REL("V5", "z_n1", 18.905, g.g[0].z_n, 1e-3);
    REL("V5", "z_n2", 114.543, g.g[1].z_n, 1e-3);
    REL("V5", "N_L1", 1.080e9, r.N_L[0], 5e-3);
    REL("V5", "N_L2", 1.783e8, r.N_L[1], 5e-3);
    REL("V5", "Z_NT1", 0.91, r.Z_NT[0], 5e-3);
    REL("V5", "Z_NT2", 0.962, r.Z_NT[1], 5e-3);
    REL("V5", "c'_th [N/(mm um)]", 17.85584, r.c_th, 1e-3);
    REL("V5", "c' [N/(mm um)]", 12.37047, r.c_prime, 1e-3);
    REL("V5", "c_gamma_alpha [N/(mm um)]", 17.467, r.c_gamma_alpha, 1e-3);
    REL("V5", "c_gamma_beta [N/(mm um)]", 14.84512, r.c_gamma_beta, 5e-3);
    REL("V5", "eps_alpha", 1.5493, g.eps_alpha, 1e-3);
    REL("V5", "eps_beta", 1.0834, g.eps_beta, 1e-3);
    REL("V5", "sigma_H0 [MPa]", 1206.48, r.sigma_H0 * 1e-6, 1e-3);
    REL("V5", "sigma_H1 = sigma_H2 [MPa]", 1301.35, r.sigma_H[0] * 1e-6, 5e-3);
    REL("V5", "sigma_HP1 [MPa]", 1338.48, r.sigma_HP[0] * 1e-6, 5e-3);
    REL("V5", "sigma_HP2 [MPa]", 1414.53, r.sigma_HP[1] * 1e-6, 5e-3);
    REL("V5", "S_H1", 1.02853, r.S_H[0], 5e-3);
    REL("V5", "S_H2", 1.08696, r.S_H[1], 5e-3);

    s = v6_spec();
    in = v6_input();
    mt_pair_geometry(&s, &g, &e);
    mt_rate_pair(&s, &g, &in, &r, &e);
    line("V6", "eps_alpha", 1.46275, g.eps_alpha, 5e-4);
    line("V6", "eps_beta", 1.421, g.eps_beta, 5e-4);
    line("V6", "z_n1", 25.037, g.g[0].z_n, 1e-3);
    line("V6", "z_n2", 99.104, g.g[1].z_n, 1e-3);
    REL("V6", "c' [N/(mm um)]", 13.832, r.c_prime, 1e-3);
    REL("V6", "c_gamma_alpha [N/(mm um)]", 18.632, r.c_gamma_alpha, 1e-3);
    REL("V6", "F_t [N]", 240064.4, r.F_t, 1e-5);
    REL("V6", "K_v (2006 formula)", 1.0913, r.K_v, 2e-3);
    REL("V6", "K_Fbeta (from K_Hbeta 1.150, set)", 1.136, r.K_Fbeta, 1e-3);
    const char *gn[2] = {"pinion", "wheel"};
    const double YF[2] = {1.1802, 1.2413}, YS[2] = {2.2864, 2.3542}, aF[2] = {23.89, 22.20};
    const double hF[2] = {14.06, 16.11}, sF[2] = {31.18, 32.75}, rF[2] = {5.95, 5.39};
    const double den[2] = {369.487, 1415.619}, qs[2] = {2.620, 3.036}, s0[2] = {117.92, 127.69};
    const double s1[2] = {195.64, 211.85}, yd[2] = {1.001, 1.005}, yn[2] = {0.850, 0.870};
    const double sg[2] = {637.15, 654.72}, sp2[2] = {408.43, 419.69}, SF[2] = {3.26, 3.09};
    char w[64];
    for (int i = 0; i < 2; i++) {
#define W(x) (snprintf(w, sizeof w, "%s %s", x, gn[i]), w)
        REL("V6", W("Y_F"), YF[i], r.Y_F[i], 2e-4);
        line("V6", W("Y_S"), YS[i], r.Y_S[i], 2e-4);
        line("V6", W("alpha_Fen at x_E [deg]"), aF[i], r.alpha_Fen_E[i] / DEG, 0.01);
        REL("V6", W("h_F at x_E [mm]"), hF[i], r.h_Fe_E[i] * 1e3, 2e-3);
        line("V6", W("s_Fn [mm]"), sF[i], r.s_Fn[i] * 1e3, 0.01);
        line("V6", W("rho_F [mm]"), rF[i], r.rho_F[i] * 1e3, 0.01);
        line("V6", W("d_en [mm]"), den[i], r.d_en[i] * 1e3, 0.002);
        line("V6", W("q_s"), qs[i], r.q_s[i], 0.002);
        REL("V6", W("sigma_F0 [MPa]"), s0[i], r.sigma_F0[i] * 1e-6, 3e-3);
        REL("V6", W("sigma_F [MPa]"), s1[i], r.sigma_F[i] * 1e-6, 3e-3);
        line("V6", W("Y_deltarelT"), yd[i], r.Y_delta[i], 6e-4);
        line("V6", W("Y_NT"), yn[i], r.Y_NT[i], 6e-4);
        REL("V6", W("sigma_FG [MPa]"), sg[i], r.sigma_FG[i] * 1e-6, 1e-3);
        REL("V6", W("sigma_FP [MPa]"), sp2[i], r.sigma_FP[i] * 1e-6, 1e-3);
        line("V6", W("S_F"), SF[i], r.S_F[i], 0.01);
    }
    line("V6", "Y_beta", 0.917, r.Y_beta, 5e-4);
    line("V6", "Y_RrelT", 0.957, r.Y_R[0], 5e-4);
    line("V6", "Y_X", 0.910, r.Y_X[0], 5e-4);
    line("V6", "Y_DT", 1.000, r.Y_DT, 0);
    line("V6", "Y_B", 1.00, r.Y_B[0], 0);
    in.K_Halpha = NAN;
    in.K_v = 1.092;
    mt_rate_pair(&s, &g, &in, &r, &e);
    line("V6", "K_Halpha by formula (f_pb 15.9 um)", 1.020, r.K_Halpha, 0.0015);
    printf("%s\n", bad ? "SOME VALUES OUT OF TOLERANCE" : "all within tolerance");
    return bad != 0;
}
