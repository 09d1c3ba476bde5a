/* SPDX-License-Identifier: BSD-2-Clause */
/* test_sim_state -- lib/sim_state.c: a saved simulation state restored
 * (into the same simulation after it has run on, and into a second one)
 * continues bit for bit as the original did, in the default and the fast
 * mode, with the free pelvis too, and with the feet on the ground (contact,
 * ankle torques): there the ground reactions, sphere forces and applied
 * torques read right after a restore are the saved ones, bit for bit;
 * states of another mode, truncated or damaged states and short buffers
 * are refused with a message. */
#include "msk.h"
#include "msk_sim.h"
#include "msk_contact.h"
#include "tap.h"

#include <stdlib.h>
#include <string.h>

/* pulse-like excitations: muscle i on for 40 % of a 0.2 s period */
static void exc(const msk_model *m, long k, double h, double *u)
{
	int i;
	for (i = 0; i < m->nmus; i++) u[i] = fmod(k * h + 0.01 * i, 0.2) < 0.08 ? 0.7 : 0.05;
}

static void run(msk_sim *s, const msk_model *m, long k0, long n, double h, double *u, double *trace)
{
	msk_err e;
	long k;
	for (k = 0; k < n; k++) {
		exc(m, k0 + k, h, u);
		msk_sim_set_excitation(s, u);
		if (msk_sim_step(s, &e)) { printf("# step: %s\n", e.msg); return; }
		memcpy(trace + k * 2 * m->ncoord, msk_sim_q(s), sizeof(double) * (size_t)m->ncoord);
		memcpy(trace + k * 2 * m->ncoord + m->ncoord, msk_sim_qd(s), sizeof(double) * (size_t)m->ncoord);
	}
}

static void check_mode(const msk_model *m, int fast, int free_pelvis)
{
	msk_sim_opts o;
	msk_sim *s = NULL, *s2 = NULL;
	msk_err e;
	double h = fast ? MSK_SIM_FAST_STEP : MSK_SIM_STEP;
	long n0 = (long)(0.2 / h), n = (long)(0.2 / h);
	size_t N, tn = (size_t)n * 2 * (size_t)m->ncoord;
	double *u = calloc((size_t)m->nmus, sizeof(double)), *a = malloc(sizeof(double) * tn), *b = malloc(sizeof(double) * tn), *c = malloc(sizeof(double) * tn);
	unsigned char *st;
	const char *mode = fast ? "fast" : free_pelvis ? "default, free pelvis" : "default";
	msk_sim_opts_default(&o);
	o.fast = fast; o.step = h; o.free_pelvis = free_pelvis;
	if (msk_sim_new(m, &o, &s, &e) || msk_sim_start(s, u, &e) || msk_sim_new(m, &o, &s2, &e) || msk_sim_start(s2, u, &e)) {
		ok(0, "%s: simulation: %s", mode, e.msg);
		return;
	}
	run(s, m, 0, n0, h, u, a);
	N = msk_sim_state_size(s);
	st = malloc(N);
	ok(msk_sim_state_save(s, st, N, &e) == 0, "%s: state saved (%zu bytes)", mode, N);
	run(s, m, n0, n, h, u, a);
	ok(msk_sim_state_restore(s, st, N, &e) == 0, "%s: restored into itself after %ld more steps", mode, n);
	run(s, m, n0, n, h, u, b);
	ok(!memcmp(a, b, sizeof(double) * tn), "%s: %ld steps after the restore bit for bit those after the save", mode, n);
	ok(msk_sim_state_restore(s2, st, N, &e) == 0, "%s: restored into a second simulation", mode);
	run(s2, m, n0, n, h, u, c);
	ok(!memcmp(a, c, sizeof(double) * tn), "%s: the second simulation continues bit for bit", mode);
	ok(msk_sim_state_save(s, st, N - 1, &e) == MSK_EINVAL && strstr(e.msg, "needed"), "%s: short buffer refused: %s", mode, e.msg);
	ok(msk_sim_state_restore(s, st, N - 8, &e) == MSK_EINVAL, "%s: truncated state refused: %s", mode, e.msg);
	st[0] ^= 0xff;
	ok(msk_sim_state_restore(s, st, N, &e) == MSK_EINVAL && strstr(e.msg, "magic"), "%s: damaged state refused: %s", mode, e.msg);
	free(st); free(u); free(a); free(b); free(c);
	msk_sim_free(s); msk_sim_free(s2);
}

