/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * msk.h -- the one public header of libmsk, the library behind the msk tools.
 *
 * Ownership rule (one rule for the whole library): the library never takes
 * ownership of its arguments; whatever a function returns through a pointer
 * (msk_X_new, msk_X_read, ...) belongs to the caller, who releases it with the
 * matching msk_X_free().  msk_X_free(NULL) is always a no-op.
 *
 * Errors: library functions return 0 (MSK_OK) or a negative MSK_E* code and
 * never print, exit or abort.  Functions that read data take an msk_err* (may
 * be NULL) that they fill with the place (file, line, column) and a message.
 *
 * Units inside the library are SI (m, kg, s, N) and radians.
 *
 * The declarations are grouped by module in lib/msk_<module>.h; those files
 * are included here and are not meant to be included on their own.
 */
#ifndef MSK_H
#define MSK_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MSK_VERSION "0.1.0"

enum {
	MSK_OK = 0,
	MSK_ENOMEM = -1,     /* out of memory */
	MSK_EIO = -2,        /* read or write failure */
	MSK_EPARSE = -3,     /* malformed input */
	MSK_ERANGE = -4,     /* value out of its allowed range */
	MSK_ENOTFOUND = -5,  /* unknown name */
	MSK_EINVAL = -6,     /* invalid argument */
	MSK_ECONVERGE = -7,  /* iteration did not converge */
	MSK_EDIVERGE = -8,   /* simulation diverged */
	MSK_EUNSUP = -9,     /* not supported */
	MSK_ECHECK = -10     /* model check failed */
};

const char *msk_strerror(int code);

/* Where and why a data error happened.  line/col are 1-based, 0 = unknown. */
typedef struct msk_err {
	char file[256];
	long line;
	int col;
	char msg[512];
} msk_err;

/* Fill err (if not NULL) and return code.  fmt is printf-like. */
int msk_err_set(msk_err *err, int code, const char *file, long line, int col,
                const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 6, 7)))
#endif
	;
/* Format err as "file:line:col: msg" (parts that are unknown are left out). */
void msk_err_format(const msk_err *err, char *buf, size_t n);

/* One number formatting routine for all output (%.10g, C locale; NaN as "NaN"). */
int msk_fmt_num(char *buf, size_t n, double v);
int msk_print_num(FILE *fp, double v);
/* The same as a value to put in a message: printf("%s", msk_num(v).s)
 * (all the digits that matter: 1.0000001 is not "1"). */
typedef struct msk_numstr { char s[32]; } msk_numstr;
msk_numstr msk_num(double v);

#include "msk_linalg.h"
/* Provenance: the command line of the running tool, shell-quoted, with the
 * msk version as a shell comment ("simulate -f -o 'a b.tsv'  # msk 0.1.0").
 * msk_prov_set keeps it (a tool calls it first thing in main); every table
 * writer (msk_wr_new) then writes it as its first "##" line, and tools that
 * write text tables by hand print "## " msk_prov_command() the same way. */
void msk_prov_set(int argc, char *const *argv);
const char *msk_prov_command(void);     /* "" when not set */

/* Progress of a long run, with an estimate of the time left (the library
 * never prints: the tool prints the line it gets).  msk_progress_start with
 * the amount of work (total <= 0 or NaN: unknown, no estimate);
 * msk_progress_line gives a line at most every `every` seconds of wall time
 * and at the end (done >= total), else NULL:
 *   "simulate: 0.42 of 1 s (42 %), 3.1 s, about 4.3 s left" */
typedef struct msk_progress {
	char what[64], unit[16], line[192];
	double total, t0, last, every;
} msk_progress;
void msk_progress_start(msk_progress *p, const char *what, const char *unit, double total, double every);
const char *msk_progress_line(msk_progress *p, double done);

#include "msk_util.h"
#include "msk_table.h"
#include "msk_model.h"
#include "msk_motion.h"
#include "msk_muscle.h"
#include "msk_passive.h"
#include "msk_wrap.h"
#include "msk_kin.h"
#include "msk_contact.h"
#include "msk_osim.h"
#include "msk_fes.h"
#include "msk_sim.h"
#include "msk_imu.h"
#include "msk_gait.h"
#include "msk_iso.h"
#include "msk_invdyn.h"
#include "msk_surrogate.h"
#include "msk_fit.h"
#include "msk_track.h"
#include "msk_ik.h"
#include "msk_scale.h"

#ifdef __cplusplus
}
#endif
#endif
