/* hexsim-controller-indi: incremental nonlinear dynamic inversion (the controller table's entry
 * "indi", common/ctl/hx_ctl_indi.c) over DDS, through the controller shell svc_ctl. */
#include "svc_ctl.h"

int main(int argc, char **argv)
{
  return svc_ctl_main(argc, argv, "indi",
                      "INDI: angular-acceleration feedback on rotor-speed increments, an incremental\n"
                      "position loop, flat-output feed-forward and the arm's mass properties.",
                      NULL, 0);
}
