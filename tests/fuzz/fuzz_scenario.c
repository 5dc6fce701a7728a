/* fuzz_scenario: libFuzzer target of the scenario loader (common/scenario/hx_scenario.c).
 *
 * Input: YAML text, then optionally up to FZ_MAX_SETS `KEY=VALUE` settings, each after a NUL
 * byte ("<yaml>\0run.dt=0.01\0pid.alt.kp=3"). Plain YAML files are valid inputs as they are, so
 * the shipped scenarios and tests/bad seed the corpus directly.
 *
 * Checked on every input (an abort is a crash libFuzzer reports):
 *   - a rejected text leaves a non-empty message in err;
 *   - a text accepted from memory loads the same from a file (hx_scenario_load);
 *   - with the settings laid over it, a scenario that loads flattens, its flattened text loads
 *     back to the same scenario, and flattening that text again gives the same text.
 * The file is a memfd (/proc/self/fd/N): nothing is written to disk. Only texts without `base:`
 * get there (hx_scenario_load_string refuses it), so no input makes the loader read another file.
 *
 * Inputs with FZ_QUOTE_PAIRS or more "''" (an escaped quote in a single-quoted scalar) are
 * skipped: libfyaml 0.7 (Debian 12) leaks 512 bytes on some single-quoted scalars with five or
 * more of them (upstream issue 233, fixed in 0.9.5). The text it returns is right, so the loader
 * is not at fault, and skipping these inputs keeps the leak check on for everything else,
 * including the loader's own use of libfyaml.
 */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "hx_scenario.h"

#define FZ_MAX_SETS 4
#define FZ_ERRLEN 1024
#define FZ_QUOTE_PAIRS 4

/* the input cut at its NUL bytes: the YAML text and the settings (pointers into `buf`) */
typedef struct {
  char *buf;                        /* a NUL-terminated copy of the input (malloc'd) */
  size_t yaml_len;                  /* bytes of YAML text at the start of buf */
  const char *sets[FZ_MAX_SETS];    /* the settings, each NUL-terminated in buf */
  int nsets;                        /* settings in use */
} fz_input;

