/* SPDX-License-Identifier: BSD-2-Clause */
/* lcmio.c -- LCM at the edge: checked decoders of share/lcm's messages, the
 * msk_state_t publisher, a receiver of one channel (see msk_lcmio.h).
 *
 * Why not lcm-gen's decoders: the code lcm-gen 1.3.1 writes trusts the
 * lengths on the wire (a string length of -1 is a wild memcpy, a string
 * without its NUL is read past the buffer, a count of 0x7fffffff is a
 * multi-GB malloc, and every failed decode leaks).  Here every length and
 * count is checked against the bytes left before anything is allocated.
 *
 * Wire format (LCM type specification): the 8-byte fingerprint, then the
 * fields in order, big-endian; int32 and int64 as two's complement, double
 * as IEEE 754 binary64; a string is an int32 length that counts its NUL,
 * then that many bytes ending in the NUL; an array is its elements one after
 * another, the first dimension given by an earlier int32 field. */
#define _FILE_OFFSET_BITS 64
#include "msk_lcmio.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- the reader: a cursor over one message ---- */
typedef struct rd {
	const unsigned char *b;
	size_t n, pos;
	const char *type;
	msk_err *err;
} rd;

/* an error at the field (name, indices i, j; -1 for none) that starts at byte at */
static int fail(rd *r, int code, const char *field, int i, int j, size_t at, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 7, 8)))
#endif
	;
static int fail(rd *r, int code, const char *field, int i, int j, size_t at, const char *fmt, ...)
{
	char f[96], why[320];
	va_list ap;
	if (i < 0) snprintf(f, sizeof f, "%s", field);
	else if (j < 0) snprintf(f, sizeof f, "%s[%d]", field, i);
	else snprintf(f, sizeof f, "%s[%d][%d]", field, i, j);
	va_start(ap, fmt);
	vsnprintf(why, sizeof why, fmt, ap);
	va_end(ap);
	return msk_err_set(r->err, code, "", 0, 0, "%s %s at byte %zu: %s", r->type, f, at, why);
}

static size_t left(const rd *r) { return r->n - r->pos; }

static int need(rd *r, size_t k, const char *field, int i, int j)
{
	if (left(r) >= k) return 0;
	return fail(r, MSK_EPARSE, field, i, j, r->pos, "the message ends after %zu of the field's %zu bytes (the message has %zu bytes)",
	            left(r), k, r->n);
}

static uint64_t be64(const unsigned char *p)
{
	uint64_t v = 0;
	int k;
	for (k = 0; k < 8; k++) v = v << 8 | p[k];
	return v;
}

