/*
 * bench_meter -- what accuracy costs: for each D523 geometry and Ward-GMD
 * roughness, the evaluations, wall time and true error of a reading at
 * relative tolerances 1e-3, 1e-6 and 1e-9, the truth being a 1e-12
 * reading.  The material is a pure lobe (s = 1, black base, no Fresnel
 * scaling), the integrand of the peer study in doc/cubature.md §5.
 *
 * Prints a Markdown table, then the comparison with the peers (60 deg,
 * 1e-6: their counts measured once on the same integrand, doc/cubature.md
 * §5), then what the plane of incidence being a plane of symmetry saves:
 * the same readings by the general path (an anisotropic twin, widths
 * differing in the last bit, turned 45 degrees), then the other
 * instruments, then the dense grid: 40 widths log-spaced from 1e-5 to
 * 0.3 at 1e-6 on every instrument, the dearest reading of each and the
 * false "converged" against readings at 1e-10.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "meter/meter.h"

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One reading; repeated until 0.2 s have passed, for a stable time. */
static int
timed_reading_abs(const meter_instrument *ins, const meter_geom *g,
	const brdf_inst *b, double tol, double abs_tol, meter_work *w,
	meter_reading *r, double *seconds)
{
	meter_opts o;
	err_rec e;
	double t0 = now(), t;
	int reps = 0;

	meter_opts_init(&o);
	o.rel_tol = tol;
	o.abs_tol = abs_tol;
	o.max_evals = 500000000;
	do {
		if (meter_read(ins, g, b, &o, w, r, &e) != ERR_OK) {
			fprintf(stderr, "bench_meter: %s\n", e.msg);
			return -1;
		}
		reps++;
		t = now() - t0;
	} while (t < 0.2 && reps < 1000);
	*seconds = t / reps;
	return 0;
}

/* A reading at a relative tolerance alone. */
static int
timed_reading(const meter_instrument *ins, const meter_geom *g,
	const brdf_inst *b, double tol, meter_work *w, meter_reading *r,
	double *seconds)
{
	return timed_reading_abs(ins, g, b, tol, 0.0, w, r, seconds);
}

/*
 * The other instruments -- E430 gloss, DOI and haze, D4039 -- at 1e-6
 * with the default absolute tolerance (haze of a narrow lobe is 0 to
 * any relative tolerance), against a reading at 1e-10 and 1e-7 GU.
 * Returns the number of false "converged", or -1.
 */
static int
other_instruments_table(meter_work *w)
{
	static const char *ids[] = { "e430-30", "e430-doi", "e430-h2",
		"e430-h5", "e430-20", "d4039" };
	static const double alphas[] = { 0.1, 0.01, 0.001, 0.0001 };
	const double rel = 1e-6, abs_gu = 1e-3;
	int false_converged = 0;
	size_t i, j;

	printf("\nThe other instruments at relative tolerance %g and %g GU "
	    "(true error against 1e-10 and 1e-7 GU):\n\n", rel, abs_gu);
	printf("| instrument | alpha | evaluations | time (ms) | reading | "
	    "estimated error | true error | status |\n");
	printf("|---|---|---|---|---|---|---|---|\n");
	for (i = 0; i < sizeof ids / sizeof ids[0]; i++)
		for (j = 0; j < sizeof alphas / sizeof alphas[0]; j++) {
			const meter_instrument *ins = meter_instrument_find(ids[i]);
			meter_reading ref, r;
			brdf_inst b;
			double sec, truth;
			err_rec e;

			brdf_inst_init(&b, brdf_find("ward-gmd"));
			brdf_inst_set(&b, 0, alphas[j]);
			b.spec = 1.0;
			b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
			if (brdf_inst_finish(&b, &e) != ERR_OK ||
			    timed_reading_abs(ins, NULL, &b, 1e-10, 1e-7, w, &ref,
			    &sec) != 0 ||
			    timed_reading_abs(ins, NULL, &b, rel, abs_gu, w, &r,
			    &sec) != 0)
				return -1;
			truth = fabs(r.value - ref.value);
			if (r.status == CUB_CONVERGED &&
			    truth > fmax(rel * fabs(ref.value), abs_gu))
				false_converged++;
			printf("| %s | %g | %ld | %.3f | %.9g | %.2e | %.2e | %s |\n",
			    ids[i], alphas[j], r.evals, 1e3 * sec, r.value, r.err,
			    truth, r.status == CUB_CONVERGED ? "converged" :
			    "budget");
		}
	return false_converged;
}

