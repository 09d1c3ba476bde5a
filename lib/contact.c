/* SPDX-License-Identifier: BSD-2-Clause */
/* contact.c -- foot-ground contact: the smooth sphere/half-space force of
 * OpenSim (msk_contact.h gives the equations and their source), the ground
 * scene (a floor plane and boxes) and the sphere contacts with it.
 *
 * Sphere-floor is the closed form (distance of the centre to the plane).
 * Sphere-box goes through ODE's collision (dCollide of a dSphere with a
 * dBox: ODE's own sphere-box test, dCollideSphereBox, which handles the
 * faces, edges and corners and a centre inside the box).  Debian's libode
 * is built with libccd (ldd libode.so), which ODE uses for its convex pairs
 * (cylinder-cylinder, box-cylinder, convex hulls), not for sphere-box: the
 * project itself calls no libccd function, so it is not in the project's
 * link (README, dependencies). */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#define PI MSK_PI

struct msk_scene_ode {
	dGeomID sphere;
	dGeomID *box;
	int n;
};



void msk_contact_par_default(msk_contact_par *p)
{
	memset(p, 0, sizeof *p);
	p->stiffness = 1;
	p->vt = 0.01;
	p->cf = MSK_CONTACT_CF;
	p->bd = MSK_CONTACT_BD;
	p->bv = MSK_CONTACT_BV;
}

int msk_contact_par_check(const msk_contact_par *p, msk_err *err)
{
	const char *bad = NULL;
	if (!(isfinite(p->stiffness) && p->stiffness > 0)) bad = "stiffness must be > 0";
	else if (!(isfinite(p->dissipation) && p->dissipation > 0)) bad = "dissipation must be > 0";
	else if (!(isfinite(p->mu_s) && p->mu_s >= 0)) bad = "static friction must be >= 0";
	else if (!(isfinite(p->mu_d) && p->mu_d >= 0)) bad = "dynamic friction must be >= 0";
	else if (!(isfinite(p->mu_v) && p->mu_v >= 0)) bad = "viscous friction must be >= 0";
	else if (!(isfinite(p->vt) && p->vt > 0)) bad = "transition velocity must be > 0";
	else if (!(isfinite(p->cf) && p->cf > 0)) bad = "constant contact force must be > 0";
	else if (!(isfinite(p->bd) && p->bd > 0)) bad = "hertz smoothing must be > 0";
	else if (!(isfinite(p->bv) && p->bv > 0)) bad = "hunt-crossley smoothing must be > 0";
	if (bad) return msk_err_set(err, MSK_ERANGE, "", 0, 0, "%s", bad);
	return 0;
}

/* Simbody SmoothSphereHalfSpaceForceImpl::calcForce, term by term (the
 * equations in msk_contact.h).  Simbody's normal points into the half-space
 * and its force is applied with a minus sign on the sphere; here n points
 * out of the solid, so vn = -v.n and the force on the sphere is
 * fHC n - ff vt / vs. */
double msk_contact_force(const msk_contact_par *p, double r, double d, const double n[3],
                         const double v[3], double f[3])
{
	double vn = -msk_v3_dot(v, n), vt[3], k, fh, fhs, fhc, vs, vr, ff;
	int i;
	for (i = 0; i < 3; i++) vt[i] = v[i] + vn * n[i];
	k = 0.5 * pow(p->stiffness, 2.0 / 3.0);
	fh = (4.0 / 3.0) * k * sqrt(r * k) * pow(sqrt(d * d + p->cf), 1.5);
	fhs = fh * (0.5 + 0.5 * tanh(p->bd * d));
	fhc = fhs * (1 + 1.5 * p->dissipation * vn) * (0.5 + 0.5 * tanh(p->bv * (vn + 2 / (3 * p->dissipation))));
	vs = sqrt(msk_v3_dot(vt, vt) + p->cf);
	vr = vs / p->vt;
	ff = fhc * ((vr < 1 ? vr : 1) * (p->mu_d + 2 * (p->mu_s - p->mu_d) / (1 + vr * vr)) + p->mu_v * vs);
	for (i = 0; i < 3; i++) f[i] = fhc * n[i] - ff * vt[i] / vs;
	return fhc;
}

