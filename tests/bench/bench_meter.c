/*
 * bench_meter -- what accuracy costs: for each D523 geometry and Ward-GMD
 * roughness, the evaluations, wall time and true error of a reading at
 * relative tolerances 1e-3, 1e-6 and 1e-9, the truth being a 1e-12
 * reading.  The material is a pure lobe (s = 1, black base, no Fresnel
 * scaling), the integrand of the peer study in cubature.md §4.
 *
 * Prints a Markdown table, then the comparison with the peers' figures
 * (60 deg, 1e-6) measured in the same run, then what the plane of
 * incidence being a plane of symmetry saves: the same readings by the
 * general path (an anisotropic twin, widths differing in the last bit,
 * turned 45 degrees).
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
	printf("\nAt 60 deg and 1e-6 (peer figures from the Cubpack++ / "
	    "hcubature study, cubature.md §4):\n\n");
	printf("| alpha | gonio | best peer | ratio | target | met |\n");
	printf("|---|---|---|---|---|---|\n");
	printf("| 0.01 | %ld | 157000 | %.2f | <= 50000 | %s |\n", evals60[1],
	    (double)evals60[1] / 157000.0, evals60[1] <= 50000 ? "yes" : "no");
	printf("| 0.001 | %ld | 309000 | %.2f | <= 100000 | %s |\n",
	    evals60[2], (double)evals60[2] / 309000.0,
	    evals60[2] <= 100000 ? "yes" : "no");
	if (symmetry_table(&w) != 0 || (fc = other_instruments_table(&w)) < 0)
		return 2;
	false_converged += fc;
	meter_work_free(&w);
	printf("\nfalse 'converged' (true error above the tolerance): %d\n",
	    false_converged);
	return false_converged ? 1 : 0;
}
