/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_motion.h -- kinematics tables mapped onto a model (included by msk.h only).
 *
 * One place where a table of kinematics, as msk and OpenSim write them, is
 * turned into the coordinates of a model, so that every tool that reads
 * kinematics (invdyn, gaitfit, simulate's initial state) maps it the same way.
 * A coordinate's value is the column named as the coordinate
 * ("hip_flexion_r", "hip_flexion_r[deg]") or its OpenSim 4 state path
 * ("/jointset/hip_r/hip_flexion_r/value"); its speed is "<coord>.speed" or
 * ".../<coord>/speed"; a muscle's activation is "<muscle>.activation" or
 * "/forceset/<muscle>/activation"; a fibre length "/forceset/<muscle>/fiber_length"
 * (m) or ".../normalized_fiber_length" (of lopt).  Units: a unit in brackets wins (deg,
 * rad, m, deg/s, rad/s, m/s); otherwise a .mot/.sto header's inDegrees
 * applies to rotational coordinates (translations are metres); a rotational
 * column with neither is an error, and so is a unit that contradicts the
 * header's inDegrees (mixed degrees).  A state path must name a coordinate
 * of the model (else MSK_ENOTFOUND at its column), on the joint the model
 * has it on when the model has that joint (a joint the model lacks -- a
 * model whose knee joint is called otherwise -- is mapped by the
 * coordinate's name, with a line in warn), as .../value or .../speed; a
 * speed column needs its value column.  Every cell of the table must be a finite
 * number, times must increase; columns that map to nothing are listed in one
 * line of warn.
 */
#ifndef MSK_MOTION_H
#define MSK_MOTION_H

typedef struct msk_motion {
	long n;                 /* frames */
	int ncoord, nmus;       /* the model's counts */
	double *t;              /* [n] time, s */
	double *q;              /* [n * ncoord] rad or m, row per frame; coupled
	                         * coordinates set from their driver, absent ones
	                         * at their default */
	double *qd;             /* [n * ncoord] speeds when the table has any
	                         * speed column (absent ones 0), else NULL */
	double *act;            /* [n * nmus] activations when any column, else NULL */
	int *col, *scol;        /* [ncoord] column of each value / speed, -1 none */
	int *acol;              /* [nmus] column of each activation, -1 none */
	double *lm;             /* [n * nmus] fibre lengths (m) when any column
	                         * (/forceset/<m>/fiber_length, or
	                         * normalized_fiber_length times lopt), absent
	                         * ones 0, else NULL */
	int *lcol;              /* [nmus] column of each fibre length, -1 none */
	char *lnorm;            /* [nmus] 1: that column is normalised by lopt */
	long *line;             /* [n] source line of each frame */
	int nunmapped;          /* columns that map to nothing (listed in warn) */
	char file[256];
} msk_motion;

/* flags */
enum {
	MSK_MOTION_ALL = 1,     /* every independent coordinate that is not
	                         * locked must have a value column
	                         * (MSK_ENOTFOUND: "missing coordinate 'x'") */
	MSK_MOTION_DEG = 2      /* msk_motion_find: a rotation in a TSV with no
	                         * unit (and no inDegrees) is in degrees */
};

/* Without a model: the value column *col of coordinate coord (type
 * MSK_COORD_ROT or _TRANS) in t, by the same names as msk_motion_from_tab,
 * and the factor *si from its numbers to rad (m).  MSK_ENOTFOUND when it
 * is missing (a speed column without it says so), MSK_EPARSE for a
 * coordinate given twice, a bad state path or a unit as above. */
int msk_motion_find(const msk_tab *t, const char *coord, int type, int flags, int *col, double *si, msk_err *err);

int msk_motion_from_tab(const msk_tab *t, const msk_model *m, int flags,
                        msk_motion **out, msk_msgs *warn, msk_err *err);
/* Read path (msk_tab_read) and map it. */
int msk_motion_read(const char *path, const msk_model *m, int flags,
                    msk_motion **out, msk_msgs *warn, msk_err *err);
void msk_motion_free(msk_motion *mo);
/* The state of frame r into the arrays given (each may be NULL): q[ncoord]
 * and qd[ncoord] where the table has the coordinate's value / speed (the
 * coupled coordinates recomputed), a[nmus] and lm[nmus] where it has the
 * muscle's activation / fibre length; other entries are left as they are. */
void msk_motion_state(const msk_motion *mo, const msk_model *m, long r, double *q, double *qd, double *a, double *lm);
/* Negate coordinate c in every frame (value and speed; a model whose sign
 * convention differs: gait2392's knee_angle is negative in flexion) and
 * recompute the coordinates coupled to it.  0 or MSK_EINVAL (coupled c). */
int msk_motion_negate(msk_motion *mo, const msk_model *m, int c);
/* A line in warn for every mapped coordinate whose values lie outside its
 * range in more than half of the frames (a sign convention that differs?).
 * Returns the number of such coordinates. */
int msk_motion_check_range(const msk_motion *mo, const msk_model *m, msk_msgs *warn);

#endif
