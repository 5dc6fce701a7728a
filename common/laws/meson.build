# hx_laws: control laws as pure functions of their configuration and state, no scenario:
# the paper's PIDs, control allocation, the cascade controller (and its keys as data),
# scripted open-loop inputs.
hx_laws = static_library('hx_laws', 'hx_pid.c', 'hx_alloc.c', 'hx_cascade.c', 'hx_cascade_cfg.c',
  'hx_cascade_keys.c', 'hx_openloop.c', 'hx_lawkit.c', 'hx_indi.c', 'hx_geometric.c',
  dependencies : [hx_model_dep, hx_signal_dep])
hx_laws_dep = declare_dependency(link_with : hx_laws, include_directories : '.',
  dependencies : [hx_model_dep, hx_signal_dep])
