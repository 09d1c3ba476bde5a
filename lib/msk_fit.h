/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_fit.h -- swing-leg inverse dynamics, static optimisation and the
 * muscle-driven gait fit (lib/fit.c).  Include after msk.h and msk_sim.h
 * (to be included by msk.h).
 *
 * The gait problem (Cardona & Garcia Cena 2019, section III): the pelvis is
 * welded to the ground and the right leg swings so that its hip, knee and
 * ankle flexion follow a reference gait cycle.  lib/fit.c works on a private
 * copy of the model in which only the fitted coordinates (the "dofs") are
 * free: every other coordinate is locked (at the value given in qfix, or at
 * its default), and the muscles whose paths cross none of the dofs are left
 * out (not simulated, excitation 0 in the tables).
 *
 * Inverse dynamics (msk_fit_new): the reference angles (nf samples at the
 * phases 0 .. 100 % of a cycle of duration T, equally spaced) are smoothed
 * by a least-squares fit of a line plus H harmonics of the cycle (H = 8:
 * up to 6.5 Hz for T = 1.234 s; gait kinematics are low-pass filtered near
 * 6 Hz before inverse dynamics, since differentiating 1 %-sampled data
 * amplifies its noise: unsmoothed, the hip moment of the shipped reference
 * jumps by 100 N m from one frame to the next), which gives q, qd, qdd in
 * closed form (H = 0: cubic splines through the samples instead).  Body poses come from msk_kin_poses; for every body the
 * centre-of-mass acceleration a_b and the angular velocity and acceleration
 * w_b, dw_b are central differences of the poses along the spline
 * trajectory (h = 1 ms in time: truncation ~ h^2 q'''' / 12, far below the
 * noise of gait data), and the Jacobians dx_b/dq_j, dw_b/dqd_j central
 * differences in q (1e-6 rad).  The generalised force each dof needs is
 *   tau_j = sum_b [ m_b (a_b - g) . dx_b/dq_j
 *                   + (I_b dw_b + w_b x I_b w_b) . dw_b/dqd_j ]
 * (d'Alembert / Kane's form of the equations of motion of the open chain,
 * exact for the coupled knee since the Jacobians follow the couplers).
 *
 * Static optimisation (msk_so_solve): at every frame f
 *   minimise sum_i w_i a_i^2  subject to  sum_i A_fji a_i = b_fj  (each dof j),
 *   lo_i <= a_i <= hi_i,
 * with A_fji = r_ij(q_f) F_i(q_f, qd_f) (moment arm times the active force
 * of a fully activated rigid-tendon MTU at the frame's length and speed) and
 * b_fj = tau_fj - (passive muscle and ligament generalised forces).  All
 * frames form ONE sparse KKT system, block diagonal (unknowns ordered frame
 * by frame: activations, then multipliers)
 *   [ W   A' ] [ a ]   [ 0 ]
 *   [ A  -dI ] [ v ] = [ b ]
 * factorised by CHOLMOD (simplicial LDL', natural ordering, which is stable
 * for this quasi-definite matrix), d = 1e-12 max|A|^2 a tiny regularisation
 * removed by iterative refinement against the exact matrix.  Bounds: an
 * active-set loop (variables outside their bounds are fixed there, bound
 * variables whose multiplier has the wrong sign are released, re-solve) until
 * the KKT conditions hold. */
#ifndef MSK_FIT_H
#define MSK_FIT_H

/* ---- static optimisation core ---- */
typedef struct msk_so_info {
	int iter;          /* active-set iterations (solves) */
	int nbound;        /* variables at a bound at the end */
	double resid;      /* max over frames and rows of |A a - b| / max(1, |b|) */
	int converged;     /* 1: KKT conditions hold within bounds */
} msk_so_info;

/* nf frames, nd rows (dofs) and na variables per frame.  A: nf blocks of
 * nd x na, row-major, A[(f nd + j) na + i]; b[f nd + j]; w, lo, hi: [na]
 * (w > 0, lo <= hi; lo = -HUGE_VAL / hi = HUGE_VAL allowed: reserve
 * actuators).  x: [nf na] result.  Returns 0 (info->converged says whether
 * the KKT conditions hold; resid is large when the moments cannot be
 * balanced within the bounds), MSK_EINVAL, MSK_ENOMEM or MSK_ECONVERGE (the
 * factorisation failed). */
int msk_so_solve(int nf, int nd, int na, const double *A, const double *b,
                 const double *w, const double *lo, const double *hi,
                 double *x, msk_so_info *info, msk_err *err);

/* ---- the gait fit ---- */
typedef struct msk_fit msk_fit;

/* Called by msk_fit_run for each progress line (the library never prints). */
typedef void (*msk_fit_progress)(void *ctx, const char *line);

typedef struct msk_fit_opts {
	double cycle;       /* cycle duration T, s [MSK_GAIT_CYCLE, 1.234] */
	double step;        /* integration step of the fit, s [0.002] */
	const char *groups; /* parameter channels: comma list of G or G+/G- (muscle
	                       groups, or muscles): a channel's value v adds v to
	                       the excitation of group G+ when v > 0 and |v| to G-
	                       when v < 0 (NULL: the three sagittal antagonist pairs
	                       hip-flexion/hip-extension, knee-flexion/
	                       knee-extension, ankle-dorsiflexion/
	                       ankle-plantarflexion, side of the first dof) */
	int nodes;          /* nodes per channel over the cycle (1: constant) [8] */
	double bound;       /* |node value| <= bound [0.3] */
	double w[3];        /* weights of the dofs' mean squared errors [1 1 1] */
	double effort;      /* weight of the mean squared excitation, deg^2 [1] */
	int so;             /* 1: base excitation from static optimisation [1];
	                       0: zero (or msk_fit_set_base) */
	int maxeval;        /* total simulations (0: evaluate the start only) [800] */
	int global;         /* simulations of the global stage (GN_DIRECT_L over the
	                       bounds: its first points are the centre, i.e. the
	                       start point, and +- bound/3 along each axis) [100] */
	int starts;         /* local starts (LN_BOBYQA), each with all evaluations
	                       left: the best point so far, the start point, then
	                       the next best points of the global stage [2] */
	double maxtime;     /* wall-time limit, s (0: none) [0] */
	double ftol;        /* local stop: relative change of the cost [1e-7] */
	double xtol;        /* local stop: absolute change of the parameters [1e-4] */
	double stopval;     /* stop (converged) when the cost falls below it [0: off] */
	double accept;      /* the fit counts as converged when its best cost is at
	                       most this (deg^2), even if the evaluations or the
	                       time ran out [4, i.e. 2 deg RMS] */
	unsigned long seed; /* random seed of the global stage [1] */
	int harmonics;      /* smoothing of the reference for the inverse dynamics:
	                       a least-squares line plus this many harmonics of the
	                       cycle [8]; 0: no smoothing, FMM splines through the
	                       samples (for noise-free data) */
	msk_fit_progress progress;  /* NULL: silent */
	void *ctx;
	/* called after every simulation of msk_fit_run with the count so far
	 * and the budget (maxeval), for a progress line (NULL: none) */
	void (*tick)(void *ctx, int nevals, int maxeval);
} msk_fit_opts;

void msk_fit_opts_default(msk_fit_opts *o);

/* Set up a fit of model m (must outlive the fit): dofs[ndof] coordinate
 * names (ndof <= 3 weights; any number of dofs is allowed, weights beyond
 * the third are 1), nf >= 4 reference samples ref[f ndof + j] (rad) at the
 * phases 100 f / (nf - 1) %, qfix[m->ncoord] values for the locked
 * coordinates (NULL: model defaults; only non-dof independent coordinates
 * are used).  Computes the inverse dynamics, the static optimisation and the
 * base excitation (when o->so).  0 or MSK_E* (err says why). */
int msk_fit_new(const msk_model *m, int ndof, const char *const *dofs, int nf,
                const double *ref, const double *qfix, const msk_fit_opts *o,
                msk_fit **out, msk_err *err);
void msk_fit_free(msk_fit *F);

/* Sizes: frames, dofs, parameters. */
int msk_fit_nframes(const msk_fit *F);
int msk_fit_nparams(const msk_fit *F);
/* The initial state of the fit's simulations (full coordinate vectors of
 * the model: the smoothed reference at 0 %; locked coordinates at their
 * values) and the fit's muscles: *nuse muscle indices in *use. */
void msk_fit_initial(const msk_fit *F, const double **q0, const double **qd0, int *nuse, const int **use);
/* The fit's own copy of the model: the coordinates it does not fit locked
 * at their values (coord.locked, coord.def), the muscles it does not use
 * left out (placeholder). */
const msk_model *msk_fit_model(const msk_fit *F);
/* Frame times t_f = T f / (nf - 1), s. */
double msk_fit_time(const msk_fit *F, int f);

/* Inverse dynamics and static optimisation results (valid after
 * msk_fit_new): tau[f ndof + j] required generalised forces (N m), pas[...]
 * passive muscle + ligament generalised forces, act[f nmus + i] SO
 * activations (model muscle indices; 0 for muscles left out), info of the SO
 * solve.  Any pointer may be NULL. */
void msk_fit_so(const msk_fit *F, const double **tau, const double **pas,
                const double **act, msk_so_info *info);
/* Balance check of the SO at frame f: for each dof, the muscle generalised
 * force sum_i A_fji a_fi + passive, into got[ndof]; want[ndof] = tau. */
void msk_fit_so_balance(const msk_fit *F, int f, double *got, double *want);

/* Replace the base excitation by u[f nmus + i] (model muscle indices, values
 * in [0, 1], at the frame times).  0 or MSK_EINVAL. */
int msk_fit_set_base(msk_fit *F, const double *u);

/* Replace the curves the cost compares with (ref[f ndof + j], rad); the
 * inverse dynamics, static optimisation and initial state stay those of the
 * reference given to msk_fit_new.  0 or MSK_EINVAL (non-finite value). */
int msk_fit_set_target(msk_fit *F, const double *ref);

/* The excitation table for parameters x (NULL: zeros): u[f nmus + i] at the
 * frame times, clipped to [0, 1]; the fit's simulation interpolates it
 * linearly in time, as simulate(1) does. */
void msk_fit_excitation(const msk_fit *F, const double *x, double *u);

/* Simulate one cycle with parameters x (NULL: zeros), from the reference's
 * initial posture and speeds; sim[f ndof + j] (rad, may be NULL) the sampled
 * dofs, rmse[ndof] (deg, may be NULL); returns the cost (weighted mean
 * squared error in deg^2 + effort term), or a large penalty when the
 * simulation diverges (err, may be NULL, says why; *failed = 1). */
double msk_fit_eval(msk_fit *F, const double *x, double *sim, double *rmse,
                    int *failed, msk_err *err);

typedef struct msk_fit_result {
	double cost, cost0;     /* best cost, cost of the start point */
	double rmse[8];         /* deg, per dof (first 8) */
	int nevals;
	int converged;          /* 1: the local search that found the best point met
	                           ftol/xtol/stopval, or cost <= accept */
	int stop;               /* NLopt result code of the last stage */
	double seconds;
} msk_fit_result;

/* Optimise (global stage, then local refinements) from x[nparams] (the
 * start point, usually zeros: the base excitation).  x receives the best
 * parameters found (whatever the outcome).  Returns 0 when converged,
 * MSK_ECONVERGE when the evaluations or the time ran out above tolerance
 * (x still the best found; err says why), or another MSK_E*. */
int msk_fit_run(msk_fit *F, double *x, msk_fit_result *res, msk_err *err);

#endif