void msk_contact_force_lin(const msk_contact_par *p, double r, double d, const double n[3],
                           const double v[3], msk_contact_lin *o)
{
	double vn = -msk_v3_dot(v, n), vt[3], k, A, e, fh, dfh, T, dT, fhs, dfhs, c = p->dissipation;
	double hc, S, dS, vs, vr, gm, dg, kk, dk, a, vtn;
	int i;
	for (i = 0; i < 3; i++) vt[i] = v[i] + vn * n[i];
	k = 0.5 * pow(p->stiffness, 2.0 / 3.0);
	A = (4.0 / 3.0) * k * sqrt(r * k);
	e = d * d + p->cf;
	fh = A * pow(e, 0.75);
	dfh = 1.5 * A * d * pow(e, -0.25);
	T = 0.5 + 0.5 * tanh(p->bd * d);
	dT = 0.5 * p->bd * (1 - tanh(p->bd * d) * tanh(p->bd * d));
	fhs = fh * T;
	dfhs = dfh * T + fh * dT;
	hc = 1 + 1.5 * c * vn;
	a = tanh(p->bv * (vn + 2 / (3 * c)));
	S = 0.5 + 0.5 * a;
	dS = 0.5 * p->bv * (1 - a * a);
	o->fn = fhs * hc * S;
	o->dfn_dd = dfhs * hc * S;
	o->dfn_dvn = fhs * (1.5 * c * S + hc * dS);
	/* friction: |ft| = fn g(vs) |vt| / vs, g(vs) = min(vr, 1) (mu_d + 2 (mu_s - mu_d) / (1 + vr^2)) + mu_v vs */
	vtn = sqrt(msk_v3_dot(vt, vt));
	vs = sqrt(vtn * vtn + p->cf);
	vr = vs / p->vt;
	if (vr < 1) {
		gm = vr * (p->mu_d + 2 * (p->mu_s - p->mu_d) / (1 + vr * vr));
		dg = (p->mu_d + 2 * (p->mu_s - p->mu_d) / (1 + vr * vr)) / p->vt - vr * 4 * (p->mu_s - p->mu_d) * vr / (p->vt * (1 + vr * vr) * (1 + vr * vr));
	} else {
		gm = p->mu_d + 2 * (p->mu_s - p->mu_d) / (1 + vr * vr);
		dg = -4 * (p->mu_s - p->mu_d) * vr / (p->vt * (1 + vr * vr) * (1 + vr * vr));
	}
	gm += p->mu_v * vs;
	dg += p->mu_v;
	kk = gm / vs;                        /* |ft| = fn kk |vt| */
	dk = (dg * vs - gm) / (vs * vs);      /* dkk/dvs; dvs/d|vt| = |vt| / vs */
	for (i = 0; i < 3; i++) o->ft[i] = -o->fn * kk * vt[i];
	o->c2 = o->fn * kk;
	o->c1 = o->fn * (kk + dk * vtn * vtn / vs);
	if (vtn > 1e-12) for (i = 0; i < 3; i++) o->t1[i] = vt[i] / vtn;
	else {
		/* any tangent */
		double ax[3] = { 1, 0, 0 }, q;
		if (fabs(n[0]) > 0.9) { ax[0] = 0; ax[1] = 1; }
		q = msk_v3_dot(ax, n);
		for (i = 0; i < 3; i++) o->t1[i] = ax[i] - q * n[i];
		q = sqrt(msk_v3_dot(o->t1, o->t1));
		for (i = 0; i < 3; i++) o->t1[i] /= q;
	}
}

