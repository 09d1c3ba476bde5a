/* SPDX-License-Identifier: BSD-2-Clause */
/* fuzz_lcm.c -- libFuzzer harness of the checked LCM decoders (lib/lcmio.c).
 * Byte 0 % 4 picks the type (0 msk_imu_t, 1 msk_excitation_t, 2 msk_state_t,
 * 3 msk_torque_t);
 * the rest is the message after its 8-byte fingerprint, which the harness puts
 * in front (so the fuzzer works on the fields, not on guessing 64 bits).
 * Beyond "no crash, no leak, no huge allocation" (ASan, LSan, libFuzzer's
 * -malloc_limit_mb), a message the decoder accepts must encode back with
 * lcm-gen's encoder to exactly the bytes it came from. */
#include "msk_lcmio.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define CAP 64      /* the counts accepted (msk_imu_t: 16, as imu2angles) */

static void put64(unsigned char *p, int64_t h)
{
	uint64_t u = (uint64_t)h;
	int k;
	for (k = 7; k >= 0; k--) { p[k] = (unsigned char)(u & 255); u >>= 8; }
}

static void same(const unsigned char *m, size_t n, const unsigned char *e, int len)
{
	if (len < 0 || (size_t)len != n || memcmp(m, e, n)) __builtin_trap();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	unsigned char *m, *e;
	size_t n;
	int type, len, rc;
	msk_err err;
	if (size < 1) return 0;
	type = data[0] % 4;
	n = size - 1 + 8;
	if (!(m = malloc(n)) || !(e = malloc(n + 1))) { free(m); return 0; }
	put64(m, type == 0 ? __msk_imu_t_get_hash() : type == 1 ? __msk_excitation_t_get_hash() :
	         type == 2 ? __msk_state_t_get_hash() : __msk_torque_t_get_hash());
	memcpy(m + 8, data + 1, size - 1);
	err.msg[0] = 0;
	if (type == 0) {
		msk_imu_t x;
		if ((rc = msk_lcmio_decode_imu(m, n, 16, &x, &err)) == 0) {
			len = msk_imu_t_encode(e, 0, (int)n + 1, &x);
			same(m, n, e, len);
			msk_lcmio_free_imu(&x);
		}
	} else if (type == 1) {
		msk_excitation_t x;
		if ((rc = msk_lcmio_decode_excitation(m, n, CAP, &x, &err)) == 0) {
			len = msk_excitation_t_encode(e, 0, (int)n + 1, &x);
			same(m, n, e, len);
			msk_lcmio_free_excitation(&x);
		}
	} else if (type == 2) {
		msk_state_t x;
		if ((rc = msk_lcmio_decode_state(m, n, CAP, CAP, &x, &err)) == 0) {
			len = msk_state_t_encode(e, 0, (int)n + 1, &x);
			same(m, n, e, len);
			msk_lcmio_free_state(&x);
		}
	} else {
		msk_torque_t x;
		if ((rc = msk_lcmio_decode_torque(m, n, CAP, &x, &err)) == 0) {
			len = msk_torque_t_encode(e, 0, (int)n + 1, &x);
			same(m, n, e, len);
			msk_lcmio_free_torque(&x);
		}
	}
	/* a refusal is a negative code with a message */
	if (rc != 0 && (rc > 0 || !err.msg[0])) __builtin_trap();
	free(m);
	free(e);
	return 0;
}
