/* sim.c -- forward dynamics of a model on ODE, driven by muscle excitations.
 *
 * Representation (msk_sim.h gives the joint kinds).  The model state is kept
 * in generalized coordinates q, qd (the model's own coordinates); ODE holds
 * the same state in maximal coordinates and does the rigid-body dynamics:
 * joint constraints, joint stops (LCP; soft: a spring-damper through stop
 * ERP/CFM), gravity, gyroscopic terms, the passive joint moments (motor rows,
 * linearly implicit and centred: see pas_motor), and the muscle and ligament forces
 * applied at their path points.  One step is
 *   1. apply the forces of the current state (paths at q_n; wrapped muscle
 *      paths held on their bodies between exact evaluations, see cpath),
 *   2. aim every hinge at the instantaneous screw axis of its joint at q_n,
 *      set the stops, dWorldStep(h),
 *   3. read q_{n+1}, qd_{n+1} back from the ODE bodies (hinge angle
 *      increments, ball joints by z-x-y / r1-r2-r3 angle extraction),
 *   4. project the bodies below a coupled hinge (the knee) onto the exact
 *      coupled pose of the new coordinate (positions; ODE's next constraint
 *      solve makes the velocities consistent), so the knee follows the
 *      model's coupled functions exactly and does not drift; plain hinges
 *      and ball joints are ODE's own (drift corrected by ERP),
 *   5. muscle states: activation by an exponential step; fibre length by
 *      implicit Euler (Newton on the force balance, fibre_fast, falling back
 *      to the safeguarded Newton on g(x) = x - lm - h f(x), f from
 *      msk_mtu_deriv) at the geometry of q_{n+1}, then the tendon and
 *      ligament forces at t_{n+1}.
 *
 * Fast mode (msk_sim.h): the same step with eval_fast for the path work
 * (fit at q_{n+1}; dL/dt = -sum r_c qd_c) and fast_forces for step 1
 * (Q_c = sum r_c F as joint torques), BDF2 fibres, and the hip and knee
 * stops as penalty rows.  Both modes take the leapfrog start, the
 * exponential activation step and the centred passive rows below: each
 * removes a first-order error.  Measured step h vs h/4 over 1 s, every
 * step compared, on two runs: the Fig. 15 run and the benchmark's pulse
 * trains on all muscles (which drive every joint into its stops).  Fast
 * mode before: Fig. 15 0.43 deg at 2.5 ms, but pulse trains 1.49 deg (hip
 * rotation swinging between its stop and -20 deg at ~100 deg/s); each
 * change below on the pulse run at 2.5 ms: excitation at the step midpoint
 * 0.99 deg; exponential activation 0.45; centred passive rows and hip/knee
 * stops 0.30 (Fig. 15: 0.27; 0.42 since glmax1 wraps continuously at the
 * hip rotation stop, lib/path.c); the stops' penetration averaged over
 * the step's sweep 0.29 (Fig. 15 0.09), and 0.40 at 4 ms, the default
 * fast step since.  Default mode, 1 ms vs 0.25 ms, Fig. 15
 * run: 0.32 deg before, 0.23 with the three shared changes:
 *   leapfrog start (fixed pelvis): ODE's step (v += h a(x); x += h v) is the leapfrog
 *     scheme when its velocity is read as the half-step one; starting from
 *     v_0 instead of v_{-1/2} leaves a velocity offset h a_0 / 2 that
 *     persists (an O(h) error): after the first step the state is reset to
 *     qd = (qd_0 + qd_1) / 2, q = q_1 - h (qd_1 - qd_0) / 2;
 *   BDF2 fibres: lm1 = (4 lm0 - lm_-1) / 3 + (2 h / 3) f(lm1), the implicit
 *     Euler solver with lm0' = (4 lm0 - lm_-1) / 3, h' = 2 h / 3, and a
 *     quadratic predictor;
 *   activation: a1 = u + (a0 - u) exp(-h / tau(a_mid)), a_mid from an
 *     implicit Euler predictor (implicit Euler alone is first order: with
 *     tau_act = 10 ms it lags the pulses by ~h/2);
 *   passive moments and stops: centred rows (pas_motor).  The stops of the
 *     re-aimed knee hinge and of the ball hip are penalty rows on the
 *     model's coordinates (ODE's stops there act on ODE's own angle
 *     measures, re-set every step); fixed-axis hinges keep ODE's stop.
 *     Tried and measured worse on the pulse run at 4 ms: every stop as a
 *     centred row (1.88 deg: the ankle hitting its stop at ~200 deg/s is
 *     under-resolved, and the centred row lets it in deeper), every stop as
 *     a fully implicit row (0.80), half implicit (0.54); kept: 0.41.
 * Cost per step (bench_simulate, pulse trains, 4 ms): ~27 us: the fit
 * ~20 %, fibres ~20 % (Newton until a step below 1e-6 lopt: 1e-5 left a
 * BDF2 residual of 1e-7 lopt, the test's bound), dWorldStep ~15 % (the
 * passive/stop motor rows unbounded, so ODE factors them instead of
 * pivoting them in its LCP: -7 %), kinematics (sin/cos, 3x3 products of
 * the body poses) ~12 %; dWorldQuickStep is no
 * cheaper for these 10 bodies (10 iterations: the same time, and 1.0 deg
 * from the direct solver).
 *
 * Cost per 1 ms step of the default model (88 MTUs, 20 ligaments): about
 * 60 us, of which ODE's dWorldStep ~14 us; exact paths every step ~120 us. 
 *
 * Why the coupled knee is a re-aimed hinge with projection: ODE's joints
 * cannot express a rotation whose axis and centre move as functions of the
 * angle (walker knee: tibial rotation up to 15 deg and 7 mm of translation
 * over 0-120 deg of flexion).  A fixed hinge would miss that motion by up
 * to 15 deg.  The instantaneous screw axis gives the exact velocity space of
 * the tibia relative to the femur at each step (up to the small pitch, which
 * the velocity projection puts back), and the position projection puts the
 * tibia on the exact coupled pose, so the pose error is zero at every step
 * (checked by test_sim).  What remains is a dynamics error of order h (the
 * axis is held fixed within a step): it vanishes with the step, which the
 * convergence test measures.
 *
 * Driven bodies (patella): placed from the coupled coordinates; their mass
 * is lumped into the parent rigid body at the initial posture (0.086 kg per
 * patella, moved by a few cm over the knee range); a force F at a point x on
 * them acts on the parent body at x plus a generalized force
 * F . dx/dtheta on the driving coordinate theta, applied as a torque pair
 * about the driving hinge (virtual work, exact for the model's kinematics).
 *
 * Path forces: a tension F along a path with points x_k (msk_path_eval) puts
 * F (u_k - u_{k-1}) on point k, u_k the unit vector from x_k to x_{k+1}, on
 * the body the point moves with; the MTU lengthening speed is
 * -sum (u_k - u_{k-1}) . v_k, its exact dual (tangent points slide without
 * changing the length to first order).
 */
#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
	double dual[3][3];      /* ball: dual basis of the rotation-rate axes at q_n (ball_dual, once per step) */
	double B[9];            /* ball: axes r1 r2 r3 as columns (in F) */
	double sig2;            /* ball: a2 . (a3 x a1) */
	double tau;             /* driven-body generalized force on this hinge, N m */
	int exact;              /* hinge: a plain rotation about a fixed axis (no re-aiming) */
	double qref;            /* exact hinge: coordinate value at ODE's zero angle */
} sjoint;

struct msk_sim {
	const msk_model *m;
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
	double *vm;                      /* fibre velocity of the last step (Newton's start) */
	double *ll, *lv, *lf;            /* ligaments: length, speed, force */
	msk_path *mp, *lp;               /* paths of the current state */
	double *dxdt;                    /* scratch */
	int started;
	struct pas { int on, stop; double k[4], th[2], klin, damp; } *pas;   /* per coordinate */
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
	double *fg;                      /* per muscle: shortest fibre, squared fibre thickness [2 nmus] */
	long nfib;                       /* fibre steps since the start */
	long nstep;                      /* steps since the start */
	int froot;                       /* a free root body */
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

#define PI 3.14159265358979323846

static int ode_refs = 0;

static void cpath_hold(msk_sim *s, int i, msk_path *p);
static int cpath_get(msk_sim *s, int i, msk_path *p);

static void ode_msg(int num, const char *msg, va_list ap) { (void)num; (void)msg; (void)ap; }

/* ---- small vector helpers ---- */
static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm(const double a[3]) { return sqrt(dot(a, a)); }

/* angular velocity from R(t+e) and R(t-e): vee(Ra Rb')/(2e) */
static void omega_fd(const double Ra[9], const double Rb[9], double e, double w[3])
{
	double A[9], Bt[9];
	int i, k;
	for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) Bt[3 * i + k] = Rb[3 * k + i];
	msk_m3_mul(Ra, Bt, A);
	w[0] = (A[7] - A[5]) / (4 * e);
	w[1] = (A[2] - A[6]) / (4 * e);
	w[2] = (A[3] - A[1]) / (4 * e);
}

static void to_ode_R(const double R[9], dMatrix3 D)
{
	int i, k;
	for (i = 0; i < 3; i++) { for (k = 0; k < 3; k++) D[4 * i + k] = R[3 * i + k]; D[4 * i + 3] = 0; }
}
static void from_ode_R(const dReal *D, double R[9])
{
	int i, k;
	for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) R[3 * i + k] = D[4 * i + k];
}

static int fn_const(const msk_fn *f) { return f->type == MSK_FN_CONST; }
static int fn_identity(const msk_fn *f)
{
	return fabs(msk_fn_eval(f, 0, NULL, NULL)) < 1e-14 && fabs(msk_fn_eval(f, 1, NULL, NULL) - 1) < 1e-14 &&
	       fabs(msk_fn_eval(f, -0.7, NULL, NULL) + 0.7) < 1e-14;
}
static int root_coord(const msk_model *m, int c) { return m->coord[c].indep >= 0 ? m->coord[c].indep : c; }

void msk_sim_opts_default(msk_sim_opts *o)
{
	memset(o, 0, sizeof *o);
	o->step = MSK_SIM_STEP;
	o->speed_max = 200;
	o->energy_max = 1e5;
	o->damping = -1;
	o->stop_k = MSK_SIM_STOP_K;
	o->stop_d = MSK_SIM_STOP_D;
	o->path_tol = MSK_SIM_PATH_TOL;
}

/* ---- passive joint moments ----
 * Anderson 1999 double exponentials in the form and with the numbers of
 * Falisse et al. 2019 (PredSim PassiveMomentsData.m: K, theta), which use
 * OpenSim gait2392 signs; msk's knee is flexion-positive (Arnold), so the
 * knee entry is K(-q) mirrored: tau'(q) = -tau(-q).  mtp: Falisse 2022's
 * linear spring (25 N m/rad, 2 N m s/rad) instead of the exponential of
 * 2019, whose 0-deg lower wall (set for stance on the ground) would pin the
 * free toes. */
