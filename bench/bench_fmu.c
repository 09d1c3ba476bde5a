/* SPDX-License-Identifier: BSD-2-Clause */
/* bench_fmu -- the FMU's overhead per step: build/fmu/msk.fmu's msk.so
 * (dlopen, a minimal FMI 2.0 co-simulation host) beside msk_sim's own loop
 * on the same model (resources/model.msk), inputs and step, in the same
 * run.  Each step: every muscle's excitation (pulse trains: 0.5 s period,
 * 40 % duty, 0.5, phases 10 ms apart; the mean over the step, as
 * bench_simulate), one step, every coordinate read back.  The FMU does it
 * with fmi2SetReal, fmi2DoStep (communication step = step) and
 * fmi2GetReal.  Runs alternate (loop, FMU, loop, FMU, ...) and the fastest
 * of each is compared, so that the load of a shared machine affects both;
 * times are the thread's CPU time (wall time on a loaded machine swings by
 * tens of per cent between runs of the same loop).
 *   bench_fmu PKGDIR [SECONDS]   (PKGDIR: the unzipped FMU, build/fmu/pkg) */
#define _XOPEN_SOURCE 700   /* realpath */
#include "msk.h"
#include "msk_sim.h"
#include "fmu_vars.h"

#include "fmi2Functions.h"
#include "bench.h"

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status st, fmi2String cat, fmi2String msg, ...)
{
	(void)e; (void)cat;
	fprintf(stderr, "bench_fmu: %s: status %d: %s\n", n, (int)st, msg);
}

struct api {
	fmi2InstantiateTYPE *inst;
	fmi2SetupExperimentTYPE *setup;
	fmi2EnterInitializationModeTYPE *enter;
	fmi2ExitInitializationModeTYPE *exit_;
	fmi2SetRealTYPE *set;
	fmi2GetRealTYPE *get;
	fmi2SetBooleanTYPE *setb;
	fmi2DoStepTYPE *step;
	fmi2FreeInstanceTYPE *free_;
};

static double run_sim(const msk_model *m, int fast, double h, long n, double *qsum)
{
	msk_sim *s;
	msk_sim_opts o;
	msk_err e;
	double *u = calloc((size_t)m->nmus + 1, sizeof(double)), t0, t;
	long k;
	int i;
	msk_sim_opts_default(&o);
	o.fast = fast; o.step = h;
	if (!u || msk_sim_new(m, &o, &s, &e) || msk_sim_start(s, u, &e)) { fprintf(stderr, "bench_fmu: %s\n", e.msg); exit(1); }
	t0 = bench_thread_cpu();
	for (k = 0; k < n; k++) {
		const double *q;
		for (i = 0; i < m->nmus; i++) u[i] = bench_pulse_mean(i, k * h, (k + 1) * h);
		msk_sim_set_excitation(s, u);
		if (msk_sim_step(s, &e)) { fprintf(stderr, "bench_fmu: %s\n", e.msg); exit(1); }
		q = msk_sim_q(s);
		for (i = 0; i < m->ncoord; i++) *qsum += q[i];
	}
	t = bench_thread_cpu() - t0;
	msk_sim_free(s);
	free(u);
	return t;
}

static double run_fmu(const struct api *f, const char *guid, const char *res, const msk_model *m, const fmu_var *v, int nv,
                      int fast, double h, long n, double *qsum, double *tcalls)
{
	fmi2CallbackFunctions cb = { logger, calloc, free, NULL, NULL };
	fmi2ValueReference *ve = malloc(sizeof *ve * (size_t)(m->nmus + 1)), *vq = malloc(sizeof *vq * (size_t)(m->ncoord + 1)), vs = 0, vf = 0;
	double *u = calloc((size_t)m->nmus + 1, sizeof(double)), *q = calloc((size_t)m->ncoord + 1, sizeof(double)), t0, t;
	fmi2Boolean fb = fast ? fmi2True : fmi2False;
	fmi2Component c;
	long k;
	int i;
	for (i = 0; i < nv; i++) {
		if (v[i].kind == FV_EXC) ve[v[i].idx] = v[i].vr;
		if (v[i].kind == FV_Q) vq[v[i].idx] = v[i].vr;
		if (v[i].kind == FV_STEP) vs = v[i].vr;
		if (v[i].kind == FV_FAST) vf = v[i].vr;
	}
	if (!(c = f->inst("bench", fmi2CoSimulation, guid, res, &cb, fmi2False, fmi2False))) { fprintf(stderr, "bench_fmu: fmi2Instantiate failed\n"); exit(1); }
	if (f->setup(c, fmi2False, 0, 0, fmi2False, 0) || f->enter(c) || f->set(c, &vs, 1, &h) || f->setb(c, &vf, 1, &fb) || f->exit_(c)) {
		fprintf(stderr, "bench_fmu: initialisation failed\n");
		exit(1);
	}
	t0 = bench_thread_cpu();
	for (k = 0; k < n; k++) {
		for (i = 0; i < m->nmus; i++) u[i] = bench_pulse_mean(i, k * h, (k + 1) * h);
		if (f->set(c, ve, (size_t)m->nmus, u) || f->step(c, k * h, h, fmi2True) || f->get(c, vq, (size_t)m->ncoord, q)) {
			fprintf(stderr, "bench_fmu: step %ld failed\n", k);
			exit(1);
		}
		for (i = 0; i < m->ncoord; i++) *qsum += q[i];
	}
	t = bench_thread_cpu() - t0;
	/* the interface alone: the same set and get calls without the steps */
	t0 = bench_thread_cpu();
	for (k = 0; k < n; k++) {
		for (i = 0; i < m->nmus; i++) u[i] = bench_pulse_mean(i, k * h, (k + 1) * h);
		if (f->set(c, ve, (size_t)m->nmus, u) || f->get(c, vq, (size_t)m->ncoord, q)) exit(1);
		for (i = 0; i < m->ncoord; i++) *qsum += 0 * q[i];
	}
	*tcalls = bench_thread_cpu() - t0;
	f->free_(c);
	free(ve); free(vq); free(u); free(q);
	return t;
}

