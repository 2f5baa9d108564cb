/*
 * test_afile.c -- what an output does to what is already there: new files,
 * kept modes, symbolic links followed, FIFOs written through, directories
 * and read-only files refused, batches that land all or nothing, and
 * nothing left behind.
 */
#include "testutil.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/afile.h"

typedef struct fixture {
	char dir[64];
	char path[256];
} fixture;

static int
setup(void **state)
{
	fixture *f = calloc(1, sizeof *f);

	if (f == NULL)
		return -1;
	strcpy(f->dir, "/tmp/test_afileXXXXXX");
	if (mkdtemp(f->dir) == NULL)
		return -1;
	*state = f;
	return 0;
}

static int
teardown(void **state)
{
	fixture *f = *state;
	char cmd[128];

	snprintf(cmd, sizeof cmd, "rm -rf '%s'", f->dir);
	if (system(cmd) != 0)
		return -1;
	free(f);
	return 0;
}

static const char *
in(void **state, const char *name)
{
	fixture *f = *state;

	snprintf(f->path, sizeof f->path, "%s/%s", f->dir, name);
	return f->path;
}

static void
put(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");

	assert_non_null(fp);
	fputs(text, fp);
	assert_int_equal(fclose(fp), 0);
}

static char *
get(const char *path)
{
	static char buf[256];
	FILE *fp = fopen(path, "r");
	size_t n;

	assert_non_null(fp);
	n = fread(buf, 1, sizeof buf - 1, fp);
	buf[n] = '\0';
	fclose(fp);
	return buf;
}

/* Names in the folder starting with '.', other than . and .. */
static int
hidden_files(void **state)
{
	fixture *f = *state;
	DIR *d = opendir(f->dir);
	struct dirent *de;
	int n = 0;

	assert_non_null(d);
	while ((de = readdir(d)) != NULL)
		if (de->d_name[0] == '.' && strcmp(de->d_name, ".") != 0 &&
		    strcmp(de->d_name, "..") != 0)
			n++;
	closedir(d);
	return n;
}

static int
write_one(const char *path, const char *text, err_rec *e)
{
	afile af;
	int rc = afile_open(&af, path, e);

	if (rc != ERR_OK)
		return rc;
	fputs(text, af.fp);
	return afile_commit(&af, e);
}

static void
test_new_and_mode(void **state)
{
	struct stat st;
	err_rec e;
	char p[256];

	snprintf(p, sizeof p, "%s", in(state, "new.txt"));
	assert_int_equal(write_one(p, "one\n", &e), ERR_OK);
	assert_string_equal(get(p), "one\n");
	/* an existing 0600 file stays 0600 (a new temporary would be 0644
	 * under the usual umask) */
	assert_int_equal(chmod(p, 0600), 0);
	assert_int_equal(write_one(p, "two\n", &e), ERR_OK);
	assert_string_equal(get(p), "two\n");
	assert_int_equal(stat(p, &st), 0);
	assert_int_equal(st.st_mode & 07777, 0600);
	assert_int_equal(chmod(p, 0751), 0);
	assert_int_equal(write_one(p, "three\n", &e), ERR_OK);
	assert_int_equal(stat(p, &st), 0);
	assert_int_equal(st.st_mode & 07777, 0751);
	assert_int_equal(hidden_files(state), 0);
}

static void
test_refused(void **state)
{
	err_rec e;
	char p[256];

	snprintf(p, sizeof p, "%s", in(state, "sub"));
	assert_int_equal(mkdir(p, 0755), 0);
	assert_int_equal(write_one(p, "x", &e), ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "is a directory"));
	/* read-only: refused even for root, the file left as it was */
	snprintf(p, sizeof p, "%s", in(state, "ro.txt"));
	put(p, "keep\n");
	assert_int_equal(chmod(p, 0444), 0);
	assert_int_equal(write_one(p, "x", &e), ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "is not writable (mode 0444)"));
	assert_string_equal(get(p), "keep\n");
	assert_int_equal(hidden_files(state), 0);
}

static void
test_symlinks(void **state)
{
	fixture *f = *state;
	struct stat st;
	char target[256], link[256], sub[256];
	err_rec e;

	/* a relative link into another folder: the target is replaced */
	snprintf(sub, sizeof sub, "%s/real", f->dir);
	assert_int_equal(mkdir(sub, 0755), 0);
	snprintf(target, sizeof target, "%s/real/t.txt", f->dir);
	put(target, "old\n");
	assert_int_equal(chmod(target, 0640), 0);
	snprintf(link, sizeof link, "%s/l.txt", f->dir);
	assert_int_equal(symlink("real/t.txt", link), 0);
	assert_int_equal(write_one(link, "new\n", &e), ERR_OK);
	assert_int_equal(lstat(link, &st), 0);
	assert_true(S_ISLNK(st.st_mode));
	assert_string_equal(get(target), "new\n");
	assert_int_equal(stat(target, &st), 0);
	assert_int_equal(st.st_mode & 07777, 0640);
	/* a chain of two, the last one dangling: the file is made there */
	snprintf(link, sizeof link, "%s/l2.txt", f->dir);
	assert_int_equal(symlink("l3.txt", link), 0);
	snprintf(link, sizeof link, "%s/l3.txt", f->dir);
	assert_int_equal(symlink("real/made.txt", link), 0);
	snprintf(link, sizeof link, "%s/l2.txt", f->dir);
	assert_int_equal(write_one(link, "made\n", &e), ERR_OK);
	snprintf(target, sizeof target, "%s/real/made.txt", f->dir);
	assert_string_equal(get(target), "made\n");
	/* a loop is an error, not a hang */
	snprintf(link, sizeof link, "%s/loop", f->dir);
	assert_int_equal(symlink("loop", link), 0);
	assert_int_equal(write_one(link, "x", &e), ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "symbolic links"));
	assert_int_equal(hidden_files(state), 0);
}

