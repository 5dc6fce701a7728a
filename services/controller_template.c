/* hexsim-controller-template: the template controller (common/ctl/hx_ctl_template.c, the law to
 * copy) as a process: all a controller's main has to say is the name of its entry in the
 * controller table and its help; the controller shell svc_ctl does the rest (docs/controllers.md).
 * For your own controller NAME: copy this file to controller_NAME.c with NAME in place of
 * "template", and add `'controller-NAME' : 'controller_NAME.c'` to services/meson.build. */
#include "svc_ctl.h"

int main(int argc, char **argv)
{
  return svc_ctl_main(argc, argv, "template",
                      "A template controller: hover trim plus an altitude PD loop.", NULL, 0);
}
