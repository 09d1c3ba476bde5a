/* SPDX-License-Identifier: BSD-2-Clause */
/* sim.c -- forward dynamics of a model on ODE, driven by muscle excitations
 * (msk_sim.h): the public API and the step.
 *
 * The state is kept in the model's own coordinates q, qd; ODE holds it in
 * maximal coordinates and does the rigid-body dynamics (joint constraints,
 * stops, gravity, the passive rows of sim_passive.c).  One step:
 *   1. the forces of the current state: muscles and ligaments at their path
 *      points (sim_path.c) or, in fast mode, as joint torques (sim_fast.c);
 *   2. hinges re-aimed at their joint's screw axis at q_n (sim_kin.c), the
 *      passive and stop rows set, the gyroscopic torques (sim_gyro),
 *      dWorldStep(h);
 *   3. q_{n+1}, qd_{n+1} read back from the bodies (sim_kin.c);
 *   4. the bodies below a coupled hinge (the knee) projected onto the exact
 *      coupled pose of the new coordinate, so the knee does not drift;
 *   5. activations by an exponential step, then the paths, fibre lengths
 *      (sim_fibre.c) and forces at the geometry of q_{n+1}.
 * Every part that would leave a first-order error in h is made second order
 * (the leapfrog start below, the exponential activation step, BDF2 fibres in
 * fast mode, centred passive rows): the step-size convergence is measured by
 * test_sim, and the history of those measurements and of the cost per step
 * is in bench/README.md.
 */
#include "sim_impl.h"

#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int ode_refs = 0;

/* ODE's diagnostics.  ODE calls its error and debug handlers on a failed
 * internal check (a mass that is not positive definite, a zero-length
 * axis, a non-finite step) and calls abort() when the handler returns, so
 * a handler that only records the message cannot keep msk.h's promise
 * that the library never aborts.  Each public entry that runs ODE code
 * (msk_sim_new, msk_sim_start, msk_sim_step) runs it under a setjmp guard
 * and the handler longjmps back to it with the message, which becomes an
 * MSK_EDIVERGE error; the simulation is not valid after it (ODE's world may
 * be half-stepped) and may only be freed.  The states and options that
 * would lead there are refused before ODE sees them (check_start below);
 * the guard is for what slips through (a model the loader accepted, a
 * state that diverges into one).  A message (a warning: ODE goes on) is
 * kept as the text of the next error.  Thread-local, so simulations in
 * different threads do not share a guard. */
static _Thread_local jmp_buf *ode_guard;
static _Thread_local char ode_text[256];

static void ode_record(const char *kind, int num, const char *msg, va_list ap)
{
	int k = snprintf(ode_text, sizeof ode_text, "ODE %s %d: ", kind, num);
	if (k < 0 || (size_t)k >= sizeof ode_text) k = 0;
	vsnprintf(ode_text + k, sizeof ode_text - (size_t)k, msg, ap);
}
static void ode_fatal(int num, const char *msg, va_list ap)
{
	ode_record("error", num, msg, ap);
	if (ode_guard) longjmp(*ode_guard, 1);
	/* outside a guarded call there is nothing to return to: ODE aborts */
}
static void ode_debug(int num, const char *msg, va_list ap)
{
	ode_record("internal check", num, msg, ap);
	if (ode_guard) longjmp(*ode_guard, 1);
}
static void ode_message(int num, const char *msg, va_list ap) { ode_record("message", num, msg, ap); }

/* Runs call(s, arg, err) with the ODE guard set; an ODE error on the way
 * becomes MSK_EDIVERGE with ODE's message. */
static int ode_guarded(int (*call)(msk_sim *, const void *, msk_err *), msk_sim *s, const void *arg, msk_err *err)
{
	jmp_buf jb, *prev = ode_guard;
	int rc;
	if (setjmp(jb)) {
		ode_guard = prev;
		if (s) s->broken = 1;
		return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "%s (the physics engine refused the model or state)", ode_text);
	}
	ode_guard = &jb;
	rc = call(s, arg, err);
	ode_guard = prev;
	return rc;
}

/* forces, speeds and muscle states of the current state (ODE bodies projected) */
static int eval_forces(msk_sim *s, int init, msk_err *err)
{
	if (s->surr) return sim_eval_fast(s, init, err);
	return sim_eval_paths(s, init, err);
}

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

