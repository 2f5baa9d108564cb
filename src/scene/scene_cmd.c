/*
 * scene_cmd.c -- "!command" lines: the command's standard output is read
 * as more scene input, when the caller permits commands.
 */
#include "scene_int.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

/* Run a !command and read its output as scene input. */
static int
run_command(scene_reader *r, const char *cmd, long line)
{
	char q[QUOTE_MAX + 4], name[200];
	scene_reader sub;
	FILE *fp;
	char *buf = NULL;
	size_t len = 0, cap = 0;
	const char *fname;
	int rc, status;

	scene_quote(q, sizeof q, cmd, strlen(cmd));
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
				return scene_nomem(r);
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
	fname = scene_add_file(r->s, name);
	if (fname == NULL) {
		free(buf);
		return scene_nomem(r);
	}
	sub = *r;
	sub.p = buf;
	sub.end = buf + len;
	sub.file = fname;
	sub.line = 1;
	sub.last = 1;
	r->s->depth++;
	rc = scene_read_input(&sub);
	r->s->depth--;
	free(buf);
	return rc;
}

/* A "!command" line from r->p (at the '!'), with backslash continuation. */
int
scene_read_command(scene_reader *r)
{
	long line = r->line;
	char *cmd;
	size_t n = 0;
	const char *p = r->p + 1;
	int rc;

	cmd = malloc((size_t)(r->end - p) + 1);
	if (cmd == NULL)
		return scene_nomem(r);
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
