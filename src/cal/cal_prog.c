/* cal_prog.c -- programs: symbols, loading, externals, handles, warnings. */
#include "cal_int.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void
cal_limits_default(cal_limits *lim)
{
	lim->max_depth = 1000;
	lim->max_call_depth = 1024;
	lim->max_eval_frames = 10000;
	lim->max_eval_work = 10000000;
	lim->max_name = 255;
	lim->max_file_bytes = 32L << 20;
	lim->max_nodes = 1000000;
}

size_t
cal_stack_bytes(const cal_limits *lim)
{
	cal_limits d;

	if (lim == NULL) {
		cal_limits_default(&d);
		lim = &d;
	}
	return (size_t)lim->max_eval_frames * CAL_FRAME_BYTES + CAL_STACK_SLACK;
}

static int
grow(void *pp, int *cap, int need, size_t elem)
{
	void **p = pp;
	int ncap;
	void *np;

	if (need <= *cap)
		return 0;
	ncap = *cap ? *cap : 16;
	while (ncap < need) {
		if (ncap > INT_MAX / 2)
			return -1;
		ncap *= 2;
	}
	np = realloc(*p, (size_t)ncap * elem);
	if (np == NULL)
		return -1;
	*p = np;
	*cap = ncap;
	return 0;
}

static unsigned long
hash_name(const char *s, size_t len)
{
	unsigned long h = 2166136261UL;
	size_t i;

	for (i = 0; i < len; i++)
		h = (h ^ (unsigned char)s[i]) * 16777619UL;
	return h;
}

int
cal_sym_find(const cal_prog *prog, const char *name, size_t len)
{
	unsigned long i;

	if (prog->hashcap == 0)
		return -1;
	i = hash_name(name, len) & (unsigned long)(prog->hashcap - 1);
	for (;; i = (i + 1) & (unsigned long)(prog->hashcap - 1)) {
		int s = prog->hash[i];

		if (s < 0)
			return -1;
		if (strncmp(prog->syms[s].name, name, len) == 0 &&
		    prog->syms[s].name[len] == '\0')
			return s;
	}
}

static int
rehash(cal_prog *prog, int cap)
{
	int *h = malloc((size_t)cap * sizeof *h);
	int i;

	if (h == NULL)
		return -1;
	for (i = 0; i < cap; i++)
		h[i] = -1;
	for (i = 0; i < prog->nsyms; i++) {
		const char *nm = prog->syms[i].name;
		unsigned long j = hash_name(nm, strlen(nm)) & (unsigned long)(cap - 1);

		while (h[j] >= 0)
			j = (j + 1) & (unsigned long)(cap - 1);
		h[j] = i;
	}
	free(prog->hash);
	prog->hash = h;
	prog->hashcap = cap;
	return 0;
}

int
cal_sym_intern(cal_prog *prog, const char *name, size_t len, err_rec *err)
{
	int s = cal_sym_find(prog, name, len);
	char *copy;

	if (s >= 0)
		return s;
	if (grow(&prog->syms, &prog->capsyms, prog->nsyms + 1, sizeof *prog->syms) < 0)
		return err_set(err, ERR_NOMEM, "out of memory for names");
	/* keep the table at most half full */
	if (2 * (prog->nsyms + 1) > prog->hashcap) {
		if (prog->hashcap > INT_MAX / 4 ||
		    rehash(prog, prog->hashcap ? 2 * prog->hashcap : 64) < 0)
			return err_set(err, ERR_NOMEM, "out of memory for names");
	}
	copy = malloc(len + 1);
	if (copy == NULL)
		return err_set(err, ERR_NOMEM, "out of memory for names");
	memcpy(copy, name, len);
	copy[len] = '\0';
	s = prog->nsyms++;
	prog->syms[s].name = copy;
	prog->syms[s].def = -1;
	prog->syms[s].ext = -1;
	{
		unsigned long j = hash_name(copy, len) & (unsigned long)(prog->hashcap - 1);

		while (prog->hash[j] >= 0)
			j = (j + 1) & (unsigned long)(prog->hashcap - 1);
		prog->hash[j] = s;
	}
	return s;
}

int
cal_add_file(cal_prog *prog, const char *name, err_rec *err)
{
	char *copy;

	if (grow(&prog->files, &prog->capfiles, prog->nfiles + 1, sizeof *prog->files) < 0 ||
	    (copy = strdup(name)) == NULL)
		return err_set(err, ERR_NOMEM, "out of memory");
	prog->files[prog->nfiles] = copy;
	return prog->nfiles++;
}

