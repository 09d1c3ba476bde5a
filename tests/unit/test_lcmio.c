/* SPDX-License-Identifier: BSD-2-Clause */
/* test_lcmio.c -- checked LCM decoders, the msk_state_t publisher and the
 * receiver (lib/lcmio.c), against messages made here with lcm-gen's encoder
 * and then damaged byte by byte: every truncation, negative, zero and huge
 * string lengths, strings without their NUL, huge and negative counts,
 * fingerprints of another type, bytes after the end; and LCM logs damaged
 * the same way.  The expected offsets are those of the LCM wire format
 * (fingerprint 8 bytes, int64 8, double 8, int32 4, string 4 + length). */
#include "msk.h"
#include "msk_lcmio.h"
#include "tap.h"

#include <lcm/eventlog.h>
#include <malloc.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

static void put32(unsigned char *p, uint32_t v) { p[0] = v >> 24; p[1] = v >> 16; p[2] = v >> 8; p[3] = v; }

static unsigned char *dup_bytes(const unsigned char *b, size_t n)
{
	unsigned char *c = malloc(n ? n : 1);
	if (n) memcpy(c, b, n);
	return c;
}

/* bytes in use on the heap (glibc; 0 under ASan, whose leak checker covers it) */
static size_t heap_used(void) { return mallinfo2().uordblks; }

/* ---- valid messages from the generated encoder ---- */
static char *exc_names[2] = { "bflh_r", "recfem_r" };
static double exc_u[2] = { 0.25, 1 };

static unsigned char *enc_exc(size_t *n)
{
	msk_excitation_t m;
	unsigned char *b;
	m.utime = 1234567890123LL; m.t = 0.015; m.n = 2; m.name = exc_names; m.u = exc_u;
	*n = (size_t)msk_excitation_t_encoded_size(&m);
	b = malloc(*n);
	if (msk_excitation_t_encode(b, 0, (int)*n, &m) != (int)*n) { free(b); return NULL; }
	return b;
}

static char *imu_names[2] = { "pelvis", "femur_r" };
static double iq[2][4] = { { 1, 0, 0, 0 }, { 0.5, 0.5, -0.5, 0.5 } }, ig[2][3] = { { 0.1, 0.2, 0.3 }, { -1, -2, -3 } };
static double ia[2][3] = { { 0, 0, 9.80665 }, { 1e-300, -0.0, 4 } }, imag[2][3] = { { NAN, NAN, NAN }, { 0.3, 0, -0.5 } };

static unsigned char *enc_imu(size_t *n)
{
	msk_imu_t m;
	double *q[2] = { iq[0], iq[1] }, *g[2] = { ig[0], ig[1] }, *a[2] = { ia[0], ia[1] }, *mg[2] = { imag[0], imag[1] };
	unsigned char *b;
	m.utime = -5; m.t = 2.5; m.n = 2; m.name = imu_names; m.q = q; m.gyro = g; m.accel = a; m.mag = mg;
	*n = (size_t)msk_imu_t_encoded_size(&m);
	b = malloc(*n);
	if (msk_imu_t_encode(b, 0, (int)*n, &m) != (int)*n) { free(b); return NULL; }
	return b;
}

static char *st_coord[3] = { "hip_flexion_r", "knee_angle_r", "pelvis_ty" }, *st_mus[2] = { "bflh_r", "soleus_r" };
static double sq[3] = { 0.5, -1.25, 0.93 }, sqd[3] = { 1, 2, 3 }, sa[2] = { 0.01, 0.99 }, sf[2] = { 12.5, 3000 };

static unsigned char *enc_state(size_t *n)
{
	msk_state_t m;
	unsigned char *b;
	m.utime = 42; m.t = 1e-3; m.nq = 3; m.coord = st_coord; m.q = sq; m.qd = sqd;
	m.nm = 2; m.muscle = st_mus; m.activation = sa; m.force = sf;
	*n = (size_t)msk_state_t_encoded_size(&m);
	b = malloc(*n);
	if (msk_state_t_encode(b, 0, (int)*n, &m) != (int)*n) { free(b); return NULL; }
	return b;
}

static char *tq_coord[2] = { "hip_flexion_r", "knee_angle_r" };
static double tq_tau[2] = { 12.5, -3.75 };