/* ---- scene ---- */

/* R = Rz(rz) Rx(rx) (columns: the rotated axes in ground) */
static void rot_zx(double rz, double rx, double R[9])
{
	double cz = cos(rz), sz = sin(rz), cx = cos(rx), sx = sin(rx);
	R[0] = cz; R[1] = -sz * cx; R[2] = sz * sx;
	R[3] = sz; R[4] = cz * cx;  R[5] = -cz * sx;
	R[6] = 0;  R[7] = sx;       R[8] = cx;
}

static int ode_refs = 0;

msk_scene *msk_scene_new(void)
{
	msk_scene *s = calloc(1, sizeof *s);
	double o[3] = { 0, 0, 0 };
	if (!s) return NULL;
	snprintf(s->file, sizeof s->file, "(level floor)");
	msk_scene_set_floor(s, o, 0, 0);
	return s;
}

void msk_scene_set_floor(msk_scene *s, const double p0[3], double rz, double rx)
{
	double R[9];
	rot_zx(rz, rx, R);
	memcpy(s->p0, p0, sizeof s->p0);
	s->n[0] = R[1]; s->n[1] = R[4]; s->n[2] = R[7];
	s->slope[0] = rz; s->slope[1] = rx;
}

static void ode_free(struct msk_scene_ode *o)
{
	int i;
	if (!o) return;
	for (i = 0; i < o->n; i++) dGeomDestroy(o->box[i]);
	if (o->sphere) dGeomDestroy(o->sphere);
	free(o->box);
	free(o);
	if (--ode_refs == 0) dCloseODE();
}

void msk_scene_free(msk_scene *s)
{
	if (!s) return;
	ode_free(s->ode);
	free(s->box);
	free(s);
}

/* ODE geometry of the boxes, made on the first sphere query */
static int ode_make(msk_scene *s)
{
	struct msk_scene_ode *o;
	int i;
	if (s->ode && s->ode->n == s->nbox) return 0;
	ode_free(s->ode);
	s->ode = NULL;
	if (!(o = calloc(1, sizeof *o))) return MSK_ENOMEM;
	if (ode_refs++ == 0) dInitODE2(0);
	o->box = calloc((size_t)s->nbox + 1, sizeof *o->box);
	if (!o->box) { ode_free(o); return MSK_ENOMEM; }
	o->sphere = dCreateSphere(0, 1);
	for (i = 0; i < s->nbox; i++) {
		const msk_scene_box *b = &s->box[i];
		dMatrix3 R;
		int r, c;
		o->box[i] = dCreateBox(0, b->size[0], b->size[1], b->size[2]);
		o->n = i + 1;
		for (r = 0; r < 3; r++) {
			for (c = 0; c < 3; c++) R[4 * r + c] = b->R[3 * r + c];
			R[4 * r + 3] = 0;
		}
		dGeomSetPosition(o->box[i], b->c[0], b->c[1], b->c[2]);
		dGeomSetRotation(o->box[i], R);
	}
	s->ode = o;
	return 0;
}

int msk_scene_add_box(msk_scene *s, const double c[3], const double size[3], double rz, double rx)
{
	msk_scene_box *b;
	int k;
	for (k = 0; k < 3; k++)
		if (!isfinite(c[k]) || !(isfinite(size[k]) && size[k] > 0)) return MSK_ERANGE;
	if (!isfinite(rz) || !isfinite(rx)) return MSK_ERANGE;
	b = realloc(s->box, sizeof *b * (size_t)(s->nbox + 1));
	if (!b) return MSK_ENOMEM;
	s->box = b;
	b = &s->box[s->nbox++];
	memset(b, 0, sizeof *b);
	memcpy(b->c, c, sizeof b->c);
	memcpy(b->size, size, sizeof b->size);
	b->rot[0] = rz; b->rot[1] = rx;
	rot_zx(rz, rx, b->R);
	return 0;
}

