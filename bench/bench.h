/* SPDX-License-Identifier: BSD-2-Clause */
/* bench.h -- what the benchmarks share (one copy each): their clocks, the
 * machine's load, and the excitation they drive the model with.  Header
 * only: each benchmark is one program. */
#ifndef MSK_BENCH_H
#define MSK_BENCH_H

#include "msk.h"

#include <math.h>
#include <stdio.h>
#include <time.h>

/* seconds on a clock: wall (CLOCK_MONOTONIC), or the CPU time of this
 * thread or process (steadier than the wall clock on a loaded machine) */
static inline double bench_clock(clockid_t id)
{
	struct timespec ts;
	clock_gettime(id, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static inline double bench_wall(void) { return bench_clock(CLOCK_MONOTONIC); }
static inline double bench_thread_cpu(void) { return bench_clock(CLOCK_THREAD_CPUTIME_ID); }
static inline double bench_process_cpu(void) { return bench_clock(CLOCK_PROCESS_CPUTIME_ID); }

/* the 1, 5 and 15 minute load averages (NaN when /proc/loadavg is not there) */
static inline void bench_load(double load[3])
{
	FILE *fp = fopen("/proc/loadavg", "r");
	load[0] = load[1] = load[2] = NAN;
	if (!fp) return;
	if (fscanf(fp, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = load[1] = load[2] = NAN;
	fclose(fp);
}

/* the excitation every model benchmark uses: muscle i's pulse train (0.5 s
 * period, 40 % duty, 0.5), advanced by 10 ms per muscle, as its exact mean
 * over [t0, t1] (msk_train_mean: what simulate holds over a step) */
static inline double bench_pulse_mean(int i, double t0, double t1)
{
	msk_train tr;
	msk_train_defaults(&tr);
	tr.period = 0.5; tr.duty = 0.4; tr.amp = 0.5;
	return msk_train_mean(&tr, t0 + 0.01 * i, t1 + 0.01 * i);
}

#endif