static unsigned char *enc_torque(size_t *n)
{
	msk_torque_t m;
	unsigned char *b;
	m.utime = 77; m.t = 0.25; m.n = 2; m.coord = tq_coord; m.tau = tq_tau;
	*n = (size_t)msk_torque_t_encoded_size(&m);
	b = malloc(*n);
	if (msk_torque_t_encode(b, 0, (int)*n, &m) != (int)*n) { free(b); return NULL; }
	return b;
}

/* the four decoders behind one signature (caps: 80 muscles, 16 sensors, 50 coordinates) */
enum { T_EXC, T_IMU, T_STATE, T_TORQUE, NTYPE };
static const char *tname[NTYPE] = { "msk_excitation_t", "msk_imu_t", "msk_state_t", "msk_torque_t" };
static int decode(int type, const void *b, size_t n, msk_err *err, int *zeroed)
{
	int rc;
	if (type == T_EXC) {
		msk_excitation_t m;
		rc = msk_lcmio_decode_excitation(b, n, 80, &m, err);
		*zeroed = !m.name && !m.u && !m.n;
		if (!rc) msk_lcmio_free_excitation(&m);
	} else if (type == T_IMU) {
		msk_imu_t m;
		rc = msk_lcmio_decode_imu(b, n, 16, &m, err);
		*zeroed = !m.name && !m.q && !m.gyro && !m.accel && !m.mag && !m.n;
		if (!rc) msk_lcmio_free_imu(&m);
	} else if (type == T_STATE) {
		msk_state_t m;
		rc = msk_lcmio_decode_state(b, n, 50, 80, &m, err);
		*zeroed = !m.coord && !m.q && !m.muscle && !m.force && !m.nq && !m.nm;
		if (!rc) msk_lcmio_free_state(&m);
	} else {
		msk_torque_t m;
		rc = msk_lcmio_decode_torque(b, n, 50, &m, err);
		*zeroed = !m.coord && !m.tau && !m.n;
		if (!rc) msk_lcmio_free_torque(&m);
	}
	return rc;
}

static unsigned char *enc_type(int type, size_t *n)
{
	return type == T_EXC ? enc_exc(n) : type == T_IMU ? enc_imu(n) : type == T_STATE ? enc_state(n) : enc_torque(n);
}

static int same_d(double a, double b) { return !memcmp(&a, &b, sizeof a); }   /* bit for bit: NaN, -0 */

static void round_trip(void)
{
	size_t n, i, k;
	unsigned char *b;
	msk_err err;
	int good;

	b = enc_exc(&n);
	{
		msk_excitation_t m;
		ok(b && n == 68, "msk_excitation_t of 2 muscles: %zu bytes (8 + 8 + 8 + 4 + (4 + 7) + (4 + 9) + 2 x 8 = 68)", n);
		ok(msk_lcmio_decode_excitation(b, n, 80, &m, &err) == 0, "decoded: %s", err.msg);
		good = m.utime == 1234567890123LL && same_d(m.t, 0.015) && m.n == 2;
		for (i = 0; good && i < 2; i++) good = !strcmp(m.name[i], exc_names[i]) && same_d(m.u[i], exc_u[i]);
		ok(good, "msk_excitation_t round trip: utime, t, names, u bit for bit");
		msk_lcmio_free_excitation(&m);
		ok(m.name == NULL && m.n == 0, "free zeroes the message");
		ok(msk_lcmio_decode_excitation(b, n, 2, &m, &err) == 0, "a count equal to its cap (2) is accepted");
		msk_lcmio_free_excitation(&m);
		ok(msk_lcmio_decode_excitation(b, n, 1, &m, &err) == MSK_ERANGE &&
		   !strcmp(err.msg, "msk_excitation_t n at byte 24: count 2 exceeds the limit of 1"), "a count above its cap: %s", err.msg);
	}
	free(b);

	b = enc_imu(&n);
	{
		msk_imu_t m;
		ok(b && n == 8 + 20 + 11 + 12 + 2 * 13 * 8, "msk_imu_t of 2 sensors: %zu bytes", n);
		ok(msk_lcmio_decode_imu(b, n, 16, &m, &err) == 0, "decoded: %s", err.msg);
		good = m.utime == -5 && same_d(m.t, 2.5) && m.n == 2;
		for (i = 0; good && i < 2; i++) {
			good = !strcmp(m.name[i], imu_names[i]);
			for (k = 0; k < 4; k++) good &= same_d(m.q[i][k], iq[i][k]);
			for (k = 0; k < 3; k++) good &= same_d(m.gyro[i][k], ig[i][k]) && same_d(m.accel[i][k], ia[i][k]) && same_d(m.mag[i][k], imag[i][k]);
		}
		ok(good, "msk_imu_t round trip: names, q[n][4], gyro, accel, mag bit for bit (NaN, -0, 1e-300)");
		msk_lcmio_free_imu(&m);
	}
	free(b);

	b = enc_state(&n);
	{
		msk_state_t m;
		ok(msk_lcmio_decode_state(b, n, 50, 80, &m, &err) == 0, "msk_state_t decoded: %s", err.msg);
		good = m.utime == 42 && same_d(m.t, 1e-3) && m.nq == 3 && m.nm == 2;
		for (i = 0; good && i < 3; i++) good = !strcmp(m.coord[i], st_coord[i]) && same_d(m.q[i], sq[i]) && same_d(m.qd[i], sqd[i]);
		for (i = 0; good && i < 2; i++) good = !strcmp(m.muscle[i], st_mus[i]) && same_d(m.activation[i], sa[i]) && same_d(m.force[i], sf[i]);
		ok(good, "msk_state_t round trip: coordinates and muscles bit for bit");
		msk_lcmio_free_state(&m);
		ok(msk_lcmio_decode_state(b, n, 3, 2, &m, &err) == 0, "msk_state_t: counts equal to their caps accepted");
		msk_lcmio_free_state(&m);
		ok(msk_lcmio_decode_state(b, n, 2, 2, &m, &err) == MSK_ERANGE && strstr(err.msg, "nq at byte 24: count 3 exceeds the limit of 2"),
		   "nq above its cap: %s", err.msg);
		ok(msk_lcmio_decode_state(b, n, 3, 1, &m, &err) == MSK_ERANGE && strstr(err.msg, "msk_state_t nm at byte "), "nm above its cap: %s", err.msg);
	}
	free(b);

	/* empty arrays */
	{
		msk_excitation_t e = { 7, 0.5, 0, NULL, NULL }, d;
		unsigned char eb[64];
		int len = msk_excitation_t_encode(eb, 0, sizeof eb, &e);
		ok(len == 28 && msk_lcmio_decode_excitation(eb, (size_t)len, 80, &d, &err) == 0 && d.n == 0 && d.t == 0.5,
		   "an excitation message of no muscles (28 bytes) decodes");
		msk_lcmio_free_excitation(&d);
	}
}

