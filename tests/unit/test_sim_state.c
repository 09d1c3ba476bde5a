/* test_sim_state -- lib/sim_state.c: a saved simulation state restored
 * (into the same simulation after it has run on, and into a second one)
 * continues bit for bit as the original did, in the default and the fast
 * mode, with the free pelvis too; states of another mode, truncated or
 * damaged states and short buffers are refused with a message. */
#include "msk.h"
#include "msk_sim.h"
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

int main(void)
{
	msk_model *m = NULL;
	msk_err err;
	if (msk_model_open("default", &m, &err)) { printf("# cannot open the default model: %s\n", err.msg); ok(0, "default model"); return tap_done(); }
	check_mode(m, 0, 0);
	check_mode(m, 1, 0);
	check_mode(m, 0, 1);
	check_other_mode(m);
	msk_model_free(m);
	return tap_done();
}
