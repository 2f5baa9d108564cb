/*
 * scene.c -- reader for Radiance scene descriptions.
 *
 * The input is read whole into memory and cut into whitespace-separated
 * words (scene_lex.c; quotes may enclose parts of a word, as Radiance
 * reads them); "#" comments and "!command" lines (scene_cmd.c) are
 * recognised only where a primitive may start, as Radiance does.  Argument
 * lists are grown as their words arrive, so a hostile count costs nothing
 * before the words exist.  The types and their checks are in scene_kinds.c.
 */
#include "scene_int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
	for (i = 0; i < s->nwords; i++)
		free(s->words[i]);
	free(s->words);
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

const char *
scene_add_file(scene *s, const char *name)
{
	char *copy;

	if (scene_grow((void **)&s->files, &s->capfiles, s->nfiles + 1,
		sizeof *s->files) != 0)
		return NULL;
	copy = strdup(name);
	if (copy == NULL)
		return NULL;
	s->files[s->nfiles++] = copy;
	return copy;
}

/* The modifier named by modw for a primitive of kind k called q (quoted):
 * void, or a modifier defined before, that a material may only be
 * modified by textures and that a surface's chain ends in a material. */
static int
resolve_modifier(scene_reader *r, const scene_word *modw, scene_kind k,
	const char *q, int *out)
{
	const char *kn = scene_kind_name(k);

	*out = -1;
	if (!scene_word_is(modw, "void")) {
		char mq[QUOTE_MAX + 4], *mname = scene_word_dup(modw);

		if (mname == NULL)
			return scene_nomem(r);
		*out = scene_find_material(r->s, mname);
		free(mname);
		scene_quote(mq, sizeof mq, modw->p, modw->len);
		if (*out < 0)
			return err_set_at(r->e, ERR_INPUT, r->file, modw->line,
				"undefined modifier '%s'", mq);
		if (scene_kind_is_material(k) && !scene_kind_is_texture(k) &&
		    (!scene_kind_is_texture(r->s->mat[*out].kind) ||
		    scene_chain_material(r->s, *out) >= 0)) {
			int bad = scene_chain_material(r->s, *out);

			return err_set_at(r->e, ERR_INPUT, r->file, modw->line,
				"%s '%s' is modified by %s '%s': only textures "
				"may modify a material", kn, q,
				scene_kind_name(r->s->mat[bad].kind),
				r->s->mat[bad].name);
		}
	}
	if (!scene_kind_is_material(k) && scene_chain_material(r->s, *out) < 0)
		return err_set_at(r->e, ERR_INPUT, r->file, modw->line,
			*out < 0 ? "%s '%s' has no material (void)" :
			"%s '%s' has no material: its modifiers end in void", kn, q);
	return ERR_OK;
}

/* Append p to the scene's modifiers or surfaces (the scene owns it). */
static int
add_prim(scene_reader *r, const scene_prim *p)
{
	if (scene_kind_is_material(p->kind)) {
		if (scene_grow((void **)&r->s->mat, &r->s->capmat, r->s->nmat + 1,
			sizeof *r->s->mat) != 0)
			return scene_nomem(r);
		r->s->mat[r->s->nmat++] = *p;
	} else {
		if (scene_grow((void **)&r->s->surf, &r->s->capsurf, r->s->nsurf + 1,
			sizeof *r->s->surf) != 0)
			return scene_nomem(r);
		r->s->surf[r->s->nsurf++] = *p;
	}
	return ERR_OK;
}

/*
 * "modifier alias identifier reference": a modifier with the type and
 * arguments of the modifier reference defined before it, modified by
 * modifier, or by the reference's own modifier when that is "inherit".
 * Surfaces cannot be aliased.
 */
static int
read_alias(scene_reader *r, const scene_word *modw)
{
	char q[QUOTE_MAX + 4], rq[QUOTE_MAX + 4], *rname;
	const scene_prim *ref;
	scene_prim p;
	scene_word idw, refw;
	int rc, i, k;

	memset(&p, 0, sizeof p);
	if ((rc = scene_need_word(r, &idw, "identifier", "alias")) != ERR_OK)
		return rc;
	scene_quote(q, sizeof q, idw.p, idw.len);
	if ((rc = scene_need_word(r, &refw, "reference", q)) != ERR_OK)
		return rc;
	scene_quote(rq, sizeof rq, refw.p, refw.len);
	if ((rname = scene_word_dup(&refw)) == NULL)
		return scene_nomem(r);
	k = scene_find_material(r->s, rname);
	free(rname);
	if (k < 0)
		return err_set_at(r->e, ERR_INPUT, r->file, refw.line,
			"alias '%s': no modifier '%s' defined before it (surfaces "
			"cannot be aliased)", q, rq);
	ref = &r->s->mat[k];
	p.kind = ref->kind;
	p.loc.file = r->file;
	p.loc.line = idw.line;
	if (scene_word_is(modw, "inherit"))
		p.modifier = ref->modifier;
	else if ((rc = resolve_modifier(r, modw, ref->kind, q, &p.modifier)) !=
	    ERR_OK)
		return rc;
	if ((p.name = scene_word_dup(&idw)) == NULL)
		return scene_nomem(r);
	/* ref may move when the list grows: copy before adding */
	if (ref->nstr > 0 &&
	    (p.str = calloc((size_t)ref->nstr, sizeof *p.str)) == NULL)
		goto nomem;
	for (i = 0; i < ref->nstr; i++, p.nstr++)
		if ((p.str[i] = strdup(ref->str[i])) == NULL)
			goto nomem;
	if (ref->nreal > 0 &&
	    (p.real = malloc((size_t)ref->nreal * sizeof *p.real)) == NULL)
		goto nomem;
	if (ref->nreal > 0)
		memcpy(p.real, ref->real, (size_t)ref->nreal * sizeof *p.real);
	p.nreal = ref->nreal;
	if ((rc = add_prim(r, &p)) == ERR_OK)
		return ERR_OK;
	prim_free(&p);
	return rc;
nomem:
	prim_free(&p);
	return scene_nomem(r);
}

