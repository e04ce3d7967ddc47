/* Benchmark: modal solves per second of the wt1700 drivetrain (torsional and
 * planar), the whole mt_modes_solve (assembly, dsygvd, energy shares, families)
 * beside a bare LAPACKE_dsygvd on the same K and M in the same run, and the ratio.
 * OpenBLAS single-threaded (the Makefile sets OPENBLAS_NUM_THREADS=1). */
#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "meshtune/io.h"

int main(void)
{
    static mt_gearbox gb;
    static mt_gearbox_rating r;
    mt_error e;
    if (mt_config_load("configs/wt1700.yaml", &gb, &e) || mt_gearbox_rate(&gb, &r, &e))
        return 1;
    mt_damping d = {gb.modal_damping, 0.0};
    for (int f = 0; f < 2; f++) {
        mt_model *m;
        if (mt_model_from_gearbox(&gb, &r, (mt_fidelity)f, &d, &m, &e))
            return 1;
        const int n = m->n;
        double *K = malloc((size_t)n * n * sizeof *K), *A = malloc((size_t)n * n * sizeof *A);
        double *B = malloc((size_t)n * n * sizeof *B), *w = malloc((size_t)n * sizeof *w);
        mt_model_matrices(m, K, NULL);
        double t0 = mt_clock();
        long k = 0;
        for (; (k & 63) || mt_clock() - t0 < 1.5; k++) {
            mt_modes *md;
            if (mt_modes_solve(m, &d, &md, &e))
                return 1;
            mt_modes_destroy(md);
        }
        double full = (mt_clock() - t0) / k;
        t0 = mt_clock();
        long j = 0;
        for (; (j & 63) || mt_clock() - t0 < 1.5; j++) {
            memcpy(A, K, (size_t)n * n * sizeof *A);
            memset(B, 0, (size_t)n * n * sizeof *B);
            for (int i = 0; i < n; i++)
                B[(size_t)i * n + i] = m->mass[i];
            if (LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', n, A, n, B, n, w))
                return 1;
        }
        double bare = (mt_clock() - t0) / j;
        printf("bench modal: %-9s %2d DOFs: mt_modes_solve %8.0f solves/s (%6.1f us), bare LAPACKE_dsygvd "
               "%8.0f solves/s (%6.1f us), ratio %.2f\n",
               f ? "planar" : "torsional", n, 1 / full, 1e6 * full, 1 / bare, 1e6 * bare, full / bare);
        free(K); free(A); free(B); free(w);
        mt_model_destroy(m);
    }
    return 0;
}
