/*
 * mread_formats.c -- the materials of glTF, Mitsuba 3 and pbrt-v4 files
 * as the models of src/models/brdf_layer.c.  Each format is read by a
 * small parser of its own syntax (JSON; XML elements, attributes and
 * comments; pbrt's tokens), enough for the files gonio writes and for
 * hand-written files of the same materials.  What a reader cannot
 * express in its model (a texture, a mix of metal and dielectric,
 * another bsdf) is refused with its location.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"
#include "mread_int.h"

/* ---- the file's text ---------------------------------------------------- */

static int
slurp(const char *path, char **text, size_t *len, err_rec *e)
{
	FILE *fp = fopen(path, "rb");
	char *buf = NULL;
	size_t cap = 0, n = 0;

	if (fp == NULL)
		return err_set_errno(e, "cannot open", path);
	for (;;) {
		size_t got;

		if (cap - n < 4096) {
			char *nb;

			if (cap > ((size_t)64 << 20)) {
				free(buf);
				fclose(fp);
				return err_set_at(e, ERR_INPUT, path, 0, "larger than "
				    "64 MB: not a material file");
			}
			cap = cap ? 2 * cap : 8192;
			if ((nb = realloc(buf, cap + 1)) == NULL) {
				free(buf);
				fclose(fp);
				return err_set(e, ERR_NOMEM, "out of memory");
			}
			buf = nb;
		}
		got = fread(buf + n, 1, cap - n, fp);
		n += got;
		if (got == 0)
			break;
	}
	if (ferror(fp)) {
		free(buf);
		fclose(fp);
		return err_set_errno(e, "cannot read", path);
	}
	fclose(fp);
	buf[n] = '\0';
	if (strlen(buf) != n) {
		free(buf);
		return err_set_at(e, ERR_INPUT, path, 0, "a NUL byte: not a text "
		    "file");
	}
	*text = buf;
	*len = n;
	return ERR_OK;
}

static long
line_of(const char *text, const char *at)
{
	long line = 1;

	for (; text < at; text++)
		line += *text == '\n';
	return line;
}

/* A real from a token of n characters, strictly. */
static int
real_of(const char *s, size_t n, const char *what, double *v, err_rec *e)
{
	char buf[64];

	if (n == 0 || n >= sizeof buf)
		return err_set(e, ERR_INPUT, "%s: '%.*s' is not a number", what,
		    (int)(n < 40 ? n : 40), s);
	memcpy(buf, s, n);
	buf[n] = '\0';
	return parse_real(buf, what, -1e300, 1e300, v, e);
}

/* The instance of model name: colour c, parameters p[0..n-1] (the
 * luminance parameter from the colour). */
static int
make(mread_mat *m, const char *name, const double c[3], const double *p,
	int n, const char *file, long line, err_rec *e)
{
	brdf_inst *b = &m->b;
	int i, rc;

	brdf_inst_init(b, brdf_find(name));
	for (i = 0; i < 3; i++)
		b->colour[i] = c[i];
	for (i = 0; i < n; i++)
		brdf_inst_set(b, i, p[i]);
	if ((rc = brdf_inst_finish(b, e)) != ERR_OK)
		return err_set_at(e, rc, file, line, "%s", e->msg);
	return ERR_OK;
}

/* ---- glTF (JSON) -------------------------------------------------------- */

enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ };

typedef struct jnode {
	int type;
	double num;
	const char *s;          /* J_STR: the raw characters */
	size_t n;
	const char *key;        /* member of an object: its raw key */
	size_t keylen;
	int child, next;        /* first element or member, next sibling */
	const char *at;
} jnode;

typedef struct jparse {
	const char *text, *p, *path;
	jnode *node;
	int n, cap, depth;
	err_rec *e;
} jparse;

static int jvalue(jparse *j);

static int
jerr(jparse *j, const char *what)
{
	return err_set_at(j->e, ERR_INPUT, j->path, line_of(j->text, j->p),
	    "JSON: %s", what);
}

static void
jspace(jparse *j)
{
	while (*j->p == ' ' || *j->p == '\t' || *j->p == '\n' || *j->p == '\r')
		j->p++;
}