/* 1 when coordinate c is one of a free root's own coordinates (sjoint.fc):
 * integrated through the root body, read back by sim_root_coords */
int sim_coord_root(const msk_sim *s, int c)
{
	int j = s->m->coord[c].joint;
	return j >= 0 && s->j[j].kind == J_FREE && s->j[j].fc[0] >= 0;
}

/* msk_sim_new's part that builds the ODE world (under the ODE guard) */
static int sim_new_world(msk_sim *s, const void *arg, msk_err *err)
{
	const msk_sim_opts *o = arg;
	const msk_model *m = s->m;
	int rc, c, i, nc = m->ncoord;
	double z[3] = { 0, 0, 0 };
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
	s->fibre_geom = malloc(sizeof(double) * (size_t)(2 * m->nmus + 1));
	for (i = 0; s->fibre_geom && i < m->nmus; i++) {
		double thick = m->mus[i].lopt * sin(m->mus[i].alpha0);
		s->fibre_geom[2 * i] = msk_mtu_lm_min(&m->mus[i]);
		s->fibre_geom[2 * i + 1] = thick * thick;
	}
	if (!s->fibre_geom || !s->pas || !s->cp || !s->cq || !s->j || !s->cfree || !s->q || !s->qs || !s->P || !s->u || !s->ll || !s->mp || !s->lp)
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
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
	if ((rc = sim_build(s, err))) return rc;
	for (c = 0; c < nc; c++) s->cfree[c] = 0;
	for (i = 0; i < m->njoint; i++) {
		int k;
		if (s->j[i].kind == J_HINGE) s->cfree[s->j[i].c[0]] = 1;
		if (s->j[i].kind == J_BALL) for (k = 0; k < 3; k++) s->cfree[s->j[i].c[k]] = 1;
	}
	for (c = 0; c < nc; c++) if (!s->cfree[c] && !sim_coord_root(s, c)) s->qd[c] = 0;
	for (i = 0; i < m->njoint; i++) if (s->j[i].kind == J_FREE) s->froot = 1;
	sim_pas_setup(s);
	sim_pas_build(s);
	sim_cpath_setup(s);
	if (s->o.fast && (rc = sim_fast_setup(s, err))) return rc;
	/* coupled speeds follow their drivers */
	for (c = 0; c < nc; c++)
		if (m->coord[c].indep >= 0) {
			double d1;
			msk_fn_eval(&m->coord[c].couple, s->q[m->coord[c].indep], &d1, NULL);
			s->qd[c] = d1 * s->qd[m->coord[c].indep];
		}
	/* the real initial state */
	sim_set_bodies(s, 1, s->o.root_v0 ? s->o.root_v0 : z, s->o.root_v0 ? s->o.root_v0 + 3 : z);
	for (i = 0; i < m->nmus; i++) { s->u[i] = s->a[i] = msk_act_clip(&m->mus[i], 0); }
	if ((rc = eval_forces(s, 1, err))) return rc;
	sim_poses(s, s->q, NULL, s->P);
	if ((rc = sim_contact_setup(s, err))) return rc;
	return 0;
}


/* The options and the initial state, before ODE sees them: every number
 * finite, initial coordinates within MSK_SIM_Q_MAX, initial speeds within
 * the divergence limit speed_max (a state the first step would call
 * diverged, and in which ODE's own checks abort). */
static int check_start(const msk_model *m, const msk_sim_opts *o, double speed_max, msk_err *err)
{
	int c;
	if (!o) return 0;
	if (!isfinite(o->damping) || !isfinite(o->stop_k) || !isfinite(o->stop_d) || !(o->path_tol >= 0) || !isfinite(o->path_tol)
	    || !isfinite(speed_max) || !isfinite(o->energy_max))
		return msk_err_set(err, MSK_ERANGE, "", 0, 0, "simulation options: damping %g, stop stiffness %g, stop damping %g, path tolerance %g, speed limit %g, energy limit %g: each must be finite (the path tolerance >= 0)",
		                   o->damping, o->stop_k, o->stop_d, o->path_tol, speed_max, o->energy_max);
	for (c = 0; c < m->ncoord; c++) {
		const msk_coord *cc = &m->coord[c];
		int rot = cc->type == MSK_COORD_ROT;
		double u = rot ? MSK_DEG_PER_RAD : 1;
		const char *un = rot ? "deg" : "m";
		if ((o->q0 && !isfinite(o->q0[c] * u)) || (o->qd0 && !isfinite(o->qd0[c] * u))) { u = 1; un = rot ? "rad" : "m"; }  /* too large for degrees */
		if (o->q0 && !(fabs(o->q0[c]) <= MSK_SIM_Q_MAX))
			return msk_err_set(err, MSK_ERANGE, "", 0, 0, "coordinate %s: initial value %.10g %s is beyond the bound of +-%g %s",
			                   cc->name, o->q0[c] * u, un, MSK_SIM_Q_MAX * u, un);
		if (o->qd0 && !cc->locked && !(fabs(o->qd0[c]) <= speed_max))
			return msk_err_set(err, MSK_ERANGE, "", 0, 0, "coordinate %s: initial speed %.10g %s/s is beyond the simulation's speed limit of +-%g %s/s",
			                   cc->name, o->qd0[c] * u, un, speed_max * u, un);
	}
	return 0;
}

