/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_motion.c -- the kinematics mapping (msk_motion_from_tab) and the
 * foot-force table reader of inverse dynamics (msk_invdyn_loads_table) on
 * arbitrary table text, over a small model built here (no files needed):
 * ground -> calcn_r (a pin, hip_flexion_r, and a slide, pelvis_tx), one
 * muscle for the activation columns.  Seeds: tests/fuzz/seed_motion.sh. */
#include "msk.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static msk_model *model(void)
{
	static msk_model *m;
	msk_body b;
	msk_joint j;
	msk_coord c;
	msk_muscle mu;
	int k;
	if (m) return m;
	m = msk_model_new();
	memset(&b, 0, sizeof b);
	snprintf(b.name, sizeof b.name, "calcn_r");
	b.mass = 1; b.inertia[0] = b.inertia[1] = b.inertia[2] = 0.01; b.com[1] = -0.1;
	msk_model_add_body(m, &b);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "hip_r");
	j.parent = 0; j.child = 1;
	for (k = 0; k < 6; k++) { j.ax[k].axis[k % 3] = 1; j.ax[k].coord = -1; msk_fn_set(&j.ax[k].fn, MSK_FN_CONST, 1, NULL, (double[]){ 0 }); }
	for (k = 0; k < 2; k++) {
		memset(&c, 0, sizeof c);
		snprintf(c.name, sizeof c.name, "%s", k ? "pelvis_tx" : "hip_flexion_r");
		c.type = k ? MSK_COORD_TRANS : MSK_COORD_ROT; c.joint = 0; c.indep = -1; c.lo = -10; c.hi = 10;
		msk_model_add_coord(m, &c);
		msk_fn_clear(&j.ax[k ? 3 : 0].fn);
		msk_fn_set(&j.ax[k ? 3 : 0].fn, MSK_FN_LINEAR, 2, NULL, (double[]){ 1, 0 });
		j.ax[k ? 3 : 0].coord = k;
	}
	msk_model_add_joint(m, &j);
	for (k = 0; k < 6; k++) msk_fn_clear(&j.ax[k].fn);
	memset(&mu, 0, sizeof mu);
	msk_muscle_defaults(&mu);
	snprintf(mu.name, sizeof mu.name, "soleus_r");
	msk_model_add_muscle(m, &mu);
	return m;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	msk_model *m = model();
	msk_tab *t = NULL;
	msk_motion *mo = NULL;
	msk_invdyn_loads *L = NULL;
	msk_msgs w = { 0, 0, NULL };
	msk_err err;
	FILE *fp = fmemopen((void *)data, size, "r");
	char path[] = "/tmp/fuzz_motion_XXXXXX";
	int fd;
	if (!fp) return 0;
	if (msk_tab_read_fp(fp, "fuzz", &t, &err) == 0) {
		if (msk_motion_from_tab(t, m, size & 1 ? MSK_MOTION_ALL : 0, &mo, &w, &err) == 0) {
			msk_motion_check_range(mo, m, &w);
			msk_motion_negate(mo, m, 0);
			if (mo->n >= 6) {
				msk_invdyn_res *r = NULL;
				msk_invdyn_opts o;
				msk_invdyn_opts_default(&o);
				o.fc = size & 2 ? 6 : -1;
				if (msk_invdyn_run(m, mo, NULL, &o, &r, &err) == 0) msk_invdyn_res_free(r);
			}
		}
		msk_motion_free(mo);
		msk_tab_free(t);
	}
	fclose(fp);
	msk_msgs_clear(&w);
	if ((fd = mkstemp(path)) >= 0) {
		if (write(fd, data, size) == (ssize_t)size && msk_invdyn_loads_table(path, size & 4 ? "-=calcn_r" : NULL, m, &L, &err) == 0) {
			msk_invdyn_load ld[8];
			if (L->n <= 8) { msk_invdyn_loads_eval(L, 0.5 * (L->t0 + L->t1), ld); msk_invdyn_loads_eval(L, L->t1 + 1, ld); }
			msk_invdyn_loads_free(L);
		}
		close(fd);
		unlink(path);
	}
	return 0;
}