static int
jnew(jparse *j, int type)
{
	if (j->n == j->cap) {
		int cap = j->cap ? 2 * j->cap : 64;
		jnode *nn;

		if (cap > 1000000)
			return jerr(j, "too many values");
		if ((nn = realloc(j->node, (size_t)cap * sizeof *nn)) == NULL)
			return err_set(j->e, ERR_NOMEM, "out of memory");
		j->node = nn;
		j->cap = cap;
	}
	memset(&j->node[j->n], 0, sizeof j->node[j->n]);
	j->node[j->n].type = type;
	j->node[j->n].child = j->node[j->n].next = -1;
	j->node[j->n].at = j->p;
	return j->n++;
}

/* A string's raw characters (escapes kept) after the opening quote. */
static int
jstring(jparse *j, const char **s, size_t *n)
{
	const char *q = ++j->p;

	while (*q != '"') {
		if (*q == '\0' || (unsigned char)*q < 0x20)
			return jerr(j, "unterminated string");
		q += *q == '\\' && q[1] != '\0' ? 2 : 1;
	}
	*s = j->p;
	*n = (size_t)(q - j->p);
	j->p = q + 1;
	return ERR_OK;
}

static int
jlist(jparse *j, int k, int obj)
{
	int last = -1, rc;

	j->p++;
	jspace(j);
	if (*j->p == (obj ? '}' : ']')) {
		j->p++;
		return k;
	}
	for (;;) {
		const char *key = NULL;
		size_t keylen = 0;
		int c;

		jspace(j);
		if (obj) {
			if (*j->p != '"')
				return jerr(j, "a member name expected");
			if ((rc = jstring(j, &key, &keylen)) != ERR_OK)
				return rc;
			jspace(j);
			if (*j->p++ != ':')
				return jerr(j, "':' expected");
		}
		if ((c = jvalue(j)) < 0)
			return c;
		j->node[c].key = key;
		j->node[c].keylen = keylen;
		if (last < 0)
			j->node[k].child = c;
		else
			j->node[last].next = c;
		last = c;
		jspace(j);
		if (*j->p == ',') {
			j->p++;
			continue;
		}
		if (*j->p == (obj ? '}' : ']')) {
			j->p++;
			return k;
		}
		return jerr(j, obj ? "',' or '}' expected" : "',' or ']' expected");
	}
}

static int
jvalue(jparse *j)
{
	int k, rc;

	jspace(j);
	if (++j->depth > 64)
		return jerr(j, "nested too deeply");
	if (*j->p == '{' || *j->p == '[') {
		int obj = *j->p == '{';

		if ((k = jnew(j, obj ? J_OBJ : J_ARR)) < 0)
			return k;
		k = jlist(j, k, obj);
	} else if (*j->p == '"') {
		if ((k = jnew(j, J_STR)) < 0)
			return k;
		if ((rc = jstring(j, &j->node[k].s, &j->node[k].n)) != ERR_OK)
			return rc;
	} else if (strncmp(j->p, "true", 4) == 0 ||
	    strncmp(j->p, "false", 5) == 0 || strncmp(j->p, "null", 4) == 0) {
		if ((k = jnew(j, *j->p == 'n' ? J_NULL : J_BOOL)) < 0)
			return k;
		j->node[k].num = *j->p == 't';
		j->p += *j->p == 'f' ? 5 : 4;
	} else {
		size_t n = strspn(j->p, "0123456789+-.eE");

		if ((k = jnew(j, J_NUM)) < 0)
			return k;
		if (real_of(j->p, n, "JSON number", &j->node[k].num, j->e) !=
		    ERR_OK)
			return err_set_at(j->e, ERR_INPUT, j->path,
			    line_of(j->text, j->p), "%s", j->e->msg);
		j->p += n;
	}
	j->depth--;
	return k;
}

/* Member key of object k, or -1. */
static int
jget(const jparse *j, int k, const char *key)
{
	int c;

	if (k < 0 || j->node[k].type != J_OBJ)
		return -1;
	for (c = j->node[k].child; c >= 0; c = j->node[c].next)
		if (j->node[c].keylen == strlen(key) &&
		    memcmp(j->node[c].key, key, j->node[c].keylen) == 0)
			return c;
	return -1;
}

