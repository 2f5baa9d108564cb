/*
 * render_report.c -- what a renderer says about its work, as text for a
 * tool to print: the settings, the statistics of the pictures so far, and
 * when progress is due.
 */
#include "render_int.h"

#include <stdio.h>
#include <time.h>
#include <unistd.h>

double
rt_clock_seconds(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void
render_meter_start(render_meter *m, double seconds)
{
	m->every = seconds;
	m->start = m->last = rt_clock_seconds();
}

int
render_meter_due(render_meter *m, int rows_done, int rows_total, char *buf,
	size_t size)
{
	double now = rt_clock_seconds();

	if (rows_done < rows_total && now - m->last < m->every)
		return 0;
	m->last = now;
	snprintf(buf, size, "%d%% (%d of %d rows) after %.1f s",
		rows_total > 0 ? (int)(100.0 * rows_done / rows_total) : 100,
		rows_done, rows_total, now - m->start);
	return 1;
}

void
render_opts_format(const render_opts *o, char *buf, size_t size)
{
	snprintf(buf, size, "-samples %d -threads %d\n-ab %d -ad %d -aa %g "
		"-ar %d -av %g %g %g\n-st %g -ls %d -lr %d -lw %g -seed %lu\n"
		"-simulate %s", o->samples, o->threads, o->ab, o->ad, o->aa, o->ar,
		o->av[0], o->av[1], o->av[2], o->st, o->light_samples, o->lr, o->lw,
		o->seed, o->simulate_all ? "all" : "needed");
}

int
render_report_line(const render_ctx *c, int xres, int yres, int i,
	char *buf, size_t size)
{
	const render_stats *st = &c->st;
	int k = 0;

	if (i == k++) {
		snprintf(buf, size, "rays: primary %llu, shadow %llu (%llu more "
			"not needed), specular %llu, glossy %llu, ambient %llu",
			st->primary, st->shadow, st->shadow_skipped, st->specular,
			st->glossy, st->ambient);
		return 1;
	}
	if (st->amb_records && i == k++) {
		snprintf(buf, size, "irradiance cache: %llu records, %llu values "
			"interpolated", st->amb_records, st->amb_reused);
		return 1;
	}
	if (st->func_errors && i == k++) {
		snprintf(buf, size, "function compute errors: %llu samples "
			"skipped", st->func_errors);
		return 1;
	}
	if (i - k < c->nplan) {
		snprintf(buf, size, "%s", c->plan[i - k]);
		return 1;
	}
	if (i - k == c->nplan) {
		snprintf(buf, size, "%.3f s, %d x %d pixels, %d samples each, %d "
			"threads", st->seconds, xres, yres, c->o.samples,
			c->o.threads > 0 ? c->o.threads :
			(int)sysconf(_SC_NPROCESSORS_ONLN));
		return 1;
	}
	return 0;
}