const msk_sim_passive msk_sim_passive_table[] = {
	{ "hip_flexion", { -2.44, 5.05, 1.51, -21.88 }, { -0.6981, 1.81 }, 0, 0.1 },
	{ "hip_adduction", { -0.03, 14.94, 0.03, -14.94 }, { -0.5, 0.5 }, 0, 0.1 },
	{ "hip_rotation", { -0.03, 14.94, 0.03, -14.94 }, { -0.92, 0.92 }, 0, 0.1 },
	{ "knee_angle", { -11.03, 11.33, 6.09, -33.94 }, { -0.13, 2.4 }, 0, 0.1 },
	{ "ankle_angle", { -2.03, 38.11, 0.18, -12.12 }, { -0.74, 0.52 }, 0, 0.1 },
	{ "subtalar_angle", { -60.21, 16.32, 60.21, -16.32 }, { -0.65, 0.65 }, 0, 0.1 },
	{ "mtp_angle", { 0, 0, 0, 0 }, { 0, 0 }, 25, 2 },
	{ NULL, { 0, 0, 0, 0 }, { 0, 0 }, 0, 0 }
};

/* elastic passive moment at q and its stiffness K = -dtau/dq */
static double pas_tau(const struct pas *p, double q, double *K)
{
	double e1 = p->k[0] * exp(p->k[1] * (q - p->th[1])), e2 = p->k[2] * exp(p->k[3] * (q - p->th[0]));
	if (K) *K = -(p->k[1] * e1 + p->k[3] * e2) + p->klin;
	return e1 + e2 - p->klin * q;
}

double msk_sim_passive_moment(const msk_sim *s, int c, double q)
{
	if (c < 0 || c >= s->m->ncoord || !s->pas[c].on) return 0;
	return pas_tau(&s->pas[c], q, NULL);
}

/* per coordinate: table entry by name (without _r/_l), damping option */
static void pas_setup(msk_sim *s)
{
	const msk_model *m = s->m;
	int c, k;
	for (c = 0; c < m->ncoord; c++) {
		struct pas *p = &s->pas[c];
		const char *nm = m->coord[c].name;
		size_t n = strlen(nm);
		memset(p, 0, sizeof *p);
		if (!s->cfree[c] || m->coord[c].type != MSK_COORD_ROT) continue;
		if (n > 2 && nm[n - 2] == '_' && (nm[n - 1] == 'r' || nm[n - 1] == 'l')) n -= 2;
		if (!s->o.no_passive)
			for (k = 0; msk_sim_passive_table[k].coord; k++) {
				const msk_sim_passive *t = &msk_sim_passive_table[k];
				if (strlen(t->coord) == n && !strncmp(t->coord, nm, n)) {
					p->on = 1;
					memcpy(p->k, t->k, sizeof p->k);
					memcpy(p->th, t->th, sizeof p->th);
					p->klin = t->klin;
					p->damp = t->damp;
				}
			}
		if (s->o.damping >= 0) { p->damp = s->o.damping; if (s->o.damping > 0) p->on = 1; }
	}
	/* fast mode: the stops of the re-aimed hinges and the ball joints are
	 * penalty rows on the model's coordinates (pas_motor); fixed-axis
	 * hinges keep ODE's stop, which measures their coordinate exactly.
	 * Not in the default mode: there the pulse run (1 ms vs 0.25 ms)
	 * gets worse with them, 0.24 -> 0.78 deg */
	for (c = 0; s->pstop && c < m->njoint; c++) {
		const sjoint *J = &s->j[c];
		if ((J->kind == J_HINGE && !J->exact) || J->kind == J_BALL)
			for (k = 0; k < (J->kind == J_BALL ? 3 : 1); k++) s->pas[J->c[k]].stop = m->coord[J->c[k]].clamped;
	}
}

/* z-x-y body-fixed: R = Rz(a0) Rx(a1) Ry(a2) */
void msk_sim_angles_zxy(const double R[9], double a[3])
{
	/* R[2][1] = sin a1; R[0][1] = -sin a0 cos a1; R[1][1] = cos a0 cos a1;
	 * R[2][0] = -cos a1 sin a2; R[2][2] = cos a1 cos a2 */
	double s = R[7] > 1 ? 1 : R[7] < -1 ? -1 : R[7];
	a[1] = asin(s);
	a[0] = atan2(-R[1], R[4]);
	a[2] = atan2(-R[6], R[8]);
}

/* xyz body-fixed: R = Rx(a0) Ry(a1) Rz(a2) */
static void angles_xyz(const double R[9], double a[3])
{
	double s = R[2] > 1 ? 1 : R[2] < -1 ? -1 : R[2];
	a[1] = asin(s);
	a[0] = atan2(-R[5], R[8]);
	a[2] = atan2(-R[1], R[0]);
}

static double unwrap(double v, double ref)
{
	while (v - ref > PI) v -= 2 * PI;
	while (v - ref < -PI) v += 2 * PI;
	return v;
}

/* ---- poses ---- */
/* pose of the ODE body of host hb (body frame, not COM) */
static void host_pose(const msk_sim *s, int hb, msk_pose *X)
{
	const sbody *B = &s->b[hb];
	const dReal *p = dBodyGetPosition(B->id);
	double c[3];
	int i;
	from_ode_R(dBodyGetRotation(B->id), X->R);
	msk_m3_vec(X->R, B->c, c);
	for (i = 0; i < 3; i++) X->p[i] = p[i] - c[i];
}

/* body poses at q (free root from root[] when not NULL, else from ODE) */
static void poses(const msk_sim *s, const double *q, const msk_pose *root, msk_pose *P)
{
	const msk_model *m = s->m;
	int b;
	msk_pose_identity(&P[0]);
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint;
		msk_pose X;
		if (j < 0) { msk_pose_identity(&P[b]); continue; }
		if (s->j[j].kind == J_FREE) {
			if (root) P[b] = *root;
			else host_pose(s, b, &P[b]);
			continue;
		}
		msk_kin_joint(m, j, q, &X);
		msk_pose_mul(&P[m->joint[j].parent], &X, &P[b]);
	}
}

/* ---- projection: ODE bodies from (q, qd) ---- */
#define EPS_T 1e-6

static void set_bodies(msk_sim *s, int init, const double *wroot, const double *vroot)
{
	const msk_model *m = s->m;
	int b, c, i, nc = m->ncoord;
	double *qa = s->qs, *qb = s->qs + nc;
	msk_pose ra, rb, r0, *proot = NULL, *pa = NULL, *pb = NULL;
	for (c = 0; c < nc; c++) { qa[c] = s->q[c] + EPS_T * s->qd[c]; qb[c] = s->q[c] - EPS_T * s->qd[c]; }
	msk_model_couple(m, qa);
	msk_model_couple(m, qb);
	/* free root: its pose moves with its twist */
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint;
		if (j >= 0 && s->j[j].kind == J_FREE) {
			double Ra[9], Rb[9], wv[3], vo[3], d[3];
			if (init) r0 = s->P[b];
			else host_pose(s, b, &r0);
			for (i = 0; i < 3; i++) wv[i] = wroot[i] * EPS_T;
			msk_rot_axis(wv, norm(wv), Ra);
			for (i = 0; i < 3; i++) wv[i] = -wv[i];
			msk_rot_axis(wv, norm(wv), Rb);
			/* velocity of the body-frame origin */
			msk_m3_vec(r0.R, s->b[b].c, d);
			for (i = 0; i < 3; i++) d[i] = -d[i];
			msk_v3_cross(wroot, d, vo);
			for (i = 0; i < 3; i++) vo[i] += vroot[i];
			msk_m3_mul(Ra, r0.R, ra.R);
			msk_m3_mul(Rb, r0.R, rb.R);
			for (i = 0; i < 3; i++) { ra.p[i] = r0.p[i] + EPS_T * vo[i]; rb.p[i] = r0.p[i] - EPS_T * vo[i]; }
			proot = &r0; pa = &ra; pb = &rb;
		}
	}
	poses(s, s->q, proot, s->P);
	poses(s, qa, pa, s->Pa);
	poses(s, qb, pb, s->Pb);
	for (b = 1; b < m->nbody; b++) {
		const sbody *B = &s->b[b];
		double x0[3], xa[3], xb[3], v[3], wv[3];
		dMatrix3 D;
		if (B->kind != B_DYN) continue;
		msk_pose_apply(&s->P[b], B->c, x0);
		msk_pose_apply(&s->Pa[b], B->c, xa);
		msk_pose_apply(&s->Pb[b], B->c, xb);
		for (i = 0; i < 3; i++) v[i] = (xa[i] - xb[i]) / (2 * EPS_T);
		omega_fd(s->Pa[b].R, s->Pb[b].R, EPS_T, wv);
		if (!init && s->j[m->body[b].joint].kind == J_FREE) continue;
		to_ode_R(s->P[b].R, D);
		dBodySetPosition(B->id, x0[0], x0[1], x0[2]);
		dBodySetRotation(B->id, D);
		dBodySetLinearVel(B->id, v[0], v[1], v[2]);
		dBodySetAngularVel(B->id, wv[0], wv[1], wv[2]);
	}
}

/* world pose of a non-driven body from the ODE state */
static void ode_pose(const msk_sim *s, int b, msk_pose *X)
{
	const sbody *B = &s->b[b];
	if (B->kind == B_STATIC) { *X = s->P[b]; return; }
	host_pose(s, B->host, X);
	if (B->kind == B_WELD) msk_pose_mul(X, &B->off, X);
}

static void ode_omega(const msk_sim *s, int b, double w[3])
{
	const sbody *B = &s->b[b];
	if (B->kind == B_STATIC || B->host == 0) { w[0] = w[1] = w[2] = 0; return; }
	memcpy(w, dBodyGetAngularVel(s->b[B->host].id), 3 * sizeof(double));
}

/* hinge: screw axis of joint j at the current q (poses s->P must be current) */
static void hinge_axis(msk_sim *s, int jj)
{
	const msk_model *m = s->m;
	sjoint *J = &s->j[jj];
	const msk_joint *jt = &m->joint[jj];
	double w[3], v[3], wP[3], vP[3], xo[3], t[3];
	msk_pose X0;
	int i;
	msk_kin_joint_rate(m, jj, s->q, J->c[0], &X0, wP, vP);
	msk_m3_vec(s->P[jt->parent].R, wP, w);
	msk_m3_vec(s->P[jt->parent].R, vP, v);
	msk_pose_apply(&s->P[jt->parent], X0.p, xo);
	J->s = norm(w);
	for (i = 0; i < 3; i++) J->u[i] = w[i] / J->s;
	msk_v3_cross(w, v, t);
	for (i = 0; i < 3; i++) J->xa[i] = xo[i] + t[i] / (J->s * J->s);
}

static void hinge_aim(msk_sim *s, int jj)
{
	const msk_model *m = s->m;
	sjoint *J = &s->j[jj];
	const msk_coord *co = &m->coord[J->c[0]];
	hinge_axis(s, jj);
	dJointSetHingeAnchor(J->id, J->xa[0], J->xa[1], J->xa[2]);
	dJointSetHingeAxis(J->id, J->u[0], J->u[1], J->u[2]);
	if (co->clamped && !s->pstop) {
		double lo = (co->lo - s->q[J->c[0]]) * J->s, hi = (co->hi - s->q[J->c[0]]) * J->s;
		if (lo > PI) lo = PI;
		if (hi < -PI) hi = -PI;
		/* ODE wants lo <= hi and both in [-pi, pi] */
		dJointSetHingeParam(J->id, dParamLoStop, lo < -PI ? -dInfinity : lo);
		dJointSetHingeParam(J->id, dParamHiStop, hi > PI ? dInfinity : hi);
	}
}

