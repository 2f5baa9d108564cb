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
	int allow_commands;
	int stats;
	int rays;               /* -i: the ray mode */
	int nfiles;
	char **files;
} settings;

static void
usage(FILE *fp)
{
	fprintf(fp,
		"usage: %s [options] [scene.rad ...]\n"
		"  -o file          picture (.hdr .pic .exr .png), repeatable; "
		"default HDR on stdout\n"
		"  -f hdr|exr|png   format, whatever the suffix\n"
		"  -e factor        exposure (PNG pixels, HDR EXPOSURE=)\n"
		"  -x n -y n        maximum resolution (512 512), reduced to the "
		"view's aspect\n"
		"  -vtv -vp x y z -vd x y z -vu x y z -vh deg -vv deg -vs s -vl l"
		"\n  -vf file         view\n"
		"  -s n             samples per pixel (1: pixel centres)\n"
		"  -n n             threads (0: all processors)\n"
		"  -ab n -ad n -av r g b   diffuse bounces, rays, ambient value\n"
		"  -st s            specular sampling threshold (.15)\n"
		"  -ls n            samples per area light (4, rounded to a square)"
		"\n  -lr n -lw w      ray depth and weight limits (7, 1e-4)\n"
		"  -seed n          random seed (0)\n"
		"  -simulate needed|all  skip what the scene does not need "
		"(default), or not\n"
		"  -allow-commands  run !command lines of scene files\n"
		"  -i               rays 'ox oy oz dx dy dz' on stdin, one "
		"'r g b' radiance a line out\n"
		"  -stats           rays by kind, what was switched off, time\n"
		"  -defaults        print the settings and exit\n"
		"  -h               this help\n", prog);
}

static int
usage_error(const char *msg)
{
	fprintf(stderr, "%s: %s\n%s: try '%s -h'\n", prog, msg, prog, prog);
	return 1;
}

static int
int_arg(int argc, char **argv, int *i, long lo, long hi, int *out,
	err_rec *e)
{
	long v;

	if (*i + 1 >= argc)
		return err_set(e, ERR_INPUT, "%s needs a value", argv[*i]);
	if (parse_long(argv[*i + 1], argv[*i], lo, hi, &v, e) != ERR_OK)
		return ERR_INPUT;
	*out = (int)v;
	*i += 1;
	return ERR_OK;
}

static int
real_arg(int argc, char **argv, int *i, double lo, double hi, double *out,
	err_rec *e)
{
	if (*i + 1 >= argc)
		return err_set(e, ERR_INPUT, "%s needs a value", argv[*i]);
	if (parse_real(argv[*i + 1], argv[*i], lo, hi, out, e) != ERR_OK)
		return ERR_INPUT;
	*i += 1;
	return ERR_OK;
}

static void
print_defaults(const settings *s)
{
	char view[512];

	render_view_format(&s->view, view, sizeof view);
	printf("-x %d -y %d\n%s\n-s %d -n %d\n-ab %d -ad %d -av %g %g %g\n"
		"-st %g -ls %d -lr %d -lw %g -seed %lu\n-simulate %s\n", s->xres,
		s->yres, view + 1, s->ro.samples, s->ro.threads, s->ro.ab, s->ro.ad,
		s->ro.av[0], s->ro.av[1], s->ro.av[2], s->ro.st,
		s->ro.light_samples, s->ro.lr, s->ro.lw, s->ro.seed,
		s->ro.simulate_all ? "all" : "needed");
}