const char *
cal_file_name(const cal_prog *prog, int file)
{
	return file >= 0 && file < prog->nfiles ? prog->files[file] : "";
}

int
cal_add_warning(cal_prog *prog, int file, int line, const char *fmt, ...)
{
	va_list ap;
	err_rec *w;

	if (prog->nwarn == prog->capwarn) {
		size_t ncap = prog->capwarn ? 2 * prog->capwarn : 8;
		err_rec *nw;

		/* a flood of warnings is not worth running out of memory for */
		if (prog->nwarn >= 10000)
			return 0;
		nw = realloc(prog->warn, ncap * sizeof *nw);
		if (nw == NULL)
			return ERR_NOMEM;
		prog->warn = nw;
		prog->capwarn = ncap;
	}
	w = &prog->warn[prog->nwarn++];
	err_clear(w);
	w->line = line;
	snprintf(w->file, sizeof w->file, "%s", cal_file_name(prog, file));
	va_start(ap, fmt);
	vsnprintf(w->msg, sizeof w->msg, fmt, ap);
	va_end(ap);
	return 0;
}

void
cal_node_free(cal_prog *prog, cal_node *n)
{
	int i;

	if (n == NULL)
		return;
	for (i = 0; i < n->nkid; i++)
		cal_node_free(prog, n->kid[i]);
	if (prog != NULL)
		prog->nnodes--;
	free(n);
}

cal_prog *
cal_prog_new(const cal_limits *lim, err_rec *err)
{
	cal_prog *prog = calloc(1, sizeof *prog);
	int rc;

	if (prog == NULL) {
		err_set(err, ERR_NOMEM, "out of memory");
		return NULL;
	}
	if (lim != NULL)
		prog->lim = *lim;
	else
		cal_limits_default(&prog->lim);
	/* built-in names get symbols so expressions can refer to them */
	for (rc = 0; cal_builtins[rc].name != NULL; rc++)
		if (cal_sym_intern(prog, cal_builtins[rc].name,
		    strlen(cal_builtins[rc].name), err) < 0) {
			cal_prog_free(prog);
			return NULL;
		}
	rc = cal_prog_load_string(prog, "(cal library)", cal_library_text, err);
	if (rc < 0) {
		cal_prog_free(prog);
		return NULL;
	}
	return prog;
}

void
cal_prog_free(cal_prog *prog)
{
	int i;

	if (prog == NULL)
		return;
	for (i = 0; i < prog->ndefs; i++)
		cal_node_free(prog, prog->defs[i].body);
	for (i = 0; i < prog->nsyms; i++)
		free(prog->syms[i].name);
	for (i = 0; i < prog->nfiles; i++)
		free(prog->files[i]);
	for (i = 0; i < prog->npath; i++)
		free(prog->path[i]);
	free(prog->syms);
	free(prog->hash);
	free(prog->defs);
	free(prog->ext_sym);
	free(prog->files);
	free(prog->path);
	free(prog->warn);
	free(prog);
}

int
cal_prog_set_path(cal_prog *prog, const char *dirs, err_rec *err)
{
	char **np;
	int n = 1, i;
	const char *p, *q;

	for (p = dirs; *p; p++)
		n += *p == ':';
	np = calloc((size_t)n, sizeof *np);
	if (np == NULL)
		return err_set(err, ERR_NOMEM, "out of memory");
	for (i = 0, p = dirs; i < n; i++, p = q + 1) {
		size_t len;

		q = strchr(p, ':');
		if (q == NULL)
			q = p + strlen(p);
		len = (size_t)(q - p);
		np[i] = malloc(len == 0 ? 2 : len + 1);
		if (np[i] == NULL) {
			while (i-- > 0)
				free(np[i]);
			free(np);
			return err_set(err, ERR_NOMEM, "out of memory");
		}
		if (len == 0)
			strcpy(np[i], ".");
		else {
			memcpy(np[i], p, len);
			np[i][len] = '\0';
		}
	}
	for (i = 0; i < prog->npath; i++)
		free(prog->path[i]);
	free(prog->path);
	prog->path = np;
	prog->npath = n;
	return ERR_OK;
}

