/* SPDX-License-Identifier: BSD-2-Clause */
/* test_fes.c -- pulse trains, gait profiles, recruitment, LCM publisher (lib/fes.c). */
#include "msk.h"
#include "msk_fes.h"
#include "tap.h"

#include <lcm/eventlog.h>
#include <stdlib.h>
#include <unistd.h>
#include "msk_excitation_t.h"

static void trains(void)
{
	msk_train tr;
	msk_err err;
	int k, ones;

	msk_train_defaults(&tr);
	near(msk_train_eval(&tr, 0), 1, 0, "default train: on at t = 0");
	near(msk_train_eval(&tr, 0.999), 1, 0, "default train: on at 0.999 s");
	near(msk_train_eval(&tr, 1.0), 0, 0, "default train: off at 1 s (50 %% of 2 s)");
	near(msk_train_eval(&tr, 1.5), 0, 0, "default train: off at 1.5 s");
	near(msk_train_eval(&tr, 2.0), 1, 0, "default train: on again at 2 s");

	/* period 1, duty 0.3, amplitude 0.6, delay 0.25, rise 0.1, fall 0.05 */
	tr.period = 1; tr.duty = 0.3; tr.amp = 0.6; tr.delay = 0.25; tr.rise = 0.1; tr.fall = 0.05;
	ok(msk_train_check(&tr, &err) == 0, "ramped train accepted");
	near(msk_train_eval(&tr, 0.2), 0, 0, "delayed train: 0 before the delay");
	near(msk_train_eval(&tr, 0.25), 0, 1e-12, "delayed train: starts at 0 (rise)");
	near(msk_train_eval(&tr, 0.30), 0.3, 1e-12, "rise: half way after 0.05 of 0.1 s -> 0.3");
	near(msk_train_eval(&tr, 0.45), 0.6, 1e-12, "plateau = amplitude 0.6");
	near(msk_train_eval(&tr, 0.525), 0.3, 1e-12, "fall: half way -> 0.3");
	near(msk_train_eval(&tr, 0.55), 0, 1e-12, "off at delay + duty*period");
	near(msk_train_eval(&tr, 0.9), 0, 0, "off for the rest of the period");
	near(msk_train_eval(&tr, 1.30), 0.3, 1e-9, "periodic: next period's rise");

	/* duty on a sampled grid: 0.1 s period, 50 %, 1000 samples of 1 ms -> 500 on */
	msk_train_defaults(&tr);
	tr.period = 0.1;
	for (k = 0, ones = 0; k < 1000; k++) ones += msk_train_eval(&tr, k * 0.001) == 1;
	ok(ones == 500, "50 %% duty on a 1 ms grid: %d of 1000 samples on", ones);
	tr.duty = 1;
	for (k = 0, ones = 0; k < 1000; k++) ones += msk_train_eval(&tr, k * 0.001) == 1;
	ok(ones == 1000, "duty 1: always on (%d)", ones);

	msk_train_defaults(&tr); tr.period = -1;
	ok(msk_train_check(&tr, &err) == MSK_ERANGE && strstr(err.msg, "period"), "negative period: %s", err.msg);
	msk_train_defaults(&tr); tr.duty = 0;
	ok(msk_train_check(&tr, &err) == MSK_ERANGE && strstr(err.msg, "duty"), "duty 0: %s", err.msg);
	tr.duty = 1.2;
	ok(msk_train_check(&tr, &err) == MSK_ERANGE, "duty 1.2 rejected");
	msk_train_defaults(&tr); tr.amp = 1.5;
	ok(msk_train_check(&tr, &err) == MSK_ERANGE && strstr(err.msg, "amplitude"), "amplitude 1.5: %s", err.msg);
	tr.amp = -0.1;
	ok(msk_train_check(&tr, &err) == MSK_ERANGE, "amplitude -0.1 rejected");
	msk_train_defaults(&tr); tr.rise = 0.6; tr.fall = 0.5;
	ok(msk_train_check(&tr, &err) == MSK_ERANGE && strstr(err.msg, "rise + fall"), "ramps longer than the pulse: %s", err.msg);
}

