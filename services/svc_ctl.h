/* svc_ctl: the DDS shell of every controller process, over the controller table (hx_ctl).
 *
 * A controller answers each VehicleState k it receives (the plant sends only
 * the steps a command starts, once granted) with ActuatorCommand k, held for
 * its hold_steps; it reads no grants and has nothing to do between its
 * updates, which it says in its acknowledgements (docs/controllers.md). The
 * shell does all of that for any entry of the table; a controller's main only
 * names its entry (and the service options it takes): svc_ctl_main.
 */
#ifndef SVC_CTL_H
#define SVC_CTL_H

#include "svc_peer.h"
#include "svc_val.h"
#include "hx_ctl.h"
#include "hx_msg.h"

/* a service option of one controller, `FLAG [VALUE]`, laid over the run's scenario before the
 * controller starts: an override of a scenario key for `hexsim run --controller-cmd` */
typedef struct {
  const char *flag;        /* "--massprops" */
  int takes_value;         /* 1: `FLAG VALUE` */
  /* lay it over sc (value NULL for a flag without one); 0, or -1 with the reason in err */
  int (*apply)(hx_scenario *sc, const char *value, char *err, size_t errlen);
} svc_ctl_opt;

typedef struct {
  svc_peer peer;           /* protocol side, participant "controller" */
  dds_entity_t wr_cmd;     /* ActuatorCommand writer */
  hx_ctl ctl;              /* the controller: its table entry, state and schedule */
  int64_t last;            /* step of the last state answered, -1 before */
  svc_pin pin_state;       /* the plant's VehicleState writer */
  int64_t mp_step;         /* step whose arm mass properties `mp` holds, -1: none */
  hx_massprops mp;         /* the arm's mass properties at t_mp_step, computed ahead */
} svc_ctl;

/* the whole controller process of the table's entry `name`: arguments (the standard service
 * ones, help text `what`, and the n options opts), the run's parameters, the options laid over
 * its scenario, the entry opened, the run; returns the exit code */
int svc_ctl_main(int argc, char **argv, const char *name, const char *what, const svc_ctl_opt *opts,
                 int n);

#endif