/* Whether two parsed trees say the same. */
static int
same_tree(const cal_node *a, const cal_node *b)
{
	int i;

	if (a->op != b->op || a->fn != b->fn || a->nkid != b->nkid ||
	    a->index != b->index || a->aux != b->aux ||
	    (a->op == CAL_OP_CONST && !(a->value == b->value)))
		return 0;
	for (i = 0; i < a->nkid; i++)
		if (!same_tree(a->kid[i], b->kid[i]))
			return 0;
	return 1;
}

/*
 * A definition that replaces a different one from an input other than
 * the library is worth a warning, as in Radiance ("constant redefined",
 * "redefined"); replacing a library definition is what the library is for.
 */
static int
warn_redefinition(cal_prog *prog, const cal_def *old, int file,
	const cal_parsed_def *pd)
{
	if (old->file == CAL_LIBRARY_FILE || (old->is_func == pd->is_func &&
	    old->is_const == pd->is_const && old->nparams == pd->nparams &&
	    same_tree(old->body, pd->body)))
		return 0;
	return cal_add_warning(prog, file, pd->line, "%s'%s' redefined (was "
		"defined at %s:%d)", old->is_const ? "constant " : "",
		prog->syms[pd->sym].name, cal_file_name(prog, old->file), old->line);
}

static int
install(cal_prog *prog, int file, cal_parsed_def *pd, int npd, err_rec *err)
{
	int i;

	for (i = 0; i < npd; i++) {
		cal_sym *sym = &prog->syms[pd[i].sym];
		cal_def *d;

		if (sym->def < 0) {
			if (grow(&prog->defs, &prog->capdefs, prog->ndefs + 1,
			    sizeof *prog->defs) < 0)
				return err_set(err, ERR_NOMEM, "out of memory");
			sym->def = prog->ndefs++;
			d = &prog->defs[sym->def];
			memset(d, 0, sizeof *d);
		} else {
			d = &prog->defs[sym->def];
			if (warn_redefinition(prog, d, file, &pd[i]) < 0)
				return err_set(err, ERR_NOMEM, "out of memory");
			cal_node_free(prog, d->body);
		}
		d->sym = pd[i].sym;
		d->is_func = pd[i].is_func;
		d->is_const = pd[i].is_const;
		d->nparams = pd[i].nparams;
		d->file = file;
		d->line = pd[i].line;
		d->body = pd[i].body;
		pd[i].body = NULL;
		if (d->nparams > prog->max_params)
			prog->max_params = d->nparams;
	}
	return ERR_OK;
}

int
cal_prog_load_mem(cal_prog *prog, const char *name, const char *text,
	size_t len, err_rec *err)
{
	cal_parsed_def *pd = NULL;
	int npd = 0, file, rc, i;

	if (prog->linked)
		return err_set_at(err, ERR_INPUT, name, 0,
			"cannot load definitions into a linked program");
	if (len > (size_t)prog->lim.max_file_bytes)
		return err_set_at(err, ERR_LIMIT, name, 0,
			"input is larger than %ld bytes", prog->lim.max_file_bytes);
	file = cal_add_file(prog, name, err);
	if (file < 0)
		return file;
	rc = cal_parse_defs(prog, file, text, len, &pd, &npd, err);
	if (rc == ERR_OK)
		rc = install(prog, file, pd, npd, err);
	for (i = 0; i < npd; i++)
		cal_node_free(prog, pd[i].body);
	free(pd);
	return rc;
}

int
cal_prog_load_string(cal_prog *prog, const char *name, const char *text,
	err_rec *err)
{
	return cal_prog_load_mem(prog, name, text, strlen(text), err);
}

static int
search_as_is(const char *name)
{
	return name[0] == '/' || strncmp(name, "./", 2) == 0 ||
		strncmp(name, "../", 3) == 0;
}

static int
read_file(cal_prog *prog, const char *path, char **text, size_t *len, err_rec *err)
{
	FILE *fp = fopen(path, "rb");
	size_t cap = 4096, n = 0;
	char *buf;

	if (fp == NULL)
		return err_set_errno(err, "cannot open", path);
	buf = malloc(cap);
	if (buf == NULL) {
		fclose(fp);
		return err_set(err, ERR_NOMEM, "out of memory reading '%s'", path);
	}
	for (;;) {
		size_t got;

		if (n == cap) {
			char *nb;

			if (cap > (size_t)prog->lim.max_file_bytes) {
				free(buf);
				fclose(fp);
				return err_set_at(err, ERR_LIMIT, path, 0,
					"file is larger than %ld bytes",
					prog->lim.max_file_bytes);
			}
			nb = realloc(buf, 2 * cap);
			if (nb == NULL) {
				free(buf);
				fclose(fp);
				return err_set(err, ERR_NOMEM,
					"out of memory reading '%s'", path);
			}
			buf = nb;
			cap *= 2;
		}
		got = fread(buf + n, 1, cap - n, fp);
		n += got;
		if (got == 0)
			break;
	}
	if (ferror(fp)) {
		int rc = err_set_errno(err, "cannot read", path);

		free(buf);
		fclose(fp);
		return rc;
	}
	fclose(fp);
	*text = buf;
	*len = n;
	return ERR_OK;
}

