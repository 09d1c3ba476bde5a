/* SPDX-License-Identifier: BSD-2-Clause */
/* test_scale.c -- scaling (lib/scale.c): factors recovered from markers on a
 * model scaled by known factors, what moves with a body, masses with and
 * without the mass distribution, inertias, MTU lengths, marker placement. */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>

#define DEG (3.14159265358979323846 / 180)

static msk_model *load(void)
{
	char path[1024];
	msk_model *m = NULL;
	msk_err err;
	snprintf(path, sizeof path, "%s/models/default", msk_sharedir());
	if (msk_model_build(path, &m, NULL, &err)) return NULL;
	return m;
}

/* a static trial: nf frames of the model's markers at pose q (exact) */
static msk_trc *trial(const msk_model *m, const double *q, int nf)
{
	msk_trc *t = calloc(1, sizeof *t);
	int k, f;
	t->nmark = m->nmark;
	t->name = calloc((size_t)m->nmark, sizeof *t->name);
	for (k = 0; k < m->nmark; k++) t->name[k] = strdup(m->mark[k].name);
	t->nframe = nf;
	t->frame = calloc((size_t)nf, sizeof *t->frame);
	t->time = calloc((size_t)nf, sizeof *t->time);
	t->line = calloc((size_t)nf, sizeof *t->line);
	t->xyz = calloc((size_t)nf * 3 * (size_t)m->nmark, sizeof *t->xyz);
	snprintf(t->file, sizeof t->file, "static.trc");
	for (f = 0; f < nf; f++) {
		t->frame[f] = f + 1; t->time[f] = 0.01 * f; t->line[f] = 7 + f;
		msk_ik_markers(m, q, t->xyz + (size_t)f * 3 * (size_t)m->nmark);
	}
	return t;
}

