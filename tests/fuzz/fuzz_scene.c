/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_scene.c -- the ground scene reader (msk_scene_read_fp) on arbitrary
 * bytes, and a sphere query on whatever it accepts (ODE's sphere-box
 * collision included). */
#include "msk.h"

#include <stdint.h>
#include <stdio.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *fp = fmemopen((void *)data, size, "r");
	msk_scene *s = NULL;
	msk_err err;
	if (!fp) return 0;
	if (msk_scene_read_fp(fp, "fuzz.tsv", &s, &err) == 0 && s) {
		double c[3] = { 0.1, 0.02, 0 };
		msk_contact_pt cp[8];
		msk_scene_sphere(s, c, 0.032, cp, 8);
	}
	msk_scene_free(s);
	fclose(fp);
	return 0;
}