int
cal_prog_load_file(cal_prog *prog, const char *name, err_rec *err)
{
	char *text = NULL, *path = NULL;
	size_t len = 0;
	int rc, i;

	if (prog->npath == 0 || search_as_is(name)) {
		rc = read_file(prog, name, &text, &len, err);
		if (rc == ERR_OK)
			rc = cal_prog_load_mem(prog, name, text, len, err);
		free(text);
		return rc;
	}
	for (i = 0; i < prog->npath; i++) {
		size_t need = strlen(prog->path[i]) + strlen(name) + 2;
		FILE *probe;

		path = malloc(need);
		if (path == NULL)
			return err_set(err, ERR_NOMEM, "out of memory");
		snprintf(path, need, "%s/%s", prog->path[i], name);
		probe = fopen(path, "rb");
		if (probe != NULL) {
			fclose(probe);
			break;
		}
		free(path);
		path = NULL;
	}
	if (path == NULL) {
		errno = ENOENT;
		return err_set_errno(err, "cannot find", name);
	}
	rc = read_file(prog, path, &text, &len, err);
	if (rc == ERR_OK)
		rc = cal_prog_load_mem(prog, path, text, len, err);
	free(text);
	free(path);
	return rc;
}

int
cal_prog_external(cal_prog *prog, const char *name, err_rec *err)
{
	size_t len = strlen(name);
	int s;

	if (prog->linked) {
		s = cal_sym_find(prog, name, len);
		if (s < 0 || prog->syms[s].ext < 0)
			return err_set(err, ERR_INPUT, "'%s' is not a declared external",
				name);
		return prog->syms[s].ext;
	}
	if (len == 0 || len > (size_t)prog->lim.max_name)
		return err_set(err, ERR_INPUT, "bad external name '%.40s'", name);
	s = cal_sym_intern(prog, name, len, err);
	if (s < 0)
		return s;
	if (prog->syms[s].ext >= 0)
		return prog->syms[s].ext;
	if (grow(&prog->ext_sym, &prog->capext, prog->next + 1, sizeof *prog->ext_sym) < 0)
		return err_set(err, ERR_NOMEM, "out of memory");
	prog->ext_sym[prog->next] = s;
	prog->syms[s].ext = prog->next;
	return prog->next++;
}

int
cal_prog_add_ray_vars(cal_prog *prog, err_rec *err)
{
	int i;

	for (i = 0; cal_ray_var_names[i] != NULL; i++) {
		int h = cal_prog_external(prog, cal_ray_var_names[i], err);

		if (h < 0)
			return h;
	}
	return ERR_OK;
}

void
cal_describe_bad(const cal_prog *prog, const cal_node *n, char *buf, size_t size)
{
	const char *name = prog->syms[n->index].name;
	int given = (int)n->value;

	switch (n->fn) {
	case CAL_BAD_UNDEF_VAR:
		snprintf(buf, size, "undefined variable '%s'", name);
		break;
	case CAL_BAD_UNDEF_FUNC:
		snprintf(buf, size, "undefined function '%s'", name);
		break;
	case CAL_BAD_NOT_FUNC:
		snprintf(buf, size, "'%s' is a variable, not a function", name);
		break;
	case CAL_BAD_EXT_CALLED:
		snprintf(buf, size, "'%s' is a ray parameter, not a function", name);
		break;
	case CAL_BAD_FUNC_AS_VAR:
		snprintf(buf, size, "function '%s' used without arguments", name);
		break;
	case CAL_BAD_NOT_FUNC_ARG:
		snprintf(buf, size, "argument %d of '%s' must be the name of a "
			"function", n->aux, name);
		break;
	default:
		snprintf(buf, size, "function '%s' takes %s%d argument%s, %d given",
			name, n->aux < 0 ? "at least " : "",
			n->aux < 0 ? -n->aux : n->aux,
			(n->aux == 1 || n->aux == -1) ? "" : "s", given);
		break;
	}
}

