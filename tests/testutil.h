/* Shared helpers for meshtune's cmocka tests. */
#ifndef MESHTUNE_TESTUTIL_H
#define MESHTUNE_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#define DEG (M_PI / 180.0)

/* |got - want| <= tol, with both numbers in the failure message. */
#define assert_near(got, want, tol)                                                    \
    do {                                                                               \
        double g_ = (got), w_ = (want), t_ = (tol);                                    \
        if (!(fabs(g_ - w_) <= t_))                                                    \
            fail_msg("%s = %.10g, expected %.10g +- %.3g", #got, g_, w_, t_);          \
    } while (0)

/* Relative tolerance. */
#define assert_rel(got, want, rel)                                                     \
    do {                                                                               \
        double g_ = (got), w_ = (want), r_ = (rel);                                    \
        if (!(fabs(g_ - w_) <= r_ * fabs(w_)))                                         \
            fail_msg("%s = %.10g, expected %.10g within %.3g %%", #got, g_, w_, r_ * 100); \
    } while (0)

#endif