/* A number member in [lo, hi], or def when absent. */
static int
jnum(jparse *j, int k, const char *key, double def, double lo, double hi,
	double *v)
{
	int c = jget(j, k, key);

	*v = def;
	if (c < 0)
		return ERR_OK;
	if (j->node[c].type != J_NUM || !(j->node[c].num >= lo &&
	    j->node[c].num <= hi))
		return err_set_at(j->e, ERR_INPUT, j->path,
		    line_of(j->text, j->node[c].at), "%s must be a number in "
		    "[%g, %g]", key, lo, hi);
	*v = j->node[c].num;
	return ERR_OK;
}

static int
read_gltf(mread_mat *m, const char *path, const char *name, err_rec *e)
{
	jparse j;
	char *text;
	size_t len;
	int root, mats, k, pick = -1, count = 0, rc, c;
	double col[4] = { 1, 1, 1, 1 }, metallic, rough, w, ior, p[3];

	if ((rc = slurp(path, &text, &len, e)) != ERR_OK)
		return rc;
	memset(&j, 0, sizeof j);
	j.text = j.p = text;
	j.path = path;
	j.e = e;
	if ((root = jvalue(&j)) < 0) {
		rc = root;
		goto done;
	}
	jspace(&j);
	if (*j.p != '\0') {
		rc = jerr(&j, "text after the value");
		goto done;
	}
	mats = jget(&j, root, "materials");
	if (mats < 0 || j.node[mats].type != J_ARR) {
		rc = err_set_at(e, ERR_INPUT, path, 0, "glTF: no materials");
		goto done;
	}
	for (k = j.node[mats].child; k >= 0; k = j.node[k].next) {
		int nm = jget(&j, k, "name");
		int match = name == NULL || (nm >= 0 && j.node[nm].type == J_STR &&
		    j.node[nm].n == strlen(name) &&
		    memcmp(j.node[nm].s, name, j.node[nm].n) == 0);

		if (match) {
			pick = k;
			count++;
		}
	}
	if (count != 1) {
		rc = name != NULL && count == 0 ? err_set_at(e, ERR_INPUT, path, 0,
		    "glTF: no material '%s'", name) : err_set_at(e, ERR_INPUT, path,
		    0, "glTF: %d materials: name the one to read", count);
		goto done;
	}
	{
		int pbr = jget(&j, pick, "pbrMetallicRoughness");
		int ext = jget(&j, pick, "extensions"), x;
		int bc = jget(&j, pbr, "baseColorFactor");
		long line = line_of(text, j.node[pick].at);

		if (bc >= 0) {
			int i = 0;

			if (j.node[bc].type != J_ARR) {
				rc = err_set_at(e, ERR_INPUT, path, line,
				    "baseColorFactor is not an array");
				goto done;
			}
			for (c = j.node[bc].child; c >= 0; c = j.node[c].next, i++)
				if (i > 3 || j.node[c].type != J_NUM ||
				    !(j.node[c].num >= 0 && j.node[c].num <= 1)) {
					rc = err_set_at(e, ERR_INPUT, path, line,
					    "baseColorFactor must be 4 numbers in [0, 1]");
					goto done;
				} else {
					col[i] = j.node[c].num;
				}
			if (i != 4) {
				rc = err_set_at(e, ERR_INPUT, path, line,
				    "baseColorFactor must be 4 numbers in [0, 1]");
				goto done;
			}
		}
		if ((rc = jnum(&j, pbr, "metallicFactor", 1, 0, 1, &metallic)) ||
		    (rc = jnum(&j, pbr, "roughnessFactor", 1, 0, 1, &rough)) ||
		    (rc = jnum(&j, jget(&j, ext, "KHR_materials_specular"),
		    "specularFactor", 1, 0, 1, &w)) ||
		    (rc = jnum(&j, jget(&j, ext, "KHR_materials_ior"), "ior",
		    1.5, 1, 10, &ior)))
			goto done;
		for (x = j.node[pick].child; x >= 0; x = j.node[x].next)
			if (j.node[x].keylen > 7 && memcmp(j.node[x].key + j.node[x].keylen
			    - 7, "Texture", 7) == 0)
				break;
		if (x < 0 && pbr >= 0)
			for (x = j.node[pbr].child; x >= 0; x = j.node[x].next)
				if (j.node[x].keylen > 7 && memcmp(j.node[x].key +
				    j.node[x].keylen - 7, "Texture", 7) == 0)
					break;
		if (x >= 0) {
			rc = err_set_at(e, ERR_INPUT, path, line_of(text, j.node[x].at),
			    "glTF: %.*s: the meter reads no textures",
			    (int)j.node[x].keylen, j.node[x].key);
			goto done;
		}
		for (x = ext >= 0 ? j.node[ext].child : -1; x >= 0;
		    x = j.node[x].next)
			if (!(j.node[x].keylen == 22 && memcmp(j.node[x].key,
			    "KHR_materials_specular", 22) == 0) &&
			    !(j.node[x].keylen == 17 && memcmp(j.node[x].key,
			    "KHR_materials_ior", 17) == 0)) {
				rc = err_set_at(e, ERR_INPUT, path,
				    line_of(text, j.node[x].at), "glTF: extension "
				    "%.*s is not read (KHR_materials_specular and "
				    "KHR_materials_ior are)", (int)j.node[x].keylen,
				    j.node[x].key);
				goto done;
			}
		if (metallic != 0.0 && metallic != 1.0) {
			rc = err_set_at(e, ERR_INPUT, path, line, "glTF: metallicFactor "
			    "%g: the meter reads a dielectric (0) or a metal (1)",
			    metallic);
			goto done;
		}
		snprintf(m->title, sizeof m->title, "glTF material (%s:%ld)", path,
		    line);
		{
			int nm = jget(&j, pick, "name");

			if (nm >= 0 && j.node[nm].type == J_STR)
				snprintf(m->title, sizeof m->title, "glTF material "
				    "'%.*s' (%s:%ld)", (int)(j.node[nm].n < 200 ?
				    j.node[nm].n : 200), j.node[nm].s, path, line);
		}
		/* roughness 0 is the smoothest the model has */
		p[0] = fmax(rough, brdf_find("gltf")->params[0].lo);
		p[1] = w;
		p[2] = ior;
		rc = metallic == 1.0 ? make(m, "gltf-metal", col, p, 1, path, line,
		    e) : make(m, "gltf", col, p, 3, path, line, e);
	}
done:
	free(j.node);
	free(text);
	return rc;
}

