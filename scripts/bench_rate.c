/* Benchmark: geometry + ISO 6336 rating of one gear pair (the unit of work a
 * redesign candidate costs before its modal solve), and a full gearbox rating.
 * Prints rates; asserts nothing. */
#include <stdio.h>
#include <time.h>

#include "meshtune/io.h"

int main(void)
{
    static mt_gearbox gb;
    static mt_gearbox_rating r;
    mt_error e;
    if (mt_config_load("configs/wt1700.yaml", &gb, &e)) {
        char b[1024];
        fprintf(stderr, "%s\n", mt_error_format(&e, b, sizeof b));
        return 1;
    }
    double t0 = mt_clock();
    int n = 0;
    for (; mt_clock() - t0 < 1.0; n++)
        if (mt_config_load("configs/wt1700.yaml", &gb, &e))
            return 1;
    double load = (mt_clock() - t0) / n;
    if (mt_gearbox_rate(&gb, &r, &e))
        return 1;
    const mt_mesh *h = &r.mesh[r.n_meshes - 1];
    mt_pair_geom g;
    mt_rating q;
    double sink = 0;
    t0 = mt_clock();
    long k = 0;
    for (; (k & 1023) || mt_clock() - t0 < 2.0; k++) {
        mt_pair_spec s = h->spec;
        s.g[0].x += 1e-9 * (double)(k & 7);
        if (mt_pair_geometry(&s, &g, &e) || mt_rate_pair(&s, &g, &h->input, &q, &e))
            return 1;
        sink += q.S_F[0];
    }
    double dt = mt_clock() - t0;
    t0 = mt_clock();
    int m = 0;
    for (; mt_clock() - t0 < 1.0; m++)
        if (mt_gearbox_rate(&gb, &r, &e))
            return 1;
    double gbt = (mt_clock() - t0) / m;
    printf("bench rate: HSS pair geometry + ISO 6336 rating: %.0f pairs/s (%.2f us each, %ld runs)\n",
           k / dt, 1e6 * dt / k, k);
    printf("bench rate: whole wt1700 gearbox (5 meshes): %.1f us per rating\n", 1e6 * gbt);
    printf("bench rate: config load + validation of wt1700.yaml: %.1f us\n", 1e6 * load);
    return sink < 0; /* keeps the loop from being optimized away */
}