/* derivative of the driven bodies' poses (in their parent) wrt their driver */
static void driven_deriv(msk_sim *s)
{
	const msk_model *m = s->m;
	int b, i, nc = m->ncoord;
	double *qa = s->qs;
	for (b = 1; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		int j = m->body[b].joint, c;
		msk_pose Xa, Xb;
		if (B->kind != B_DRIVEN) continue;
		c = s->j[j].drv;
		memcpy(qa, s->q, sizeof(double) * (size_t)nc);
		qa[c] += EPS_T;
		msk_model_couple(m, qa);
		msk_kin_joint(m, j, qa, &Xa);
		qa[c] = s->q[c] - EPS_T;
		msk_model_couple(m, qa);
		msk_kin_joint(m, j, qa, &Xb);
		for (i = 0; i < 9; i++) B->dR[i] = (Xa.R[i] - Xb.R[i]) / (2 * EPS_T);
		for (i = 0; i < 3; i++) B->dp[i] = (Xa.p[i] - Xb.p[i]) / (2 * EPS_T);
	}
}

/* velocity of world point x moving with body b; dxdq: for a driven body the
 * derivative of x wrt the driving coordinate (world), else zeros */
static void point_vel(const msk_sim *s, int b, const double x[3], double v[3], double dxdq[3])
{
	const msk_model *m = s->m;
	const sbody *B = &s->b[b];
	int i;
	dxdq[0] = dxdq[1] = dxdq[2] = 0;
	if (B->host == 0) { v[0] = v[1] = v[2] = 0; }
	else {
		dVector3 r;
		dBodyGetPointVel(s->b[B->host].id, x[0], x[1], x[2], r);
		for (i = 0; i < 3; i++) v[i] = r[i];
	}
	if (B->kind == B_DRIVEN) {
		int j = m->body[b].joint, p = m->joint[j].parent;
		double loc[3], t[3];
		msk_pose_applyT(&s->P[b], x, loc);
		msk_m3_vec(B->dR, loc, t);
		for (i = 0; i < 3; i++) t[i] += B->dp[i];
		msk_m3_vec(s->P[p].R, t, dxdq);
		for (i = 0; i < 3; i++) v[i] += dxdq[i] * s->qd[s->j[j].drv];
	}
}

/* unit force directions g_k = u_k - u_{k-1} on the points of a path; returns
 * the lengthening speed -sum g_k . v_k */
static double path_speed(const msk_sim *s, const msk_path *p)
{
	double vmt = 0, up[3] = { 0, 0, 0 };
	int k, i;
	for (k = 0; k < p->n; k++) {
		double u[3] = { 0, 0, 0 }, g[3], v[3], dq[3];
		if (k + 1 < p->n) {
			double d[3], L;
			for (i = 0; i < 3; i++) d[i] = p->x[k + 1][i] - p->x[k][i];
			L = norm(d);
			if (L > 1e-12) for (i = 0; i < 3; i++) u[i] = d[i] / L;
		}
		for (i = 0; i < 3; i++) g[i] = u[i] - up[i];
		memcpy(up, u, sizeof u);
		point_vel(s, p->body[k], p->x[k], v, dq);
		vmt -= dot(g, v);
	}
	return vmt;
}

static void path_force(msk_sim *s, const msk_path *p, double F)
{
	const msk_model *m = s->m;
	double up[3] = { 0, 0, 0 };
	int k, i;
	if (!(F > 0)) return;
	for (k = 0; k < p->n; k++) {
		double u[3] = { 0, 0, 0 }, f[3];
		int b = p->body[k];
		const sbody *B = &s->b[b];
		if (k + 1 < p->n) {
			double d[3], L;
			for (i = 0; i < 3; i++) d[i] = p->x[k + 1][i] - p->x[k][i];
			L = norm(d);
			if (L > 1e-12) for (i = 0; i < 3; i++) u[i] = d[i] / L;
		}
		for (i = 0; i < 3; i++) f[i] = F * (u[i] - up[i]);
		memcpy(up, u, sizeof u);
		/* a static host takes no force, but a driven body on it (the
		 * patella on a femur merged into the fixed pelvis) still passes
		 * F . dx/dtheta on to its driving hinge (the knee) */
		if (B->host) dBodyAddForceAtPos(s->b[B->host].id, f[0], f[1], f[2], p->x[k][0], p->x[k][1], p->x[k][2]);
		if (B->kind == B_DRIVEN) {
			double v[3], dq[3];
			int j = m->body[b].joint;
			point_vel(s, b, p->x[k], v, dq);
			s->j[s->j[j].drvj].tau += dot(f, dq);
		}
	}
}

/* ---- muscles ---- */
static int fibre_rate(const msk_muscle *mu, double lmt, double vmt, double a, double lm, double *f, msk_mtu_out *o)
{
	return msk_mtu_deriv(mu, lmt, vmt, a, lm, f, o);
}

/* implicit Euler on the fibre length: g(x) = x - lm0 - h f(x) = 0, by a
 * safeguarded Newton (derivative by a forward difference); o receives the
 * MTU state at the solution */
static int fibre_step(const msk_muscle *mu, double lmt, double vmt, double a, double lm0, double h,
                      double *lm1, msk_mtu_out *o)
{
	double x = lm0, f, fd, lo = msk_mtu_lm_min(mu), dx = 1e-7 * mu->lopt, tol = 1e-10 * mu->lopt;
	int it, rc;
	msk_mtu_out t;
	for (it = 0; it < 30; it++) {
		double g, gp, step;
		if ((rc = fibre_rate(mu, lmt, vmt, a, x, &f, o))) return rc;
		g = x - lm0 - h * f;
		if (fabs(g) < tol) break;
		if ((rc = fibre_rate(mu, lmt, vmt, a, x + dx, &fd, &t))) return rc;
		gp = 1 - h * (fd - f) / dx;
		if (!(gp > 0)) gp = 1;          /* not monotone here: plain fixed-point step */
		else if (gp < 0.05) gp = 0.05;
		step = -g / gp;
		if (fabs(step) > 0.2 * mu->lopt) step = step > 0 ? 0.2 * mu->lopt : -0.2 * mu->lopt;
		x += step;
		if (x < lo) x = lo;
	}
	if (it == 30 && (rc = fibre_rate(mu, lmt, vmt, a, x, &f, o))) return rc;
	if (!isfinite(x)) return MSK_ECONVERGE;
	*lm1 = x;
	return 0;
}

/* The same implicit Euler step by Newton on the force balance itself, with
 * the fibre velocity v = (x - lm0) / h as a function of the unknown fibre
 * length x (normalised by f0, analytic derivatives, no inner inversion of
 * the force-velocity curve):
 *   R(x) = F^T(e(x)) / cos(alpha(x)) - F^PE(x) - a F^L(x) F^V(v_n(x)) - d v_n(x)
 * v_n = v / (vmax lopt).  R is strictly decreasing for the step sizes used
 * (the -(a F^L F^V' + d) / (h vmax lopt) term dominates); its root is the
 * root of fibre_step's g.  Starts from x0 (the previous velocity carried
 * over), takes 2-3 iterations.  Returns 0 with *lm1 and *ft, or 1 when it
 * cannot vouch for the root (non-decreasing R, clamp at the shortest fibre,
 * no convergence): the caller falls back to fibre_step. */
static int fibre_fast_tol(const msk_muscle *mu, const double *fg, double lmt, double a, double lm0, double h, double x0,
                          double tol, double *lm1, double *ft);
static int fibre_fast(const msk_muscle *mu, const double *fg, double lmt, double a, double lm0, double h, double x0,
                      double *lm1, double *ft)
{
	return fibre_fast_tol(mu, fg, lmt, a, lm0, h, x0, 1e-13, lm1, ft);
}

/* the force balance R(x) of fibre_fast and its derivative dR/dx; *t the
 * normalised tendon force at x, *dt its derivative dt/dx */
static double fibre_R(const msk_muscle *mu, double hh2, double lmt, double a, double lm0, double kv, double x, double *dR, double *t, double *dt)
{
	double il = 1 / mu->lopt;
	double p = sqrt(x * x - hh2), ca = p / x, e = (lmt - p - mu->lts) / mu->lts;
	double dft, dfl, dfp, dfv, fl, fp, fv, v = (x - lm0) * kv, dca;
	*t = msk_mtu_ft(e, &dft);
	fl = msk_mtu_fl(x * il, &dfl);
	fp = msk_mtu_fpe(x * il, &dfp);
	fv = msk_mtu_fv(v, &dfv);
	dca = hh2 / (x * x * p);
	*dt = -dft * (x / p) / mu->lts;
	*dR = -dft * (x / p) / (mu->lts * ca) - *t * dca / (ca * ca) - (dfp + a * dfl * fv) * il - (a * fl * dfv + mu->damping) * kv;
	return *t / ca - fp - a * fl * fv - mu->damping * v;
}

/* Newton on R from x0; stops when the step is below tol lopt (Newton's
 * error after it is ~ (R''/2R') dx^2; measured BDF2 residual 6e-9 lopt for
 * tol = 1e-6 at the fast mode's steps, 1e-7 for 1e-5).  A step below the shortest fibre lo is clamped
 * there: if R(lo) <= 0 the root lies below lo and the fibre stays at lo
 * (what fibre_step's clamp converges to: a slack tendon, the fibre at its
 * limit), else Newton goes on from between lo and x. */
static int fibre_fast_tol(const msk_muscle *mu, const double *fg, double lmt, double a, double lm0, double h, double x0,
                          double tol, double *lm1, double *ft)
{
	/* fg: the muscle's shortest fibre and squared fibre thickness (s->fg) */
	double lo = fg[0], hh2 = fg[1], kv = 1 / (h * mu->vmax * mu->lopt), x = x0, R, dR, t, dt, dx;
	int it;
	if (!(x > lo)) x = lm0 > lo ? lm0 : lo * 1.0001;
	for (it = 0; it < 12; it++) {
		R = fibre_R(mu, hh2, lmt, a, lm0, kv, x, &dR, &t, &dt);
		if (!(dR < 0)) return 1;
		dx = -R / dR;
		if (fabs(dx) > 0.1 * mu->lopt) dx = dx > 0 ? 0.1 * mu->lopt : -0.1 * mu->lopt;
		if (!(x + dx > lo)) {
			double Rl = fibre_R(mu, hh2, lmt, a, lm0, kv, lo, &dR, &t, &dt);
			if (!(Rl > 0)) {
				*lm1 = lo;
				*ft = t * mu->f0;
				return isfinite(*ft) ? 0 : 1;
			}
			dx = 0.5 * (lo - x);
		}
		x += dx;
		if (fabs(dx) < tol * mu->lopt) {
			/* the force at the final x to first order in dx (the error,
			 * F'' dx^2 / 2, is below 1e-10 F0 for |dx| < 1e-6 lopt) */
			*lm1 = x;
			*ft = (t + dt * dx) * mu->f0;
			if (*ft < 0) *ft = 0;
			return isfinite(x) && isfinite(*ft) ? 0 : 1;
		}
	}
	return 1;
}