/* ---- Mitsuba 3 (XML) ---------------------------------------------------- */

typedef struct xattr {
	const char *name, *value;
	size_t nlen, vlen;
} xattr;

#define XML_MAX_ATTR 16

typedef struct xelem {
	const char *tag;
	size_t taglen;
	xattr a[XML_MAX_ATTR];
	int na, empty, close;   /* <x/>, </x> */
	const char *at;
} xelem;

typedef struct xparse {
	const char *text, *p, *path;
	err_rec *e;
} xparse;

static int
xerr(xparse *x, const char *what)
{
	return err_set_at(x->e, ERR_INPUT, x->path, line_of(x->text, x->p),
	    "XML: %s", what);
}

/* The next element tag (skipping text, comments, declarations): 1, 0 at
 * the end, or a status. */
static int
xnext(xparse *x, xelem *el)
{
	for (;;) {
		while (*x->p && *x->p != '<')
			x->p++;
		if (*x->p == '\0')
			return 0;
		if (strncmp(x->p, "<!--", 4) == 0) {
			const char *end = strstr(x->p + 4, "-->");

			if (end == NULL)
				return xerr(x, "unterminated comment");
			x->p = end + 3;
			continue;
		}
		if (x->p[1] == '?' || x->p[1] == '!') {
			const char *end = strchr(x->p, '>');

			if (end == NULL)
				return xerr(x, "unterminated declaration");
			x->p = end + 1;
			continue;
		}
		break;
	}
	memset(el, 0, sizeof *el);
	el->at = x->p++;
	if (*x->p == '/') {
		el->close = 1;
		x->p++;
	}
	el->tag = x->p;
	while (isalnum((unsigned char)*x->p) || *x->p == '_' || *x->p == '-' ||
	    *x->p == ':')
		x->p++;
	el->taglen = (size_t)(x->p - el->tag);
	if (el->taglen == 0)
		return xerr(x, "a tag name expected");
	for (;;) {
		xattr *a;
		char q;

		while (isspace((unsigned char)*x->p))
			x->p++;
		if (*x->p == '>') {
			x->p++;
			return 1;
		}
		if (x->p[0] == '/' && x->p[1] == '>') {
			el->empty = 1;
			x->p += 2;
			return 1;
		}
		if (el->close || el->na == XML_MAX_ATTR)
			return xerr(x, "'>' expected");
		a = &el->a[el->na++];
		a->name = x->p;
		while (isalnum((unsigned char)*x->p) || *x->p == '_' ||
		    *x->p == '-' || *x->p == ':')
			x->p++;
		a->nlen = (size_t)(x->p - a->name);
		if (a->nlen == 0 || *x->p++ != '=' || (*x->p != '"' && *x->p != '\''))
			return xerr(x, "an attribute name=\"value\" expected");
		q = *x->p++;
		a->value = x->p;
		while (*x->p && *x->p != q && *x->p != '<')
			x->p++;
		if (*x->p != q)
			return xerr(x, "unterminated attribute value");
		a->vlen = (size_t)(x->p - a->value);
		x->p++;
	}
}

