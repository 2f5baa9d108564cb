/*
 * tool_render.c -- vtrace's rendering options as a table: those of the
 * renderer (render_opts), -t, and the options of rpict that have no
 * meaning here, read with their value and a note saying why.
 */
#include "tool.h"

#include <string.h>

#include "base/parse.h"

static int
opt_seed(const tool_opt *o, char **arg, err_rec *e)
{
	double v;
	int rc = parse_real(arg[1], arg[0], 0, 4294967295.0, &v, e);

	if (rc == ERR_OK && v != (double)(unsigned long)v)
		return err_set(e, ERR_INPUT, "-seed: '%s' is not a whole number",
			arg[1]);
	*(unsigned long *)o->dest = (unsigned long)v;
	return rc;
}

#define RPICT_OPT(nm, mv, why) { .name = nm, .kind = TOOL_IGNORED, \
	.nval = 1, .numbers = 1, .metavar = mv, .help = why }

void
tool_render_opts(render_opts *ro, double *report, tool_opt *out)
{
	static const char *const simulate[] = { "needed", "all", NULL };
	const tool_opt t[TOOL_RENDER_OPTS] = {
		{ .name = "-samples", .kind = TOOL_INT, .lo = 1, .hi = 1 << 20,
		  .dest = &ro->samples, .metavar = "n", .help = "Samples per "
		  "pixel (1: pixel centres)." },
		{ .name = "-threads", .kind = TOOL_INT, .lo = 0, .hi = 256,
		  .dest = &ro->threads, .metavar = "n", .help = "Threads (0: "
		  "all processors)." },
		{ .name = "-ab", .kind = TOOL_INT, .lo = 0, .hi = 100,
		  .dest = &ro->ab, .metavar = "n", .help = "Diffuse "
		  "bounces." },
		{ .name = "-ad", .kind = TOOL_INT, .lo = 1, .hi = 1 << 20,
		  .dest = &ro->ad, .metavar = "n", .help = "Ambient rays at the "
		  "first bounce." },
		{ .name = "-aa", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 1,
		  .dest = &ro->aa, .metavar = "a", .help = "Irradiance cache "
		  "accuracy (.2; 0: no cache, every ambient value sampled)." },
		{ .name = "-ar", .kind = TOOL_INT, .lo = 0, .hi = 1 << 20,
		  .dest = &ro->ar, .metavar = "n", .help = "Irradiance cache "
		  "resolution: records need be no nearer than the scene size "
		  "over n (64; 0: no limit)." },
		{ .name = "-av", .kind = TOOL_REAL, .nval = 3, .lo = 0, .hi = 1e30,
		  .dest = ro->av, .metavar = "r g b", .help = "The ambient "
		  "value where bounces stop." },
		{ .name = "-st", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 1,
		  .dest = &ro->st, .metavar = "s", .help = "Specular sampling "
		  "threshold (.15)." },
		{ .name = "-ls", .kind = TOOL_INT, .lo = 1, .hi = 1 << 16,
		  .dest = &ro->light_samples, .metavar = "n", .help = "Samples "
		  "per area light (4, rounded to a square)." },
		{ .name = "-lr", .kind = TOOL_INT, .lo = 0, .hi = 1000,
		  .dest = &ro->lr, .metavar = "n", .help = "Ray depth limit "
		  "(7; 0: none)." },
		{ .name = "-lw", .kind = TOOL_REAL, .nval = 1, .lo = 0,
		  .hi = 0.999, .dest = &ro->lw, .metavar = "w", .help = "Ray "
		  "weight limit (1e-4)." },
		{ .name = "-seed", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = opt_seed, .dest = &ro->seed, .metavar = "n",
		  .help = "Random seed (0)." },
		{ .name = "-simulate", .kind = TOOL_CHOICE,
		  .dest = &ro->simulate_all, .choices = simulate,
		  .metavar = "needed|all", .help = "Skip what the scene does not "
		  "need (the default), or not." },
		{ .name = "-keep-going", .kind = TOOL_FLAG,
		  .dest = &ro->keep_going, .help = "A failing function material "
		  "skips samples instead of stopping; report the pixels "
		  "affected." },
		{ .name = "-t", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 1e6,
		  .dest = report, .metavar = "seconds", .help = "Report "
		  "progress on the standard error at least this often, terminal "
		  "or not (0: a progress line on a terminal only)." },
		RPICT_OPT("-ps", "n", "every pixel is traced (rpict -ps 1)."),
		RPICT_OPT("-pt", "t", "every pixel is traced, none interpolated."),
		RPICT_OPT("-pj", "j", "-samples 1 traces pixel centres (rpict -pj "
			"0), more are jittered over the whole pixel (-pj 1)."),
		RPICT_OPT("-pa", "a", "pixels are square: the resolution follows "
			"the view's aspect."),
		RPICT_OPT("-dj", "j", "area lights are sampled over their area "
			"(-ls), distant sources narrower than 0.25 radians at their "
			"centre (rpict -dj 0)."),
		RPICT_OPT("-dt", "t", "every light gets its shadow rays (rpict "
			"-dt 0)."),
		RPICT_OPT("-dc", "c", "every shadow ray is traced (rpict -dc 1)."),
		RPICT_OPT("-ds", "s", "lights are sampled by -ls, not subdivided by "
			"size."),
		RPICT_OPT("-dr", "n", "no virtual sources: mirrors reflect lights "
			"only by their own rays."),
		RPICT_OPT("-dp", "n", "no virtual sources to pretest."),
		RPICT_OPT("-ss", "s", "one glossy ray a hit (rpict -ss 1)."),
		RPICT_OPT("-as", "n", "records take -ad rays, none added where "
			"they vary most."),
		RPICT_OPT("-aw", "n", "-av is used as given."),
		{ .name = "-s", .kind = TOOL_OLD, .new_name = "-samples" },
		{ .name = "-n", .kind = TOOL_OLD, .new_name = "-threads" },
	};
	int k;

	for (k = 0; k < TOOL_RENDER_OPTS; k++)
		out[k] = t[k];
	memset(&out[k], 0, sizeof out[k]);
}
