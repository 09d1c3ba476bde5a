/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_osim.c -- libFuzzer harness for the OpenSim importer (lib/osim.c,
 * libxml2 underneath): any document must import or be refused cleanly; an
 * imported model then goes through the model checks and the compiled
 * writer, as mkmodel -i does. */
#include "msk.h"

#include <stdint.h>
#include <stdio.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	msk_model *m = NULL;
	msk_osim_report rep;
	msk_err err;
	if (msk_osim_import_buf((const char *)data, size, "fuzz.osim", &m, &rep, &err) == 0) {
		msk_msgs msgs = { 0 };
		FILE *fp = fopen("/dev/null", "w");
		if (msk_model_validate(m, "fuzz.osim", &err) == 0 && msk_model_check(m, 0, &msgs) == 0 && fp)
			msk_model_write(m, fp);
		if (fp) fclose(fp);
		msk_msgs_clear(&msgs);
		msk_osim_report_clear(&rep);
		msk_model_free(m);
	}
	return 0;
}