static int
xis(const char *s, size_t n, const char *word)
{
	return n == strlen(word) && memcmp(s, word, n) == 0;
}

static const xattr *
xattr_of(const xelem *el, const char *name)
{
	int i;

	for (i = 0; i < el->na; i++)
		if (xis(el->a[i].name, el->a[i].nlen, name))
			return &el->a[i];
	return NULL;
}

/* Numbers of an rgb or float value: 1 (grey) or 3, comma or blank
 * separated. */
static int
xnumbers(xparse *x, const xattr *v, double c[3])
{
	const char *s = v->value, *end = v->value + v->vlen;
	int n = 0;

	while (s < end) {
		const char *t;
		int rc;

		while (s < end && (*s == ',' || isspace((unsigned char)*s)))
			s++;
		if (s == end)
			break;
		for (t = s; t < end && *t != ',' && !isspace((unsigned char)*t); t++)
			;
		if (n == 3)
			return xerr(x, "more than 3 numbers in a value");
		if ((rc = real_of(s, (size_t)(t - s), "value", &c[n++], x->e)) !=
		    ERR_OK)
			return err_set_at(x->e, rc, x->path, line_of(x->text, x->p),
			    "%s", x->e->msg);
		s = t;
	}
	if (n == 1)
		c[1] = c[2] = c[0];
	else if (n != 3)
		return xerr(x, "a value of 1 or 3 numbers expected");
	return ERR_OK;
}