static void
test_fifo(void **state)
{
	char p[256], buf[64];
	struct stat st;
	err_rec e;
	afile af;
	int rd;
	ssize_t n;

	snprintf(p, sizeof p, "%s", in(state, "pipe"));
	assert_int_equal(mkfifo(p, 0600), 0);
	/* a reader first, so that opening for writing does not wait */
	rd = open(p, O_RDONLY | O_NONBLOCK);
	assert_true(rd >= 0);
	assert_int_equal(afile_open(&af, p, &e), ERR_OK);
	assert_string_equal(af.tmp, "");
	fputs("through\n", af.fp);
	assert_int_equal(afile_commit(&af, &e), ERR_OK);
	n = read(rd, buf, sizeof buf - 1);
	assert_int_equal(n, 8);
	buf[n] = '\0';
	assert_string_equal(buf, "through\n");
	close(rd);
	assert_int_equal(lstat(p, &st), 0);
	assert_true(S_ISFIFO(st.st_mode));
	assert_int_equal(hidden_files(state), 0);
}

static void
test_batch(void **state)
{
	fixture *f = *state;
	char a[256], b[256];
	afile_batch batch;
	afile *fa, *fb;
	err_rec e;

	snprintf(a, sizeof a, "%s/a.txt", f->dir);
	snprintf(b, sizeof b, "%s/b.txt", f->dir);
	put(a, "old a\n");
	/* both land */
	afile_batch_init(&batch);
	assert_non_null(fa = afile_batch_open(&batch, a, &e));
	assert_non_null(fb = afile_batch_open(&batch, b, &e));
	fputs("new a\n", fa->fp);
	fputs("new b\n", fb->fp);
	assert_int_equal(afile_batch_commit(&batch, &e), ERR_OK);
	assert_string_equal(get(a), "new a\n");
	assert_string_equal(get(b), "new b\n");
	assert_int_equal(hidden_files(state), 0);

	/* the second rename fails (a folder took b's place meanwhile): the
	 * first is undone, the old a is back */
	assert_int_equal(unlink(b), 0);
	afile_batch_init(&batch);
	assert_non_null(fa = afile_batch_open(&batch, a, &e));
	assert_non_null(fb = afile_batch_open(&batch, b, &e));
	fputs("newer a\n", fa->fp);
	fputs("newer b\n", fb->fp);
	assert_int_equal(mkdir(b, 0755), 0);
	assert_int_equal(afile_batch_commit(&batch, &e), ERR_SYSTEM);
	assert_string_equal(get(a), "new a\n");
	assert_int_equal(hidden_files(state), 0);
	assert_int_equal(rmdir(b), 0);

	/* a new file of a failed batch is removed again */
	put(b, "old b\n");
	unlink(a);
	afile_batch_init(&batch);
	assert_non_null(fa = afile_batch_open(&batch, a, &e));
	assert_non_null(fb = afile_batch_open(&batch, b, &e));
	assert_int_equal(unlink(b), 0);
	assert_int_equal(mkdir(b, 0755), 0);
	assert_int_equal(afile_batch_commit(&batch, &e), ERR_SYSTEM);
	assert_int_equal(access(a, F_OK), -1);
	assert_int_equal(hidden_files(state), 0);
	assert_int_equal(rmdir(b), 0);

	/* what a signal handler does: the temporaries go, nothing else */
	afile_batch_init(&batch);
	assert_non_null(fa = afile_batch_open(&batch, a, &e));
	assert_int_equal(hidden_files(state), 1);
	afile_batch_unlink_temps(&batch);
	assert_int_equal(hidden_files(state), 0);
	afile_batch_abort(&batch);
	afile_batch_abort(&batch);
	assert_int_equal(access(a, F_OK), -1);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_new_and_mode, setup, teardown),
		cmocka_unit_test_setup_teardown(test_refused, setup, teardown),
		cmocka_unit_test_setup_teardown(test_symlinks, setup, teardown),
		cmocka_unit_test_setup_teardown(test_fifo, setup, teardown),
		cmocka_unit_test_setup_teardown(test_batch, setup, teardown),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