static void recruitment(void)
{
	double s = 0.3, ur = 0.8, rs, rf, prev[3] = { 0, 0, 0 };
	int k, t, mono = 1, order = 1, prop = 1, ends = 1;
	static const int type[3] = { MSK_RECRUIT_NATURAL, MSK_RECRUIT_NATURAL, MSK_RECRUIT_FES };
	static const int app[3] = { MSK_APPORTION_PCSA, MSK_APPORTION_EQUAL, MSK_APPORTION_PCSA };

	for (t = 0; t < 3; t++) {
		ends &= msk_recruit(type[t], app[t], s, ur, 0, &rs, &rf) == 0 && rs == 0 && rf == 0;
		ends &= fabs(msk_recruit(type[t], app[t], s, ur, ur, &rs, &rf) - 1) < 1e-15 && fabs(rs - s) < 1e-15;
		ends &= fabs(msk_recruit(type[t], app[t], s, ur, 1, NULL, NULL) - 1) < 1e-15;
	}
	ok(ends, "all three: 0 at u = 0, 1 (slow part = slow_frac) at u = u_rec and beyond");
	for (k = 0; k <= 1000; k++) {
		double u = k / 1000.0;
		for (t = 0; t < 3; t++) {
			double r = msk_recruit(type[t], app[t], s, ur, u, &rs, &rf);
			if (r < prev[t] - 1e-15) mono = 0;
			prev[t] = r;
			if (t < 2 && rf > 0 && rs < s - 1e-15) order = 0;
			if (t == 2 && r > 0 && fabs(rf / rs - (1 - s) / s) > 1e-12) prop = 0;
		}
	}
	ok(mono, "recruitment curves monotone on 1001 points");
	ok(order, "natural: no fast unit before all slow units (size principle)");
	ok(prop, "FES: slow and fast recruited in proportion to their PCSA (non-selective)");
	/* closed forms */
	near(msk_recruit(MSK_RECRUIT_NATURAL, MSK_APPORTION_PCSA, s, ur, 0.12, &rs, &rf), 0.15, 1e-15, "natural pcsa u=0.12: x = 0.15");
	near(rf, 0, 0, "natural pcsa u=0.12: no fast units");
	msk_recruit(MSK_RECRUIT_NATURAL, MSK_APPORTION_PCSA, s, ur, 0.4, &rs, &rf);
	near(rs, 0.3, 1e-15, "natural pcsa u=0.4: slow pool full (0.3)");
	near(rf, 0.2, 1e-15, "natural pcsa u=0.4: fast 0.5 - 0.3");
	msk_recruit(MSK_RECRUIT_NATURAL, MSK_APPORTION_EQUAL, s, ur, 0.2, &rs, &rf);
	near(rs, 0.15, 1e-15, "natural equal u=0.2: half the slow pool");
	near(rf, 0, 0, "natural equal u=0.2: no fast");
	msk_recruit(MSK_RECRUIT_NATURAL, MSK_APPORTION_EQUAL, s, ur, 0.6, &rs, &rf);
	near(rf, 0.35, 1e-15, "natural equal u=0.6: half the fast pool (0.7/2)");
	msk_recruit(MSK_RECRUIT_FES, 0, s, ur, 0.4, &rs, &rf);
	near(rs + rf, 0.5, 1e-15, "FES u = u_rec/2: sigmoid 3x^2-2x^3 = 0.5");
	near(rs, 0.15, 1e-15, "FES u = u_rec/2: slow 0.3 * 0.5");
	near(msk_recruit(MSK_RECRUIT_FES, 0, s, ur, 0.2, NULL, NULL), 0.15625, 1e-15, "FES x=0.25: 3/16 - 2/64");
	/* at low drive: natural recruits only slow, FES mostly fast when fast PCSA dominates */
	msk_recruit(MSK_RECRUIT_NATURAL, 0, s, ur, 0.05, &rs, &rf);
	ok(rs > 0 && rf == 0, "natural, u = 0.05: slow %g, fast %g", rs, rf);
	msk_recruit(MSK_RECRUIT_FES, 0, s, ur, 0.05, &rs, &rf);
	ok(rf > rs && rs > 0, "FES, u = 0.05: slow %g < fast %g (slow_frac 0.3)", rs, rf);
	ok(isnan(msk_recruit(0, 0, 1.2, ur, 0.5, NULL, NULL)), "slow_frac 1.2 -> NaN");
	ok(isnan(msk_recruit(0, 0, s, 0, 0.5, NULL, NULL)), "u_rec 0 -> NaN");

	/* activation-frequency (Brown & Loeb 2000, L = 1): Af(f05) = 1 - exp(-(1/1.176)^2.1) */
	near(msk_fes_af(17, 17), 0.50906, 2e-5, "Af at f0.5 (hand value 0.50906)");
	near(msk_fes_af(2 * 17, 17), 1 - exp(-pow(2 / 1.176, 2.1)), 1e-12, "Af at 2 f0.5");
	ok(msk_fes_af(10, 17) < msk_fes_af(20, 17) && msk_fes_af(1e4, 17) > 1 - 1e-12, "Af increasing, -> 1");

	{
		msk_stim st;
		msk_err err;
		double e, a_s, a_f;
		msk_stim_defaults(&st);
		st.amp = 5e-3;   /* 5 mA x 300 us = 1.5 uC < 3 uC threshold */
		ok(msk_stim_check(&st, &err) == 0, "stimulus accepted");
		near(msk_stim_excitation(&st, s, 1, NULL, NULL), 0, 0, "below threshold charge: 0");
		st.amp = 55e-3;  /* 16.5 uC: half way from 3 to 30 uC */
		a_s = msk_fes_af(30, 8.5); a_f = msk_fes_af(30, 17);
		e = msk_stim_excitation(&st, s, 1, &rs, &rf);
		near(rs, s * 0.5 * a_s, 1e-12, "mid charge: slow = 0.3 * 0.5 * Af(30 Hz; 8.5)");
		near(rf, 0.7 * 0.5 * a_f, 1e-12, "mid charge: fast = 0.7 * 0.5 * Af(30 Hz; 17)");
		st.amp = 65e-3;  /* envelope 0.5 -> 32.5 mA -> 9.75 uC -> x = 0.25, R = 0.15625 */
		near(msk_stim_excitation(&st, s, 0.5, NULL, NULL), s * a_s * 0.15625 + 0.7 * a_f * 0.15625, 1e-12,
		     "envelope 0.5 scales the current: x = (9.75 - 3)/27 = 0.25");
		(void)e;
		st.freq = 0;
		ok(msk_stim_check(&st, &err) == MSK_ERANGE, "frequency 0 rejected: %s", err.msg);
	}
}