/* muscle state at the new geometry: fibre length by implicit Euler (or the
 * static equilibrium at the start), tendon force into s->ft[i] */
static int fibre_update(msk_sim *s, int i, int init, msk_err *err)
{
	const msk_muscle *mu = &s->m->mus[i];
	msk_mtu_out o;
	int rc;
	if (s->o.rigid_tendon) {
		rc = msk_mtu_rigid(mu, s->lmt[i], s->vmt[i], s->a[i], &o);
		if (!rc) s->lm[i] = o.lm;
	} else if (init) {
		rc = msk_mtu_equilibrium(mu, s->lmt[i], s->a[i], &o);
		if (!rc) s->lm[i] = o.lm;
		s->vm[i] = 0;
	} else {
		double x, f, lm0 = s->lm[i], hh = s->h, x0 = s->lm[i] + s->h * s->vm[i];
		if (s->nfib > 0) { lm0 = (4 * s->lm[i] - s->lmp[i]) / 3; hh = 2 * s->h / 3; }
		if (s->nfib > 1) x0 = 3 * (s->lm[i] - s->lmp[i]) + s->lmpp[i];
		if (!fibre_fast_tol(mu, s->fg + 2 * i, s->lmt[i], s->a[i], lm0, hh, x0, s->surr ? 1e-6 : 1e-7, &x, &f)) {
			s->vm[i] = (x - s->lm[i]) / s->h;
			s->lmpp[i] = s->lmp[i];
			s->lmp[i] = s->lm[i];
			s->lm[i] = x;
			s->ft[i] = f;
			return 0;
		}
		rc = fibre_step(mu, s->lmt[i], s->vmt[i], s->a[i], lm0, hh, &x, &o);
		if (!rc) { s->vm[i] = (x - s->lm[i]) / s->h; s->lmpp[i] = s->lmp[i]; s->lmp[i] = s->lm[i]; s->lm[i] = x; }
	}
	if (rc || !isfinite(o.ft) || !isfinite(s->lm[i]))
		return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: muscle %s (fibre length %g cm, MTU length %g cm): %s",
		                   s->t, mu->name, 100 * s->lm[i], 100 * s->lmt[i], rc ? msk_strerror(rc) : "non-finite force");
	s->ft[i] = o.ft;
	return 0;
}

/* fast mode: lengths and moment arms from the fit at q, speeds
 * dL/dt = -sum r_c qd_c, then the muscle states and forces */
static int eval_fast(msk_sim *s, int init, msk_err *err)
{
	const msk_model *m = s->m;
	int i, k, rc, nm = m->nmus;
	msk_surr_eval_all(s->surr, s->q, s->lmt, s->xr, s->ll, s->xr + (size_t)nm * MSK_SURR_MAXD);
	for (i = 0; i < nm + m->nlig; i++) {
		const int *c = s->xc + (size_t)i * MSK_SURR_MAXD;
		const double *r = s->xr + (size_t)i * MSK_SURR_MAXD;
		double v = 0;
		for (k = 0; k < MSK_SURR_MAXD && c[k] >= 0; k++) v -= r[k] * s->qd[c[k]];
		if (i < nm) s->vmt[i] = v;
		else s->lv[i - nm] = v;
	}
	for (i = 0; i < nm; i++) {
		if (m->mus[i].placeholder) continue;
		if ((rc = fibre_update(s, i, init, err))) return rc;
	}
	s->nfib = init ? 0 : s->nfib + 1;
	for (i = 0; i < m->nlig; i++) {
		s->lf[i] = msk_lig_eval(&m->lig[i], s->ll[i], s->lv[i], NULL, NULL);
		if (!isfinite(s->lf[i]))
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: ligament %s: non-finite force", s->t, m->lig[i].name);
	}
	return 0;
}

/* paths, speeds and forces at the current state (ODE bodies projected) */
static int eval_forces(msk_sim *s, int init, msk_err *err)
{
	const msk_model *m = s->m;
	int i, rc;
	if (s->surr) return eval_fast(s, init, err);
	driven_deriv(s);
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *mu = &m->mus[i];
		msk_mtu_out o;
		if (mu->placeholder) continue;
		if (init || cpath_get(s, i, &s->mp[i])) {
			if ((rc = msk_path_eval(m, 0, i, s->q, s->P, &s->mp[i])))
				return msk_err_set(err, rc, "", 0, 0, "t = %.6g s: muscle %s: path evaluation failed: %s", s->t, mu->name, msk_strerror(rc));
			cpath_hold(s, i, &s->mp[i]);
			s->nexact++;
		} else s->nheld++;
		s->lmt[i] = s->mp[i].length;
		s->vmt[i] = path_speed(s, &s->mp[i]);
		if (s->o.rigid_tendon) {
			rc = msk_mtu_rigid(mu, s->lmt[i], s->vmt[i], s->a[i], &o);
			if (!rc) s->lm[i] = o.lm;
		} else if (init) {
			rc = msk_mtu_equilibrium(mu, s->lmt[i], s->a[i], &o);
			if (!rc) s->lm[i] = o.lm;
			s->vm[i] = 0;
		} else {
			double x, f;
			if (!fibre_fast(mu, s->fg + 2 * i, s->lmt[i], s->a[i], s->lm[i], s->h, s->lm[i] + s->h * s->vm[i], &x, &f)) {
				s->vm[i] = (x - s->lm[i]) / s->h;
				s->lm[i] = x;
				s->ft[i] = f;
				continue;
			}
			rc = fibre_step(mu, s->lmt[i], s->vmt[i], s->a[i], s->lm[i], s->h, &x, &o);
			if (!rc) { s->vm[i] = (x - s->lm[i]) / s->h; s->lm[i] = x; }
		}
		if (rc || !isfinite(o.ft) || !isfinite(s->lm[i]))
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: muscle %s (fibre length %g cm, MTU length %g cm): %s",
			                   s->t, mu->name, 100 * s->lm[i], 100 * s->lmt[i], rc ? msk_strerror(rc) : "non-finite force");
		s->ft[i] = o.ft;
	}
	for (i = 0; i < m->nlig; i++) {
		const msk_ligament *lg = &m->lig[i];
		if ((rc = msk_path_eval(m, 1, i, s->q, s->P, &s->lp[i])))
			return msk_err_set(err, rc, "", 0, 0, "t = %.6g s: ligament %s: path evaluation failed: %s", s->t, lg->name, msk_strerror(rc));
		s->ll[i] = s->lp[i].length;
		s->lv[i] = path_speed(s, &s->lp[i]);
		s->lf[i] = msk_lig_eval(lg, s->ll[i], s->lv[i], NULL, NULL);
		if (!isfinite(s->lf[i]))
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: ligament %s: non-finite force", s->t, lg->name);
	}
	return 0;
}

/* ---- building ---- */
static int classify(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int jj, k;
	for (jj = 0; jj < m->njoint; jj++) {
		const msk_joint *jt = &m->joint[jj];
		sjoint *J = &s->j[jj];
		int roots[6], nr = 0, other = -1, own = 0;
		J->c[0] = J->c[1] = J->c[2] = -1;
		J->drv = J->drvj = -1;
		for (k = 0; k < 6; k++) {
			int ac = jt->ax[k].coord, r, i;
			if (ac < 0 || fn_const(&jt->ax[k].fn)) continue;
			r = root_coord(m, ac);
			if (m->coord[r].locked) continue;
			if (m->coord[r].joint != jj) { other = r; continue; }
			for (i = 0; i < nr; i++) if (roots[i] == r) break;
			if (i == nr) roots[nr++] = r;
			own = 1;
		}
		if (!own && other < 0) {
			J->kind = J_WELD;
			if (s->o.free_pelvis && jt->parent == 0) J->kind = J_FREE;
			continue;
		}
		if (other >= 0) {
			if (own) return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: mixes its own coordinates with ones of another joint", jt->name);
			J->kind = J_DRIVEN;
			J->drv = other;
			J->drvj = m->coord[other].joint;
			continue;
		}
		if (nr == 1) {
			if (m->coord[roots[0]].type != MSK_COORD_ROT)
				return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: a single translational coordinate (%s) is not supported", jt->name, m->coord[roots[0]].name);
			J->kind = J_HINGE;
			J->c[0] = roots[0];
			{
				int nmov = 0, rot = -1;
				for (k = 0; k < 6; k++) {
					const msk_taxis *ax = &jt->ax[k];
					if (ax->coord < 0 || fn_const(&ax->fn)) {
						if (msk_fn_eval(&ax->fn, 0, NULL, NULL) != 0) nmov += 10;   /* constant offsets: general path */
						continue;
					}
					nmov++;
					if (k < 3 && ax->coord == roots[0] && fn_identity(&ax->fn)) rot = k;
				}
				J->exact = nmov == 1 && rot >= 0;
			}
			continue;
		}
		if (nr == 3) {
			double a[3][3], x[3];
			int ok = 1;
			for (k = 0; k < 3 && ok; k++) {
				const msk_taxis *ax = &jt->ax[k];
				double n = norm(ax->axis);
				int i;
				if (ax->coord < 0 || m->coord[ax->coord].indep >= 0 || !fn_identity(&ax->fn) || n == 0) ok = 0;
				else {
					J->c[k] = ax->coord;
					for (i = 0; i < 3; i++) a[k][i] = ax->axis[i] / n;
				}
			}
			for (k = 3; k < 6 && ok; k++) {
				const msk_taxis *ax = &jt->ax[k];
				if (!(ax->coord < 0 || fn_const(&ax->fn)) || msk_fn_eval(&ax->fn, 0, NULL, NULL) != 0) ok = 0;
			}
			if (ok) {
				if (fabs(dot(a[0], a[1])) > 1e-9 || fabs(dot(a[1], a[2])) > 1e-9 || fabs(dot(a[0], a[2])) > 1e-9) ok = 0;
			}
			if (ok) {
				for (k = 0; k < 3; k++) { J->B[k] = a[0][k]; J->B[3 + k] = a[1][k]; J->B[6 + k] = a[2][k]; }
				/* stored as rows: B[row k] = axis k; columns form the basis when transposed */
				msk_v3_cross(a[2], a[0], x);
				J->sig2 = dot(a[1], x);
				J->kind = J_BALL;
				continue;
			}
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: three rotations are supported only as identity functions of independent coordinates about orthonormal axes with no translation", jt->name);
		}
		return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: %d free coordinates: not supported", jt->name, nr);
	}
	return 0;
}

static void add_inertia(double I[9], const double R[9], const double Ib[6], double m, const double d[3])
{
	double Bm[9] = { Ib[0], Ib[3], Ib[4], Ib[3], Ib[1], Ib[5], Ib[4], Ib[5], Ib[2] }, T[9], Rt[9];
	int i, k;
	for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) Rt[3 * i + k] = R[3 * k + i];
	msk_m3_mul(R, Bm, T);
	msk_m3_mul(T, Rt, T);
	for (i = 0; i < 9; i++) I[i] += T[i];
	for (i = 0; i < 3; i++)
		for (k = 0; k < 3; k++) I[3 * i + k] += m * ((i == k ? dot(d, d) : 0) - d[i] * d[k]);
}

