/* svc_ctl: the DDS shell every controller process shares.
 *
 * A controller answers each VehicleState k it receives (the plant sends only
 * the steps a command starts, once granted) with ActuatorCommand k, held for
 * its hold_steps; it reads no grants and has nothing to do between its
 * updates, which it says in its acknowledgements (docs/controllers.md). The
 * shell does that; a controller supplies only its law.
 */
#ifndef SVC_CTL_H
#define SVC_CTL_H

#include "svc_peer.h"
#include "svc_val.h"
#include "hx_msg.h"

typedef struct svc_ctl svc_ctl;

/* a control law: the command answering state st (lock held); 0, or -1 with the reason in err */
typedef int (*svc_ctl_law)(svc_ctl *c, const hx_vehicle_msg *st, hx_cmd_msg *cmd, char *err,
                           size_t errlen);

struct svc_ctl {
  svc_peer peer;           /* protocol side, participant "controller" */
  dds_entity_t wr_cmd;     /* ActuatorCommand writer */
  svc_ctl_law law;         /* the controller's own law */
  void *law_state;         /* its state, handed back through c->law_state */
  int64_t next;            /* step of the next state expected: the last command's step + hold */
  int64_t last;            /* step of the last state answered, -1 before */
  svc_pin pin_state;       /* the plant's VehicleState writer */
};

/* participant and run-control endpoints of a controller with this law (exits on DDS setup errors) */
void svc_ctl_init(svc_ctl *c, const svc_args *a, svc_ctl_law law, void *law_state);

/* the data endpoints, matched with the plant, then the run; returns the exit code */
int svc_ctl_run(svc_ctl *c);

/* the command a law answers state st with: n rotor speeds omega (rad/s, HX_MAX_ROTORS
 * entries) and the virtual inputs u (rad/s), clamped rotors counted, held for hold base steps */
void svc_ctl_command(const hx_vehicle_msg *st, int hold, int n, const double *omega,
                     const double u[4], int clamped, hx_cmd_msg *cmd);

#endif