static void write_file(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");
	if (fp) { fputs(text, fp); fclose(fp); }
}

static void profiles(void)
{
	char path[1024];
	const char *sd = getenv("MSK_SHAREDIR");
	msk_profile *p = NULL;
	msk_model *m = NULL;
	msk_err err;
	int rc, i, j, inrange = 1, named = 1, c;
	double stance = 0, swing = 0, pk = 0, pkat = -1;

	snprintf(path, sizeof path, "%s/data/gait_excitation_normal.tsv", sd ? sd : "share");
	rc = msk_profile_read(path, &p, &err);
	ok(rc == 0, "read %s (%s)", path, rc ? err.msg : "ok");
	if (rc) return;
	ok(p->npt == 101, "101 rows (%d)", p->npt);
	ok(p->nm == 88, "88 muscles (%d)", p->nm);
	for (i = 0; i < p->npt; i++) if (p->cycle[i] != i) inrange = 0;
	ok(inrange, "cycle = 0, 1, ..., 100 %%");
	for (j = 0, inrange = 1; j < p->nm; j++)
		for (i = 0; i < p->npt; i++) if (!(p->v[j * p->npt + i] >= 0 && p->v[j * p->npt + i] <= 1)) inrange = 0;
	ok(inrange, "all values in [0, 1]");
	for (j = 0, inrange = 1; j < p->nm; j++) if (fabs(p->v[j * p->npt] - p->v[j * p->npt + 100]) > 1e-12) inrange = 0;
	ok(inrange, "periodic: 100 %% equals 0 %% for every muscle");
	if (msk_model_open("default", &m, &err) == 0) {
		for (i = 0; i < m->nmus; i++)
			if (!m->mus[i].placeholder && msk_profile_col(p, m->mus[i].name) < 0) named = 0;
		ok(named, "every muscle of the default model has a profile column");
		msk_model_free(m);
	} else ok(0, "open default model: %s", err.msg);

	c = msk_profile_col(p, "soleus_r");
	ok(c >= 0, "soleus_r present");
	if (c < 0) { msk_profile_free(p); return; }
	/* independent value from the source (SO activations, t = 0.618 + 0.5 * 1.235 = 1.2355 s,
	 * linear between the rows 1.23 s and 1.24 s, read by hand from the .sto) */
	near(msk_profile_eval(p, c, 50), 0.27279891065619311 + 0.55 * (0.30859611312229457 - 0.27279891065619311), 1e-9,
	     "soleus_r at 50 %% = SO value at 1.2355 s");
	/* left leg, 50 %: mean of the cycles at 0.632 s and 1.862 s */
	near(msk_profile_eval(p, msk_profile_col(p, "soleus_l"), 50),
	     0.5 * (0.24127750298549713 + 0.2 * (0.29323629379249427 - 0.24127750298549713) +
	            0.17095704090630048 + 0.2 * (0.21026805578283222 - 0.17095704090630048)), 1e-9,
	     "soleus_l at 50 %% = mean of the two left cycles");
	for (i = 0; i <= 100; i++) {
		double v = p->v[c * p->npt + i];
		if (i >= 10 && i <= 60) stance += v / 51;
		if (i >= 65) swing += v / 36;
		if (v > pk) { pk = v; pkat = i; }
	}
	ok(stance > 5 * swing, "soleus_r: mean in stance 10-60 %% (%.3f) > 5 x mean in swing (%.3f)", stance, swing);
	ok(pkat >= 40 && pkat <= 62, "soleus_r peaks in late stance, at %g %%", pkat);
	ok(pk > 0.5, "soleus_r peak %.3f", pk);
	msk_profile_free(p);

	/* modifiers on a triangle 0 -> 1 (50 %) -> 0 */
	write_file("tri.tsv", "# cycle[%]\tx_r.excitation[-]\n0\t0\n50\t1\n100\t0\n");
	rc = msk_profile_read("tri.tsv", &p, &err);
	ok(rc == 0, "triangle profile read");
	if (!rc) {
		near(msk_profile_eval(p, 0, 25), 0.5, 1e-15, "linear between points");
		near(msk_profile_eval(p, 0, 130), 0.6, 1e-12, "phase taken modulo 100");
		near(msk_profile_eval_mod(p, 0, 35, 1, 10, 0), 0.5, 1e-12, "delay 10 %%: value of 25 %% at 35 %%");
		near(msk_profile_eval_mod(p, 0, 5, 1, 10, 0), 0.1, 1e-12, "delay wraps: value of 95 %% at 5 %%");
		near(msk_profile_eval_mod(p, 0, 60, 1, 0, 20), 1, 1e-12, "widen 20: max over [40, 60] = peak 1");
		near(msk_profile_eval_mod(p, 0, 80, 1, 0, 20), 0.8, 1e-12, "widen 20: max over [60, 80] = 0.8");
		near(msk_profile_eval_mod(p, 0, 20, 1, 0, 30), 0.4, 1e-12, "widen 30 across 0: max over [-10, 20] = 0.4");
		near(msk_profile_eval_mod(p, 0, 80, 0.5, 0, 20), 0.4, 1e-12, "scale 0.5");
		near(msk_profile_eval_mod(p, 0, 50, 3, 0, 0), 1, 0, "scale 3 clipped to 1");
		msk_profile_free(p);
	}
	write_file("bad1.tsv", "# cycle[%]\tx_r.excitation[-]\n0\t0\n50\t1.5\n100\t0\n");
	rc = msk_profile_read("bad1.tsv", &p, &err);
	ok(rc == MSK_ERANGE && err.line == 3 && err.col == 2, "value 1.5: %s:%ld:%d: %s", err.file, err.line, err.col, err.msg);
	write_file("bad2.tsv", "# cycle[%]\tx_r.excitation[-]\n0\t0\n50\t1\n90\t0\n");
	rc = msk_profile_read("bad2.tsv", &p, &err);
	ok(rc == MSK_ERANGE && err.line == 4, "cycle ends at 90: line %ld: %s", err.line, err.msg);
	unlink("tri.tsv"); unlink("bad1.tsv"); unlink("bad2.tsv");
}

