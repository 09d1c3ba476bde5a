/* SPDX-License-Identifier: BSD-2-Clause */
/* test_gait.c -- gait-cycle normalisation, fit indices, bands (lib/gait.c),
 * the shipped reference tables share/data/gait_normal.tsv, gait_ms.tsv, and
 * the gait fit (lib/fit.c): static optimisation on closed forms and on the
 * real model, inverse dynamics against the forward simulation, and an NLopt
 * fit with a known optimum. */
#include "msk.h"
#include "msk_gait.h"
#include "msk_sim.h"
#include "msk_fit.h"
#include "tap.h"

#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static void closed_forms(void)
{
	double r[4] = { 1, 2, 3, 4 }, s[4] = { 1, 3, 2, 5 }, a[200], b[200], A = 7.5, phi = 0.4;
	msk_gait_fit f;
	int i, k;

	ok(msk_gait_compare(r, r, 4, 1, NULL, &f) == 0, "compare identical");
	near(f.rmse, 0, 0, "identical: RMSE 0");
	for (k = 0; k < MSK_NMSE_N; k++) near(f.nmse[k], 0, 0, "identical: NMSE %s 0", msk_gait_nmse_name(k));
	near(f.r2, 1, 0, "identical: R^2 1");
	near(f.peak, 0, 0, "identical: peak 0");

	for (i = 0; i < 200; i++) { a[i] = 20 * sin(0.05 * i) + 3; b[i] = a[i] + 2; }
	msk_gait_compare(a, b, 200, 1, NULL, &f);
	near(f.rmse, 2, 1e-13, "offset 2 deg: RMSE 2");
	near(f.peak, 2, 1e-13, "offset 2 deg: peak 2");

	/* hand-computed: e = 0 1 -1 1, SSE 3, mean(r) 2.5, SStot 5, sum r^2 30, range 3 */
	msk_gait_compare(r, s, 4, 1, NULL, &f);
	near(f.nmse[MSK_NMSE_VAR], 60, 1e-12, "NMSE var = 100*3/5");
	near(f.nmse[MSK_NMSE_ENERGY], 10, 1e-12, "NMSE energy = 100*3/30");
	near(f.nmse[MSK_NMSE_RANGE], 100 * 0.75 / 9, 1e-12, "NMSE range = 100*0.75/9");
	near(f.nmse[MSK_NMSE_NRMSE], 100 * sqrt(0.75) / 3, 1e-12, "NRMSE = 100*sqrt(0.75)/3");
	near(f.r2, 0.4, 1e-12, "R^2 = 1 - 3/5");
	near(f.rmse, sqrt(0.75), 1e-15, "RMSE sqrt(3/4)");
	near(f.peak, 1, 0, "peak |e| 1");
	near(f.peak_phase, 100.0 / 3, 1e-12, "peak at the first maximum, sample 1 of 0..3");
	near(msk_gait_nmse(r, s, 4, MSK_NMSE_ENERGY), 10, 1e-12, "msk_gait_nmse energy");
	ok(isnan(msk_gait_nmse(r, s, 4, 9)), "unknown kind gives NaN");

	/* sine against phase-shifted sine over whole periods: RMSE = A sqrt(1 - cos phi) */
	for (i = 0; i < 100; i++) {
		double x = 2 * PI * i / 100;
		a[i] = A * sin(x); b[i] = A * sin(x + phi);
	}
	msk_gait_compare(a, b, 100, 1, NULL, &f);
	near(f.rmse, A * sqrt(1 - cos(phi)), 1e-12, "phase-shifted sine: RMSE A sqrt(1 - cos phi)");
	near(f.r2, 2 * cos(phi) - 1, 1e-12, "phase-shifted sine: R^2 = 2 cos phi - 1");
	near(f.nmse[MSK_NMSE_VAR], 200 * (1 - cos(phi)), 1e-10, "phase-shifted sine: NMSE var 200 (1 - cos phi)");
	near(f.peak, 2 * A * sin(phi / 2), 2 * A * sin(phi / 2) * (1 - cos(PI / 100)), "peak 2 A sin(phi/2) (to the grid)");

	/* pooling: two cycles with errors +1 and +3 -> RMSE sqrt(5) */
	for (i = 0; i < 50; i++) { b[i] = a[i] + 1; b[50 + i] = a[i] + 3; }
	msk_gait_compare(a, b, 50, 2, NULL, &f);
	near(f.rmse, sqrt(5), 1e-12, "two pooled cycles, offsets 1 and 3: RMSE sqrt(5)");
	ok(f.ncyc == 2 && f.n == 50, "pooled counts");

	ok(msk_gait_compare(r, s, 0, 1, NULL, &f) == MSK_EINVAL, "n = 0 refused");
	s[2] = NAN;
	ok(msk_gait_compare(r, s, 4, 1, NULL, &f) == MSK_EINVAL, "NaN refused");
	ok(msk_gait_nmse_kind("energy") == MSK_NMSE_ENERGY && msk_gait_nmse_kind("x") < 0, "kind names");
}

