/* SPDX-License-Identifier: BSD-2-Clause */
/* test_passive.c -- lib/passive.c: the passive joint moment table and law,
 * and its OpenSim expression. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "msk.h"
#include "tap.h"

int main(void)
{
	const msk_passive *k = msk_passive_find("knee_angle_r"), *h = msk_passive_find("hip_flexion");
	const msk_passive *t = msk_passive_find("mtp_angle_l");
	char buf[640];
	double K, q, e = 1e-6, worst = 0;
	int n;
	ok(k && !strcmp(k->coord, "knee_angle"), "knee_angle_r found without its side");
	ok(h && !strcmp(h->coord, "hip_flexion"), "hip_flexion found (no side)");
	ok(!msk_passive_find("knee_angle_x") && !msk_passive_find("knee") && !msk_passive_find("_r"),
	   "unknown names: none");
	if (!k || !h || !t) return tap_done();
	/* Falisse 2019, knee flexion-positive: at 0 rad 6.09 exp(-33.94 * 0.13) - 11.03 exp(-11.33 * 2.4) */
	near(msk_passive_moment(k->k, k->th, k->klin, 0, NULL), 6.09 * exp(-33.94 * 0.13) - 11.03 * exp(-11.33 * 2.4), 1e-15,
	     "knee at 0 rad: the closed form");
	near(msk_passive_moment(t->k, t->th, t->klin, 0.2, NULL), -5, 1e-15, "mtp: 25 N m/rad x 0.2 rad");
	for (q = -1; q <= 2.5; q += 0.05) {
		double d = (msk_passive_moment(h->k, h->th, h->klin, q + e, NULL) - msk_passive_moment(h->k, h->th, h->klin, q - e, NULL)) / (2 * e);
		msk_passive_moment(h->k, h->th, h->klin, q, &K);
		if (fabs(K + d) / (1 + fabs(d)) > worst) worst = fabs(K + d) / (1 + fabs(d));
	}
	near(worst, 0, 1e-6, "hip flexion: K = -dtau/dq against central differences, -1..2.5 rad");
	n = msk_passive_expr(t, 0, 0, 0, 0, buf, sizeof buf);
	ok(n > 0 && (size_t)n < sizeof buf && strstr(buf, "-(25)*q-(2)*qdot"), "mtp expression: %s", buf);
	n = msk_passive_expr(NULL, -0.5, 1.5, 2000, 20, buf, sizeof buf);
	ok(n > 0 && !strcmp(buf, "min(0,-((2000)*(q-(1.5))+(20)*qdot))*step(q-(1.5))+max(0,(2000)*((-0.5)-q)-(20)*qdot)*step((-0.5)-q)"),
	   "stop expression: %s", buf);
	n = msk_passive_expr(k, 0, 0, 0, 0, buf, 8);
	ok(n > 8 && strlen(buf) == 7, "a short buffer: truncated, the needed length returned (%d)", n);
	return tap_done();
}
