/* SPDX-License-Identifier: BSD-2-Clause */
/* perturb.c -- model I/O layer: seeded perturbation of the muscle parameters
 * for Monte Carlo studies (msk_model_perturb, msk_model.h says the rule). */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* 1 + sd z, z standard normal truncated to |z| <= 3 (redrawn beyond) */
static double factor(msk_rng *r, double sd)
{
	double z;
	do z = msk_rng_normal(r);
	while (fabs(z) > 3);
	return 1 + sd * z;
}

static int sd_ok(double sd)
{
	return sd >= 0 && sd <= MSK_PERTURB_SD_MAX;
}

int msk_model_perturb(msk_model *m, const msk_perturb *p, msk_msgs *warn, msk_err *err)
{
	msk_rng r;
	double (*f)[3];
	int i, j;
	if (!sd_ok(p->sd_f0) || !sd_ok(p->sd_lopt) || !sd_ok(p->sd_lts))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0,
		                   "perturbation SDs %s:%s:%s must each be in [0, %s]", msk_num(p->sd_f0).s,
		                   msk_num(p->sd_lopt).s, msk_num(p->sd_lts).s, msk_num(MSK_PERTURB_SD_MAX).s);
	if (m->nmus == 0) return 0;
	if (!(f = malloc((size_t)m->nmus * sizeof *f))) return msk_err_set(err, MSK_ENOMEM, NULL, 0, 0, "out of memory");
	msk_rng_seed(&r, p->seed);
	for (i = 0; i < m->nmus; i++) {
		msk_muscle *u = &m->mus[i];
		const char *base = u->base[0] ? u->base : u->name;
		if (u->placeholder) continue;
		/* the factors of the first muscle of this base name, else new ones */
		for (j = 0; j < i; j++) {
			const msk_muscle *v = &m->mus[j];
			if (!v->placeholder && !strcmp(v->base[0] ? v->base : v->name, base)) break;
		}
		if (j < i) memcpy(f[i], f[j], sizeof f[i]);
		else {
			f[i][0] = factor(&r, p->sd_f0);
			f[i][1] = factor(&r, p->sd_lopt);
			f[i][2] = factor(&r, p->sd_lts);
		}
		u->f0 *= f[i][0];
		u->lopt *= f[i][1];
		u->lts *= f[i][2];
		if (u->lmt_max > 0 && u->lmt_max < u->lts + u->lopt * cos(u->alpha0)) {
			double l = u->lts + u->lopt * cos(u->alpha0);
			if (warn)
				msk_msgs_add(warn, "muscle %s: maximum MT length raised from %s to %s cm "
				             "(the perturbed slack + fibre length)", u->name,
				             msk_num(100 * u->lmt_max).s, msk_num(100 * l).s);
			u->lmt_max = l;
		}
	}
	free(f);
	return 0;
}