static double sig(double t, double t0, double T)
{
	double p = 2 * PI * (t - t0) / T;
	return 10 * sin(p) + 3 * cos(2 * p) - 4;
}

static void cycles(void)
{
	enum { N = 193 };
	double t[N], y[N], f[N], hs[8], out[3 * 101], T = 1.2, t0 = 0.35, err = 0;
	int i, k, nhs = 0;
	for (i = 0; i < N; i++) {
		t[i] = 0.1 + i / 60.0;
		y[i] = sig(t[i], t0, T);
		/* sawtooth rising from 0 at each heel strike, 100 N per period */
		f[i] = 100 * ((t[i] - t0) / T - floor((t[i] - t0) / T));
	}
	hs[0] = t0; hs[1] = t0 + T; hs[2] = t0 + 2 * T;
	ok(msk_gait_cycles(t, y, N, hs, 3, 101, out) == 0, "two cycles of a periodic signal");
	for (i = 0; i < 2; i++)
		for (k = 0; k <= 100; k++) {
			double e = fabs(out[i * 101 + k] - sig(t0 + T * k / 100.0, t0, T));
			if (e > err) err = e;
		}
	near(err, 0, 2e-5, "normalised cycles reproduce the signal at k %% (max error)");
	ok(msk_gait_strikes(t, f, N, 20, 0.4, hs, 8, &nhs) == 0, "heel-strike detection");
	ok(nhs == 3, "three rising crossings of 20 N in 0.1..3.3 s (got %d)", nhs);
	for (i = 0; i < nhs && i < 3; i++)
		near(hs[i], t0 + 0.2 * T + i * T - (i == 0 ? 0 : 0), 1e-12, "crossing %d at t0 + 0.2 T + %d T", i, i);
	hs[0] = 0.05; hs[1] = 1;
	ok(msk_gait_cycles(t, y, N, hs, 2, 101, out) == MSK_ERANGE, "heel strike before the record refused");
	hs[0] = 1; hs[1] = 0.5;
	ok(msk_gait_cycles(t, y, N, hs, 2, 101, out) == MSK_ERANGE, "decreasing heel strikes refused");
	/* regrid: a cubic on a coarse grid is reproduced exactly by the FMM spline */
	{
		double x[11], c[11], o2[101], e2 = 0;
		for (i = 0; i < 11; i++) { x[i] = 10 * i; c[i] = 1e-4 * x[i] * x[i] * x[i] - 0.01 * x[i] * x[i] + x[i]; }
		msk_gait_regrid(x, c, 11, 0, 100, 101, o2);
		for (k = 0; k <= 100; k++) {
			double e = fabs(o2[k] - (1e-4 * k * k * k - 0.01 * k * k + k));
			if (e > e2) e2 = e;
		}
		near(e2, 0, 1e-9, "regrid reproduces a cubic");
	}
}