int main(int argc, char **argv)
{
	char so[4200], model[4200], res[4300], guid[39];
	const char *pkg = argc > 1 ? argv[1] : "build/fmu/pkg";
	double T = argc > 2 ? atof(argv[2]) : 2;
	struct api f;
	void *dl;
	msk_model *m;
	msk_err e;
	fmu_var *v;
	int nv, fast;
	snprintf(so, sizeof so, "%s/binaries/linux64/msk.so", pkg);
	snprintf(model, sizeof model, "%s/resources/model.msk", pkg);
	{
		char abs[4096];
		if (!realpath(pkg, abs)) { fprintf(stderr, "bench_fmu: %s: no such folder (make fmu)\n", pkg); return 1; }
		snprintf(res, sizeof res, "file://%s/resources", abs);
	}
	if (!(dl = dlopen(so, RTLD_NOW | RTLD_LOCAL))) { fprintf(stderr, "bench_fmu: %s\n", dlerror()); return 1; }
#define SYM(field, name) if (!(*(void **)&f.field = dlsym(dl, name))) { fprintf(stderr, "bench_fmu: %s: no %s\n", so, name); return 1; }
	SYM(inst, "fmi2Instantiate") SYM(setup, "fmi2SetupExperiment") SYM(enter, "fmi2EnterInitializationMode")
	SYM(exit_, "fmi2ExitInitializationMode") SYM(set, "fmi2SetReal") SYM(get, "fmi2GetReal")
	SYM(setb, "fmi2SetBoolean") SYM(step, "fmi2DoStep") SYM(free_, "fmi2FreeInstance")
	if (msk_model_load(model, &m, &e) || fmu_guid(model, guid) || !(v = fmu_vars(m, &nv))) { fprintf(stderr, "bench_fmu: %s: cannot load\n", model); return 1; }
	for (fast = 1; fast >= 0; fast--) {
		double h = fast ? MSK_SIM_FAST_STEP : MSK_SIM_STEP, ts = 1e30, tf = 1e30, tc = 1e30, qs = 0, qf = 0;
		long n = (long)floor(T / h + 0.5);
		int r;
		for (r = 0; r < 5; r++) {
			double a = 0, b = 0, z, x = run_sim(m, fast, h, n, &a), y = run_fmu(&f, guid, res, m, v, nv, fast, h, n, &b, &z);
			if (z < tc) tc = z;
			if (x < ts) ts = x;
			if (y < tf) tf = y;
			qs = a; qf = b;
		}
		printf("fmu %s mode, step %g ms, %ld steps, fastest of 5 runs each: msk_sim loop %.2f us/step, FMU %.2f us/step (CPU): overhead %+.2f %%;"
		       " the FMI calls alone (set %d excitations, get %d coordinates, no step) %.3f us/step = %.2f %% of a step (same result: %s)\n",
		       fast ? "fast" : "default", h * 1e3, n, 1e6 * ts / n, 1e6 * tf / n, 100 * (tf - ts) / ts,
		       m->nmus, m->ncoord, 1e6 * tc / n, 100 * tc / ts, qs == qf ? "yes" : "NO");
	}
	free(v);
	msk_model_free(m);
	dlclose(dl);
	return 0;
}
