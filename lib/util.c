/* SPDX-License-Identifier: BSD-2-Clause */
/* util.c -- error codes and messages, number formatting. */
#include "msk.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

const char *msk_strerror(int code)
{
	switch (code) {
	case MSK_OK: return "success";
	case MSK_ENOMEM: return "out of memory";
	case MSK_EIO: return "input/output error";
	case MSK_EPARSE: return "malformed input";
	case MSK_ERANGE: return "value out of range";
	case MSK_ENOTFOUND: return "unknown name";
	case MSK_EINVAL: return "invalid argument";
	case MSK_ECONVERGE: return "did not converge";
	case MSK_EDIVERGE: return "simulation diverged";
	case MSK_EUNSUP: return "not supported";
	case MSK_ECHECK: return "model check failed";
	}
	return "unknown error";
}

int msk_err_set(msk_err *err, int code, const char *file, long line, int col,
                const char *fmt, ...)
{
	if (err) {
		va_list ap;
		snprintf(err->file, sizeof err->file, "%s", file ? file : "");
		err->line = line;
		err->col = col;
		va_start(ap, fmt);
		vsnprintf(err->msg, sizeof err->msg, fmt, ap);
		va_end(ap);
	}
	return code;
}

void msk_err_format(const msk_err *err, char *buf, size_t n)
{
	if (!err || n == 0) { if (n) buf[0] = 0; return; }
	if (err->file[0] && err->line > 0 && err->col > 0)
		snprintf(buf, n, "%s:%ld:%d: %s", err->file, err->line, err->col, err->msg);
	else if (err->file[0] && err->line > 0)
		snprintf(buf, n, "%s:%ld: %s", err->file, err->line, err->msg);
	else if (err->file[0])
		snprintf(buf, n, "%s: %s", err->file, err->msg);
	else
		snprintf(buf, n, "%s", err->msg);
}

/* ---- %.10g without printf ----
 * printf's %g spends most of its time in multi-precision arithmetic; for the
 * magnitudes tables hold (about 1e-13 .. 1e38) the 10 significant digits can
 * be had exactly with 128-bit integers: |v| = m 2^k (m < 2^53), and the
 * digits are N = round(m 2^k 10^(9-X)) with ties to even (printf's rounding
 * in the default rounding mode), X the decimal exponent of the rounded value.
 * Outside that range (or without a 128-bit type) it is snprintf itself.  The
 * output is byte-identical to snprintf("%.10g") (tests/unit/test_fmt.c). */
#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 u128;

static u128 pow10_u128(int p)    /* 0 <= p <= 38 */
{
	static const uint64_t t[20] = {
		1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL, 10000000ULL,
		100000000ULL, 1000000000ULL, 10000000000ULL, 100000000000ULL, 1000000000000ULL,
		10000000000000ULL, 100000000000000ULL, 1000000000000000ULL, 10000000000000000ULL,
		100000000000000000ULL, 1000000000000000000ULL, 10000000000000000000ULL };
	return p < 20 ? (u128)t[p] : (u128)t[19] * t[p - 19];
}

/* N = round(m 2^k 10^p) (ties to even) into *N: 0, or -1 when out of reach */
static int scaled_round(uint64_t m, int k, int p, uint64_t *N)
{
	u128 num, den, q, r;
	if (p >= 0) {
		if (p > 22 || k >= 0 || k < -120) return -1;
		num = (u128)m * pow10_u128(p);          /* < 2^53 10^22 < 2^127 */
		q = num >> -k;
		r = num & (((u128)1 << -k) - 1);
		den = (u128)1 << -k;
	} else {
		if (-p > 27) return -1;
		den = pow10_u128(-p);                   /* < 2^90 */
		if (k >= 0) {
			if (k > 73) return -1;
			num = (u128)m << k;             /* < 2^127 */
		} else {
			if (-k > 36) return -1;
			num = m;
			den <<= -k;                     /* < 2^126 */
		}
		q = num / den;
		r = num - q * den;
	}
	if (q >> 63) return -1;
	if (2 * r > den || (2 * r == den && (q & 1))) q++;
	*N = (uint64_t)q;
	return 0;
}

/* %.10g of a finite nonzero v into b (>= 24 bytes): its length, or -1 */
static int fmt_g10(char *b, double v)
{
	static const uint64_t E9 = 1000000000ULL, E10 = 10000000000ULL;
	double x = fabs(v);
	int e2, X, i, n = 0, it;
	uint64_t m, N = 0;
	char d[10];
	m = (uint64_t)ldexp(frexp(x, &e2), 53);     /* x = m 2^(e2-53), exact */
	X = (int)floor(log10(x));
	for (it = 0; ; it++) {
		if (it > 3 || scaled_round(m, e2 - 53, 9 - X, &N)) return -1;
		if (N >= E10) X++;
		else if (N < E9) X--;
		else break;
	}
	for (i = 9; i >= 0; i--) { d[i] = (char)('0' + N % 10); N /= 10; }
	int nd = 10;                                /* significant digits kept */
	while (nd > 1 && d[nd - 1] == '0') nd--;
	if (v < 0) b[n++] = '-';
	if (X >= -4 && X < 10) {                    /* style f */
		if (X >= 0) {
			for (i = 0; i <= X; i++) b[n++] = i < nd ? d[i] : '0';
			if (nd > X + 1) {
				b[n++] = '.';
				for (; i < nd; i++) b[n++] = d[i];
			}
		} else {
			b[n++] = '0';
			b[n++] = '.';
			for (i = 0; i < -X - 1; i++) b[n++] = '0';
			for (i = 0; i < nd; i++) b[n++] = d[i];
		}
	} else {                                    /* style e */
		int ax = X < 0 ? -X : X;
		b[n++] = d[0];
		if (nd > 1) {
			b[n++] = '.';
			for (i = 1; i < nd; i++) b[n++] = d[i];
		}
		b[n++] = 'e';
		b[n++] = X < 0 ? '-' : '+';
		if (ax >= 100) b[n++] = (char)('0' + ax / 100);
		b[n++] = (char)('0' + ax / 10 % 10);
		b[n++] = (char)('0' + ax % 10);
	}
	b[n] = 0;
	return n;
}
#endif

