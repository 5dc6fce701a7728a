/* hexsim-controller-geometric: geometric tracking control on SE(3) (the controller table's entry
 * "geometric", common/ctl/hx_ctl_geometric.c) over DDS, through the controller shell svc_ctl. */
#include "svc_ctl.h"

int main(int argc, char **argv)
{
  return svc_ctl_main(argc, argv, "geometric",
                      "Geometric tracking control on SE(3) (Lee, Leok and McClamroch), flat-output\n"
                      "feed-forward and the arm's mass properties.",
                      NULL, 0);
}
