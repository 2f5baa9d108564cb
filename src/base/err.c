#include "err.h"

#include <errno.h>
#include <stdarg.h>
#include <string.h>

void
err_clear(err_rec *e)
{
	if (e == NULL)
		return;
	e->code = ERR_OK;
	e->line = 0;
	e->file[0] = '\0';
	e->msg[0] = '\0';
}

static __attribute__((format(printf, 5, 0))) void
err_vfill(err_rec *e, int code, const char *file, long line,
	const char *fmt, va_list ap)
{
	e->code = code;
	e->line = line;
	if (file != NULL)
		snprintf(e->file, sizeof e->file, "%s", file);
	else
		e->file[0] = '\0';
	vsnprintf(e->msg, sizeof e->msg, fmt, ap);
}

int
err_set(err_rec *e, int code, const char *fmt, ...)
{
	va_list ap;

	if (e == NULL)
		return code;
	va_start(ap, fmt);
	err_vfill(e, code, NULL, 0, fmt, ap);
	va_end(ap);
	return code;
}

int
err_set_at(err_rec *e, int code, const char *file, long line,
	const char *fmt, ...)
{
	va_list ap;

	if (e == NULL)
		return code;
	va_start(ap, fmt);
	err_vfill(e, code, file, line, fmt, ap);
	va_end(ap);
	return code;
}

int
err_set_errno(err_rec *e, const char *what, const char *path)
{
	int saved = errno;

	return err_set(e, saved == ENOMEM ? ERR_NOMEM : ERR_SYSTEM,
		"%s '%s': %s", what, path, strerror(saved));
}

void
err_prefix(err_rec *e, const char *fmt, ...)
{
	char head[256];
	size_t hlen, mlen;
	va_list ap;

	if (e == NULL)
		return;
	va_start(ap, fmt);
	vsnprintf(head, sizeof head - 2, fmt, ap);
	va_end(ap);
	strcat(head, ": ");
	hlen = strlen(head);
	mlen = strlen(e->msg);
	if (hlen + mlen >= sizeof e->msg)   /* keep the head, cut the tail */
		mlen = sizeof e->msg - 1 - hlen;
	memmove(e->msg + hlen, e->msg, mlen);
	memcpy(e->msg, head, hlen);
	e->msg[hlen + mlen] = '\0';
}

int
err_exit_status(int code)
{
	switch (code) {
	case ERR_OK:
		return 0;
	case ERR_SYSTEM:
	case ERR_NOMEM:
		return 2;
	default:
		return 1;
	}
}

void
err_print(FILE *fp, const char *prog, const err_rec *e)
{
	if (e->file[0] != '\0' && e->line > 0)
		fprintf(fp, "%s: %s:%ld: %s\n", prog, e->file, e->line, e->msg);
	else if (e->file[0] != '\0')
		fprintf(fp, "%s: %s: %s\n", prog, e->file, e->msg);
	else
		fprintf(fp, "%s: %s\n", prog, e->msg);
}
