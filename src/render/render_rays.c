/*
 * render_rays.c -- the ray mode: rays read as text, one radiance a ray.
 *
 * The whole input is read and checked before the first ray is traced, so
 * bad input gives a located message and no output at all.  Ray i (from 0)
 * is traced with random stream i, as pixel i of a picture would be: the
 * values do not depend on how the input is cut or on the thread count.
 */
#include "render_int.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"

static int
is_blank(int c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* One line's six numbers into v; ERR_OK, or ERR_INPUT located. */
static int
parse_ray_line(char *line, const char *name, long lineno, double v[6],
	err_rec *e)
{
	static const char *const what[6] = {
		"ox", "oy", "oz", "dx", "dy", "dz"
	};
	char *p = line;
	int k;

	for (k = 0; ; k++) {
		char *w, save;
		err_rec pe;

		while (is_blank((unsigned char)*p))
			p++;
		if (*p == '\0' || *p == '\n') {
			if (k == 6)
				break;
			return err_set_at(e, ERR_INPUT, name, lineno,
				"%d numbers where a ray needs 6 (ox oy oz dx dy dz)",
				k);
		}
		if (k == 6)
			return err_set_at(e, ERR_INPUT, name, lineno,
				"more than 6 numbers (ox oy oz dx dy dz)");
		w = p;
		while (*p != '\0' && *p != '\n' && !is_blank((unsigned char)*p))
			p++;
		save = *p;
		*p = '\0';
		if (parse_real(w, what[k], -1e30, 1e30, &v[k], &pe) != ERR_OK) {
			double x;
			const char *problem = parse_real_problem(w, &x);
			int rc = err_set_at(e, ERR_INPUT, name, lineno,
				"%s: '%.40s' %s", what[k], w, problem != NULL ? problem :
				"is out of range [-1e30, 1e30]");

			*p = save;
			return rc;
		}
		*p = save;
	}
	if (v[3] == 0 && v[4] == 0 && v[5] == 0)
		return err_set_at(e, ERR_INPUT, name, lineno,
			"the direction is zero");
	return ERR_OK;
}

int
render_rays_read(FILE *in, const char *name, double **rays, size_t *nrays,
	err_rec *e)
{
	char *line = NULL;
	size_t cap = 0, n = 0, room = 0;
	double *v = NULL;
	long lineno = 0;
	ssize_t len;
	int rc = ERR_OK;

	*rays = NULL;
	*nrays = 0;
	errno = 0;
	while ((len = getline(&line, &cap, in)) >= 0) {
		char *p = line;

		lineno++;
		if ((size_t)len != strlen(line)) {
			rc = err_set_at(e, ERR_INPUT, name, lineno,
				"a NUL byte (not a text file?)");
			break;
		}
		while (is_blank((unsigned char)*p) || *p == '\n')
			p++;
		if (*p == '\0' || *p == '#')
			continue;       /* blank lines and comments */
		if (n == room) {
			size_t nr = room ? 2 * room : 256;
			double *nv;

			if (nr > RENDER_RAYS_MAX) {
				rc = err_set_at(e, ERR_LIMIT, name, lineno,
					"more than %zu rays", (size_t)RENDER_RAYS_MAX);
				break;
			}
			nv = realloc(v, nr * 6 * sizeof *v);
			if (nv == NULL) {
				rc = err_set(e, ERR_NOMEM, "out of memory");
				break;
			}
			v = nv;
			room = nr;
		}
		if ((rc = parse_ray_line(line, name, lineno, v + 6 * n, e)) !=
		    ERR_OK)
			break;
		n++;
	}
	if (rc == ERR_OK && ferror(in))
		rc = err_set_errno(e, "cannot read", name);
	free(line);
	if (rc != ERR_OK) {
		free(v);
		return rc;
	}
	*rays = v;
	*nrays = n;
	return ERR_OK;
}

int
render_rays(render_ctx *c, const double *rays, size_t n, double *rgb,
	err_rec *e)
{
	size_t i;
	int rc;

	for (i = 0; i < n; i++) {
		const double *r = rays + 6 * i;

		rc = render_ray(c, v3(r[0], r[1], r[2]), v3(r[3], r[4], r[5]),
			(unsigned long)i, rgb + 3 * i, e);
		if (rc != ERR_OK)
			return rc;
	}
	return ERR_OK;
}

int
render_rays_write(FILE *out, const char *name, const double *rgb, size_t n,
	err_rec *e)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (fprintf(out, "%.6e\t%.6e\t%.6e\n", rgb[3 * i], rgb[3 * i + 1],
			rgb[3 * i + 2]) < 0)
			return err_set_errno(e, "cannot write", name);
	if (fflush(out) != 0 || ferror(out))
		return err_set_errno(e, "cannot write", name);
	return ERR_OK;
}

int
render_rays_stream(render_ctx *c, FILE *in, const char *in_name, FILE *out,
	const char *out_name, err_rec *e)
{
	double *rays = NULL, *rgb = NULL;
	size_t n = 0;
	int rc = render_rays_read(in, in_name, &rays, &n, e);

	if (rc == ERR_OK) {
		rgb = malloc((n ? n : 1) * 3 * sizeof *rgb);
		rc = rgb == NULL ? err_set(e, ERR_NOMEM, "out of memory") :
			render_rays(c, rays, n, rgb, e);
	}
	if (rc == ERR_OK)
		rc = render_rays_write(out, out_name, rgb, n, e);
	free(rays);
	free(rgb);
	return rc;
}
