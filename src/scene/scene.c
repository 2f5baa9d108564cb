/*
 * scene.c -- reader for Radiance scene descriptions.
 *
 * The input is read whole into memory and cut into whitespace-separated
 * words; "#" comments and "!command" lines are recognised only where a
 * primitive may start, as Radiance does.  Argument lists are grown as their
 * words arrive, so a hostile count costs nothing before the words exist.
 */
#include "scene.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "base/num.h"
#include "base/parse.h"

/* Nesting of !commands whose output runs more !commands. */
#define SCENE_MAX_DEPTH 8
/* Characters of a word or command quoted in a message. */
#define QUOTE_MAX 60

typedef struct kind_info {
	const char *name;
	scene_kind kind;
	int smin, smax;         /* string count range (-1: no limit) */
	int rmin, rmax;         /* real count range (-1: no limit) */
} kind_info;

static const kind_info kinds[] = {
	{ "plastic",  SCENE_PLASTIC,  0, 0, 5, 5 },
	{ "metal",    SCENE_METAL,    0, 0, 5, 5 },
	{ "mirror",   SCENE_MIRROR,   0, 0, 3, 3 },
	{ "light",    SCENE_LIGHT,    0, 0, 3, 3 },
	{ "glow",     SCENE_GLOW,     0, 0, 4, 4 },
	{ "plasfunc", SCENE_PLASFUNC, 2, -1, 4, -1 },
	{ "metfunc",  SCENE_METFUNC,  2, -1, 4, -1 },
	{ "BRTDfunc", SCENE_BRTDFUNC, 10, -1, 9, -1 },
	{ "texfunc",  SCENE_TEXFUNC,  4, -1, 0, -1 },
	{ "sphere",   SCENE_SPHERE,   0, 0, 4, 4 },
	{ "bubble",   SCENE_BUBBLE,   0, 0, 4, 4 },
	{ "polygon",  SCENE_POLYGON,  0, 0, 9, -1 },
	{ "cone",     SCENE_CONE,     0, 0, 8, 8 },
	{ "cup",      SCENE_CUP,      0, 0, 8, 8 },
	{ "cylinder", SCENE_CYLINDER, 0, 0, 7, 7 },
	{ "tube",     SCENE_TUBE,     0, 0, 7, 7 },
	{ "ring",     SCENE_RING,     0, 0, 8, 8 },
	{ "source",   SCENE_SOURCE,   0, 0, 4, 4 },
};

/* Radiance types this reader knows of but does not render. */
static const char *const unsupported[] = {
	"trans", "glass", "dielectric", "interface", "plastic2", "metal2",
	"trans2", "spotlight", "illum", "mist", "antimatter", "prism1",
	"prism2", "plasdata", "metdata", "transfunc", "transdata", "BSDF",
	"aBSDF", "ashik2", "WGMDfunc", "texdata", "colorfunc",
	"brightfunc", "colordata", "brightdata", "colorpict", "colortext",
	"brighttext", "mixfunc", "mixdata", "mixpict", "mixtext", "instance",
	"mesh", "alias",
};

typedef struct reader {
	scene *s;
	const scene_opts *o;
	const char *p, *end;
	const char *file;       /* owned by s */
	long line;
	long last;              /* line of the last word read */
	err_rec *e;
} reader;

typedef struct word {
	const char *p;
	size_t len;
	long line;
} word;

const char *
scene_kind_name(scene_kind k)
{
	size_t i;

	for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
		if (kinds[i].kind == k)
			return kinds[i].name;
	return "?";
}

int
scene_kind_is_material(scene_kind k)
{
	return k < SCENE_FIRST_SURFACE;
}

int
scene_kind_is_texture(scene_kind k)
{
	return k == SCENE_TEXFUNC;
}

int
scene_chain_material(const scene *s, int m)
{
	/* chains only point back to earlier entries, so this ends */
	while (m >= 0 && scene_kind_is_texture(s->mat[m].kind))
		m = s->mat[m].modifier;
	return m;
}

