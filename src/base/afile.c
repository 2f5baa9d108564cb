#include "afile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define AFILE_MAX_LINKS 40

/* Length of the folder part of path, its final '/' included. */
static size_t
dir_len(const char *path)
{
	const char *slash = strrchr(path, '/');

	return slash != NULL ? (size_t)(slash - path) + 1 : 0;
}

/*
 * Follow symbolic links from path to the file they end in (which need not
 * exist): its name into out, its lstat into *st, *exists whether it does.
 */
static int
resolve(const char *path, char *out, size_t size, struct stat *st,
	int *exists, err_rec *e)
{
	char link[1024];
	int hops;

	if (strlen(path) >= size)
		return err_set(e, ERR_INPUT, "path too long: '%s'", path);
	snprintf(out, size, "%s", path);
	for (hops = 0;; hops++) {
		ssize_t n;
		size_t dl;

		if (lstat(out, st) != 0) {
			if (errno != ENOENT)
				return err_set_errno(e, "cannot write", path);
			*exists = 0;
			return ERR_OK;
		}
		if (!S_ISLNK(st->st_mode)) {
			*exists = 1;
			return ERR_OK;
		}
		if (hops == AFILE_MAX_LINKS)
			return err_set(e, ERR_SYSTEM, "cannot write '%s': more than %d "
				"symbolic links", path, AFILE_MAX_LINKS);
		if ((n = readlink(out, link, sizeof link - 1)) < 0)
			return err_set_errno(e, "cannot write", path);
		link[n] = '\0';
		dl = link[0] == '/' ? 0 : dir_len(out);
		if (dl + (size_t)n >= size)
			return err_set(e, ERR_INPUT, "path too long: '%s'", path);
		memmove(out + dl, link, (size_t)n + 1);
	}
}

/* A new name ".NAME.PID-N.suffix" beside path, created with O_EXCL. */
static int
create_beside(const char *path, char *name, size_t size, const char *suffix)
{
	size_t dl = dir_len(path);
	int attempt, fd = -1;

	/* The process id keeps processes apart, the attempt number threads
	 * and stale leftovers: O_EXCL makes a clash a retry, never a share.
	 * Mode 0666 lets the umask decide, as for any new file. */
	for (attempt = 0; attempt < 100; attempt++) {
		snprintf(name, size, "%.*s.%s.%ld-%d.%s", (int)dl, path, path + dl,
			(long)getpid(), attempt, suffix);
		fd = open(name, O_WRONLY | O_CREAT | O_EXCL, 0666);
		if (fd >= 0 || errno != EEXIST)
			break;
	}
	return fd;
}

int
afile_open(afile *af, const char *path, err_rec *e)
{
	struct stat st;
	int exists, rc;

	memset(af, 0, sizeof *af);
	af->fd = -1;
	if (strcmp(path, "-") == 0) {
		af->fp = stdout;
		af->fd = fileno(stdout);
		af->is_stdout = 1;
		return ERR_OK;
	}
	if ((rc = resolve(path, af->path, sizeof af->path, &st, &exists, e)) !=
	    ERR_OK)
		return rc;
	if (exists && S_ISDIR(st.st_mode))
		return err_set(e, ERR_SYSTEM, "cannot write '%s': is a directory",
			path);
	if (exists && !S_ISREG(st.st_mode)) {
		/* a FIFO or a device is written through, never replaced */
		af->fd = open(af->path, O_WRONLY | O_NOCTTY);
		if (af->fd < 0)
			return err_set_errno(e, "cannot write", path);
		af->direct = 1;
	} else {
		if (exists && ((st.st_mode & 0222) == 0 ||
		    access(af->path, W_OK) != 0))
			return err_set(e, ERR_SYSTEM, "cannot write '%s': is not "
				"writable (mode %04o)", path,
				(unsigned)(st.st_mode & 07777));
		af->fd = create_beside(af->path, af->tmp, sizeof af->tmp, "tmp");
		if (af->fd < 0) {
			af->tmp[0] = '\0';
			return err_set_errno(e, "cannot create", path);
		}
		af->tmp_live = 1;
		if (exists) {
			/* the replacement keeps the old file's owner and mode;
			 * only root may give a file away, so that may fail */
			if (fchown(af->fd, st.st_uid, st.st_gid) != 0) {
				/* keep our own */
			}
			if (fchmod(af->fd, st.st_mode & 07777) != 0) {
				int rc2 = err_set_errno(e, "cannot write", path);

				afile_abort(af);
				return rc2;
			}
		}
	}
	if ((af->fp = fdopen(af->fd, "wb")) == NULL) {
		int rc2 = err_set_errno(e, "cannot write", path);

		afile_abort(af);
		return rc2;
	}
	return ERR_OK;
}

