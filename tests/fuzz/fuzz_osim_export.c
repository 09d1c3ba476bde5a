/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_osim_export.c -- libFuzzer harness for the OpenSim exporter
 * (lib/osim_export.c) through the importer (lib/osim.c): any document the
 * importer takes and the element rules accept must export, and the export
 * must import again into a model with the same elements (the round trip
 * mkmodel -x / mkmodel -i promises).  A failure aborts (libFuzzer reports
 * it with the input). */
#include "msk.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	msk_model *m = NULL, *b = NULL;
	msk_osim_report rep, rep2;
	msk_msgs xr = { 0 };
	msk_err err;
	char *buf = NULL;
	size_t len = 0;
	if (msk_osim_import_buf((const char *)data, size, "fuzz.osim", &m, &rep, &err)) return 0;
	msk_osim_report_clear(&rep);
	if (msk_model_validate(m, "fuzz.osim", &err) == 0) {
		if (msk_osim_export_buf(m, "export.osim", &buf, &len, &xr, &err)) abort();
		if (msk_osim_import_buf(buf, len, "export.osim", &b, &rep2, &err)) abort();
		if (b->nbody != m->nbody || b->njoint != m->njoint || b->ncoord != m->ncoord || b->nmus != m->nmus ||
		    b->nlig != m->nlig || b->nwrap != m->nwrap || b->npt != m->npt || b->npw != m->npw ||
		    b->nmark != m->nmark || b->nsphere != m->nsphere || b->ngroup != m->ngroup)
			abort();
		msk_osim_report_clear(&rep2);
		msk_model_free(b);
		free(buf);
	}
	msk_msgs_clear(&xr);
	msk_model_free(m);
	return 0;
}