static int get_i32(rd *r, const char *field, int i, int j, int32_t *v)
{
	const unsigned char *p;
	uint32_t u;
	if (need(r, 4, field, i, j)) return MSK_EPARSE;
	p = r->b + r->pos;
	u = (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
	*v = u <= INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;   /* two's complement without a cast of an out-of-range value */
	r->pos += 4;
	return 0;
}

static int get_i64(rd *r, const char *field, int64_t *v)
{
	uint64_t u;
	if (need(r, 8, field, -1, -1)) return MSK_EPARSE;
	u = be64(r->b + r->pos);
	*v = u <= INT64_MAX ? (int64_t)u : -(int64_t)(~u) - 1;
	r->pos += 8;
	return 0;
}

static int get_f64(rd *r, const char *field, int i, int j, double *v)
{
	uint64_t u;
	if (need(r, 8, field, i, j)) return MSK_EPARSE;
	u = be64(r->b + r->pos);
	memcpy(v, &u, sizeof *v);
	r->pos += 8;
	return 0;
}

/* a count field: 0 <= v <= max, and v elements of at least per bytes each
 * fit in what is left of the message (checked before anything is allocated) */
static int get_count(rd *r, const char *field, int max, size_t per, int32_t *v)
{
	size_t at = r->pos;
	if (get_i32(r, field, -1, -1, v)) return MSK_EPARSE;
	if (*v < 0) return fail(r, MSK_EPARSE, field, -1, -1, at, "count %d is negative", (int)*v);
	if (*v > max) return fail(r, MSK_ERANGE, field, -1, -1, at, "count %d exceeds the limit of %d", (int)*v, max);
	if ((uint64_t)*v * per > left(r))
		return fail(r, MSK_EPARSE, field, -1, -1, at, "count %d needs at least %llu bytes; %zu are left of the message (%zu bytes)",
		            (int)*v, (unsigned long long)((uint64_t)*v * per), left(r), r->n);
	return 0;
}

/* a string: length (with its NUL) in [1, bytes left], the NUL its last byte
 * and no NUL before it; *s is a new copy */
static int get_str(rd *r, const char *field, int i, char **s)
{
	size_t at = r->pos;
	int32_t len;
	const unsigned char *p, *z;
	if (get_i32(r, field, i, -1, &len)) return MSK_EPARSE;
	if (len < 1)
		return fail(r, MSK_EPARSE, field, i, -1, at, "string length %d is not positive (the length counts the NUL)", (int)len);
	if ((size_t)len > left(r))
		return fail(r, MSK_EPARSE, field, i, -1, at, "string length %d exceeds the %zu bytes left of the message (%zu bytes)",
		            (int)len, left(r), r->n);
	p = r->b + r->pos;
	z = memchr(p, 0, (size_t)len);
	if (!z) return fail(r, MSK_EPARSE, field, i, -1, at, "string of length %d has no NUL at its end", (int)len);
	if (z != p + len - 1)
		return fail(r, MSK_EPARSE, field, i, -1, at, "string of length %d has a NUL after %zu bytes, before its end",
		            (int)len, (size_t)(z - p));
	if (!(*s = malloc((size_t)len))) return msk_err_set(r->err, MSK_ENOMEM, "", 0, 0, "out of memory");
	memcpy(*s, p, (size_t)len);
	r->pos += (size_t)len;
	return 0;
}

static int get_strs(rd *r, const char *field, int n, char ***v)
{
	int i, rc;
	if (n == 0) return 0;
	if (!(*v = calloc((size_t)n, sizeof **v))) return msk_err_set(r->err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (i = 0; i < n; i++)
		if ((rc = get_str(r, field, i, &(*v)[i]))) return rc;
	return 0;
}

static int get_f64s(rd *r, const char *field, int n, double **v)
{
	int i, rc;
	if (n == 0) return 0;
	if (!(*v = malloc(sizeof **v * (size_t)n))) return msk_err_set(r->err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (i = 0; i < n; i++)
		if ((rc = get_f64(r, field, i, -1, &(*v)[i]))) return rc;
	return 0;
}

/* double [n][k]: one block, the n row pointers then the rows */
static int get_f64m(rd *r, const char *field, int n, int k, double ***v)
{
	int i, j, rc;
	double *d;
	if (n == 0) return 0;
	if (!(*v = malloc((sizeof **v + sizeof(double) * (size_t)k) * (size_t)n)))
		return msk_err_set(r->err, MSK_ENOMEM, "", 0, 0, "out of memory");
	d = (double *)(*v + n);
	for (i = 0; i < n; i++) {
		(*v)[i] = d + (size_t)i * (size_t)k;
		for (j = 0; j < k; j++)
			if ((rc = get_f64(r, field, i, j, &(*v)[i][j]))) return rc;
	}
	return 0;
}

/* the fingerprint first, then rd over the body */
static int start(rd *r, const void *buf, size_t n, const char *type, int64_t hash, msk_err *err)
{
	uint64_t h;
	r->b = buf;
	r->n = n;
	r->pos = 0;
	r->type = type;
	r->err = err;
	if (!buf && n) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "%s: no message", type);
	if (n < 8) return msk_err_set(err, MSK_EPARSE, "", 0, 0, "%s: a message of %zu bytes, shorter than its 8-byte fingerprint", type, n);
	h = be64(r->b);
	if (h != (uint64_t)hash)
		return msk_err_set(err, MSK_EPARSE, "", 0, 0, "not an %s message: fingerprint 0x%016llx, not 0x%016llx (another message type, or damaged)",
		                   type, (unsigned long long)h, (unsigned long long)(uint64_t)hash);
	r->pos = 8;
	return 0;
}

static int finish(rd *r)
{
	if (r->pos == r->n) return 0;
	return msk_err_set(r->err, MSK_EPARSE, "", 0, 0, "%s: %zu bytes after its last field at byte %zu (the message has %zu bytes)",
	                   r->type, r->n - r->pos, r->pos, r->n);
}

/* the least bytes one element of the arrays a count governs takes: a string
 * of 1 (length + NUL) and the doubles */
#define STR_MIN 5

void msk_lcmio_free_excitation(msk_excitation_t *msg)
{
	int i;
	if (!msg) return;
	if (msg->name) for (i = 0; i < msg->n; i++) free(msg->name[i]);
	free(msg->name);
	free(msg->u);
	memset(msg, 0, sizeof *msg);
}

int msk_lcmio_decode_excitation(const void *buf, size_t n, int maxn, msk_excitation_t *msg, msk_err *err)
{
	rd r;
	int rc;
	memset(msg, 0, sizeof *msg);
	if ((rc = start(&r, buf, n, "msk_excitation_t", __msk_excitation_t_get_hash(), err))) return rc;
	if ((rc = get_i64(&r, "utime", &msg->utime)) || (rc = get_f64(&r, "t", -1, -1, &msg->t)) ||
	    (rc = get_count(&r, "n", maxn, STR_MIN + 8, &msg->n)) || (rc = get_strs(&r, "name", msg->n, &msg->name)) ||
	    (rc = get_f64s(&r, "u", msg->n, &msg->u)) || (rc = finish(&r))) {
		msk_lcmio_free_excitation(msg);
		return rc;
	}
	return 0;
}

void msk_lcmio_free_imu(msk_imu_t *msg)
{
	int i;
	if (!msg) return;
	if (msg->name) for (i = 0; i < msg->n; i++) free(msg->name[i]);
	free(msg->name);
	free(msg->q);
	free(msg->gyro);
	free(msg->accel);
	free(msg->mag);
	memset(msg, 0, sizeof *msg);
}

int msk_lcmio_decode_imu(const void *buf, size_t n, int maxn, msk_imu_t *msg, msk_err *err)
{
	rd r;
	int rc;
	memset(msg, 0, sizeof *msg);
	if ((rc = start(&r, buf, n, "msk_imu_t", __msk_imu_t_get_hash(), err))) return rc;
	if ((rc = get_i64(&r, "utime", &msg->utime)) || (rc = get_f64(&r, "t", -1, -1, &msg->t)) ||
	    (rc = get_count(&r, "n", maxn, STR_MIN + 13 * 8, &msg->n)) || (rc = get_strs(&r, "name", msg->n, &msg->name)) ||
	    (rc = get_f64m(&r, "q", msg->n, 4, &msg->q)) || (rc = get_f64m(&r, "gyro", msg->n, 3, &msg->gyro)) ||
	    (rc = get_f64m(&r, "accel", msg->n, 3, &msg->accel)) || (rc = get_f64m(&r, "mag", msg->n, 3, &msg->mag)) ||
	    (rc = finish(&r))) {
		msk_lcmio_free_imu(msg);
		return rc;
	}
	return 0;
}

void msk_lcmio_free_state(msk_state_t *msg)
{
	int i;
	if (!msg) return;
	if (msg->coord) for (i = 0; i < msg->nq; i++) free(msg->coord[i]);
	if (msg->muscle) for (i = 0; i < msg->nm; i++) free(msg->muscle[i]);
	free(msg->coord); free(msg->q); free(msg->qd);
	free(msg->muscle); free(msg->activation); free(msg->force);
	memset(msg, 0, sizeof *msg);
}

int msk_lcmio_decode_state(const void *buf, size_t n, int maxnq, int maxnm, msk_state_t *msg, msk_err *err)
{
	rd r;
	int rc;
	memset(msg, 0, sizeof *msg);
	if ((rc = start(&r, buf, n, "msk_state_t", __msk_state_t_get_hash(), err))) return rc;
	/* nm's count comes after the coordinate arrays: the muscle arrays are
	 * only allocated once nm is known to fit what is left */
	if ((rc = get_i64(&r, "utime", &msg->utime)) || (rc = get_f64(&r, "t", -1, -1, &msg->t)) ||
	    (rc = get_count(&r, "nq", maxnq, STR_MIN + 2 * 8, &msg->nq)) ||
	    (rc = get_strs(&r, "coord", msg->nq, &msg->coord)) || (rc = get_f64s(&r, "q", msg->nq, &msg->q)) ||
	    (rc = get_f64s(&r, "qd", msg->nq, &msg->qd)) ||
	    (rc = get_count(&r, "nm", maxnm, STR_MIN + 2 * 8, &msg->nm)) ||
	    (rc = get_strs(&r, "muscle", msg->nm, &msg->muscle)) || (rc = get_f64s(&r, "activation", msg->nm, &msg->activation)) ||
	    (rc = get_f64s(&r, "force", msg->nm, &msg->force)) || (rc = finish(&r))) {
		msk_lcmio_free_state(msg);
		return rc;
	}
	return 0;
}

void msk_lcmio_free_torque(msk_torque_t *msg)
{
	int i;
	if (!msg) return;
	if (msg->coord) for (i = 0; i < msg->n; i++) free(msg->coord[i]);
	free(msg->coord);
	free(msg->tau);
	memset(msg, 0, sizeof *msg);
}

int msk_lcmio_decode_torque(const void *buf, size_t n, int maxn, msk_torque_t *msg, msk_err *err)
{
	rd r;
	int rc;
	memset(msg, 0, sizeof *msg);
	if ((rc = start(&r, buf, n, "msk_torque_t", __msk_torque_t_get_hash(), err))) return rc;
	if ((rc = get_i64(&r, "utime", &msg->utime)) || (rc = get_f64(&r, "t", -1, -1, &msg->t)) ||
	    (rc = get_count(&r, "n", maxn, STR_MIN + 8, &msg->n)) || (rc = get_strs(&r, "coord", msg->n, &msg->coord)) ||
	    (rc = get_f64s(&r, "tau", msg->n, &msg->tau)) || (rc = finish(&r))) {
		msk_lcmio_free_torque(msg);
		return rc;
	}
	return 0;
}

/* ---- the msk_state_t publisher ---- */
int msk_lcmio_publish_state(lcm_t *lc, const char *chan, const msk_model *m, double t,
                            int nq, const int *coord, const double *q, const double *qd,
                            int nm, const int *mus, const double *act, const double *force)
{
	msk_state_t st;
	struct timespec ts;
	char **names;
	int k, rc;
	if (!lc || !chan || !m || nq < 0 || nm < 0) return MSK_EINVAL;
	if (!(names = malloc(sizeof *names * (size_t)(nq + nm + 1)))) return MSK_ENOMEM;
	for (k = 0; k < nq; k++) names[k] = (char *)m->coord[coord[k]].name;
	for (k = 0; k < nm; k++) names[nq + k] = (char *)m->mus[mus[k]].name;
	clock_gettime(CLOCK_REALTIME, &ts);
	memset(&st, 0, sizeof st);
	st.utime = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
	st.t = t;
	st.nq = nq;
	st.coord = names;
	st.q = (double *)q;
	st.qd = (double *)qd;
	st.nm = nm;
	st.muscle = names + nq;
	st.activation = (double *)act;
	st.force = (double *)force;
	rc = msk_state_t_publish(lc, chan, &st);
	free(names);
	return rc ? MSK_EIO : 0;
}

/* ---- input URLs ---- */
int msk_lcmio_check_input_url(const char *url, msk_err *err)
{
	const char *a;
	if (!url || !*url) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "an empty LCM URL");
	if (strncmp(url, "file://", 7)) return 0;
	a = strchr(url, '?');
	if (a == url + 7 || url[7] == 0) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "%s: no log file in the URL", url);
	if (a && strstr(a, "mode="))
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "%s: an input log takes no mode= (mode=w would overwrite it)", url);
	return 0;
}

