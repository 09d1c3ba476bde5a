/* SPDX-License-Identifier: BSD-2-Clause */
/* test_cli.c -- the option parsers the tools share (lib/cli.c):
 * msk_cli_num (every numeric option) and msk_cli_range. */
#include "msk.h"
#include "tap.h"

int main(void)
{
	double v = -7, lo, hi, st;
	ok(msk_cli_num("1.5", 0, 2, &v) == 0 && v == 1.5, "1.5 in [0, 2]");
	ok(msk_cli_num("1e3", 0, 1e4, &v) == 0 && v == 1000, "1e3 = 1000");
	ok(msk_cli_num("-0.25", -1, 0, &v) == 0 && v == -0.25, "-0.25 in [-1, 0]");
	ok(msk_cli_num("0", 0, 0, &v) == 0 && v == 0, "the bounds are inside");
	v = -7;
	ok(msk_cli_num("3", 0, 2, &v) == MSK_ERANGE && v == 3, "3 outside [0, 2]: MSK_ERANGE, value set");
	ok(msk_cli_num("-1e-9", 0, 2, &v) == MSK_ERANGE, "-1e-9 below 0");
	v = -7;
	ok(msk_cli_num("5x", 0, 10, &v) == MSK_EPARSE && v == -7, "5x: trailing text, MSK_EPARSE, value untouched");
	ok(msk_cli_num("", 0, 10, &v) == MSK_EPARSE, "empty string");
	ok(msk_cli_num("x", 0, 10, &v) == MSK_EPARSE, "x");
	ok(msk_cli_num("nan", -HUGE_VAL, HUGE_VAL, &v) == MSK_EPARSE, "nan refused whatever the bounds");
	ok(msk_cli_num("inf", -HUGE_VAL, HUGE_VAL, &v) == MSK_EPARSE, "inf refused whatever the bounds");
	ok(msk_cli_num("1e400", -HUGE_VAL, HUGE_VAL, &v) == MSK_EPARSE, "1e400 (overflow) refused");
	ok(msk_cli_num("1e-400", -HUGE_VAL, HUGE_VAL, &v) == MSK_EPARSE, "1e-400 (underflow) refused");
	ok(msk_cli_num("2 ", 0, 10, &v) == MSK_EPARSE, "'2 ': trailing blank refused");
	ok(msk_cli_range("0:120:5", &lo, &hi, &st) == 0 && lo == 0 && hi == 120 && st == 5, "0:120:5");
	ok(msk_cli_range("10:20", &lo, &hi, &st) == 0 && st == 1, "10:20 (step 1)");
	ok(msk_cli_range("10", &lo, &hi, &st) == MSK_EPARSE, "10 alone refused");
	return tap_done();
}