/* every truncation of each type's valid message fails cleanly (its own
 * buffer of k bytes, so that ASan sees any read past it), and so does one
 * byte too many */
static void truncations(void)
{
	int type, pass;
	size_t before = 0;
	long nfail = 0;
	/* twice: the first pass fills glibc's per-thread caches, whose chunks
	 * mallinfo counts as in use; the second must end where it began */
	for (pass = 0; pass < 2; pass++) {
		if (pass == 1) before = heap_used();
		for (type = 0; type < NTYPE; type++) {
			size_t n, k, bad = (size_t)-1;
			unsigned char *b = enc_type(type, &n), *c;
			msk_err err;
			int zeroed = 0, rc, good;
			for (k = 0; k < n; k++) {
				c = dup_bytes(b, k);
				memset(&err, 0, sizeof err);
				rc = decode(type, c, k, &err, &zeroed);
				free(c);
				nfail += pass;
				/* the end is met inside a field, or a count is seen not to fit */
				good = rc == MSK_EPARSE && zeroed &&
				       (k < 8 ? strstr(err.msg, "shorter than its 8-byte fingerprint") != NULL
				              : strstr(err.msg, "the message ends after") || strstr(err.msg, " needs at least ") ||
				                strstr(err.msg, " bytes left of the message"));
				if (!good && bad == (size_t)-1) { bad = k; printf("# %s cut at %zu bytes: rc %d: %s\n", tname[type], k, rc, err.msg); }
			}
			if (pass == 1) ok(bad == (size_t)-1, "%s cut at each of its %zu byte offsets: MSK_EPARSE, a message naming the end, nothing kept", tname[type], n);
			c = malloc(n + 1);
			memcpy(c, b, n);
			c[n] = 0;
			rc = decode(type, c, n + 1, &err, &zeroed);
			if (pass == 1) ok(rc == MSK_EPARSE && strstr(err.msg, "1 bytes after its last field"), "%s with one byte more: %s", tname[type], err.msg);
			free(c);
			free(b);
		}
	}
	{
		msk_err err;
		int z;
		size_t n;
		unsigned char *b = enc_exc(&n);
		ok(decode(T_EXC, b, 27, &err, &z) == MSK_EPARSE &&
		   !strcmp(err.msg, "msk_excitation_t n at byte 24: the message ends after 3 of the field's 4 bytes (the message has 27 bytes)"),
		   "cut inside n: %s", err.msg);
		ok(decode(T_EXC, b, 28, &err, &z) == MSK_EPARSE &&
		   !strcmp(err.msg, "msk_excitation_t n at byte 24: count 2 needs at least 26 bytes; 0 are left of the message (28 bytes)"),
		   "cut after n: %s", err.msg);
		free(b);
	}
	ok(heap_used() == before, "no heap left in use after %ld failed decodes (%zu bytes before, %zu after)", nfail, before, heap_used());
}

