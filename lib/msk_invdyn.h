/* msk_invdyn.h -- inverse dynamics (lib/invdyn.c; included by msk.h only).
 *
 * Recursive Newton-Euler on the model's tree.  The forward pass carries each
 * body's pose, angular velocity and acceleration and the acceleration of
 * its centre of mass down the tree as second-order Taylor jets in time of
 * the joint transforms (msk_kin_joint's construction with the joint
 * functions' first and second derivatives, couplers included), so that the
 * velocity-product terms of the coupled walker knee and the patella are
 * exact, not differenced.  The backward pass sums, from the leaves up, the
 * wrench each joint must pass to its subtree (inertial wrench minus gravity
 * minus the external loads); the generalised force of an independent
 * coordinate is that wrench's power on the joint's motion per unit speed of
 * the coordinate (msk_kin_joint_rate), summed over every joint the
 * coordinate moves -- so the load of a coupled coordinate (patella, the
 * knee's secondary axes) goes to its independent coordinate by the chain
 * rule, as OpenSim's inverse dynamics does.  Coupled coordinates get 0.
 * A free root (6 coordinates from ground) gives the residual forces and
 * moments of the motion and the loads.
 */
#ifndef MSK_INVDYN_H
#define MSK_INVDYN_H

/* A skeleton copy of m (bodies, joints, coordinates; no muscles) in which a
 * root joint from ground that has no coordinate (a weld: the default
 * model's pelvis) becomes a 6-DoF joint with the coordinates
 * <body>_tilt, _list, _rotation (z, x, y body-fixed, as OpenSim's
 * ground_pelvis), _tx, _ty, _tz (along ground axes), starting at the weld's
 * pose.  A root that has coordinates already (gait2392) is copied as it is.
 * 0 or MSK_E*. */
int msk_invdyn_free_root(const msk_model *m, msk_model **out, msk_err *err);

/* An external load on a body: force f (N) at point p (m) plus a torque t
 * (N m), f and t expressed in body f_in's frame, p in body p_in's (0 =
 * ground), as OpenSim's ExternalForce. */
typedef struct msk_invdyn_load {
	int body;
	int f_in, p_in;
	double f[3], p[3], t[3];
} msk_invdyn_load;

/* Generalised forces tau[ncoord] (N m or N; coupled coordinates 0) that
 * produce the accelerations qdd at (q, qd) with the loads (which act on
 * the model besides gravity).  q, qd, qdd: every coordinate (the coupled
 * ones are recomputed from their drivers).  root (may be NULL): the wrench
 * the root joint passes to the whole tree, force [0..2] and moment about
 * the ground origin [3..5], in ground.  0 or MSK_E*. */
int msk_invdyn_solve(const msk_model *m, const double *q, const double *qd, const double *qdd,
                     int nload, const msk_invdyn_load *load, double *tau, double root[6]);

/* Joint kinematics of every body at (q, qd, qdd): for body b, pose[b],
 * angular velocity w[3b..], angular acceleration al[3b..] and the
 * acceleration of its centre of mass ac[3b..] (all in ground); any output
 * may be NULL.  What the forward pass of msk_invdyn_solve uses. */
int msk_invdyn_kin(const msk_model *m, const double *q, const double *qd, const double *qdd,
                   msk_pose *pose, double *w, double *al, double *vc, double *ac);

/* ---- processing of sampled coordinates as OpenSim's inverse dynamics tool ---- */
/* OpenSim's Signal::LowpassIIR after Storage::pad: the n samples x (step dt)
 * padded at both ends by n/2 samples reflected about the end points
 * (value and slope kept), then a 3rd-order Butterworth low-pass (bilinear,
 * pre-warped) run forward and backward (zero phase; its first 4 samples
 * copied from the input on each pass, as OpenSim does), and the pad
 * removed.  y[n] may be x.  MSK_ERANGE when fc >= 1/(2 dt) (OpenSim would
 * silently use 0.49 fs), MSK_EINVAL for n < 4.
 * When ypad is not NULL it receives the n + 2 (n/2) padded, filtered
 * samples (OpenSim splines those) */
int msk_invdyn_lowpass(double dt, double fc, int n, const double *x, double *y, double *ypad);

/* Natural quintic interpolating spline through (x[i], y[i]), i < n (x
 * increasing, n >= 3): piecewise quintic, C4, third and fourth derivatives 0
 * at both ends -- the spline OpenSim's GCVSplineSet(5, ...) builds when the
 * error variance is 0 (GCVSPL, Woltring 1986), which is how the inverse
 * dynamics tool differentiates the coordinates. */
typedef struct msk_invdyn_spline msk_invdyn_spline;
int msk_invdyn_spline_new(int n, const double *x, const double *y, msk_invdyn_spline **out);
void msk_invdyn_spline_free(msk_invdyn_spline *s);
/* value, first and second derivative at x (outside the knots: the end
 * intervals' polynomials) */
double msk_invdyn_spline_eval(const msk_invdyn_spline *s, double x, double *d1, double *d2);

#endif
