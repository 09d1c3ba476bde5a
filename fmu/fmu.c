/* SPDX-License-Identifier: BSD-2-Clause */
/* fmu.c -- the model as an FMI 2.0 co-simulation FMU (make fmu; man/msk-fmu.7).
 *
 * An edge module compiled only into build/fmu/msk.fmu's
 * binaries/linux64/msk.so, over msk_sim (lib/sim*.c).  The model is
 * resources/model.msk; the variables are fmu_vars()'s (the same table
 * wrote modelDescription.xml).  fmi2DoStep takes the excitation inputs
 * (each muscle: the largest of its own input and its groups' inputs) and the
 * external joint torques (msk_sim_set_torque, as simulate's <coord>.torque
 * columns), holds them over the communication step, and makes
 * communication step / step calls of msk_sim_step, as simulate does with
 * its input over each step.  Locked coordinates (<coord>.locked) are held
 * at their start value (simulate -K); contact puts the model's contact
 * spheres against a floor plane (simulate -G with a floor row).
 * The simulation is built from the parameters when first needed in
 * initialisation mode and at fmi2ExitInitializationMode.  Nothing is
 * written to stdout or stderr: messages go to the host's logger; every error
 * is a fmi2Error status (a failed step leaves the instance in the error
 * state: only fmi2Reset, fmi2SetFMUstate and fmi2FreeInstance then). */
#include "fmu_vars.h"
#include "msk_sim.h"
#include "msk_contact.h"

#include "fmi2Functions.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { S_INST, S_INIT, S_STEP, S_TERM, S_ERROR };

typedef struct inst {
	char *name;
	fmi2CallbackFunctions cb;
	int logging;
	int state;
	msk_model *m;
	double *f0;                     /* the model's own F0 per muscle */
	int *lock0;                     /* the model's own coord.locked */
	double *def0;                   /* and coord.def */
	fmu_var *v;
	int nv;
	int *rmap, nr;                  /* Real vr -> variable index */
	int *bmap, nb;                  /* Boolean vr -> variable index */
	/* parameters */
	double step, *q0, *f0s;
	int fast, free_pelvis, passive, contact;
	int *lock;                      /* per coordinate: held at q0 */
	double floor[3];                /* height (m), rz, rx (rad) */
	/* inputs */
	double *exc, *gexc, *u, *tau;
	msk_scene *scene;               /* contact: the floor (owned; outlives s) */
	msk_sim *s;
	int dirty;                      /* parameters changed since the simulation was built */
	double t0;
} inst;

static void logmsg(inst *c, fmi2Status st, const char *fmt, ...)
{
	char buf[1200];
	va_list ap;
	if (!c || !c->cb.logger) return;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	{
		/* the message as the format itself, '%' doubled: right both for
		 * hosts that format it and for those that show it as it is */
		char esc[2 * sizeof buf];
		size_t i, k = 0;
		for (i = 0; buf[i] && k + 2 < sizeof esc; i++) {
			if (buf[i] == '%') esc[k++] = '%';
			esc[k++] = buf[i];
		}
		esc[k] = 0;
		c->cb.logger(c->cb.componentEnvironment, c->name ? c->name : "msk", st,
		             st == fmi2Error ? "logStatusError" : "logStatusWarning", esc);
	}
}

static fmi2Status fail(inst *c, const char *fn, const char *fmt, ...)
{
	char buf[1000];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	logmsg(c, fmi2Error, "%s: %s", fn, buf);
	return fmi2Error;
}

static fmi2Status errmsg(inst *c, const char *fn, const msk_err *e)
{
	char buf[700];
	msk_err_format(e, buf, sizeof buf);
	return fail(c, fn, "%s", buf);
}

/* ---- instance life ---- */

