/* SPDX-License-Identifier: BSD-2-Clause */
/* hip_flexion.c -- an msk library example: the paper's Fig. 15 experiment
 * (the Table 7 hip-flexion group of the right leg fully excited, pelvis
 * fixed) for 0.5 s in the fast mode, printing the hip flexion angle every
 * 0.1 s; `fesgen -G ... | simulate -f` does the same from the shell.
 *
 *   cc hip_flexion.c $(pkg-config --cflags --libs msk) -o hip_flexion
 *   ./hip_flexion           # time[s] TAB hip_flexion_r[deg]
 */
#include <msk.h>

#include <stdio.h>
#include <stdlib.h>

int main(void)
{
	msk_model *m = NULL;
	msk_sim *s = NULL;
	msk_sim_opts o;
	msk_err err;
	double *u;
	int i, g, c, n, rc = 1;

	if (msk_model_open("default", &m, &err)) { fprintf(stderr, "hip_flexion: %s\n", err.msg); return 1; }
	g = msk_model_group(m, "hip-flexion_r");
	c = msk_model_coord(m, "hip_flexion_r");
	if (g < 0 || c < 0 || !(u = calloc((size_t)m->nmus, sizeof(double)))) { msk_model_free(m); return 1; }
	for (i = 0; i < m->group[g].n; i++) u[m->group[g].mus[i]] = 1;
	msk_sim_opts_default(&o);
	o.fast = 1;
	o.step = MSK_SIM_FAST_STEP;
	if (msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err)) { fprintf(stderr, "hip_flexion: %s\n", err.msg); goto out; }
	printf("# time[s]\thip_flexion_r[deg]\n");
	for (n = 0; n <= 125; n++) {                    /* 125 steps of 4 ms: 0.5 s */
		if (n && msk_sim_step(s, &err)) { fprintf(stderr, "hip_flexion: %s\n", err.msg); goto out; }
		if (n % 25 == 0) {
			msk_print_num(stdout, msk_sim_time(s));
			putchar('\t');
			msk_print_num(stdout, msk_sim_q(s)[c] * 180 / 3.14159265358979323846);
			putchar('\n');
		}
	}
	rc = 0;
out:
	msk_sim_free(s);
	free(u);
	msk_model_free(m);
	return rc;
}
