/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_gait.h -- gait-cycle normalisation, goodness of fit, bands (lib/gait.c).
 *
 * Curves are joint angles in any unit (the tools use degrees).  A gait cycle
 * runs from one heel strike to the next heel strike of the same foot and is
 * sampled at npts equally spaced phases 0 .. 100 % (both ends included; the
 * tools use MSK_GAIT_NPTS = 101, i.e. every 1 %).
 *
 * Goodness of fit of simulated curves s against a reference curve r of n
 * samples, pooled over ncyc simulated cycles (SSE = sum over all cycles and
 * samples of (s - r)^2, N = ncyc n):
 *   rmse          sqrt(SSE / N)
 *   nmse[VAR]     100 SSE / (ncyc sum (r - mean r)^2)   variance-normalised
 *                                                        (= 100 (1 - r2))
 *   nmse[ENERGY]  100 SSE / (ncyc sum r^2)              energy-normalised
 *   nmse[RANGE]   100 (SSE / N) / (max r - min r)^2     range-normalised
 *   nmse[NRMSE]   100 rmse / (max r - min r)            range-normalised RMSE
 *   r2            1 - SSE / (ncyc sum (r - mean r)^2)   coefficient of
 *                                                        determination (can be < 0)
 *   peak          max |s - r|, at phase peak_phase (first occurrence)
 * A zero denominator gives NaN.
 */

#ifndef MSK_GAIT_H
#define MSK_GAIT_H

#define MSK_GAIT_NPTS 101

/* The gait-cycle time of the shipped normal gait, s: the right leg's cycle
 * of OpenSim's subject01_walk1 trial, heel strikes at 0.6182 and 1.8522 s
 * (vertical ground reaction rising through 20 N; share/data/README).  The
 * default cycle of fesgen -G and of gaitfit -F (msk_fit_opts_default). */
#define MSK_GAIT_CYCLE 1.234

enum { MSK_NMSE_VAR = 0, MSK_NMSE_ENERGY, MSK_NMSE_RANGE, MSK_NMSE_NRMSE, MSK_NMSE_N };

/* "var", "energy", "range", "nrmse"; NULL for an unknown kind. */
const char *msk_gait_nmse_name(int kind);
/* Kind from its name, -1 when unknown. */
int msk_gait_nmse_kind(const char *name);

typedef struct msk_gait_fit {
	double rmse;
	double nmse[MSK_NMSE_N];   /* %, by kind */
	double r2;
	double peak;               /* max |s - r| */
	double peak_phase;         /* phase[] value at the peak */
	long n;                    /* samples per curve */
	int ncyc;                  /* simulated curves pooled */
} msk_gait_fit;

/* Compare the ncyc curves sim[c*n + i] (c < ncyc, i < n) with ref[i].
 * phase[i] (may be NULL: then 100 i / (n - 1)) names the place of each
 * sample for peak_phase.  Returns 0, or MSK_EINVAL for n < 1, ncyc < 1 or a
 * non-finite value. */
int msk_gait_compare(const double *ref, const double *sim, long n, int ncyc,
                     const double *phase, msk_gait_fit *out);
/* One NMSE of one curve (ncyc = 1); NaN when undefined or on bad input. */
double msk_gait_nmse(const double *ref, const double *sim, long n, int kind);

/* Heel strikes: the times where f rises through thr (f[k-1] < thr <= f[k]),
 * linearly interpolated; a crossing less than min_gap after the previous
 * accepted one is ignored.  Up to cap times go to hs; *nhs gets the number
 * found (which may exceed cap).  t strictly increasing. */
int msk_gait_strikes(const double *t, const double *f, long n, double thr,
                     double min_gap, double *hs, int cap, int *nhs);

/* Cycle normalisation: y(t) (n samples, t strictly increasing) resampled by
 * a cubic spline (Forsythe-Malcolm-Moler ends) at t = hs[c] + (hs[c+1] -
 * hs[c]) k / (npts - 1), k = 0 .. npts-1, for each cycle c = 0 .. nhs-2, into
 * out[c*npts + k].  Heel strikes must increase and lie within [t[0], t[n-1]]
 * (MSK_ERANGE otherwise); MSK_EINVAL for n < 2, nhs < 2, npts < 2. */
int msk_gait_cycles(const double *t, const double *y, long n, const double *hs, int nhs,
                    int npts, double *out);
/* The same cycles, linear in time between samples (for dense, noisy records
 * such as IMU angles, where a spline would overshoot): ny curves stored row
 * by row, y[k*ny + j] at t[k]; out[(c*npts + k)*ny + j]; tau[c*npts + k]
 * (may be NULL) gets the time of each phase, hs[c] + k/(npts-1) (hs[c+1] -
 * hs[c]).  Errors as msk_gait_cycles. */
int msk_gait_cycles_linear(const double *t, const double *y, long n, int ny, const double *hs, int nhs,
                           int npts, double *tau, double *out);
/* Resample a curve given at phases x[0..n) (strictly increasing, covering
 * [x0, x1]) onto npts equally spaced phases x0 .. x1 (same spline). */
int msk_gait_regrid(const double *x, const double *y, long n, double x0, double x1,
                    int npts, double *out);

/* Band over ncyc curves curves[c*npts + k]: mean[k] and sample SD (n - 1)
 * sd[k] (NaN when ncyc == 1).  sd may be NULL. */
int msk_gait_band(const double *curves, int ncyc, int npts, double *mean, double *sd);

#endif