static void defaults(inst *c)
{
	int i;
	c->step = FMU_STEP_DEFAULT;
	c->fast = 0; c->free_pelvis = 0; c->passive = 1; c->contact = 0;
	c->floor[0] = c->floor[1] = c->floor[2] = 0;
	for (i = 0; i < c->m->ncoord; i++) { c->tau[i] = 0; c->lock[i] = c->lock0[i]; }
	for (i = 0; i < c->nv; i++) {
		const fmu_var *x = &c->v[i];
		if (x->kind == FV_Q0) c->q0[x->idx] = x->start;
		if (x->kind == FV_F0S) c->f0s[x->idx] = 1;
		if (x->kind == FV_EXC) c->exc[x->idx] = 0;
		if (x->kind == FV_GEXC) c->gexc[x->idx] = 0;
	}
	c->dirty = 1;
	c->t0 = 0;
}

static char *resource_dir(const char *uri, char *buf, size_t n)
{
	const char *p = uri;
	size_t L;
	if (!uri) return NULL;
	if (!strncmp(p, "file://", 7)) {
		p += 7;
		if (!strncmp(p, "localhost/", 10)) p += 9;
	} else if (!strncmp(p, "file:", 5)) p += 5;
	L = strlen(p);
	if (L + 1 > n) return NULL;
	/* %xx escapes (spaces in paths) */
	{
		size_t i, k = 0;
		for (i = 0; i < L; i++) {
			unsigned hv;
			if (p[i] == '%' && i + 2 < L && sscanf(p + i + 1, "%2x", &hv) == 1) { buf[k++] = (char)hv; i += 2; }
			else buf[k++] = p[i];
		}
		buf[k] = 0;
	}
	return buf;
}

static void inst_free(inst *c)
{
	if (!c) return;
	msk_sim_free(c->s);
	msk_scene_free(c->scene);
	msk_model_free(c->m);
	free(c->v); free(c->rmap); free(c->bmap); free(c->q0); free(c->f0s); free(c->f0);
	free(c->lock0); free(c->def0); free(c->lock); free(c->tau);
	free(c->exc); free(c->gexc); free(c->u); free(c->name);
	free(c);
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging)
{
	inst *c;
	char dir[4096], path[4200], g[39];
	msk_err e;
	int i;
	(void)visible;
	if (!cb || !cb->logger) return NULL;
	if (!(c = calloc(1, sizeof *c))) return NULL;
	c->cb = *cb;
	c->logging = logging;
	c->name = strdup(name ? name : "msk");
	if (type != fmi2CoSimulation) { fail(c, "fmi2Instantiate", "only co-simulation is supported"); inst_free(c); return NULL; }
	if (!resource_dir(res, dir, sizeof dir)) { fail(c, "fmi2Instantiate", "bad resource location '%s'", res ? res : "(null)"); inst_free(c); return NULL; }
	snprintf(path, sizeof path, "%s%smodel.msk", dir, dir[0] && dir[strlen(dir) - 1] == '/' ? "" : "/");
	if (fmu_guid(path, g)) { fail(c, "fmi2Instantiate", "%s: cannot read the model", path); inst_free(c); return NULL; }
	if (guid && strcmp(guid, g)) { fail(c, "fmi2Instantiate", "GUID %s does not match the model's %s", guid, g); inst_free(c); return NULL; }
	if (msk_model_load(path, &c->m, &e)) { errmsg(c, "fmi2Instantiate", &e); inst_free(c); return NULL; }
	if (!(c->v = fmu_vars(c->m, &c->nv))) goto nomem;
	for (i = 0; i < c->nv; i++) {
		if (c->v[i].type == FV_REAL) c->nr++;
		else c->nb++;
	}
	c->rmap = malloc(sizeof(int) * (size_t)(c->nr + 1));
	c->bmap = malloc(sizeof(int) * (size_t)(c->nb + 1));
	c->q0 = calloc((size_t)c->m->ncoord + 1, sizeof(double));
	c->f0s = calloc((size_t)c->m->nmus + 1, sizeof(double));
	c->f0 = calloc((size_t)c->m->nmus + 1, sizeof(double));
	c->exc = calloc((size_t)c->m->nmus + 1, sizeof(double));
	c->u = calloc((size_t)c->m->nmus + 1, sizeof(double));
	c->gexc = calloc((size_t)c->m->ngroup + 1, sizeof(double));
	c->tau = calloc((size_t)c->m->ncoord + 1, sizeof(double));
	c->def0 = calloc((size_t)c->m->ncoord + 1, sizeof(double));
	c->lock0 = calloc((size_t)c->m->ncoord + 1, sizeof(int));
	c->lock = calloc((size_t)c->m->ncoord + 1, sizeof(int));
	if (!c->rmap || !c->bmap || !c->q0 || !c->f0s || !c->f0 || !c->exc || !c->u || !c->gexc ||
	    !c->tau || !c->def0 || !c->lock0 || !c->lock) goto nomem;
	for (i = 0; i < c->nv; i++) {
		if (c->v[i].type == FV_REAL) c->rmap[c->v[i].vr] = i;
		else c->bmap[c->v[i].vr] = i;
	}
	for (i = 0; i < c->m->nmus; i++) c->f0[i] = c->m->mus[i].f0;
	for (i = 0; i < c->m->ncoord; i++) { c->lock0[i] = c->m->coord[i].locked; c->def0[i] = c->m->coord[i].def; }
	defaults(c);
	c->state = S_INST;
	return c;
nomem:
	fail(c, "fmi2Instantiate", "out of memory");
	inst_free(c);
	return NULL;
}

