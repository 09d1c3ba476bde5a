/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_ik.h -- marker-based inverse kinematics (included by msk.h only).
 *
 * Per frame, the weighted least squares OpenSim's InverseKinematicsTool
 * solves.  Simbody's Assembler, which OpenSim's IK drives, minimises
 *     sum_k w_k |p_k(q) - x_k|^2 / (2 W)  +  sum_c w_c (q_c - v_c)^2 / 2,
 * W = sum_k w_k over the markers present in the frame (its Markers goal is
 * half the weighted mean square, each QValue goal (q - v)^2 / 2 adopted with
 * the task's weight); msk minimises 2 W times it,
 *     sum_k w_k |p_k(q) - x_k|^2  +  W sum_c w_c (q_c - v_c)^2,
 * over the model's free coordinates (neither locked nor coupled; coupled
 * coordinates follow the one they depend on, locked ones keep their value),
 * with the range of every clamped coordinate as a bound.  p_k is model
 * marker k in ground, x_k its measured position (a missing marker drops out
 * of the sum for that frame), v_c a coordinate task's value.  The solver is
 * Levenberg-Marquardt on the analytic Jacobian (joint rates from
 * msk_kin_joint_rate), active-set bounds, Eigen's LDLT for the normal
 * equations; each frame starts from the q it is given (the previous frame's
 * solution: warm start).
 */
#ifndef MSK_IK_H
#define MSK_IK_H

typedef struct msk_ik_opts {
	int max_iter;       /* LM iterations per frame [100] */
	double tol;         /* stop when the largest step is below tol, rad or m [1e-9] */
	double rtol;        /* ... or when a step lowers the objective by less than rtol
	                     * times its value [1e-9]: with marker residuals Gauss-Newton
	                     * converges linearly, and beyond this the pose changes by
	                     * less than 1e-3 deg (Hamner trial) */
	int min_per_body;   /* a frame where a body that carries marker tasks has
	                     * fewer present is flagged [3] */
} msk_ik_opts;
void msk_ik_opts_default(msk_ik_opts *o);

typedef struct msk_ik msk_ik;
/* A solver for model m (kept by pointer: m must outlive it and not change
 * shape).  Every marker of the model is a task of weight 1 at first. */
msk_ik *msk_ik_new(const msk_model *m, const msk_ik_opts *o);
void msk_ik_free(msk_ik *ik);
/* Weight of model marker k (0 removes the task).  0 or MSK_EINVAL. */
int msk_ik_set_marker(msk_ik *ik, int k, double w);
double msk_ik_marker_weight(const msk_ik *ik, int k);   /* 0 when not a task */
/* Coordinate task on coordinate c: value v (rad or m) with weight w (0
 * removes it).  A locked coordinate's task has no effect.  0 or MSK_EINVAL. */
int msk_ik_set_coord(msk_ik *ik, int c, double w, double v);
/* Number of free coordinates the solver moves. */
int msk_ik_nfree(const msk_ik *ik);

typedef struct msk_ik_frame {
	double rms;         /* marker error over the markers used, m (root mean square) */
	double max;         /* largest marker error, m */
	int worst;          /* model marker of the largest error, -1 when none */
	int nused;          /* marker tasks present in the frame */
	int iters;          /* LM iterations */
	double cost;        /* the weighted sum above (the second form) at the solution */
	int nsparse;        /* bodies carrying marker tasks with fewer than
	                     * min_per_body of them present */
	int sparse_body;    /* the first such body, -1 when none */
	int sparse_n;       /* how many markers it had */
} msk_ik_frame;

/* Solve one frame.  x[3 * m->nmark]: measured position of each model marker
 * in ground, m (NaN: missing in this frame).  q[m->ncoord]: the start on
 * entry, the solution on return (coupled coordinates set).  err (may be
 * NULL) receives each marker's distance to its measurement (NaN when it is
 * missing or not a task).  0, MSK_EINVAL (NaN in q, no marker present),
 * MSK_ECONVERGE (singular system: fewer markers than the free coordinates
 * need; q is left at the best point found). */
int msk_ik_solve(msk_ik *ik, const double *x, double *q, double *err, msk_ik_frame *res);

/* Model marker positions in ground at q (coupled set): x[3 * m->nmark]. */
void msk_ik_markers(const msk_model *m, const double *q, double *x);