static void names(void)
{
	msk_model *m = NULL;
	msk_err err;
	int idx[200], n = 0, i, left = 1;
	if (msk_model_open("default", &m, &err)) { ok(0, "open default: %s", err.msg); return; }
	ok(msk_fes_resolve(m, "hip-flexion", idx, &n) == 9 && n == 9, "hip-flexion = hip-flexion_r: 9 muscles");
	ok(!strcmp(m->mus[idx[0]].name + strlen(m->mus[idx[0]].name) - 2, "_r"), "right leg (%s)", m->mus[idx[0]].name);
	n = 0;
	ok(msk_fes_resolve(m, "hip-flexion_l", idx, &n) == 9, "hip-flexion_l: 9 muscles");
	for (i = 0; i < n; i++) if (m->mus[idx[i]].side != 'l') left = 0;
	ok(left, "all on the left leg");
	n = 0;
	ok(msk_fes_resolve(m, "knee-extension", idx, &n) == 3, "knee-extension: 3 (patlig placeholder skipped)");
	n = 0;
	ok(msk_fes_resolve(m, "soleus", idx, &n) == 1 && !strcmp(m->mus[idx[0]].name, "soleus_r"), "soleus = soleus_r");
	ok(msk_fes_resolve(m, "soleus", idx, &n) == 0 && n == 1, "no duplicates");
	ok(msk_fes_resolve(m, "nosuch", idx, &n) == MSK_ENOTFOUND, "unknown name");
	msk_model_free(m);
}