double msk_scene_height(const msk_scene *s, const double x[3])
{
	double d[3] = { x[0] - s->p0[0], x[1] - s->p0[1], x[2] - s->p0[2] };
	return msk_v3_dot(d, s->n);
}

int msk_scene_sphere(msk_scene *s, const double c[3], double r, msk_contact_pt *out, int max)
{
	int n = 0, i, k;
	if (max <= 0) return 0;
	{
		/* floor: closed form */
		double d = r - msk_scene_height(s, c);
		msk_contact_pt *p = &out[n++];
		for (k = 0; k < 3; k++) {
			p->n[k] = s->n[k];
			p->x[k] = c[k] - (r - 0.5 * d) * s->n[k];
		}
		p->d = d;
		p->obj = -1;
	}
	if (!s->nbox || ode_make(s)) return n;
	dGeomSphereSetRadius(s->ode->sphere, r + MSK_CONTACT_MARGIN);
	dGeomSetPosition(s->ode->sphere, c[0], c[1], c[2]);
	for (i = 0; i < s->nbox && n < max; i++) {
		dContactGeom g;
		if (dCollide(s->ode->sphere, s->ode->box[i], 1, &g, sizeof g) < 1) continue;
		{
			/* dCollide(o1 = sphere, o2 = box): g.normal points from the
			 * box into the sphere... ODE's convention is that the normal
			 * moves o1 out of o2 when o1 is pushed along -normal; take
			 * the direction from the contact towards the centre */
			msk_contact_pt *p = &out[n];
			double d = g.depth - MSK_CONTACT_MARGIN, nn[3], len;
			double cp[3] = { c[0] - g.pos[0], c[1] - g.pos[1], c[2] - g.pos[2] };
			for (k = 0; k < 3; k++) nn[k] = g.normal[k];
			if (msk_v3_dot(nn, cp) < 0) for (k = 0; k < 3; k++) nn[k] = -nn[k];
			len = sqrt(msk_v3_dot(nn, nn));
			if (!(len > 0)) continue;
			for (k = 0; k < 3; k++) {
				p->n[k] = nn[k] / len;
				p->x[k] = c[k] - (r - 0.5 * d) * p->n[k];
			}
			p->d = d;
			p->obj = i;
			n++;
		}
	}
	return n;
}

/* ---- the scene table ---- */
static int scene_tab(msk_tab *t, const char *path, msk_scene **out, msk_err *err);

int msk_scene_read(const char *path, msk_scene **out, msk_err *err)
{
	msk_tab *t = NULL;
	int rc;
	*out = NULL;
	if ((rc = msk_tab_read(path, &t, err))) return rc;
	return scene_tab(t, path, out, err);
}

int msk_scene_read_fp(FILE *fp, const char *name, msk_scene **out, msk_err *err)
{
	msk_tab *t = NULL;
	int rc;
	*out = NULL;
	if ((rc = msk_tab_read_fp(fp, name, &t, err))) return rc;
	return scene_tab(t, name, out, err);
}

