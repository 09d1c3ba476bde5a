/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_surrogate.h -- fitted MTU and ligament lengths and moment arms as
 * functions of the joint coordinates (lib/surrogate.c).
 *
 * Include after msk.h.  (To be included by msk.h.)
 *
 * For every muscle and ligament the length L(q) is fitted over the free
 * coordinates its path crosses (msk_path_crosses; independent, not locked:
 * 1 to 4 of them in the default model) by a tensor-product cubic B-spline
 * interpolating the exact path (msk_path_eval) on a uniform grid over each
 * coordinate's range (the exact path is not trusted beyond it: bflh_r's
 * wrap fails past 128 deg of knee flexion), extrapolated by its end cubics
 * up to a margin beyond.  Elements that cross the same
 * coordinates share one grid (one set of poses per node; one set of basis
 * weights per evaluation).  The moment arms are the analytic derivative of
 * the fit, r_c = -dL/dq_c, with coupled coordinates following their driver
 * (the patella follows knee_angle).  Over OpenSim-style ellipsoid wraps the
 * model's moment arm (msk_path_moment_arm: tangent points held) differs from
 * -dL/dq by up to ~1 mm: the fit follows -dL/dq, so that MTU speed and
 * generalised force are exactly dual (dL/dt = -sum r_c qd_c).  Locked
 * coordinates are held at their default values.  Where the exact path is
 * discontinuous (a wrap switching: psoas_r jumps by 5-7 mm near the hip
 * adduction limits) the fit is smooth and errs by up to half the jump in
 * length.  msk_surr_eval and _eval_all use scratch memory in the fit: one
 * thread per msk_surr.  Units SI/radians. */
#ifndef MSK_SURROGATE_H
#define MSK_SURROGATE_H

typedef struct msk_surr msk_surr;

#define MSK_SURR_MAXD 4         /* crossed coordinates per element */

typedef struct msk_surr_opts {
	/* grid spacing of the rotational coordinates (rad) for elements
	 * crossing 1-2, 3 and 4 coordinates [MSK_SURR_H12, _H3, _H4];
	 * translations: range / 24 */
	double h12, h3, h4;
	double margin;          /* cubic extrapolation beyond each range, rad (clamped
	                         * further out) [MSK_SURR_MARGIN] */
} msk_surr_opts;

#define MSK_SURR_DEG (3.14159265358979323846 / 180)
#define MSK_SURR_H12 (2.5 * MSK_SURR_DEG)
#define MSK_SURR_H3 (7.5 * MSK_SURR_DEG)
#define MSK_SURR_H4 (15.0 * MSK_SURR_DEG)
#define MSK_SURR_MARGIN (10.0 * MSK_SURR_DEG)

void msk_surr_opts_default(msk_surr_opts *o);

/* Fit every muscle (placeholders: constant length) and ligament of m
 * (m must outlive it; o NULL: defaults).  0 or MSK_E* (a failed path
 * evaluation at a grid node: err names the element and the posture). */
int msk_surr_new(const msk_model *m, const msk_surr_opts *o, msk_surr **out, msk_err *err);
void msk_surr_free(msk_surr *s);

/* The coordinates element (kind 0 muscle, 1 ligament) i depends on in the
 * fit: returns their number d (0..MSK_SURR_MAXD), c[0..d-1]. */
int msk_surr_cross(const msk_surr *s, int kind, int i, int c[MSK_SURR_MAXD]);
/* Length of element i at q (m; only the coordinates of msk_surr_cross are
 * read) and, when r is not NULL, its moment arms r[k] = -dL/dq_c[k]. */
double msk_surr_eval(const msk_surr *s, int kind, int i, const double *q, double r[MSK_SURR_MAXD]);
/* Every element at once (one set of basis weights per grid): lengths
 * lm[nmus], ll[nlig]; moment arms rm[nmus * MSK_SURR_MAXD],
 * rl[nlig * MSK_SURR_MAXD] in the order of msk_surr_cross. */
void msk_surr_eval_all(const msk_surr *s, const double *q, double *lm, double *rm, double *ll, double *rl);

/* The fit of m (as msk_surr_new) from a cache, built and stored there when
 * the cache has none or a damaged one: one file per model content (a hash
 * of the model as msk_model_write writes it) and options, in dir (NULL:
 * $XDG_CACHE_HOME/msk, else $HOME/.cache/msk).  A file is used only when
 * its header, sizes, indices (against m), checksum and exact paths at two
 * nodes of every group agree; it is written to a temporary file renamed
 * over the name, so processes that build at once are safe.  *status (may be
 * NULL): MSK_SURR_LOADED, _STORED (built, stored), _REBUILT (a damaged or
 * stale file replaced), _BUILT (built, no cache folder or not writable).
 * 0 or the MSK_E* of msk_surr_new; a cache that cannot be used is never an
 * error. */
enum { MSK_SURR_LOADED, MSK_SURR_STORED, MSK_SURR_REBUILT, MSK_SURR_BUILT };
int msk_surr_cached(const msk_model *m, const msk_surr_opts *o, const char *dir, msk_surr **out,
                    int *status, msk_err *err);

/* Grid nodes (exact path evaluations) of the fit and its build time, s. */
long msk_surr_nodes(const msk_surr *s);
double msk_surr_build_time(const msk_surr *s);

#endif