static int build(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int b, jj, i, rc;
	double *qref;
	if ((rc = classify(s, err))) return rc;
	/* body kinds and hosts */
	s->b[0].kind = B_STATIC;
	s->b[0].host = 0;
	msk_pose_identity(&s->b[0].off);
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint, p;
		sbody *B = &s->b[b];
		if (j < 0) return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "body %s has no joint", m->body[b].name);
		p = m->joint[j].parent;
		if (s->b[p].kind == B_DRIVEN)
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "body %s hangs from the driven body %s: not supported", m->body[b].name, m->body[p].name);
		switch (s->j[j].kind) {
		case J_WELD:
			B->kind = s->b[p].kind == B_STATIC ? B_STATIC : B_WELD;
			B->host = s->b[p].host;
			break;
		case J_DRIVEN:
			if (s->j[s->j[j].drvj].kind != J_HINGE)
				return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s follows %s, which is not a one-coordinate joint", m->joint[j].name, m->coord[s->j[j].drv].name);
			B->kind = B_DRIVEN;
			B->host = s->b[p].host;
			break;
		default:
			B->kind = B_DYN;
			B->host = b;
		}
	}
	/* posture for construction: ball coordinates at 0 (AMotor Euler reference) */
	qref = malloc(sizeof(double) * (size_t)m->ncoord);
	if (!qref) return MSK_ENOMEM;
	memcpy(qref, s->q, sizeof(double) * (size_t)m->ncoord);
	for (jj = 0; jj < m->njoint; jj++)
		if (s->j[jj].kind == J_BALL) for (i = 0; i < 3; i++) qref[s->j[jj].c[i]] = 0;
	msk_model_couple(m, qref);
	poses(s, qref, &(msk_pose){ { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, { 0, 0, 0 } }, s->P);
	/* the free root starts where its weld put it */
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint;
		if (s->j[j].kind == J_FREE) {
			msk_pose X;
			msk_kin_joint(m, j, qref, &X);
			msk_pose_mul(&s->P[m->joint[j].parent], &X, &s->P[b]);
		}
	}
	if (m->nbody > 1) {
		/* recompute children of a free root */
		for (b = 1; b < m->nbody; b++) {
			int j = m->body[b].joint;
			msk_pose X;
			if (s->j[j].kind == J_FREE) continue;
			msk_kin_joint(m, j, qref, &X);
			msk_pose_mul(&s->P[m->joint[j].parent], &X, &s->P[b]);
		}
	}
	for (b = 1; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		msk_pose Hi;
		if (B->kind == B_WELD || B->kind == B_DRIVEN) {
			msk_pose_inv(&s->P[B->host], &Hi);
			msk_pose_mul(&Hi, &s->P[b], &B->off);
		} else msk_pose_identity(&B->off);
	}
	/* composite masses */
	for (b = 1; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		double M = 0, c[3] = { 0, 0, 0 }, I[9] = { 0 };
		dMass dm;
		int k;
		if (B->kind != B_DYN) continue;
		for (k = 1; k < m->nbody; k++) {
			double x[3];
			if (s->b[k].host != b || s->b[k].kind == B_STATIC) continue;
			msk_pose_apply(&s->b[k].off, m->body[k].com, x);
			M += m->body[k].mass;
			for (i = 0; i < 3; i++) c[i] += m->body[k].mass * x[i];
		}
		if (!(M > 0)) { free(qref); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "body %s has no mass", m->body[b].name); }
		for (i = 0; i < 3; i++) c[i] /= M;
		for (k = 1; k < m->nbody; k++) {
			double x[3], d[3];
			if (s->b[k].host != b || s->b[k].kind == B_STATIC) continue;
			msk_pose_apply(&s->b[k].off, m->body[k].com, x);
			for (i = 0; i < 3; i++) d[i] = x[i] - c[i];
			add_inertia(I, s->b[k].off.R, m->body[k].inertia, m->body[k].mass, d);
		}
		memcpy(B->c, c, sizeof c);
		B->mass = M;
		B->id = dBodyCreate(s->w);
		dMassSetParameters(&dm, M, 0, 0, 0, I[0], I[4], I[8], I[1], I[2], I[5]);
		if (!dMassCheck(&dm)) { free(qref); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "body %s: inertia is not physical", m->body[b].name); }
		dBodySetMass(B->id, &dm);
		/* ODE's implicit gyroscopic term damps rotation (a 3-D chain loses
		 * 2 % of its energy in 10 s at 1 ms with it, 0.2 % without) */
		dBodySetGyroscopicMode(B->id, 0);
	}
	/* place bodies at the construction posture, then joints */
	{
		double *qsave = s->q, z[3] = { 0, 0, 0 }, *qdsave = s->qd, *zero = calloc((size_t)m->ncoord, sizeof(double));
		if (!zero) { free(qref); return MSK_ENOMEM; }
		s->q = qref; s->qd = zero;
		set_bodies(s, 1, z, z);
		s->q = qsave; s->qd = qdsave;
		free(zero);
	}
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		dBodyID bc = s->b[jt->child].id, bp = s->b[s->b[jt->parent].host].id;
		if (s->b[jt->parent].host == 0) bp = 0;
		if (J->kind == J_HINGE) {
			J->id = dJointCreateHinge(s->w, 0);
			dJointAttach(J->id, bc, bp);
			if (J->exact) {
				const msk_coord *co = &m->coord[J->c[0]];
				J->qref = qref[J->c[0]];
				hinge_axis(s, jj);
				dJointSetHingeAnchor(J->id, J->xa[0], J->xa[1], J->xa[2]);
				dJointSetHingeAxis(J->id, J->u[0], J->u[1], J->u[2]);
				if (co->clamped) {
					dJointSetHingeParam(J->id, dParamLoStop, fmax(-PI, co->lo - J->qref));
					dJointSetHingeParam(J->id, dParamHiStop, fmin(PI, co->hi - J->qref));
				}
			}
		} else if (J->kind == J_BALL) {
			double xo[3], RF[9], a1[3], a3[3], ax[3], PFR[9];
			msk_pose PF;
			const msk_coord *c1 = &m->coord[J->c[0]], *c2 = &m->coord[J->c[1]], *c3 = &m->coord[J->c[2]];
			msk_rot_xyz(jt->p_ori, PFR);
			memcpy(PF.R, PFR, sizeof PFR);
			memcpy(PF.p, jt->p_loc, sizeof PF.p);
			msk_pose_apply(&s->P[jt->parent], jt->p_loc, xo);
			J->id = dJointCreateBall(s->w, 0);
			dJointAttach(J->id, bc, bp);
			dJointSetBallAnchor(J->id, xo[0], xo[1], xo[2]);
			/* Euler AMotor with body1 = child: axis 0 = r3 (child), axis 2 = r1
			 * (parent); ODE's angles are then (q3, -sig2 q2, q1) (measured) */
			msk_m3_mul(s->P[jt->parent].R, PFR, RF);
			for (i = 0; i < 3; i++) ax[i] = J->B[i];
			msk_m3_vec(RF, ax, a1);
			for (i = 0; i < 3; i++) ax[i] = J->B[6 + i];
			msk_m3_vec(RF, ax, a3);          /* at the construction posture M = F */
			J->am = dJointCreateAMotor(s->w, 0);
			dJointAttach(J->am, bc, bp);
			dJointSetAMotorMode(J->am, dAMotorEuler);
			dJointSetAMotorAxis(J->am, 0, 1, a3[0], a3[1], a3[2]);
			dJointSetAMotorAxis(J->am, 2, 2, a1[0], a1[1], a1[2]);
			if (c3->clamped && !s->pstop) { dJointSetAMotorParam(J->am, dParamLoStop, c3->lo); dJointSetAMotorParam(J->am, dParamHiStop, c3->hi); }
			if (c2->clamped && !s->pstop) {
				double lo = J->sig2 > 0 ? -c2->hi : c2->lo, hi = J->sig2 > 0 ? -c2->lo : c2->hi;
				dJointSetAMotorParam(J->am, dParamLoStop2, lo);
				dJointSetAMotorParam(J->am, dParamHiStop2, hi);
			}
			if (c1->clamped && !s->pstop) { dJointSetAMotorParam(J->am, dParamLoStop3, c1->lo); dJointSetAMotorParam(J->am, dParamHiStop3, c1->hi); }
			dJointSetFeedback(J->am, &J->fbm);
			(void)PF;
		}
		if (J->id) dJointSetFeedback(J->id, &J->fb);
	}
	free(qref);
	return 0;
}

static void cpath_setup(msk_sim *s)
{
	const msk_model *m = s->m;
	int i, k, c;
	for (i = 0; i < m->nmus; i++) {
		struct cpath *P = &s->cp[i];
		const msk_muscle *mu = &m->mus[i];
		P->mode = mu->nw > 0 ? 2 : 1;
		P->n = -1;               /* nothing held yet */
		for (k = 0; k < mu->np; k++) if (m->pt[mu->p0 + k].type != MSK_PT_FIXED) P->mode = 0;
		P->nx = 0;
		for (c = 0; c < m->ncoord; c++)
			if (s->cfree[c] && msk_path_crosses(m, 0, i, c)) {
				if (P->nx == (int)(sizeof P->cross / sizeof P->cross[0])) { P->mode = 0; break; }
				P->cross[P->nx++] = c;
			}
		if (s->o.path_tol <= 0 && P->mode == 2) P->mode = 0;
	}
}

/* body-frame point of a world point on body b at the current poses */
static void to_local(const msk_sim *s, int b, const double x[3], double l[3]) { msk_pose_applyT(&s->P[b], x, l); }

/* keep the first and last point and every point next to a point of another
 * body; hold them in their body frames */
static void cpath_hold(msk_sim *s, int i, msk_path *p)
{
	struct cpath *P = &s->cp[i];
	int k, n = 0, d;
	double chords = 0;
	for (k = 0; k < p->n; k++) {
		if (k > 0 && k + 1 < p->n && p->body[k] == p->body[k - 1] && p->body[k] == p->body[k + 1]) continue;
		p->body[n] = p->body[k];
		memcpy(p->x[n], p->x[k], sizeof p->x[n]);
		if (n > 0) {
			double dd = 0;
			for (d = 0; d < 3; d++) dd += (p->x[n][d] - p->x[n - 1][d]) * (p->x[n][d] - p->x[n - 1][d]);
			chords += sqrt(dd);
		}
		P->body[n] = p->body[n];
		to_local(s, p->body[n], p->x[n], P->loc[n]);
		n++;
	}
	p->n = n;
	P->n = n;
	P->lc = p->length - chords;
	memcpy(&s->cq[(size_t)i * s->m->ncoord], s->q, sizeof(double) * (size_t)s->m->ncoord);
}