/* ---- the receiver ---- */
typedef struct held { void *data; size_t n; } held;

struct msk_lcmio_rx {
	lcm_t *lcm;
	lcm_subscription_t *sub;
	char label[128];
	int is_file, end, oom;
	long nrecv, ntaken, nexpect;  /* received; returned; events on the channel (file://) */
	held *q;                      /* received, not yet returned (a ring) */
	long qh, qn, qcap;
	void *cur;                    /* the bytes returned last */
};

static double mono(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint32_t be32(const unsigned char *p) { return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]; }

/* a file:// log before LCM reads it (LCM's own reader skips bytes until
 * the next sync word and allocates what an event's length says) */
int msk_lcmio_check_log(const char *path, const char *chan, long *nch, msk_err *err)
{
	FILE *fp;
	unsigned char h[28];
	char ch[1000];
	long nev = 0;
	long long off = 0, size;
	int rc = 0;
	*nch = 0;
	if (!(fp = fopen(path, "rb"))) return msk_err_set(err, MSK_EIO, path, 0, 0, "%s", strerror(errno));
	if (fseeko(fp, 0, SEEK_END) || (size = (long long)ftello(fp)) < 0 || fseeko(fp, 0, SEEK_SET)) {
		rc = msk_err_set(err, MSK_EIO, path, 0, 0, "cannot seek in the log: %s", strerror(errno));
		goto out;
	}
	if (size == 0) { rc = msk_err_set(err, MSK_EPARSE, path, 0, 0, "empty LCM log (no events)"); goto out; }
	while (off < size) {
		int32_t cl, dl;
		size_t got = fread(h, 1, sizeof h, fp);
		if (ferror(fp)) { rc = msk_err_set(err, MSK_EIO, path, 0, 0, "%s", strerror(errno)); goto out; }
		if (got < sizeof h) break;                   /* truncated (below) */
		if (be32(h) != 0xEDA1DA01u) {
			rc = msk_err_set(err, MSK_EPARSE, path, 0, 0, nev ? "damaged LCM log: byte %lld, after event %ld, is not the start of an event (sync word 0xEDA1DA01)"
			                                                : "not an LCM log: it does not start with the sync word 0xEDA1DA01 (byte %lld)", off, nev);
			goto out;
		}
		cl = (int32_t)be32(h + 20);
		dl = (int32_t)be32(h + 24);
		if (cl < 1 || cl > 999 || dl < 0) {
			rc = msk_err_set(err, MSK_EPARSE, path, 0, 0, "damaged LCM log: event %ld at byte %lld: %s %d", nev + 1, off,
			                 cl < 1 || cl > 999 ? "channel length (1 to 999)" : "negative data length", cl < 1 || cl > 999 ? (int)cl : (int)dl);
			goto out;
		}
		if (size - off - (long long)sizeof h < (long long)cl + dl) break;
		if (fread(ch, 1, (size_t)cl, fp) != (size_t)cl) { rc = msk_err_set(err, MSK_EIO, path, 0, 0, "read error"); goto out; }
		if ((size_t)cl == strlen(chan) && !memcmp(ch, chan, (size_t)cl)) ++*nch;
		if (fseeko(fp, dl, SEEK_CUR)) { rc = msk_err_set(err, MSK_EIO, path, 0, 0, "%s", strerror(errno)); goto out; }
		off += (long long)sizeof h + cl + dl;
		nev++;
	}
	if (off < size) {
		rc = msk_err_set(err, MSK_EPARSE, path, 0, 0,
		                 nev ? "truncated LCM log: the %lld bytes after event %ld are not a complete event"
		                     : "not an LCM log, or truncated: %lld bytes without a complete event",
		                 size - off, nev);
		goto out;
	}
	if (*nch == 0)
		rc = msk_err_set(err, MSK_ENOTFOUND, path, 0, 0, "no event on channel %s (%ld events on other channels; -c CHAN)", chan, nev);
out:
	fclose(fp);
	return rc;
}

