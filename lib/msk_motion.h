/* msk_motion.h -- kinematics tables mapped onto a model (included by msk.h only).
 *
 * One place where a table of kinematics, as msk and OpenSim write them, is
 * turned into the coordinates of a model, so that every tool that reads
 * kinematics (invdyn, gaitfit, simulate's initial state) maps it the same way.
 * A coordinate's value is the column named as the coordinate
 * ("hip_flexion_r", "hip_flexion_r[deg]") or its OpenSim 4 state path
 * ("/jointset/hip_r/hip_flexion_r/value"); its speed is "<coord>.speed" or
 * ".../<coord>/speed"; a muscle's activation is "<muscle>.activation" or
 * "/forceset/<muscle>/activation".  Units: a unit in brackets wins (deg,
 * rad, m, deg/s, rad/s, m/s); otherwise a .mot/.sto header's inDegrees
 * applies to rotational coordinates (translations are metres); a rotational
 * column with neither is an error.  Every cell of the table must be a finite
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
	long *line;             /* [n] source line of each frame */
	char file[256];
} msk_motion;

/* flags */
enum {
	MSK_MOTION_ALL = 1      /* every independent coordinate that is not
	                         * locked must have a value column
	                         * (MSK_ENOTFOUND: "missing coordinate 'x'") */
};

int msk_motion_from_tab(const msk_tab *t, const msk_model *m, int flags,
                        msk_motion **out, msk_msgs *warn, msk_err *err);
/* Read path (msk_tab_read) and map it. */
int msk_motion_read(const char *path, const msk_model *m, int flags,
                    msk_motion **out, msk_msgs *warn, msk_err *err);
void msk_motion_free(msk_motion *mo);
/* Negate coordinate c in every frame (value and speed; a model whose sign
 * convention differs: gait2392's knee_angle is negative in flexion) and
 * recompute the coordinates coupled to it.  0 or MSK_EINVAL (coupled c). */
int msk_motion_negate(msk_motion *mo, const msk_model *m, int c);
/* A line in warn for every mapped coordinate whose values lie outside its
 * range in more than half of the frames (a sign convention that differs?).
 * Returns the number of such coordinates. */
int msk_motion_check_range(const msk_motion *mo, const msk_model *m, msk_msgs *warn);

#endif
