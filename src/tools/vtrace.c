/*
 * vtrace -- render a Radiance scene to a Radiance HDR, OpenEXR or PNG
 * picture.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/err.h"
#include "base/parse.h"
#include "image/img.h"
#include "render/render.h"
#include "scene/scene.h"
#include "tool.h"

static const char *prog = "vtrace";

#define VT_MAX_OUT 8

typedef struct settings {
	render_opts ro;
	render_view view;
	int xres, yres;
	const char *out[VT_MAX_OUT];    /* -o files, the first one or more */
	int nout;
	int format;
	double exposure;
	double report;          /* -t: seconds between progress lines */
	render_meter meter;
	int allow_commands;
	int stats, defaults;
	int rays;               /* -i: the ray mode */
	int nfiles;
	char **files;
} settings;

static int
usage_error(const char *msg)
{
	fprintf(stderr, "%s: %s\n%s: '%s --help' lists the options\n", prog,
		msg, prog, prog);
	return 1;
}

static void
print_defaults(const settings *s)
{
	char view[512], opts[512];

	render_view_format(&s->view, view, sizeof view);
	render_opts_format(&s->ro, opts, sizeof opts);
	printf("-x %d -y %d\n%s\n%s\n", s->xres, s->yres, view + 1, opts);
}

/* A view option: render_view_option reads it with its words. */
static int
opt_view(const tool_opt *o, char **arg, err_rec *e)
{
	int rc = render_view_option(o->dest, o->nval + 1, arg, e);

	return rc < 0 ? rc : ERR_OK;
}

#define VIEW_OPT(nm, n, mv, text) { .name = nm, .kind = TOOL_CALL, \
	.nval = n, .numbers = n > 0, .fn = opt_view, .dest = &s->view, \
	.metavar = mv, .help = text }
/* 0 to go on, TOOL_DONE after the help or the defaults, or an exit
 * status. */
static int
parse_args(settings *s, int argc, char **argv)
{
	const char *const formats[] = { "hdr", "exr", "png", NULL };
	const int format_values[] = { IMG_FORMAT_HDR, IMG_FORMAT_EXR,
		IMG_FORMAT_PNG };
	tool_opt shared[TOOL_RENDER_OPTS + 1], opts[] = {
		{ .name = "-o", .kind = TOOL_STRINGS, .dest = s->out,
		  .max = VT_MAX_OUT, .seen = &s->nout, .metavar = "file",
		  .help = "Write the picture (.hdr .pic .exr .png) to the file; "
		  "repeatable (default: HDR on standard output)." },
		{ .name = "-format", .kind = TOOL_CHOICE, .dest = &s->format,
		  .choices = formats, .values = format_values,
		  .metavar = "hdr|exr|png", .help = "The format, whatever the "
		  "suffix." },
		{ .name = "-exposure", .kind = TOOL_REAL, .nval = 1, .lo = 1e-30,
		  .hi = 1e30, .dest = &s->exposure, .metavar = "factor",
		  .help = "Multiply the pixels (HDR, EXR: and say so)." },
		{ .name = "-x", .kind = TOOL_INT, .lo = 1, .hi = IMG_MAX_DIM,
		  .dest = &s->xres, .metavar = "n", .help = "Maximum horizontal "
		  "resolution (512), reduced to the view's aspect." },
		{ .name = "-y", .kind = TOOL_INT, .lo = 1, .hi = IMG_MAX_DIM,
		  .dest = &s->yres, .metavar = "n", .help = "Maximum vertical "
		  "resolution (512)." },
		VIEW_OPT("-vtv", 0, NULL, "A perspective view (the only type)."),
		VIEW_OPT("-vp", 3, "x y z", "The view point."),
		VIEW_OPT("-vd", 3, "x y z", "The view direction."),
		VIEW_OPT("-vu", 3, "x y z", "The view up vector."),
		VIEW_OPT("-vh", 1, "deg", "The horizontal view angle."),
		VIEW_OPT("-vv", 1, "deg", "The vertical view angle."),
		VIEW_OPT("-vs", 1, "s", "The view shift, in view widths."),
		VIEW_OPT("-vl", 1, "l", "The view lift, in view heights."),
		{ .name = "-vf", .kind = TOOL_CALL, .nval = 1, .fn = opt_view,
		  .dest = &s->view, .metavar = "file", .help = "View options "
		  "from a file (a picture's VIEW= lines, or option lines)." },
		{ .name = "-allow-commands", .kind = TOOL_FLAG,
		  .dest = &s->allow_commands, .help = "Run the !command lines of "
		  "scene files." },
		{ .name = "-rays", .kind = TOOL_FLAG, .dest = &s->rays,
		  .help = "Ray mode: rays 'ox oy oz dx dy dz' on standard input, "
		  "one 'r g b' radiance a line out." },
		{ .name = "-stats", .kind = TOOL_FLAG, .dest = &s->stats,
		  .help = "Print rays by kind, what was switched off, and the "
		  "time." },
		{ .name = "-defaults", .kind = TOOL_FLAG, .dest = &s->defaults,
		  .help = "Print the settings and exit." },
		{ .name = "-f", .kind = TOOL_OLD, .new_name = "-format" },
		{ .name = "-e", .kind = TOOL_OLD, .new_name = "-exposure" },
		{ .name = "-i", .kind = TOOL_OLD, .new_name = "-rays" },
		{ .name = NULL }
	};
	const tool_cmd cmd = { .prog = "vtrace", .operands = "[scene.rad ...]",
		.about = "Render a Radiance scene (standard input without files) to "
		"a Radiance HDR, OpenEXR or PNG picture.", .shared = shared,
		.opts = opts,
		.max_ops = -1 };
	int rc;

	tool_render_opts(&s->ro, &s->report, shared);
	rc = tool_parse(&cmd, argc, argv, &s->files, &s->nfiles);

	if (rc != 0)
		return rc;
	if (s->defaults) {
		print_defaults(s);
		return TOOL_DONE;
	}
	return 0;
}

