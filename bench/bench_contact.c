/* SPDX-License-Identifier: BSD-2-Clause */
/* bench_contact -- the cost of ground contact per step: the full default
 * model under the pulse trains of bench_simulate (each muscle 0.5 s period,
 * 40 % duty, excitation 0.5, phases staggered by 10 ms per muscle), in the
 * same process: pelvis fixed (the baseline), pelvis free without contact,
 * and pelvis free standing on the floor on its 12 contact spheres (knees
 * and ankles at 22 deg, dropped 1 cm); both modes (default 1 ms, fast 4 ms).
 * The free runs restart every second (the flailing model falls; only the
 * feet touch the floor) and every step is counted.
 *   bench_contact [SECONDS]   one line per run, then the ratios */
#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* kind 0 fixed pelvis, 1 free, 2 free with contact; returns the wall time per step (us) */
static double run(const msk_model *m, const msk_surr *S, double T, int kind, msk_scene *sc, const double *q0)
{
	double wall = 0, *u = calloc((size_t)m->nmus, sizeof(double));
	long steps = 0;
	int rep, nrep = kind ? (int)ceil(T) : 1;
	for (rep = 0; rep < nrep; rep++) {
		msk_sim *s = NULL;
		msk_sim_opts o;
		msk_err err;
		long n, ns;
		double t0;
		int i, rc = 0;
		msk_sim_opts_default(&o);
		if (S) { o.fast = 1; o.surr = S; o.step = MSK_SIM_FAST_STEP; }
		o.q0 = q0;
		o.free_pelvis = kind > 0;
		o.scene = kind == 2 ? sc : NULL;
		memset(u, 0, sizeof(double) * (size_t)m->nmus);
		if (msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err)) { fprintf(stderr, "bench_contact: %s\n", err.msg); free(u); return NAN; }
		ns = (long)floor((kind ? fmin(1.0, T - rep) : T) / o.step + 0.5);
		t0 = bench_process_cpu();
		for (n = 1; n <= ns && !rc; n++) {
			double t = n * o.step;
			for (i = 0; i < m->nmus; i++) u[i] = bench_pulse_mean(i, t - o.step, t);
			msk_sim_set_excitation(s, u);
			rc = msk_sim_step(s, &err);
		}
		wall += bench_process_cpu() - t0;
		steps += n - 1;
		if (rc) fprintf(stderr, "bench_contact: %s (kept the %ld steps before it)\n", err.msg, n - 1);
		msk_sim_free(s);
	}
	free(u);
	printf("contact%s: %s, %ld steps of %g ms in %.3f s CPU: %.2f us per step\n", S ? " -f" : "",
	       kind == 0 ? "pelvis fixed" : kind == 1 ? "pelvis free, no contact" : "pelvis free, 12 contact spheres on the floor",
	       steps, (S ? MSK_SIM_FAST_STEP : MSK_SIM_STEP) * 1e3, wall, 1e6 * wall / (double)steps);
	return 1e6 * wall / (double)steps;
}

int main(int argc, char **argv)
{
	msk_model *m = NULL;
	msk_surr *S = NULL;
	msk_scene *sc = msk_scene_new();
	msk_err err;
	double T = argc > 1 ? atof(argv[1]) : 5, *q0, low = 1e9, o0[3] = { 0, 0, 0 };
	static const char *cn[] = { "knee_angle_r", "knee_angle_l", "ankle_angle_r", "ankle_angle_l" };
	msk_pose *P;
	int i, mode;
	if (msk_model_open("default", &m, &err)) { fprintf(stderr, "bench_contact: %s\n", err.msg); return 1; }
	q0 = malloc(sizeof(double) * (size_t)m->ncoord);
	P = malloc(sizeof *P * (size_t)m->nbody);
	msk_model_default_q(m, q0);
	for (i = 0; i < 4; i++) q0[msk_model_coord(m, cn[i])] = 22 * MSK_PI / 180;
	msk_model_couple(m, q0);
	msk_kin_poses(m, q0, P);
	for (i = 0; i < m->nsphere; i++) {
		double x[3];
		msk_pose_apply(&P[m->sphere[i].body], m->sphere[i].loc, x);
		if (x[1] - m->sphere[i].r < low) low = x[1] - m->sphere[i].r;
	}
	o0[1] = low - 0.01;
	msk_scene_set_floor(sc, o0, 0, 0);
	if (msk_surr_new(m, NULL, &S, &err)) { fprintf(stderr, "bench_contact: %s\n", err.msg); return 1; }
	for (mode = 0; mode < 2; mode++) {
		const msk_surr *s = mode ? S : NULL;
		double a = run(m, s, T, 0, sc, q0), b = run(m, s, T, 1, sc, q0), c = run(m, s, T, 2, sc, q0);
		printf("contact%s: cost per step in this run: free + contact / fixed %.3f, free + contact / free %.3f (target: at most 1.25)\n",
		       mode ? " -f" : "", c / a, c / b);
	}
	msk_surr_free(S);
	msk_scene_free(sc);
	msk_model_free(m);
	free(q0); free(P);
	return 0;
}