int msk_sim_new(const msk_model *m, const msk_sim_opts *o, msk_sim **out, msk_err *err)
{
	msk_sim *s;
	int rc;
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
	if ((rc = check_start(m, o, s->o.speed_max, err))) { free(s); return rc; }
	if (ode_refs++ == 0) {
		dInitODE2(0);
		dSetErrorHandler(ode_fatal);
		dSetDebugHandler(ode_debug);
		dSetMessageHandler(ode_message);
	}
	if ((rc = ode_guarded(sim_new_world, s, o, err))) {
		msk_sim_free(s);
		return rc;
	}
	*out = s;
	return 0;
}

/* msk_sim_free's part in ODE (under the guard: a world an ODE error left
 * half-stepped may fail ODE's checks again; it is then left, not freed) */
static int sim_free_world(msk_sim *s, const void *unused, msk_err *err)
{
	(void)unused; (void)err;
	int last = --ode_refs == 0;
	dWorldDestroy(s->w);
	if (last) dCloseODE();
	return 0;
}

void msk_sim_free(msk_sim *s)
{
	if (!s) return;
	sim_contact_free(s);
	if (s->w) ode_guarded(sim_free_world, s, NULL, NULL);
	free(s->b); free(s->j); free(s->cfree); free(s->q); free(s->qs); free(s->P);
	free(s->u); free(s->ll); free(s->mp); free(s->lp); free(s->pas); free(s->cp); free(s->cq);
	msk_surr_free(s->own_surr); free(s->xc); free(s->xr); free(s->Q); free(s->lmp); free(s->fibre_geom);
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

static int eval_start(msk_sim *s, const void *unused, msk_err *err)
{
	(void)unused;
	return eval_forces(s, 1, err);
}

static int sim_start(msk_sim *s, const void *u, msk_err *err)
{
	int i;
	s->nstep = 0;
	msk_sim_set_excitation(s, u);
	for (i = 0; i < s->m->nmus; i++) s->a[i] = msk_act_clip(&s->m->mus[i], s->u[i]);
	return eval_forces(s, 1, err);
}

int msk_sim_start(msk_sim *s, const double *u, msk_err *err)
{
	if (s->broken) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "the simulation failed earlier and is not valid");
	return ode_guarded(sim_start, s, u, err);
}

int msk_sim_start_state(msk_sim *s, const double *u, const double *a, const double *lm, msk_err *err)
{
	const msk_model *m = s->m;
	int i, rc;
	if (s->broken) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "the simulation failed earlier and is not valid");
	for (i = 0; i < m->nmus; i++) {
		if (a && isfinite(a[i]) && (a[i] < m->mus[i].amin - 1e-12 || a[i] > 1))
			return msk_err_set(err, MSK_ERANGE, "", 0, 0, "muscle %s: initial activation %.10g is outside [%g, 1]", m->mus[i].name, a[i], m->mus[i].amin);
		if (lm && isfinite(lm[i]) && !(lm[i] > 0 && lm[i] < 10 * m->mus[i].lopt))
			return msk_err_set(err, MSK_ERANGE, "", 0, 0, "muscle %s: initial fibre length %.10g m is outside (0, 10 lopt)", m->mus[i].name, lm[i]);
		if (a && !isnan(a[i]) && !isfinite(a[i])) return msk_err_set(err, MSK_ERANGE, "", 0, 0, "muscle %s: initial activation is not finite", m->mus[i].name);
	}
	s->nstep = 0;
	msk_sim_set_excitation(s, u);
	for (i = 0; i < m->nmus; i++) s->a[i] = a && isfinite(a[i]) ? a[i] : msk_act_clip(&m->mus[i], s->u[i]);
	s->lm_start = s->o.rigid_tendon ? NULL : lm;
	rc = ode_guarded(eval_start, s, NULL, err);
	s->lm_start = NULL;
	return rc;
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
			                   s->t, m->joint[m->coord[c].joint].name, m->coord[c].name, s->qd[c] * 180 / MSK_PI, s->o.speed_max * 180 / MSK_PI);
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

