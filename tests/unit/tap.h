/* SPDX-License-Identifier: BSD-2-Clause */
/* tap.h -- a tiny TAP producer for the lib unit tests. */
#ifndef TAP_H
#define TAP_H
#include <math.h>
#include <stdio.h>
#include <string.h>
static int tap_n = 0, tap_fail = 0;
#define ok(cond, ...) do { int c_ = (cond); ++tap_n; if (!c_) ++tap_fail; \
	printf("%sok %d - ", c_ ? "" : "not ", tap_n); printf(__VA_ARGS__); printf("\n"); \
	if (!c_) printf("#   at %s:%d\n", __FILE__, __LINE__); } while (0)
/* |got - want| <= tol (absolute); NaN never passes */
#define near(got, want, tol, ...) do { double g_ = (got), w_ = (want), t_ = (tol); \
	int c_ = fabs(g_ - w_) <= t_; ++tap_n; if (!c_) ++tap_fail; \
	printf("%sok %d - ", c_ ? "" : "not ", tap_n); printf(__VA_ARGS__); \
	printf(" (got %.12g, want %.12g, tol %.3g)\n", g_, w_, t_); \
	if (!c_) printf("#   at %s:%d\n", __FILE__, __LINE__); } while (0)
static inline int tap_done(void) { printf("1..%d\n", tap_n); return tap_fail ? 1 : 0; }
#endif