void
scene_init(scene *s)
{
	memset(s, 0, sizeof *s);
}

static void
prim_free(scene_prim *p)
{
	int i;

	free(p->name);
	for (i = 0; i < p->nstr; i++)
		free(p->str[i]);
	free(p->str);
	free(p->real);
}

void
scene_free(scene *s)
{
	int i;

	for (i = 0; i < s->nmat; i++)
		prim_free(&s->mat[i]);
	for (i = 0; i < s->nsurf; i++)
		prim_free(&s->surf[i]);
	for (i = 0; i < s->nfiles; i++)
		free(s->files[i]);
	free(s->mat);
	free(s->surf);
	free(s->files);
	scene_init(s);
}

int
scene_find_material(const scene *s, const char *name)
{
	int i;

	for (i = s->nmat - 1; i >= 0; i--)
		if (strcmp(s->mat[i].name, name) == 0)
			return i;
	return -1;
}

/* Copy at most QUOTE_MAX characters of text for a message. */
static void
quote(char *out, size_t outsize, const char *text, size_t len)
{
	size_t i, n = len > QUOTE_MAX ? QUOTE_MAX : len;

	if (n >= outsize - 4)
		n = outsize - 4;
	for (i = 0; i < n; i++)
		out[i] = (unsigned char)text[i] < 0x20 ? '?' : text[i];
	if (n < len)
		memcpy(out + n, "...", 4);
	else
		out[n] = '\0';
}

static int
grow(void **arr, int *cap, int need, size_t elsize)
{
	void *p;
	int n;

	if (need <= *cap)
		return 0;
	n = *cap < 8 ? 8 : *cap;
	while (n < need) {
		if (n > (1 << 29))
			return -1;
		n *= 2;
	}
	p = realloc(*arr, (size_t)n * elsize);
	if (p == NULL)
		return -1;
	*arr = p;
	*cap = n;
	return 0;
}

static const char *
add_file(scene *s, const char *name)
{
	char *copy;

	if (grow((void **)&s->files, &s->capfiles, s->nfiles + 1,
		sizeof *s->files) != 0)
		return NULL;
	copy = strdup(name);
	if (copy == NULL)
		return NULL;
	s->files[s->nfiles++] = copy;
	return copy;
}

static int
nomem(reader *r)
{
	return err_set_at(r->e, ERR_NOMEM, r->file, r->line, "out of memory");
}

static int
is_space(int c)
{
	return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' ||
		c == '\f';
}

/* Skip white space; 1 when input remains.  Binary bytes are an error. */
static int
skip_space(reader *r, int *rc)
{
	*rc = ERR_OK;
	while (r->p < r->end) {
		unsigned char c = (unsigned char)*r->p;

		if (c == '\n')
			r->line++;
		else if (!is_space(c)) {
			if (c < 0x20 || c == 0x7f) {
				*rc = err_set_at(r->e, ERR_INPUT, r->file, r->line,
					"unexpected byte 0x%02x (not a scene file?)",
					c);
				return 0;
			}
			return 1;
		}
		r->p++;
	}
	return 0;
}

/* Next word; ERR_OK with w->len 0 at the end of input. */
static int
next_word(reader *r, word *w)
{
	int rc;

	w->len = 0;
	w->line = r->line;
	if (!skip_space(r, &rc))
		return rc;
	w->p = r->p;
	w->line = r->line;
	while (r->p < r->end && !is_space((unsigned char)*r->p)) {
		unsigned char c = (unsigned char)*r->p;

		if (c < 0x20 || c == 0x7f)
			return err_set_at(r->e, ERR_INPUT, r->file, r->line,
				"unexpected byte 0x%02x (not a scene file?)", c);
		r->p++;
	}
	w->len = (size_t)(r->p - w->p);
	r->last = w->line;
	return ERR_OK;
}