static int
read_mitsuba(mread_mat *m, const char *path, const char *name, err_rec *e)
{
	xparse x;
	xelem el;
	char *text, type[32] = "", dist[16] = "beckmann", mat[16] = "none";
	size_t len;
	int rc, found = 0, in = 0, k;
	long line = 0;
	double alpha = 0.1, int_ior = 1.49, ext_ior = 1.000277, ks = 1.0;
	double diffuse[3] = { .5, .5, .5 }, spec[3] = { 1, 1, 1 }, p[3];

	if ((rc = slurp(path, &text, &len, e)) != ERR_OK)
		return rc;
	x.text = x.p = text;
	x.path = path;
	x.e = e;
	while ((rc = xnext(&x, &el)) == 1) {
		const xattr *nm = xattr_of(&el, "name"), *v = xattr_of(&el, "value");

		if (xis(el.tag, el.taglen, "bsdf") && !el.close) {
			const xattr *t = xattr_of(&el, "type"), *id = xattr_of(&el, "id");

			if (in) {
				rc = xerr(&x, "a bsdf inside a bsdf is not read");
				break;
			}
			if (name != NULL && !(id != NULL && xis(id->value, id->vlen,
			    name)))
				continue;
			if (found++) {
				rc = xerr(&x, "a second bsdf: name the one to read");
				break;
			}
			if (t == NULL || t->vlen >= sizeof type) {
				rc = xerr(&x, "a bsdf without a known type");
				break;
			}
			snprintf(type, sizeof type, "%.*s", (int)t->vlen, t->value);
			line = line_of(text, el.at);
			snprintf(m->title, sizeof m->title, "Mitsuba %s '%.*s' (%s:%ld)",
			    type, id ? (int)(id->vlen < 200 ? id->vlen : 200) : 0,
			    id ? id->value : "", path, line);
			in = !el.empty;
			continue;
		}
		if (xis(el.tag, el.taglen, "bsdf") && el.close) {
			in = 0;
			continue;
		}
		if (!in || el.close)
			continue;
		if (nm == NULL || v == NULL) {
			rc = xerr(&x, "a property without name and value (textures "
			    "are not read)");
			break;
		}
		if (xis(nm->value, nm->vlen, "distribution") ||
		    xis(nm->value, nm->vlen, "material")) {
			char *dst = xis(nm->value, nm->vlen, "material") ? mat : dist;

			snprintf(dst, 16, "%.*s", (int)(v->vlen < 15 ? v->vlen : 15),
			    v->value);
		} else if (xis(nm->value, nm->vlen, "alpha") ||
		    xis(nm->value, nm->vlen, "int_ior") ||
		    xis(nm->value, nm->vlen, "ext_ior") ||
		    xis(nm->value, nm->vlen, "diffuse_reflectance") ||
		    xis(nm->value, nm->vlen, "specular_reflectance")) {
			double c[3];

			if ((rc = xnumbers(&x, v, c)) != ERR_OK)
				break;
			if (xis(nm->value, nm->vlen, "alpha"))
				alpha = c[0];
			else if (xis(nm->value, nm->vlen, "int_ior"))
				int_ior = c[0];
			else if (xis(nm->value, nm->vlen, "ext_ior"))
				ext_ior = c[0];
			else if (xis(nm->value, nm->vlen, "diffuse_reflectance"))
				memcpy(diffuse, c, sizeof c);
			else
				memcpy(spec, c, sizeof c);
		} else if (xis(nm->value, nm->vlen, "nonlinear") ||
		    xis(nm->value, nm->vlen, "sample_visible")) {
			if (xis(nm->value, nm->vlen, "nonlinear") &&
			    !xis(v->value, v->vlen, "false")) {
				rc = xerr(&x, "nonlinear true is not read");
				break;
			}
		} else {
			rc = err_set_at(e, ERR_INPUT, path, line_of(text, el.at),
			    "Mitsuba: property '%.*s' is not read", (int)nm->vlen,
			    nm->value);
			break;
		}
	}
	free(text);
	if (rc < 0)
		return rc;
	if (!found)
		return err_set_at(e, ERR_INPUT, path, 0, name ? "Mitsuba: no bsdf "
		    "'%s'" : "Mitsuba: no bsdf%s", name ? name : "");
	k = strcmp(type, "roughplastic") == 0 ? 0 : strcmp(type, "plastic") == 0 ?
	    1 : strcmp(type, "roughconductor") == 0 ? 2 :
	    strcmp(type, "conductor") == 0 ? 3 : -1;
	if (k < 0)
		return err_set_at(e, ERR_INPUT, path, line, "Mitsuba: bsdf type '%s' "
		    "is not read (roughplastic, plastic, roughconductor, "
		    "conductor)", type);
	if (k == 1 || k == 3)
		alpha = brdf_find("mitsuba-ggx")->params[0].lo;
	if (strcmp(dist, "ggx") != 0 && strcmp(dist, "beckmann") != 0)
		return err_set_at(e, ERR_INPUT, path, line, "Mitsuba: distribution "
		    "'%s' (ggx or beckmann)", dist);
	if (k >= 2) {
		if (strcmp(mat, "none") != 0)
			return err_set_at(e, ERR_INPUT, path, line, "Mitsuba: conductor "
			    "material '%s' is not read (none: the reflectance is "
			    "specular_reflectance)", mat);
		if (strcmp(dist, "ggx") != 0 && k == 2)
			return err_set_at(e, ERR_INPUT, path, line, "Mitsuba: a "
			    "roughconductor is read with ggx only");
		p[0] = alpha;
		return make(m, "metal-ggx", spec, p, 1, path, line, e);
	}
	if (!(fabs(spec[0] - spec[1]) < 1e-12 && fabs(spec[1] - spec[2]) < 1e-12))
		return err_set_at(e, ERR_INPUT, path, line, "Mitsuba: a coloured "
		    "specular_reflectance is not read");
	ks = spec[0];
	if (!(int_ior > 0 && ext_ior > 0))
		return err_set_at(e, ERR_INPUT, path, line, "Mitsuba: indices must "
		    "be positive");
	p[0] = alpha;
	p[1] = ks;
	p[2] = int_ior / ext_ior;
	return make(m, strcmp(dist, "ggx") == 0 ? "mitsuba-ggx" :
	    "mitsuba-beckmann", diffuse, p, 3, path, line, e);
}

