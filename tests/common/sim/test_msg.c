/* test_msg: which steps have a log row, a PlantRecord and an ArmState.
 *
 * The rule (hx_msg.h): rows every log_every steps; a PlantRecord at each
 * logged step k <= N and at the final state N; an ArmState at each logged
 * step below N. Checked by enumerating every step of small runs, with N a
 * multiple of log_every and not, and log_every = 1.
 */
#include <stdio.h>
#include <string.h>

#include "hx_check.h"
#include "hx_msg.h"

/* walk the records of a run of n steps logged every l, as a reader does, into out; returns how many */
static int walk_records(long n, int l, long *out, int max)
{
  hx_scenario sc;
  int count = 0;
  memset(&sc, 0, sizeof(sc));
  sc.steps = n;
  sc.log_every = l;
  for (int64_t k = hx_msg_record_next(&sc, 0); k <= n && count < max; k = hx_msg_record_next(&sc, k + 1))
    out[count++] = (long)k;
  CHECK(hx_msg_record_next(&sc, n + 1) == n + 1);
  return count;
}

/* the same for ArmState */
static int walk_arm(long n, int l, long *out, int max)
{
  hx_scenario sc;
  int count = 0;
  memset(&sc, 0, sizeof(sc));
  sc.steps = n;
  sc.log_every = l;
  for (int64_t k = hx_msg_arm_next(&sc, 0); k < n && count < max; k = hx_msg_arm_next(&sc, k + 1))
    out[count++] = (long)k;
  return count;
}

/* N = 25, every 10: records 0 10 20 25, arm 0 10 20 */
static void test_not_multiple(void)
{
  long r[16], a[16];
  hx_scenario sc;
  CHECK(walk_records(25, 10, r, 16) == 4);
  CHECK(r[0] == 0 && r[1] == 10 && r[2] == 20 && r[3] == 25);
  CHECK(walk_arm(25, 10, a, 16) == 3);
  CHECK(a[0] == 0 && a[1] == 10 && a[2] == 20);
  memset(&sc, 0, sizeof(sc));
  sc.steps = 25;
  sc.log_every = 10;
  CHECK(hx_msg_logged(&sc, 20) && !hx_msg_logged(&sc, 25) && !hx_msg_logged(&sc, 30));
  CHECK(hx_msg_arm_next(&sc, 21) == 25);
  CHECK(hx_msg_record_next(&sc, 21) == 25);
}

/* N = 20, every 10: records 0 10 20 (the final state is logged), arm 0 10 */
static void test_multiple(void)
{
  long r[16], a[16];
  CHECK(walk_records(20, 10, r, 16) == 3);
  CHECK(r[0] == 0 && r[1] == 10 && r[2] == 20);
  CHECK(walk_arm(20, 10, a, 16) == 2);
  CHECK(a[0] == 0 && a[1] == 10);
}

/* every step logged: a record for each of 0..N, an arm record for each of 0..N-1 */
static void test_every_step(void)
{
  long r[16], a[16];
  CHECK(walk_records(5, 1, r, 16) == 6);
  CHECK(walk_arm(5, 1, a, 16) == 5);
  for (int i = 0; i < 6; i++)
    CHECK(r[i] == i);
}

/* a one-step run: record 0 and record 1 (the final state), arm 0 */
static void test_one_step(void)
{
  long r[4], a[4];
  CHECK(walk_records(1, 10, r, 4) == 2);
  CHECK(r[0] == 0 && r[1] == 1);
  CHECK(walk_arm(1, 10, a, 4) == 1);
}

int main(void)
{
  test_not_multiple();
  test_multiple();
  test_every_step();
  test_one_step();
  return hx_check_done();
}