void fmi2FreeInstance(fmi2Component comp) { inst_free(comp); }

/* the numbers of Real and Boolean variables (fmu3.c numbers FMI 3.0's
 * value references from them); not exported */
int fmu_counts(fmi2Component comp, int *nr, int *nb)
{
	const inst *c = comp;
	if (!c) return -1;
	*nr = c->nr; *nb = c->nb;
	return 0;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n, const fmi2String cat[])
{
	inst *c = comp;
	(void)n; (void)cat;
	if (!c) return fmi2Error;
	c->logging = on;
	return fmi2OK;
}

/* the muscles' excitations: the largest of each muscle's own input and its
 * groups' inputs */
static void excitations(inst *c)
{
	const msk_model *m = c->m;
	int i, k;
	for (i = 0; i < m->nmus; i++) c->u[i] = c->exc[i];
	for (k = 0; k < m->ngroup; k++)
		for (i = 0; i < m->group[k].n; i++) {
			int mu = m->group[k].mus[i];
			if (mu >= 0 && mu < m->nmus && c->gexc[k] > c->u[mu]) c->u[mu] = c->gexc[k];
		}
}

/* (re)build the simulation from the parameters and start it with the inputs */
static fmi2Status build(inst *c, const char *fn)
{
	msk_sim_opts o;
	msk_err e;
	int i, rc;
	excitations(c);
	if (c->s && !c->dirty) {
		if ((rc = msk_sim_start(c->s, c->u, &e))) return errmsg(c, fn, &e);
		return fmi2OK;
	}
	msk_sim_free(c->s);
	c->s = NULL;
	msk_scene_free(c->scene);
	c->scene = NULL;
	for (i = 0; i < c->m->nmus; i++) c->m->mus[i].f0 = c->f0[i] * c->f0s[i];
	/* locked coordinates are held at their start value (simulate -K) */
	for (i = 0; i < c->m->ncoord; i++) {
		c->m->coord[i].locked = c->lock[i];
		c->m->coord[i].def = c->lock[i] ? c->q0[i] : c->def0[i];
	}
	if (c->contact) {
		double p0[3] = { 0, 0, 0 };
		p0[1] = c->floor[0];
		if (!(c->scene = msk_scene_new())) return fail(c, fn, "out of memory");
		msk_scene_set_floor(c->scene, p0, c->floor[1], c->floor[2]);
	}
	msk_sim_opts_default(&o);
	o.step = c->step;
	o.fast = c->fast;
	o.free_pelvis = c->free_pelvis;
	o.no_passive = !c->passive;
	o.q0 = c->q0;
	o.scene = c->scene;
	if ((rc = msk_sim_new(c->m, &o, &c->s, &e)) || (rc = msk_sim_start(c->s, c->u, &e))) {
		msk_sim_free(c->s);
		c->s = NULL;
		return errmsg(c, fn, &e);
	}
	c->dirty = 0;
	return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop)
{
	inst *c = comp;
	(void)tolDef; (void)tol; (void)stopDef; (void)stop;
	if (!c) return fmi2Error;
	if (c->state != S_INST) return fail(c, "fmi2SetupExperiment", "only after fmi2Instantiate");
	if (!isfinite(start)) return fail(c, "fmi2SetupExperiment", "start time %g", start);
	c->t0 = start;
	return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
	inst *c = comp;
	if (!c) return fmi2Error;
	if (c->state != S_INST) return fail(c, "fmi2EnterInitializationMode", "only after fmi2Instantiate or fmi2SetupExperiment");
	c->state = S_INIT;
	return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
	inst *c = comp;
	fmi2Status st;
	if (!c) return fmi2Error;
	if (c->state != S_INIT) return fail(c, "fmi2ExitInitializationMode", "not in initialisation mode");
	if ((st = build(c, "fmi2ExitInitializationMode")) != fmi2OK) return st;
	c->state = S_STEP;
	return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
	inst *c = comp;
	if (!c) return fmi2Error;
	c->state = S_TERM;
	return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp)
{
	inst *c = comp;
	int i;
	if (!c) return fmi2Error;
	msk_sim_free(c->s);
	c->s = NULL;
	msk_scene_free(c->scene);
	c->scene = NULL;
	for (i = 0; i < c->m->nmus; i++) c->m->mus[i].f0 = c->f0[i];
	for (i = 0; i < c->m->ncoord; i++) { c->m->coord[i].locked = c->lock0[i]; c->m->coord[i].def = c->def0[i]; }
	defaults(c);
	c->state = S_INST;
	return fmi2OK;
}