int main(void)
{
	msk_model *g = load(), *m;
	msk_err err;
	double *s, *q, f;
	int i, k, nb;
	static const char *bn[] = { "pelvis", "femur_r", "tibia_r", "calcn_r", "femur_l", "tibia_l", "calcn_l" };
	static const double sf[] = { 1.07, 1.13, 0.91, 1.21, 1.02, 0.95, 1.04 };
	/* measurements: pairs of markers on one body each (their distance does not depend on the pose) */
	static const char *pa[][2] = { { "R.ASIS", "L.ASIS" }, { "R.Thigh.Upper", "R.Knee.Lat" }, { "R.Shank.Upper", "R.Ankle.Lat" },
	                               { "R.Heel", "R.Toe.Tip" }, { "L.Thigh.Upper", "L.Knee.Lat" }, { "L.Shank.Upper", "L.Ankle.Lat" },
	                               { "L.Heel", "L.Toe.Tip" } };
	if (!g) { ok(0, "default model"); return tap_done(); }
	nb = g->nbody;
	s = malloc(sizeof *s * 3 * (size_t)nb);
	q = malloc(sizeof *q * (size_t)g->ncoord);

	/* 1. a model scaled by known factors; markers generated on it in a
	 * non-default pose; measurements give the factors back */
	m = load();
	for (i = 0; i < 3 * nb; i++) s[i] = 1;
	for (i = 0; i < 7; i++) { int b = msk_model_body(m, bn[i]); s[3 * b] = s[3 * b + 1] = s[3 * b + 2] = sf[i]; }
	ok(msk_scale_apply(m, s, &err) == 0, "scale the default model by known factors");
	msk_model_default_q(m, q);
	q[msk_model_coord(m, "hip_flexion_r")] = 30 * DEG;
	q[msk_model_coord(m, "knee_angle_r")] = 50 * DEG;
	q[msk_model_coord(m, "ankle_angle_l")] = -10 * DEG;
	msk_model_couple(m, q);
	{
		msk_trc *t = trial(m, q, 5);
		double worst = 0, q0[64];
		msk_model_default_q(g, q0);
		for (i = 0; i < 7; i++) {
			msk_scale_meas me;
			msk_scale_pair pr;
			memset(&me, 0, sizeof me);
			snprintf(me.name, sizeof me.name, "%s", bn[i]);
			snprintf(pr.a, sizeof pr.a, "%s", pa[i][0]);
			snprintf(pr.b, sizeof pr.b, "%s", pa[i][1]);
			me.npair = 1; me.pair = &pr; me.apply = 1;
			if (msk_scale_measure(g, q0, t, 0, 1, &me, &f, &err)) { ok(0, "measure %s: %s", bn[i], err.msg); continue; }
			if (fabs(f - sf[i]) > worst) worst = fabs(f - sf[i]);
		}
		ok(worst < 1e-9, "7 measured factors recovered: worst error %.3g (< 1e-9)", worst);
		/* a pair missing in every frame */
		{
			msk_scale_meas me;
			msk_scale_pair pr;
			int kk = msk_trc_marker(t, "R.Heel"), fr;
			for (fr = 0; fr < 5; fr++) t->xyz[((size_t)fr * (size_t)t->nmark + (size_t)kk) * 3] = NAN;
			memset(&me, 0, sizeof me);
			snprintf(me.name, sizeof me.name, "foot");
			snprintf(pr.a, sizeof pr.a, "R.Heel"); snprintf(pr.b, sizeof pr.b, "R.Toe.Tip");
			me.npair = 1; me.pair = &pr; me.apply = 1;
			ok(msk_scale_measure(g, q0, t, 0, 1, &me, &f, &err) == MSK_EINVAL && strstr(err.msg, "missing in every frame") &&
			   !strcmp(err.file, "static.trc") && err.line == 7, "a pair missing in every frame: %s:%ld: %s", err.file, err.line, err.msg);
			snprintf(pr.a, sizeof pr.a, "R.Nose");
			ok(msk_scale_measure(g, q0, t, 0, 1, &me, &f, &err) == MSK_ENOTFOUND && strstr(err.msg, "R.Nose"), "a marker the model lacks: %s", err.msg);
			snprintf(pr.a, sizeof pr.a, "R.Heel");
			ok(msk_scale_measure(g, q0, t, 5, 6, &me, &f, &err) == MSK_ERANGE && strstr(err.msg, "holds no frame"), "a time range outside the trial: %s", err.msg);
		}
		msk_trc_free(t);
	}
	/* 2. what moves with a body */
	{
		int kr = msk_model_joint(g, "walker_knee_r"), fr = msk_model_body(g, "femur_r"), tr = msk_model_body(g, "tibia_r");
		int mk = msk_model_marker(g, "R.Knee.Lat"), mu = msk_model_muscle(g, "bflh_r"), w = -1, pt = -1;
		double c = 1.13;
		for (i = 0; i < g->nwrap; i++) if (g->wrap[i].body == fr && g->wrap[i].type == MSK_WRAP_CYLINDER) { w = i; break; }
		for (i = 0; i < g->npt; i++) if (g->pt[i].body == tr) { pt = i; break; }
		near(m->joint[kr].p_loc[1], c * g->joint[kr].p_loc[1], 1e-15, "knee frame in the femur scaled by the femur's factor");
		near(m->joint[kr].c_loc[1], 0.91 * g->joint[kr].c_loc[1], 1e-15, "knee frame in the tibia by the tibia's");
		near(m->body[fr].com[1], c * g->body[fr].com[1], 1e-15, "femur COM");
		near(m->mark[mk].loc[2], c * g->mark[mk].loc[2], 1e-15, "marker R.Knee.Lat");
		if (w >= 0) { near(m->wrap[w].trans[1], c * g->wrap[w].trans[1], 1e-15, "femur wrap cylinder origin");
		              near(m->wrap[w].dim[0], c * g->wrap[w].dim[0], 1e-15, "... its radius"); }
		if (pt >= 0) near(m->pt[pt].loc[1], 0.91 * g->pt[pt].loc[1], 1e-15, "a path point on the tibia");
		for (i = 3; i < 6; i++) if (g->joint[kr].ax[i].coord >= 0) break;
		if (i < 6) near(m->joint[kr].ax[i].fn.scale, c * g->joint[kr].ax[i].fn.scale, 1e-15, "knee translation function by the femur's factor");
		near(m->body[fr].inertia[0], c * c * g->body[fr].inertia[0], 1e-15, "femur inertia x s^2 (mass kept at this step)");
		near(m->body[fr].mass, g->body[fr].mass, 0, "femur mass unchanged by msk_scale_apply");
		{
			double q0[64], l0, l1;
			msk_model_default_q(g, q0);
			l0 = msk_path_length(g, 0, mu, q0);
			l1 = msk_path_length(m, 0, mu, q0);
			near(m->mus[mu].lopt / g->mus[mu].lopt, l1 / l0, 1e-12, "bflh_r optimal fibre length by the MTU length change (%.4f)", l1 / l0);
			near(m->mus[mu].lts / g->mus[mu].lts, l1 / l0, 1e-12, "bflh_r tendon slack length likewise");
		}
		if (g->nlig) {
			double q0[64], l0, l1;
			msk_model_default_q(g, q0);
			l0 = msk_path_length(g, 1, 0, q0);
			l1 = msk_path_length(m, 1, 0, q0);
			near(m->lig[0].l0 / g->lig[0].l0, l1 / l0, 1e-12, "ligament %s zero-load length by its length change", g->lig[0].name);
		}
	}
	/* 3. masses: preserving the distribution, and by volume */
	{
		msk_model *a = load(), *b = load();
		double M = 80, tot0 = msk_model_total_mass(g), r;
		int fr = msk_model_body(g, "femur_r"), pe = msk_model_body(g, "pelvis");
		msk_scale_apply(a, s, &err); msk_scale_apply(b, s, &err);
		msk_scale_mass(a, s, M, 1);
		msk_scale_mass(b, s, M, 0);
		near(msk_model_total_mass(a), M, 1e-12, "preserved distribution: total 80 kg");
		near(a->body[fr].mass / g->body[fr].mass, M / tot0, 1e-12, "... every body by M / total");
		near(a->body[fr].inertia[1], g->body[fr].inertia[1] * 1.13 * 1.13 * M / tot0, 1e-15, "... inertia with the mass and s^2");
		near(msk_model_total_mass(b), M, 1e-12, "by volume: total 80 kg");
		r = (b->body[fr].mass / g->body[fr].mass) / (b->body[pe].mass / g->body[pe].mass);
		near(r, pow(1.13, 3) / pow(1.07, 3), 1e-12, "... femur vs pelvis mass ratio = ratio of their volume changes");
		msk_model_free(a); msk_model_free(b);
	}
	/* 4. marker placement: a free marker moved 1 cm in the trial lands there; a fixed one stays */
	{
		msk_model *a = load();
		msk_trc *t;
		msk_ik_frame fr;
		msk_msgs w = { 0 };
		int kh = msk_model_marker(a, "R.Heel"), kt = msk_model_marker(a, "R.Toe.Tip"), n;
		double qs[64], old_t[3];
		msk_model_default_q(a, qs);
		qs[msk_model_coord(a, "hip_flexion_r")] = 20 * DEG;
		qs[msk_model_coord(a, "ankle_angle_r")] = 10 * DEG;
		msk_model_couple(a, qs);
		t = trial(a, qs, 3);
		a->mark[kt].fixed = 1;
		memcpy(old_t, a->mark[kt].loc, sizeof old_t);
		/* move R.Heel's measured position 1 cm along the calcn x axis, in every frame */
		{
			msk_pose P[64];
			double d[3], bx[3] = { 0.01, 0, 0 };
			int ff;
			msk_kin_poses(a, qs, P);
			msk_m3_vec(P[a->mark[kh].body].R, bx, d);
			for (ff = 0; ff < 3; ff++) for (i = 0; i < 3; i++) t->xyz[((size_t)ff * (size_t)t->nmark + (size_t)kh) * 3 + (size_t)i] += d[i];
		}
		{
			double before = a->mark[kh].loc[0];
			/* the placement IK without R.Heel, so the pose is exact */
			n = msk_scale_place(a, t, 0, 2, NULL, 0, "", -1, q, &fr, &w, &err);
			ok(n > 0, "placement ran (%d markers moved)", n);
			near(a->mark[kh].loc[0] - before, 0.01, 2e-3, "R.Heel moved about 1 cm along x (the IK saw it displaced: %.4f m)", a->mark[kh].loc[0] - before);
		}
		ok(!memcmp(old_t, a->mark[kt].loc, sizeof old_t), "fixed R.Toe.Tip kept its place");
		msk_trc_free(t);
		msk_msgs_clear(&w);
		msk_model_free(a);
	}
	/* 4b. placement with the displaced marker out of the IK: the pose is exact, the move exactly 1 cm */
	{
		msk_model *a = load();
		msk_trc *t;
		msk_ik_frame fr;
		msk_msgs w = { 0 };
		msk_ik_task tk[64];
		int kh = msk_model_marker(a, "R.Heel"), nt = 0, n;
		double qs[64], before;
		msk_pose P[64];
		double d[3], bx[3] = { 0.01, -0.004, 0.002 };
		msk_model_default_q(a, qs);
		qs[msk_model_coord(a, "knee_angle_r")] = 40 * DEG;
		msk_model_couple(a, qs);
		t = trial(a, qs, 2);
		msk_kin_poses(a, qs, P);
		msk_m3_vec(P[a->mark[kh].body].R, bx, d);
		for (k = 0; k < 2; k++) for (i = 0; i < 3; i++) t->xyz[((size_t)k * (size_t)t->nmark + (size_t)kh) * 3 + (size_t)i] += d[i];
		for (k = 0; k < a->nmark; k++) {
			memset(&tk[nt], 0, sizeof tk[nt]);
			snprintf(tk[nt].name, sizeof tk[nt].name, "%s", a->mark[k].name);
			tk[nt].apply = k != kh; tk[nt].weight = 1;
			nt++;
		}
		before = a->mark[kh].loc[1];
		n = msk_scale_place(a, t, 0, 1, tk, nt, "tasks", -1, q, &fr, &w, &err);
		near(a->mark[kh].loc[1] - before, -0.004, 1e-9, "R.Heel out of the IK: placed exactly at its measured place (y)");
		near(fr.rms, 0, 1e-9, "... and the static IK exact without it (%d moved)", n);
		/* max_marker_movement cuts a longer move */
		a->mark[kh].loc[1] = before;
		{
			double mv = 0.005, l = sqrt(0.01 * 0.01 + 0.004 * 0.004 + 0.002 * 0.002), c[3];
			msk_model_free(a);
			a = load();
			memcpy(c, a->mark[kh].loc, sizeof c);
			msk_scale_place(a, t, 0, 1, tk, nt, "tasks", mv, q, &fr, &w, &err);
			near(sqrt(pow(a->mark[kh].loc[0] - c[0], 2) + pow(a->mark[kh].loc[1] - c[1], 2) + pow(a->mark[kh].loc[2] - c[2], 2)), mv, 1e-9,
			     "max_marker_movement 5 mm cuts the %.1f mm move to 5 mm", 1000 * l);
		}
		msk_trc_free(t);
		msk_msgs_clear(&w);
		msk_model_free(a);
	}
	{
		double *z = malloc(sizeof *z * 3 * (size_t)nb);
		for (i = 0; i < 3 * nb; i++) z[i] = 1;
		z[3 * msk_model_body(m, "tibia_l") + 1] = 0;
		ok(msk_scale_apply(m, z, &err) == MSK_EINVAL && strstr(err.msg, "tibia_l"), "a zero factor refused: %s", err.msg);
		z[3 * msk_model_body(m, "tibia_l") + 1] = NAN;
		ok(msk_scale_apply(m, z, &err) == MSK_EINVAL, "a NaN factor refused");
		free(z);
	}
	msk_model_free(m);
	msk_model_free(g);
	free(s); free(q);
	return tap_done();
}
