# hx_ctl: the controllers as one table (hx_ctl), each entry a law over the scenario and the
# samples: the paper's PIDs, the cascade (its scenario-facing configuration in hx_cascade_scen),
# open loop, the template, INDI and the geometric controller (their reference and measurement in
# hx_ctl_flat).
hx_ctl = static_library('hx_ctl', 'hx_ctl.c', 'hx_ctl_pid.c', 'hx_ctl_cascade.c',
  'hx_ctl_openloop.c', 'hx_ctl_template.c', 'hx_ctl_flat.c', 'hx_ctl_indi.c', 'hx_ctl_geometric.c',
  'hx_cascade_scen.c',
  dependencies : hx_sim_dep)
hx_ctl_dep = declare_dependency(link_with : hx_ctl, include_directories : '.',
  dependencies : hx_sim_dep)
