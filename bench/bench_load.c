/* SPDX-License-Identifier: BSD-2-Clause */
/* bench_load.c -- time to load the compiled default model (target < 5 ms),
 * against a baseline in the same process: reading the same bytes with fread. */
#include "msk.h"
#include "bench.h"

#include <stdlib.h>
#include <time.h>

int main(int argc, char **argv)
{
	char path[1024];
	double best = 1e9, base = 1e9;
	int i;
	msk_model_resolve(argc > 1 ? argv[1] : "default", path, sizeof path);
	for (i = 0; i < 50; i++) {
		msk_model *m;
		msk_err e;
		double t0 = bench_wall(), t;
		FILE *fp;
		char *buf = malloc(1 << 22);
		size_t n;
		if (msk_model_load(path, &m, &e)) { fprintf(stderr, "bench_load: %s: %s\n", path, e.msg); return 1; }
		t = bench_wall() - t0;
		if (t < best) best = t;
		msk_model_free(m);
		t0 = bench_wall();
		fp = fopen(path, "r");
		n = fp ? fread(buf, 1, 1 << 22, fp) : 0;
		if (fp) fclose(fp);
		t = bench_wall() - t0;
		if (t < base && n > 0) base = t;
		free(buf);
	}
	printf("model load (%s): best of 50 %.3f ms (target < 5 ms); raw fread of the file %.3f ms; ratio %.1f\n",
	       path, 1e3 * best, 1e3 * base, best / base);
	return 0;
}