static int
word_is(const word *w, const char *s)
{
	return strlen(s) == w->len && memcmp(w->p, s, w->len) == 0;
}

static char *
word_dup(const word *w)
{
	char *s = malloc(w->len + 1);

	if (s != NULL) {
		memcpy(s, w->p, w->len);
		s[w->len] = '\0';
	}
	return s;
}

/* Read one word that must exist; what names it for the message. */
static int
need_word(reader *r, word *w, const char *what, const char *prim)
{
	int rc = next_word(r, w);

	if (rc != ERR_OK)
		return rc;
	if (w->len == 0)
		return err_set_at(r->e, ERR_INPUT, r->file, r->last,
			"unexpected end of input: %s of '%s' missing", what, prim);
	return ERR_OK;
}

static int
read_count(reader *r, const char *what, const char *prim, long *n)
{
	char buf[32], q[QUOTE_MAX + 4];
	err_rec pe;
	word w;
	int rc = need_word(r, &w, what, prim);

	if (rc != ERR_OK)
		return rc;
	if (w.len >= sizeof buf) {
		quote(q, sizeof q, w.p, w.len);
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"%s of '%s': '%s' is not a count", what, prim, q);
	}
	memcpy(buf, w.p, w.len);
	buf[w.len] = '\0';
	if (parse_long(buf, what, 0, SCENE_MAX_ARGS, n, &pe) != ERR_OK)
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"%s of '%s': '%s' is not a count (0 to %ld)", what, prim,
			buf, SCENE_MAX_ARGS);
	return ERR_OK;
}

static int
read_real(reader *r, const char *prim, long i, double *v)
{
	char buf[72], q[QUOTE_MAX + 4];
	err_rec pe;
	word w;
	int rc = need_word(r, &w, "real argument", prim);

	if (rc != ERR_OK)
		return rc;
	quote(q, sizeof q, w.p, w.len);
	if (w.len >= sizeof buf)
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"real argument %ld of '%s': '%s' is not a number", i + 1,
			prim, q);
	memcpy(buf, w.p, w.len);
	buf[w.len] = '\0';
	if (parse_real(buf, "x", -HUGE_VAL, HUGE_VAL, v, &pe) != ERR_OK)
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"real argument %ld of '%s': '%s' is not a finite number",
			i + 1, prim, q);
	return ERR_OK;
}

static const kind_info *
find_kind(const word *w)
{
	size_t i;

	for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
		if (word_is(w, kinds[i].name))
			return &kinds[i];
	return NULL;
}

static int
is_unsupported(const word *w)
{
	size_t i;

	for (i = 0; i < sizeof unsupported / sizeof unsupported[0]; i++)
		if (word_is(w, unsupported[i]))
			return 1;
	return 0;
}

static double
dist3(const double *a, const double *b)
{
	return sqrt(num_sq(a[0] - b[0]) + num_sq(a[1] - b[1]) +
		num_sq(a[2] - b[2]));
}

