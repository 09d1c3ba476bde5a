/* SPDX-License-Identifier: BSD-2-Clause */
/* moment_arm.c -- an msk library example: the MTU length and the knee
 * flexion moment arm of the biceps femoris long head (bflh_r) of the default
 * model from 0 to 120 degrees, as `momentarm -S -j knee_angle_r -r 0:120:30
 * -M bflh_r` prints them.
 *
 *   cc moment_arm.c $(pkg-config --cflags --libs msk) -o moment_arm
 *   ./moment_arm            # angle[deg] TAB length[cm] TAB moment arm[cm]
 */
#include <msk.h>

#include <stdio.h>
#include <stdlib.h>

int main(void)
{
	msk_model *m = NULL;
	msk_err err;
	double *q;
	int c, i, deg;

	if (msk_model_open("default", &m, &err)) {      /* found under the installed share/msk */
		char buf[1400];
		msk_err_format(&err, buf, sizeof buf);
		fprintf(stderr, "moment_arm: %s\n", buf);
		return 1;
	}
	c = msk_model_coord(m, "knee_angle_r");
	i = msk_model_muscle(m, "bflh_r");
	if (c < 0 || i < 0 || !(q = malloc(sizeof(double) * (size_t)m->ncoord))) { msk_model_free(m); return 1; }
	msk_model_default_q(m, q);
	printf("# knee_angle_r[deg]\tbflh_r.length[cm]\tbflh_r[cm]\n");
	for (deg = 0; deg <= 120; deg += 30) {
		q[c] = deg * 3.14159265358979323846 / 180;
		msk_model_couple(m, q);
		printf("%d\t", deg);
		msk_print_num(stdout, 100 * msk_path_length(m, 0, i, q));
		putchar('\t');
		msk_print_num(stdout, 100 * msk_path_moment_arm(m, 0, i, c, q));
		printf("\n");
	}
	free(q);
	msk_model_free(m);
	return 0;
}