/* ---- values ---- */

static double sim_time(const inst *c) { return c->t0 + (c->s ? msk_sim_time(c->s) : 0); }

static double get_real(inst *c, const fmu_var *x)
{
	msk_sim_mus mu;
	double f = 0, F[3], P[3], T;
	int k;
	switch (x->kind) {
	case FV_STEP: return c->step;
	case FV_Q0: return c->q0[x->idx];
	case FV_F0S: return c->f0s[x->idx];
	case FV_EXC: return c->exc[x->idx];
	case FV_GEXC: return c->gexc[x->idx];
	case FV_Q: return msk_sim_q(c->s)[x->idx];
	case FV_QD: return msk_sim_qd(c->s)[x->idx];
	case FV_ACT: msk_sim_muscle(c->s, x->idx, &mu); return mu.a;
	case FV_LM: msk_sim_muscle(c->s, x->idx, &mu); return mu.lm;
	case FV_FT: msk_sim_muscle(c->s, x->idx, &mu); return mu.ft;
	case FV_LIGF: msk_sim_ligament(c->s, x->idx, NULL, NULL, &f); return f;
	case FV_TAU: return c->tau[x->idx];
	case FV_FLOOR: return c->floor[x->idx];
	case FV_GRF:
		/* simulate's r_ground_* columns: force, centre of pressure, the
		 * free moment along the floor normal as a vector */
		if (!msk_sim_grf(c->s, x->idx < 9 ? 'r' : 'l', F, P, &T)) return 0;
		k = x->idx % 9;
		return k < 3 ? F[k] : k < 6 ? P[k - 3] : T * msk_sim_floor_normal(c->s)[k - 6];
	}
	return 0;
}

