/* hexsim-controller-pid: the paper's four PIDs (the controller table's entry "pid",
 * common/ctl/hx_ctl_pid.c) over DDS, through the controller shell svc_ctl. The plant sends
 * VehicleState only at the steps a command starts, and only once they are granted, so every
 * state this service gets is one it answers at once with the ActuatorCommand that holds for its
 * period P (the scenario's controller.period). Any program that writes the same ActuatorCommand
 * as participant "controller" can replace it (docs/controllers.md). */
#include "svc_ctl.h"

int main(int argc, char **argv)
{
  return svc_ctl_main(argc, argv, "pid",
                      "The hexsim PID controller: the paper's four loops at the scenario's\n"
                      "controller.period, answering VehicleState with ActuatorCommand.",
                      NULL, 0);
}