/* the held path at the current poses; 0 when held, 1 when an exact one is due */
static int cpath_get(msk_sim *s, int i, msk_path *p)
{
	const struct cpath *P = &s->cp[i];
	const double *q0 = &s->cq[(size_t)i * s->m->ncoord];
	int k, d;
	double L = P->lc;
	if (P->mode == 0 || P->n < 0) return 1;
	if (P->mode == 2)
		for (k = 0; k < P->nx; k++) if (fabs(s->q[P->cross[k]] - q0[P->cross[k]]) > s->o.path_tol) return 1;
	p->n = P->n;
	for (k = 0; k < P->n; k++) {
		p->body[k] = P->body[k];
		msk_pose_apply(&s->P[P->body[k]], P->loc[k], p->x[k]);
		if (k > 0) {
			double dd = 0;
			for (d = 0; d < 3; d++) dd += (p->x[k][d] - p->x[k - 1][d]) * (p->x[k][d] - p->x[k - 1][d]);
			L += sqrt(dd);
		}
	}
	p->length = L;
	return 0;
}

/* angular motors for the passive moments (one axis per coordinate, body 1
 * the child) and the stops as spring-dampers */
static void pas_build(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, k;
	double erp = 0, cfm = 0;
	if (s->o.stop_k > 0) {
		double g = s->h * s->o.stop_k + (s->o.stop_d > 0 ? s->o.stop_d : 0);
		erp = s->h * s->o.stop_k / g;     /* ODE's spring-damper: ERP = h kp/(h kp + kd) */
		cfm = 1 / g;                      /*                      CFM = 1/(h kp + kd) */
	}
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		int n = J->kind == J_HINGE ? 1 : J->kind == J_BALL ? 3 : 0, any = 0;
		dBodyID bc, bp;
		if (!n) continue;
		if (erp > 0) {
			if (J->kind == J_HINGE) {
				dJointSetHingeParam(J->id, dParamStopERP, erp);
				dJointSetHingeParam(J->id, dParamStopCFM, cfm);
			} else
				for (k = 0; k < 3; k++) {
					dJointSetAMotorParam(J->am, dParamStopERP + k * dParamGroup, erp);
					dJointSetAMotorParam(J->am, dParamStopCFM + k * dParamGroup, cfm);
				}
		}
		for (k = 0; k < n; k++) any |= s->pas[J->c[k]].on | s->pas[J->c[k]].stop;
		if (!any) continue;
		bc = s->b[jt->child].id;
		bp = s->b[jt->parent].host ? s->b[s->b[jt->parent].host].id : 0;
		J->pm = dJointCreateAMotor(s->w, 0);
		dJointAttach(J->pm, bc, bp);
		dJointSetAMotorMode(J->pm, dAMotorUser);
		dJointSetAMotorNumAxes(J->pm, n);
		for (k = 0; k < n; k++) {
			dJointSetAMotorAxis(J->pm, k, 0, k == 0, k == 1, k == 2);
			dJointSetAMotorParam(J->pm, dParamFMax + k * dParamGroup, s->pas[J->c[k]].on || s->pas[J->c[k]].stop ? dInfinity : 0);
		}
	}
}

/* Passive moments as a linearly implicit spring-damper on each coordinate:
 * a generalized force Q = tau0 - g qd_{n+1} is an ODE motor row on an axis
 * whose rate is qd/n (n = 1/s for a hinge; for the ball the dual basis of
 * the rotation-rate axes, so that each row sees exactly one coordinate
 * rate): ODE solves lambda = (vel - rate_{n+1}) / cfm with the bodies' next
 * velocities, i.e. 1/cfm = g n^2, vel = tau0 / (g n).  The row is centred
 * (second order; K = -dtau/dq at q_n).  ODE's speeds
 * are the leapfrog half-step ones (qd_{n-1/2} now, qd_{n+1/2} solved for),
 * so the damping takes their mean and the stiffness term acts on their
 * difference only:
 *   Q = tau(q_n) - d (qd_{n-1/2} + qd_{n+1/2}) / 2 - (h K / 2) (qd_{n+1/2} - qd_{n-1/2})
 * The last term is O(h^2) (the difference is h qdd) but keeps the stiff
 * exponentials and the stops stable at any step: it adds h^2 K / 2 to the
 * coordinate's inertia, so the leapfrog frequency obeys w h < sqrt(2).
 * The stops (clamped coordinates) are in the same row: beyond the range a
 * spring-damper (stop_k, stop_d) that only pushes (engaged while
 * stop_k |excess| - stop_d qd_{n-1/2} pushes back), with K += stop_k,
 * d += stop_d. */
static void pas_motor(msk_sim *s, dJointID pm, int k, int c, const double ax[3], double n)
{
	const struct pas *p = &s->pas[c];
	const msk_coord *co = &s->m->coord[c];
	double K = 0, tau = 0, d = 0, g, q = s->q[c], v = s->qd[c];
	if (!p->on && !p->stop) return;
	if (p->on) {
		tau = pas_tau(p, q, &K);
		if (K < 0) K = 0;
		d = p->damp;
	}
	if (p->stop) {
		double ks = s->o.stop_k, ds = s->o.stop_d > 0 ? s->o.stop_d : 0;
		/* the penetration averaged over the positions the step sweeps,
		 * q_n -+ |qd| h / 2 (the leapfrog impulse h F(q_n) stands for the
		 * integral of F over the step): the stop engages in proportion to
		 * the time spent beyond the range, not a step late; phi the
		 * fraction of the swept interval beyond it */
		{
			double w = 0.5 * fabs(v) * s->h, qa = q - w, qb = q + w, P = 0, phi = 0;
			if (qb <= co->lo) { P = co->lo - q; phi = 1; }
			else if (qa < co->lo) { phi = (co->lo - qa) / (qb - qa); P = 0.5 * (co->lo - qa) * phi; }
			if (phi > 0 && ks * P - ds * phi * v > 0) { tau += ks * P; K += ks * phi; d += ds * phi; }
			else {
				P = 0; phi = 0;
				if (qa >= co->hi) { P = q - co->hi; phi = 1; }
				else if (qb > co->hi) { phi = (qb - co->hi) / (qb - qa); P = 0.5 * (qb - co->hi) * phi; }
				if (phi > 0 && ks * P + ds * phi * v > 0) { tau -= ks * P; K += ks * phi; d += ds * phi; }
			}
		}
	}
	g = 0.5 * K * s->h + 0.5 * d;
	tau += (0.5 * K * s->h - 0.5 * d) * v;
	if (g < 1e-9) g = 1e-9;
	dJointSetAMotorAxis(pm, k, 0, ax[0], ax[1], ax[2]);
	dJointSetAMotorParam(pm, dParamCFM + k * dParamGroup, 1 / (g * n * n));
	dJointSetAMotorParam(pm, dParamVel + k * dParamGroup, tau / (g * n));
}

static void ball_dual(const msk_sim *s, int jj, double d[3][3]);

static void pas_apply(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, k;
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		if (!J->pm) continue;
		if (J->kind == J_HINGE) pas_motor(s, J->pm, 0, J->c[0], J->u, 1 / J->s);
		else for (k = 0; k < 3; k++) pas_motor(s, J->pm, k, J->c[k], J->dual[k], norm(J->dual[k]));
	}
}

/* fast mode: the fit (given or made here) and each element's coordinates */
static int fast_setup(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int i, k, rc, ne = m->nmus + m->nlig;
	s->xc = malloc(sizeof(int) * (size_t)(ne * MSK_SURR_MAXD + 1));
	s->xr = calloc((size_t)(ne * MSK_SURR_MAXD + 1), sizeof(double));
	s->Q = calloc((size_t)(m->ncoord + 1), sizeof(double));
	s->lmp = calloc((size_t)(2 * m->nmus + 1), sizeof(double));
	s->lmpp = s->lmp + m->nmus;
	if (!s->xc || !s->xr || !s->Q || !s->lmp) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	if (s->o.surr) s->surr = s->o.surr;
	else {
		if ((rc = msk_surr_new(m, NULL, &s->own_surr, err))) return rc;
		s->surr = s->own_surr;
	}
	for (i = 0; i < ne; i++) {
		int c[MSK_SURR_MAXD], d = msk_surr_cross(s->surr, i >= m->nmus, i >= m->nmus ? i - m->nmus : i, c);
		for (k = 0; k < MSK_SURR_MAXD; k++) {
			s->xc[(size_t)i * MSK_SURR_MAXD + (size_t)k] = k < d ? c[k] : -1;
			if (k < d && !s->cfree[c[k]])
				return msk_err_set(err, MSK_EINVAL, "", 0, 0, "fast mode: the fit's coordinate %s is not free in the simulation", m->coord[c[k]].name);
		}
	}
	return 0;
}

int msk_sim_new(const msk_model *m, const msk_sim_opts *o, msk_sim **out, msk_err *err)
{
	msk_sim *s;
	int rc, c, i, nc = m->ncoord;
	double z[3] = { 0, 0, 0 };
	*out = NULL;
	if (!(s = calloc(1, sizeof *s))) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	s->m = m;
	if (o) s->o = *o; else msk_sim_opts_default(&s->o);
	if (!(s->o.step > 0) || s->o.step > 0.1) {
		double st = s->o.step;
		free(s);
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "step %s s: must be in (0, 0.1]", msk_num(st).s);
	}
	if (!(s->o.speed_max > 0)) s->o.speed_max = 200;
	if (!(s->o.energy_max > 0)) s->o.energy_max = 1e5;
	s->h = s->o.step;
	if (ode_refs++ == 0) {
		dInitODE2(0);
		dSetErrorHandler(ode_msg);
		dSetDebugHandler(ode_msg);
		dSetMessageHandler(ode_msg);
	}
	s->w = dWorldCreate();
	s->b = calloc((size_t)m->nbody, sizeof *s->b);
	s->j = calloc((size_t)(m->njoint ? m->njoint : 1), sizeof *s->j);
	s->cfree = calloc((size_t)(nc ? nc : 1), sizeof(int));
	s->q = calloc((size_t)(4 * nc + nc + 1), sizeof(double));
	s->qs = calloc((size_t)(3 * nc + 1), sizeof(double));
	s->P = malloc(sizeof(msk_pose) * (size_t)m->nbody * 3);
	s->u = calloc((size_t)(7 * m->nmus + 1), sizeof(double));
	s->ll = calloc((size_t)(3 * m->nlig + 1), sizeof(double));
	s->mp = malloc(sizeof(msk_path) * (size_t)(m->nmus + 1));
	s->lp = malloc(sizeof(msk_path) * (size_t)(m->nlig + 1));
	s->pas = calloc((size_t)(nc ? nc : 1), sizeof *s->pas);
	s->cp = malloc(sizeof *s->cp * (size_t)(m->nmus + 1));
	s->cq = malloc(sizeof(double) * (size_t)(m->nmus * nc + 1));
	s->fg = malloc(sizeof(double) * (size_t)(2 * m->nmus + 1));
	for (i = 0; s->fg && i < m->nmus; i++) {
		double hh = m->mus[i].lopt * sin(m->mus[i].alpha0);
		s->fg[2 * i] = msk_mtu_lm_min(&m->mus[i]);
		s->fg[2 * i + 1] = hh * hh;
	}
	if (!s->fg || !s->pas || !s->cp || !s->cq || !s->j || !s->cfree || !s->q || !s->qs || !s->P || !s->u || !s->ll || !s->mp || !s->lp) {
		msk_sim_free(s);
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	}
	s->qd = s->q + nc; s->qdd = s->q + 2 * nc;
	s->Pa = s->P + m->nbody; s->Pb = s->P + 2 * m->nbody;
	s->a = s->u + m->nmus; s->lm = s->u + 2 * m->nmus; s->lmt = s->u + 3 * m->nmus;
	s->vmt = s->u + 4 * m->nmus; s->ft = s->u + 5 * m->nmus; s->vm = s->u + 6 * m->nmus;
	s->lv = s->ll + m->nlig; s->lf = s->ll + 2 * m->nlig;
	dWorldSetGravity(s->w, m->gravity[0], m->gravity[1], m->gravity[2]);
	/* ERP 0.8: joint drift is corrected within a few steps (with 0.2 the
	 * 150 deg pendulum period is 3e-4 short at 1 ms; with 0.8, 1e-6) */
	dWorldSetERP(s->w, 0.8);
	dWorldSetCFM(s->w, 1e-10);
	dWorldSetDamping(s->w, 0, 0);
	if (o && o->q0) memcpy(s->q, o->q0, sizeof(double) * (size_t)nc);
	else msk_model_default_q(m, s->q);
	if (o && o->qd0) memcpy(s->qd, o->qd0, sizeof(double) * (size_t)nc);
	for (c = 0; c < nc; c++) if (m->coord[c].locked) { s->q[c] = m->coord[c].def; s->qd[c] = 0; }
	msk_model_couple(m, s->q);
	s->pstop = s->o.fast && s->o.stop_k > 0;
	if ((rc = build(s, err))) { msk_sim_free(s); return rc; }
	for (c = 0; c < nc; c++) s->cfree[c] = 0;
	for (i = 0; i < m->njoint; i++) {
		int k;
		if (s->j[i].kind == J_HINGE) s->cfree[s->j[i].c[0]] = 1;
		if (s->j[i].kind == J_BALL) for (k = 0; k < 3; k++) s->cfree[s->j[i].c[k]] = 1;
	}
	for (c = 0; c < nc; c++) if (!s->cfree[c]) s->qd[c] = 0;
	for (i = 0; i < m->njoint; i++) if (s->j[i].kind == J_FREE) s->froot = 1;
	pas_setup(s);
	pas_build(s);
	cpath_setup(s);
	if (s->o.fast && (rc = fast_setup(s, err))) { msk_sim_free(s); return rc; }
	/* coupled speeds follow their drivers */
	for (c = 0; c < nc; c++)
		if (m->coord[c].indep >= 0) {
			double d1;
			msk_fn_eval(&m->coord[c].couple, s->q[m->coord[c].indep], &d1, NULL);
			s->qd[c] = d1 * s->qd[m->coord[c].indep];
		}
	/* the real initial state */
	set_bodies(s, 1, z, z);
	for (i = 0; i < m->nmus; i++) { s->u[i] = s->a[i] = msk_act_clip(&m->mus[i], 0); }
	if ((rc = eval_forces(s, 1, err))) { msk_sim_free(s); return rc; }
	*out = s;
	return 0;
}

