/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_trc.c -- the .trc reader (msk_trc_read_fp) and the frame helpers on
 * whatever it accepts; libFuzzer entry point (tests/fuzz convention). */
#include "msk.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *fp;
	msk_trc *t = NULL, *a = NULL;
	msk_err err;
	long f0, f1;
	if (!size) return 0;
	fp = fmemopen((void *)data, size, "r");
	if (!fp) return 0;
	if (msk_trc_read_fp(fp, "fuzz.trc", &t, &err) == 0) {
		if (msk_trc_frames(t, t->time[0], t->time[t->nframe - 1], &f0, &f1, &err) == 0 &&
		    msk_trc_average(t, f0, f1, &a) == 0)
			msk_trc_free(a);
		if (t->nmark) (void)msk_trc_marker(t, t->name[0]);
		msk_trc_free(t);
	}
	fclose(fp);
	return 0;
}
