/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_util.h -- base layer: the constants and 3-vector helpers every layer
 * shares (one definition each).  Included by msk.h. */
#ifndef MSK_UTIL_H
#define MSK_UTIL_H

#include <math.h>

#define MSK_PI 3.14159265358979323846
#define MSK_RAD_PER_DEG (MSK_PI / 180)   /* x degrees = x * MSK_RAD_PER_DEG rad */
#define MSK_DEG_PER_RAD (180 / MSK_PI)   /* x rad = x * MSK_DEG_PER_RAD degrees */

/* The one rule for a count derived from a user's number (a duration over a
 * step, a range over a grid spacing): *n = floor(span / step + slack), slack
 * the rounding allowance (1e-9 to count whole steps, 0.5 for the nearest).
 * Returns 0, or MSK_ERANGE (*n untouched) when span or step is not finite,
 * step is not positive, or the count is negative or above max, so that no
 * such number overflows an integer or makes a loop without end. */
int msk_step_count(double span, double step, double slack, long max, long *n);

/* 3-vectors, output last (as msk_v3_cross, msk_kin.h); r may alias a or b. */
static inline double msk_v3_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double msk_v3_norm(const double a[3]) { return sqrt(msk_v3_dot(a, a)); }
/* r = a - b */
static inline void msk_v3_sub(const double a[3], const double b[3], double r[3])
{
	r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2];
}
/* r = a + t b */
static inline void msk_v3_axpy(const double a[3], double t, const double b[3], double r[3])
{
	r[0] = a[0] + t * b[0]; r[1] = a[1] + t * b[1]; r[2] = a[2] + t * b[2];
}
/* |a - b| */
static inline double msk_v3_dist(const double a[3], const double b[3])
{
	double d[3];
	msk_v3_sub(a, b, d);
	return msk_v3_norm(d);
}
/* v scaled to unit length (left as it is when zero) */
static inline void msk_v3_unit(double v[3])
{
	double l = msk_v3_norm(v);
	if (l > 0) { v[0] /= l; v[1] /= l; v[2] /= l; }
}

/* A seeded pseudo-random stream, the same numbers for a seed on every run
 * (splitmix64, Steele, Lea & Flood 2014: 64-bit state, period 2^64).
 * msk_rng_uniform: (0, 1), never 0 or 1, 53-bit resolution;
 * msk_rng_normal: standard normal by the Box-Muller transform (one value per
 * two uniforms: sqrt(-2 ln u1) cos(2 pi u2)). */
typedef struct msk_rng { unsigned long long s; } msk_rng;
void msk_rng_seed(msk_rng *r, unsigned long long seed);
unsigned long long msk_rng_next(msk_rng *r);
double msk_rng_uniform(msk_rng *r);
double msk_rng_normal(msk_rng *r);

/* seconds on the monotonic clock (wall time; for elapsed times and deadlines) */
double msk_wall_s(void);

#endif