/* ---- pbrt-v4 ------------------------------------------------------------ */

typedef struct ptok {
	const char *s;          /* without quotes for strings */
	size_t n;
	int quoted;
	const char *at;
} ptok;

/* The next token: 1, 0 at the end, or a status. */
static int
pnext(const char *text, const char **p, const char *path, ptok *t,
	err_rec *e)
{
	const char *q = *p;

	for (;;) {
		while (isspace((unsigned char)*q))
			q++;
		if (*q != '#')
			break;
		while (*q && *q != '\n')
			q++;
	}
	if (*q == '\0')
		return 0;
	t->at = q;
	t->quoted = *q == '"';
	if (t->quoted) {
		const char *end = strchr(q + 1, '"');

		if (end == NULL || memchr(q + 1, '\n', (size_t)(end - q - 1)))
			return err_set_at(e, ERR_INPUT, path, line_of(text, q),
			    "pbrt: unterminated string");
		t->s = q + 1;
		t->n = (size_t)(end - q - 1);
		*p = end + 1;
		return 1;
	}
	if (*q == '[' || *q == ']') {
		t->s = q;
		t->n = 1;
		*p = q + 1;
		return 1;
	}
	t->s = q;
	while (*q && !isspace((unsigned char)*q) && *q != '"' && *q != '[' &&
	    *q != ']' && *q != '#')
		q++;
	t->n = (size_t)(q - t->s);
	*p = q;
	return 1;
}