int
cal_report_bad(const cal_prog *prog, const cal_node *n, err_rec *err)
{
	char msg[400];

	cal_describe_bad(prog, n, msg, sizeof msg);
	return err_set_at(err, ERR_INPUT, cal_file_name(prog, n->file), n->line,
		"%s", msg);
}

static const cal_def *
find_def(const cal_prog *prog, const char *name)
{
	int s = cal_sym_find(prog, name, strlen(name));

	if (s < 0 || prog->syms[s].def < 0)
		return NULL;
	return &prog->defs[prog->syms[s].def];
}

int
cal_prog_function(cal_prog *prog, const char *name, int nargs, err_rec *err)
{
	const cal_def *d;

	if (!prog->linked)
		return err_set(err, ERR_INPUT, "program is not linked");
	d = find_def(prog, name);
	if (d == NULL)
		return err_set(err, ERR_INPUT, "undefined function '%s'", name);
	if (!d->is_func)
		return err_set_at(err, ERR_INPUT, cal_file_name(prog, d->file), d->line,
			"'%s' is a variable, not a function", name);
	if (nargs < d->nparams)
		return err_set_at(err, ERR_INPUT, cal_file_name(prog, d->file), d->line,
			"function '%s' takes %d arguments, %d given", name,
			d->nparams, nargs);
	if (d->bad != NULL)
		return cal_report_bad(prog, d->bad, err);
	if (d->fparams != 0)
		return err_set_at(err, ERR_INPUT, cal_file_name(prog, d->file), d->line,
			"function '%s' takes functions as arguments, not numbers", name);
	if (nargs > d->nparams &&
	    cal_add_warning(prog, d->file, d->line,
		    "function '%s' takes %d argument%s, called with %d; the extra "
		    "ones are ignored", name, d->nparams, d->nparams == 1 ? "" : "s",
		    nargs) < 0)
		return err_set(err, ERR_NOMEM, "out of memory");
	return (int)(d - prog->defs);
}

int
cal_prog_variable(const cal_prog *prog, const char *name, err_rec *err)
{
	const cal_def *d;

	if (!prog->linked)
		return err_set(err, ERR_INPUT, "program is not linked");
	d = find_def(prog, name);
	if (d == NULL)
		return err_set(err, ERR_INPUT, "undefined variable '%s'", name);
	if (d->is_func)
		return err_set_at(err, ERR_INPUT, cal_file_name(prog, d->file), d->line,
			"'%s' is a function, not a variable", name);
	if (d->bad != NULL)
		return cal_report_bad(prog, d->bad, err);
	return (int)(d - prog->defs);
}

int
cal_prog_lookup(const cal_prog *prog, const char *name, int *nparams)
{
	int s = cal_sym_find(prog, name, strlen(name));

	if (nparams != NULL)
		*nparams = 0;
	if (s >= 0 && prog->syms[s].def >= 0) {
		const cal_def *d = &prog->defs[prog->syms[s].def];

		if (d->is_func) {
			if (nparams != NULL)
				*nparams = d->nparams;
			return CAL_FUNCTION;
		}
		return d->is_const ? CAL_CONSTANT : CAL_VARIABLE;
	}
	if (s >= 0 && prog->syms[s].ext >= 0)
		return CAL_EXTERNAL;
	if (cal_builtin_find(name) != NULL)
		return CAL_BUILTIN;
	return CAL_UNDEFINED;
}

int
cal_prog_check(const cal_prog *prog, err_rec *err)
{
	int i;

	if (!prog->linked)
		return err_set(err, ERR_INPUT, "program is not linked");
	for (i = 0; i < prog->ndefs; i++) {
		const cal_node *bad;

		/* the library's ray functions may lack their ray variables */
		if (prog->defs[i].file == CAL_LIBRARY_FILE)
			continue;
		bad = cal_find_bad(prog, prog->defs[i].body);

		if (bad != NULL)
			return cal_report_bad(prog, bad, err);
	}
	return ERR_OK;
}

size_t
cal_prog_warning_count(const cal_prog *prog)
{
	return prog->nwarn;
}

const err_rec *
cal_prog_warning(const cal_prog *prog, size_t i)
{
	return i < prog->nwarn ? &prog->warn[i] : NULL;
}