/* A line every -t seconds, or one line rewritten on a terminal. */
static void
progress(void *ud, int done, int total)
{
	settings *s = ud;
	char line[128];

	if (s->report > 0) {
		if (render_meter_due(&s->meter, done, total, line, sizeof line))
			fprintf(stderr, "%s: %s\n", prog, line);
		return;
	}
	fprintf(stderr, "\r%s: %3d%% (%d of %d rows)", prog,
		(int)(100.0 * done / total), done, total);
	if (done == total)
		fputc('\n', stderr);
}

static void
print_stats(const render_ctx *c, const settings *s)
{
	char line[600];
	int i;

	for (i = 0; render_report_line(c, s->xres, s->yres, i, line,
		sizeof line); i++)
		fprintf(stderr, "%s: %s\n", prog, line);
}

static int read_scene(const settings *s, scene *sc, render_ctx **c,
	err_rec *e);

/* -i: rays on standard input, radiances on standard output. */
static int
ray_mode(settings *s)
{
	scene sc;
	render_ctx *c = NULL;
	err_rec e;
	int rc;

	err_clear(&e);
	if (s->nfiles == 0)
		return usage_error("-rays reads rays on standard input: name the "
			"scene files");
	if (s->nout > 0)
		return usage_error("-rays writes to standard output, not -o files");
	if ((rc = read_scene(s, &sc, &c, &e)) == ERR_OK)
		rc = render_rays_stream(c, stdin, "standard input", stdout,
			"standard output", &e);
	render_free(c);
	scene_free(&sc);
	if (rc != ERR_OK)
		return tool_fail(prog, &e);
	return tool_close_stdout(prog);
}

/* Read the scene files (standard input without any) and set up. */
static int
read_scene(const settings *s, scene *sc, render_ctx **c, err_rec *e)
{
	scene_opts so;
	int rc = ERR_OK, i;

	scene_init(sc);
	so.allow_commands = s->allow_commands;
	so.command_option = "-allow-commands";
	if (s->nfiles == 0)
		rc = scene_read_file(sc, "-", &so, e);
	for (i = 0; i < s->nfiles && rc == ERR_OK; i++)
		rc = scene_read_file(sc, s->files[i], &so, e);
	if (rc == ERR_OK && sc->nsurf == 0)   /* not a black picture */
		rc = err_set_at(e, ERR_INPUT, s->nfiles == 0 ? "standard input" :
			s->nfiles == 1 ? s->files[0] : NULL, 0, "the scene has no "
			"surfaces");
	if (rc == ERR_OK)
		rc = render_new(c, sc, &s->ro, e);
	if (rc != ERR_OK)
		return rc;
	for (i = 0; i < render_warning_count(*c); i++)
		fprintf(stderr, "%s: warning: %s\n", prog,
			render_warning_line(*c, i));
	return ERR_OK;
}