/* the scene from its table (freed here) */
static int scene_tab(msk_tab *t, const char *path, msk_scene **out, msk_err *err)
{
	static const char *cols[] = { "kind", "x", "y", "z", "sx", "sy", "sz", "rz", "rx" };
	msk_scene *s = NULL;
	int rc, col[9], k, nfloor = 0;
	long r;
	if (!(s = msk_scene_new())) { msk_tab_free(t); return msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory"); }
	snprintf(s->file, sizeof s->file, "%s", path);
	for (k = 0; k < 9; k++)
		if ((rc = msk_tab_need(t, cols[k], &col[k], err))) goto fail;
	for (r = 0; r < t->nrow; r++) {
		const char *kind = msk_tab_str(t, r, col[0]);
		double v[8];
		int isfloor = !strcmp(kind, "floor");
		if (!isfloor && strcmp(kind, "box")) {
			rc = msk_err_set(err, MSK_EPARSE, t->file, t->line[r], col[0] + 1, "unknown kind '%s' (floor or box)", kind);
			goto fail;
		}
		for (k = 1; k < 9; k++) {
			const char *c = msk_tab_str(t, r, col[k]);
			if (isfloor && k >= 4 && k <= 6 && !strcmp(c, "-")) { v[k - 1] = 0; continue; }
			if ((rc = msk_tab_num(t, r, col[k], 0, &v[k - 1], err))) goto fail;
		}
		if (isfloor) {
			if (++nfloor > 1) { rc = msk_err_set(err, MSK_EPARSE, t->file, t->line[r], col[0] + 1, "a second floor row (one floor at most)"); goto fail; }
			if (fabs(v[6]) >= 90 || fabs(v[7]) >= 90) {
				rc = msk_err_set(err, MSK_ERANGE, t->file, t->line[r], col[fabs(v[6]) >= 90 ? 7 : 8] + 1, "floor slope must be within (-90, 90) deg");
				goto fail;
			}
			msk_scene_set_floor(s, v, v[6] * PI / 180, v[7] * PI / 180);
		} else {
			for (k = 3; k < 6; k++)
				if (!(v[k] > 0)) {
					rc = msk_err_set(err, MSK_ERANGE, t->file, t->line[r], col[k + 1] + 1, "box size %s must be > 0, found %g", cols[k + 1], v[k]);
					goto fail;
				}
			if ((rc = msk_scene_add_box(s, v, v + 3, v[6] * PI / 180, v[7] * PI / 180))) {
				rc = msk_err_set(err, rc, t->file, t->line[r], 0, "bad box");
				goto fail;
			}
			s->box[s->nbox - 1].line = t->line[r];
		}
	}
	msk_tab_free(t);
	*out = s;
	return 0;
fail:
	msk_tab_free(t);
	msk_scene_free(s);
	return rc;
}

/* ---- resultant as OpenSim's external load ---- */
double msk_contact_cop(const msk_scene *s, int n, const double (*x)[3], const double (*f)[3],
                       double fmin, double F[3], double P[3], double *T)
{
	double M[3] = { 0, 0, 0 }, Fn, a[3], m0[3], xm[3] = { 0, 0, 0 }, h;
	int i, k;
	F[0] = F[1] = F[2] = 0;
	for (i = 0; i < n; i++) {
		double c[3];
		msk_v3_cross(x[i], f[i], c);
		for (k = 0; k < 3; k++) { F[k] += f[i][k]; M[k] += c[k]; xm[k] += x[i][k] / (n > 0 ? n : 1); }
	}
	Fn = msk_v3_dot(F, s->n);
	/* moment about the plane point p0: M0 = M - p0 x F */
	msk_v3_cross(s->p0, F, a);
	for (k = 0; k < 3; k++) m0[k] = M[k] - a[k];
	if (!(fabs(Fn) >= fmin) || Fn == 0) {
		/* no defined centre of pressure: the point under the mean contact point */
		h = msk_scene_height(s, xm);
		for (k = 0; k < 3; k++) P[k] = xm[k] - h * s->n[k];
	} else {
		/* M0 = r x F + T n with r in the plane (r.n = 0):
		 * n x M0 = n x (r x F) = r (n.F) - F (n.r) = r Fn  ->  r = (n x M0) / Fn */
		double r[3];
		msk_v3_cross(s->n, m0, r);
		for (k = 0; k < 3; k++) P[k] = s->p0[k] + r[k] / Fn;
	}
	{
		double d[3] = { P[0] - s->p0[0], P[1] - s->p0[1], P[2] - s->p0[2] }, c[3];
		msk_v3_cross(d, F, c);
		*T = msk_v3_dot(m0, s->n) - msk_v3_dot(c, s->n);
	}
	return Fn;
}
