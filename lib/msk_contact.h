/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_contact.h -- foot-ground contact forces (lib/contact.c; mechanics layer,
 * included by msk.h).
 *
 * The force law is OpenSim's SmoothSphereHalfSpaceForce (Simbody
 * SmoothSphereHalfSpaceForceImpl::calcForce; Serrancoli et al. 2019, IEEE
 * TNSRE 27:1756, doi:10.1109/tnsre.2019.2924536), the smooth Hunt-Crossley
 * contact Falisse et al. 2019 (J R Soc Interface 16:20190402) walk on: for
 * a sphere of radius R with indentation d (m, > 0 when it penetrates) and
 * penetration rate vn (m/s, > 0 when moving into the solid), slip velocity
 * vt (tangential, m/s):
 *   k    = E^(2/3) / 2                                  (E: stiffness, N/m^2)
 *   fH   = (4/3) k sqrt(R k) (sqrt(d^2 + cf))^(3/2)      (Hertz, smoothed)
 *   fHs  = fH (1/2 + tanh(bd d) / 2)
 *   fHC  = fHs (1 + (3/2) c vn) (1/2 + tanh(bv (vn + 2 / (3 c))) / 2)
 *   vs   = sqrt(|vt|^2 + cf),  vr = vs / v_trans
 *   ff   = fHC (min(vr, 1) (mu_d + 2 (mu_s - mu_d) / (1 + vr^2)) + mu_v vs)
 * normal force fHC along the surface normal, friction ff against vt
 * (direction vt / vs).  cf (OpenSim's constant_contact_force, 1e-5) keeps
 * the derivatives finite: the force is 7.5 N at zero indentation for the
 * Falisse parameters and vanishes within a centimetre above the surface
 * (tanh(bd d)).  The contact point is midway between the surfaces: the
 * sphere's lowest point raised by d/2 (Sherman et al. 2011, as Simbody). */
#ifndef MSK_CONTACT_H
#define MSK_CONTACT_H

/* OpenSim's defaults of the smoothing constants (SmoothSphereHalfSpaceForce
 * constructProperties) */
#define MSK_CONTACT_CF 1e-5
#define MSK_CONTACT_BD 300.0
#define MSK_CONTACT_BV 50.0

/* Force on a sphere of radius r (parameters p) from a surface: n the unit
 * normal out of the solid (towards the sphere), d the indentation (m), v the
 * velocity of the sphere's material point at the contact point relative to
 * the surface (m/s).  f (N, ground axes) gets the force on the sphere;
 * returns the normal component (fHC). */
double msk_contact_force(const msk_contact_par *p, double r, double d, const double n[3],
                         const double v[3], double f[3]);
/* The same force with its derivatives, for a linearly implicit step:
 * fn (normal force), dfn_dd = dfn/dd (N/m), dfn_dvn = dfn/dvn (N s/m; vn
 * the penetration rate -v.n); the friction force ft (vector, tangential)
 * with its slip direction t1 (unit, along the slip; any tangent when
 * there is none) and the damping of the friction against the slip along
 * t1 (c1 = -d|ft|/d|vt|, may be < 0 in the Stribeck range) and across it
 * (c2 = |ft| / |vt|, secant), N s/m. */
typedef struct msk_contact_lin {
	double fn, dfn_dd, dfn_dvn;
	double ft[3], t1[3], c1, c2;
} msk_contact_lin;
void msk_contact_force_lin(const msk_contact_par *p, double r, double d, const double n[3],
                           const double v[3], msk_contact_lin *o);
/* OpenSim's defaults (stiffness 1, everything else 0, transition velocity
 * 0.01 m/s, cf bd bv as above). */
void msk_contact_par_default(msk_contact_par *p);
/* 0, or MSK_ERANGE with the parameter named in err->msg (stiffness,
 * dissipation, transition velocity and smoothing constants > 0, frictions
 * >= 0, all finite). */
int msk_contact_par_check(const msk_contact_par *p, msk_err *err);

/* ---- the ground scene: a floor plane and boxes ---- */
typedef struct msk_scene_box {
	double c[3];            /* centre, m (ground) */
	double size[3];         /* edge lengths along its own axes, m */
	double rot[2];          /* rz, rx: rotation about ground z then body x, rad */
	double R[9];            /* its axes in ground (columns) */
	long line;              /* source line (messages) */
} msk_scene_box;

typedef struct msk_scene {
	char file[256];
	double p0[3];           /* a point of the floor plane, m */
	double n[3];            /* its unit normal, up (out of the floor) */
	double slope[2];        /* rz, rx of the floor, rad */
	int nbox;
	msk_scene_box *box;
	struct msk_scene_ode *ode;  /* ODE collision geometry of the boxes (private) */
} msk_scene;

/* A flat floor through the origin (normal +y) with no boxes; NULL on no memory. */
msk_scene *msk_scene_new(void);
void msk_scene_free(msk_scene *s);
/* Read a scene table (man/simulate.1, GROUND SCENE):
 *   # kind	x[m]	y[m]	z[m]	sx[m]	sy[m]	sz[m]	rz[deg]	rx[deg]
 *   floor	0	0	0	-	-	-	5	0      (plane through x y z, tilted)
 *   box	0.6	0.05	0	0.4	0.1	1	0	0      (centre, edge lengths)
 * One floor row at most (default: y = 0, level).  Bad numbers, unknown
 * kinds, non-positive box sizes: MSK_EPARSE / MSK_ERANGE with file:line:col. */
int msk_scene_read(const char *path, msk_scene **out, msk_err *err);
int msk_scene_read_fp(FILE *fp, const char *name, msk_scene **out, msk_err *err);
/* Add a box (size > 0, finite) and/or set the floor (height through p0,
 * slopes rz, rx in rad).  0 or MSK_E*. */
int msk_scene_add_box(msk_scene *s, const double c[3], const double size[3], double rz, double rx);
void msk_scene_set_floor(msk_scene *s, const double p0[3], double rz, double rx);

/* One contact of a sphere with the scene. */
typedef struct msk_contact_pt {
	double x[3];            /* contact point (midway between the surfaces), m */
	double n[3];            /* unit normal out of the obstacle */
	double d;               /* indentation, m (may be < 0 near the surface) */
	int obj;                /* -1 floor, else box index */
} msk_contact_pt;
/* Margin (m) within which boxes report a contact before touching, so that
 * the smooth force law's tail is kept (its force is < 1e-4 N beyond it). */
#define MSK_CONTACT_MARGIN 0.02
/* Contacts of the sphere (centre c, radius r) with the floor (always: the
 * closed form, d = r - (c - p0).n) and the boxes (ODE's dCollide of a
 * dSphere with each dBox, enlarged by MSK_CONTACT_MARGIN); at most max.
 * Returns the count. */
int msk_scene_sphere(msk_scene *s, const double c[3], double r, msk_contact_pt *out, int max);
/* Signed height of point x above the floor plane, m. */
double msk_scene_height(const msk_scene *s, const double x[3]);

/* Resultant of forces f[i] at points x[i] (ground) as OpenSim's external
 * load on the floor plane of s: force F, centre of pressure P on the plane,
 * free moment T along the plane's normal (N m), so that the moment of the
 * forces about the origin is P x F + T n.  When the normal force is below
 * fmin (N) the point is undefined: P is set to the plane point under the
 * mean of x (weights 1) and T to the whole moment about it along n.
 * Returns the normal force F.n. */
double msk_contact_cop(const msk_scene *s, int n, const double (*x)[3], const double (*f)[3],
                       double fmin, double F[3], double P[3], double *T);

#endif