static void bands(void)
{
	enum { NC = 5, NPT = 101 };
	double cur[NC * NPT], m[NPT], sd[NPT], off[NC] = { -1.5, 0, 0.5, 2, 3 }, em = 0, es = 0;
	int c, k;
	/* offsets: mean 0.8, sample SD sqrt(12.3 / 4) */
	for (c = 0; c < NC; c++)
		for (k = 0; k < NPT; k++) cur[c * NPT + k] = 30 * sin(0.06 * k) + off[c];
	msk_gait_band(cur, NC, NPT, m, sd);
	for (k = 0; k < NPT; k++) {
		em = fmax(em, fabs(m[k] - 30 * sin(0.06 * k) - 0.8));
		es = fmax(es, fabs(sd[k] - sqrt(12.3 / 4)));
	}
	near(em, 0, 1e-12, "band of offset copies: mean = curve + 0.8");
	near(es, 0, 1e-12, "band of offset copies: SD = sqrt(12.3/4)");
	/* N phase-shifted sines sin(x + 2 pi c / N): mean 0, SD sqrt(N / (2 (N - 1))) */
	em = es = 0;
	for (c = 0; c < NC; c++)
		for (k = 0; k < NPT; k++) cur[c * NPT + k] = 4 * sin(2 * PI * k / 100.0 + 2 * PI * c / NC);
	msk_gait_band(cur, NC, NPT, m, sd);
	for (k = 0; k < NPT; k++) {
		em = fmax(em, fabs(m[k]));
		es = fmax(es, fabs(sd[k] - 4 * sqrt(NC / (2.0 * (NC - 1)))));
	}
	near(em, 0, 1e-12, "band of phase-shifted sines: mean 0");
	near(es, 0, 1e-12, "band of phase-shifted sines: SD 4 sqrt(N / (2 (N-1)))");
	msk_gait_band(cur, 1, NPT, m, sd);
	ok(isnan(sd[0]), "one curve: SD undefined (NaN)");
}

/* column of a shipped table as numbers */
static int colv(const msk_tab *t, const char *name, double *v)
{
	int c;
	long r;
	if ((c = msk_tab_col(t, name)) < 0) return -1;
	for (r = 0; r < t->nrow && r < 101; r++) if (msk_tab_num(t, r, c, 0, &v[r], NULL)) return -1;
	return 0;
}

static int argmax(const double *v, int lo, int hi)
{
	int k, b = lo;
	for (k = lo; k <= hi; k++) if (v[k] > v[b]) b = k;
	return b;
}

static void shipped(void)
{
	char path[1100];
	msk_tab *tn = NULL, *tm = NULL;
	double cyc[101], kn[101], km[101], hn[101], hm[101], an[101], am[101], lo, hi;
	int k, pk, pm, ok1;
	const char *side[2] = { "r", "l" };
	int s;

	snprintf(path, sizeof path, "%s/data/gait_normal.tsv", msk_sharedir());
	ok(msk_tab_read(path, &tn, NULL) == 0, "read %s", path);
	snprintf(path, sizeof path, "%s/data/gait_ms.tsv", msk_sharedir());
	ok(msk_tab_read(path, &tm, NULL) == 0, "read %s", path);
	if (!tn || !tm) { msk_tab_free(tn); msk_tab_free(tm); return; }
	ok(tn->nrow == 101 && tm->nrow == 101, "101 rows each (%ld, %ld)", tn->nrow, tm->nrow);
	ok(colv(tn, "cycle", cyc) == 0, "cycle column");
	for (ok1 = 1, k = 0; k < 101; k++) ok1 &= cyc[k] == k;
	ok(ok1, "cycle = 0, 1, ..., 100 %%");
	for (s = 0; s < 2; s++) {
		char kname[32], hname[32], aname[32];
		snprintf(kname, sizeof kname, "knee_angle_%s", side[s]);
		snprintf(hname, sizeof hname, "hip_flexion_%s", side[s]);
		snprintf(aname, sizeof aname, "ankle_angle_%s", side[s]);
		if (colv(tn, kname, kn) || colv(tm, kname, km) || colv(tn, hname, hn) || colv(tm, hname, hm) ||
		    colv(tn, aname, an) || colv(tm, aname, am)) { ok(0, "columns of side %s", side[s]); continue; }
		/* Perry & Burnfield 2010 / Winter 1991: peak knee flexion ~60-70 deg at ~70-75 % (mid swing),
		 * hip range ~40 deg (about +30 flexion to -10 extension) */
		pk = argmax(kn, 0, 100);
		ok(pk >= 60 && pk <= 80, "normal %s: knee peak in swing at %d %% (60..80)", side[s], pk);
		ok(kn[pk] >= 55 && kn[pk] <= 75, "normal %s: knee peak flexion %.2f deg (55..75)", side[s], kn[pk]);
		ok(fabs(kn[0]) < 10 && fabs(kn[100]) < 10, "normal %s: knee nearly extended at heel strike", side[s]);
		lo = hi = hn[0];
		for (k = 0; k < 101; k++) { lo = fmin(lo, hn[k]); hi = fmax(hi, hn[k]); }
		ok(hi - lo >= 35 && hi - lo <= 50, "normal %s: hip range %.2f deg (~40: 35..50)", side[s], hi - lo);
		/* PwMS: reduced and delayed knee flexion in swing, reduced ROM, less plantarflexion */
		pm = argmax(km, 0, 100);
		ok(km[pm] < kn[pk] - 5, "ms %s: knee peak %.2f < normal %.2f - 5", side[s], km[pm], kn[pk]);
		ok(pm > pk, "ms %s: knee peak later (%d %% > %d %%)", side[s], pm, pk);
		{
			double mn = 1e9, mm = 1e9, rn, rm, l2 = 1e9, h2 = -1e9;
			for (k = 50; k <= 75; k++) { mn = fmin(mn, an[k]); mm = fmin(mm, am[k]); }
			ok(mm > mn + 1, "ms %s: push-off plantarflexion reduced (min %.2f > %.2f + 1)", side[s], mm, mn);
			for (k = 0; k < 101; k++) { l2 = fmin(l2, hm[k]); h2 = fmax(h2, hm[k]); }
			rn = hi - lo; rm = h2 - l2;
			ok(rm < rn, "ms %s: hip range %.2f < normal %.2f", side[s], rm, rn);
		}
	}
	msk_tab_free(tn); msk_tab_free(tm);
}