/* 0 to go on, 1 done (help, defaults), negative: error in e. */
static int
parse_args(settings *s, int argc, char **argv, err_rec *e)
{
	int i, rc, defaults = 0;

	for (i = 1; i < argc && argv[i][0] == '-' && argv[i][1] != '\0'; i++) {
		const char *a = argv[i];

		if (strcmp(a, "--") == 0) {
			i++;
			break;
		}
		if (a[1] == 'v') {
			rc = render_view_option(&s->view, argc - i, argv + i, e);
			if (rc < 0)
				return rc;
			if (rc > 0) {
				i += rc - 1;
				continue;
			}
		}
		rc = ERR_OK;
		if (strcmp(a, "-h") == 0) {
			usage(stdout);
			return 1;
		} else if (strcmp(a, "-defaults") == 0) {
			defaults = 1;
		} else if (strcmp(a, "-o") == 0) {
			if (i + 1 >= argc)
				return err_set(e, ERR_INPUT, "-o needs a file");
			if (s->nout == VT_MAX_OUT)
				return err_set(e, ERR_INPUT, "more than %d -o files",
					VT_MAX_OUT);
			s->out[s->nout++] = argv[++i];
		} else if (strcmp(a, "-f") == 0) {
			if (i + 1 >= argc)
				return err_set(e, ERR_INPUT, "-f needs a format");
			i++;
			if (strcmp(argv[i], "hdr") == 0)
				s->format = IMG_FORMAT_HDR;
			else if (strcmp(argv[i], "exr") == 0)
				s->format = IMG_FORMAT_EXR;
			else if (strcmp(argv[i], "png") == 0)
				s->format = IMG_FORMAT_PNG;
			else
				return err_set(e, ERR_INPUT, "-f: unknown format '%s' "
					"(hdr, exr or png)", argv[i]);
		} else if (strcmp(a, "-e") == 0) {
			rc = real_arg(argc, argv, &i, 1e-30, 1e30, &s->exposure, e);
		} else if (strcmp(a, "-x") == 0) {
			rc = int_arg(argc, argv, &i, 1, IMG_MAX_DIM, &s->xres, e);
		} else if (strcmp(a, "-y") == 0) {
			rc = int_arg(argc, argv, &i, 1, IMG_MAX_DIM, &s->yres, e);
		} else if (strcmp(a, "-s") == 0) {
			rc = int_arg(argc, argv, &i, 1, 1 << 20, &s->ro.samples, e);
		} else if (strcmp(a, "-n") == 0) {
			rc = int_arg(argc, argv, &i, 0, 256, &s->ro.threads, e);
		} else if (strcmp(a, "-ab") == 0) {
			rc = int_arg(argc, argv, &i, 0, 100, &s->ro.ab, e);
		} else if (strcmp(a, "-ad") == 0) {
			rc = int_arg(argc, argv, &i, 1, 1 << 20, &s->ro.ad, e);
		} else if (strcmp(a, "-av") == 0) {
			int k;

			for (k = 0; k < 3 && rc == ERR_OK; k++) {
				if (i + 1 >= argc)
					return err_set(e, ERR_INPUT, "-av needs 3 values");
				rc = parse_real(argv[i + 1], "-av", 0, 1e30, &s->ro.av[k],
					e);
				i++;
			}
		} else if (strcmp(a, "-st") == 0) {
			rc = real_arg(argc, argv, &i, 0, 1, &s->ro.st, e);
		} else if (strcmp(a, "-ls") == 0) {
			rc = int_arg(argc, argv, &i, 1, 1 << 16, &s->ro.light_samples,
				e);
		} else if (strcmp(a, "-lr") == 0) {
			rc = int_arg(argc, argv, &i, 0, 1000, &s->ro.lr, e);
		} else if (strcmp(a, "-lw") == 0) {
			rc = real_arg(argc, argv, &i, 0, 0.999, &s->ro.lw, e);
		} else if (strcmp(a, "-seed") == 0) {
			double v;

			rc = real_arg(argc, argv, &i, 0, 4294967295.0, &v, e);
			if (rc == ERR_OK && v != (double)(unsigned long)v)
				rc = err_set(e, ERR_INPUT, "-seed: '%s' is not a whole "
					"number", argv[i]);
			s->ro.seed = (unsigned long)v;
		} else if (strcmp(a, "-allow-commands") == 0) {
			s->allow_commands = 1;
		} else if (strcmp(a, "-simulate") == 0) {
			if (i + 1 >= argc)
				return err_set(e, ERR_INPUT, "-simulate needs 'needed' "
					"or 'all'");
			i++;
			if (strcmp(argv[i], "all") == 0)
				s->ro.simulate_all = 1;
			else if (strcmp(argv[i], "needed") == 0)
				s->ro.simulate_all = 0;
			else
				return err_set(e, ERR_INPUT, "-simulate: unknown value "
					"'%s' (needed or all)", argv[i]);
		} else if (strcmp(a, "-stats") == 0) {
			s->stats = 1;
		} else if (strcmp(a, "-i") == 0) {
			s->rays = 1;
		} else {
			return err_set(e, ERR_INPUT, "unknown option '%s'", a);
		}
		if (rc != ERR_OK)
			return rc;
	}
	s->files = argv + i;
	s->nfiles = argc - i;
	if (defaults) {
		print_defaults(s);
		return 1;
	}
	return ERR_OK;
}

static void
progress(void *ud, int done, int total)
{
	(void)ud;
	fprintf(stderr, "\r%s: %3d%% (%d of %d rows)", prog,
		(int)(100.0 * done / total), done, total);
	if (done == total)
		fputc('\n', stderr);
}