/* Render the picture of the parsed settings and write it. */
static int
render_picture(settings *sp, int argc, char **argv)
{
	settings s = *sp;
	scene sc;
	render_ctx *c = NULL;
	img_image im = { 0, 0, NULL };
	img_write_opts wo;
	static afile_batch outs;
	err_rec e;
	char view[600], viewline[620], *cmd = NULL;
	const char *lines[2];
	int rc, i;

	err_clear(&e);
	if (s.nout == 0 && isatty(STDOUT_FILENO))
		return usage_error("will not write a picture to a terminal; "
			"use -o file or redirect the output");
	if (s.nout == 0 && s.format != IMG_FORMAT_AUTO &&
	    s.format != IMG_FORMAT_HDR)
		return usage_error("only HDR goes to standard output; use -o");
	if ((rc = render_view_check(&s.view, &e)) != ERR_OK)
		return tool_fail(prog, &e);

	if ((rc = read_scene(&s, &sc, &c, &e)) != ERR_OK) {
		render_free(c);
		scene_free(&sc);
		return tool_fail(prog, &e);
	}
	render_view_resolution(&s.view, &s.xres, &s.yres);
	render_meter_start(&s.meter, s.report);
	if ((rc = img_alloc(&im, s.xres, s.yres, &e)) != ERR_OK)
		goto done;
	rc = render_image(c, &s.view, s.xres, s.yres, im.rgb,
		s.report > 0 || isatty(STDERR_FILENO) ? progress : NULL, &s, &e);
	if (rc != ERR_OK)
		goto done;
	if (s.stats)
		print_stats(c, &s);
	if (render_func_error(c) != NULL) {
		render_stats st;

		render_get_stats(c, &st);
		fprintf(stderr, "%s: -keep-going: %llu of %ld pixels had function "
			"errors, the first:\n", prog, st.func_error_pixels,
			(long)s.xres * s.yres);
		err_print(stderr, prog, render_func_error(c));
	}

	cmd = tool_command_line(prog, argc, argv);
	if (cmd == NULL) {
		rc = err_set(&e, ERR_NOMEM, "out of memory");
		goto done;
	}
	render_view_format(&s.view, view, sizeof view);
	snprintf(viewline, sizeof viewline, "VIEW=%s", view);
	lines[0] = cmd;
	lines[1] = viewline;
	img_write_opts_init(&wo);
	wo.format = s.format;
	wo.header_lines = lines;
	wo.n_header_lines = 2;
	wo.software = "gonio vtrace";
	wo.exposure = s.exposure;
	/* every -o lands, or none: one batch, its temporaries removed if a
	 * signal ends the run */
	afile_batch_init(&outs);
	tool_guard_outputs(&outs);
	for (i = 0; i < s.nout && rc == ERR_OK; i++) {
		afile *af = afile_batch_open(&outs, s.out[i], &e);

		rc = af == NULL ? e.code : img_write_to(af, s.out[i], &im, &wo, &e);
	}
	if (s.nout > 0)
		rc = rc == ERR_OK ? afile_batch_commit(&outs, &e) :
			(afile_batch_abort(&outs), rc);
	if (s.nout == 0)
		rc = img_hdr_write_stream(stdout, "standard output", &im, &wo, &e);
done:
	free(cmd);
	img_free(&im);
	render_free(c);
	scene_free(&sc);
	if (rc != ERR_OK)
		return tool_fail(prog, &e);
	if (fclose(stdout) != 0) {
		err_set_errno(&e, "cannot write", "standard output");
		return tool_fail(prog, &e);
	}
	return 0;
}

static int
vtrace_main(int argc, char **argv)
{
	settings s;
	int rc;

	memset(&s, 0, sizeof s);
	render_opts_default(&s.ro);
	render_view_default(&s.view);
	s.xres = s.yres = 512;
	s.exposure = 1;
	s.format = IMG_FORMAT_AUTO;
	rc = parse_args(&s, argc, argv);
	if (rc == TOOL_DONE)
		return tool_close_stdout(prog);
	if (rc != 0)
		return rc;
	s.ro.raypath = tool_raypath();
	rc = s.rays ? ray_mode(&s) : render_picture(&s, argc, argv);
	free(s.files);
	return rc;
}

/* Linking folds constant .cal expressions: in a thread with the stack. */
int
main(int argc, char **argv)
{
	return tool_run_with_cal_stack(prog, vtrace_main, argc, argv);
}