/* a copy of msg with a 32-bit field at off set to v (or a byte set) */
static int damaged(int type, const unsigned char *b, size_t n, size_t off, int width, uint32_t v, msk_err *err)
{
	unsigned char *c = dup_bytes(b, n);
	int z, rc;
	if (width == 4) put32(c + off, v); else c[off] = (unsigned char)v;
	memset(err, 0, sizeof *err);
	rc = decode(type, c, n, err, &z);
	free(c);
	return rc < 0 && z ? rc : rc < 0 ? -100 : rc;
}

static void hostile(void)
{
	size_t n, before = heap_used();
	unsigned char *b = enc_exc(&n);
	msk_err err;
	int rc;

	/* excitation: fp 0, utime 8, t 16, n 24, name[0] 28 (len) 32..38, name[1] 39 (len) 43..51, u 52, 60 */
	rc = damaged(T_EXC, b, n, 28, 4, 0xffffffffu, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "msk_excitation_t name[0] at byte 28: string length -1 is not positive (the length counts the NUL)"),
	   "string length -1: %s", err.msg);
	rc = damaged(T_EXC, b, n, 28, 4, 0x80000000u, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "string length -2147483648 is not positive"), "string length INT32_MIN: %s", err.msg);
	rc = damaged(T_EXC, b, n, 28, 4, 0, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "name[0] at byte 28: string length 0 is not positive"), "string length 0: %s", err.msg);
	rc = damaged(T_EXC, b, n, 28, 4, 0x7fffffffu, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "msk_excitation_t name[0] at byte 28: string length 2147483647 exceeds the 36 bytes left of the message (68 bytes)"),
	   "string length 2^31-1: %s", err.msg);
	rc = damaged(T_EXC, b, n, 39, 4, 30, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "name[1] at byte 39: string length 30 exceeds the 25 bytes left"), "string one byte past the end: %s", err.msg);
	rc = damaged(T_EXC, b, n, 39, 4, 25, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "name[1] at byte 39: string of length 25 has a NUL after 8 bytes, before its end"),
	   "string length running into the doubles: %s", err.msg);
	rc = damaged(T_EXC, b, n, 51, 1, 'x', &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "msk_excitation_t name[1] at byte 39: string of length 9 has no NUL at its end"),
	   "string without its NUL: %s", err.msg);
	rc = damaged(T_EXC, b, n, 34, 1, 0, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "name[0] at byte 28: string of length 7 has a NUL after 2 bytes"), "a NUL inside a string: %s", err.msg);
	rc = damaged(T_EXC, b, n, 24, 4, 0x7fffffffu, &err);
	ok(rc == MSK_ERANGE && !strcmp(err.msg, "msk_excitation_t n at byte 24: count 2147483647 exceeds the limit of 80"), "count 2^31-1: %s", err.msg);
	rc = damaged(T_EXC, b, n, 24, 4, 0xffffffffu, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "n at byte 24: count -1 is negative"), "count -1: %s", err.msg);
	rc = damaged(T_EXC, b, n, 24, 4, 4, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "msk_excitation_t n at byte 24: count 4 needs at least 52 bytes; 40 are left of the message (68 bytes)"),
	   "count 4 within its cap but more than the bytes left: %s", err.msg);
	rc = damaged(T_EXC, b, n, 24, 4, 3, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_excitation_t name[2] at byte 52:"), "count 3: the third name runs into u: %s", err.msg);
	rc = damaged(T_EXC, b, n, 0, 1, b[0] ^ 1, &err);
	{
		char want[160];
		uint64_t h = (uint64_t)__msk_excitation_t_get_hash();
		snprintf(want, sizeof want, "not an msk_excitation_t message: fingerprint 0x%016llx, not 0x%016llx (another message type, or damaged)",
		         (unsigned long long)(h ^ 1ULL << 56), (unsigned long long)h);
		ok(rc == MSK_EPARSE && !strcmp(err.msg, want), "fingerprint off by one bit: %s", err.msg);
	}
	free(b);

	b = enc_imu(&n);
	{
		msk_excitation_t m;
		ok(msk_lcmio_decode_excitation(b, n, 80, &m, &err) == MSK_EPARSE && strstr(err.msg, "not an msk_excitation_t message: fingerprint 0x"),
		   "an msk_imu_t message read as msk_excitation_t: %s", err.msg);
	}
	/* imu: n 24, name[0] 28 (len 7) 32..38, name[1] 39 (len 8) 43..50, q 51 */
	rc = damaged(T_IMU, b, n, 24, 4, 17, &err);
	ok(rc == MSK_ERANGE && !strcmp(err.msg, "msk_imu_t n at byte 24: count 17 exceeds the limit of 16"), "17 sensors: %s", err.msg);
	rc = damaged(T_IMU, b, n, 24, 4, 0x7fffffffu, &err);
	ok(rc == MSK_ERANGE, "msk_imu_t count 2^31-1 refused before any allocation: %s", err.msg);
	rc = damaged(T_IMU, b, n, 24, 4, 3, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_imu_t n at byte 24: count 3 needs at least 327 bytes"), "3 sensors in a message of 2: %s", err.msg);
	rc = damaged(T_IMU, b, n, 28, 4, 0xffffffffu, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_imu_t name[0] at byte 28: string length -1"), "msk_imu_t name length -1: %s", err.msg);
	rc = damaged(T_IMU, b, n, 50, 1, 'q', &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_imu_t name[1] at byte 39: string of length 8 has no NUL"), "msk_imu_t name without NUL: %s", err.msg);
	{
		unsigned char *c = dup_bytes(b, n - 1);
		int z;
		rc = decode(T_IMU, c, n - 1, &err, &z);
		ok(rc == MSK_EPARSE && strstr(err.msg, "msk_imu_t mag[1][2] at byte"), "the last double cut: the field is mag[1][2]: %s", err.msg);
		free(c);
	}
	free(b);

	b = enc_state(&n);
	/* state: nq 24, coord[0] 28 (len 14), coord[1] 46 (len 13), coord[2] 63 (len 10) .. 77, q 77, qd 101, nm 125, muscle[0] 129 */
	rc = damaged(T_STATE, b, n, 125, 4, 0x7fffffffu, &err);
	ok(rc == MSK_ERANGE && !strcmp(err.msg, "msk_state_t nm at byte 125: count 2147483647 exceeds the limit of 80"), "nm 2^31-1: %s", err.msg);
	rc = damaged(T_STATE, b, n, 125, 4, 0xfffffffeu, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "nm at byte 125: count -2 is negative"), "nm -2: %s", err.msg);
	rc = damaged(T_STATE, b, n, 129, 4, 0xffffffffu, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_state_t muscle[0] at byte 129: string length -1"), "muscle name length -1 (after the coordinates were allocated): %s", err.msg);
	rc = damaged(T_STATE, b, n, 76, 1, '!', &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_state_t coord[2] at byte 63: string of length 10 has no NUL"), "coordinate name without NUL: %s", err.msg);
	rc = damaged(T_STATE, b, n, 24, 4, 40, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "nq at byte 24: count 40 needs at least 840 bytes"), "nq 40 in a short message: %s", err.msg);
	free(b);

	{
		msk_state_t m;
		unsigned char z[8] = { 0 };
		ok(msk_lcmio_decode_state(z, 3, 5, 5, &m, &err) == MSK_EPARSE && strstr(err.msg, "a message of 3 bytes, shorter than its 8-byte fingerprint"),
		   "3 bytes: %s", err.msg);
		ok(msk_lcmio_decode_state(NULL, 0, 5, 5, &m, &err) == MSK_EPARSE, "no bytes at all: %s", err.msg);
	}

	b = enc_torque(&n);
	/* torque: fp 0, utime 8, t 16, n 24, coord[0] 28 (len 14) 32..45, coord[1] 46 (len 13) 50..62, tau 63, 71; 79 bytes */
	ok(n == 79, "msk_torque_t of 2 coordinates: %zu bytes (8 + 8 + 8 + 4 + (4 + 14) + (4 + 13) + 2 x 8 = 79)", n);
	{
		msk_torque_t m;
		ok(msk_lcmio_decode_torque(b, n, 50, &m, &err) == 0 && m.utime == 77 && same_d(m.t, 0.25) && m.n == 2 &&
		   !strcmp(m.coord[0], "hip_flexion_r") && !strcmp(m.coord[1], "knee_angle_r") && same_d(m.tau[0], 12.5) && same_d(m.tau[1], -3.75),
		   "msk_torque_t round trip: utime, t, coordinates, tau bit for bit: %s", err.msg);
		msk_lcmio_free_torque(&m);
		ok(msk_lcmio_decode_torque(b, n, 2, &m, &err) == 0, "msk_torque_t: a count equal to its cap (the model's 2 coordinates) is accepted");
		msk_lcmio_free_torque(&m);
		ok(msk_lcmio_decode_torque(b, n, 1, &m, &err) == MSK_ERANGE && !strcmp(err.msg, "msk_torque_t n at byte 24: count 2 exceeds the limit of 1"),
		   "msk_torque_t count above the model's coordinates: %s", err.msg);
	}
	rc = damaged(T_TORQUE, b, n, 24, 4, 0x7fffffffu, &err);
	ok(rc == MSK_ERANGE && !strcmp(err.msg, "msk_torque_t n at byte 24: count 2147483647 exceeds the limit of 50"), "torque count 2^31-1: %s", err.msg);
	rc = damaged(T_TORQUE, b, n, 24, 4, 0xffffffffu, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_torque_t n at byte 24: count -1 is negative"), "torque count -1: %s", err.msg);
	rc = damaged(T_TORQUE, b, n, 24, 4, 3, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_torque_t coord[2] at byte 63:"), "torque count 3: the third name runs into tau: %s", err.msg);
	rc = damaged(T_TORQUE, b, n, 24, 4, 5, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "msk_torque_t n at byte 24: count 5 needs at least 65 bytes; 51 are left of the message (79 bytes)"),
	   "torque count 5 within its cap but more than the bytes left: %s", err.msg);
	rc = damaged(T_TORQUE, b, n, 28, 4, 0xffffffffu, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "msk_torque_t coord[0] at byte 28: string length -1 is not positive (the length counts the NUL)"),
	   "torque name length -1: %s", err.msg);
	rc = damaged(T_TORQUE, b, n, 46, 4, 0x7fffffffu, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "msk_torque_t coord[1] at byte 46: string length 2147483647 exceeds the 29 bytes left"),
	   "torque name length 2^31-1 (after coord[0] was allocated): %s", err.msg);
	rc = damaged(T_TORQUE, b, n, 62, 1, 'x', &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "msk_torque_t coord[1] at byte 46: string of length 13 has no NUL at its end"),
	   "torque name without its NUL: %s", err.msg);
	rc = damaged(T_TORQUE, b, n, 0, 1, b[0] ^ 1, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "not an msk_torque_t message: fingerprint 0x"), "torque fingerprint off by one bit: %s", err.msg);
	free(b);
	b = enc_exc(&n);
	{
		msk_torque_t m;
		ok(msk_lcmio_decode_torque(b, n, 50, &m, &err) == MSK_EPARSE && strstr(err.msg, "not an msk_torque_t message"),
		   "an msk_excitation_t message read as msk_torque_t: %s", err.msg);
	}
	free(b);
	ok(heap_used() == before, "no heap left in use after the damaged messages (%zu bytes before, %zu after)", before, heap_used());
}