static int is_output(int kind) { return fmu_causality(kind) == FC_OUTPUT; }

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real val[])
{
	inst *c = comp;
	size_t i;
	if (!c) return fmi2Error;
	if (n && (!vr || !val)) return fail(c, "fmi2GetReal", "null arguments");
	if (c->state == S_ERROR) return fail(c, "fmi2GetReal", "the instance is in the error state (reset it)");
	for (i = 0; i < n; i++) {
		const fmu_var *x;
		if (vr[i] >= (fmi2ValueReference)c->nr) return fail(c, "fmi2GetReal", "unknown value reference %u", (unsigned)vr[i]);
		x = &c->v[c->rmap[vr[i]]];
		if (is_output(x->kind) && (!c->s || c->dirty)) {
			fmi2Status st;
			if (c->state == S_INST) return fail(c, "fmi2GetReal", "%s: outputs only from initialisation mode on", x->name);
			if ((st = build(c, "fmi2GetReal")) != fmi2OK) return st;
		}
		val[i] = get_real(c, x);
	}
	return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real val[])
{
	inst *c = comp;
	size_t i;
	if (!c) return fmi2Error;
	if (n && (!vr || !val)) return fail(c, "fmi2SetReal", "null arguments");
	if (c->state == S_ERROR) return fail(c, "fmi2SetReal", "the instance is in the error state (reset it)");
	/* check everything first: a rejected call changes nothing */
	for (i = 0; i < n; i++) {
		const fmu_var *x;
		double v = val[i];
		if (vr[i] >= (fmi2ValueReference)c->nr) return fail(c, "fmi2SetReal", "unknown value reference %u", (unsigned)vr[i]);
		x = &c->v[c->rmap[vr[i]]];
		if (is_output(x->kind)) return fail(c, "fmi2SetReal", "%s is an output", x->name);
		if (!isfinite(v)) return fail(c, "fmi2SetReal", "%s: not a number (%g)", x->name, v);
		if ((x->kind == FV_EXC || x->kind == FV_GEXC) && (v < 0 || v > 1))
			return fail(c, "fmi2SetReal", "%s = %.10g: an excitation is in [0, 1]", x->name, v);
		if (fmu_causality(x->kind) == FC_PARAM) {
			if (c->state != S_INST && c->state != S_INIT) return fail(c, "fmi2SetReal", "%s: a parameter is set before fmi2ExitInitializationMode", x->name);
			if (x->kind == FV_STEP && !(v > 0 && v <= 0.1)) return fail(c, "fmi2SetReal", "step = %g s: must be in (0, 0.1]", v);
			if (x->kind == FV_F0S && !(v >= 1e-9))
				return fail(c, "fmi2SetReal", "%s = %g: must be >= 1e-9 (a fibre without force has no equilibrium; 1e-6 switches a muscle off)", x->name, v);
			if (x->kind == FV_FLOOR && x->idx == 0 && fabs(v) > MSK_SIM_Q_MAX) return fail(c, "fmi2SetReal", "%s = %g m: beyond +-%g m", x->name, v, MSK_SIM_Q_MAX);
			if (x->kind == FV_FLOOR && x->idx > 0 && !(fabs(v) <= 1.5)) return fail(c, "fmi2SetReal", "%s = %g rad: a floor slope is within +-1.5 rad", x->name, v);
		}
	}
	for (i = 0; i < n; i++) {
		const fmu_var *x = &c->v[c->rmap[vr[i]]];
		switch (x->kind) {
		case FV_STEP: c->step = val[i]; c->dirty = 1; break;
		case FV_Q0: c->q0[x->idx] = val[i]; c->dirty = 1; break;
		case FV_F0S: c->f0s[x->idx] = val[i]; c->dirty = 1; break;
		case FV_EXC: c->exc[x->idx] = val[i]; break;
		case FV_GEXC: c->gexc[x->idx] = val[i]; break;
		case FV_TAU: c->tau[x->idx] = val[i]; break;
		case FV_FLOOR: c->floor[x->idx] = val[i]; c->dirty = 1; break;
		}
	}
	return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean val[])
{
	inst *c = comp;
	size_t i;
	if (!c) return fmi2Error;
	if (n && (!vr || !val)) return fail(c, "fmi2GetBoolean", "null arguments");
	for (i = 0; i < n; i++) {
		const fmu_var *x;
		if (vr[i] >= (fmi2ValueReference)c->nb) return fail(c, "fmi2GetBoolean", "unknown value reference %u", (unsigned)vr[i]);
		x = &c->v[c->bmap[vr[i]]];
		val[i] = x->kind == FV_FAST ? c->fast : x->kind == FV_FREE ? c->free_pelvis : x->kind == FV_PASSIVE ? c->passive :
		         x->kind == FV_LOCK ? c->lock[x->idx] : c->contact;
	}
	return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean val[])
{
	inst *c = comp;
	size_t i;
	if (!c) return fmi2Error;
	if (n && (!vr || !val)) return fail(c, "fmi2SetBoolean", "null arguments");
	for (i = 0; i < n; i++) {
		if (vr[i] >= (fmi2ValueReference)c->nb) return fail(c, "fmi2SetBoolean", "unknown value reference %u", (unsigned)vr[i]);
		if (c->state != S_INST && c->state != S_INIT)
			return fail(c, "fmi2SetBoolean", "%s: a parameter is set before fmi2ExitInitializationMode", c->v[c->bmap[vr[i]]].name);
	}
	for (i = 0; i < n; i++) {
		const fmu_var *x = &c->v[c->bmap[vr[i]]];
		int b = val[i] != fmi2False;
		if (x->kind == FV_FAST) c->fast = b;
		else if (x->kind == FV_FREE) c->free_pelvis = b;
		else if (x->kind == FV_PASSIVE) c->passive = b;
		else if (x->kind == FV_LOCK) c->lock[x->idx] = b;
		else c->contact = b;
		c->dirty = 1;
	}
	return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer val[])
{
	(void)val;
	if (!comp) return fmi2Error;
	if (n) return fail(comp, "fmi2GetInteger", "unknown value reference %u (the FMU has no Integer variables)", vr ? (unsigned)vr[0] : 0u);
	return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer val[])
{
	(void)val;
	if (!comp) return fmi2Error;
	if (n) return fail(comp, "fmi2SetInteger", "unknown value reference %u (the FMU has no Integer variables)", vr ? (unsigned)vr[0] : 0u);
	return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String val[])
{
	(void)val;
	if (!comp) return fmi2Error;
	if (n) return fail(comp, "fmi2GetString", "unknown value reference %u (the FMU has no String variables)", vr ? (unsigned)vr[0] : 0u);
	return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String val[])
{
	(void)val;
	if (!comp) return fmi2Error;
	if (n) return fail(comp, "fmi2SetString", "unknown value reference %u (the FMU has no String variables)", vr ? (unsigned)vr[0] : 0u);
	return fmi2OK;
}