/* Flush, sync and close; the file is complete on disk but not in place. */
static int
finish(afile *af, err_rec *e)
{
	int bad;

	if (af->is_stdout) {
		if (fflush(stdout) != 0 || ferror(stdout))
			return err_set_errno(e, "cannot write", "standard output");
		return ERR_OK;
	}
	if (af->fp == NULL)
		return err_set(e, ERR_SYSTEM, "'%s' is not open", af->path);
	bad = fflush(af->fp) != 0 || ferror(af->fp) ||
		(!af->direct && fsync(af->fd) != 0);
	if (fclose(af->fp) != 0)
		bad = 1;
	af->fp = NULL;
	af->fd = -1;
	if (bad) {
		int rc = err_set_errno(e, "cannot write", af->path);

		afile_abort(af);
		return rc;
	}
	return ERR_OK;
}

/* Rename a finished temporary into place; 0 or -1 with errno. */
static int
place(afile *af)
{
	if (af->tmp[0] == '\0')
		return 0;
	if (rename(af->tmp, af->path) != 0)
		return -1;
	af->tmp_live = 0;
	af->tmp[0] = '\0';
	return 0;
}

int
afile_commit(afile *af, err_rec *e)
{
	int rc = finish(af, e);

	if (rc != ERR_OK)
		return rc;
	if (place(af) != 0) {
		rc = err_set_errno(e, "cannot write", af->path);
		afile_abort(af);
	}
	return rc;
}

void
afile_abort(afile *af)
{
	if (af->is_stdout)
		return;
	if (af->fp != NULL)
		fclose(af->fp);
	else if (af->fd >= 0)
		close(af->fd);
	af->fp = NULL;
	af->fd = -1;
	if (af->tmp[0] != '\0') {
		af->tmp_live = 0;
		unlink(af->tmp);
		af->tmp[0] = '\0';
	}
}

/* ---- batches ------------------------------------------------------------ */

void
afile_batch_init(afile_batch *b)
{
	memset(b, 0, sizeof *b);
}

afile *
afile_batch_open(afile_batch *b, const char *path, err_rec *e)
{
	afile *af;

	if (b->n >= AFILE_BATCH_MAX) {
		err_set(e, ERR_INPUT, "more than %d output files", AFILE_BATCH_MAX);
		return NULL;
	}
	af = &b->f[b->n];
	if (afile_open(af, path, e) != ERR_OK)
		return NULL;
	b->n++;            /* only now may a signal handler look at it */
	return af;
}

/* Keep the file af replaces as a hard link beside it, if it exists. */
static void
keep_old(afile *af)
{
	struct stat st;
	size_t dl = dir_len(af->path);
	int attempt;

	af->keep[0] = '\0';
	if (af->tmp[0] == '\0' || lstat(af->path, &st) != 0 ||
	    !S_ISREG(st.st_mode))
		return;
	for (attempt = 0; attempt < 100; attempt++) {
		char name[sizeof af->keep];

		snprintf(name, sizeof name, "%.*s.%s.%ld-%d.keep", (int)dl,
			af->path, af->path + dl, (long)getpid(), attempt);
		if (link(af->path, name) == 0) {
			memcpy(af->keep, name, sizeof name);
			return;
		}
		if (errno != EEXIST)
			break;
	}
	af->keep[0] = '\0';    /* no link (a file system without them) */
}

int
afile_batch_commit(afile_batch *b, err_rec *e)
{
	int i, k, n = b->n, rc = ERR_OK;

	for (i = 0; i < n && rc == ERR_OK; i++)
		rc = finish(&b->f[i], e);
	if (rc != ERR_OK) {
		afile_batch_abort(b);
		return rc;
	}
	for (i = 0; i < n; i++)
		keep_old(&b->f[i]);
	for (k = 0; k < n; k++)
		if (place(&b->f[k]) != 0)
			break;
	if (k < n) {
		/* put back what the first k renames replaced */
		rc = err_set_errno(e, "cannot write", b->f[k].path);
		for (i = 0; i < k; i++) {
			afile *af = &b->f[i];

			if (af->direct || af->is_stdout)
				continue;
			if (af->keep[0] != '\0') {
				if (rename(af->keep, af->path) == 0)
					af->keep[0] = '\0';
			} else {
				unlink(af->path);
			}
		}
	}
	for (i = 0; i < n; i++)
		if (b->f[i].keep[0] != '\0') {
			unlink(b->f[i].keep);
			b->f[i].keep[0] = '\0';
		}
	afile_batch_abort(b);
	return rc;
}

void
afile_batch_abort(afile_batch *b)
{
	int i, n = b->n;

	b->n = 0;
	for (i = 0; i < n; i++)
		afile_abort(&b->f[i]);
}

void
afile_batch_unlink_temps(const afile_batch *b)
{
	int i, n = b->n;

	for (i = 0; i < n && i < AFILE_BATCH_MAX; i++)
		if (b->f[i].tmp_live)
			unlink(b->f[i].tmp);
}