/* ---- static optimisation: closed forms ---- */
static void so_closed(void)
{
	/* one dof, two muscles per frame: min w1 a1^2 + w2 a2^2 s.t. r1 a1 + r2 a2 = M.
	 * Unbounded: a_i = M (r_i / w_i) / sum(r_k^2 / w_k). */
	enum { NF = 6 };
	double A[NF * 2] = { 1, 2,   1, 2,   1, 2,   1, -1,   3, 1,   0.5, 0.25 };
	double b[NF] = { 2, 2.5, 2.8, 1, -2, 0.3 };
	double w[2] = { 1, 1 }, lo[2] = { 0, 0 }, hi[2] = { 1, 1 }, x[NF * 2];
	double want[NF * 2] = {
		0.4, 0.8,        /* 2 (1,2)/5 */
		0.5, 1.0,        /* exactly at the upper bound */
		0.8, 1.0,        /* (0.56, 1.12) -> a2 = 1, a1 = 2.8 - 2 */
		1.0, 0.0,        /* (0.5, -0.5) -> a2 = 0, a1 = 1 */
		0.0, 0.0,        /* M < 0 with r > 0: infeasible, both at 0 */
		0.48, 0.24       /* 0.3 (0.5, 0.25) / 0.3125 */
	};
	msk_so_info inf;
	msk_err e;
	int i, rc;
	rc = msk_so_solve(NF, 1, 2, A, b, w, lo, hi, x, &inf, &e);
	ok(rc == 0, "so: solve ok (rc %d)", rc);
	for (i = 0; i < NF * 2; i++) near(x[i], want[i], 1e-9, "so: frame %d a%d", i / 2, i % 2 + 1);
	ok(inf.converged, "so: KKT conditions met after %d solves", inf.iter);
	near(inf.resid, 1, 1e-9, "so: the infeasible frame leaves |A a - b| / |b| = 1");
	/* weights: w = (1, 4), r = (1, 1): a = M (0.8, 0.2) */
	{
		double A2[2] = { 1, 1 }, b2[1] = { 0.5 }, w2[2] = { 1, 4 }, x2[2];
		rc = msk_so_solve(1, 1, 2, A2, b2, w2, lo, hi, x2, &inf, &e);
		near(x2[0], 0.4, 1e-12, "so weighted: a1 = 0.8 M");
		near(x2[1], 0.1, 1e-12, "so weighted: a2 = 0.2 M");
	}
	/* many frames, 2 dofs, 3 unbounded variables: a = A'(A A')^-1 b per frame */
	{
		enum { N = 300 };
		double *AA = malloc(sizeof(double) * N * 6), *bb = malloc(sizeof(double) * N * 2), *xx = malloc(sizeof(double) * N * 3);
		double w3[3] = { 1, 1, 1 }, l3[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL }, h3[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, err = 0;
		unsigned s = 12345;
		int f, k;
		for (i = 0; i < N * 6; i++) { s = s * 1103515245u + 12345u; AA[i] = ((s >> 8) % 20001) / 100.0 - 100; }
		for (i = 0; i < N * 2; i++) { s = s * 1103515245u + 12345u; bb[i] = ((s >> 8) % 20001) / 100.0 - 100; }
		rc = msk_so_solve(N, 2, 3, AA, bb, w3, l3, h3, xx, &inf, &e);
		ok(rc == 0 && inf.iter == 1, "so: %d frames x 2 dofs x 3 variables, one sparse solve (rc %d, %d solves)", N, rc, inf.iter);
		for (f = 0; f < N; f++) {
			const double *r0 = AA + f * 6, *r1 = r0 + 3;
			double g00 = 0, g01 = 0, g11 = 0, det, l0, l1;
			for (k = 0; k < 3; k++) { g00 += r0[k] * r0[k]; g01 += r0[k] * r1[k]; g11 += r1[k] * r1[k]; }
			det = g00 * g11 - g01 * g01;
			l0 = (g11 * bb[2 * f] - g01 * bb[2 * f + 1]) / det;
			l1 = (-g01 * bb[2 * f] + g00 * bb[2 * f + 1]) / det;
			for (k = 0; k < 3; k++) {
				double d = fabs(xx[f * 3 + k] - (r0[k] * l0 + r1[k] * l1));
				if (d > err) err = d;
			}
		}
		ok(err < 1e-9, "so: all frames equal the closed-form minimum-norm solution (max error %.3g)", err);
		free(AA); free(bb); free(xx);
	}
	rc = msk_so_solve(1, 1, 2, A, b, w, hi, lo, x, &inf, &e);
	ok(rc == MSK_EINVAL, "so: lo > hi refused");
}

static msk_model *open_default(void)
{
	msk_model *m = NULL;
	msk_err e;
	if (msk_model_open("default", &m, &e)) { ok(0, "open the default model: %s", e.msg); return NULL; }
	return m;
}

static const char *const DOFS[3] = { "hip_flexion_r", "knee_angle_r", "ankle_angle_r" };

/* ---- static optimisation on the real model, normal gait ---- */
static void so_model(void)
{
	msk_model *m = open_default();
	msk_tab *t = NULL;
	msk_err e;
	msk_fit *F = NULL;
	msk_fit_opts o;
	msk_so_info inf;
	const double *act;
	double ref[MSK_GAIT_NPTS * 3], got[3], want[3];
	int f, j, i, rc, bad = 0;
	char path[1200];
	if (!m) return;
	snprintf(path, sizeof path, "%s/data/gait_normal.tsv", msk_sharedir());
	if (msk_tab_read(path, &t, &e)) { ok(0, "read %s", path); msk_model_free(m); return; }
	for (j = 0; j < 3; j++) {
		int c = msk_tab_col(t, DOFS[j]);
		for (f = 0; f < MSK_GAIT_NPTS; f++) { double v = 0; msk_tab_num(t, f, c, 0, &v, &e); ref[f * 3 + j] = v * PI / 180; }
	}
	msk_fit_opts_default(&o);
	rc = msk_fit_new(m, 3, DOFS, MSK_GAIT_NPTS, ref, NULL, &o, &F, &e);
	ok(rc == 0, "fit setup on gait_normal (rc %d %s)", rc, rc ? e.msg : "");
	if (!rc) {
		msk_fit_so(F, NULL, NULL, &act, &inf);
		ok(inf.converged, "so on the model: KKT conditions met (%d solves)", inf.iter);
		for (f = 0; f < MSK_GAIT_NPTS; f += 25) {
			msk_fit_so_balance(F, f, got, want);
			for (j = 0; j < 3; j++)
				ok(fabs(got[j] - want[j]) <= 1e-6 * fabs(want[j]) + 1e-9, "so frame %d %s: moment balance %.9g = %.9g N m",
				   f, DOFS[j], got[j], want[j]);
		}
		for (f = 0; f < MSK_GAIT_NPTS; f++)
			for (i = 0; i < m->nmus; i++) if (!(act[f * m->nmus + i] >= 0 && act[f * m->nmus + i] <= 1)) bad++;
		ok(bad == 0, "so: all activations in [0, 1] (%d outside)", bad);
	}
	msk_fit_free(F);
	msk_tab_free(t);
	msk_model_free(m);
}

/* ---- inverse dynamics: static postures (gravity: tau = dV/dq) and a passive
 * swing simulated by msk_sim (tau = ligament moments, as applied by ODE) ---- */
static double potential(const msk_model *m, const double *q)
{
	msk_pose *P = malloc(sizeof(msk_pose) * (size_t)m->nbody);
	double V = 0, x[3];
	int b, k;
	msk_kin_poses(m, q, P);
	for (b = 1; b < m->nbody; b++) {
		msk_pose_apply(&P[b], m->body[b].com, x);
		for (k = 0; k < 3; k++) V -= m->body[b].mass * m->gravity[k] * x[k];
	}
	free(P);
	return V;
}


/* kinetic + potential energy at time t of the test trajectory (poses only) */
static void traj(const msk_model *m, const double *off, const double *amp, double T, double t, double *q)
{
	int j;
	msk_model_default_q(m, q);
	for (j = 0; j < 3; j++) {
		double p = t / T;
		q[msk_model_coord(m, DOFS[j])] = off[j] + amp[j] * (j == 1 ? 0.5 * (1 - cos(2 * PI * p)) : sin(2 * PI * (j + 1) * p));
	}
	msk_model_couple(m, q);
}

static double energy(const msk_model *m, const double *off, const double *amp, double T, double t)
{
	double *q = malloc(sizeof(double) * (size_t)m->ncoord), E, e = 1e-5;
	msk_pose *P = malloc(sizeof(msk_pose) * (size_t)m->nbody * 2);
	int b, i, k;
	traj(m, off, amp, T, t, q);
	E = potential(m, q);
	traj(m, off, amp, T, t + e, q); msk_kin_poses(m, q, P);
	traj(m, off, amp, T, t - e, q); msk_kin_poses(m, q, P + m->nbody);
	for (b = 1; b < m->nbody; b++) {
		const msk_body *B = &m->body[b];
		double xa[3], xb[3], v[3], A[9], w[3], Ib[9], R[9], Iw[3];
		msk_pose_apply(&P[b], B->com, xa);
		msk_pose_apply(&P[m->nbody + b], B->com, xb);
		for (k = 0; k < 3; k++) { v[k] = (xa[k] - xb[k]) / (2 * e); E += 0.5 * B->mass * v[k] * v[k]; }
		/* body-frame angular velocity: vee(Rb' Ra) / (2e) ... via R' dR/dt */
		for (i = 0; i < 3; i++)
			for (k = 0; k < 3; k++) {
				int l;
				double s = 0;
				for (l = 0; l < 3; l++) s += P[m->nbody + b].R[3 * l + i] * P[b].R[3 * l + k];
				A[3 * i + k] = s;
			}
		w[0] = (A[7] - A[5]) / (4 * e); w[1] = (A[2] - A[6]) / (4 * e); w[2] = (A[3] - A[1]) / (4 * e);
		Ib[0] = B->inertia[0]; Ib[4] = B->inertia[1]; Ib[8] = B->inertia[2];
		Ib[1] = Ib[3] = B->inertia[3]; Ib[2] = Ib[6] = B->inertia[4]; Ib[5] = Ib[7] = B->inertia[5];
		(void)R;
		for (i = 0; i < 3; i++) Iw[i] = Ib[3 * i] * w[0] + Ib[3 * i + 1] * w[1] + Ib[3 * i + 2] * w[2];
		E += 0.5 * (w[0] * Iw[0] + w[1] * Iw[1] + w[2] * Iw[2]);
	}
	free(q); free(P);
	return E;
}

static void id_checks(void)
{
	msk_model *m = open_default();
	msk_fit *F = NULL;
	msk_fit_opts o;
	msk_err e;
	const double *tau;
	double ref[21 * 3], qs[3] = { 0.5, 0.7, -0.1 };
	double *q, *qa;
	int f, j, rc, c;
	if (!m) return;
	q = malloc(sizeof(double) * (size_t)m->ncoord * 2); qa = q + m->ncoord;
	for (f = 0; f < 21; f++) for (j = 0; j < 3; j++) ref[f * 3 + j] = qs[j];
	msk_fit_opts_default(&o);
	o.harmonics = 2;
	rc = msk_fit_new(m, 3, DOFS, 21, ref, NULL, &o, &F, &e);
	ok(rc == 0, "fit setup on a static posture");
	if (!rc) {
		msk_fit_so(F, &tau, NULL, NULL, NULL);
		msk_model_default_q(m, q);
		for (j = 0; j < 3; j++) q[msk_model_coord(m, DOFS[j])] = qs[j];
		for (j = 0; j < 3; j++) {
			double h = 1e-5, dV;
			c = msk_model_coord(m, DOFS[j]);
			memcpy(qa, q, sizeof(double) * (size_t)m->ncoord); qa[c] += h; msk_model_couple(m, qa);
			dV = potential(m, qa);
			memcpy(qa, q, sizeof(double) * (size_t)m->ncoord); qa[c] -= h; msk_model_couple(m, qa);
			dV = (dV - potential(m, qa)) / (2 * h);
			near(tau[10 * 3 + j], dV, 1e-5 * (1 + fabs(dV)), "id static %s: tau = dV/dq (gravity) %.6g N m", DOFS[j], dV);
		}
	}
	msk_fit_free(F); F = NULL;
	/* a moving posture: tau . qd = dE/dt (power balance), E = kinetic +
	 * potential energy of the bodies from the poses alone */
	{
		double T = 1.0, amp[3] = { 0.5, 0.6, 0.3 }, off[3] = { 0.1, 0.7, 0.0 }, maxd = 0, maxp = 0;
		double ref2[101 * 3];
		for (f = 0; f < 101; f++)
			for (j = 0; j < 3; j++) {
				double p = f / 100.0;
				ref2[f * 3 + j] = off[j] + amp[j] * (j == 1 ? 0.5 * (1 - cos(2 * PI * p)) : sin(2 * PI * (j + 1) * p));
			}
		o.cycle = T;
		o.harmonics = 8;         /* the curves are a few harmonics: represented exactly */
		rc = msk_fit_new(m, 3, DOFS, 101, ref2, NULL, &o, &F, &e);
		ok(rc == 0, "fit setup on a moving posture");
		if (!rc) {
			msk_fit_so(F, &tau, NULL, NULL, NULL);
			for (f = 1; f < 100; f++) {
				double t0 = T * f / 100, dt = 1e-4, E[2], pw = 0;
				int s2;
				for (s2 = 0; s2 < 2; s2++) E[s2] = energy(m, off, amp, T, t0 + (s2 ? dt : -dt));
				for (j = 0; j < 3; j++) {
					double p = t0 / T, qd = amp[j] * (j == 1 ? 0.5 * 2 * PI * sin(2 * PI * p) : 2 * PI * (j + 1) * cos(2 * PI * (j + 1) * p)) / T;
					pw += tau[f * 3 + j] * qd;
				}
				if (fabs(pw - (E[1] - E[0]) / (2 * dt)) > maxd) maxd = fabs(pw - (E[1] - E[0]) / (2 * dt));
				if (fabs(pw) > maxp) maxp = fabs(pw);
			}
			ok(maxd < 1e-4 * maxp, "id power balance: max |tau.qd - dE/dt| = %.3g W (max power %.3g W)", maxd, maxp);
		}
	}
	msk_fit_free(F);
	msk_model_free(m);
	free(q);
}

/* ---- NLopt fit with a known optimum: the constant excitation of the knee
 * flexors (Table 7 group) that produced a knee trajectory is recovered.
 * (Not the extensors: with the hip locked the femur is static, and
 * lib/sim.c drops the virtual-work torque of forces on the patella, a body
 * driven by the knee, when its host body is static: the quadriceps then
 * have no effect.) ---- */
static void fit_known(void)
{
	msk_model *m = open_default();
	msk_fit *F = NULL;
	msk_fit_opts o;
	msk_fit_result r;
	msk_err e;
	const char *dof[1] = { "knee_angle_r" };
	double ref[31], target[31], x[1], xt[1] = { 0.4 }, rm[1], c;
	int f, rc, failed = 0;
	if (!m) return;
	for (f = 0; f < 31; f++) ref[f] = 0.5;
	msk_fit_opts_default(&o);
	o.cycle = 0.3; o.nodes = 1; o.groups = "knee-flexion_r"; o.so = 0; o.bound = 1; o.effort = 0;
	o.harmonics = 2; o.maxeval = 80; o.global = 8; o.starts = 1; o.xtol = 1e-7; o.ftol = 1e-12; o.accept = 0;
	rc = msk_fit_new(m, 1, dof, 31, ref, NULL, &o, &F, &e);
	ok(rc == 0 && msk_fit_nparams(F) == 1, "tiny fit: setup, one parameter (rc %d %s)", rc, rc ? e.msg : "");
	if (rc) { msk_model_free(m); return; }
	c = msk_fit_eval(F, xt, target, rm, &failed, &e);
	ok(!failed && fabs(target[30] - target[0]) > 30 * PI / 180, "tiny fit: hamstring excitation 0.4 flexes the knee by %.1f deg in 0.3 s",
	   (target[30] - target[0]) * 180 / PI);
	msk_fit_set_target(F, target);
	x[0] = 0;
	rc = msk_fit_run(F, x, &r, &e);
	/* the cost is a smooth function of x with its minimum 0 at 0.4, where the
	 * knee angle changes by ~2 deg per 0.01 of excitation: x within 1e-3
	 * means the curves agree to ~0.1 deg, far above the solver's xtol */
	ok(rc == 0 && r.converged, "tiny fit: converged (rc %d, %d evaluations)", rc, r.nevals);
	near(x[0], 0.4, 1e-3, "tiny fit: recovers the excitation 0.4");
	ok(r.rmse[0] < 0.05, "tiny fit: knee rmse %.4f deg < 0.05", r.rmse[0]);
	/* not enough evaluations and no acceptance: MSK_ECONVERGE, best point kept */
	msk_fit_free(F); F = NULL;
	o.maxeval = 3; o.global = 0;
	rc = msk_fit_new(m, 1, dof, 31, ref, NULL, &o, &F, &e);
	if (!rc) {
		msk_fit_set_target(F, target);
		x[0] = 0;
		rc = msk_fit_run(F, x, &r, &e);
		ok(rc == MSK_ECONVERGE && !r.converged && r.nevals == 3, "tiny fit, 3 evaluations: not converged (rc %d, %d evaluations)", rc, r.nevals);
		c = msk_fit_eval(F, x, NULL, rm, &failed, &e);
		near(c, r.cost, 1e-12, "tiny fit: the best point found is returned");
		ok(r.cost < r.cost0, "tiny fit: better than the start (%.4g < %.4g)", r.cost, r.cost0);
	}
	msk_fit_free(F);
	msk_model_free(m);
}

/* linear cycle cutting: exact on a linear record, tau and two columns */
static void cycles_linear(void)
{
	double t[11], y[22], hs[3] = { 1.0, 4.0, 9.0 }, tau[2 * 5], out[2 * 5 * 2];
	int k, c, bad = 0;
	for (k = 0; k <= 10; k++) { t[k] = k; y[2 * k] = 2 * t[k] + 1; y[2 * k + 1] = -t[k]; }
	ok(msk_gait_cycles_linear(t, y, 11, 2, hs, 3, 5, tau, out) == 0, "cycles_linear: two cycles of 5 points");
	for (c = 0; c < 2; c++)
		for (k = 0; k < 5; k++) {
			double tt = hs[c] + k / 4.0 * (hs[c + 1] - hs[c]), *o = out + (c * 5 + k) * 2;
			if (fabs(tau[c * 5 + k] - tt) > 1e-15 || fabs(o[0] - (2 * tt + 1)) > 1e-13 || fabs(o[1] + tt) > 1e-13) bad = 1;
		}
	ok(!bad, "cycles_linear: tau = hs + k/4 (hs' - hs), y = 2 tau + 1 and -tau exactly");
	hs[2] = 10.5;
	ok(msk_gait_cycles_linear(t, y, 11, 2, hs, 3, 5, tau, out) == MSK_ERANGE, "cycles_linear: a strike after the record: MSK_ERANGE");
	hs[2] = 3.0;
	ok(msk_gait_cycles_linear(t, y, 11, 2, hs, 3, 5, NULL, out) == MSK_ERANGE, "cycles_linear: strikes not increasing: MSK_ERANGE");
}

int main(void)
{
	cycles_linear();
	closed_forms();
	cycles();
	bands();
	shipped();
	so_closed();
	so_model();
	id_checks();
	fit_known();
	return tap_done();
}
