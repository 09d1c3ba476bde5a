/* SPDX-License-Identifier: BSD-2-Clause */
/* bench_simulate -- real-time factor of the full default model: 10 s of
 * forward dynamics (88 elastic-tendon MTUs, 20 ligaments, pelvis fixed)
 * under pulse-train excitations (each muscle 0.5 s period, 40 % duty,
 * excitation 0.5, phases staggered by 10 ms per muscle; each step holds
 * the train's mean over the step, as simulate holds the input's value at
 * the step's midpoint).
 * Three runs: the fast mode (simulate -f: fitted lengths and moment arms as
 * joint torques, step MSK_SIM_FAST_STEP; the fit's build time is reported
 * apart and not counted), the default (forces at the path points, step
 * 1 ms, wrapped muscle paths held on their bodies within 0.5 deg of motion,
 * lib/sim.c) and exact paths every step (simulate -x).
 *   bench_simulate [SECONDS]   prints one line per run: factor, wall time, load */
#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <time.h>

/* muscle i's train over [t0, t1]: its exact mean (msk_train_mean), the
 * train advanced by 10 ms per muscle */
/* mode 0 default, 1 exact paths, 2 fast */
static int run(const msk_model *m, double T, int mode, double *factor)
{
	msk_sim *s = NULL;
	msk_sim_opts o;
	msk_err err;
	double *u, t0, wall, load[3] = { 0, 0, 0 };
	long n, steps;
	int i, rc = 0;
	msk_surr *sr = NULL;
	msk_sim_opts_default(&o);
	if (mode == 1) o.path_tol = 0;
	if (mode == 2) {
		double t1 = bench_wall();
		if (msk_surr_new(m, NULL, &sr, &err)) { fprintf(stderr, "bench_simulate: %s\n", err.msg); return 1; }
		printf("simulate -f: fit of the lengths and moment arms: %ld exact path postures in %.3f s wall\n", msk_surr_nodes(sr), bench_wall() - t1);
		o.fast = 1;
		o.step = MSK_SIM_FAST_STEP;
		o.surr = sr;
	}
	u = calloc((size_t)m->nmus, sizeof(double));
	if (!u || msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err)) { fprintf(stderr, "bench_simulate: %s\n", err.msg); free(u); msk_sim_free(s); msk_surr_free(sr); return 1; }
	steps = (long)floor(T / o.step + 0.5);
	t0 = bench_wall();
	for (n = 1; n <= steps && !rc; n++) {
		double t = n * o.step;
		for (i = 0; i < m->nmus; i++) u[i] = bench_pulse_mean(i, t - o.step, t);
		msk_sim_set_excitation(s, u);
		rc = msk_sim_step(s, &err);
	}
	wall = bench_wall() - t0;
	bench_load(load);
	if (rc) fprintf(stderr, "bench_simulate: %s\n", err.msg);
	else *factor = T / wall;
	if (!rc)
		printf("simulate%s: %.3g s of the default model (88 MTUs, 20 ligaments, step %g ms, %s) in %.3f s wall: %.2fx real time (load %.2f %.2f %.2f)\n",
		       mode == 2 ? " -f" : mode == 1 ? " -x" : "", T, o.step * 1e3,
		       mode == 2 ? "fitted paths as joint torques" : mode == 1 ? "paths exact every step" : "paths held within 0.5 deg",
		       wall, T / wall, load[0], load[1], load[2]);
	msk_sim_free(s);
	msk_surr_free(sr);
	free(u);
	return rc ? 1 : 0;
}

int main(int argc, char **argv)
{
	msk_model *m = NULL;
	msk_err err;
	double T = argc > 1 ? atof(argv[1]) : 10;
	int rc;
	if (msk_model_open("default", &m, &err)) { fprintf(stderr, "bench_simulate: %s\n", err.msg); return 1; }
	double f[3] = { 0, 0, 0 };
	rc = run(m, T, 2, &f[2]) | run(m, T, 0, &f[0]) | run(m, T, 1, &f[1]);
	if (!rc)
		printf("simulate: ratios in this run: -f / default %.2f, default / -x %.2f (target for -f: 150x real time at a step that passes the convergence test)\n",
		       f[2] / f[0], f[0] / f[1]);
	msk_model_free(m);
	return rc;
}
