# hx_ctl: the controllers as participants: each law over the scenario and the samples.
hx_ctl = static_library('hx_ctl', 'hx_ctlsim.c', 'hx_cascade_scen.c',
  dependencies : [hx_sim_dep, fyaml_dep])
hx_ctl_dep = declare_dependency(link_with : hx_ctl, include_directories : '.',
  dependencies : [hx_sim_dep, fyaml_dep])