void msk_sim_free(msk_sim *s)
{
	if (!s) return;
	if (s->w) {
		dWorldDestroy(s->w);
		if (--ode_refs == 0) dCloseODE();
	}
	free(s->b); free(s->j); free(s->cfree); free(s->q); free(s->qs); free(s->P);
	free(s->u); free(s->ll); free(s->mp); free(s->lp); free(s->pas); free(s->cp); free(s->cq);
	msk_surr_free(s->own_surr); free(s->xc); free(s->xr); free(s->Q); free(s->lmp); free(s->fg);
	free(s);
}

void msk_sim_set_excitation(msk_sim *s, const double *u)
{
	int i;
	for (i = 0; i < s->m->nmus; i++) {
		double v = u[i];
		if (!(v >= 0)) v = 0;
		if (v > 1) v = 1;
		s->u[i] = v;
	}
}

int msk_sim_start(msk_sim *s, const double *u, msk_err *err)
{
	int i;
	s->nstep = 0;
	msk_sim_set_excitation(s, u);
	for (i = 0; i < s->m->nmus; i++) s->a[i] = msk_act_clip(&s->m->mus[i], s->u[i]);
	return eval_forces(s, 1, err);
}

/* q, qd from the ODE bodies after a step */
static void extract(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, k, c, i;
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		double wp[3], wc[3], wr[3];
		if (J->kind != J_HINGE && J->kind != J_BALL) continue;
		ode_omega(s, jt->parent, wp);
		ode_omega(s, jt->child, wc);
		for (i = 0; i < 3; i++) wr[i] = wc[i] - wp[i];
		if (J->kind == J_HINGE) {
			c = J->c[0];
			if (J->exact) {
				s->q[c] = unwrap(J->qref + dJointGetHingeAngle(J->id), s->q[c]);
				s->qd[c] = dJointGetHingeAngleRate(J->id);
			} else {
				s->q[c] += dJointGetHingeAngle(J->id) / J->s;
				s->qd[c] = dJointGetHingeAngleRate(J->id) / J->s;
			}
		} else {
			msk_pose Pp, Pc;
			double RF[9], RM[9], R[9], T[9], Bt[9], ang[3], ang0[3], wF[3];
			double A[9], r1[9], r2[9], r12[9], col[3][3], det;
			/* speeds: w_F = a1 q1' + R(a1,q1) a2 q2' + R(a1,q1) R(a2,q2) a3 q3' */
			ode_pose(s, jt->parent, &Pp);
			msk_rot_xyz(jt->p_ori, T);
			msk_m3_mul(Pp.R, T, RF);
			msk_m3_tvec(RF, wr, wF);
			for (k = 0; k < 3; k++) ang0[k] = s->q[J->c[k]];
			/* angles from the new poses: R' = B' R_FM B (J->B rows = axes) */
			ode_pose(s, jt->child, &Pc);
			msk_rot_xyz(jt->c_ori, T);
			msk_m3_mul(Pc.R, T, RM);
			msk_m3_tmul(RF, RM, R);
			msk_m3_mul(J->B, R, T);
			for (i = 0; i < 9; i++) Bt[i] = J->B[3 * (i % 3) + i / 3];
			msk_m3_mul(T, Bt, T);
			angles_xyz(T, ang);
			for (k = 0; k < 3; k++) ang[k] = unwrap(ang[k], ang0[k]);
			msk_rot_axis(&J->B[0], ang[0], r1);
			msk_rot_axis(&J->B[3], ang[1], r2);
			msk_m3_mul(r1, r2, r12);
			for (i = 0; i < 3; i++) col[0][i] = J->B[i];
			msk_m3_vec(r1, &J->B[3], col[1]);
			msk_m3_vec(r12, &J->B[6], col[2]);
			for (i = 0; i < 3; i++) { A[3 * i] = col[0][i]; A[3 * i + 1] = col[1][i]; A[3 * i + 2] = col[2][i]; }
			det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
			for (k = 0; k < 3; k++) {
				double M[9];
				memcpy(M, A, sizeof M);
				for (i = 0; i < 3; i++) M[3 * i + k] = wF[i];
				s->qd[J->c[k]] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) + M[2] * (M[3] * M[7] - M[4] * M[6])) / det;
			}
			for (k = 0; k < 3; k++) s->q[J->c[k]] = ang[k];
		}
	}
	for (c = 0; c < m->ncoord; c++)
		if (m->coord[c].indep >= 0) {
			double d1;
			s->q[c] = msk_fn_eval(&m->coord[c].couple, s->q[m->coord[c].indep], &d1, NULL);
			s->qd[c] = d1 * s->qd[m->coord[c].indep];
		}
}

static int in_subtree(const msk_model *m, int b, int root)
{
	while (b > 0) {
		if (b == root) return 1;
		b = m->joint[m->body[b].joint].parent;
	}
	return 0;
}

/* Coupled hinges: put the child (and everything it carries) on the exact
 * coupled pose of the new coordinate by one rigid correction of the subtree.
 * Velocities are left as ODE computed them: the next step's constraint solve
 * (hinge re-aimed at the new screw axis) projects them in the mass metric,
 * like an impulse would; correcting the child's velocity alone would give it
 * an impulse without reaction on the parent (tried: it injects energy). */
static void project_coupled(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, b;
	for (jj = 0; jj < m->njoint; jj++) {
		const sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		msk_pose Pp, Pc, Pe, C, X;
		int ch = jt->child;
		if (J->kind != J_HINGE || J->exact) continue;
		ode_pose(s, jt->parent, &Pp);
		host_pose(s, ch, &Pc);
		msk_kin_joint(m, jj, s->q, &X);
		msk_pose_mul(&Pp, &X, &Pe);
		msk_pose_inv(&Pc, &C);
		msk_pose_mul(&Pe, &C, &C);
		for (b = 1; b < m->nbody; b++) {
			const sbody *B = &s->b[b];
			msk_pose H;
			double x[3];
			dMatrix3 D;
			if (B->kind != B_DYN || !in_subtree(m, b, ch)) continue;
			host_pose(s, b, &H);
			msk_pose_mul(&C, &H, &H);
			msk_pose_apply(&H, B->c, x);
			to_ode_R(H.R, D);
			dBodySetPosition(B->id, x[0], x[1], x[2]);
			dBodySetRotation(B->id, D);
		}
	}
}

static int check(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int b, c, i;
	double ke = 0;
	for (b = 1; b < m->nbody; b++) {
		const sbody *B = &s->b[b];
		const dReal *p, *v, *w;
		if (B->kind != B_DYN) continue;
		p = dBodyGetPosition(B->id); v = dBodyGetLinearVel(B->id); w = dBodyGetAngularVel(B->id);
		for (i = 0; i < 3; i++)
			if (!isfinite(p[i]) || !isfinite(v[i]) || !isfinite(w[i]))
				return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: body %s: non-finite state", s->t, m->body[b].name);
	}
	for (c = 0; c < m->ncoord; c++) {
		if (!isfinite(s->q[c]) || !isfinite(s->qd[c]))
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: coordinate %s: non-finite value", s->t, m->coord[c].name);
		if (s->cfree[c] && fabs(s->qd[c]) > s->o.speed_max)
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: joint %s: coordinate %s speed %.4g deg/s exceeds %.4g deg/s",
			                   s->t, m->joint[m->coord[c].joint].name, m->coord[c].name, s->qd[c] * 180 / PI, s->o.speed_max * 180 / PI);
	}
	msk_sim_energy(s, &ke, NULL);
	if (!(ke <= s->o.energy_max)) {
		/* name the body with the largest kinetic energy */
		int worst = 0;
		double wk = -1;
		for (b = 1; b < m->nbody; b++) {
			const sbody *B = &s->b[b];
			const dReal *v;
			double k;
			if (B->kind != B_DYN) continue;
			v = dBodyGetLinearVel(B->id);
			k = 0.5 * B->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
			if (k > wk) { wk = k; worst = b; }
		}
		return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: runaway energy (kinetic %.4g J > %.4g J), fastest body %s",
		                   s->t, ke, s->o.energy_max, m->body[worst].name);
	}
	return 0;
}

/* ball joint jj at the current q: the world axes w_k of the three rotation
 * rates (omega_rel = sum w_k qd_k) and their dual basis d_k (d_k . w_j =
 * delta_kj): a torque sum Q_k d_k has the generalised forces Q_k */
