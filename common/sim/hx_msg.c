/* hx_msg: when each sample is due (the payload types are all in the header). */
#include "hx_msg.h"

/* log_every, at least 1 (a scenario validates it; this keeps a bad one from dividing by zero) */
static int64_t msg_every(const hx_scenario *sc)
{
  return sc->log_every > 0 ? sc->log_every : 1;
}

int hx_msg_logged(const hx_scenario *sc, int64_t k)
{
  return k >= 0 && k <= sc->steps && k % msg_every(sc) == 0;
}

/* the first multiple of log_every >= k (k >= 0) */
static int64_t msg_next_multiple(const hx_scenario *sc, int64_t k)
{
  int64_t e = msg_every(sc);
  if (k < 0)
    k = 0;
  return (k + e - 1) / e * e;
}

int64_t hx_msg_record_next(const hx_scenario *sc, int64_t k)
{
  int64_t m = msg_next_multiple(sc, k);
  if (k > sc->steps)
    return sc->steps + 1;
  return m < sc->steps ? m : sc->steps;
}

int64_t hx_msg_arm_next(const hx_scenario *sc, int64_t k)
{
  int64_t m = msg_next_multiple(sc, k);
  return m < sc->steps ? m : sc->steps;
}