/* The command line as one header line, words with blanks quoted. */
static char *
command_line(int argc, char **argv)
{
	size_t len = 1;
	char *buf, *p;
	int i;

	for (i = 0; i < argc; i++)
		len += strlen(argv[i]) + 3;
	buf = malloc(len);
	if (buf == NULL)
		return NULL;
	p = buf;
	for (i = 0; i < argc; i++) {
		const char *a = argv[i];
		int q = a[0] == '\0' || strpbrk(a, " \t'\"") != NULL;
		const char *c;

		if (i > 0)
			*p++ = ' ';
		if (q)
			*p++ = '\'';
		for (c = a; *c; c++)
			*p++ = (*c == '\n' || *c == '\r' || *c == '\'') ? '?' : *c;
		if (q)
			*p++ = '\'';
	}
	*p = '\0';
	return buf;
}

static void
print_stats(const render_ctx *c, const settings *s)
{
	render_stats st;
	int i, n = render_plan_count(c);

	render_get_stats(c, &st);
	fprintf(stderr, "%s: rays: primary %llu, shadow %llu (%llu more not "
		"needed), specular %llu, glossy %llu, ambient %llu\n", prog,
		st.primary, st.shadow, st.shadow_skipped, st.specular, st.glossy,
		st.ambient);
	if (st.func_errors)
		fprintf(stderr, "%s: function compute errors: %llu samples "
			"skipped\n", prog, st.func_errors);
	for (i = 0; i < n; i++)
		fprintf(stderr, "%s: %s\n", prog, render_plan_line(c, i));
	fprintf(stderr, "%s: %.3f s, %d x %d pixels, %d samples each, %d "
		"threads\n", prog, st.seconds, s->xres, s->yres, s->ro.samples,
		s->ro.threads > 0 ? s->ro.threads :
		(int)sysconf(_SC_NPROCESSORS_ONLN));
}

static int read_scene(const settings *s, scene *sc, render_ctx **c,
	err_rec *e);

/* -i: rays on standard input, radiances on standard output. */
static int
ray_mode(settings *s)
{
	scene sc;
	render_ctx *c = NULL;
	double *rays = NULL, *rgb = NULL;
	size_t n = 0;
	err_rec e;
	int rc;

	err_clear(&e);
	if (s->nfiles == 0)
		return usage_error("-i reads rays on standard input: name the "
			"scene files");
	if (s->nout > 0)
		return usage_error("-i writes to standard output, not -o files");
	if ((rc = read_scene(s, &sc, &c, &e)) == ERR_OK &&
	    (rc = render_rays_read(stdin, "standard input", &rays, &n, &e)) ==
	    ERR_OK) {
		rgb = malloc((n ? n : 1) * 3 * sizeof *rgb);
		rc = rgb == NULL ? err_set(&e, ERR_NOMEM, "out of memory") :
			render_rays(c, rays, n, rgb, &e);
	}
	if (rc == ERR_OK)
		rc = render_rays_write(stdout, "standard output", rgb, n, &e);
	free(rays);
	free(rgb);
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
	if (rc == ERR_OK)
		rc = render_new(c, sc, &s->ro, e);
	if (rc != ERR_OK)
		return rc;
	for (i = 0; i < render_warning_count(*c); i++)
		fprintf(stderr, "%s: warning: %s\n", prog,
			render_warning_line(*c, i));
	return ERR_OK;
}

int
main(int argc, char **argv)
{
	settings s;
	scene sc;
	render_ctx *c = NULL;
	img_image im = { 0, 0, NULL };
	img_write_opts wo;
	err_rec e;
	char view[600], viewline[620], *cmd = NULL;
	const char *lines[2];
	const char *raypath = getenv("RAYPATH");
	int rc, i;

	memset(&s, 0, sizeof s);
	render_opts_default(&s.ro);
	render_view_default(&s.view);
	s.xres = s.yres = 512;
	s.exposure = 1;
	s.format = IMG_FORMAT_AUTO;
	err_clear(&e);
	rc = parse_args(&s, argc, argv, &e);
	if (rc == 1)
		return tool_close_stdout(prog);
	if (rc < 0) {
		err_print(stderr, prog, &e);
		fprintf(stderr, "%s: try '%s -h'\n", prog, prog);
		return err_exit_status(rc);
	}
	s.ro.raypath = raypath != NULL && raypath[0] ? raypath : ".";
	if (s.rays)
		return ray_mode(&s);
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
	if ((rc = img_alloc(&im, s.xres, s.yres, &e)) != ERR_OK)
		goto done;
	rc = render_image(c, &s.view, s.xres, s.yres, im.rgb,
		isatty(STDERR_FILENO) ? progress : NULL, NULL, &e);
	if (rc != ERR_OK)
		goto done;
	if (s.stats)
		print_stats(c, &s);

	cmd = command_line(argc, argv);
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
	for (i = 0; i < s.nout && rc == ERR_OK; i++)
		rc = img_write(s.out[i], &im, &wo, &e);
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