static int
read_prim(scene_reader *r, const scene_word *modw)
{
	char q[QUOTE_MAX + 4], *name = NULL;
	const scene_kind_info *ki;
	scene_prim p;
	scene_word typew, idw, w;
	long ns, ni, nr, i;
	int rc, cap;

	memset(&p, 0, sizeof p);
	scene_quote(q, sizeof q, modw->p, modw->len);
	rc = scene_next_word(r, &typew);
	if (rc == ERR_OK && typew.len == 0)
		return err_set_at(r->e, ERR_INPUT, r->file, r->last,
			"unexpected end of input after '%s'", q);
	if (rc != ERR_OK)
		return rc;
	if (scene_word_is(&typew, "alias"))
		return read_alias(r, modw);
	ki = scene_kind_find(&typew);
	if (ki == NULL) {
		scene_quote(q, sizeof q, typew.p, typew.len);
		if (scene_kind_unsupported(&typew))
			return err_set_at(r->e, ERR_INPUT, r->file, typew.line,
				"type '%s' is not supported", q);
		return err_set_at(r->e, ERR_INPUT, r->file, typew.line,
			"unknown type '%s'", q);
	}
	rc = scene_next_word(r, &idw);
	if (rc == ERR_OK && idw.len == 0)
		return err_set_at(r->e, ERR_INPUT, r->file, r->last,
			"unexpected end of input: %s without a name", ki->name);
	if (rc != ERR_OK)
		return rc;
	p.kind = ki->kind;
	p.loc.file = r->file;
	p.loc.line = idw.line;
	p.name = name = scene_word_dup(&idw);
	if (name == NULL)
		return scene_nomem(r);
	scene_quote(q, sizeof q, name, idw.len);

	if ((rc = resolve_modifier(r, modw, ki->kind, q, &p.modifier)) !=
	    ERR_OK)
		goto fail;

	/* strings */
	if ((rc = scene_read_count(r, "string count", q, &ns)) != ERR_OK)
		goto fail;
	cap = 0;
	for (i = 0; i < ns; i++) {
		if ((rc = scene_need_word(r, &w, "string argument", q)) != ERR_OK)
			goto fail;
		if (scene_grow((void **)&p.str, &cap, p.nstr + 1, sizeof *p.str) != 0 ||
		    (p.str[p.nstr] = scene_word_dup(&w)) == NULL) {
			rc = scene_nomem(r);
			goto fail;
		}
		p.nstr++;
	}
	/* integers: no type read here takes any */
	if ((rc = scene_read_count(r, "integer count", q, &ni)) != ERR_OK)
		goto fail;
	if (ni != 0) {
		rc = err_set_at(r->e, ERR_INPUT, r->file, r->line,
			"%s '%s' takes no integer arguments (got %ld)", ki->name,
			q, ni);
		goto fail;
	}
	/* reals */
	if ((rc = scene_read_count(r, "real count", q, &nr)) != ERR_OK)
		goto fail;
	cap = 0;
	for (i = 0; i < nr; i++) {
		double v;

		if ((rc = scene_read_real(r, q, i, &v)) != ERR_OK)
			goto fail;
		if (scene_grow((void **)&p.real, &cap, p.nreal + 1, sizeof *p.real)
		    != 0) {
			rc = scene_nomem(r);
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
	if ((rc = scene_check_prim(r, &p, p.loc.line)) != ERR_OK)
		goto fail;
	if ((rc = add_prim(r, &p)) != ERR_OK)
		goto fail;
	return ERR_OK;
fail:
	prim_free(&p);
	return rc;
}

int
scene_read_input(scene_reader *r)
{
	int rc;

	for (;;) {
		scene_word w;

		if (!scene_skip_space(r, &rc))
			return rc;
		if (*r->p == '#') {
			while (r->p < r->end && *r->p != '\n')
				r->p++;
			continue;
		}
		if (*r->p == '!') {
			if ((rc = scene_read_command(r)) != ERR_OK)
				return rc;
			continue;
		}
		if ((rc = scene_next_word(r, &w)) != ERR_OK)
			return rc;
		if ((rc = read_prim(r, &w)) != ERR_OK)
			return rc;
	}
}

int
scene_read_text(scene *s, const char *text, size_t len, const char *name,
	const scene_opts *o, err_rec *e)
{
	scene_reader r;

	r.s = s;
	r.o = o;
	r.p = text;
	r.end = text + len;
	r.line = 1;
	r.last = 1;
	r.e = e;
	r.file = scene_add_file(s, name ? name : "-");
	if (r.file == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	return scene_read_input(&r);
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
	rc = scene_read_text(s, buf, len, is_stdin ? "standard input" : path, o,
		e);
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
