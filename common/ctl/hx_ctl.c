/* hx_ctl: the controller table and the schedule every controller keeps (hx_ctl.h). */
#include "hx_ctl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hx_armsim.h"
#include "hx_dyn.h"

/* every controller, in the order listings show them */
static const hx_ctl_entry *const table[] = {&hx_ctl_pid, &hx_ctl_cascade, &hx_ctl_openloop,
                                            &hx_ctl_template, &hx_ctl_indi, &hx_ctl_geometric};

#define N_ENTRIES ((int)(sizeof(table) / sizeof(table[0])))

int hx_ctl_count(void)
{
  return N_ENTRIES;
}

const hx_ctl_entry *hx_ctl_at(int i)
{
  return i >= 0 && i < N_ENTRIES ? table[i] : NULL;
}

const hx_ctl_entry *hx_ctl_find(const char *name)
{
  for (int i = 0; name && i < N_ENTRIES; i++)
    if (strcmp(table[i]->name, name) == 0)
      return table[i];
  return NULL;
}

void hx_ctl_names(char *buf, size_t len)
{
  size_t used = 0;
  if (len)
    buf[0] = '\0';
  for (int i = 0; i < N_ENTRIES && used < len; i++) {
    int w = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", table[i]->name);
    used += w > 0 ? (size_t)w : 0;
  }
}

int hx_ctl_check(const char *name, char *err, size_t errlen)
{
  char names[256];
  if (hx_ctl_find(name))
    return 0;
  hx_ctl_names(names, sizeof(names));
  snprintf(err, errlen, "unknown controller '%s' (known: %s)", name ? name : "", names);
  return -1;
}

int hx_ctl_open(hx_ctl *c, const char *name, const hx_scenario *sc, char *err, size_t errlen)
{
  memset(c, 0, sizeof(*c));
  if (hx_ctl_check(name, err, errlen) < 0)
    return -1;
  return hx_ctl_open_entry(c, hx_ctl_find(name), sc, err, errlen);
}

int hx_ctl_open_entry(hx_ctl *c, const hx_ctl_entry *entry, const hx_scenario *sc, char *err,
                      size_t errlen)
{
  memset(c, 0, sizeof(*c));
  c->entry = entry;
  c->hold = hx_scenario_hold(sc);
  if (!(c->state = calloc(1, entry->state_size ? entry->state_size : 1))) {
    snprintf(err, errlen, "controller %s: out of memory", entry->name);
    memset(c, 0, sizeof(*c));
    return -1;
  }
  if (c->entry->init(sc, c->state, err, errlen) < 0) {
    free(c->state);
    memset(c, 0, sizeof(*c));
    return -1;
  }
  return 0;
}

int hx_ctl_step(hx_ctl *c, const hx_scenario *sc, const hx_vehicle_msg *s, const hx_massprops *mp,
                hx_cmd_msg *cmd, char *err, size_t errlen)
{
  if (s->step != c->next) {
    snprintf(err, errlen, "the controller's update %lld got the state of step %lld",
             (long long)c->next, (long long)s->step);
    return -1;
  }
  memset(cmd, 0, sizeof(*cmd));
  cmd->step = s->step;
  cmd->t = (double)s->step * sc->dt;
  cmd->hold_steps = c->hold;
  cmd->n_rotors = sc->plant.rotor.n;
  if (c->entry->step(sc, c->state, s, mp, cmd, err, errlen) < 0)
    return -1;
  c->next = s->step + c->hold;
  return 0;
}

void hx_ctl_close(hx_ctl *c)
{
  if (c->entry && c->entry->free && c->state)
    c->entry->free(c->state);
  free(c->state);
  memset(c, 0, sizeof(*c));
}

int hx_ctl_trim(const hx_scenario *sc, double u[4], double *omega, char *err, size_t errlen)
{
  double q[HX_MAX_JOINTS] = {0}, qd[HX_MAX_JOINTS] = {0}, qdd[HX_MAX_JOINTS] = {0};
  hx_massprops raw, mp;
  /* step 0's mass properties from the scenario (the arm's motion is prescribed), so a
   * controller needs no sample from the arm to start */
  hx_armsim_joints(sc, 0, q, qd, qdd);
  hx_arm_massprops(&sc->arm, q, qd, qdd, &raw);
  hx_dyn_couple(&sc->plant, &raw, &raw, &mp);
  if (hx_dyn_trim(&sc->plant, &mp, u, omega) < 0) {
    snprintf(err, errlen, "no hover trim within the rotor limits");
    return -1;
  }
  return 0;
}
