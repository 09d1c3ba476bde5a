/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_msk.c -- libFuzzer harness for the compiled-model reader
 * (lib/modelio.c) followed by a simulation start: a model the reader
 * accepts must build an ODE world and take a few steps without a crash, a
 * sanitizer report or an abort (an error return is fine). */
#include "msk.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	msk_model *m = NULL;
	msk_sim *s = NULL;
	msk_sim_opts o;
	msk_err err;
	FILE *fp;
	int rc;
	if (size == 0 || !(fp = fmemopen((void *)data, size, "r"))) return 0;
	rc = msk_model_read(fp, "fuzz.msk", &m, &err);
	fclose(fp);
	if (rc) return 0;
	msk_sim_opts_default(&o);
	if (msk_sim_new(m, &o, &s, &err) == 0) {
		double *u = calloc((size_t)m->nmus + 1, sizeof *u);
		int k;
		if (u) {
			for (k = 0; k < m->nmus; k++) u[k] = (double)(data[k % size] & 7) / 7;
			if (msk_sim_start(s, u, &err) == 0)
				for (k = 0; k < 3 && msk_sim_step(s, &err) == 0; k++) ;
			free(u);
		}
		msk_sim_free(s);
	}
	msk_model_free(m);
	return 0;
}
