/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_track.h -- muscle-driven tracking of a whole gait cycle of both legs
 * with a free pelvis and foot-ground contact (lib/track.c; estimation
 * layer, included by msk.h).
 *
 * The method is OpenSim's computed muscle control (Thelen, Anderson & Delp
 * 2003; Thelen & Anderson 2006) on msk's forward simulation: the fast mode
 * (fitted muscle paths, forces as joint torques), rigid tendons, a free
 * pelvis and the model's contact spheres on a level floor.  Every control
 * interval (sub steps of the integration step) at the simulated state x:
 *   1. desired accelerations of every free coordinate (pelvis 6, both legs)
 *        qdd* = qdd_ref + kv (qd_ref - qd) + kp (q_ref - q)
 *      from the reference (low-pass filtered as OpenSim's tools do, quintic
 *      splines: msk_invdyn_lowpass, msk_invdyn_spline);
 *   2. a trial of the interval with the muscles held at their activations
 *      (state saved and restored: msk_sim_state_save) gives the
 *      accelerations qdd0 of everything that is not the controls: gravity,
 *      velocity terms, contact, passive moments, ligaments, stops;
 *   3. one static optimisation (msk_so_solve: a sparse KKT system on
 *      CHOLMOD with an active set) over the interval's mean activations
 *      a_i, bounded by what activation dynamics can reach in the interval
 *      (msk_act_step with u = 0 and u = 1), the residual actuators of the
 *      pelvis and reserve torques at the joints r, and the acceleration
 *      errors e = qdd - qdd*:
 *        minimise  sum a_i^2 + w_r r^2 + w_e e^2
 *        subject to M (qdd0 + e + qdd* - qdd0) = M qdd0 + B (a - a0) + r
 *      where M is the mass matrix of the free-root skeleton
 *      (msk_invdyn_mass) and B = R(q) diag(F1) the generalised force per
 *      unit activation (surrogate moment arms, rigid-tendon active force at
 *      the current length and speed: msk_mtu_rigid);
 *   4. the excitations whose mean activation over the interval is a_i (the
 *      activation law inverted by bisection), then the interval simulated
 *      with them, the reserves as joint torques and the residuals as a
 *      wrench on the pelvis (msk_sim_add_root_wrench).
 * Before the run (opts.adjust), as OpenSim's RRA would: the locked lumbar
 * joint is set to the reference's mean over the cycle, the body masses are
 * scaled so that the model's weight is the force plates' mean vertical
 * force over the cycle, and the reference's pelvis height is shifted so
 * that the lowest contact sphere indents the floor by MSK_TRACK_SINK at
 * every sample (the shift low-pass filtered as the reference: the generic
 * model's legs are not the subject's, and the stance foot of the
 * subject's kinematics on msk's skeleton floats or sinks by centimetres).
 * Units SI and radians. */
#ifndef MSK_TRACK_H
#define MSK_TRACK_H

#define MSK_TRACK_SINK 0.006    /* median indentation of the lowest sphere, m */

typedef struct msk_track msk_track;

typedef struct msk_track_opts {
	double t0, t1;          /* the cycle in the reference's time, s; t1 <= t0:
	                         * between the first two right heel strikes of the
	                         * ground reactions (vertical force rising through
	                         * hs_thr) [-1, -1] */
	double hs_thr;          /* heel-strike threshold, N [20] */
	double step;            /* integration step, s [0.0005] */
	int sub;                /* integration steps per control interval [2] */
	double kp, kv;          /* tracking gains, 1/s^2, 1/s [100, 20] (CMC's) */
	double fc;              /* reference low-pass cut-off, Hz [6] */
	double w_e, w_ep;       /* weights of the squared acceleration errors of the
	                         * joints and of the pelvis, (rad/s^2)^-2 [1e4, 1e2] */
	double w_rf, w_rm;      /* pelvis residual force and moment weights,
	                         * N^-2, (N m)^-2 [1e-4, 1e-3] */
	double w_rsv;           /* joint reserve weight, (N m)^-2 [1] */
	double umin, umax;      /* excitation bounds [0, 1] */
	int adjust;             /* 1: lumbar, mass and pelvis-height adjustment [1] */
	double accept;          /* converged when the largest RMSE of the joint
	                         * angles is at most this, rad [5 deg] */
	double maxtime;         /* wall-time limit, s (0: none) [0] */
	void (*progress)(void *ctx, double done, double total);
	void *ctx;
} msk_track_opts;

