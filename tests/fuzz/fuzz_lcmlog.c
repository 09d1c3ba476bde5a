/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_lcmlog.c -- libFuzzer harness of the LCM log check (lib/lcmio.c,
 * msk_lcmio_check_log), which stands between a file:// log and LCM's own
 * reader.  The input is the log file.  A log the check accepts must read
 * with LCM's reader (lcm_eventlog_read_next_event) to the same events on
 * the channel, ending exactly at the end of the file. */
#include "msk_lcmio.h"

#include <lcm/eventlog.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define CHAN "MSK_IMU"

static char path[64];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *fp;
	msk_err err;
	long nch = 0;
	int rc;
	if (!path[0])   /* in memory where there is a tmpfs: a file per input is this harness's cost */
		snprintf(path, sizeof path, "%s/fuzz_lcmlog.%ld", access("/dev/shm", W_OK) ? "/tmp" : "/dev/shm", (long)getpid());
	if (!(fp = fopen(path, "wb"))) return 0;
	if ((size && fwrite(data, 1, size, fp) != size) | fclose(fp)) { unlink(path); return 0; }
	err.msg[0] = 0;
	rc = msk_lcmio_check_log(path, CHAN, &nch, &err);
	if (rc > 0 || (rc < 0 && !err.msg[0])) __builtin_trap();
	if (rc == 0) {
		lcm_eventlog_t *lg = lcm_eventlog_create(path, "r");
		lcm_eventlog_event_t *ev;
		long n = 0;
		if (!lg) __builtin_trap();
		while ((ev = lcm_eventlog_read_next_event(lg))) {
			n += ev->channellen == (int32_t)strlen(CHAN) && !memcmp(ev->channel, CHAN, strlen(CHAN));
			lcm_eventlog_free_event(ev);
		}
		if (n != nch || nch < 1 || ftello(lg->f) != (off_t)size) __builtin_trap();
		lcm_eventlog_destroy(lg);
	}
	unlink(path);
	return 0;
}
