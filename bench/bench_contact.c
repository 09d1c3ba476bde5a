/* SPDX-License-Identifier: BSD-2-Clause */
/* bench_contact -- the cost of ground contact per step: the full default
 * model under the pulse trains of bench_simulate (each muscle 0.5 s period,
 * 40 % duty, excitation 0.5, phases staggered by 10 ms per muscle), in the
 * same process: pelvis fixed (the baseline), pelvis free without contact,
 * and pelvis free standing on the floor on its 12 contact spheres (knees
 * and ankles at 22 deg, dropped 1 cm); both modes (default 1 ms, fast 4 ms).
 * Every run restarts every second (the flailing free model falls; only the
 * feet touch the floor) and every step is counted; the three runs take
 * turns second by second (fixed, free, free with contact, fixed, ...), so
 * a change in the machine's load falls on all three alike (the machine is
 * shared: the ratios, not the times, are the figures), and the ratios of
 * the single seconds give their spread.
 *   bench_contact [SECONDS]   one line per run, then the ratios */
#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* kind 0 fixed pelvis, 1 free, 2 free with contact: second rep of the
 * pulse trains (the excitation of [rep, rep + T1]) from the start pose;
 * adds the CPU time and the steps */
static int run1(const msk_model *m, const msk_surr *S, double T1, int kind, msk_scene *sc, const double *q0, int rep, double *cpu, long *steps)
{
	double *u = calloc((size_t)m->nmus, sizeof(double)), t0;
	msk_sim *s = NULL;
	msk_sim_opts o;
	msk_err err;
	long n, ns;
	int i, rc = 0;
	msk_sim_opts_default(&o);
	if (S) { o.fast = 1; o.surr = S; o.step = MSK_SIM_FAST_STEP; }
	o.q0 = q0;
	o.free_pelvis = kind > 0;
	o.scene = kind == 2 ? sc : NULL;
	if (!u || msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err)) { fprintf(stderr, "bench_contact: %s\n", u ? err.msg : "out of memory"); free(u); return -1; }
	ns = (long)floor(T1 / o.step + 0.5);
	t0 = bench_process_cpu();
	for (n = 1; n <= ns && !rc; n++) {
		double t = rep + n * o.step;
		for (i = 0; i < m->nmus; i++) u[i] = bench_pulse_mean(i, t - o.step, t);
		msk_sim_set_excitation(s, u);
		rc = msk_sim_step(s, &err);
	}
	*cpu += bench_process_cpu() - t0;
	*steps += n - 1;
	if (rc) fprintf(stderr, "bench_contact: %s (kept the %ld steps before it)\n", err.msg, n - 1);
	msk_sim_free(s);
	free(u);
	return 0;
}

static int cmp_d(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return x < y ? -1 : x > y; }

/* one mode: the three runs in turns, second by second */
static void runs(const msk_model *m, const msk_surr *S, double T, msk_scene *sc, const double *q0)
{
	static const char *what[3] = { "pelvis fixed", "pelvis free, no contact", "pelvis free, 12 contact spheres on the floor" };
	double cpu[3] = { 0, 0, 0 }, us[3], *rf, *rx;
	long steps[3] = { 0, 0, 0 };
	int rep, k, nrep = (int)ceil(T), nr = 0;
	const char *f = S ? " -f" : "";
	rf = malloc(sizeof(double) * (size_t)(nrep + 1));
	rx = malloc(sizeof(double) * (size_t)(nrep + 1));
	if (!rf || !rx) { free(rf); free(rx); return; }
	for (rep = 0; rep < nrep; rep++) {
		double c1[3] = { 0, 0, 0 }, T1 = fmin(1.0, T - rep);
		long s1[3] = { 0, 0, 0 };
		int bad = 0;
		for (k = 0; k < 3; k++) bad |= run1(m, S, T1, k, sc, q0, rep, &c1[k], &s1[k]) || !s1[k];
		if (bad) continue;
		for (k = 0; k < 3; k++) { cpu[k] += c1[k]; steps[k] += s1[k]; }
		rx[nr] = (c1[2] / (double)s1[2]) / (c1[0] / (double)s1[0]);
		rf[nr++] = (c1[2] / (double)s1[2]) / (c1[1] / (double)s1[1]);
	}
	for (k = 0; k < 3; k++) {
		us[k] = steps[k] ? 1e6 * cpu[k] / (double)steps[k] : NAN;
		printf("contact%s: %s, %ld steps of %g ms in %.3f s CPU: %.2f us per step\n", f, what[k], steps[k],
		       (S ? MSK_SIM_FAST_STEP : MSK_SIM_STEP) * 1e3, cpu[k], us[k]);
	}
	printf("contact%s: cost per step in this run: free + contact / fixed %.3f, free + contact / free %.3f (target: at most 1.25)\n",
	       f, us[2] / us[0], us[2] / us[1]);
	if (nr) {
		qsort(rf, (size_t)nr, sizeof *rf, cmp_d);
		qsort(rx, (size_t)nr, sizeof *rx, cmp_d);
		printf("contact%s: the %d single seconds: free + contact / free median %.3f (%.3f to %.3f), / fixed median %.3f (%.3f to %.3f)\n",
		       f, nr, rf[nr / 2], rf[0], rf[nr - 1], rx[nr / 2], rx[0], rx[nr - 1]);
	}
	free(rf); free(rx);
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
	for (mode = 0; mode < 2; mode++) runs(m, mode ? S : NULL, T, sc, q0);
	msk_surr_free(S);
	msk_scene_free(sc);
	msk_model_free(m);
	free(q0); free(P);
	return 0;
}