/* ---- stepping ---- */

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real tc, fmi2Real hc, fmi2Boolean noSetPrior)
{
	inst *c = comp;
	double r, h;
	long n, k;
	msk_err e;
	(void)noSetPrior;
	if (!c) return fmi2Error;
	if (c->state != S_STEP) return fail(c, "fmi2DoStep", c->state == S_ERROR ? "the instance is in the error state (reset it)" : "not in step mode (call fmi2ExitInitializationMode)");
	h = msk_sim_step_size(c->s);
	if (!isfinite(hc) || !(hc > 0)) return fail(c, "fmi2DoStep", "communication step %g s: must be > 0", hc);
	r = hc / h;
	n = (long)floor(r + 0.5);
	if (n < 1 || fabs(r - (double)n) > 1e-6)
		return fail(c, "fmi2DoStep", "communication step %.10g s is not a multiple of the step %.10g s", hc, h);
	if (!isfinite(tc) || fabs(tc - sim_time(c)) > 1e-6 * h + 1e-12 * fabs(tc))
		return fail(c, "fmi2DoStep", "communication point %.10g s is not the FMU's time %.10g s", tc, sim_time(c));
	excitations(c);
	msk_sim_set_excitation(c->s, c->u);
	/* the torques are set before every step, as simulate sets its torque
	 * columns (actuator bounds, if any, at each step's speed) */
	if (msk_sim_set_torque(c->s, c->tau, &e)) return errmsg(c, "fmi2DoStep", &e);
	for (k = 0; k < n; k++)
		if ((k && msk_sim_set_torque(c->s, c->tau, &e)) || msk_sim_step(c->s, &e)) {
			c->state = S_ERROR;
			return errmsg(c, "fmi2DoStep", &e);
		}
	return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component comp) { return comp ? fail(comp, "fmi2CancelStep", "steps are synchronous") : fmi2Error; }

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *v)
{
	(void)s;
	if (!comp || !v) return fmi2Error;
	*v = fmi2OK;
	return fmi2OK;
}
fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *v)
{
	inst *c = comp;
	if (!c || !v) return fmi2Error;
	if (s == fmi2LastSuccessfulTime) { *v = sim_time(c); return fmi2OK; }
	return fail(c, "fmi2GetRealStatus", "status kind %d not provided", (int)s);
}
fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *v)
{
	(void)v;
	return comp ? fail(comp, "fmi2GetIntegerStatus", "status kind %d not provided", (int)s) : fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *v)
{
	if (!comp || !v) return fmi2Error;
	if (s == fmi2Terminated) { *v = fmi2False; return fmi2OK; }
	return fail(comp, "fmi2GetBooleanStatus", "status kind %d not provided", (int)s);
}
fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *v)
{
	(void)v;
	return comp ? fail(comp, "fmi2GetStringStatus", "status kind %d not provided", (int)s) : fmi2Error;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[])
{
	(void)vr; (void)n; (void)o; (void)v;
	return comp ? fail(comp, "fmi2SetRealInputDerivatives", "inputs are held over the step (canInterpolateInputs=false)") : fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[])
{
	(void)vr; (void)n; (void)o; (void)v;
	return comp ? fail(comp, "fmi2GetRealOutputDerivatives", "not provided") : fmi2Error;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference a[], size_t na, const fmi2ValueReference b[], size_t nb, const fmi2Real dv[], fmi2Real df[])
{
	(void)a; (void)na; (void)b; (void)nb; (void)dv; (void)df;
	return comp ? fail(comp, "fmi2GetDirectionalDerivative", "not provided") : fmi2Error;
}