/* A pure lobe of width alpha, the bench's material. */
static int
pure_lobe(double alpha, brdf_inst *b)
{
	err_rec e;

	brdf_inst_init(b, brdf_find("ward-gmd"));
	brdf_inst_set(b, 0, alpha);
	b->spec = 1.0;
	b->colour[0] = b->colour[1] = b->colour[2] = 0.0;
	if (brdf_inst_finish(b, &e) != ERR_OK) {
		fprintf(stderr, "bench_meter: %s\n", e.msg);
		return -1;
	}
	return 0;
}

/* One reading, untimed. */
static int
plain_reading(const meter_instrument *ins, const brdf_inst *b, double rel,
	double abs_gu, meter_work *w, meter_reading *r)
{
	meter_opts o;
	err_rec e;

	meter_opts_init(&o);
	o.rel_tol = rel;
	o.abs_tol = abs_gu;
	o.max_evals = 500000000;
	if (meter_read(ins, NULL, b, &o, w, r, &e) != ERR_OK) {
		fprintf(stderr, "bench_meter: %s\n", e.msg);
		return -1;
	}
	return 0;
}

/*
 * The dense grid: 40 widths log-spaced from 1e-5 to 0.3, at relative
 * tolerance 1e-6 (D523 with no absolute tolerance, E430 with 0.001 GU:
 * the haze of a narrow lobe is 0), the truth a reading at 1e-10 (and
 * 1e-7 GU).  Prints the dearest reading of each instrument against its
 * target; returns the number of false "converged", or -1.
 */
static int
dense_grid_table(meter_work *w)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85", "e430-30",
		"e430-doi", "e430-h2", "e430-h5", "e430-20" };
	const double rel = 1e-6;
	const int n = 40;
	int false_total = 0;
	size_t i;

	printf("\nThe dense grid: %d widths alpha log-spaced from 1e-5 to 0.3, "
	    "relative tolerance %g (E430 also 0.001 GU), true error against "
	    "1e-10 (1e-7 GU); the dearest reading of each instrument:\n\n",
	    n, rel);
	printf("| instrument | dearest evaluations | at alpha | median | target | "
	    "met | budget | false 'converged' |\n");
	printf("|---|---|---|---|---|---|---|---|\n");
	for (i = 0; i < sizeof ids / sizeof ids[0]; i++) {
		const meter_instrument *ins = meter_instrument_find(ids[i]);
		int d523 = strncmp(ids[i], "d523", 4) == 0;
		double abs_gu = d523 ? 0.0 : 1e-3, ref_abs = d523 ? 0.0 : 1e-7;
		long worst = 0, target = d523 ? 60000 : 100000, ev[40];
		double worst_alpha = 0;
		int k, nfalse = 0, nbudget = 0;

		for (k = 0; k < n; k++) {
			double alpha = 1e-5 * exp(k / (n - 1.0) * log(0.3 / 1e-5));
			meter_reading r, ref;
			brdf_inst b;
			int j;

			if (pure_lobe(alpha, &b) != 0 ||
			    plain_reading(ins, &b, rel, abs_gu, w, &r) != 0 ||
			    plain_reading(ins, &b, 1e-10, ref_abs, w, &ref) != 0)
				return -1;
			if (r.status != METER_CONVERGED)
				nbudget++;
			else if (fabs(r.value - ref.value) >
			    fmax(rel * fabs(ref.value), abs_gu))
				nfalse++;
			if (r.evals > worst) {
				worst = r.evals;
				worst_alpha = alpha;
			}
			/* insertion sort for the median */
			for (j = k; j > 0 && ev[j - 1] > r.evals; j--)
				ev[j] = ev[j - 1];
			ev[j] = r.evals;
		}
		printf("| %s | %ld | %.3g | %ld | <= %ld | %s | %d | %d |\n", ids[i],
		    worst, worst_alpha, (ev[n / 2 - 1] + ev[n / 2]) / 2, target,
		    worst <= target ? "yes" : "no", nbudget, nfalse);
		false_total += nfalse;
	}
	return false_total;
}