/* ---- driving the solver from a .trc and a task list ---- */
/* trc_of[k] for every model marker k: its column in trc, -1 when the trial
 * lacks it.  Returns how many model markers the trial has. */
int msk_ik_map_trc(const msk_model *m, const msk_trc *trc, int *trc_of);
/* Targets of frame f: x[3 * m->nmark] (NaN for markers the trial lacks or
 * has a gap for). */
void msk_ik_targets(const msk_model *m, const msk_trc *trc, const int *trc_of, long f, double *x);

typedef struct msk_ik_task {
	char name[MSK_NAME];
	int coord;          /* 0 marker task (IKMarkerTask), 1 coordinate task */
	int apply;
	double weight;
	int value_type;     /* coordinate tasks: 0 default_value, 1 manual_value, 2 from_file */
	double value;       /* manual value as written: rad or m (OpenSim uses it as the coordinate's q) */
	long line;
} msk_ik_task;

typedef struct msk_ik_setup {
	char file[256];
	char name[MSK_NAME];
	char model_file[512], marker_file[512], coordinate_file[512], output_file[512];
	double t0, t1;      /* time_range (t0 > t1: not given) */
	int has_range;
	double accuracy;
	int ntask;
	msk_ik_task *task;
} msk_ik_setup;
/* Read an <InverseKinematicsTool> (or a bare <IKTaskSet> file).  File names
 * are kept as written, relative to the set-up's folder (the caller resolves
 * them).  0 or MSK_EPARSE with file:line. */
int msk_ik_setup_read(const char *path, msk_ik_setup **out, msk_err *err);
void msk_ik_setup_free(msk_ik_setup *s);

/* A motion of model m from a table (TSV with units, or .mot/.sto with
 * inDegrees): a time column and any of the model's coordinates, read by
 * msk_motion_read (plain names or OpenSim 4 state paths; rotations in deg or
 * rad, translations in m, cm or mm; a .mot/.sto column without unit follows
 * inDegrees).  Coordinates the table lacks keep their
 * default; coupled ones follow.  *time[nrow], *q[nrow * ncoord] (caller
 * frees).  Columns that are not coordinates are counted in *nskip.  0 or
 * MSK_E* with file:line:col. */
int msk_ik_motion_read(const msk_model *m, const char *path, long *nrow, double **time, double **q,
                       int *nskip, msk_err *err);

/* Set the tasks of a set-up on ik: every marker weight 0 first, then each
 * applied IKMarkerTask's weight; IKCoordinateTasks with their value
 * (default_value: the coordinate's default).  A task that names a marker or
 * coordinate the model lacks goes to unknown (one line each, with the
 * set-up's file:line) and is ignored; from_file tasks get their weight and,
 * until msk_ik_cfile_set gives each frame its value, the default.
 * Returns the number of unknown names, or a negative MSK_E*. */
int msk_ik_apply_tasks(msk_ik *ik, const msk_model *m, const msk_ik_task *t, int n, const char *file,
                       msk_msgs *unknown, msk_err *err);

/* from_file coordinate tasks.  OpenSim's InverseKinematicsTool takes their
 * values from its <coordinate_file> through a GCVSplineSet of degree 5 with
 * zero error variance: the natural quintic interpolating spline
 * (msk_invdyn_spline), evaluated at each frame's time.  msk_ik_cfile_new
 * reads path (msk_motion_read: units, inDegrees, state paths) for the
 * applied from_file tasks of t[n] (setup: the set-up's file, for messages);
 * *out is NULL when there are none.  MSK_ENOTFOUND (file:line of the task)
 * when path is empty or lacks a task's coordinate.  msk_ik_cfile_set sets
 * those tasks on ik at time t: 0, or MSK_ERANGE outside the file's span. */
typedef struct msk_ik_cfile msk_ik_cfile;
int msk_ik_cfile_new(const msk_model *m, const char *path, const msk_ik_task *t, int n, const char *setup,
                     msk_ik_cfile **out, msk_err *err);
int msk_ik_cfile_set(msk_ik *ik, const msk_ik_cfile *cf, double t, msk_err *err);
void msk_ik_cfile_free(msk_ik_cfile *cf);

#endif
