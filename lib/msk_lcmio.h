/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * msk_lcmio.h -- the edge between msk and LCM (lib/lcmio.c): checked
 * decoders of the messages in share/lcm/, the one msk_state_t publisher, and
 * a receiver of one channel (file:// logs checked and read to their end,
 * live URLs ended by an idle time).
 *
 * An edge module: the tools include it; nothing in lib/ does, and msk.h does
 * not (it brings in <lcm/lcm.h> and the lcm-gen types of build/gen/).
 *
 * The decoders take the bytes of one message as they came off the network
 * and trust nothing in them: the fingerprint is checked, every length and
 * count is checked against the bytes that are left before anything is
 * allocated, counts are capped by the caller (the model's sizes), strings
 * must end in their NUL exactly at their declared length, and nothing may
 * follow the last field.  On an error the message says which field and at
 * which byte, nothing is left allocated and *msg is zeroed; on success *msg
 * holds the message and is released with the matching msk_lcmio_free_*()
 * (not with lcm-gen's _decode_cleanup: the arrays are laid out differently).
 * Encoding and publishing stay with the generated code.
 */
#ifndef MSK_LCMIO_H
#define MSK_LCMIO_H

#include "msk.h"

#include <lcm/lcm.h>
#include "msk_excitation_t.h"
#include "msk_imu_t.h"
#include "msk_state_t.h"
#include "msk_torque_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One message (buf, n bytes, fingerprint first) of each type.  maxn, maxnq,
 * maxnm: the largest count accepted (e.g. the model's muscles; msk_imu_t's
 * 16 sensors).  0 or MSK_EPARSE (damaged, or another type) / MSK_ERANGE (a
 * count above its cap) / MSK_ENOMEM, with err->msg naming the field and the
 * byte offset; err->file and err->line are left empty (see msk_lcmio_rx_place). */
int msk_lcmio_decode_excitation(const void *buf, size_t n, int maxn, msk_excitation_t *msg, msk_err *err);
int msk_lcmio_decode_imu(const void *buf, size_t n, int maxn, msk_imu_t *msg, msk_err *err);
int msk_lcmio_decode_state(const void *buf, size_t n, int maxnq, int maxnm, msk_state_t *msg, msk_err *err);
int msk_lcmio_decode_torque(const void *buf, size_t n, int maxn, msk_torque_t *msg, msk_err *err);
void msk_lcmio_free_excitation(msk_excitation_t *msg);
void msk_lcmio_free_imu(msk_imu_t *msg);
void msk_lcmio_free_state(msk_state_t *msg);
void msk_lcmio_free_torque(msk_torque_t *msg);

/* Publish msk_state_t on chan at time t: the coordinates coord[0..nq-1] of m
 * with q[k], qd[k] (SI: rad, m) and the muscles mus[0..nm-1] with act[k],
 * force[k] [N] (nm may be 0 and the three pointers NULL); utime is the
 * sender's wall clock in microseconds.  0, MSK_EIO (LCM refused it) or
 * MSK_ENOMEM. */
int msk_lcmio_publish_state(lcm_t *lc, const char *chan, const msk_model *m, double t,
                            int nq, const int *coord, const double *q, const double *qd,
                            int nm, const int *mus, const double *act, const double *force);

/* An input URL (-l): a file:// URL must name a log and take no mode= (an
 * input log opened with mode=w would be emptied).  0 or MSK_EINVAL with the
 * reason in err. */
int msk_lcmio_check_input_url(const char *url, msk_err *err);

/* An LCM log file as it must be before LCM's reader sees it (that reader
 * skips bytes to the next sync word and allocates what an event's length
 * says): events one after another to the end of the file, each the sync word
 * 0xEDA1DA01, event number and timestamp (int64), channel length in 1..999
 * and data length >= 0 (int32, all big-endian), the channel, the data.  The
 * events on chan are counted into *nch; there must be one.  0, MSK_EPARSE
 * (empty, damaged, truncated), MSK_ENOTFOUND (none on chan) or MSK_EIO, with
 * err->file = path. */
int msk_lcmio_check_log(const char *path, const char *chan, long *nch, msk_err *err);

/* A receiver of the messages on one channel, kept in arrival order.
 * file://LOG: the log is read once first (not empty, no truncated last event,
 * at least one event on chan) and is read as fast as it can unless the URL
 * gives speed=. */
typedef struct msk_lcmio_rx msk_lcmio_rx;
enum { MSK_LCMIO_MORE = 0, MSK_LCMIO_LOG_END = 1, MSK_LCMIO_IDLE = 2 };
int msk_lcmio_rx_open(const char *url, const char *chan, msk_lcmio_rx **rx, msk_err *err);
/* Wait up to idle s for the next message: 1 with its bytes in *data, *size
 * (valid until the next call), 0 at the end (the end of a log, or idle s
 * without a message: msk_lcmio_rx_end tells which; the end is final), or
 * MSK_E* (a receive failure, or a log whose events on the channel did not
 * all arrive). */
int msk_lcmio_rx_next(msk_lcmio_rx *rx, double idle, const void **data, size_t *size, msk_err *err);
int msk_lcmio_rx_end(const msk_lcmio_rx *rx);
/* the place of the message last returned: "LCM <chan>" and its number on the
 * channel (1, 2, ...); _place writes both into err->file and err->line */
const char *msk_lcmio_rx_label(const msk_lcmio_rx *rx);
long msk_lcmio_rx_number(const msk_lcmio_rx *rx);
void msk_lcmio_rx_place(const msk_lcmio_rx *rx, msk_err *err);
void msk_lcmio_rx_free(msk_lcmio_rx *rx);

#ifdef __cplusplus
}
#endif
#endif
