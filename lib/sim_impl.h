/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_impl.h -- private to the simulation (lib/sim*.c): the state of a
 * simulation and the functions its files share.  Not part of the public
 * interface (msk.h does not include it).
 *
 *   sim.c          public API: msk_sim_new/free/start/step, accessors
 *   sim_build.c    joint classification, the ODE world built from the model
 *   sim_kin.c      model coordinates <-> ODE bodies: poses, hinge axes,
 *                  read-back after a step, coupled-knee projection
 *   sim_path.c     muscle and ligament paths: forces at path points, held
 *                  paths, the state's forces in the default mode
 *   sim_fibre.c    fibre-length states (implicit Euler / BDF2)
 *   sim_passive.c  passive joint moments and stops as ODE motor rows
 *   sim_fast.c     fast mode: fitted lengths and moment arms, joint torques
 *   sim_contact.c  loads from outside: ground contact, external joint torques
 */
#ifndef MSK_SIM_IMPL_H
#define MSK_SIM_IMPL_H

#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"

#include <math.h>

#include <ode/ode.h>

enum { J_WELD = 0, J_HINGE, J_BALL, J_DRIVEN, J_FREE };
enum { B_STATIC = 0, B_DYN, B_WELD, B_DRIVEN };

typedef struct sbody {
	int kind;
	int host;               /* body whose ODE body carries it (itself for B_DYN), 0 static */
	msk_pose off;           /* pose in the host frame (B_WELD) */
	dBodyID id;             /* B_DYN */
	double c[3];            /* B_DYN: composite centre of mass in the body frame */
	double mass;            /* B_DYN: composite mass */
	dMass dm;               /* B_DYN: its mass and inertia (ODE's body holds a step inertia
	                         * while it has contact rows: sim_contact_mass) */
	double wp[3];           /* B_DYN: angular velocity (world) before the last step */
	/* B_DRIVEN: derivative of the pose in the parent wrt the driving coordinate */
	double dR[9], dp[3];
} sbody;

typedef struct sjoint {
	int kind;
	int c[3];               /* free coordinates (hinge: c[0]; ball: r1 r2 r3) */
	int drv;                /* J_DRIVEN: driving coordinate */
	int drvj;               /* J_DRIVEN: joint of the driving coordinate (a hinge) */
	dJointID id, am;
	dJointID pm;            /* angular motor of the passive moments and damping (or 0) */
	dJointFeedback fb, fbm;
	double s;               /* hinge: rotation per unit coordinate |omega| */
	double u[3], xa[3];     /* hinge: screw axis (world) and a point on it */
	double dual[3][3];      /* ball: dual basis of the rotation-rate axes at q_n (sim_ball_dual, once per step) */
	double B[9];            /* ball: axes r1 r2 r3 as columns (in F) */
	double sig2;            /* ball: a2 . (a3 x a1) */
	double tau;             /* driven-body generalized force on this hinge, N m */
	int exact;              /* hinge: a plain rotation about a fixed axis (no re-aiming) */
	double qref;            /* exact hinge: coordinate value at ODE's zero angle */
	int fc[6];              /* free root with its own coordinates (an imported
	                         * ground_pelvis CustomJoint): r1 r2 r3 t1 t2 t3,
	                         * read back from the body (sim_root_coords); fc[0] < 0: none */
} sjoint;

/* passive moment and stop of one coordinate (sim_passive.c) */
struct pas { int on, stop; double k[4], th[2], klin, damp; };

