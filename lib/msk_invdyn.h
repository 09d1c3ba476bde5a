/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_invdyn.h -- inverse dynamics (lib/invdyn.c; included by msk.h only).
 *
 * Recursive Newton-Euler on the model's tree.  The forward pass carries each
 * body's pose, angular velocity and acceleration and the acceleration of
 * its centre of mass down the tree as second-order Taylor jets in time of
 * the joint transforms (msk_kin_joint's construction with the joint
 * functions' first and second derivatives, couplers included), so that the
 * velocity-product terms of the coupled walker knee and the patella are
 * exact, not differenced.  The backward pass sums, from the leaves up, the
 * wrench each joint must pass to its subtree (inertial wrench minus gravity
 * minus the external loads); the generalised force of an independent
 * coordinate is that wrench's power on the joint's motion per unit speed of
 * the coordinate (msk_kin_joint_rate), summed over every joint the
 * coordinate moves -- so the load of a coupled coordinate (patella, the
 * knee's secondary axes) goes to its independent coordinate by the chain
 * rule, as OpenSim's inverse dynamics does.  Coupled coordinates get 0.
 * A free root (6 coordinates from ground) gives the residual forces and
 * moments of the motion and the loads.
 */
#ifndef MSK_INVDYN_H
#define MSK_INVDYN_H

/* A skeleton copy of m (bodies, joints, coordinates, markers; no muscles:
 * what inverse dynamics and marker IK need) in which a
 * root joint from ground that has no coordinate (a weld: the default
 * model's pelvis) becomes a 6-DoF joint with the coordinates
 * <body>_tilt, _list, _rotation (z, x, y body-fixed, as OpenSim's
 * ground_pelvis), _tx, _ty, _tz (along ground axes), starting at the weld's
 * pose.  A root that has coordinates already (gait2392) is copied as it is.
 * 0 or MSK_E*. */
int msk_invdyn_free_root(const msk_model *m, msk_model **out, msk_err *err);

/* An external load on a body: force f (N) at point p (m) plus a torque t
 * (N m), f and t expressed in body f_in's frame, p in body p_in's (0 =
 * ground), as OpenSim's ExternalForce. */
typedef struct msk_invdyn_load {
	int body;
	int f_in, p_in;
	double f[3], p[3], t[3];
} msk_invdyn_load;

/* Generalised forces tau[ncoord] (N m or N; coupled coordinates 0) that
 * produce the accelerations qdd at (q, qd) with the loads (which act on
 * the model besides gravity).  q, qd, qdd: every coordinate (the coupled
 * ones are recomputed from their drivers).  root (may be NULL): the wrench
 * the root joint passes to the whole tree, force [0..2] and moment about
 * the ground origin [3..5], in ground.  0 or MSK_E*. */
int msk_invdyn_solve(const msk_model *m, const double *q, const double *qd, const double *qdd,
                     int nload, const msk_invdyn_load *load, double *tau, double root[6]);

/* The mass matrix M[ncoord * ncoord] (row-major, symmetric) over the
 * independent coordinates at q: column j is the generalised force of a unit
 * acceleration of coordinate j at rest without gravity (the coupled
 * coordinates' rows and columns are 0).  tau = M qdd + msk_invdyn_solve(q,
 * qd, 0); forward dynamics solves it for qdd.  0 or MSK_E*. */
int msk_invdyn_mass(const msk_model *m, const double *q, double *M);

/* Joint kinematics of every body at (q, qd, qdd): for body b, pose[b],
 * angular velocity w[3b..], angular acceleration al[3b..] and the
 * acceleration of its centre of mass ac[3b..] (all in ground); any output
 * may be NULL.  What the forward pass of msk_invdyn_solve uses. */
int msk_invdyn_kin(const msk_model *m, const double *q, const double *qd, const double *qdd,
                   msk_pose *pose, double *w, double *al, double *vc, double *ac);

/* ---- processing of sampled coordinates as OpenSim's inverse dynamics tool ---- */
/* OpenSim's Signal::LowpassIIR after Storage::pad: the n samples x (step dt)
 * padded at both ends by n/2 samples reflected about the end points
 * (value and slope kept), then a 3rd-order Butterworth low-pass (bilinear,
 * pre-warped) run forward and backward (zero phase; its first 4 samples
 * copied from the input on each pass, as OpenSim does), and the pad
 * removed.  y[n] may be x.  MSK_ERANGE when fc >= 1/(2 dt) (OpenSim would
 * silently use 0.49 fs), MSK_EINVAL for n < 4.
 * When ypad is not NULL it receives the n + 2 (n/2) padded, filtered
 * samples (OpenSim splines those) */
int msk_invdyn_lowpass(double dt, double fc, int n, const double *x, double *y, double *ypad);

/* Natural quintic interpolating spline through (x[i], y[i]), i < n (x
 * increasing, n >= 3): piecewise quintic, C4, third and fourth derivatives 0
 * at both ends -- the spline OpenSim's GCVSplineSet(5, ...) builds when the
 * error variance is 0 (GCVSPL, Woltring 1986), which is how the inverse
 * dynamics tool differentiates the coordinates. */
typedef struct msk_invdyn_spline msk_invdyn_spline;
int msk_invdyn_spline_new(int n, const double *x, const double *y, msk_invdyn_spline **out);
void msk_invdyn_spline_free(msk_invdyn_spline *s);
/* value, first and second derivative at x (outside the knots: the end
 * intervals' polynomials) */
double msk_invdyn_spline_eval(const msk_invdyn_spline *s, double x, double *d1, double *d2);

/* ---- external loads over time ---- */
/* One ExternalForce: columns of the data table for force, point and torque
 * (-1: absent; no point = the body origin, no torque = 0). */
typedef struct msk_invdyn_force {
	char name[MSK_NAME];
	int body, f_in, p_in;
	int fc[3], pc[3], tc[3];
	long line;              /* where it was declared (XML line, or the table header) */
} msk_invdyn_force;

typedef struct msk_invdyn_loads {
	int n;
	msk_invdyn_force *f;
	char file[256];         /* the data table */
	double t0, t1;          /* its time span */
	long line0, line1;      /* its first and last data lines */
	int ncol;
	msk_fn *col;            /* natural cubic spline of each table column (unused ones constant 0) */
} msk_invdyn_loads;

/* OpenSim's ExternalLoads document (libxml2; no network, no external
 * entities, no DTD): its ExternalForce objects (isDisabled ones skipped),
 * each on a body of m, with the data file its <datafile> names (relative to
 * the XML's folder) unless data is given.  Identifiers name the columns:
 * force_identifier "ground_force_v" -> ground_force_vx, _vy, _vz.  Every cell
 * of the columns used must be a finite number.  Errors name the file and
 * line (an unknown body: the XML line of its ExternalForce). */
int msk_invdyn_loads_xml(const char *xml, const char *data, const msk_model *m,
                         msk_invdyn_loads **out, msk_err *err);
/* A plain table of foot forces in OpenSim's column convention, all in
 * ground: for each prefix P with columns P ground_force_vx/vy/vz (and
 * optionally P ground_force_px/py/pz, P ground_torque_x/y/z), a force on the
 * body that map names ("P=BODY,..."; "-" for the empty prefix) or, without
 * map, on calcn_r for the prefixes "", "r_", "R_", "right_" and on calcn_l
 * for "l_", "L_", "1_", "left_". */
int msk_invdyn_loads_table(const char *data, const char *map, const msk_model *m,
                           msk_invdyn_loads **out, msk_err *err);
/* The loads at time t into out[L->n] (the splines inside the span, the end
 * values outside). */
void msk_invdyn_loads_eval(const msk_invdyn_loads *L, double t, msk_invdyn_load *out);
void msk_invdyn_loads_free(msk_invdyn_loads *L);

/* ---- the inverse dynamics tool's pipeline ---- */
typedef struct msk_invdyn_opts {
	double fc;              /* low-pass cut-off, Hz; <= 0: no filter [6] */
	double t0, t1;          /* time range (t0 > t1: the whole motion) */
} msk_invdyn_opts;

typedef struct msk_invdyn_res {
	long n;                 /* frames: the motion's samples inside the range */
	int ncoord;
	double *t;              /* [n] */
	double *q, *qd, *qdd;   /* [n * ncoord]: filtered, from the spline */
	double *tau;            /* [n * ncoord] generalised forces */
	double *root;           /* [n * 6] root wrench (msk_invdyn_solve) */
} msk_invdyn_res;

void msk_invdyn_opts_default(msk_invdyn_opts *o);
/* Process the motion as OpenSim's InverseDynamicsTool: every independent
 * coordinate low-pass filtered (msk_invdyn_lowpass; the motion must be
 * evenly sampled), splined (msk_invdyn_spline) and differentiated; coupled
 * ones from their drivers; then msk_invdyn_solve at each sample inside the
 * range with the loads (may be NULL).  Errors: MSK_ERANGE for a cut-off at or
 * above the Nyquist frequency and for loads that do not cover the range
 * (err names the data file and its last line), MSK_EPARSE for uneven
 * sampling (file:line). */
int msk_invdyn_run(const msk_model *m, const msk_motion *mo, const msk_invdyn_loads *L,
                   const msk_invdyn_opts *o, msk_invdyn_res **out, msk_err *err);
void msk_invdyn_res_free(msk_invdyn_res *r);

/* ---- actuator sizing ---- */
typedef struct msk_invdyn_size {
	double tpk, trms;       /* peak |torque|, RMS torque (N m or N) */
	double ppos, pneg;      /* peak positive and negative power (W; pneg <= 0) */
	double wpk;             /* peak |speed| (rad/s or m/s) */
	double work_pos, work_neg; /* positive and negative work over the range (J) */
} msk_invdyn_sizing;
/* What an actuator on coordinate c must deliver over r's range when it
 * provides the fraction frac of the net generalised force: torques and
 * powers times frac * scale (scale: 1, 1/mass for per kg, ...); speeds as
 * they are.  Work by the trapezoidal rule on the positive and negative parts
 * of the power. */
void msk_invdyn_size(const msk_invdyn_res *r, int c, double frac, double scale, msk_invdyn_sizing *out);

#endif