static void check_other_mode(const msk_model *m)
{
	msk_sim_opts o;
	msk_sim *d = NULL, *f = NULL;
	msk_err e;
	double *u = calloc((size_t)m->nmus, sizeof(double));
	unsigned char *st;
	size_t N;
	msk_sim_opts_default(&o);
	if (msk_sim_new(m, &o, &d, &e)) { ok(0, "default: %s", e.msg); return; }
	o.fast = 1; o.step = MSK_SIM_FAST_STEP;
	if (msk_sim_new(m, &o, &f, &e)) { ok(0, "fast: %s", e.msg); return; }
	N = msk_sim_state_size(f);
	st = malloc(N);
	msk_sim_state_save(f, st, N, &e);
	ok(msk_sim_state_restore(d, st, N, &e) == MSK_EINVAL && strstr(e.msg, "another model or mode"), "a fast-mode state into the default mode refused: %s", e.msg);
	free(st); free(u);
	msk_sim_free(d); msk_sim_free(f);
}

/* the outputs of contact and torques after the last step: both feet's
 * ground reactions, every sphere's force and point, the applied torques */
static size_t ct_outputs(const msk_sim *s, const msk_model *m, double *o)
{
	size_t n = 0;
	int i, side;
	for (side = 0; side < 2; side++) {
		double F[3], P[3], T;
		msk_sim_grf(s, side ? 'l' : 'r', F, P, &T);
		memcpy(o + n, F, sizeof F); memcpy(o + n + 3, P, sizeof P); o[n + 6] = T;
		n += 7;
	}
	for (i = 0; i < msk_sim_nsphere(s); i++) {
		double x[3], f[3], fn;
		msk_sim_sphere(s, i, x, f, &fn);
		memcpy(o + n, x, sizeof x); memcpy(o + n + 3, f, sizeof f); o[n + 6] = fn;
		n += 7;
	}
	memcpy(o + n, msk_sim_torque(s), sizeof(double) * (size_t)m->ncoord);
	return n + (size_t)m->ncoord;
}

/* standing: free pelvis on a level floor 1 cm below the spheres' lowest
 * point, knees and ankles at 22 deg, every joint locked but the ankles,
 * which a PD torque holds against their stops' and gravity's moments */