struct msk_sim {
	const msk_model *m;
	int broken;             /* an ODE error stopped a step: only msk_sim_free is valid */
	msk_sim_opts o;
	dWorldID w;
	sbody *b;
	sjoint *j;
	int *cfree;
	double t, h;
	double *q, *qd, *qdd, *qs;      /* qs: scratch */
	msk_pose *P, *Pa, *Pb;           /* poses at q, q +- eps qd */
	/* muscles */
	double *u, *a, *lm, *lmt, *vmt, *ft;
	const double *lm_start; /* during msk_sim_start_state: given fibre lengths (NaN: equilibrium) */
	double *vm;                      /* fibre velocity of the last step (Newton's start) */
	double *ll, *lv, *lf;            /* ligaments: length, speed, force */
	msk_path *mp, *lp;               /* paths of the current state */
	double *dxdt;                    /* scratch */
	int started;
	struct pas *pas;                 /* per coordinate */
	int pstop;                       /* fast mode: stops as penalty rows in the passive motors */
	struct cpath *cp;                /* per muscle: reduced path held on its bodies */
	double *cq;                      /* per muscle: coordinates at its last exact path [nmus * ncoord] */
	long nexact, nheld;              /* path evaluations: exact, held */
	/* fast mode */
	const msk_surr *surr;
	msk_surr *own_surr;
	int *xc;                         /* [(nmus + nlig) * MSK_SURR_MAXD]: crossed coordinates, -1 past the end */
	double *xr;                      /* moment arms, same layout (muscles, then ligaments) */
	double *Q;                       /* generalised forces of muscles and ligaments [ncoord] */
	double *lmp, *lmpp;              /* fibre lengths one and two steps back (BDF2, predictor) */
	double *fibre_geom;               /* per muscle: shortest fibre, squared fibre thickness
	                                  * (lopt sin alpha0)^2 [2 nmus] */
	long nfib;                       /* fibre steps since the start */
	long nstep;                      /* steps since the start */
	int froot;                       /* a free root body */
	struct sim_ct *ct;               /* ground contact and external torques (sim_contact.c) */
};

/* A muscle path between exact evaluations: the points where it enters and
 * leaves each body (wrap tangent points included), held fixed in their body
 * frames, and the length of the rest (arcs, polylines on one body) as a
 * constant.  Held points move with the bodies exactly; the only
 * approximation is that the tangent points do not slide until the next exact
 * evaluation, which comes as soon as a coordinate the muscle crosses has
 * moved by path_tol.  Length error: second order in that motion (a wrapped
 * path is length-stationary in its tangent points). */
struct cpath {
	int mode;               /* 0: always exact (moving/conditional points), 1: fixed points only, 2: with wraps */
	int n;
	int body[MSK_PATH_MAX];
	double loc[MSK_PATH_MAX][3];
	double lc;              /* length not in the chords between held points */
	int nx, cross[12];      /* free coordinates it crosses (refresh test) */
};


/* sim.c */
int sim_coord_root(const msk_sim *s, int c);

/* sim_build.c */
int sim_build(msk_sim *s, msk_err *err);

/* sim_kin.c */
void sim_from_ode_R(const dReal *D, double R[9]);
void sim_poses(const msk_sim *s, const double *q, const msk_pose *root, msk_pose *P);
void sim_set_bodies(msk_sim *s, int init, const double *wroot, const double *vroot);
void sim_hinge_axis(msk_sim *s, int jj);
int sim_root_coords(msk_sim *s, int jj, msk_err *err);
void sim_hinge_aim(msk_sim *s, int jj);
void sim_driven_deriv(msk_sim *s);
void sim_point_vel(const msk_sim *s, int b, const double x[3], double v[3], double dxdq[3]);
void sim_extract(msk_sim *s);
void sim_project_coupled(msk_sim *s);
void sim_ball_dual(const msk_sim *s, int jj, double d[3][3]);

/* sim_path.c */
void sim_cpath_setup(msk_sim *s);
void sim_path_forces(msk_sim *s);
int sim_eval_paths(msk_sim *s, int init, msk_err *err);

/* sim_fibre.c */
int sim_fibre_update(msk_sim *s, int i, int init, msk_err *err);

/* sim_passive.c */
void sim_pas_setup(msk_sim *s);
void sim_pas_build(msk_sim *s);
void sim_pas_apply(msk_sim *s);

/* sim_fast.c */
int sim_fast_setup(msk_sim *s, msk_err *err);
int sim_eval_fast(msk_sim *s, int init, msk_err *err);
void sim_fast_forces(msk_sim *s);

/* sim_contact.c: ground contact and external joint torques */
int sim_contact_setup(msk_sim *s, msk_err *err);
void sim_contact_free(msk_sim *s);
void sim_contact_forces(msk_sim *s);
void sim_contact_mass(msk_sim *s);    /* just before dWorldStep: the contact bodies' step inertia */
void sim_contact_after(msk_sim *s);   /* after dWorldStep: the contacts' forces as applied */
/* the contact and torque part of the state bytes (sim_state.c's walker) */
void sim_contact_state(msk_sim *s, void (*blk)(void *io, void *x, size_t n), void *io);

#endif