/* The plane-of-symmetry saving at 1e-6, in evaluations and in time. */
static int
symmetry_table(meter_work *w)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85" };
	static const double alphas[] = { 0.1, 0.01, 0.001 };
	size_t i, j;

	printf("\nThe plane of incidence as a plane of symmetry, 1e-6: the "
	    "same reading by the general path (an anisotropic twin turned "
	    "45 deg):\n\n");
	printf("| geometry | alpha | evaluations (symmetric) | (general) | "
	    "general / symmetric | time general / symmetric | "
	    "difference (GU) |\n");
	printf("|---|---|---|---|---|---|---|\n");
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			const meter_instrument *ins = meter_instrument_find(ids[i]);
			meter_geom g = ins->geom;
			meter_reading rs, rg;
			brdf_inst b, twin;
			double ts, tg;
			err_rec e;

			brdf_inst_init(&b, brdf_find("ward-gmd"));
			brdf_inst_set(&b, 0, alphas[j]);
			b.spec = 1.0;
			b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
			if (brdf_inst_finish(&b, &e) != ERR_OK)
				return -1;
			twin = b;
			brdf_inst_set(&twin, 1, nextafter(alphas[j], 1.0));
			if (timed_reading(ins, &g, &b, 1e-6, w, &rs, &ts) != 0)
				return -1;
			g.rotation = 45.0;
			if (timed_reading(ins, &g, &twin, 1e-6, w, &rg, &tg) != 0)
				return -1;
			printf("| %s | %g | %ld | %ld | %.2f | %.2f | %.1e |\n",
			    ids[i], alphas[j], rs.evals, rg.evals,
			    (double)rg.evals / (double)rs.evals, tg / ts,
			    fabs(rg.value - rs.value));
		}
	return 0;
}

int
main(void)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85" };
	static const double alphas[] = { 0.1, 0.01, 0.001, 0.0001 };
	static const double tols[] = { 1e-3, 1e-6, 1e-9 };
	long evals60[4] = { 0 };
	int false_converged = 0, fc;
	size_t i, j, k;
	meter_work w;

	meter_work_init(&w);
	printf("| geometry | alpha | tolerance | evaluations | time (ms) | "
	    "reading (GU) | estimated error | true error | status |\n");
	printf("|---|---|---|---|---|---|---|---|---|\n");
	for (i = 0; i < 3; i++)
		for (j = 0; j < 4; j++) {
			const meter_instrument *ins = meter_instrument_find(ids[i]);
			meter_reading ref, r;
			brdf_inst b;
			double sec;
			err_rec e;

			brdf_inst_init(&b, brdf_find("ward-gmd"));
			brdf_inst_set(&b, 0, alphas[j]);
			b.spec = 1.0;
			b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
			if (brdf_inst_finish(&b, &e) != ERR_OK ||
			    timed_reading(ins, NULL, &b, 1e-12, &w, &ref, &sec) != 0)
				return 2;
			for (k = 0; k < 3; k++) {
				double truth;

				if (timed_reading(ins, NULL, &b, tols[k], &w, &r, &sec) != 0)
					return 2;
				truth = fabs(r.value - ref.value);
				/* converged must mean the tolerance was met */
				if (r.status == CUB_CONVERGED &&
				    truth > tols[k] * fabs(ref.value))
					false_converged++;
				printf("| %s | %g | %g | %ld | %.3f | %.9g | %.2e | "
				    "%.2e | %s |\n", ids[i], alphas[j], tols[k],
				    r.evals, 1e3 * sec, r.value, r.err, truth,
				    r.status == CUB_CONVERGED ? "converged" : "budget");
				if (i == 1 && k == 1)
					evals60[j] = r.evals;
			}
		}
	printf("\nAt 60 deg and 1e-6, beside the peers on the same integrand "
	    "(measured once, doc/cubature.md §5; the best is the cheapest run "
	    "that met the tolerance):\n\n");
	printf("| alpha | gonio | Cubpack++ | Cubpack++ seeded | hcubature | "
	    "gonio / best peer |\n");
	printf("|---|---|---|---|---|---|\n");
	printf("| 0.1 | %ld | 4107 | 4107 | 7599 | %.2f |\n", evals60[0],
	    (double)evals60[0] / 4107.0);
	printf("| 0.01 | %ld | 159063 | 150627 | 195891 | %.2f |\n", evals60[1],
	    (double)evals60[1] / 150627.0);
	printf("| 0.001 | %ld | fails (1098345, 2 %% wrong) | 299737 | 312613, "
	    "claims success, 1.07e-6 wrong | %.2f |\n", evals60[2],
	    (double)evals60[2] / 299737.0);
	if (symmetry_table(&w) != 0 || (fc = other_instruments_table(&w)) < 0)
		return 2;
	false_converged += fc;
	if ((fc = dense_grid_table(&w)) < 0)
		return 2;
	false_converged += fc;
	meter_work_free(&w);
	printf("\nfalse 'converged' (true error above the tolerance): %d\n",
	    false_converged);
	return false_converged ? 1 : 0;
}