static double
len3(const double *a)
{
	return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* Geometry and argument sanity beyond the counts. */
static int
check_prim(reader *r, const scene_prim *p, long line)
{
	const double *a = p->real;
	const char *t = scene_kind_name(p->kind), *n = p->name;

	switch (p->kind) {
	case SCENE_SPHERE:
	case SCENE_BUBBLE:
		if (!(a[3] > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': radius must be positive", t, n);
		break;
	case SCENE_POLYGON: {
		double nx = 0, ny = 0, nz = 0, size = 0;
		int i, nv = p->nreal / 3;

		if (p->nreal % 3 != 0)
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"polygon '%s': %d real arguments are not whole "
				"vertices (3 per vertex)", n, p->nreal);
		for (i = 0; i < nv; i++) {
			const double *u = a + 3 * i, *v = a + 3 * ((i + 1) % nv);

			nx += (u[1] - v[1]) * (u[2] + v[2]);
			ny += (u[2] - v[2]) * (u[0] + v[0]);
			nz += (u[0] - v[0]) * (u[1] + v[1]);
			size = fmax(size, dist3(u, a));
		}
		if (!(sqrt(nx * nx + ny * ny + nz * nz) > 1e-12 * size * size) ||
		    !isfinite(nx + ny + nz))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"polygon '%s' has no area", n);
		break;
	}
	case SCENE_CONE:
	case SCENE_CUP:
		if (!(dist3(a, a + 3) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': end points coincide", t, n);
		if (a[6] < 0 || a[7] < 0 || (a[6] == 0 && a[7] == 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': radii must be >= 0 and not both 0", t, n);
		break;
	case SCENE_CYLINDER:
	case SCENE_TUBE:
		if (!(dist3(a, a + 3) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': end points coincide", t, n);
		if (!(a[6] > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': radius must be positive", t, n);
		break;
	case SCENE_RING:
		if (!(len3(a + 3) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"ring '%s': normal is zero", n);
		if (a[6] < 0 || a[7] < 0 || a[6] == a[7])
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"ring '%s': radii must be >= 0 and differ", n);
		break;
	case SCENE_SOURCE:
		if (!(len3(a) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"source '%s': direction is zero", n);
		if (!(a[3] > 0 && a[3] <= 360))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"source '%s': angle must be in (0, 360] degrees", n);
		break;
	case SCENE_MIRROR:
		break;
	default:
		break;
	}
	return ERR_OK;
}

static int read_input(reader *r);

/* Run a !command and read its output as scene input. */
static int
run_command(reader *r, const char *cmd, long line)
{
	char q[QUOTE_MAX + 4], name[200];
	reader sub;
	FILE *fp;
	char *buf = NULL;
	size_t len = 0, cap = 0;
	const char *fname;
	int rc, status;

	quote(q, sizeof q, cmd, strlen(cmd));
	if (!r->o || !r->o->allow_commands) {
		if (r->o && r->o->command_option)
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"'!%s' runs a command; use %s to permit it", q,
				r->o->command_option);
		return err_set_at(r->e, ERR_INPUT, r->file, line,
			"'!%s' runs a command, which is not permitted", q);
	}
	if (r->s->depth >= SCENE_MAX_DEPTH)
		return err_set_at(r->e, ERR_LIMIT, r->file, line,
			"'!%s': commands nested deeper than %d", q, SCENE_MAX_DEPTH);
	fflush(NULL);
	fp = popen(cmd, "r");
	if (fp == NULL)
		return err_set_at(r->e, ERR_SYSTEM, r->file, line,
			"cannot run '!%s': %s", q, strerror(errno));
	for (;;) {
		size_t got;

		if (len == cap) {
			char *nb;

			if (cap >= SCENE_MAX_INPUT) {
				free(buf);
				pclose(fp);
				return err_set_at(r->e, ERR_LIMIT, r->file, line,
					"output of '!%s' exceeds %zu bytes", q,
					SCENE_MAX_INPUT);
			}
			cap = cap ? 2 * cap : 65536;
			nb = realloc(buf, cap);
			if (nb == NULL) {
				free(buf);
				pclose(fp);
				return nomem(r);
			}
			buf = nb;
		}
		got = fread(buf + len, 1, cap - len, fp);
		len += got;
		if (got == 0)
			break;
	}
	status = pclose(fp);
	if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		free(buf);
		if (status != -1 && WIFEXITED(status))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"'!%s' failed with exit status %d", q,
				WEXITSTATUS(status));
		return err_set_at(r->e, ERR_INPUT, r->file, line,
			"'!%s' failed", q);
	}
	snprintf(name, sizeof name, "%s:%ld: !%s", r->file, line, q);
	fname = add_file(r->s, name);
	if (fname == NULL) {
		free(buf);
		return nomem(r);
	}
	sub = *r;
	sub.p = buf;
	sub.end = buf + len;
	sub.file = fname;
	sub.line = 1;
	sub.last = 1;
	r->s->depth++;
	rc = read_input(&sub);
	r->s->depth--;
	free(buf);
	return rc;
}

/* A "!command" line from r->p (at the '!'), with backslash continuation. */
static int
read_command(reader *r)
{
	long line = r->line;
	char *cmd;
	size_t n = 0;
	const char *p = r->p + 1;
	int rc;

	cmd = malloc((size_t)(r->end - p) + 1);
	if (cmd == NULL)
		return nomem(r);
	while (p < r->end && *p != '\n') {
		if (*p == '\\' && p + 1 < r->end && p[1] == '\n') {
			cmd[n++] = ' ';
			p += 2;
			r->line++;
			continue;
		}
		if ((unsigned char)*p < 0x20 && *p != '\t' && *p != '\r') {
			free(cmd);
			return err_set_at(r->e, ERR_INPUT, r->file, r->line,
				"unexpected byte 0x%02x (not a scene file?)",
				(unsigned char)*p);
		}
		cmd[n++] = *p++;
	}
	cmd[n] = '\0';
	r->p = p;
	rc = run_command(r, cmd, line);
	free(cmd);
	return rc;
}

static int
read_prim(reader *r, const word *modw)
{
	char q[QUOTE_MAX + 4], *name = NULL;
	const kind_info *ki;
	scene_prim p;
	word typew, idw, w;
	long ns, ni, nr, i;
	int rc, cap;

	memset(&p, 0, sizeof p);
	quote(q, sizeof q, modw->p, modw->len);
	rc = next_word(r, &typew);
	if (rc == ERR_OK && typew.len == 0)
		return err_set_at(r->e, ERR_INPUT, r->file, r->last,
			"unexpected end of input after '%s'", q);
	if (rc != ERR_OK)
		return rc;
	ki = find_kind(&typew);
	if (ki == NULL) {
		quote(q, sizeof q, typew.p, typew.len);
		if (is_unsupported(&typew))
			return err_set_at(r->e, ERR_INPUT, r->file, typew.line,
				"type '%s' is not supported", q);
		return err_set_at(r->e, ERR_INPUT, r->file, typew.line,
			"unknown type '%s'", q);
	}
	rc = next_word(r, &idw);
	if (rc == ERR_OK && idw.len == 0)
		return err_set_at(r->e, ERR_INPUT, r->file, r->last,
			"unexpected end of input: %s without a name", ki->name);
	if (rc != ERR_OK)
		return rc;
	p.kind = ki->kind;
	p.loc.file = r->file;
	p.loc.line = idw.line;
	p.name = name = word_dup(&idw);
	if (name == NULL)
		return nomem(r);
	quote(q, sizeof q, name, idw.len);

	/* modifier */
	if (word_is(modw, "void")) {
		p.modifier = -1;
	} else {
		char mq[QUOTE_MAX + 4], *mname = word_dup(modw);

		if (mname == NULL) {
			rc = nomem(r);
			goto fail;
		}
		p.modifier = scene_find_material(r->s, mname);
		free(mname);
		quote(mq, sizeof mq, modw->p, modw->len);
		if (p.modifier < 0) {
			rc = err_set_at(r->e, ERR_INPUT, r->file, modw->line,
				"undefined modifier '%s'", mq);
			goto fail;
		}
		if (scene_kind_is_material(ki->kind) &&
		    !scene_kind_is_texture(ki->kind) &&
		    (!scene_kind_is_texture(r->s->mat[p.modifier].kind) ||
		    scene_chain_material(r->s, p.modifier) >= 0)) {
			int bad = scene_chain_material(r->s, p.modifier);

			rc = err_set_at(r->e, ERR_INPUT, r->file, modw->line,
				"%s '%s' is modified by %s '%s': only textures "
				"may modify a material", ki->name, q,
				scene_kind_name(r->s->mat[bad].kind),
				r->s->mat[bad].name);
			goto fail;
		}
	}
	if (!scene_kind_is_material(ki->kind) &&
	    scene_chain_material(r->s, p.modifier) < 0) {
		rc = err_set_at(r->e, ERR_INPUT, r->file, modw->line,
			p.modifier < 0 ? "%s '%s' has no material (void)" :
			"%s '%s' has no material: its modifiers end in void",
			ki->name, q);
		goto fail;
	}

	/* strings */
	if ((rc = read_count(r, "string count", q, &ns)) != ERR_OK)
		goto fail;
	cap = 0;
	for (i = 0; i < ns; i++) {
		if ((rc = need_word(r, &w, "string argument", q)) != ERR_OK)
			goto fail;
		if (grow((void **)&p.str, &cap, p.nstr + 1, sizeof *p.str) != 0 ||
		    (p.str[p.nstr] = word_dup(&w)) == NULL) {
			rc = nomem(r);
			goto fail;
		}
		p.nstr++;
	}
	/* integers: no type read here takes any */
	if ((rc = read_count(r, "integer count", q, &ni)) != ERR_OK)
		goto fail;
	if (ni != 0) {
		rc = err_set_at(r->e, ERR_INPUT, r->file, r->line,
			"%s '%s' takes no integer arguments (got %ld)", ki->name,
			q, ni);
		goto fail;
	}
	/* reals */
	if ((rc = read_count(r, "real count", q, &nr)) != ERR_OK)
		goto fail;
	cap = 0;
	for (i = 0; i < nr; i++) {
		double v;

		if ((rc = read_real(r, q, i, &v)) != ERR_OK)
			goto fail;
		if (grow((void **)&p.real, &cap, p.nreal + 1, sizeof *p.real)
		    != 0) {
			rc = nomem(r);
			goto fail;
		}
		p.real[p.nreal++] = v;
	}

	if (p.nstr < ki->smin || (ki->smax >= 0 && p.nstr > ki->smax)) {
		if (ki->kind == SCENE_MIRROR)
			rc = err_set_at(r->e, ERR_INPUT, r->file, p.loc.line,
				"mirror '%s': a substitute material is not "
				"supported", q);
		else if (ki->smax == ki->smin)
			rc = err_set_at(r->e, ERR_INPUT, r->file, p.loc.line,
				"%s '%s' takes %d string arguments, not %d",
				ki->name, q, ki->smin, p.nstr);
		else
			rc = err_set_at(r->e, ERR_INPUT, r->file, p.loc.line,
				"%s '%s' takes at least %d string arguments, not %d",
				ki->name, q, ki->smin, p.nstr);
		goto fail;
	}
	if (p.nreal < ki->rmin || (ki->rmax >= 0 && p.nreal > ki->rmax)) {
		if (ki->rmax == ki->rmin)
			rc = err_set_at(r->e, ERR_INPUT, r->file, p.loc.line,
				"%s '%s' takes %d real arguments, not %d",
				ki->name, q, ki->rmin, p.nreal);
		else
			rc = err_set_at(r->e, ERR_INPUT, r->file, p.loc.line,
				"%s '%s' takes at least %d real arguments, not %d",
				ki->name, q, ki->rmin, p.nreal);
		goto fail;
	}
	if ((rc = check_prim(r, &p, p.loc.line)) != ERR_OK)
		goto fail;

	if (scene_kind_is_material(ki->kind)) {
		if (grow((void **)&r->s->mat, &r->s->capmat, r->s->nmat + 1,
			sizeof *r->s->mat) != 0) {
			rc = nomem(r);
			goto fail;
		}
		r->s->mat[r->s->nmat++] = p;
	} else {
		if (grow((void **)&r->s->surf, &r->s->capsurf, r->s->nsurf + 1,
			sizeof *r->s->surf) != 0) {
			rc = nomem(r);
			goto fail;
		}
		r->s->surf[r->s->nsurf++] = p;
	}
	return ERR_OK;
fail:
	prim_free(&p);
	return rc;
}

static int
read_input(reader *r)
{
	int rc;

	for (;;) {
		word w;

		if (!skip_space(r, &rc))
			return rc;
		if (*r->p == '#') {
			while (r->p < r->end && *r->p != '\n')
				r->p++;
			continue;
		}
		if (*r->p == '!') {
			if ((rc = read_command(r)) != ERR_OK)
				return rc;
			continue;
		}
		if ((rc = next_word(r, &w)) != ERR_OK)
			return rc;
		if ((rc = read_prim(r, &w)) != ERR_OK)
			return rc;
	}
}

int
scene_read_text(scene *s, const char *text, size_t len, const char *name,
	const scene_opts *o, err_rec *e)
{
	reader r;

	r.s = s;
	r.o = o;
	r.p = text;
	r.end = text + len;
	r.line = 1;
	r.last = 1;
	r.e = e;
	r.file = add_file(s, name ? name : "-");
	if (r.file == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	return read_input(&r);
}

int
scene_read_file(scene *s, const char *path, const scene_opts *o,
	err_rec *e)
{
	FILE *fp;
	char *buf = NULL;
	size_t len = 0, cap = 0;
	int rc, is_stdin = strcmp(path, "-") == 0;

	fp = is_stdin ? stdin : fopen(path, "rb");
	if (fp == NULL)
		return err_set_errno(e, "cannot open", path);
	for (;;) {
		size_t got;

		if (len == cap) {
			char *nb;

			if (cap >= SCENE_MAX_INPUT) {
				rc = err_set(e, ERR_LIMIT, "'%s' exceeds %zu bytes",
					path, SCENE_MAX_INPUT);
				goto done;
			}
			cap = cap ? 2 * cap : 65536;
			nb = realloc(buf, cap);
			if (nb == NULL) {
				rc = err_set(e, ERR_NOMEM, "out of memory reading '%s'",
					path);
				goto done;
			}
			buf = nb;
		}
		got = fread(buf + len, 1, cap - len, fp);
		len += got;
		if (got == 0)
			break;
	}
	if (ferror(fp)) {
		rc = err_set_errno(e, "cannot read", path);
		goto done;
	}
	rc = scene_read_text(s, buf, len, is_stdin ? "-" : path, o, e);
done:
	free(buf);
	if (!is_stdin)
		fclose(fp);
	return rc;
}

int
scene_find_file(const char *name, const char *raypath, char *out,
	size_t outsize, err_rec *e)
{
	const char *p;
	FILE *fp;

	if (strchr(name, '/') != NULL || raypath == NULL || *raypath == '\0') {
		if (strlen(name) + 1 > outsize)
			return err_set(e, ERR_INPUT, "file name '%s' is too long",
				name);
		if ((fp = fopen(name, "r")) == NULL)
			return err_set(e, ERR_INPUT, "cannot find '%s'", name);
		fclose(fp);
		strcpy(out, name);
		return ERR_OK;
	}
	for (p = raypath;;) {
		const char *q = strchr(p, ':');
		size_t dlen = q ? (size_t)(q - p) : strlen(p);
		int n;

		if (dlen == 0)
			n = snprintf(out, outsize, "%s", name);
		else
			n = snprintf(out, outsize, "%.*s/%s", (int)dlen, p, name);
		if (n > 0 && (size_t)n < outsize &&
		    (fp = fopen(out, "r")) != NULL) {
			fclose(fp);
			return ERR_OK;
		}
		if (q == NULL)
			break;
		p = q + 1;
	}
	return err_set(e, ERR_INPUT, "cannot find '%s' in RAYPATH '%s'", name,
		raypath);
}