/* the subscription's handler: a copy of the bytes, queued */
static void on_msg(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
	msk_lcmio_rx *rx = user;
	held *h;
	(void)ch;
	if (rx->oom) return;
	if (rx->qn == rx->qcap) {
		long c2 = rx->qcap ? 2 * rx->qcap : 8, k;
		held *nq = malloc(sizeof *nq * (size_t)c2);
		if (!nq) { rx->oom = 1; return; }
		for (k = 0; k < rx->qn; k++) nq[k] = rx->q[(rx->qh + k) % rx->qcap];
		free(rx->q);
		rx->q = nq;
		rx->qh = 0;
		rx->qcap = c2;
	}
	h = &rx->q[(rx->qh + rx->qn) % rx->qcap];
	h->n = rb->data_size;
	if (!(h->data = malloc(h->n + 1))) { rx->oom = 1; return; }
	if (h->n) memcpy(h->data, rb->data, h->n);
	rx->qn++;
	rx->nrecv++;
}

int msk_lcmio_rx_open(const char *url, const char *chan, msk_lcmio_rx **out, msk_err *err)
{
	msk_lcmio_rx *rx;
	char *u;
	int rc;
	*out = NULL;
	if ((rc = msk_lcmio_check_input_url(url, err))) return rc;
	if (!chan || !*chan) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "an empty LCM channel name");
	if (!(rx = calloc(1, sizeof *rx)) || !(u = malloc(strlen(url) + 16))) { free(rx); return MSK_ENOMEM; }
	snprintf(rx->label, sizeof rx->label, "LCM %s", chan);
	strcpy(u, url);
	rx->is_file = strncmp(url, "file://", 7) == 0;
	if (rx->is_file) {
		const char *qm = strchr(url, '?');
		size_t n = qm ? (size_t)(qm - url - 7) : strlen(url + 7);
		char *path = malloc(n + 1);
		if (!path) { free(u); free(rx); return MSK_ENOMEM; }
		memcpy(path, url + 7, n);
		path[n] = 0;
		rc = msk_lcmio_check_log(path, chan, &rx->nexpect, err);
		free(path);
		if (rc) { free(u); free(rx); return rc; }
		/* a log reads as fast as it can unless the URL asks for a speed */
		if (!qm || !strstr(qm, "speed=")) strcat(u, qm ? "&speed=0" : "?speed=0");
	}
	rx->lcm = lcm_create(u);
	free(u);
	if (!rx->lcm) { free(rx); return msk_err_set(err, MSK_EIO, "", 0, 0, "%s: cannot open LCM", url); }
	if (!(rx->sub = lcm_subscribe(rx->lcm, chan, on_msg, rx))) {
		msk_lcmio_rx_free(rx);
		return msk_err_set(err, MSK_EIO, "", 0, 0, "%s: cannot subscribe to %s", url, chan);
	}
	lcm_subscription_set_queue_capacity(rx->sub, 1000);
	*out = rx;
	return 0;
}

