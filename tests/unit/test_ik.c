/* SPDX-License-Identifier: BSD-2-Clause */
/* test_ik.c -- marker IK (lib/ik.c): exact recovery of a known motion, the
 * noise the linearised problem predicts, bounds, locked coordinates, gaps,
 * coordinate tasks, sparse-body flags. */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>

#define DEG (3.14159265358979323846 / 180)

static unsigned long long rs = 88172645463325252ULL;
static double urand(void) { rs ^= rs << 13; rs ^= rs >> 7; rs ^= rs << 17; return (double)(rs >> 11) / 9007199254740992.0; }
static double grand(void)
{
	double u = urand(), v = urand();
	if (u < 1e-300) u = 1e-300;
	return sqrt(-2 * log(u)) * cos(2 * 3.14159265358979323846 * v);
}

/* a random pose: every free coordinate inside the middle 80 % of its range
 * (mtp, which no marker sees, at its default) */
static void random_q(const msk_model *m, double *q)
{
	int i;
	msk_model_default_q(m, q);
	for (i = 0; i < m->ncoord; i++) {
		const msk_coord *c = &m->coord[i];
		if (c->locked || c->indep >= 0 || strstr(c->name, "mtp")) continue;
		q[i] = c->lo + (0.1 + 0.8 * urand()) * (c->hi - c->lo);
	}
	msk_model_couple(m, q);
}

