/* SPDX-License-Identifier: BSD-2-Clause */
/* test_fmt.c -- msk_fmt_num against snprintf("%.10g"), byte for byte, on
 * random doubles (bit patterns, log-uniform magnitudes), values next to the
 * decimal rounding boundaries, exact decimal ties (printf rounds them to
 * even), powers of ten and their neighbours, the style switches (1e-4 and
 * 1e10) and the extremes.  Argument: samples per random class [250000; 40000
 * under the sanitizers]. */
#include "msk.h"
#include "tap.h"

#include <float.h>
#include <stdint.h>
#include <stdlib.h>

static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static uint64_t rnd(void)                /* xorshift64* */
{
	rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
	return rng * 2685821657736338717ULL;
}
static double urand(void) { return (double)(rnd() >> 11) / 9007199254740992.0; }

static long nchk, nbad;
static char bad_got[64], bad_want[64];
static double bad_v;

/* the reference, with msk_fmt_num's own special cases */
static void ref(char *b, size_t n, double v)
{
	if (isnan(v)) snprintf(b, n, "NaN");
	else if (isinf(v)) snprintf(b, n, v > 0 ? "Inf" : "-Inf");
	else snprintf(b, n, "%.10g", v == 0 ? 0.0 : v);
}

static void check(double v)
{
	char got[64], want[64];
	int lg = msk_fmt_num(got, sizeof got, v);
	ref(want, sizeof want, v);
	nchk++;
	if (strcmp(got, want) || lg != (int)strlen(want)) {
		if (!nbad++) {
			bad_v = v;
			snprintf(bad_got, sizeof bad_got, "%s", got);
			snprintf(bad_want, sizeof bad_want, "%s", want);
		}
	}
}
static void check_pm(double v) { check(v); check(-v); }

static void report(const char *what)
{
	if (nbad)
		ok(0, "%s: %ld of %ld values differ from %%.10g; first: got '%s' want '%s' for %.17g",
		   what, nbad, nchk, bad_got, bad_want, bad_v);
	else
		ok(1, "%s: %ld values byte-identical to %%.10g", what, nchk);
	nchk = nbad = 0;
}

/* msk_step_count: the one bound on counts from user numbers */
static void test_step_count(void)
{
	long n = -1;
	ok(msk_step_count(1, 0.001, 1e-9, 1000000, &n) == 0 && n == 1000, "1 s of 1 ms steps: %ld", n);
	ok(msk_step_count(0.0299999999, 0.01, 1e-6, 100, &n) == 0 && n == 3, "slack 1e-6 counts 0.0299999999 / 0.01 as 3: %ld", n);
	ok(msk_step_count(0.025, 0.01, 0.5, 100, &n) == 0 && n == 3, "slack 0.5 rounds 2.5 to 3: %ld", n);
	n = 7;
	ok(msk_step_count(1e17, 0.001, 1e-9, MSK_SIM_MAX_STEPS, &n) == MSK_ERANGE && n == 7, "1e17 s of 1 ms steps: MSK_ERANGE, count untouched");
	ok(msk_step_count(1e10, 0.001, 0.5, 2147483647L, &n) == MSK_ERANGE, "1e13 steps over an int's range: MSK_ERANGE");
	ok(msk_step_count(INFINITY, 0.001, 0, 100, &n) == MSK_ERANGE, "inf: MSK_ERANGE");
	ok(msk_step_count(NAN, 0.001, 0, 100, &n) == MSK_ERANGE, "NaN: MSK_ERANGE");
	ok(msk_step_count(-1, 0.001, 0, 100, &n) == MSK_ERANGE, "negative span: MSK_ERANGE");
	ok(msk_step_count(1, 0, 0, 100, &n) == MSK_ERANGE && msk_step_count(1, -1, 0, 100, &n) == MSK_ERANGE, "step <= 0: MSK_ERANGE");
	ok(msk_step_count(1e308, 1e-308, 0, 9223372036854775807L, &n) == MSK_ERANGE, "a count beyond a long: MSK_ERANGE");
	ok(msk_step_count(100, 1, 0, 100, &n) == 0 && n == 100, "the count equal to max is allowed");
}