static int sim_step(msk_sim *s, const void *unused, msk_err *err);

/* What dWorldStep is about to integrate, checked so that ODE's own checks
 * (which abort, or leave ODE's step scheduler unusable when the guard
 * takes the error out of the middle of a step) never see it: every body's
 * velocities and applied forces finite, and the velocity change a step of
 * its applied forces and gravity gives below MSK_SIM_DV_MAX (a body
 * reaching 1e6 m/s in one step has left physics; ODE's constraint solve
 * would square such numbers into overflow). */
#define MSK_SIM_DV_MAX 1e6
static int check_before_step(const msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int b, i;
	for (b = 1; b < m->nbody; b++) {
		const sbody *B = &s->b[b];
		const dReal *v, *w, *f, *t;
		dMass dm;
		double dv = 0;
		if (B->kind != B_DYN) continue;
		v = dBodyGetLinearVel(B->id); w = dBodyGetAngularVel(B->id);
		f = dBodyGetForce(B->id); t = dBodyGetTorque(B->id);
		dm = B->dm;
		for (i = 0; i < 3; i++) {
			double a = f[i] / dm.mass + m->gravity[i];
			/* ODE applies gravity as the force m g */
			if (!isfinite(v[i]) || !isfinite(w[i]) || !isfinite(t[i]) || !isfinite(a) || !isfinite(f[i] + dm.mass * m->gravity[i]))
				return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: body %s (mass %g kg): non-finite speed or force before the step (gravity %g %g %g m/s^2)",
				                   s->t, m->body[b].name, dm.mass, m->gravity[0], m->gravity[1], m->gravity[2]);
			dv += (a * s->h) * (a * s->h);
		}
		if (!(sqrt(dv) <= MSK_SIM_DV_MAX))
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: body %s: the forces and gravity on it would change its speed by %.3g m/s in one step (limit %g)",
			                   s->t, m->body[b].name, sqrt(dv), MSK_SIM_DV_MAX);
	}
	return 0;
}

int msk_sim_step(msk_sim *s, msk_err *err)
{
	if (s->broken) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "the simulation failed earlier and is not valid");
	return ode_guarded(sim_step, s, NULL, err);
}

/* Euler's gyroscopic torque -w x (I w) of every body (ODE's own
 * gyroscopic mode is off, sim_build.c).  ODE's velocity is the leapfrog
 * half-step one, w_{n-1/2} (the start in sim_step); the term belongs at
 * w_n, which the last step's change gives to second order:
 * w_n = w_{n-1/2} + (w_{n-1/2} - w_{n-3/2}) / 2 (every torque and
 * constraint in it, not only the free rotation's).  Each body's w before
 * the step is kept in B->wp for the next. */
static void sim_gyro(msk_sim *s)
{
	const msk_model *m = s->m;
	int b, i, k;
	for (b = 1; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		const dReal *w, *R;
		double wl[3], wh[3], Iw[3], t[3], L[3];
		dMass dm;
		if (B->kind != B_DYN) continue;
		w = dBodyGetAngularVel(B->id);
		R = dBodyGetRotation(B->id);
		for (i = 0; i < 3; i++) {
			wh[i] = w[i];
			if (s->nstep > 0) wh[i] += 0.5 * (w[i] - B->wp[i]);
			B->wp[i] = w[i];
		}
		dm = B->dm;
		/* body frame */
		for (i = 0; i < 3; i++) wl[i] = R[i] * wh[0] + R[4 + i] * wh[1] + R[8 + i] * wh[2];
		for (i = 0; i < 3; i++) Iw[i] = dm.I[4 * i] * wl[0] + dm.I[4 * i + 1] * wl[1] + dm.I[4 * i + 2] * wl[2];
		msk_v3_cross(wl, Iw, t);
		for (i = 0; i < 3; i++) { L[i] = 0; for (k = 0; k < 3; k++) L[i] -= R[4 * i + k] * t[k]; }
		dBodyAddTorque(B->id, L[0], L[1], L[2]);
	}
}