int main(void)
{
	char path[1024];
	msk_model *m = NULL;
	msk_err err;
	msk_ik *ik;
	msk_ik_frame fr;
	double *q, *qt, *x, *e, worst = 0;
	int i, k, t, nk, nc, rc, maxit = 0;
	snprintf(path, sizeof path, "%s/models/default", msk_sharedir());
	if (msk_model_build(path, &m, NULL, &err)) { ok(0, "build default: %s", err.msg); return tap_done(); }
	nk = m->nmark; nc = m->ncoord;
	q = calloc((size_t)nc, sizeof *q); qt = calloc((size_t)nc, sizeof *qt);
	x = calloc((size_t)nk * 3, sizeof *x); e = calloc((size_t)nk, sizeof *e);
	ik = msk_ik_new(m, NULL);
	ok(ik && msk_ik_nfree(ik) == 14, "default model: 14 free coordinates (%d)", msk_ik_nfree(ik));

	/* 1. exact data: 30 random poses from the default pose, each recovered */
	for (t = 0; t < 30; t++) {
		random_q(m, qt);
		msk_ik_markers(m, qt, x);
		msk_model_default_q(m, q);
		rc = msk_ik_solve(ik, x, q, e, &fr);
		if (rc) { ok(0, "pose %d: solve failed (%d)", t, rc); break; }
		for (i = 0; i < nc; i++) if (fabs(q[i] - qt[i]) > worst) worst = fabs(q[i] - qt[i]);
		if (fr.iters > maxit) maxit = fr.iters;
	}
	ok(worst / DEG < 1e-6, "30 random poses from the default pose: worst coordinate error %.3g deg < 1e-6 deg (at most %d iterations)", worst / DEG, maxit);
	ok(fr.rms < 1e-9 && fr.max < 1e-9 && fr.nused == 39 && fr.worst >= 0, "marker errors at the solution: rms %.3g m, max %.3g m, 39 used", fr.rms, fr.max);

	/* 2. warm start along a smooth motion: few iterations per frame */
	{
		double q0[64], q1[64], w2 = 0;
		int it = 0;
		random_q(m, q0); random_q(m, q1);
		msk_model_default_q(m, q);
		for (i = 0; i < nc; i++) q[i] = q0[i];
		for (t = 0; t <= 100; t++) {
			double s = t / 100.0;
			for (i = 0; i < nc; i++) qt[i] = q0[i] + s * (q1[i] - q0[i]);
			msk_model_couple(m, qt);
			msk_ik_markers(m, qt, x);
			msk_ik_solve(ik, x, q, NULL, &fr);
			it += fr.iters;
			for (i = 0; i < nc; i++) if (fabs(q[i] - qt[i]) > w2) w2 = fabs(q[i] - qt[i]);
		}
		ok(w2 / DEG < 1e-6 && it <= 101 * 5, "101 frames warm-started: worst %.3g deg, %.2f iterations per frame", w2 / DEG, it / 101.0);
	}

	/* 3. a missing marker (gap): the rest recover the pose exactly */
	random_q(m, qt);
	msk_ik_markers(m, qt, x);
	k = msk_model_marker(m, "R.Thigh.Front");
	x[3 * k] = x[3 * k + 1] = x[3 * k + 2] = NAN;
	msk_model_default_q(m, q);
	rc = msk_ik_solve(ik, x, q, e, &fr);
	worst = 0;
	for (i = 0; i < nc; i++) if (fabs(q[i] - qt[i]) > worst) worst = fabs(q[i] - qt[i]);
	ok(rc == 0 && worst / DEG < 1e-6 && fr.nused == 38 && isnan(e[k]) && fr.nsparse == 0,
	   "one marker missing: %.3g deg, 38 used, its error NaN, no body flagged", worst / DEG);
	/* 4. three of the five thigh markers missing: flagged, solved from the rest */
	x[3 * msk_model_marker(m, "R.Thigh.Upper")] = NAN;
	x[3 * msk_model_marker(m, "R.Knee.Med")] = NAN;
	for (k = 0; k < nk; k++) if (isnan(x[3 * k])) x[3 * k + 1] = x[3 * k + 2] = NAN;
	msk_model_default_q(m, q);
	rc = msk_ik_solve(ik, x, q, e, &fr);
	ok(rc == 0 && fr.nsparse == 1 && fr.sparse_body == msk_model_body(m, "femur_r") && fr.sparse_n == 2,
	   "femur_r with 2 of its 5 markers: flagged (%d bodies, first %s with %d)", fr.nsparse,
	   fr.sparse_body > 0 ? m->body[fr.sparse_body].name : "-", fr.sparse_n);
	worst = 0;
	for (i = 0; i < nc; i++) if (fabs(q[i] - qt[i]) > worst) worst = fabs(q[i] - qt[i]);
	ok(worst / DEG < 1e-6, "... and still solved from the rest (the shank and foot markers see the hip): %.3g deg", worst / DEG);

	/* 5. a pose beyond a clamped coordinate's range: the solution stops at the bound */
	{
		int kn = msk_model_coord(m, "knee_angle_r");
		random_q(m, qt);
		qt[kn] = -10 * DEG;
		msk_model_couple(m, qt);
		msk_ik_markers(m, qt, x);
		msk_model_default_q(m, q);
		q[kn] = 30 * DEG;
		rc = msk_ik_solve(ik, x, q, NULL, &fr);
		ok(rc == 0 && q[kn] == m->coord[kn].lo, "knee at -10 deg measured, range from 0: solved at the bound exactly (%.9g deg)", q[kn] / DEG);
		ok(fr.max > 1e-3, "... with a marker error left (%.3g m)", fr.max);
	}
	/* 6. a coordinate task: a heavy one holds hip_rotation_r at its value; the markers still place the rest */
	{
		int hr = msk_model_coord(m, "hip_rotation_r"), hf = msk_model_coord(m, "hip_flexion_l");
		random_q(m, qt);
		msk_ik_markers(m, qt, x);
		msk_ik_set_coord(ik, hr, 1e12, qt[hr] + 5 * DEG);
		msk_model_default_q(m, q);
		msk_ik_solve(ik, x, q, NULL, &fr);
		near((q[hr] - qt[hr]) / DEG, 5, 1e-5, "weight 1e12 on hip_rotation_r = measured + 5 deg: held there");
		near((q[hf] - qt[hf]) / DEG, 0, 1e-6, "... the other leg unaffected");
		msk_ik_set_coord(ik, hr, 0, 0);
	}
	/* 6b. coordinate tasks that compete with the markers: the solution is
	 * the minimum of Simbody's Assembler goal as OpenSim's IK sets it up
	 * (AssemblyCondition_Markers.cpp: sum w_k r_k^2 / (2 W); QValue.h:
	 * (q - v)^2 / 2 per task, adopted with the task's weight), written here
	 * from those two formulas: its central-difference gradient vanishes at
	 * msk's solution in every free coordinate.  (With the tasks weighted
	 * 2 W instead of W, as msk had them, it is as large as the task part.) */
	{
		const char *tn[3] = { "hip_rotation_r", "knee_angle_l", "hip_adduction_l" };
		int tc[3], fcs[64], nf = 0, nb = 0, j;
		double wt[3] = { 0.002, 0.005, 0.003 }, vt[3], wk[64], W = 0, gmax = 0, tmax = 0, move = 0;
		for (i = 0; i < nc; i++)
			if (!m->coord[i].locked && m->coord[i].indep < 0 && !strstr(m->coord[i].name, "mtp") && nf < 64) fcs[nf++] = i;
		random_q(m, qt);
		msk_ik_markers(m, qt, x);
		for (k = 0; k < nk; k++) { wk[k] = 1 + k % 5 * 5; msk_ik_set_marker(ik, k, wk[k]); W += wk[k]; }
		for (j = 0; j < 3; j++) {
			tc[j] = msk_model_coord(m, tn[j]);
			vt[j] = qt[tc[j]] + (j % 2 ? -8 : 12) * DEG;
			msk_ik_set_coord(ik, tc[j], wt[j], vt[j]);
		}
		memcpy(q, qt, sizeof *q * (size_t)nc);
		rc = msk_ik_solve(ik, x, q, NULL, &fr);
		for (j = 0; j < 3; j++) {
			double d = fabs(q[tc[j]] - qt[tc[j]]) / DEG;
			if (d > move) move = d;
			if (q[tc[j]] <= m->coord[tc[j]].lo || q[tc[j]] >= m->coord[tc[j]].hi) move = -1;
		}
		for (i = 0; i < nf; i++) {
			double qq[64], gp = 0, gm = 0, h = 1e-6, *xs = calloc((size_t)nk * 3, sizeof *xs);
			int s;
			for (s = -1; s <= 1; s += 2) {
				double G = 0;
				memcpy(qq, q, sizeof *q * (size_t)nc);
				qq[fcs[i]] += s * h;
				msk_model_couple(m, qq);
				msk_ik_markers(m, qq, xs);
				for (k = 0; k < nk; k++) {
					double r2 = 0;
					int a;
					for (a = 0; a < 3; a++) r2 += (xs[3 * k + a] - x[3 * k + a]) * (xs[3 * k + a] - x[3 * k + a]);
					G += wk[k] * r2 / (2 * W);
				}
				for (j = 0; j < 3; j++) G += wt[j] * (qq[tc[j]] - vt[j]) * (qq[tc[j]] - vt[j]) / 2;
				if (s < 0) gm = G; else gp = G;
			}
			if (q[fcs[i]] <= m->coord[fcs[i]].lo || q[fcs[i]] >= m->coord[fcs[i]].hi) { nb++; continue; }
			if (fabs((gp - gm) / (2 * h)) > gmax) gmax = fabs((gp - gm) / (2 * h));
			free(xs);
		}
		for (j = 0; j < 3; j++) if (fabs(wt[j] * (q[tc[j]] - vt[j])) > tmax) tmax = fabs(wt[j] * (q[tc[j]] - vt[j]));
		ok(rc == 0 && move > 0.1 && tmax > 1e-4,
		   "3 coordinate tasks 8-12 deg off the markers' pose pull their coordinates inside their ranges by up to %.3g deg (task gradient %.3g)",
		   move, tmax);
		ok(gmax < 1e-5 * tmax && nf - nb >= 10,
		   "... to the minimum of OpenSim's Assembler goal: its gradient in the %d coordinates off their bounds %.3g, %.2g of the task part",
		   nf - nb, gmax, gmax / tmax);
		for (k = 0; k < nk; k++) msk_ik_set_marker(ik, k, 1);
		for (j = 0; j < 3; j++) msk_ik_set_coord(ik, tc[j], 0, 0);
	}
	/* 7. a locked coordinate keeps its value */
	{
		msk_model *m2 = NULL;
		msk_ik *ik2;
		int an = msk_model_coord(m, "ankle_angle_l");
		msk_model_build(path, &m2, NULL, &err);
		m2->coord[an].locked = 1;
		ik2 = msk_ik_new(m2, NULL);
		random_q(m2, qt);
		msk_ik_markers(m2, qt, x);
		msk_model_default_q(m2, q);
		q[an] = 7 * DEG;
		msk_ik_solve(ik2, x, q, NULL, &fr);
		ok(msk_ik_nfree(ik2) == 13 && q[an] == 7 * DEG, "locked ankle_angle_l stays at 7 deg (13 free)");
		msk_ik_free(ik2);
		msk_model_free(m2);
	}

	/* 8. noise: marker noise of sd s per axis gives coordinate errors whose
	 * covariance is s^2 (J'J)^-1 at the true pose (linearised least squares);
	 * J by central differences of msk_ik_markers (independent of the solver) */
	{
		enum { NT = 400 };
		const double s = 0.002, h = 1e-6;
		int n = 0, fc[64], a, b, pass_ = 1;
		double J[3 * 64 * 64], JJ[64 * 64], *xp = calloc((size_t)nk * 3, sizeof *xp), *xm = calloc((size_t)nk * 3, sizeof *xm);
		double se[64] = { 0 }, pred[64], ratio_lo = 1e9, ratio_hi = 0;
		random_q(m, qt);
		msk_ik_markers(m, qt, x);
		for (i = 0; i < nc; i++)
			if (!m->coord[i].locked && m->coord[i].indep < 0 && !strstr(m->coord[i].name, "mtp")) fc[n++] = i;
		for (a = 0; a < n; a++) {
			double qq[64];
			memcpy(qq, qt, sizeof *qq * (size_t)nc); qq[fc[a]] += h; msk_model_couple(m, qq); msk_ik_markers(m, qq, xp);
			memcpy(qq, qt, sizeof *qq * (size_t)nc); qq[fc[a]] -= h; msk_model_couple(m, qq); msk_ik_markers(m, qq, xm);
			for (k = 0; k < 3 * nk; k++) J[k * n + a] = (xp[k] - xm[k]) / (2 * h);
		}
		for (a = 0; a < n; a++)
			for (b = 0; b < n; b++) {
				double v = 0;
				for (k = 0; k < 3 * nk; k++) v += J[k * n + a] * J[k * n + b];
				JJ[a * n + b] = v;
			}
		/* invert JJ (Gauss-Jordan, small and well conditioned) for its diagonal */
		{
			double M[64 * 128];
			int r, c2;
			for (a = 0; a < n; a++) for (b = 0; b < 2 * n; b++) M[a * 2 * n + b] = b < n ? JJ[a * n + b] : (b - n == a);
			for (c2 = 0; c2 < n; c2++) {
				int piv = c2;
				for (r = c2 + 1; r < n; r++) if (fabs(M[r * 2 * n + c2]) > fabs(M[piv * 2 * n + c2])) piv = r;
				for (b = 0; b < 2 * n; b++) { double tmp = M[c2 * 2 * n + b]; M[c2 * 2 * n + b] = M[piv * 2 * n + b]; M[piv * 2 * n + b] = tmp; }
				for (r = 0; r < n; r++) {
					double f;
					if (r == c2) continue;
					f = M[r * 2 * n + c2] / M[c2 * 2 * n + c2];
					for (b = 0; b < 2 * n; b++) M[r * 2 * n + b] -= f * M[c2 * 2 * n + b];
				}
			}
			for (a = 0; a < n; a++) pred[a] = s * sqrt(M[a * 2 * n + n + a] / M[a * 2 * n + a]);
		}
		for (t = 0; t < NT; t++) {
			for (k = 0; k < 3 * nk; k++) xp[k] = x[k] + s * grand();
			memcpy(q, qt, sizeof *q * (size_t)nc);
			msk_ik_solve(ik, xp, q, NULL, &fr);
			for (a = 0; a < n; a++) se[a] += (q[fc[a]] - qt[fc[a]]) * (q[fc[a]] - qt[fc[a]]);
		}
		for (a = 0; a < n; a++) {
			double r = sqrt(se[a] / NT) / pred[a];
			if (r < ratio_lo) ratio_lo = r;
			if (r > ratio_hi) ratio_hi = r;
			/* the sample sd of 400 draws is within 15 % of the truth with
			 * probability > 0.999 (its relative sd is 1/sqrt(800) = 3.5 %) */
			if (r < 0.85 || r > 1.15) pass_ = 0;
		}
		ok(pass_, "marker noise 2 mm: each coordinate's RMS error / predicted sd in [%.3f, %.3f] (within 0.85..1.15, 400 frames)", ratio_lo, ratio_hi);
		free(xp); free(xm);
	}
	/* 9. bad input */
	for (k = 0; k < 3 * nk; k++) x[k] = NAN;
	msk_model_default_q(m, q);
	ok(msk_ik_solve(ik, x, q, NULL, &fr) == MSK_EINVAL, "no marker present: MSK_EINVAL");
	msk_ik_markers(m, q, x);
	q[3] = NAN;
	ok(msk_ik_solve(ik, x, q, NULL, &fr) == MSK_EINVAL, "NaN in the start pose: MSK_EINVAL");
	ok(msk_ik_set_marker(ik, nk, 1) == MSK_EINVAL && msk_ik_set_marker(ik, 0, -1) == MSK_EINVAL &&
	   msk_ik_set_coord(ik, 0, NAN, 0) == MSK_EINVAL, "bad task arguments refused");
	msk_ik_free(ik);
	msk_ik_free(NULL);
	free(q); free(qt); free(x); free(e);
	msk_model_free(m);
	return tap_done();
}
