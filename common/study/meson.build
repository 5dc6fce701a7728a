# hx_study: studies over runs: Ziegler-Nichols tuning in process, controller comparison figures,
# sweeps over a grid of settings with their stability envelope.
hx_study = static_library('hx_study', 'hx_tune.c', 'hx_compare.c', 'hx_sweep.c', dependencies : hx_cosim_dep)
hx_study_dep = declare_dependency(link_with : hx_study, include_directories : '.',
  dependencies : hx_cosim_dep)
