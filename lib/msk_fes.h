/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_fes.h -- stimulation patterns and muscle recruitment (lib/fes.c),
 * included by msk.h.  The equations are written out in man/fesgen.1.
 *
 *  - pulse trains: the paper's 0-1 activation trains (Cardona & Garcia Cena
 *    2019: pulse width 50 %, amplitude = fraction of activation, an active
 *    delay between agonist and antagonist), with rise/fall ramps;
 *  - gait profiles: excitation over 0..100 % of the gait cycle read from a
 *    table, with the pathological modifiers scale, delay and widening;
 *  - recruitment (Virtual Muscle style, Cheng, Brown & Loeb 2000; Song et al.
 *    2008): fraction of a muscle's PCSA recruited, split slow/fast, for an
 *    excitation (natural or FES recruitment order) or for a stimulus
 *    (current x pulse width, frequency);
 *  - publishing excitations on LCM (msk_excitation_t).
 */
#ifndef MSK_FES_H
#define MSK_FES_H

/* ---- pulse trains ---- */
typedef struct msk_train {
	double period;      /* s, > 0 */
	double duty;        /* on-fraction of the period, (0, 1] */
	double amp;         /* amplitude, [0, 1] */
	double delay;       /* s, >= 0: the train starts at t = delay (0 before) */
	double rise, fall;  /* ramp times, s, >= 0, rise + fall <= duty * period */
} msk_train;

/* period 2 s, duty 0.5, amplitude 1, no delay, no ramps */
void msk_train_defaults(msk_train *tr);
/* 0, or MSK_ERANGE with a message in err (which parameter, which range) */
int msk_train_check(const msk_train *tr, msk_err *err);
/* Value at time t (s): with tau = (t - delay) mod period and W = duty*period,
 * amp * (tau/rise on [0, rise), 1 up to W - fall, (W - tau)/fall up to W,
 * 0 on [W, period)); 0 for t < delay. */
double msk_train_eval(const msk_train *tr, double t);
/* Exact mean of the train over [t0, t1] (t1 > t0; the value at t0 when
 * t1 <= t0): what a simulation step from t0 to t1 should hold (see
 * msk_sim_set_excitation). */
double msk_train_mean(const msk_train *tr, double t0, double t1);

/* ---- gait-cycle profiles ---- */
typedef struct msk_profile {
	char file[256];
	int npt;            /* points over the cycle */
	double *cycle;      /* cycle[i], %, strictly increasing from 0 to 100 */
	int nm;             /* muscles */
	char (*name)[MSK_NAME];  /* muscle names (without ".excitation") */
	double *v;          /* v[m * npt + i], in [0, 1] */
} msk_profile;

/* Read a profile table: a column "cycle" [%] from 0 to 100, and columns
 * "<muscle>.excitation"; values in [0, 1].  "-" reads stdin. */
int msk_profile_read(const char *path, msk_profile **out, msk_err *err);
void msk_profile_free(msk_profile *p);
int msk_profile_col(const msk_profile *p, const char *muscle);   /* -1 when absent */
/* Value of column m at phase (% of the cycle, taken modulo 100), linear
 * between points.  With the modifiers: delay (% of the cycle, the profile
 * shifted later) and widen (%, each burst prolonged: the maximum of the
 * profile over [phase - delay - widen, phase - delay]), then times scale,
 * clipped to [0, 1]. */
double msk_profile_eval(const msk_profile *p, int m, double phase);
double msk_profile_eval_mod(const msk_profile *p, int m, double phase,
                            double scale, double delay, double widen);

/* ---- recruitment ---- */
enum { MSK_APPORTION_PCSA = 0, MSK_APPORTION_EQUAL = 1 };

/* Recruited fraction of the muscle's PCSA for excitation u (0..1), split
 * into slow and fast parts (fractions of the whole PCSA; either pointer may
 * be NULL).  type MSK_RECRUIT_NATURAL: size principle, the slow pool first;
 * apportion says how the recruitment range [0, u_rec] is shared between the
 * pools (PCSA: in proportion to their PCSA; EQUAL: half each).
 * MSK_RECRUIT_FES: non-selective (Gregory & Bickel 2005), both pools in
 * proportion to their PCSA along a sigmoid recruitment curve
 * R = 3x^2 - 2x^3, x = u / u_rec.  Returns slow + fast, or NaN for bad
 * parameters (slow_frac outside [0, 1], u_rec outside (0, 1]). */
double msk_recruit(int type, int apportion, double slow_frac, double u_rec, double u,
                   double *slow, double *fast);

/* Virtual Muscle activation-frequency relation at optimal length (Brown &
 * Loeb 2000): 1 - exp(-((f/f05) / (a_f n_f))^n_f), a_f = 0.56, n_f = 2.1. */
double msk_fes_af(double f, double f05);

typedef struct msk_stim {
	double freq;        /* pulse frequency, Hz */
	double pw;          /* pulse width, s */
	double amp;         /* current, A */
	double q_th, q_sat; /* charge per pulse at threshold / full recruitment, C */
	double f05_slow, f05_fast; /* Hz at which each pool gives half its force */
} msk_stim;

/* 30 Hz, 300 us, 0 A, threshold 3 uC, saturation 30 uC, f05 8.5 / 17 Hz */
void msk_stim_defaults(msk_stim *s);
int msk_stim_check(const msk_stim *s, msk_err *err);
/* Excitation produced by the stimulus with its current scaled by env (0..1):
 * x = clip((env*amp*pw - q_th) / (q_sat - q_th), 0, 1), R = 3x^2 - 2x^3
 * (FES recruitment), slow = slow_frac R Af(freq, f05_slow),
 * fast = (1 - slow_frac) R Af(freq, f05_fast); returns slow + fast. */
double msk_stim_excitation(const msk_stim *s, double slow_frac, double env,
                           double *slow, double *fast);

/* ---- resolving names: muscle or group, a bare name meaning the right leg ---- */
/* Append to idx (no duplicates, placeholders skipped) the muscles that name
 * denotes: a muscle, a group (Table 7: hip-flexion_r ...), or either with
 * "_r" appended.  Returns the number added (>= 0) or MSK_ENOTFOUND /
 * MSK_ENOMEM.  idx must hold m->nmus entries; *n is its current length. */
int msk_fes_resolve(const msk_model *m, const char *name, int *idx, int *n);

/* ---- LCM publisher of msk_excitation_t ---- */
typedef struct msk_exc_pub msk_exc_pub;
/* url as for lcm_create ("file:///tmp/x.lcm?mode=w", "memq://", ...). */
msk_exc_pub *msk_exc_pub_new(const char *url, const char *channel);
/* One message; utime is the wall clock in microseconds.  0 or MSK_EIO. */
int msk_exc_pub_send(msk_exc_pub *p, double t, int n, const char *const *names, const double *u);
void msk_exc_pub_free(msk_exc_pub *p);
#define MSK_EXCITATION_CHANNEL "MSK_EXCITATION"

#endif