int msk_lcmio_rx_next(msk_lcmio_rx *rx, double idle, const void **data, size_t *size, msk_err *err)
{
	double t0 = mono();
	held h;
	free(rx->cur);
	rx->cur = NULL;
	*data = NULL;
	*size = 0;
	while (rx->qn == 0 && !rx->end && !rx->oom) {
		double wait = idle - (mono() - t0);
		int r;
		if (!(wait > 0)) { rx->end = MSK_LCMIO_IDLE; break; }
		r = lcm_handle_timeout(rx->lcm, wait > 1e6 ? 1000000000 : (int)ceil(wait * 1000));
		if (r < 0) {
			if (!rx->is_file) return msk_err_set(err, MSK_EIO, rx->label, 0, 0, "LCM receive failed");
			rx->end = MSK_LCMIO_LOG_END;          /* the file provider's end of the log */
		}
	}
	if (rx->oom) return msk_err_set(err, MSK_ENOMEM, rx->label, 0, 0, "out of memory");
	if (rx->qn == 0) {
		if (rx->end == MSK_LCMIO_LOG_END && rx->nrecv < rx->nexpect)
			return msk_err_set(err, MSK_EIO, rx->label, 0, 0, "%ld of the log's %ld events on the channel did not arrive",
			                   rx->nexpect - rx->nrecv, rx->nexpect);
		return 0;
	}
	h = rx->q[rx->qh];
	rx->qh = (rx->qh + 1) % rx->qcap;
	rx->qn--;
	rx->ntaken++;
	rx->cur = h.data;
	*data = h.data;
	*size = h.n;
	return 1;
}

int msk_lcmio_rx_end(const msk_lcmio_rx *rx) { return rx->end; }
const char *msk_lcmio_rx_label(const msk_lcmio_rx *rx) { return rx->label; }
long msk_lcmio_rx_number(const msk_lcmio_rx *rx) { return rx->ntaken; }

void msk_lcmio_rx_place(const msk_lcmio_rx *rx, msk_err *err)
{
	if (!err) return;
	snprintf(err->file, sizeof err->file, "%s", rx->label);
	err->line = rx->ntaken;
	err->col = 0;
}

void msk_lcmio_rx_free(msk_lcmio_rx *rx)
{
	long k;
	if (!rx) return;
	if (rx->lcm) {
		if (rx->sub) lcm_unsubscribe(rx->lcm, rx->sub);
		lcm_destroy(rx->lcm);
	}
	for (k = 0; k < rx->qn; k++) free(rx->q[(rx->qh + k) % rx->qcap].data);
	free(rx->q);
	free(rx->cur);
	free(rx);
}