static int
read_pbrt(mread_mat *m, const char *path, const char *name, err_rec *e)
{
	char *text, type[32] = "";
	const char *p;
	size_t len;
	ptok t;
	int rc, found = 0, in = 0;
	long line = 0;
	double refl[3] = { .5, .5, .5 }, rough = 0.0, eta = 1.5, par[3];
	int remap = 1, have_type = 0;

	if ((rc = slurp(path, &text, &len, e)) != ERR_OK)
		return rc;
	p = text;
	while ((rc = pnext(text, &p, path, &t, e)) == 1) {
		if (!t.quoted && t.n > 0 && isupper((unsigned char)t.s[0])) {
			/* a directive */
			in = 0;
			if (xis(t.s, t.n, "MakeNamedMaterial")) {
				ptok id;

				if ((rc = pnext(text, &p, path, &id, e)) != 1 || !id.quoted) {
					rc = err_set_at(e, ERR_INPUT, path, line_of(text, t.at),
					    "pbrt: MakeNamedMaterial needs a quoted name");
					break;
				}
				if (name != NULL && !xis(id.s, id.n, name))
					continue;
				if (found++) {
					rc = err_set_at(e, ERR_INPUT, path, line_of(text, t.at),
					    "pbrt: a second material: name the one to read");
					break;
				}
				line = line_of(text, t.at);
				snprintf(m->title, sizeof m->title, "pbrt material "
				    "'%.*s' (%s:%ld)", (int)(id.n < 200 ? id.n : 200), id.s,
				    path, line);
				in = 1;
			}
			continue;
		}
		if (!in)
			continue;
		if (!t.quoted) {
			rc = err_set_at(e, ERR_INPUT, path, line_of(text, t.at),
			    "pbrt: a quoted \"type name\" expected, not '%.*s'",
			    (int)(t.n < 40 ? t.n : 40), t.s);
			break;
		}
		{
			char decl[80], ptype[16], pname[40];
			ptok v[4];
			int nv = 0, bracket = 0;

			snprintf(decl, sizeof decl, "%.*s", (int)(t.n < 79 ? t.n : 79),
			    t.s);
			if (sscanf(decl, "%15s %39s", ptype, pname) != 2) {
				rc = err_set_at(e, ERR_INPUT, path, line_of(text, t.at),
				    "pbrt: '%s' is not \"type name\"", decl);
				break;
			}
			if ((rc = pnext(text, &p, path, &v[0], e)) != 1) {
				rc = rc < 0 ? rc : err_set_at(e, ERR_INPUT, path,
				    line_of(text, t.at), "pbrt: '%s' has no value", decl);
				break;
			}
			if (!v[0].quoted && xis(v[0].s, v[0].n, "[")) {
				bracket = 1;
				for (;;) {
					ptok w;

					if ((rc = pnext(text, &p, path, &w, e)) != 1) {
						rc = rc < 0 ? rc : err_set_at(e, ERR_INPUT, path,
						    line_of(text, v[0].at), "pbrt: unclosed '['");
						break;
					}
					if (!w.quoted && xis(w.s, w.n, "]"))
						break;
					if (nv == 3) {
						rc = err_set_at(e, ERR_INPUT, path,
						    line_of(text, w.at), "pbrt: '%s': more "
						    "values than it takes", decl);
						break;
					}
					v[nv++] = w;
				}
				if (rc < 0)
					break;
				rc = 0;
			} else {
				nv = 1;
			}
			(void)bracket;
			if (strcmp(pname, "type") == 0 && strcmp(ptype, "string") == 0 &&
			    nv == 1 && v[0].quoted) {
				snprintf(type, sizeof type, "%.*s", (int)(v[0].n < 31 ?
				    v[0].n : 31), v[0].s);
				have_type = 1;
			} else if (strcmp(pname, "remaproughness") == 0 &&
			    strcmp(ptype, "bool") == 0 && nv == 1) {
				remap = xis(v[0].s, v[0].n, "true");
				if (!remap && !xis(v[0].s, v[0].n, "false")) {
					rc = err_set_at(e, ERR_INPUT, path, line_of(text,
					    v[0].at), "pbrt: a bool is true or false");
					break;
				}
			} else if ((strcmp(pname, "reflectance") == 0 &&
			    strcmp(ptype, "rgb") == 0 && nv == 3) ||
			    ((strcmp(pname, "roughness") == 0 ||
			    strcmp(pname, "eta") == 0 ||
			    strcmp(pname, "thickness") == 0) &&
			    strcmp(ptype, "float") == 0 && nv == 1)) {
				double c[3];
				int i;

				for (i = 0; i < nv; i++)
					if ((rc = real_of(v[i].s, v[i].n, pname, &c[i], e)) !=
					    ERR_OK)
						break;
				if (rc != ERR_OK) {
					rc = err_set_at(e, rc, path, line_of(text, t.at), "%s",
					    e->msg);
					break;
				}
				if (nv == 3)
					memcpy(refl, c, sizeof c);
				else if (strcmp(pname, "roughness") == 0)
					rough = c[0];
				else if (strcmp(pname, "eta") == 0)
					eta = c[0];
			} else {
				rc = err_set_at(e, ERR_INPUT, path, line_of(text, t.at),
				    "pbrt: parameter '%s' is not read", decl);
				break;
			}
		}
	}
	free(text);
	if (rc < 0)
		return rc;
	if (!found)
		return err_set_at(e, ERR_INPUT, path, 0, name ? "pbrt: no "
		    "MakeNamedMaterial '%s'" : "pbrt: no MakeNamedMaterial%s",
		    name ? name : "");
	if (!have_type || strcmp(type, "coateddiffuse") != 0)
		return err_set_at(e, ERR_INPUT, path, line, "pbrt: material type "
		    "'%s' is not read (coateddiffuse)", type);
	/* pbrt-v4 remaps roughness r to alpha sqrt(r) unless told not to */
	par[0] = fmax(remap ? sqrt(fmax(rough, 0.0)) : rough,
	    brdf_find("pbrt-coated")->params[0].lo);
	par[1] = eta;
	return make(m, "pbrt-coated", refl, par, 2, path, line, e);
}

int
mread_format(mread_mat *m, const char *path, const char *name, err_rec *e)
{
	size_t n = strlen(path);

	if (n > 5 && strcmp(path + n - 5, ".gltf") == 0)
		return read_gltf(m, path, name, e);
	if (n > 4 && strcmp(path + n - 4, ".xml") == 0)
		return read_mitsuba(m, path, name, e);
	if (n > 5 && strcmp(path + n - 5, ".pbrt") == 0)
		return read_pbrt(m, path, name, e);
	return 1;
}
