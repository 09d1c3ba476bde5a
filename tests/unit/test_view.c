/* SPDX-License-Identifier: BSD-2-Clause */
/* test_view.c -- the viewer's frames (lib/view.c): what the page draws is the
 * library's kinematics (msk_kin_poses, msk_path_eval) to float precision,
 * frame by frame, and its live JSON holds the same numbers; the column check
 * names what does not belong to the model. */
#include "msk.h"
#include "msk_view.h"
#include "tap.h"

#include <stdlib.h>

int main(void)
{
	msk_model *m = NULL;
	msk_err err;
	msk_view *v = NULL;
	msk_pose *pose;
	msk_path path;
	double q[256], dmax = 0, pmax = 0;
	int k, b, i, e, c;
	long off = 0;
	if (msk_model_open("default", &m, &err)) { printf("# no default model: %s\n1..0\n", err.msg); return 0; }
	ok(msk_view_new(m, &v, &err) == 0, "an empty set of frames");
	pose = malloc((size_t)m->nbody * sizeof *pose);
	c = msk_model_coord(m, "hip_flexion_r");
	/* three frames: hip flexion 0, 30, 60 deg; knee 0, 20, 40 deg */
	for (k = 0; k < 3; k++) {
		msk_model_default_q(m, q);
		q[c] = k * 30 * 3.14159265358979 / 180;
		q[msk_model_coord(m, "knee_angle_r")] = k * 20 * 3.14159265358979 / 180;
		msk_model_couple(m, q);
		ok(msk_view_add(v, 0.1 * k, q, NULL, NULL, &err) == 0, "frame %d added", k);
	}
	ok(v->n == 3 && v->nel == m->nmus + m->nlig, "3 frames of %d paths", v->nel);
	for (k = 0; k < 3; k++) {
		msk_model_default_q(m, q);
		q[c] = k * 30 * 3.14159265358979 / 180;
		q[msk_model_coord(m, "knee_angle_r")] = k * 20 * 3.14159265358979 / 180;
		msk_model_couple(m, q);
		msk_kin_poses(m, q, pose);
		for (b = 0; b < m->nbody; b++)
			for (i = 0; i < 3; i++) {
				double d = fabs(v->X[(k * m->nbody + b) * 12 + 9 + i] - pose[b].p[i]);
				if (d > dmax) dmax = d;
			}
		for (e = 0; e < v->nel; e++) {
			int kind = e < m->nmus ? 0 : 1;
			msk_path_eval(m, kind, kind ? e - m->nmus : e, q, pose, &path);
			if (v->np[k * v->nel + e] != path.n) { pmax = 1; break; }
			for (i = 0; i < path.n * 3; i++) {
				double d = fabs(v->P[(off + i / 3) * 3 + i % 3] - path.x[i / 3][i % 3]);
				if (d > pmax) pmax = d;
			}
			off += path.n;
		}
	}
	ok(dmax < 1e-6, "body origins are msk_kin_poses' to float precision (max %.2g m)", dmax);
	ok(pmax < 1e-6, "path points are msk_path_eval's, counts equal (max %.2g m)", pmax);
	ok(off == v->npt, "every point stored once (%ld)", off);
	/* the toes rise with the hip flexed: the frames differ where the leg moved */
	b = msk_model_body(m, "toes_r");
	ok(v->X[(2 * m->nbody + b) * 12 + 10] - v->X[b * 12 + 10] > 0.2, "toes rose %.3f m from frame 0 to 2",
	   v->X[(2 * m->nbody + b) * 12 + 10] - v->X[b * 12 + 10]);
	{
		char *js = NULL;
		ok(msk_view_frame_json(v, 2, 7, &js, &err) == 0 && js && !strncmp(js, "{\"seq\":7,\"t\":0.2,\"X\":[1,", 24),
		   "live JSON of frame 2: %.40s", js ? js : "");
		free(js);
		ok(msk_view_frame_json(v, 3, 0, &js, &err) == MSK_EINVAL, "no frame 3");
	}
	{
		/* the packed points, decoded as the page does (view_page.js unpack):
		 * within 0.1 mm of P, and the bound the writer states is the one seen */
		msk_view_pack pk;
		unsigned short *code = malloc((size_t)v->npt * 3 * sizeof *code);
		long p = 0, poff[256] = { 0 }, pn[256] = { 0 }, small = 0, nd = 0;
		double emax = 0, ext = 0;
		int a, kk;
		ok(msk_view_pack_points(v, &pk, &err) == 0, "points packed: step %.3g m, error %.3g m", pk.step, pk.err);
		for (kk = 0; kk < 3; kk++)
			for (e = 0; e < v->nel; e++) {
				long n = v->np[kk * v->nel + e];
				for (i = 0; i < n; i++)
					for (a = 0; a < 3; a++) {
						long j = (p + i) * 3 + a;
						unsigned c = pk.d[j];
						double x;
						if (kk > 0 && i < pn[e]) {
							c = (c + code[(poff[e] + i) * 3 + a]) & 65535;
							nd++;
							if (pk.d[j] < 2000 || pk.d[j] > 65535 - 2000) small++;
						}
						code[j] = (unsigned short)c;
						x = (float)(pk.org[kk * 3 + a] + c * pk.step);
						if (fabs(x - v->P[j]) > emax) emax = fabs(x - v->P[j]);
					}
				poff[e] = p; pn[e] = n; p += n;
			}
		for (kk = 0; kk < 3; kk++)
			for (a = 0; a < 3; a++) {
				float lo = 1e9, hi = -1e9;
				long o = 0, n = 0;
				for (i = 0; i < kk * v->nel; i++) o += v->np[i];
				for (i = 0; i < v->nel; i++) n += v->np[kk * v->nel + i];
				for (i = 0; i < n; i++) { float x = v->P[(o + i) * 3 + a]; if (x < lo) lo = x; if (x > hi) hi = x; }
				if ((double)hi - lo > ext) ext = (double)hi - lo;
			}
		ok(fabs(pk.step - ext / 65534) < 1e-15, "step = the largest frame extent / 65534 (%.4f m)", ext);
		ok(emax <= pk.step / 2 + 1e-7 && emax < 1e-4, "decoded within %.3g m (half a step %.3g, bound 0.1 mm)", emax, pk.step / 2);
		ok(emax == pk.err, "the stated error is the one seen (%.3g)", pk.err);
		ok(nd > 0, "%ld codes stored as differences (%ld under 2000 steps)", nd, small);
		msk_view_pack_free(&pk);
		msk_view_pack_free(&pk);
		free(code);
	}
	ok(v->nshape >= m->nbody - 1, "%d shapes for %d bodies", v->nshape, m->nbody - 1);
	for (i = 0, e = 1; i < v->nshape; i++) e &= v->shape[i].r > 0 && v->shape[i].r < 0.2;
	ok(e, "shape radii in (0, 0.2) m");
	{
		msk_tab *t = NULL;
		msk_view *w = NULL;
		FILE *fp = tmpfile();
		fputs("# time[s]\thip_flexion_r[deg]\tpsoas_r.force[N]\tfoo_bar\n0\t10\t100\t1\n0.1\t20\t200\t2\n", fp);
		rewind(fp);
		msk_tab_read_fp(fp, "m.tsv", &t, &err);
		ok(msk_view_from_tab(t, m, &w, NULL, &err) == MSK_ENOTFOUND && strstr(err.msg, "'foo_bar'") && err.line == 1,
		   "a column not in the model is named: %s", err.msg);
		msk_tab_free(t);
		fclose(fp);
		fp = tmpfile();
		fputs("# time[s]\thip_flexion_r[deg]\tpsoas_r.force[N]\n0\t10\t100\n0.1\t20\t200\n", fp);
		rewind(fp);
		msk_tab_read_fp(fp, "m.tsv", &t, &err);
		ok(msk_view_from_tab(t, m, &w, NULL, &err) == 0 && w->n == 2 && w->has_force
		   && fabs(w->force[1 * m->nmus + msk_model_muscle(m, "psoas_r")] - 200) < 1e-4,
		   "forces taken from <muscle>.force");
		msk_view_free(w);
		msk_tab_free(t);
		fclose(fp);
	}
	free(pose);
	msk_view_free(v);
	msk_model_free(m);
	return tap_done();
}
