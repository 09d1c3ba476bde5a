/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_table.c -- libFuzzer harness for the table readers (lib/table.c):
 * the whole-table reader with every cell parsed as a number and as an
 * integer, a unit kind declared on a column, and the streaming reader row by
 * row.  Anything but a clean return (a crash, a sanitizer report, a leak) is
 * a finding. */
#include "msk.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	msk_tab *t = NULL;
	msk_rd *r = NULL;
	msk_err err;
	FILE *fp;
	if (size == 0) return 0;
	/* the whole-table reader */
	if ((fp = fmemopen((void *)data, size, "r"))) {
		if (msk_tab_read_fp(fp, "fuzz.tsv", &t, &err) == 0) {
			long i;
			int c;
			double v;
			long n;
			msk_tab_expect(t, 0, data[0] % (MSK_Q_FRACTION + 1), &err);
			for (i = 0; i < t->nrow; i++)
				for (c = 0; c < t->ncol; c++) {
					msk_tab_num(t, i, c, i & 1, &v, &err);
					msk_tab_int(t, i, c, &n, &err);
				}
			msk_tab_col(t, "time");
			msk_tab_need(t, "x", &c, &err);
			msk_tab_free(t);
		}
		fclose(fp);
	}
	/* the streaming reader */
	if ((fp = fmemopen((void *)data, size, "r"))) {
		if (msk_rd_open(fp, "fuzz.tsv", &r, &err) == 0) {
			int n = msk_rd_ncol(r), k, rc;
			double *row = malloc(sizeof(double) * (size_t)(n + 1));
			if (row) {
				if (n > 1) msk_rd_expect(r, 1, MSK_Q_LENGTH, &err);
				for (k = 0; k < 100000 && (rc = msk_rd_next(r, row, &err)) == 1; k++) ;
				free(row);
			}
			msk_rd_free(r);
		}
		fclose(fp);
	}
	return 0;
}