void msk_track_opts_default(msk_track_opts *o);

/* Set up the tracking of reference mo (mapped onto msk_track_skel_of(m):
 * see msk_track_skeleton) by model m (welded root, muscles, contact
 * spheres; must outlive T) with the ground reactions L (NULL: none; then
 * o->t0 < o->t1 must be given).  Errors (err names the file, and the line
 * where there is one): a reference that lacks a free coordinate
 * (MSK_ENOTFOUND), reference or ground reactions that do not cover the
 * cycle, no two heel strikes (MSK_ERANGE), excitation bounds outside
 * [0, 1] or umin > umax (MSK_ERANGE), a model without contact spheres or
 * with a root that has coordinates (MSK_EUNSUP). */
int msk_track_new(const msk_model *m, const msk_motion *mo, const msk_invdyn_loads *L,
                  const msk_track_opts *o, msk_track **out, msk_err *err);
void msk_track_free(msk_track *T);

/* The free-root skeleton of m onto which the reference is read
 * (msk_invdyn_free_root; the caller frees it). */
int msk_track_skeleton(const msk_model *m, msk_model **out, msk_err *err);

/* Run the whole cycle.  0 when it converged (o->accept), MSK_ECONVERGE when
 * it ran through but missed it or hit the time limit (the frames so far are
 * valid), MSK_EDIVERGE when the simulation failed (the frames before are
 * valid), or another MSK_E*. */
int msk_track_run(msk_track *T, msk_err *err);

/* Results (valid after msk_track_run, also after a failure, up to nfr). */
typedef struct msk_track_res {
	int nfr;                /* frames: the start of every control interval and the end */
	int nc, nm;             /* coordinates of the skeleton (pelvis last 6), muscles */
	const msk_model *skel;  /* the adjusted skeleton (names, masses) */
	const msk_model *sim;   /* the adjusted model that was simulated (its root
	                         * weld at the initial pelvis pose) */
	double *t;              /* [nfr] reference time, s */
	double *q, *qref;       /* [nfr nc] simulated and reference coordinates */
	double *u, *a, *f;      /* [nfr nm] excitation, activation, tendon force (N) */
	double *grf, *grf_ref;  /* [nfr 6]: right Fx Fy Fz, left Fx Fy Fz (N, ground);
	                         * simulated (contact) and the plates (NaN without) */
	double *res;            /* [nfr 6] pelvis residuals: generalised forces of
	                         * tilt, list, rotation (N m), tx, ty, tz (N) */
	double *rsv;            /* [nfr nc] joint reserves (N m; 0 off the joints) */
	double *tau;            /* [nfr nc] net generalised force of the joints
	                         * (muscles + reserves), N m */
	int *free;              /* [nc] 1: a tracked coordinate */
	/* summary */
	double rmse[64];        /* per coordinate, rad or m (first 64) */
	double grf_rmse[3];     /* RMSE of the summed Fx Fy Fz against the plates, % BW */
	double bw;              /* body weight, N */
	double fext;            /* peak measured external force, N (0 without plates) */
	double com_h;           /* COM height of the initial posture above the floor, m */
	double res_f_rms, res_f_peak;   /* residual force magnitude, N */
	double res_m_rms, res_m_peak;   /* residual moment magnitude, N m */
	double rsv_ratio;       /* largest peak |reserve| / peak |net moment| over the joints */
	int rsv_worst;          /* coordinate of rsv_ratio */
	double ty_offset;       /* pelvis height shift of the reference, mean over the cycle, m */
	double ty_dev;          /* RMS of that shift about its mean, m */
	double mass_scale;      /* body mass factor */
	double t0, t1;          /* the cycle */
	double seconds;         /* wall time of msk_track_run */
	double u0[512];         /* initial activations (first 512 muscles) */
	double q0[64], qd0[64]; /* initial state of the skeleton (first 64) */
	double root_v0[6];      /* initial root twist given to the simulation */
} msk_track_res;

const msk_track_res *msk_track_result(const msk_track *T);

#endif