/* ---- LCM logs: the receiver and the publisher ---- */
static int write_log(const char *path, int nev, const char *const *chan, unsigned char *const *data, const size_t *len)
{
	lcm_eventlog_t *lg = lcm_eventlog_create(path, "w");
	int k;
	if (!lg) return -1;
	for (k = 0; k < nev; k++) {
		lcm_eventlog_event_t ev;
		memset(&ev, 0, sizeof ev);
		ev.timestamp = 1000 * k;
		ev.channellen = (int32_t)strlen(chan[k]);
		ev.channel = (char *)chan[k];
		ev.datalen = (int32_t)len[k];
		ev.data = data[k];
		if (lcm_eventlog_write_event(lg, &ev)) { lcm_eventlog_destroy(lg); return -1; }
	}
	lcm_eventlog_destroy(lg);
	return 0;
}

static long file_size(const char *p)
{
	FILE *f = fopen(p, "rb");
	long n;
	if (!f) return -1;
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	fclose(f);
	return n;
}

static void receiver(void)
{
	char path[64], url[128], bad[64];
	size_t n;
	unsigned char *e = enc_exc(&n), *d[4] = { e, e, e, e };
	const char *ch[4] = { "EXC", "OTHER", "EXC", "EXC" };
	size_t len[4] = { n, n, n, n };
	msk_lcmio_rx *rx;
	msk_err err;
	const void *data;
	size_t sz;
	int rc, k, good = 1;
	FILE *f;
	long L;

	snprintf(path, sizeof path, "lcmio-test-%ld.lcm", (long)getpid());
	ok(write_log(path, 4, ch, d, len) == 0, "a log of 4 events, 3 on EXC");
	snprintf(url, sizeof url, "file://%s", path);
	rc = msk_lcmio_rx_open(url, "EXC", &rx, &err);
	ok(rc == 0, "rx_open %s: %s", url, rc ? err.msg : "");
	if (rc == 0) {
		for (k = 1; k <= 3; k++) {
			rc = msk_lcmio_rx_next(rx, 2, &data, &sz, &err);
			good &= rc == 1 && sz == n && !memcmp(data, e, n) && msk_lcmio_rx_number(rx) == k;
		}
		ok(good, "the 3 EXC messages in order, byte for byte, numbered 1..3");
		memset(&err, 0, sizeof err);
		msk_lcmio_rx_place(rx, &err);
		ok(!strcmp(err.file, "LCM EXC") && err.line == 3, "the place of message 3: %s:%ld", err.file, err.line);
		rc = msk_lcmio_rx_next(rx, 2, &data, &sz, &err);
		ok(rc == 0 && msk_lcmio_rx_end(rx) == MSK_LCMIO_LOG_END, "then the end of the log (rc %d, end %d)", rc, msk_lcmio_rx_end(rx));
		msk_lcmio_rx_free(rx);
	}
	snprintf(url, sizeof url, "file://%s?mode=w", path);
	ok(msk_lcmio_rx_open(url, "EXC", &rx, &err) == MSK_EINVAL && strstr(err.msg, "an input log takes no mode= (mode=w would overwrite it)") &&
	   file_size(path) > 0, "mode=w refused, the log intact: %s", err.msg);
	ok(msk_lcmio_check_input_url("file://?speed=0", &err) == MSK_EINVAL && strstr(err.msg, "no log file in the URL"), "file:// without a path: %s", err.msg);
	ok(msk_lcmio_check_input_url("memq://", &err) == 0 && msk_lcmio_check_input_url("udpm://239.255.76.67:7667?ttl=0", &err) == 0,
	   "live URLs pass the input check");
	snprintf(url, sizeof url, "file://%s", path);
	ok(msk_lcmio_rx_open(url, "NONE", &rx, &err) == MSK_ENOTFOUND && strstr(err.msg, "no event on channel NONE (4 events on other channels"),
	   "a channel without events: %s", err.msg);

	/* damaged logs: the header is sync 4, eventnum 8, timestamp 8, channel length 4, data length 4 */
	L = file_size(path);
	snprintf(bad, sizeof bad, "lcmio-bad-%ld.lcm", (long)getpid());
	snprintf(url, sizeof url, "file://%s", bad);
	{
		unsigned char *all = malloc((size_t)L + 8), *c;
		size_t ev = 28 + 3 + n;                  /* one event on EXC */
		f = fopen(path, "rb");
		ok(f && fread(all, 1, (size_t)L, f) == (size_t)L && (size_t)L == 2 * ev + (28 + 5 + n) + ev, "the log is 4 events of 28 + channel + %zu bytes", n);
		if (f) fclose(f);
		c = dup_bytes(all, (size_t)L);
#define TRY(len, what, pat) do { f = fopen(bad, "wb"); fwrite(c, 1, (len), f); fclose(f); \
		rc = msk_lcmio_rx_open(url, "EXC", &rx, &err); \
		ok(rc < 0 && strstr(err.msg, pat), "%s: %s", what, rc < 0 ? err.msg : "accepted"); \
		if (rc == 0) msk_lcmio_rx_free(rx); \
		memcpy(c, all, (size_t)L); } while (0)
		TRY((size_t)L - 1, "the last event cut by one byte", "truncated LCM log: the ");
		TRY(20, "20 bytes of the first event header", "not an LCM log, or truncated: 20 bytes without a complete event");
		TRY(0, "an empty log", "empty LCM log (no events)");
		put32(c + 20, 0xffffffffu);
		TRY((size_t)L, "a channel length of -1", "damaged LCM log: event 1 at byte 0: channel length (1 to 999) -1");
		put32(c + ev + 20, 1000);
		TRY((size_t)L, "a channel length of 1000", "event 2 at byte 99: channel length (1 to 999) 1000");
		put32(c + 24, 0x80000000u);
		TRY((size_t)L, "a data length of -2^31", "event 1 at byte 0: negative data length -2147483648");
		put32(c + ev + 24, 0x7fffffffu);
		TRY((size_t)L, "a data length of 2^31-1 in event 2 (more than the file)", "truncated LCM log: the 299 bytes after event 1 are not a complete event");
		c[ev] ^= 0x40;
		TRY((size_t)L, "a damaged sync word of event 2", "damaged LCM log: byte 99, after event 1, is not the start of an event");
		c[0] = 'x';
		TRY((size_t)L, "no sync word at the start", "not an LCM log: it does not start with the sync word");
#undef TRY
		free(c);
		free(all);
	}
	unlink(bad);
	unlink(path);
	free(e);

	/* the publisher: msk_state_t into a log, read back through the receiver and the decoder */
	{
		msk_model *m = NULL;
		int coord[2], mus[1];
		double q[2] = { 0.1, -0.2 }, qd[2] = { 3, 4 }, act[1] = { 0.5 }, frc[1] = { 250 };
		lcm_t *lc;
		rc = msk_model_open("default", &m, &err);
		ok(rc == 0, "the default model: %s", rc ? err.msg : "");
		if (rc) return;
		coord[0] = msk_model_coord(m, "hip_flexion_r");
		coord[1] = msk_model_coord(m, "knee_angle_r");
		mus[0] = msk_model_muscle(m, "bflh_r");
		snprintf(url, sizeof url, "file://%s?mode=w", path);
		lc = lcm_create(url);
		ok(lc && coord[0] >= 0 && coord[1] >= 0 && mus[0] >= 0, "an LCM log to write");
		if (!lc) { msk_model_free(m); return; }
		ok(msk_lcmio_publish_state(lc, "ST", m, 0.25, 2, coord, q, qd, 1, mus, act, frc) == 0 &&
		   msk_lcmio_publish_state(lc, "ST", m, 0.5, 2, coord, q, qd, 0, NULL, NULL, NULL) == 0, "two states published");
		lcm_destroy(lc);
		snprintf(url, sizeof url, "file://%s", path);
		rc = msk_lcmio_rx_open(url, "ST", &rx, &err);
		ok(rc == 0, "read back: %s", rc ? err.msg : "");
		if (rc == 0) {
			msk_state_t s;
			rc = msk_lcmio_rx_next(rx, 2, &data, &sz, &err);
			rc = rc == 1 ? msk_lcmio_decode_state(data, sz, m->ncoord, m->nmus, &s, &err) : -1;
			ok(rc == 0 && s.t == 0.25 && s.nq == 2 && !strcmp(s.coord[0], "hip_flexion_r") && !strcmp(s.coord[1], "knee_angle_r") &&
			   s.q[1] == -0.2 && s.qd[0] == 3 && s.nm == 1 && !strcmp(s.muscle[0], "bflh_r") && s.activation[0] == 0.5 && s.force[0] == 250 &&
			   s.utime > 1600000000000000LL, "state 1: names from the model, values, utime in microseconds of the wall clock");
			if (rc == 0) msk_lcmio_free_state(&s);
			rc = msk_lcmio_rx_next(rx, 2, &data, &sz, &err);
			rc = rc == 1 ? msk_lcmio_decode_state(data, sz, m->ncoord, m->nmus, &s, &err) : -1;
			ok(rc == 0 && s.t == 0.5 && s.nq == 2 && s.nm == 0, "state 2: no muscles");
			if (rc == 0) msk_lcmio_free_state(&s);
			msk_lcmio_rx_free(rx);
		}
		unlink(path);
		msk_model_free(m);
	}

	/* a live URL with no publisher: the idle end */
	rc = msk_lcmio_rx_open("memq://", "EXC", &rx, &err);
	ok(rc == 0, "memq:// opened");
	if (rc == 0) {
		rc = msk_lcmio_rx_next(rx, 0.05, &data, &sz, &err);
		ok(rc == 0 && msk_lcmio_rx_end(rx) == MSK_LCMIO_IDLE, "memq:// without a message: the idle end after 0.05 s");
		msk_lcmio_rx_free(rx);
	}
}

int main(void)
{
	round_trip();
	truncations();
	hostile();
	receiver();
	return tap_done();
}
