/* hx_ctl: every controller as one entry of one table, for every runner.
 *
 * In the manner of small multirotor firmwares' controller tables, each entry
 * names a controller and gives its state's size, its init from the scenario,
 * its step and its free; the state is explicit, allocated by hx_ctl_open and
 * handed to every call, never kept in file statics. Every runner drives the
 * controllers through this table alone: the DDS controller services (thin
 * mains over services/svc_ctl), the in-process runner (hx_cosim), `hexsim
 * tune` (the pid entry) and `hexsim compare`.
 *
 * A controller answers the state at t_k, k = 0, P, 2P, ... (P the scenario's
 * controller.period, hx_scenario_hold) with a command held for steps
 * k..k+P-1. hx_ctl_step keeps that schedule, fills the command's header
 * (step, time, hold, rotor count) and calls the entry's step for the rotor
 * speeds and the virtual inputs; the arm's mass properties of step k come
 * with the state (the arm's motion is prescribed, so every runner computes
 * them with hx_armsim_massprops). Adding a controller: one entry here and a
 * thin main over svc_ctl (docs/controllers.md).
 */
#ifndef HX_CTL_H
#define HX_CTL_H

#include <stddef.h>
#include <stdint.h>

#include "hx_msg.h"
#include "hx_scenario.h"

/* one controller: what the table holds for it */
typedef struct {
  const char *name;        /* as in `controller.name`, --controller NAME, hexsim-controller-NAME */
  const char *summary;     /* what it does, in at most 56 characters (for listings) */
  size_t state_size;       /* bytes of its state (zeroed before init) */
  /* prepare the state from the scenario; 0, or -1 with the reason in err */
  int (*init)(const hx_scenario *sc, void *state, char *err, size_t errlen);
  /* the command answering state s (cmd's header filled, omega and u zero) given the arm's mass
   * properties mp of s's step: cmd->omega (rad/s, clamped), cmd->u (rad/s, for the log) and
   * cmd->clamped; 0, or -1 with the reason in err */
  int (*step)(const hx_scenario *sc, void *state, const hx_vehicle_msg *s, const hx_massprops *mp,
              hx_cmd_msg *cmd, char *err, size_t errlen);
  /* release what init took beyond the state itself (NULL: nothing) */
  void (*free)(void *state);
} hx_ctl_entry;

/* one controller in use: its entry, its state and its schedule */
typedef struct {
  const hx_ctl_entry *entry;  /* the table's entry */
  void *state;                /* its state, entry->state_size bytes (malloc'd) */
  int hold;                   /* P, base steps each command holds for */
  int64_t next;               /* step of the next state to answer (a multiple of P) */
} hx_ctl;

/* the table's entries */
extern const hx_ctl_entry hx_ctl_pid, hx_ctl_cascade, hx_ctl_openloop, hx_ctl_template, hx_ctl_indi,
    hx_ctl_geometric;

/* number of entries in the table */
int hx_ctl_count(void);

/* entry i of the table (0 <= i < hx_ctl_count()), in table order */
const hx_ctl_entry *hx_ctl_at(int i);

/* the entry of that name, or NULL */
const hx_ctl_entry *hx_ctl_find(const char *name);

/* the names of every entry, "pid, cascade, ..." into buf of len bytes */
void hx_ctl_names(char *buf, size_t len);

/* 0 if name is an entry's, else -1 with "unknown controller 'NAME' (known: pid, ...)" in err */
int hx_ctl_check(const char *name, char *err, size_t errlen);

/* find the entry of that name, allocate and init its state for the scenario, first update at
 * step 0; 0, or -1 with the reason in err (an unknown name as hx_ctl_check; c is then closed) */
int hx_ctl_open(hx_ctl *c, const char *name, const hx_scenario *sc, char *err, size_t errlen);

/* the same with an entry given directly (one of the table's, or a caller's own that keeps the
 * entry's contract); 0, or -1 with the reason in err (c is then closed) */
int hx_ctl_open_entry(hx_ctl *c, const hx_ctl_entry *entry, const hx_scenario *sc, char *err,
                      size_t errlen);

/* answer the state s at t_k, k = c->next, with the command for steps k..k+P-1, given the arm's
 * mass properties mp of step k; a state of another step is refused and changes nothing; 0, or
 * -1 with the reason in err */
int hx_ctl_step(hx_ctl *c, const hx_scenario *sc, const hx_vehicle_msg *s, const hx_massprops *mp,
                hx_cmd_msg *cmd, char *err, size_t errlen);

/* free the state (a closed or zeroed c: nothing) */
void hx_ctl_close(hx_ctl *c);

/* the hover trim of step 0's arm pose (coupled as the plant couples it): virtual inputs u
 * (u_T, u_p, u_r, u_y; rad/s) and the n rotor speeds omega (rad/s, HX_MAX_ROTORS entries);
 * 0, or -1 (and the message "no hover trim within the rotor limits" in err) if the rotors
 * cannot hold it */
int hx_ctl_trim(const hx_scenario *sc, double u[4], double *omega, char *err, size_t errlen);

#endif
