/* SPDX-License-Identifier: BSD-2-Clause */
/* lcm_state.c -- an msk library example: the LCM message simulate -L
 * publishes (msk_state_t, share/msk/lcm/msk_state_t.lcm), encoded and decoded
 * with the generated C type installed beside msk.h; prints what it decoded.
 *
 *   cc lcm_state.c $(pkg-config --cflags --libs msk) -o lcm_state
 *   ./lcm_state
 */
#include <msk.h>
#include <msk_state_t.h>

#include <stdio.h>
#include <stdlib.h>

int main(void)
{
	char *coord[2] = { "hip_flexion_r", "knee_angle_r" }, *mus[1] = { "psoas_r" };
	double q[2] = { 0.5, 0.25 }, qd[2] = { 1, -2 }, a[1] = { 0.75 }, f[1] = { 321.5 };
	msk_state_t st = { 0 }, back;
	int n, rc;
	void *buf;
	st.utime = 1;
	st.t = 0.125;
	st.nq = 2; st.coord = coord; st.q = q; st.qd = qd;
	st.nm = 1; st.muscle = mus; st.activation = a; st.force = f;
	n = msk_state_t_encoded_size(&st);
	if (!(buf = malloc((size_t)n))) return 1;
	if (msk_state_t_encode(buf, 0, n, &st) != n) { free(buf); return 1; }
	rc = msk_state_t_decode(buf, 0, n, &back);
	free(buf);
	if (rc != n) { fprintf(stderr, "lcm_state: decode failed\n"); return 1; }
	printf("t=%g %s=%g %s=%g speed %g %s a=%g F=%g (%d bytes, msk %s)\n", back.t, back.coord[0], back.q[0],
	       back.coord[1], back.q[1], back.qd[1], back.muscle[0], back.activation[0], back.force[0], n, MSK_VERSION);
	msk_state_t_decode_cleanup(&back);
	return 0;
}