static int sim_step(msk_sim *s, const void *unused, msk_err *err)
{
	const msk_model *m = s->m;
	int i, jj, c, rc;
	double *qd0 = s->qs + 2 * m->ncoord;
	double z[3] = { 0, 0, 0 };
	(void)unused;
	/* 1. forces of the current state (muscles and ligaments; other external
	 * forces join here) */
	for (jj = 0; jj < m->njoint; jj++) {
		s->j[jj].tau = 0;
		if (s->j[jj].kind == J_BALL) sim_ball_dual(s, jj, s->j[jj].dual);
	}
	if (s->surr) sim_fast_forces(s);
	else sim_path_forces(s);
	sim_contact_forces(s);
	/* 2. hinges on their screw axes, torque pairs of driven bodies */
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		if (J->kind != J_HINGE) continue;
		if (J->exact) {
			dVector3 ax;
			dJointGetHingeAxis(J->id, ax);
			J->u[0] = ax[0]; J->u[1] = ax[1]; J->u[2] = ax[2];
			J->s = 1;
		} else sim_hinge_aim(s, jj);
		if (J->tau != 0) {
			const msk_joint *jt = &m->joint[jj];
			double T = J->tau / J->s;
			int hc = s->b[jt->child].host, hp = s->b[jt->parent].host;
			if (hc) dBodyAddTorque(s->b[hc].id, T * J->u[0], T * J->u[1], T * J->u[2]);
			if (hp) dBodyAddTorque(s->b[hp].id, -T * J->u[0], -T * J->u[1], -T * J->u[2]);
		}
	}
	sim_pas_apply(s);
	sim_gyro(s);
	memcpy(qd0, s->qd, sizeof(double) * (size_t)m->ncoord);
	if ((rc = check_before_step(s, err))) return rc;
	sim_contact_mass(s);
	dWorldStep(s->w, s->h);
	sim_contact_after(s);
	s->t += s->h;
	/* 3-4. read back, project */
	sim_extract(s);
	for (jj = 0; jj < m->njoint; jj++)
		if (s->j[jj].kind == J_FREE && s->j[jj].fc[0] >= 0 && (rc = sim_root_coords(s, jj, err))) return rc;
	if ((rc = check(s, err))) return rc;
	for (c = 0; c < m->ncoord; c++) s->qdd[c] = (s->qd[c] - qd0[c]) / s->h;
	if (s->nstep == 0) {
		/* leapfrog start (the free root below): ODE's step (v += h a(x); x += h v)
		 * is the leapfrog scheme when its velocity is read as the half-step
		 * one; starting from v_0 instead of v_{-1/2} would leave a velocity
		 * offset h a_0 / 2 that persists (an O(h) error), so after the first
		 * step qd = (qd_0 + qd_1) / 2, q = q_1 - h (qd_1 - qd_0) / 2 */
		for (c = 0; c < m->ncoord; c++) {
			if (!s->cfree[c] && !sim_coord_root(s, c)) continue;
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
		if (s->froot) {
			/* the free root likewise: twist (v_0 + v_1) / 2, its centre of
			 * mass moved back by h (v_1 - v_0) / 2 and its orientation
			 * turned back by h (w_1 - w_0) / 2 (with contact, the fast mode's
			 * stance run: 0.95 deg at 4 ms vs 1 ms without it, 0.40 with it) */
			double wm[3], vm[3], dw[3], Rb[9], cg[3], R1[9];
			const double *w0 = s->o.root_v0 ? s->o.root_v0 : z, *v0 = s->o.root_v0 ? s->o.root_v0 + 3 : z;
			int b, k;
			sim_poses(s, s->q, NULL, s->P);
			for (b = 1; b < m->nbody; b++) {
				const dReal *lv, *av;
				msk_pose *X = &s->P[b];
				if (m->body[b].joint < 0 || s->j[m->body[b].joint].kind != J_FREE) continue;
				if (s->j[m->body[b].joint].fc[0] >= 0) continue;   /* its coordinates above */
				lv = dBodyGetLinearVel(s->b[b].id);
				av = dBodyGetAngularVel(s->b[b].id);
				for (k = 0; k < 3; k++) {
					wm[k] = 0.5 * (w0[k] + av[k]); vm[k] = 0.5 * (v0[k] + lv[k]);
					dw[k] = -0.5 * s->h * (av[k] - w0[k]);
				}
				msk_m3_vec(X->R, s->b[b].c, cg);
				for (k = 0; k < 3; k++) cg[k] += X->p[k] - 0.5 * s->h * (lv[k] - v0[k]);
				msk_rot_axis(dw, msk_v3_norm(dw), Rb);
				memcpy(R1, X->R, sizeof R1);
				msk_m3_mul(Rb, R1, X->R);
				msk_m3_vec(X->R, s->b[b].c, dw);
				for (k = 0; k < 3; k++) X->p[k] = cg[k] - dw[k];
			}
			sim_set_bodies(s, 1, wm, vm);
		} else sim_set_bodies(s, 1, z, z);
	}
	s->nstep++;
	sim_project_coupled(s);
	sim_poses(s, s->q, NULL, s->P);
	/* 5. muscle states */
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *mu = &m->mus[i];
		double a1;
		if (mu->placeholder) continue;
		a1 = msk_act_step(mu, s->u[i], s->a[i], s->h);
		if (isnan(a1)) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "muscle %s: activation time constants must be positive", mu->name);
		s->a[i] = a1;
	}
	return eval_forces(s, 0, err);
}

