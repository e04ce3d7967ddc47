/* Benchmark: the wt1700 HSS redesign search (the default search of make run):
 * candidates per second on 1 and 2 threads, the share of time in the eigen solve,
 * in the rest of the evaluation (rating, model, excitations, assessment) and in the
 * NLopt refinement (which rates the pair at every step), and the wall time. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "meshtune/io.h"

int main(void)
{
    static mt_gearbox gb;
    static mt_gearbox_rating r;
    static mt_ext_list ext[MT_MAX_EXT_SOURCES];
    mt_error e;
    mt_search_ctx ctx;
    if (mt_config_load("configs/wt1700.yaml", &gb, &e) || mt_gearbox_rate(&gb, &r, &e))
        return 1;
    for (int i = 0; i < gb.n_ext; i++)
        if (mt_ext_modes_load("configs/wt1700.yaml", &gb.ext[i], &ext[i], &e))
            return 1;
    if (mt_search_prepare(&gb, &r, ext, gb.n_ext, MT_FID_TORSIONAL, &ctx, &e))
        return 1;
    mt_candidate *c0;
    int n = mt_search_enumerate(&ctx, &c0, &e);
    if (n < 0)
        return 1;
    mt_candidate *c = malloc((size_t)n * sizeof *c);
    for (int threads = 1; threads <= 2; threads++) {
        memcpy(c, c0, (size_t)n * sizeof *c);
        double t0 = mt_clock();
        if (mt_search_run(&ctx, c, n, threads, 32, NULL, NULL, NULL, &e))
            return 1;
        double wall = mt_clock() - t0, tr = 0, tm = 0, te = 0;
        int feas = 0;
        for (int i = 0; i < n; i++) {
            tr += c[i].t_refine;
            tm += c[i].t_modal;
            te += c[i].t_eigen;
            feas += c[i].feasible;
        }
        double tot = tr + tm;
        printf("bench search: %d thread(s): %d candidates (%d feasible) in %.2f s wall: %.0f candidates/s; "
               "time shares: eigen solve %.1f %%, rest of the evaluation %.1f %%, NLopt refinement with rating %.1f %%\n",
               threads, n, feas, wall, n / wall, 100 * te / tot, 100 * (tm - te) / tot, 100 * tr / tot);
    }
    free(c);
    free(c0);
    for (int i = 0; i < MT_MAX_EXT_SOURCES; i++)
        mt_ext_list_free(&ext[i]);
    return 0;
}
