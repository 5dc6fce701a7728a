# hx_cosim: a whole run in one process over the participants' step functions.
hx_cosim = static_library('hx_cosim', 'hx_cosim.c', dependencies : hx_ctl_dep)
hx_cosim_dep = declare_dependency(link_with : hx_cosim, include_directories : '.',
  dependencies : hx_ctl_dep)