/* ---- FMU state: the simulation's bytes (msk_sim_state_save) and the
 * FMU's own: inputs, time offset, mode ---- */

#define FST_MAGIC 0x6d736b46u   /* "mskF" */

typedef struct fstate {
	unsigned magic;
	int state;
	double t0;
	int nmus, ngroup, ncoord;
	size_t nsim;
	/* then exc[nmus], gexc[ngroup], tau[ncoord], the simulation's bytes */
} fstate;

static size_t fstate_size(const inst *c, size_t nsim)
{
	return sizeof(fstate) + sizeof(double) * (size_t)(c->m->nmus + c->m->ngroup + c->m->ncoord) + nsim;
}

static fmi2Status state_write(inst *c, const char *fn, unsigned char *p, size_t nsim)
{
	fstate h;
	msk_err e;
	memset(&h, 0, sizeof h);
	h.magic = FST_MAGIC; h.state = c->state; h.t0 = c->t0;
	h.nmus = c->m->nmus; h.ngroup = c->m->ngroup; h.ncoord = c->m->ncoord; h.nsim = nsim;
	memcpy(p, &h, sizeof h);
	p += sizeof h;
	memcpy(p, c->exc, sizeof(double) * (size_t)c->m->nmus);
	p += sizeof(double) * (size_t)c->m->nmus;
	memcpy(p, c->gexc, sizeof(double) * (size_t)c->m->ngroup);
	p += sizeof(double) * (size_t)c->m->ngroup;
	memcpy(p, c->tau, sizeof(double) * (size_t)c->m->ncoord);
	p += sizeof(double) * (size_t)c->m->ncoord;
	if (msk_sim_state_save(c->s, p, nsim, &e)) return errmsg(c, fn, &e);
	return fmi2OK;
}