static void check_contact(const msk_model *m0)
{
	msk_model *m = NULL;
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_scene *sc = msk_scene_new();
	msk_err e;
	double *q0 = calloc((size_t)m0->ncoord, sizeof(double)), *u = calloc((size_t)m0->nmus, sizeof(double));
	double *tau = calloc((size_t)m0->ncoord, sizeof(double)), low = 1e9, p0[3] = { 0, -1, 0 };
	/* m0: the default model, for the sizes; m: this test's copy, its joints locked */
	double oa[4096], ob[4096], *a, *b;
	int i, c, ar = msk_model_coord(m0, "ankle_angle_r"), al = msk_model_coord(m0, "ankle_angle_l");
	long k, n = 300;
	size_t no = 0, N = 0, tn;
	unsigned char *st = NULL;
	if (msk_model_open("default", &m, &e) || !sc || !q0 || !u || !tau || ar < 0 || al < 0) { ok(0, "contact: set-up"); return; }
	msk_model_default_q(m, q0);
	for (c = 0; c < m->ncoord; c++) {
		const char *nm = m->coord[c].name;
		if (!strncmp(nm, "knee_angle_", 11) || !strncmp(nm, "ankle_angle_", 12)) q0[c] = 22 * MSK_RAD_PER_DEG;
		if (m->coord[c].indep < 0 && c != ar && c != al) { m->coord[c].locked = 1; m->coord[c].def = q0[c]; }
	}
	msk_scene_set_floor(sc, p0, 0, 0);
	msk_sim_opts_default(&o);
	o.free_pelvis = 1; o.q0 = q0; o.scene = sc;
	if (msk_sim_new(m, &o, &s, &e)) { ok(0, "contact: %s", e.msg); return; }
	for (i = 0; i < msk_sim_nsphere(s); i++) {
		double x[3], f[3], fn;
		msk_sim_sphere(s, i, x, f, &fn);
		if (x[1] < low) low = x[1];
	}
	msk_sim_free(s);
	p0[1] = low - 0.01;
	msk_scene_set_floor(sc, p0, 0, 0);
	if (msk_sim_new(m, &o, &s, &e) || msk_sim_start(s, u, &e)) { ok(0, "contact: %s", e.msg); return; }
	tn = (size_t)n * 2 * (size_t)m->ncoord;
	a = malloc(sizeof(double) * tn); b = malloc(sizeof(double) * tn);
	for (k = 0; k < 2 * n + 1; k++) {
		if (k == n) {
			N = msk_sim_state_size(s);
			st = malloc(N);
			ok(st && msk_sim_state_save(s, st, N, &e) == 0, "contact: state saved at %.3f s (%zu bytes)", msk_sim_time(s), N);
			no = ct_outputs(s, m, oa);
		}
		if (k < 2 * n) {
			for (c = 0; c < 2; c++) {
				int q = c ? al : ar;
				tau[q] = 300 * (22 * MSK_RAD_PER_DEG - msk_sim_q(s)[q]) - 20 * msk_sim_qd(s)[q];
			}
			msk_sim_set_torque(s, tau, &e);
			msk_sim_step(s, &e);
			if (k >= n) {
				memcpy(a + (k - n) * 2 * m->ncoord, msk_sim_q(s), sizeof(double) * (size_t)m->ncoord);
				memcpy(a + (k - n) * 2 * m->ncoord + m->ncoord, msk_sim_qd(s), sizeof(double) * (size_t)m->ncoord);
			}
		}
	}
	ok(msk_sim_state_restore(s, st, N, &e) == 0, "contact: restored after %ld more steps", n);
	ok(ct_outputs(s, m, ob) == no && !memcmp(oa, ob, sizeof(double) * no) && oa[1] > 100 && oa[8] > 100,
	   "contact: ground reactions (right %.6g N, left %.6g N vertical), %d spheres, torques right after the restore: the saved ones bit for bit",
	   oa[1], oa[8], msk_sim_nsphere(s));
	for (k = 0; k < n; k++) {
		for (c = 0; c < 2; c++) {
			int q = c ? al : ar;
			tau[q] = 300 * (22 * MSK_RAD_PER_DEG - msk_sim_q(s)[q]) - 20 * msk_sim_qd(s)[q];
		}
		msk_sim_set_torque(s, tau, &e);
		msk_sim_step(s, &e);
		memcpy(b + k * 2 * m->ncoord, msk_sim_q(s), sizeof(double) * (size_t)m->ncoord);
		memcpy(b + k * 2 * m->ncoord + m->ncoord, msk_sim_qd(s), sizeof(double) * (size_t)m->ncoord);
	}
	ok(!memcmp(a, b, sizeof(double) * tn), "contact: %ld steps after the restore bit for bit those after the save", n);
	free(st); free(a); free(b); free(q0); free(u); free(tau);
	msk_sim_free(s);
	msk_scene_free(sc);
	msk_model_free(m);
}

int main(void)
{
	msk_model *m = NULL;
	msk_err err;
	if (msk_model_open("default", &m, &err)) { printf("# cannot open the default model: %s\n", err.msg); ok(0, "default model"); return tap_done(); }
	check_mode(m, 0, 0);
	check_mode(m, 1, 0);
	check_mode(m, 0, 1);
	check_other_mode(m);
	check_contact(m);
	msk_model_free(m);
	return tap_done();
}