double msk_sim_time(const msk_sim *s) { return s->t; }
double msk_sim_input_time(const msk_sim *s) { return s->t + 0.5 * s->h; }

void msk_sim_input_at(double t, double ta, const double *ua, double span, const double *ub,
                      int n, const int *idx, double *u)
{
	double w = span > 0 ? (t - ta) / span : 1;
	int k;
	if (w < 0) w = 0;
	if (w > 1) w = 1;
	for (k = 0; k < n; k++) {
		int i = idx ? idx[k] : k;
		u[i] = (1 - w) * ua[i] + w * ub[i];
	}
}
double msk_sim_step_size(const msk_sim *s) { return s->h; }
const double *msk_sim_q(const msk_sim *s) { return s->q; }
const double *msk_sim_qd(const msk_sim *s) { return s->qd; }
const double *msk_sim_qdd(const msk_sim *s) { return s->qdd; }
int msk_sim_coord_free(const msk_sim *s, int c) { return c >= 0 && c < s->m->ncoord && (s->cfree[c] || sim_coord_root(s, c)); }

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
		sim_from_ode_R(Rd, R);
		dm = B->dm;
		msk_m3_tvec(R, w, wl);
		Iw[0] = dm.I[0] * wl[0] + dm.I[1] * wl[1] + dm.I[2] * wl[2];
		Iw[1] = dm.I[4] * wl[0] + dm.I[5] * wl[1] + dm.I[6] * wl[2];
		Iw[2] = dm.I[8] * wl[0] + dm.I[9] * wl[1] + dm.I[10] * wl[2];
		K += 0.5 * dm.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * msk_v3_dot(wl, Iw);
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
	return b > 0 && j >= 0 && s->j[j].kind == J_FREE ? (s->j[j].fc[0] >= 0 ? 2 : 1) : 0;
}

void msk_sim_body_vel(const msk_sim *s, int b, const double x[3], double v[3], double w[3])
{
	const sbody *B = &s->b[b];
	int i;
	if (B->host == 0) { for (i = 0; i < 3; i++) v[i] = w[i] = 0; return; }
	{
		dVector3 r;
		const dReal *wa = dBodyGetAngularVel(s->b[B->host].id);
		dBodyGetPointVel(s->b[B->host].id, x[0], x[1], x[2], r);
		for (i = 0; i < 3; i++) { v[i] = r[i]; w[i] = wa[i]; }
	}
}

int msk_sim_add_root_wrench(msk_sim *s, const double f[3], const double x[3], const double t[3], msk_err *err)
{
	const msk_model *m = s->m;
	int b;
	for (b = 1; b < m->nbody; b++)
		if (msk_sim_body_free(s, b)) {
			dBodyID id = s->b[s->b[b].host].id;
			dBodyAddForceAtPos(id, f[0], f[1], f[2], x[0], x[1], x[2]);
			dBodyAddTorque(id, t[0], t[1], t[2]);
			return 0;
		}
	return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no free root body (free_pelvis off)");
}