static void ball_dual(const msk_sim *s, int jj, double d[3][3])
{
	const sjoint *J = &s->j[jj];
	const msk_joint *jt = &s->m->joint[jj];
	double T[9], RF[9], r1[9], r12[9], w[3][3], f[3][3], det;
	int k, i;
	msk_rot_xyz(jt->p_ori, T);
	msk_m3_mul(s->P[jt->parent].R, T, RF);
	msk_rot_axis(&J->B[0], s->q[J->c[0]], r1);
	msk_rot_axis(&J->B[3], s->q[J->c[1]], r12);
	msk_m3_mul(r1, r12, r12);
	memcpy(f[0], &J->B[0], sizeof f[0]);
	msk_m3_vec(r1, &J->B[3], f[1]);
	msk_m3_vec(r12, &J->B[6], f[2]);
	for (k = 0; k < 3; k++) msk_m3_vec(RF, f[k], w[k]);
	msk_v3_cross(w[1], w[2], d[0]);
	msk_v3_cross(w[2], w[0], d[1]);
	msk_v3_cross(w[0], w[1], d[2]);
	det = dot(w[0], d[0]);
	for (k = 0; k < 3; k++) for (i = 0; i < 3; i++) d[k][i] /= det;
}

/* fast mode: the generalised forces Q_c = sum r_c F of the muscles and
 * ligaments as joint torques: hinges through their torque pair (J->tau,
 * applied with the re-aimed axis), ball joints as the torque sum Q_k d_k
 * on the child and its reaction on the parent */
static void fast_forces(msk_sim *s)
{
	const msk_model *m = s->m;
	int i, k, jj, nm = m->nmus;
	memset(s->Q, 0, sizeof(double) * (size_t)m->ncoord);
	for (i = 0; i < nm + m->nlig; i++) {
		const int *c = s->xc + (size_t)i * MSK_SURR_MAXD;
		const double *r = s->xr + (size_t)i * MSK_SURR_MAXD;
		double F = i < nm ? s->ft[i] : s->lf[i - nm];
		if (i < nm && m->mus[i].placeholder) continue;
		if (!(F > 0)) continue;
		for (k = 0; k < MSK_SURR_MAXD && c[k] >= 0; k++) s->Q[c[k]] += r[k] * F;
	}
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		if (J->kind == J_HINGE) J->tau += s->Q[J->c[0]];
		else if (J->kind == J_BALL) {
			double t[3] = { 0, 0, 0 };
			int hp = s->b[jt->parent].host;
			for (k = 0; k < 3; k++) for (i = 0; i < 3; i++) t[i] += s->Q[J->c[k]] * J->dual[k][i];
			dBodyAddTorque(s->b[jt->child].id, t[0], t[1], t[2]);
			if (hp) dBodyAddTorque(s->b[hp].id, -t[0], -t[1], -t[2]);
		}
	}
}

int msk_sim_step(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int i, jj, c, rc;
	double *qd0 = s->qs + 2 * m->ncoord;
	double z[3] = { 0, 0, 0 };
	/* 1. forces of the current state */
	for (jj = 0; jj < m->njoint; jj++) {
		s->j[jj].tau = 0;
		if (s->j[jj].kind == J_BALL) ball_dual(s, jj, s->j[jj].dual);
	}
	if (s->surr) fast_forces(s);
	else {
		for (i = 0; i < m->nmus; i++) if (!m->mus[i].placeholder) path_force(s, &s->mp[i], s->ft[i]);
		for (i = 0; i < m->nlig; i++) path_force(s, &s->lp[i], s->lf[i]);
	}
	/* 2. hinges on their screw axes, torque pairs of driven bodies */
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		if (J->kind != J_HINGE) continue;
		if (J->exact) {
			dVector3 ax;
			dJointGetHingeAxis(J->id, ax);
			J->u[0] = ax[0]; J->u[1] = ax[1]; J->u[2] = ax[2];
			J->s = 1;
		} else hinge_aim(s, jj);
		if (J->tau != 0) {
			const msk_joint *jt = &m->joint[jj];
			double T = J->tau / J->s;
			int hc = s->b[jt->child].host, hp = s->b[jt->parent].host;
			if (hc) dBodyAddTorque(s->b[hc].id, T * J->u[0], T * J->u[1], T * J->u[2]);
			if (hp) dBodyAddTorque(s->b[hp].id, -T * J->u[0], -T * J->u[1], -T * J->u[2]);
		}
	}
	pas_apply(s);
	memcpy(qd0, s->qd, sizeof(double) * (size_t)m->ncoord);
	dWorldStep(s->w, s->h);
	s->t += s->h;
	/* 3-4. read back, project */
	extract(s);
	if ((rc = check(s, err))) return rc;
	for (c = 0; c < m->ncoord; c++) s->qdd[c] = (s->qd[c] - qd0[c]) / s->h;
	if (s->nstep == 0 && !s->froot) {
		/* leapfrog start (see the top of the file) */
		for (c = 0; c < m->ncoord; c++) {
			if (!s->cfree[c]) continue;
			s->q[c] -= 0.5 * s->h * (s->qd[c] - qd0[c]);
			s->qd[c] = 0.5 * (s->qd[c] + qd0[c]);
		}
		msk_model_couple(m, s->q);
		for (c = 0; c < m->ncoord; c++)
			if (m->coord[c].indep >= 0) {
				double d1;
				msk_fn_eval(&m->coord[c].couple, s->q[m->coord[c].indep], &d1, NULL);
				s->qd[c] = d1 * s->qd[m->coord[c].indep];
			}
		set_bodies(s, 1, z, z);
	}
	s->nstep++;
	{
		double wr[3] = { 0, 0, 0 }, vr[3] = { 0, 0, 0 };
		int b;
		for (b = 1; b < m->nbody; b++)
			if (s->b[b].kind == B_DYN && s->j[m->body[b].joint].kind == J_FREE) {
				memcpy(wr, dBodyGetAngularVel(s->b[b].id), sizeof wr);
				memcpy(vr, dBodyGetLinearVel(s->b[b].id), sizeof vr);
			}
		project_coupled(s);
		poses(s, s->q, NULL, s->P);
		(void)wr; (void)vr;
	}
	(void)z;
	/* 5. muscle states */
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *mu = &m->mus[i];
		double a = msk_act_clip(mu, s->a[i]), u = s->u[i], tau;
		if (mu->placeholder) continue;
		if (u < mu->amin) u = mu->amin;
		tau = u > a ? mu->tau_act * (0.5 + 1.5 * a) : mu->tau_deact / (0.5 + 1.5 * a);
		if (!(tau > 0)) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "muscle %s: activation time constants must be positive", mu->name);
		{
			/* exponential step with the time constant at the midpoint
			 * (second order; the implicit Euler predictor gives it) */
			double am = 0.5 * (a + (a + s->h * u / tau) / (1 + s->h / tau));
			tau = u > am ? mu->tau_act * (0.5 + 1.5 * am) : mu->tau_deact / (0.5 + 1.5 * am);
			s->a[i] = msk_act_clip(mu, u + (a - u) * exp(-s->h / tau));
		}
	}
	return eval_forces(s, 0, err);
}

double msk_sim_time(const msk_sim *s) { return s->t; }
double msk_sim_step_size(const msk_sim *s) { return s->h; }
const double *msk_sim_q(const msk_sim *s) { return s->q; }
const double *msk_sim_qd(const msk_sim *s) { return s->qd; }
const double *msk_sim_qdd(const msk_sim *s) { return s->qdd; }
int msk_sim_coord_free(const msk_sim *s, int c) { return c >= 0 && c < s->m->ncoord && s->cfree[c]; }

void msk_sim_muscle(const msk_sim *s, int i, msk_sim_mus *o)
{
	o->u = s->u[i]; o->a = s->a[i]; o->lm = s->lm[i]; o->lmt = s->lmt[i]; o->vmt = s->vmt[i]; o->ft = s->ft[i];
	if (s->m->mus[i].placeholder) o->lm = o->lmt = o->vmt = o->ft = 0;
}

void msk_sim_ligament(const msk_sim *s, int i, double *len, double *strain, double *force)
{
	const msk_ligament *lg = &s->m->lig[i];
	double l0 = lg->l0 > 0 ? lg->l0 : msk_lig_l0(lg->lr, lg->er);
	if (len) *len = s->ll[i];
	if (strain) *strain = (s->ll[i] - l0) / l0;
	if (force) *force = s->lf[i];
}

int msk_sim_reaction(const msk_sim *s, int jj, double f[3], double mo[3])
{
	const msk_model *m = s->m;
	const sjoint *J = &s->j[jj];
	const msk_joint *jt = &m->joint[jj];
	double t[3], xo[3], d[3], x[3];
	const dReal *pc;
	int i;
	memset(f, 0, 3 * sizeof(double));
	memset(mo, 0, 3 * sizeof(double));
	if (!J->id) return 0;
	for (i = 0; i < 3; i++) { f[i] = J->fb.f1[i]; t[i] = J->fb.t1[i]; }
	if (J->am) for (i = 0; i < 3; i++) { f[i] += J->fbm.f1[i]; t[i] += J->fbm.t1[i]; }
	/* ODE: torque about the child's centre of mass; move it to the joint centre */
	pc = dBodyGetPosition(s->b[jt->child].id);
	msk_pose_apply(&s->P[jt->child], jt->c_loc, xo);
	for (i = 0; i < 3; i++) d[i] = pc[i] - xo[i];
	msk_v3_cross(d, f, x);
	for (i = 0; i < 3; i++) mo[i] = t[i] + x[i];
	return 1;
}

double msk_sim_energy(const msk_sim *s, double *kin, double *pot)
{
	const msk_model *m = s->m;
	double K = 0, U = 0;
	int b;
	for (b = 1; b < m->nbody; b++) {
		const sbody *B = &s->b[b];
		const dReal *v, *w, *p, *Rd;
		double R[9], Iw[3], wl[3];
		dMass dm;
		if (B->kind != B_DYN) continue;
		v = dBodyGetLinearVel(B->id); w = dBodyGetAngularVel(B->id); p = dBodyGetPosition(B->id);
		Rd = dBodyGetRotation(B->id);
		from_ode_R(Rd, R);
		dBodyGetMass(B->id, &dm);
		msk_m3_tvec(R, w, wl);
		Iw[0] = dm.I[0] * wl[0] + dm.I[1] * wl[1] + dm.I[2] * wl[2];
		Iw[1] = dm.I[4] * wl[0] + dm.I[5] * wl[1] + dm.I[6] * wl[2];
		Iw[2] = dm.I[8] * wl[0] + dm.I[9] * wl[1] + dm.I[10] * wl[2];
		K += 0.5 * dm.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * dot(wl, Iw);
		U -= dm.mass * (m->gravity[0] * p[0] + m->gravity[1] * p[1] + m->gravity[2] * p[2]);
	}
	if (kin) *kin = K;
	if (pot) *pot = U;
	return K + U;
}

void msk_sim_body_pose(const msk_sim *s, int b, msk_pose *X) { *X = s->P[b]; }

int msk_sim_body_free(const msk_sim *s, int b)
{
	int j = s->m->body[b].joint;
	return b > 0 && j >= 0 && s->j[j].kind == J_FREE;
}
