/* es_atomic's rules for inputs and outputs: a file that is not a regular
 * file is refused before anything blocks on it, what is read is bounded,
 * and (once a program tracks its inputs) no output replaces a file it read,
 * through a symbolic or a hard link, whichever is opened first; a file name
 * longer than NAME_MAX is bad input. The tests run in order: tracking stays
 * on for the rest of the process once turned on. */
#include "es_test.h"

#include <string.h>
#include <sys/stat.h>

#include "es_atomic.h"
#include "es_test_tmp.h"

static es_err err;

static es_status input(const char *name, long long max, unsigned flags, FILE **f) {
  char p[256];
  path_in(p, sizeof p, name);
  es_err_clear(&err);
  es_status s = es_atomic_input(p, "--what", max, flags, f, &err);
  ES_LOG("input %s: %s", name, s == ES_OK ? "ok" : err.msg);
  return s;
}

static es_status begin(es_atomic *a, const char *name) {
  char p[512];
  path_in(p, sizeof p, name);
  es_err_clear(&err);
  es_status s = es_atomic_begin(a, p, "-o", NULL, &err);
  ES_LOG("output %s: %s", name, s == ES_OK ? "begun" : err.msg);
  return s;
}

static void has(const char *word) { assert_non_null(strstr(err.msg, word)); }

static void test_non_regular_inputs_are_refused_before_they_block(void **state) {
  (void)state;
  char fifo[256];
  path_in(fifo, sizeof fifo, "fifo");
  assert_int_equal(mkfifo(fifo, 0600), 0);
  FILE *f = NULL;
  /* open(2) of a FIFO without a writer would wait forever */
  assert_int_equal(input("fifo", 0, 0, &f), ES_EINVAL);
  assert_null(f);
  has("--what"), has("not a regular file"), has("FIFO");
  es_err_clear(&err);
  assert_int_equal(es_atomic_input("/dev/zero", "--what", 0, 0, &f, &err), ES_EINVAL);
  has("/dev/zero"), has("character device");
  assert_int_equal(input("", 0, 0, NULL), ES_EINVAL); /* dir itself */
  has("directory");
  assert_int_equal(input("none", 0, 0, NULL), ES_EINVAL);
  has("cannot read"), has("none");
}

static void test_what_is_read_is_bounded(void **state) {
  (void)state;
  char text[101];
  memset(text, 'a', 100);
  text[100] = '\0';
  write_text("hundred", text);
  FILE *f = NULL;
  assert_int_equal(input("hundred", 99, 0, &f), ES_EINVAL);
  has("100 bytes"), has("99");
  assert_null(f);
  assert_int_equal(input("hundred", 100, 0, &f), ES_OK);
  char buf[128];
  assert_int_equal(fread(buf, 1, sizeof buf, f), 100); /* a blocking stream again */
  fclose(f);
}

static void test_without_tracking_a_file_read_may_be_rewritten(void **state) {
  (void)state;
  write_text("lib.txt", "old\n");
  assert_int_equal(input("lib.txt", 0, 0, NULL), ES_OK);
  es_atomic a;
  assert_int_equal(begin(&a, "lib.txt"), ES_OK); /* a library's write, read back, write */
  assert_int_equal(es_atomic_commit(&a, &err), ES_OK);
  es_atomic_abort(&a);
}

static void test_no_output_replaces_an_input(void **state) {
  (void)state;
  es_atomic_track_inputs();
  write_text("in.txt", "input\n");
  write_text("other.txt", "other\n");
  char in[256], soft[256], hard[256];
  path_in(in, sizeof in, "in.txt");
  path_in(soft, sizeof soft, "in.link");
  path_in(hard, sizeof hard, "in.hard");
  assert_int_equal(symlink("in.txt", soft), 0);
  assert_int_equal(link(in, hard), 0);
  assert_int_equal(input("in.txt", 0, 0, NULL), ES_OK);
  es_atomic a;
  const char *names[] = {"in.txt", "in.link", "in.hard"};
  for (int i = 0; i < 3; i++) {
    assert_int_equal(begin(&a, names[i]), ES_EINVAL);
    has("-o"), has(names[i]), has("in.txt"), has("destroy the input");
    es_atomic_abort(&a);
  }
  assert_int_equal(begin(&a, "other.txt"), ES_OK);
  assert_int_equal(es_atomic_commit(&a, &err), ES_OK);
  es_atomic_abort(&a);
  /* a file the program replaces itself (a checkpoint tile) is not an input */
  write_text("tile", "t\n");
  assert_int_equal(input("tile", 0, ES_ATOMIC_OWN, NULL), ES_OK);
  assert_int_equal(begin(&a, "tile"), ES_OK);
  assert_int_equal(es_atomic_commit(&a, &err), ES_OK);
  es_atomic_abort(&a);
}

/* The other order: the output is begun first, then named as an input. The
 * read is refused and so is the commit, even if the caller carries on. */
static void test_an_output_being_written_is_not_read(void **state) {
  (void)state;
  write_text("out.txt", "keep\n");
  es_atomic a;
  assert_int_equal(begin(&a, "out.txt"), ES_OK);
  assert_int_equal(input("out.txt", 0, 0, NULL), ES_EINVAL);
  has("-o"), has("out.txt"), has("destroy the input");
  es_err_clear(&err);
  assert_int_equal(es_atomic_commit(&a, &err), ES_EINVAL);
  has("destroy the input");
  es_atomic_abort(&a);
  char p[256], buf[16] = "";
  path_in(p, sizeof p, "out.txt");
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  assert_non_null(fgets(buf, sizeof buf, f));
  fclose(f);
  assert_string_equal(buf, "keep\n");
  /* after the abort the file is no longer an output being written */
  assert_int_equal(input("out.txt", 0, 0, NULL), ES_OK);
}

static void test_a_name_longer_than_name_max_is_bad_input(void **state) {
  (void)state;
  char name[301];
  memset(name, 'x', 300);
  name[300] = '\0';
  es_atomic a;
  assert_int_equal(begin(&a, name), ES_EINVAL);
  has("-o"), has("300 bytes"), has("NAME_MAX");
  es_atomic_abort(&a);
}

static int setup(void **state) {
  (void)state;
  return es_test_tmp_make("atomic");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_non_regular_inputs_are_refused_before_they_block),
      cmocka_unit_test(test_what_is_read_is_bounded),
      cmocka_unit_test(test_without_tracking_a_file_read_may_be_rewritten),
      cmocka_unit_test(test_no_output_replaces_an_input),
      cmocka_unit_test(test_an_output_being_written_is_not_read),
      cmocka_unit_test(test_a_name_longer_than_name_max_is_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, es_test_tmp_teardown);
}