int main(int argc, char **argv)
{
	const char *san = getenv("MSK_SAN");
	long n = argc > 1 ? atol(argv[1]) : (san && !strcmp(san, "1") ? 40000 : 250000), i;
	int k, j;
	char b[64], tiny[4];

	/* msk_num: the value for messages, as msk_fmt_num prints it (a range
	 * message once said "excitation 1 outside [0, 1]" for 1.0000001) */
	ok(!strcmp(msk_num(1.0000001).s, "1.0000001"), "msk_num(1.0000001) = %s", msk_num(1.0000001).s);
	ok(!strcmp(msk_num(-2.5e-7).s, "-2.5e-07"), "msk_num(-2.5e-7) = %s", msk_num(-2.5e-7).s);
	ok(!strcmp(msk_num(1e308).s, "1e+308"), "msk_num(1e308) = %s", msk_num(1e308).s);
	test_step_count();

	/* any bit pattern (all exponents, NaNs, infinities, subnormals) */
	for (i = 0; i < n; i++) {
		uint64_t u = rnd();
		double v;
		memcpy(&v, &u, sizeof v);
		check(v);
	}
	report("random bit patterns");

	/* log-uniform magnitudes over the range the fast path covers and beyond */
	for (i = 0; i < n; i++) check_pm(pow(10, -20 + 62 * urand()));
	for (i = 0; i < n; i++) check_pm(pow(10, -6 + 12 * urand()));   /* table values */
	report("log-uniform 1e-20..1e42 and 1e-6..1e6");

	/* next to the rounding boundaries: the doubles nearest the midpoint
	 * (N + 1/2) 10^(X-9) between two 10-digit outputs, and a few ulps away */
	for (i = 0; i < n; i++) {
		uint64_t N = 1000000000ULL + rnd() % 9000000000ULL;
		int X = -16 + (int)(rnd() % 60);
		double v;
		snprintf(b, sizeof b, "%llu5e%d", (unsigned long long)N, X - 10);
		v = strtod(b, NULL);
		check_pm(v);
		for (k = 1; k <= 2; k++) {
			double up = v, dn = v;
			for (j = 0; j < k; j++) { up = nextafter(up, INFINITY); dn = nextafter(dn, 0); }
			check_pm(up);
			check_pm(dn);
		}
	}
	report("next to rounding boundaries");

	/* exact decimal ties: 11 significant digits ending in 5, as dyadic
	 * fractions (I + odd/2^s) and as integers (x 10^j, x 2^j) */
	for (i = 0; i < n; i++) {
		int digits = 1 + (int)(rnd() % 10), s = 1 + (int)(rnd() % 12);
		uint64_t lo = 1, I;
		for (k = 1; k < digits; k++) lo *= 10;
		I = lo + rnd() % (9 * lo);
		check_pm((double)I + (double)(2 * (rnd() % (1u << (s - 1))) + 1) / (double)(1u << s));
		{
			uint64_t T = (1000000000ULL + rnd() % 9000000000ULL) * 10 + 5;
			double v = (double)T;
			check_pm(v);
			for (k = 0; k < 5; k++) { v *= 10; check_pm(v); }
			check_pm(ldexp((double)T, (int)(rnd() % 40) - 20));
		}
	}
	report("exact decimal ties");

	/* powers of ten, 0.5, 9.9999999995 10^k and neighbours; style switches */
	for (k = -330; k <= 310; k++) {
		double bases[4] = { 1, 5, 9.9999999995, 9.99999999949999 };
		for (j = 0; j < 4; j++) {
			double v = bases[j] * pow(10, k), up = v, dn = v;
			int u;
			check_pm(v);
			for (u = 0; u < 4; u++) {
				up = nextafter(up, INFINITY);
				dn = nextafter(dn, 0);
				check_pm(up);
				check_pm(dn);
			}
		}
	}
	for (i = 0; i <= 200000; i++) { check_pm((double)i); check_pm(i / 1000.0); check_pm(i * 0.1); }
	{
		double ex[] = { DBL_MAX, DBL_MIN, DBL_TRUE_MIN, DBL_EPSILON, 1e-4, 0.0001, 0.00009999999999,
		                0.000099999999995, 0.0000999999999949, 9999999999.0, 9999999999.5,
		                9999999999.499999, 1e10, 1234567890.5, 1234567891.5, 0.1, 0.2, 0.3, 1.0 / 3,
		                2.0 / 3, 3.14159265358979323846, 1e22, 1e23, 1.7976931348623157e308, 4.9e-324, 2.2250738585072014e-308,
		                0.5, 1.5, 2.5, 123456789.25, 123456789.75, 100, 1e15, 1e16, 1e17,
		                9007199254740992.0, 9007199254740993.0, 18446744073709551616.0,
		                340282366920938463463374607431768211456.0, 1e38, 1e39, 1e-13, 1e-14 };
		for (k = 0; k < (int)(sizeof ex / sizeof ex[0]); k++) check_pm(ex[k]);
	}
	check(0.0); check(-0.0); check(NAN); check(-NAN); check(INFINITY); check(-INFINITY);
	report("powers of ten, integers, style switches, extremes");

	/* truncation follows snprintf: the length that would have been written */
	{
		int r = msk_fmt_num(tiny, sizeof tiny, -123.456);
		ok(r == 8 && !strcmp(tiny, "-12"), "short buffer: returns 8, writes '-12' (got %d, '%s')", r, tiny);
		r = msk_fmt_num(NULL, 0, 0.25);
		ok(r == 4, "zero-size buffer: returns the length 4 (got %d)", r);
	}
	msk_fmt_num(b, sizeof b, -0.0);
	ok(!strcmp(b, "0"), "-0 prints as 0 ('%s')", b);
	return tap_done();
}
