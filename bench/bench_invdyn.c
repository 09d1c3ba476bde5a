/* SPDX-License-Identifier: BSD-2-Clause */
/* bench_invdyn.c -- inverse dynamics speed on the default model with a free
 * pelvis: one msk_invdyn_solve (recursive Newton-Euler with the jets of the
 * coupled knee and patella) against a baseline in the same process, the
 * body poses alone (msk_kin_poses); and the whole pipeline of the tool
 * (filter, quintic splines, solve) on a 3.5 s, 60 Hz motion (subject01's
 * length) as a multiple of real time. */
#include "msk.h"
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int main(void)
{
	msk_model *m0 = NULL, *m = NULL;
	msk_err e;
	msk_motion *mo;
	msk_invdyn_res *r = NULL;
	msk_invdyn_opts o;
	double *q, *qd, *qdd, *tau, tsol = 1e9, tpos = 1e9, tpipe = 1e9, t0;
	msk_pose *pose;
	int n, c, rep, k;
	long f, N = 211;
	if (msk_model_open("default", &m0, &e) || msk_invdyn_free_root(m0, &m, &e)) { fprintf(stderr, "bench_invdyn: %s\n", e.msg); return 1; }
	n = m->ncoord;
	q = malloc(n * sizeof *q); qd = calloc(n, sizeof *qd); qdd = calloc(n, sizeof *qdd); tau = malloc(n * sizeof *tau);
	pose = malloc(m->nbody * sizeof *pose);
	msk_model_default_q(m, q);
	for (c = 0; c < n; c++) if (m->coord[c].indep < 0) { q[c] += 0.2; qd[c] = 1; qdd[c] = -3; }
	msk_model_couple(m, q);
	for (rep = 0; rep < 5; rep++) {
		t0 = bench_wall();
		for (k = 0; k < 2000; k++) msk_invdyn_solve(m, q, qd, qdd, 0, NULL, tau, NULL);
		if ((bench_wall() - t0) / 2000 < tsol) tsol = (bench_wall() - t0) / 2000;
		t0 = bench_wall();
		for (k = 0; k < 2000; k++) msk_kin_poses(m, q, pose);
		if ((bench_wall() - t0) / 2000 < tpos) tpos = (bench_wall() - t0) / 2000;
	}
	mo = calloc(1, sizeof *mo);
	mo->n = N; mo->ncoord = n; mo->nmus = m->nmus;
	mo->t = malloc(N * sizeof *mo->t); mo->q = malloc(N * n * sizeof *mo->q); mo->line = calloc(N, sizeof *mo->line);
	mo->col = calloc(n, sizeof *mo->col); mo->scol = calloc(n, sizeof *mo->scol); mo->acol = calloc(m->nmus + 1, sizeof *mo->acol);
	for (f = 0; f < N; f++) {
		mo->t[f] = f / 60.0;
		msk_model_default_q(m, mo->q + f * n);
		for (c = 0; c < n; c++) if (m->coord[c].indep < 0 && !m->coord[c].locked) mo->q[f * n + c] += 0.3 * sin(5.1 * mo->t[f] + c);
		msk_model_couple(m, mo->q + f * n);
	}
	msk_invdyn_opts_default(&o);
	for (rep = 0; rep < 5; rep++) {
		t0 = bench_wall();
		if (msk_invdyn_run(m, mo, NULL, &o, &r, &e)) { fprintf(stderr, "bench_invdyn: %s\n", e.msg); return 1; }
		if (bench_wall() - t0 < tpipe) tpipe = bench_wall() - t0;
		msk_invdyn_res_free(r);
	}
	printf("invdyn (default model, free pelvis, %d coordinates, %d bodies): one solve %.1f us, body poses alone %.1f us (ratio %.2f);\n"
	       "  the tool's pipeline on %ld frames (3.5 s at 60 Hz, filter + quintic splines + solves) %.2f ms = %.0fx real time\n",
	       n, m->nbody, 1e6 * tsol, 1e6 * tpos, tsol / tpos, N, 1e3 * tpipe, 3.5 / tpipe);
	msk_motion_free(mo);
	free(q); free(qd); free(qdd); free(tau); free(pose);
	msk_model_free(m); msk_model_free(m0);
	return 0;
}
