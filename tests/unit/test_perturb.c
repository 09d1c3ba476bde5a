/* SPDX-License-Identifier: BSD-2-Clause */
/* test_perturb.c -- the seeded stream (msk_rng, lib/util.c) and the muscle
 * parameter perturbation of Monte Carlo studies (msk_model_perturb,
 * lib/perturb.c): reference values of splitmix64, the moments of the normal
 * draws, and the factors' distribution, symmetry and reproducibility. */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>

/* the compiled default model (share/models/default.msk) */
static msk_model *load(void)
{
	msk_model *m = NULL;
	return msk_model_open("default", &m, NULL) ? NULL : m;
}

static int distinct_base(const msk_model *m, int i)
{
	int j;
	if (m->mus[i].placeholder) return 0;
	for (j = 0; j < i; j++)
		if (!m->mus[j].placeholder && !strcmp(m->mus[j].base, m->mus[i].base)) return 0;
	return 1;
}

int main(void)
{
	msk_rng r;
	msk_model *m0 = load(), *m = NULL;
	msk_perturb p = { 1, 0.1, 0.1, 0.1 };
	msk_msgs w = { 0 };
	msk_err err;
	double s = 0, s2 = 0, fmin = 10, fmax = 0, x;
	long n = 0, i, k, big = 0;
	int seed, same = 1, sym = 1, zero = 1, indep = 1;

	/* splitmix64's published reference stream for seed 0 (Vigna's splitmix64.c) */
	msk_rng_seed(&r, 0);
	ok(msk_rng_next(&r) == 0xe220a8397b1dcdafULL, "splitmix64 seed 0: first value");
	ok(msk_rng_next(&r) == 0x6e789e6aa1b965f4ULL, "splitmix64 seed 0: second value");
	ok(msk_rng_next(&r) == 0x06c45d188009454fULL, "splitmix64 seed 0: third value");
	/* 200000 normals: mean 0 (SE 0.0022), variance 1 (SE 0.0032), the
	 * share beyond 3 SD 0.27 % (2 * (1 - Phi(3)) = 0.0026998; SE 0.012 %) */
	msk_rng_seed(&r, 42);
	for (i = 0; i < 200000; i++) {
		x = msk_rng_normal(&r);
		s += x; s2 += x * x; big += fabs(x) > 3;
		x = msk_rng_uniform(&r);
		if (!(x > 0 && x < 1)) zero = 0;
	}
	near(s / 200000, 0, 0.01, "normal draws: mean");
	near(s2 / 200000 - (s / 200000) * (s / 200000), 1, 0.015, "normal draws: variance");
	near(big / 200000.0, 0.0026998, 0.0006, "normal draws: share beyond 3 SD");
	ok(zero, "uniform draws inside (0, 1)");

	if (!m0) { ok(0, "default model builds"); return tap_done(); }
	/* factors over 40 seeds, one per muscle base name: mean 1, SD that of a
	 * normal truncated at 3 SD: 0.1 * 0.98658 (SE of the SD ~0.0011) */
	s = s2 = 0;
	for (seed = 1; seed <= 40; seed++) {
		msk_model_free(m);
		m = load();
		p.seed = (unsigned long long)seed;
		if (msk_model_perturb(m, &p, &w, &err)) { ok(0, "perturb seed %d: %s", seed, err.msg); break; }
		for (i = 0; i < m->nmus; i++) {
			double f[3] = { m->mus[i].f0 / m0->mus[i].f0, m->mus[i].lopt / m0->mus[i].lopt,
			                m->mus[i].lts / m0->mus[i].lts };
			/* the other leg's muscle of the same name has the same values */
			for (k = 0; k < m->nmus; k++)
				if (k != i && !strcmp(m->mus[k].base, m->mus[i].base) &&
				    (m->mus[k].f0 != m->mus[i].f0 || m->mus[k].lopt != m->mus[i].lopt || m->mus[k].lts != m->mus[i].lts))
					sym = 0;
			if (!distinct_base(m, i)) continue;
			for (k = 0; k < 3; k++) {
				s += f[k]; s2 += f[k] * f[k]; n++;
				if (f[k] < fmin) fmin = f[k];
				if (f[k] > fmax) fmax = f[k];
			}
		}
	}
	ok(n == 40 * 3 * 44, "%ld factors drawn (40 seeds x 44 muscles x 3)", n);
	near(s / n, 1, 0.004, "factors: mean");
	near(sqrt(s2 / n - (s / n) * (s / n)), 0.1 * 0.98658, 0.004, "factors: SD (normal truncated at 3 SD)");
	ok(fmin >= 0.7 && fmax <= 1.3 && fmin < 0.8 && fmax > 1.2, "factors within 1 -+ 3 SD and spread: %.4f .. %.4f", fmin, fmax);
	ok(sym, "left and right muscles of a name get the same factors");
	ok(msk_model_check(m, 1, &w) == 0, "a perturbed model passes the strict model check (mirror symmetry)");
	msk_msgs_clear(&w);

	/* the same seed gives the same numbers, bit for bit; another, others */
	{
		msk_model *a = load(), *b = load(), *c = load();
		msk_perturb q = p;
		q.seed = 12345;
		msk_model_perturb(a, &q, NULL, NULL);
		msk_model_perturb(b, &q, NULL, NULL);
		q.seed = 12346;
		msk_model_perturb(c, &q, NULL, NULL);
		for (i = 0; i < a->nmus; i++)
			if (memcmp(&a->mus[i], &b->mus[i], sizeof a->mus[i])) same = 0;
		ok(same, "seed 12345 twice: the same muscles bit for bit");
		ok(a->mus[0].f0 != c->mus[0].f0 && a->mus[0].lts != c->mus[0].lts, "seed 12346: other values");
		/* a zero SD leaves that parameter as it was and the others' draws as they were */
		msk_model_free(c);
		c = load();
		q.seed = 12345; q.sd_lopt = 0;
		msk_model_perturb(c, &q, NULL, NULL);
		for (i = 0; i < c->nmus; i++) {
			if (c->mus[i].lopt != m0->mus[i].lopt) zero = 0;
			if (c->mus[i].f0 != a->mus[i].f0 || c->mus[i].lts != a->mus[i].lts) indep = 0;
		}
		ok(zero, "-P 0.1:0:0.1: every lopt unchanged");
		ok(indep, "-P 0.1:0:0.1: F0 and lts as drawn with 0.1:0.1:0.1");
		msk_model_free(a); msk_model_free(b); msk_model_free(c);
	}
	/* placeholders keep their values; the bounds of the SDs */
	{
		msk_perturb q = { 3, 0.31, 0, 0 };
		int ph = 1;
		for (i = 0; i < m->nmus; i++)
			if (m->mus[i].placeholder && (m->mus[i].f0 != m0->mus[i].f0 || m->mus[i].lts != m0->mus[i].lts)) ph = 0;
		ok(ph, "placeholders not perturbed");
		ok(msk_model_perturb(m, &q, NULL, &err) == MSK_ERANGE && strstr(err.msg, "[0, 0.3]"), "SD 0.31 refused: %s", err.msg);
		q.sd_f0 = 0; q.sd_lts = -0.01;
		ok(msk_model_perturb(m, &q, NULL, &err) == MSK_ERANGE, "SD -0.01 refused");
		q.sd_lts = NAN;
		ok(msk_model_perturb(m, &q, NULL, &err) == MSK_ERANGE, "SD NaN refused");
	}
	/* lmt_max below the perturbed slack + fibre length is raised, with a warning */
	{
		msk_perturb q = { 9, 0, 0.3, 0.3 };
		int raised = 0, valid = 1;
		msk_model_free(m);
		m = load();
		for (i = 0; i < m->nmus; i++) if (m->mus[i].lmt_max > 0) m->mus[i].lmt_max = m->mus[i].lts + m->mus[i].lopt * cos(m->mus[i].alpha0);
		msk_model_perturb(m, &q, &w, &err);
		for (i = 0; i < m->nmus; i++) {
			const msk_muscle *u = &m->mus[i];
			if (u->lmt_max > 0 && u->lmt_max < u->lts + u->lopt * cos(u->alpha0)) valid = 0;
		}
		for (i = 0; i < w.n; i++) raised += strstr(w.line[i], "maximum MT length raised") != NULL;
		ok(valid && raised > 10, "lmt_max raised where needed (%d warnings) and the model valid", raised);
		ok(msk_model_validate(m, "perturbed", &err) == 0, "perturbed model passes msk_model_validate");
		msk_msgs_clear(&w);
	}
	msk_model_free(m);
	msk_model_free(m0);
	return tap_done();
}