static fmi2Status state_read(inst *c, const char *fn, const unsigned char *p, size_t n)
{
	fstate h;
	msk_err e;
	const unsigned char *ex, *gx, *tx;
	if (n < sizeof h) return fail(c, fn, "state of %zu bytes: truncated", n);
	memcpy(&h, p, sizeof h);
	if (h.magic != FST_MAGIC) return fail(c, fn, "not an msk FMU state");
	if (h.nmus != c->m->nmus || h.ngroup != c->m->ngroup || h.ncoord != c->m->ncoord || n != fstate_size(c, h.nsim))
		return fail(c, fn, "state of another model (%d muscles, %zu bytes)", h.nmus, n);
	if (h.state != S_STEP && h.state != S_TERM) return fail(c, fn, "state saved in mode %d", h.state);
	if (!c->s || c->dirty) return fail(c, fn, "the instance has no simulation (set its parameters and initialise it first)");
	ex = p + sizeof h;
	gx = ex + sizeof(double) * (size_t)h.nmus;
	tx = gx + sizeof(double) * (size_t)h.ngroup;
	if (msk_sim_state_restore(c->s, tx + sizeof(double) * (size_t)h.ncoord, h.nsim, &e)) return errmsg(c, fn, &e);
	memcpy(c->exc, ex, sizeof(double) * (size_t)h.nmus);
	memcpy(c->gexc, gx, sizeof(double) * (size_t)h.ngroup);
	memcpy(c->tau, tx, sizeof(double) * (size_t)h.ncoord);
	c->t0 = h.t0;
	c->state = h.state;
	return fmi2OK;
}

typedef struct fmu_blob { size_t n; unsigned char b[]; } fmu_blob;

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *out)
{
	inst *c = comp;
	fmu_blob *s;
	size_t nsim, n;
	fmi2Status st;
	if (!c || !out) return fmi2Error;
	if (c->state != S_STEP && c->state != S_TERM) return fail(c, "fmi2GetFMUstate", "a state exists from fmi2ExitInitializationMode on");
	nsim = msk_sim_state_size(c->s);
	n = fstate_size(c, nsim);
	s = *out;                        /* an existing state is overwritten */
	if (!s || s->n != n) {
		free(s);
		*out = NULL;
		if (!(s = malloc(sizeof *s + n))) return fail(c, "fmi2GetFMUstate", "out of memory");
		s->n = n;
	}
	*out = s;
	if ((st = state_write(c, "fmi2GetFMUstate", s->b, nsim)) != fmi2OK) return st;
	return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate st)
{
	inst *c = comp;
	fmu_blob *s = st;
	if (!c) return fmi2Error;
	if (!s) return fail(c, "fmi2SetFMUstate", "null state");
	return state_read(c, "fmi2SetFMUstate", s->b, s->n);
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *st)
{
	if (!comp) return fmi2Error;
	if (st) { free(*st); *st = NULL; }
	return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate st, size_t *n)
{
	fmu_blob *s = st;
	if (!comp || !n) return fmi2Error;
	if (!s) return fail(comp, "fmi2SerializedFMUstateSize", "null state");
	*n = s->n;
	return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate st, fmi2Byte buf[], size_t n)
{
	fmu_blob *s = st;
	if (!comp) return fmi2Error;
	if (!s || !buf) return fail(comp, "fmi2SerializeFMUstate", "null state or buffer");
	if (n < s->n) return fail(comp, "fmi2SerializeFMUstate", "buffer of %zu bytes, %zu needed", n, s->n);
	memcpy(buf, s->b, s->n);
	return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte buf[], size_t n, fmi2FMUstate *out)
{
	inst *c = comp;
	fmu_blob *s;
	fstate h;
	if (!c || !out) return fmi2Error;
	if (!buf) return fail(c, "fmi2DeSerializeFMUstate", "null buffer");
	if (n < sizeof h) return fail(c, "fmi2DeSerializeFMUstate", "state of %zu bytes: truncated", n);
	memcpy(&h, buf, sizeof h);
	if (h.magic != FST_MAGIC || h.nmus != c->m->nmus || h.ngroup != c->m->ngroup || h.ncoord != c->m->ncoord || n != fstate_size(c, h.nsim))
		return fail(c, "fmi2DeSerializeFMUstate", "not a state of this FMU's model (%zu bytes)", n);
	if (!(s = malloc(sizeof *s + n))) return fail(c, "fmi2DeSerializeFMUstate", "out of memory");
	s->n = n;
	memcpy(s->b, buf, n);
	*out = s;
	return fmi2OK;
}
