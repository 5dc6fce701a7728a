/* fuzz_sample_seeds: writes one valid sample of each kind (fuzz_sample.h) into a directory:
 * seeds for fuzz_sample, which could hardly guess a command within the rotor limits or a unit
 * quaternion from random bytes. Written at each run, in the host's struct layout.
 *
 *   fuzz_sample_seeds OUTDIR     (from the project root) exit 0, or 1 with a message
 */
#include <stdio.h>
#include <string.h>

#include "fuzz_sample.h"
#include "hx_armsim.h"
#include "hx_plantsim.h"

/* dir/name: the kind byte, then n bytes of p; 0, or -1 with a message */
static int write_seed(const char *dir, const char *name, fz_kind kind, const void *p, size_t n)
{
  char path[HX_PATH_MAX];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  FILE *f = fopen(path, "wb");
  unsigned char k = (unsigned char)kind;
  int ok = f && fwrite(&k, 1, 1, f) == 1 && fwrite(p, 1, n, f) == n;
  ok = f && fclose(f) == 0 && ok;
  if (!ok) {
    fprintf(stderr, "fuzz_sample_seeds: cannot write %s\n", path);
  }
  return ok ? 0 : -1;
}

int main(int argc, char **argv)
{
  static fz_world w;
  char err[512];
  if (argc != 2) {
    fprintf(stderr, "usage: fuzz_sample_seeds OUTDIR\n");
    return 2;
  }
  hx_plantsim p;
  hx_plantsim_out out;
  if (fz_world_load(&w, err, sizeof(err)) != 0 || hx_plantsim_init(&w.sc, &p, err, sizeof(err)) < 0 ||
      hx_plantsim_start(&w.sc, &p, &w.m0, &out, err, sizeof(err)) < 0) {
    fprintf(stderr, "fuzz_sample_seeds: %s\n", err);
    return 1;
  }
  hx_arm_msg arm;
  hx_armsim_record(&w.sc, 0, &out.state, &arm);
  const fz_step_triple step = {5, 5, 4};
  int rc = write_seed(argv[1], "command", FZ_COMMAND, &w.trim, sizeof(w.trim)) |
           write_seed(argv[1], "vehicle", FZ_VEHICLE, &out.state, sizeof(out.state)) |
           write_seed(argv[1], "motion", FZ_MOTION, &w.m0, sizeof(w.m0)) |
           write_seed(argv[1], "arm", FZ_ARM, &arm, sizeof(arm)) |
           write_seed(argv[1], "step", FZ_STEP, &step, sizeof(step)) |
           write_seed(argv[1], "run-id", FZ_RUN_ID_BYTES, FZ_RUN_ID, sizeof(FZ_RUN_ID));
  hx_plantsim_free(&p);
  return rc ? 1 : 0;
}