/* stop with a message: libFuzzer reports the abort with the input that caused it */
static void fz_fail(const char *what, const char *detail)
{
  fprintf(stderr, "fuzz_scenario: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
  abort();
}

/* split data into the YAML text and the settings; 0, or -1 out of memory */
static int fz_split(const uint8_t *data, size_t size, fz_input *in)
{
  memset(in, 0, sizeof(*in));
  in->buf = malloc(size + 1);
  if (!in->buf) {
    return -1;
  }
  memcpy(in->buf, data, size);
  in->buf[size] = '\0';
  in->yaml_len = strnlen(in->buf, size);
  for (size_t i = in->yaml_len; i < size && in->nsets < FZ_MAX_SETS; i++) {
    if (in->buf[i] == '\0') {
      in->sets[in->nsets++] = in->buf + i + 1;
    }
  }
  return 0;
}

/* a scenario's bytes equal another's, `path` aside (it names the source by design); sound
 * because the loader zeroes the struct before filling it (see tests/common/scenario/test_scenario.c) */
static int fz_same(const hx_scenario *a, const hx_scenario *b)
{
  size_t off = offsetof(hx_scenario, path), end = off + sizeof(a->path);
  return memcmp(a, b, off) == 0 &&
         memcmp((const char *)a + end, (const char *)b + end, sizeof(*a) - end) == 0;
}

/* first byte (offset into hx_scenario) where two scenarios differ, path aside; -1 if none */
static long fz_diff(const hx_scenario *a, const hx_scenario *b)
{
  const unsigned char *p = (const unsigned char *)a, *q = (const unsigned char *)b;
  size_t off = offsetof(hx_scenario, path), end = off + sizeof(a->path);
  for (size_t i = 0; i < sizeof(*a); i++) {
    if ((i < off || i >= end) && p[i] != q[i]) {
      return (long)i;
    }
  }
  return -1;
}

/* the text as an anonymous in-memory file; its fd (name in path), or -1 */
static int fz_memfile(const char *text, size_t len, char *path, size_t cap)
{
  int fd = memfd_create("fuzz_scenario", MFD_CLOEXEC);
  if (fd < 0) {
    return -1;
  }
  if (write(fd, text, len) != (ssize_t)len) {
    close(fd);
    return -1;
  }
  snprintf(path, cap, "/proc/self/fd/%d", fd);
  return fd;
}

/* flatten the file at path with settings; the text (malloc'd) or NULL, with err */
static char *fz_flatten(const char *path, const fz_input *in, int nsets, char *err)
{
  err[0] = '\0';
  char *text = hx_scenario_flatten(path, in->sets, nsets, err, FZ_ERRLEN);
  if (!text && !err[0]) {
    fz_fail("flatten failed without a message", path);
  }
  return text;
}

/* flatten(text) loads back to sc, and flattening the flattened text gives it again */
static void fz_round_trip(const char *path, const fz_input *in, const hx_scenario *sc,
                          hx_scenario *again)
{
  char err[FZ_ERRLEN];
  char *flat = fz_flatten(path, in, in->nsets, err);
  if (!flat) {
    fz_fail("a scenario that loads does not flatten", err);
  }
  if (hx_scenario_load_string(flat, strlen(flat), "<flat>", again, err, sizeof(err)) != 0) {
    fprintf(stderr, "%s\n", flat);
    fz_fail("the flattened text does not load", err);
  }
  if (!fz_same(sc, again)) {
    fprintf(stderr, "%s\nfirst difference at byte %ld of hx_scenario (description at %zu)\n", flat,
            fz_diff(sc, again), offsetof(hx_scenario, description));
    fprintf(stderr, "[%s]\n[%s]\n", sc->description, again->description);
    fz_fail("the flattened text loads to another scenario", NULL);
  }
  char path2[64];
  int fd = fz_memfile(flat, strlen(flat), path2, sizeof(path2));
  char *flat2 = fd >= 0 ? fz_flatten(path2, in, 0, err) : NULL;
  if (fd >= 0 && (!flat2 || strcmp(flat, flat2) != 0)) {
    fprintf(stderr, "--- first\n%s--- second\n%s", flat, flat2 ? flat2 : err);
    fz_fail("flattening is not stable", NULL);
  }
  free(flat2);
  if (fd >= 0) {
    close(fd);
  }
  free(flat);
}

/* the checks on one accepted text, through a file */
static void fz_file_checks(const fz_input *in, const hx_scenario *from_text, hx_scenario *sc,
                           hx_scenario *again)
{
  char path[64], err[FZ_ERRLEN];
  int fd = fz_memfile(in->buf, in->yaml_len, path, sizeof(path));
  if (fd < 0) {
    return;   // out of descriptors or memory: nothing about the loader to learn
  }
  err[0] = '\0';
  if (hx_scenario_load(path, NULL, 0, sc, err, sizeof(err)) != 0 || !fz_same(from_text, sc)) {
    fz_fail("a text accepted from memory loads differently from a file", err);
  }
  err[0] = '\0';
  if (hx_scenario_load(path, in->sets, in->nsets, sc, err, sizeof(err)) == 0) {
    fz_round_trip(path, in, sc, again);
  } else if (!err[0]) {
    fz_fail("settings rejected without a message", NULL);
  }
  close(fd);
}

/* 1 if data has FZ_QUOTE_PAIRS "''" pairs (libfyaml 0.7 leaks on some such scalars) */
static int fz_quote_pairs(const uint8_t *data, size_t size)
{
  int pairs = 0;
  for (size_t i = 0; i + 1 < size && pairs < FZ_QUOTE_PAIRS; i++) {
    if (data[i] == '\'' && data[i + 1] == '\'') {
      pairs++;
      i++;
    }
  }
  return pairs >= FZ_QUOTE_PAIRS;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (fz_quote_pairs(data, size)) {
    return 0;
  }
  fz_input in;
  if (fz_split(data, size, &in) < 0) {
    return 0;
  }
  // three scenarios (large structs): on the heap, so ASan sees every access past them
  hx_scenario *sc = malloc(3 * sizeof(*sc));
  char err[FZ_ERRLEN];
  err[0] = '\0';
  if (sc && hx_scenario_load_string(in.buf, in.yaml_len, "<fuzz>", &sc[0], err, sizeof(err)) == 0) {
    fz_file_checks(&in, &sc[0], &sc[1], &sc[2]);
  } else if (sc && (!err[0] || strnlen(err, sizeof(err)) == sizeof(err))) {
    fz_fail("a rejected text has no message", NULL);
  }
  free(sc);
  free(in.buf);
  return 0;
}