static void lcm_log(void)
{
	char url[300], path[256];
	const char *nm[2] = { "soleus_r", "tibant_r" };
	double u[2];
	msk_exc_pub *pub;
	lcm_eventlog_t *log;
	lcm_eventlog_event_t *ev;
	int k, got = 0, good = 1;

	snprintf(path, sizeof path, "fes-test-%ld.lcm", (long)getpid());
	snprintf(url, sizeof url, "file://%s?mode=w", path);
	pub = msk_exc_pub_new(url, NULL);
	ok(pub != NULL, "LCM publisher on %s", url);
	if (!pub) return;
	for (k = 0; k < 3; k++) {
		u[0] = 0.1 * k; u[1] = 1 - 0.25 * k;
		ok(msk_exc_pub_send(pub, 0.001 * k, 2, nm, u) == 0, "publish message %d", k);
	}
	msk_exc_pub_free(pub);
	log = lcm_eventlog_create(path, "r");
	ok(log != NULL, "read the log back");
	if (!log) return;
	for (k = 0; k < 10 && (ev = lcm_eventlog_read_next_event(log)); k++) {
		msk_excitation_t msg;
		if (strcmp(ev->channel, MSK_EXCITATION_CHANNEL)) good = 0;
		else if (msk_excitation_t_decode(ev->data, 0, ev->datalen, &msg) < 0) good = 0;
		else {
			if (msg.n != 2 || strcmp(msg.name[0], "soleus_r") || strcmp(msg.name[1], "tibant_r") ||
			    fabs(msg.t - 0.001 * got) > 1e-15 || fabs(msg.u[0] - 0.1 * got) > 1e-15 ||
			    fabs(msg.u[1] - (1 - 0.25 * got)) > 1e-15 || msg.utime <= 0)
				good = 0;
			msk_excitation_t_decode_cleanup(&msg);
			got++;
		}
		lcm_eventlog_free_event(ev);
	}
	lcm_eventlog_destroy(log);
	ok(got == 3, "3 messages on channel MSK_EXCITATION (%d)", got);
	ok(good, "names, t and u decoded as sent");
	unlink(path);
}

/* msk_train_mean against the closed form (one whole period: amp (duty -
 * (rise + fall) / (2 period))) and against the midpoint rule on
 * msk_train_eval (2e5 samples: error below 1e-4 of the amplitude) */
static void train_means(void)
{
	msk_train tr;
	double t0, t1, s = 0;
	int k, n = 200000;
	msk_train_defaults(&tr);
	tr.period = 0.5; tr.duty = 0.4; tr.amp = 0.5; tr.delay = 0.13; tr.rise = 0.03; tr.fall = 0.05;
	near(msk_train_mean(&tr, 0.13 + 0.07, 0.63 + 0.07), 0.5 * (0.4 - 0.08 / 1.0), 1e-12,
	     "train mean over one whole period = amp (duty - (rise + fall) / (2 period))");
	near(msk_train_mean(&tr, 0, 0.13), 0, 0, "train mean before the delay: 0");
	t0 = 0.05; t1 = 1.37;
	for (k = 0; k < n; k++) s += msk_train_eval(&tr, t0 + (k + 0.5) * (t1 - t0) / n);
	near(msk_train_mean(&tr, t0, t1), s / n, 1e-4 * tr.amp, "train mean over [0.05, 1.37] s (ramps, delay, partial periods) = midpoint rule on the train");
	t0 = 0.131; t1 = 0.1325;   /* inside the rise ramp: (tau0 + tau1) / 2 / rise */
	near(msk_train_mean(&tr, t0, t1), 0.5 * 0.5 * (0.001 + 0.0025) / 0.03, 1e-12, "train mean within the rise ramp = the ramp at the midpoint");
	tr.rise = tr.fall = 0; tr.delay = 0;
	near(msk_train_mean(&tr, 0.19, 0.21), 0.25, 1e-12, "train mean across the falling edge: half on");
	near(msk_train_mean(&tr, 0.3, 0.3), msk_train_eval(&tr, 0.3), 0, "train mean over an empty interval: the value");
}

int main(void)
{
	trains();
	train_means();
	recruitment();
	profiles();
	names();
	lcm_log();
	return tap_done();
}