int msk_fmt_num(char *buf, size_t n, double v)
{
	if (isnan(v)) return snprintf(buf, n, "NaN");
	if (isinf(v)) return snprintf(buf, n, v > 0 ? "Inf" : "-Inf");
	if (v == 0) v = 0; /* no "-0" */
#if defined(__SIZEOF_INT128__)
	if (v != 0) {
		char b[32];
		int len = fmt_g10(b, v);
		if (len >= 0) {
			if (n > 0) {
				size_t c = (size_t)len < n - 1 ? (size_t)len : n - 1;
				memcpy(buf, b, c);
				buf[c] = 0;
			}
			return len;
		}
	}
#endif
	return snprintf(buf, n, "%.10g", v);
}

msk_numstr msk_num(double v)
{
	msk_numstr b;
	msk_fmt_num(b.s, sizeof b.s, v);
	return b;
}

int msk_print_num(FILE *fp, double v)
{
	char b[40];
	msk_fmt_num(b, sizeof b, v);
	return fputs(b, fp) < 0 ? MSK_EIO : 0;
}

/* ---- provenance ---- */
static char *cmdline;      /* set once by the tool at start */

const char *msk_prov_command(void) { return cmdline ? cmdline : ""; }

void msk_prov_set(int argc, char *const *argv)
{
	size_t n = 32, k = 0;
	int i;
	char *s;
	const char *base;
	for (i = 0; i < argc; i++) n += 4 * strlen(argv[i]) + 3;
	free(cmdline);
	if (!(cmdline = s = malloc(n))) return;
	for (i = 0; i < argc; i++) {
		const char *a = argv[i], *p;
		int plain = *a != 0;
		if (i == 0 && (base = strrchr(a, '/'))) a = base + 1;      /* the tool's name */
		for (p = a; *p; p++)
			if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=,.:/@%^", *p)) plain = 0;
		if (i) s[k++] = ' ';
		if (plain) { memcpy(s + k, a, strlen(a)); k += strlen(a); continue; }
		s[k++] = '\'';
		for (p = a; *p; p++) {
			if (*p == '\'') { memcpy(s + k, "'\\''", 4); k += 4; }
			else if (*p == '\n' || *p == '\r') s[k++] = ' ';        /* one line */
			else s[k++] = *p;
		}
		s[k++] = '\'';
	}
	snprintf(s + k, n - k, "  # msk %s", MSK_VERSION);
}

/* ---- clocks and progress ---- */
double msk_wall_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void msk_progress_start(msk_progress *p, const char *what, const char *unit, double total, double every)
{
	memset(p, 0, sizeof *p);
	snprintf(p->what, sizeof p->what, "%s", what ? what : "");
	snprintf(p->unit, sizeof p->unit, "%s", unit ? unit : "");
	p->total = isfinite(total) && total > 0 ? total : 0;
	p->every = every > 0 ? every : 0.5;
	p->t0 = p->last = msk_wall_s();
}

const char *msk_progress_line(msk_progress *p, double done)
{
	double now = msk_wall_s(), el = now - p->t0;
	int end = p->total > 0 && done >= p->total;
	if (!end && now - p->last < p->every) return NULL;
	p->last = now;
	if (p->total > 0) {
		double f = done / p->total, left = f > 0 ? el * (1 - f) / f : NAN;
		if (f > 1) f = 1;
		if (end) snprintf(p->line, sizeof p->line, "%s: %.4g of %.4g %s (100 %%), %.1f s", p->what, done, p->total, p->unit, el);
		else if (isfinite(left)) snprintf(p->line, sizeof p->line, "%s: %.4g of %.4g %s (%.0f %%), %.1f s, about %.1f s left",
		                                  p->what, done, p->total, p->unit, 100 * f, el, left);
		else snprintf(p->line, sizeof p->line, "%s: %.4g of %.4g %s (0 %%), %.1f s", p->what, done, p->total, p->unit, el);
	} else snprintf(p->line, sizeof p->line, "%s: %.4g %s, %.1f s", p->what, done, p->unit, el);
	return p->line;

}

int msk_step_count(double span, double step, double slack, long max, long *n)
{
	double c;
	if (!isfinite(span) || !isfinite(step) || !(step > 0) || !isfinite(slack)) return MSK_ERANGE;
	c = floor(span / step + slack);
	if (!(c >= 0) || !(c <= (double)max) || !(c < 9e18)) return MSK_ERANGE;
	*n = (long)c;
	return MSK_OK;
}

void msk_rng_seed(msk_rng *r, unsigned long long seed)
{
	r->s = seed;
}

unsigned long long msk_rng_next(msk_rng *r)
{
	uint64_t z = (uint64_t)(r->s += 0x9e3779b97f4a7c15ULL);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

double msk_rng_uniform(msk_rng *r)
{
	return ((double)(msk_rng_next(r) >> 11) + 0.5) * 0x1p-53;
}

double msk_rng_normal(msk_rng *r)
{
	double u1 = msk_rng_uniform(r), u2 = msk_rng_uniform(r);
	return sqrt(-2 * log(u1)) * cos(2 * MSK_PI * u2);
}
